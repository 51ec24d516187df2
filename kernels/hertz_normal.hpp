// Normal slot: Hertz's elastic contact of two spheres, F_n = 4/3 E* sqrt(R*) d^(3/2).
#pragma once

#include <string_view>

#include "pair_params.hpp"
#include "simd.hpp"

namespace interphase {

/// Hertz (1882); Johnson, Contact Mechanics (1985), Eq. 4.23. In 2D the particles are spheres
/// whose centres move in the plane, as PFC2D's "spherical particles" (docs/physics.md).
struct HertzNormal {
  static constexpr bool enabled = true;
  static constexpr std::string_view name = "hertz";

  /// Elastic force, N, from overlap d and sqrt(R* d): 4/3 E* sqrt(R* d) d.
  template <class T>
  INTERPHASE_ALWAYS_INLINE static T force(const PairParams& p, T overlap, T sqrt_rd) noexcept {
    return T(p.hertz) * sqrt_rd * overlap;
  }
  /// Tangent stiffness dF/dd = 2 E* sqrt(R* d), N/m: the stiffness damping and time steps use.
  template <class T>
  INTERPHASE_ALWAYS_INLINE static T stiffness(const PairParams& p, T sqrt_rd) noexcept {
    return T(p.kn_factor) * sqrt_rd;
  }
  /// Elastic energy stored at overlap d: 8/15 E* sqrt(R*) d^(5/2) = 2/5 F_n d, J.
  template <class T>
  static T energy(const PairParams& p, T overlap, T sqrt_rd) noexcept {
    return T(0.4) * force(p, overlap, sqrt_rd) * overlap;
  }
};

}  // namespace interphase

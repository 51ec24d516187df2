// Rolling slot: the elastic-plastic spring-dashpot rolling resistance (type C of Ai et al. 2011),
// or none.
#pragma once

#include <cmath>
#include <string_view>

#include "pair_params.hpp"
#include "simd.hpp"

namespace interphase {

struct NoRolling {
  static constexpr bool enabled = false;
  static constexpr std::string_view name = "none";
};

/// Ai, Chen, Rotter and Ooi (2011), Powder Technology 206, model type C ("EPSD"):
///   rolling stiffness   k_r = 2.25 k_n mu_r^2 R*^2                     (Eq. 12)
///   spring moment       M_s <- M_s - k_r (omega_i - omega_j) dt,  |M_s| <= mu_r R* F_n  (13-14)
///   dashpot             M_d = -2 zeta_r sqrt(I_r k_r) (omega_i - omega_j), off once
///                       the spring is fully mobilised (f = 0 in Eq. 17)
/// with k_n the Hertz tangent stiffness and I_r the rolling inertia of Eq. 15. The history is
/// the spring moment on i. In 2D omega_i - omega_j is objective: a rigid rotation of the pair
/// does not load the spring.
struct EpsdRolling {
  static constexpr bool enabled = true;
  static constexpr std::string_view name = "epsd";

  template <class T>
  INTERPHASE_ALWAYS_INLINE static T stiffness(const PairParams& p, T k_n, T r_eff) noexcept {
    return T(2.25 * p.rolling * p.rolling) * k_n * r_eff * r_eff;
  }

  /// Returns the rolling moment on i and updates the spring moment `spring`.
  template <class T>
  INTERPHASE_ALWAYS_INLINE static T apply(const PairParams& p, T k_r, T ratio, T i_roll, T omega_rel, T r_eff, T f_n,
                                          T dt, T& spring) noexcept {
    const T trial = spring - k_r * omega_rel * dt;
    const T limit = T(p.rolling) * r_eff * f_n;
    const bool full = std::abs(trial) >= limit;
    spring = simd::select(full, std::copysign(limit, trial), trial);
    const T dashpot = simd::select(full, T(0), -T(2) * ratio * std::sqrt(i_roll * k_r) * omega_rel);
    return spring + dashpot;
  }
};

}  // namespace interphase

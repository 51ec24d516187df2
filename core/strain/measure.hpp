// Strain measures, chosen as a template parameter: small strain (Eq. 3-2) or Green-St. Venant
// strain (Eq. 3-1), both from the displacement gradient over the reference configuration.
#pragma once

#include <concepts>
#include <string_view>

#include "tensor.hpp"

namespace interphase::strain {

/// Eq. 3-2: e_ij = (u_i,j + u_j,i) / 2. Not objective: a rigid rotation by theta gives
/// exx = eyy = cos(theta) - 1.
struct SmallStrain {
  static constexpr std::string_view name = "small";
  [[nodiscard]] static SymmetricStrain of(const Gradient& h) noexcept { return {h.xx, h.yy, 0.5 * (h.xy + h.yx)}; }
};

/// Eq. 3-1: E_ij = (u_i,j + u_j,i + u_k,i u_k,j) / 2 = (F^T F - I) / 2. Zero for any rigid motion.
struct GreenStrain {
  static constexpr std::string_view name = "green";
  [[nodiscard]] static SymmetricStrain of(const Gradient& h) noexcept {
    return {h.xx + 0.5 * (h.xx * h.xx + h.yx * h.yx), h.yy + 0.5 * (h.xy * h.xy + h.yy * h.yy),
            0.5 * (h.xy + h.yx + h.xx * h.xy + h.yx * h.yy)};
  }
};

/// A strain measure: a name for outputs and the strain of a displacement gradient.
template <class M>
concept StrainMeasure = requires(const Gradient& h) {
  { M::of(h) } -> std::same_as<SymmetricStrain>;
  { M::name } -> std::convertible_to<std::string_view>;
};

}  // namespace interphase::strain

// A strain field on the grid: owners, displacements and strain tensors per point, with the
// derived quantities (maximum shear, volumetric, principal) on demand, and the increment
// between two fields on the same grid.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "grid.hpp"
#include "owner.hpp"
#include "tensor.hpp"

namespace interphase::strain {

/// Everything known at one point. Extension positive; gamma_max = e1 - e2 (engineering);
/// e_vol = exx + eyy (positive for dilation); theta1_deg: direction of e1 (the most extensive
/// principal strain), counter-clockwise from +x, in (-90, 90]. NaN where the point is masked.
struct PointStrain {
  double exx, eyy, exy, gamma_max, e_vol, e1, e2, theta1_deg;
};

struct StrainField {
  Grid grid;
  std::string measure;                    ///< "small" or "green"
  std::string method;                     ///< "nearest" or "osullivan"
  std::vector<Owner> owner;               ///< the owner (Eq. 3-3): index in the reference particles and d/r
  std::vector<std::int64_t> particle_id;  ///< ids of the reference particles, by index
  std::vector<std::uint8_t> inside;       ///< 1 where the point is in the sample and its strain defined
  std::vector<double> ux, uy;             ///< grid-point displacement
  std::vector<SymmetricStrain> strain;    ///< NaN where inside is 0

  [[nodiscard]] std::size_t size() const noexcept { return grid.size(); }
  /// The id of point k's owner, -1 for none.
  [[nodiscard]] std::int64_t owner_id(std::size_t k) const noexcept {
    return owner[k].index >= 0 ? particle_id[static_cast<std::size_t>(owner[k].index)] : -1;
  }
  [[nodiscard]] std::size_t count_inside() const noexcept {
    std::size_t c = 0;
    for (const auto v : inside) c += v;
    return c;
  }
  [[nodiscard]] PointStrain at(std::size_t k) const noexcept {
    const SymmetricStrain& e = strain[k];
    const Principal p = principal(e);
    const double theta = inside[k] ? p.theta1_deg : std::numeric_limits<double>::quiet_NaN();
    return {e.xx, e.yy, e.xy, max_shear(e), volumetric(e), p.e1, p.e2, theta};
  }
};

/// The strain accumulated from `from` to `to`, two fields of the same reference grid and
/// owners (for example reference -> B and reference -> C): tensors and displacements
/// subtracted, a point inside where both are. For small strain this is the small strain of the
/// displacement increment; for Green strain, the increment of the Lagrangian strain, both over
/// the common reference configuration. Throws std::invalid_argument for different grids.
[[nodiscard]] inline StrainField increment(const StrainField& from, const StrainField& to) {
  if (!(from.grid == to.grid) || from.owner != to.owner || from.measure != to.measure)
    throw std::invalid_argument("strain::increment: the fields must share grid, owners and measure");
  StrainField d = to;
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < d.size(); ++k) {
    d.inside[k] = from.inside[k] && to.inside[k];
    d.ux[k] -= from.ux[k];
    d.uy[k] -= from.uy[k];
    d.strain[k] = d.inside[k] ? to.strain[k] - from.strain[k] : SymmetricStrain{nan, nan, nan};
  }
  return d;
}

}  // namespace interphase::strain

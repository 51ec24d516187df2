// The strain field between two configurations in one call: grid owners (Eq. 3-3), sample mask,
// the method's kinematics (Eq. 3-4 and finite differences, or O'Sullivan 2003), and the strain
// measure (Eq. 3-1 or 3-2), all chosen by template parameters.
//
//   auto ref = strain::particles_of(snapshot_a), cur = strain::particles_of(snapshot_b);
//   auto grid = strain::grid_over(ref, strain::RelativeSpacing{});        // one D50
//   auto field = strain::compute_strain<strain::GreenStrain>(ref, cur, grid);
//   double g = field.at(k).gamma_max;
#pragma once

#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "field.hpp"
#include "kinematics.hpp"
#include "mask.hpp"
#include "measure.hpp"
#include "motion.hpp"
#include "nearest_method.hpp"
#include "owner.hpp"

namespace interphase::strain {

/// The strain from `ref` to `cur` (particles matched by id; any two configurations, so the
/// strain increment between any two snapshots), on `grid` over the reference configuration.
/// A point is inside the sample where `inside(x, y)` holds and its owner's d/r is at most
/// `mask_ratio` (default_mask_ratio; infinity switches the automatic mask off).
template <StrainMeasure Measure = GreenStrain, StrainMethod Method = NearestRatio, SamplePredicate Inside = Everywhere>
[[nodiscard]] StrainField compute_strain(const Particles& ref, const Particles& cur, const Grid& grid,
                                         const Method& method = {}, const Inside& inside = {},
                                         double mask_ratio = default_mask_ratio) {
  const Motion motion = motion_between(ref, cur);
  std::vector<Owner> owners = assign_owners(grid, ref);
  std::vector<std::uint8_t> mask = sample_mask(grid, owners, inside, mask_ratio);
  GridKinematics kin = method.template kinematics<Measure>(MethodInput{grid, ref, motion, owners, mask});

  StrainField f;
  f.grid = grid;
  f.measure = std::string(Measure::name);
  f.method = std::string(Method::name);
  f.particle_id.assign(ref.id.begin(), ref.id.end());
  constexpr double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t k = 0; k < grid.size(); ++k) {
    mask[k] = mask[k] && kin.defined[k];
    if (!mask[k]) kin.strain[k] = {nan, nan, nan};
  }
  f.owner = std::move(owners);
  f.inside = std::move(mask);
  f.ux = std::move(kin.ux);
  f.uy = std::move(kin.uy);
  f.strain = std::move(kin.strain);
  return f;
}

}  // namespace interphase::strain

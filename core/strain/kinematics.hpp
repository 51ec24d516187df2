// What a strain method delivers on the grid: displacement and strain (of the measure it is
// instantiated for, applied to its displacement gradient) per point, and where the gradient
// could be formed. The contract between the methods (nearest d/r, O'Sullivan 2003) and
// compute_strain.
#pragma once

#include <concepts>
#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

#include "grid.hpp"
#include "measure.hpp"
#include "motion.hpp"
#include "owner.hpp"
#include "particles.hpp"
#include "tensor.hpp"

namespace interphase::strain {

struct GridKinematics {
  std::vector<double> ux, uy;           ///< displacement of each grid point
  std::vector<SymmetricStrain> strain;  ///< Measure::of(du_i/dX_j) where defined
  std::vector<std::uint8_t> defined;    ///< 1 where the gradient could be formed (inside points only)
};

/// Everything a method may read: the grid, the reference particles, their motion, the owners
/// of the grid points (Eq. 3-3) and the sample mask.
struct MethodInput {
  const Grid& grid;
  const Particles& ref;
  const Motion& motion;
  std::span<const Owner> owners;
  std::span<const std::uint8_t> inside;
};

/// A strain method: a name for outputs and the kinematics on the grid for a strain measure
/// (a template parameter, so that no gradient array is stored).
template <class M>
concept StrainMethod = requires(const M& m, const MethodInput& in) {
  { m.template kinematics<SmallStrain>(in) } -> std::same_as<GridKinematics>;
  { m.template kinematics<GreenStrain>(in) } -> std::same_as<GridKinematics>;
  { M::name } -> std::convertible_to<std::string_view>;
};

}  // namespace interphase::strain

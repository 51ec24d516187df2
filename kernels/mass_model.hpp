// How a radius and a density give a particle's mass and moment of inertia in 2D. The engine
// stores neither: both follow from the radius and the material wherever they are needed, which
// saves 16 bytes a particle and four gathers a contact pair.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>

#include "simd.hpp"

namespace interphase {

/// `sphere`: m = 4/3 pi r^3 rho, I = 2/5 m r^2 (the default: 3D grains whose centres move in a
/// plane, as PFC2D's spherical particles). `disk`: a cylinder of unit (1 m) thickness,
/// m = pi r^2 rho, I = 1/2 m r^2.
enum class MassModel { sphere, disk };

struct MassProperties {
  double mass;
  double inertia;
};

/// c in m = c r^3 (sphere) or m = c r^2 (disk).
[[nodiscard]] constexpr double mass_coefficient(MassModel model, double density) noexcept {
  return (model == MassModel::sphere ? 4.0 / 3.0 * std::numbers::pi : std::numbers::pi) * density;
}
/// f in I = f m r^2.
[[nodiscard]] constexpr double inertia_factor(MassModel model) noexcept {
  return model == MassModel::sphere ? 0.4 : 0.5;
}

/// w in m = c r^2 (w r + 1 - w): 1 for spheres, 0 for disks. A weight rather than a flag, so
/// that vectorised loops need no select.
[[nodiscard]] constexpr double cubic_weight(MassModel model) noexcept { return model == MassModel::sphere ? 1.0 : 0.0; }

/// m from the coefficient, the radius and the cubic weight: the one formula every part of the
/// engine uses (kernels included, in their arithmetic type T), so all see the same mass. Exact
/// in r^3 or r^2 for w = 1 or 0, fused multiply-add or not.
template <class T>
[[nodiscard]] INTERPHASE_ALWAYS_INLINE constexpr T mass_from(T coefficient, T radius, T cubic) noexcept {
  return coefficient * radius * radius * (cubic * radius + (T(1) - cubic));
}

/// Masses and moments of inertia of particles held as structure-of-arrays radii, with the
/// mass coefficient c(k) a particle's material gives (CommonCoefficient, MaterialCoefficient).
template <class Coefficient>
struct MassesOf {
  const double* radius;
  Coefficient coefficient;
  double cubic;  ///< cubic_weight
  double inertia_factor;

  [[nodiscard]] INTERPHASE_ALWAYS_INLINE double mass(std::size_t k) const noexcept {
    return mass_from(coefficient(k), radius[k], cubic);
  }
  [[nodiscard]] INTERPHASE_ALWAYS_INLINE double inertia(std::size_t k) const noexcept {
    return inertia_factor * mass(k) * radius[k] * radius[k];
  }
};
/// All particles of one material: no loads but the radius, and a loop over them vectorises.
struct CommonCoefficient {
  double value;
  INTERPHASE_ALWAYS_INLINE double operator()(std::size_t) const noexcept { return value; }
};
/// Each particle's own material's coefficient: two loads (a gather in a vectorised loop).
struct MaterialCoefficient {
  const std::int32_t* material;
  const double* per_material;
  INTERPHASE_ALWAYS_INLINE double operator()(std::size_t k) const noexcept { return per_material[material[k]]; }
};

/// Masses of particles of one or several materials: mass(k) chooses per particle, visit(f)
/// once, calling f with the MassesOf that applies (for loops that should vectorise: a
/// per-particle choice between a constant and a gather keeps GCC's loop scalar).
struct ParticleMasses {
  const double* radius;
  const std::int32_t* material;
  const double* coefficient;  ///< per material
  double cubic;               ///< cubic_weight
  double inertia_factor;
  double common_coefficient = 0.0;  ///< when all particles share one material (saves two loads), else 0

  template <class F>
  INTERPHASE_ALWAYS_INLINE decltype(auto) visit(F&& f) const {
    if (common_coefficient > 0.0)
      return f(MassesOf<CommonCoefficient>{radius, {common_coefficient}, cubic, inertia_factor});
    return f(MassesOf<MaterialCoefficient>{radius, {material, coefficient}, cubic, inertia_factor});
  }
  [[nodiscard]] INTERPHASE_ALWAYS_INLINE double mass(std::size_t k) const noexcept {
    return visit([k](const auto& m) INTERPHASE_ALWAYS_INLINE { return m.mass(k); });
  }
  [[nodiscard]] INTERPHASE_ALWAYS_INLINE double inertia(std::size_t k) const noexcept {
    return visit([k](const auto& m) INTERPHASE_ALWAYS_INLINE { return m.inertia(k); });
  }
};

[[nodiscard]] constexpr MassProperties mass_properties(MassModel model, double radius, double density) noexcept {
  const double m = mass_from(mass_coefficient(model, density), radius, cubic_weight(model));
  return {m, inertia_factor(model) * m * radius * radius};
}

}  // namespace interphase

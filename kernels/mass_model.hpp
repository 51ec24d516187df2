// How a radius and a density give a particle's mass and moment of inertia in 2D. The engine
// stores neither: both follow from the radius and the material wherever they are needed, which
// saves 16 bytes a particle and four gathers a contact pair.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>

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
[[nodiscard]] constexpr double inertia_factor(MassModel model) noexcept { return model == MassModel::sphere ? 0.4 : 0.5; }

/// w in m = c r^2 (w r + 1 - w): 1 for spheres, 0 for disks. A weight rather than a flag, so
/// that vectorised loops need no select.
[[nodiscard]] constexpr double cubic_weight(MassModel model) noexcept { return model == MassModel::sphere ? 1.0 : 0.0; }

/// m from the coefficient, the radius and the cubic weight: the one formula every part of the
/// engine uses (kernels included, in their arithmetic type T), so all see the same mass. Exact
/// in r^3 or r^2 for w = 1 or 0, fused multiply-add or not.
template <class T>
[[nodiscard]] constexpr T mass_from(T coefficient, T radius, T cubic) noexcept {
  return coefficient * radius * radius * (cubic * radius + (T(1) - cubic));
}

/// Masses and moments of inertia of particles held as structure-of-arrays radii and
/// materials, with one mass coefficient per material.
struct ParticleMasses {
  const double* radius;
  const std::int32_t* material;
  const double* coefficient;  ///< per material
  double cubic;               ///< cubic_weight
  double inertia_factor;
  double common_coefficient = 0.0;  ///< when all particles share one material (saves two loads), else 0

  [[nodiscard]] double mass(std::size_t k) const noexcept {
    return mass_from(common_coefficient > 0.0 ? common_coefficient : coefficient[material[k]], radius[k], cubic);
  }
  [[nodiscard]] double inertia(std::size_t k) const noexcept { return inertia_factor * mass(k) * radius[k] * radius[k]; }
};

[[nodiscard]] constexpr MassProperties mass_properties(MassModel model, double radius, double density) noexcept {
  const double m = mass_from(mass_coefficient(model, density), radius, cubic_weight(model));
  return {m, inertia_factor(model) * m * radius * radius};
}

}  // namespace interphase

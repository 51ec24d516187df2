// The mass models (kernels/mass_model.hpp): spheres moving in a plane and PFC2D's disks of unit
// thickness, and that every part of the engine sees the same mass.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <interphase/interphase.hpp>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("A sphere weighs 4/3 pi r^3 rho with I = 2/5 m r^2, a disk of unit thickness pi r^2 rho with I = 1/2 m r^2",
          "[kernels]") {
  const double r = GENERATE(0.35e-3, 0.5e-3, 1.05e-3, 0.01);
  const double rho = 2650.0, pi = std::numbers::pi;
  const MassProperties sphere = mass_properties(MassModel::sphere, r, rho);
  CHECK_THAT(sphere.mass, within_rel(4.0 / 3.0 * pi * r * r * r * rho, 1e-15));
  CHECK_THAT(sphere.inertia, within_rel(0.4 * sphere.mass * r * r, 1e-15));
  const MassProperties disk = mass_properties(MassModel::disk, r, rho);
  CHECK_THAT(disk.mass, within_rel(pi * r * r * rho, 1e-15));
  CHECK_THAT(disk.inertia, within_rel(0.5 * disk.mass * r * r, 1e-15));
}

TEST_CASE("A world's masses, inertias and kinetic energy follow its mass model, for one material or two", "[kernels]") {
  const MassModel model = GENERATE(MassModel::sphere, MassModel::disk);
  const bool two_materials = GENERATE(false, true);
  const ElasticMaterial sand = quartz(), light = rubbery();
  PairTable table(2);
  table.set(0, 0, make_pair_params(sand, sand, 0.5, 0.0));
  table.set(0, 1, make_pair_params(sand, light, 0.5, 0.0));
  table.set(1, 1, make_pair_params(light, light, 0.5, 0.0));
  World<NoRollingModel> w(NoRollingModel{}, {sand, light}, table, model);
  // Apart, so nothing touches: the energy is kinetic only.
  const double vx = 0.3, vy = -0.2, omega = 5.0;
  for (int k = 0; k < 6; ++k)
    w.add_particle(k + 1, 0.01 * k, 0.0, 0.5e-3 + 0.1e-3 * k, two_materials && k % 2 == 1 ? 1 : 0, vx, vy, omega);
  w.initialise();
  const ParticleMasses masses = w.particle_masses();
  double kinetic_translation = 0.0, kinetic_rotation = 0.0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const std::int32_t material = w.particles().get<field::Material>()[k];
    const double r = w.particles().get<field::Radius>()[k];
    const MassProperties expected = mass_properties(model, r, material == 0 ? sand.density : light.density);
    CHECK_THAT(masses.mass(k), within_rel(expected.mass, 1e-15));
    CHECK_THAT(masses.inertia(k), within_rel(expected.inertia, 1e-15));
    kinetic_translation += 0.5 * expected.mass * (vx * vx + vy * vy);
    kinetic_rotation += 0.5 * expected.inertia * omega * omega;
  }
  const EnergyReport e = w.energy();
  CHECK_THAT(e.kinetic_translation, within_rel(kinetic_translation, 1e-14));
  CHECK_THAT(e.kinetic_rotation, within_rel(kinetic_rotation, 1e-14));
  CHECK(e.elastic_normal == 0.0);
}

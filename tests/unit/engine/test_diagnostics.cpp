// World's diagnostics (core/engine/world/diagnostics.hpp): the health check, the energies and
// the stiffness monitor against every contact built whole, on any thread count.
#include <catch2/catch.hpp>

#include <omp.h>

#include <cmath>
#include <cstddef>
#include <limits>
#include <string>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE(
    "The health check's overlap, the energies and the stiffness monitor's step are those of every contact, walls "
    "included, on any thread count",
    "[engine][omp]") {
  // A soft packing of 4,900 grains (some 12,000 listed pairs: its loops run on every thread)
  // on a floor one grain is pressed into, the deepest contact of all; the reference goes
  // through for_each_contact, each contact built whole.
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.3, 0.3);
  add_random_packing(w, 70, 70, 0.4e-3, 0.5e-3, 0.05, 5.0, 17, 0.9e-3);
  const double r_deep = 0.5e-3;
  w.add_particle(9001, 10e-3, -0.5e-3 - r_deep + 0.3 * r_deep, r_deep, 0);
  w.add_wall(Wall::polyline("floor", {-1e-3, 70e-3}, {-0.5e-3, -0.5e-3}, 0));
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  for (int round = 0; round < 2; ++round) {
    double worst = 0.0, normal = 0.0, tangential = 0.0;
    std::size_t deepest = 0, wall_contacts = 0;
    bool deepest_on_wall = false;
    ModeSteps stiffest;
    w.for_each_contact([&](const auto& c) {
      stiffest.take_smaller(w.modes_of(c));
      if (c.overlap / c.r_min > worst) {
        worst = c.overlap / c.r_min;
        deepest = c.i;
        deepest_on_wall = c.wall >= 0;
      }
      const double sd = std::sqrt(c.r_eff * c.overlap);
      normal += FullModel::normal_slot::energy(c.params, c.overlap, sd);
      const double k_t = FullModel::tangential_slot::stiffness(c.params, sd);
      if (k_t > 0.0) tangential += 0.5 * c.spring_t * c.spring_t / k_t;
      wall_contacts += c.wall >= 0;
    });
    INFO("round " << round << ": largest overlap ratio " << worst << ", wall contacts " << wall_contacts);
    REQUIRE(wall_contacts > 0);
    const auto deepest_id = w.particles().get<field::Id>()[deepest];
    if (round == 0) {
      CHECK(deepest_id == 9001);
      CHECK(deepest_on_wall);
      CHECK(worst > 0.25);
    }
    double kinetic = 0.0, rotation = 0.0;
    const ParticleMasses masses = w.particle_masses();
    const auto& ps = w.particles();
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double vx = ps.get<field::VX>()[k], vy = ps.get<field::VY>()[k], omega = ps.get<field::Omega>()[k];
      kinetic += 0.5 * masses.mass(k) * (vx * vx + vy * vy);
      rotation += 0.5 * masses.inertia(k) * omega * omega;
    }
    const int threads_before = omp_get_max_threads();
    REQUIRE(stiffest.critical() < std::numeric_limits<double>::infinity());
    omp_set_num_threads(1);
    const EnergyReport one = w.energy();
    // Summed in blocks: round-off apart from the sums in one line, the same bits on any thread count.
    CHECK_THAT(one.elastic_normal, within_rel(normal, 1e-12));
    CHECK_THAT(one.elastic_tangential, within_rel(tangential, 1e-12));
    CHECK_THAT(one.kinetic_translation, within_rel(kinetic, 1e-12));
    CHECK_THAT(one.kinetic_rotation, within_rel(rotation, 1e-12));
    for (const int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      CHECK(w.max_overlap_ratio() == worst);
      CHECK(w.check_health(worst * 1.01) == worst);
      const ModeSteps modes = w.current_mode_steps();  // the stiffness monitor's
      CHECK(modes.normal == stiffest.normal);
      CHECK(modes.tangential == stiffest.tangential);
      CHECK(modes.rolling == stiffest.rolling);
      const EnergyReport e = w.energy();
      CHECK(e.elastic_normal == one.elastic_normal);
      CHECK(e.elastic_tangential == one.elastic_tangential);
      CHECK(e.kinetic_translation == one.kinetic_translation);
      CHECK(e.kinetic_rotation == one.kinetic_rotation);
      CHECK(e.gravity_potential == one.gravity_potential);
    }
    omp_set_num_threads(threads_before);
    if (round == 1) CHECK((tangential > 0.0 && kinetic > 0.0 && rotation > 0.0));
    CHECK_THROWS_WITH(w.check_health(worst * 0.99),
                      Catch::Contains("particle " + std::to_string(deepest_id) + " (") &&
                          Catch::Contains(deepest_on_wall ? "against wall 0 (floor)" : " and particle "));
    w.run(20);  // springs loaded; the deep grain is pushed back and a pair may be the deepest
  }
}

// World's diagnostics (core/engine/world/diagnostics.hpp): the health check, the energies and
// the stiffness monitor against every contact built whole, on any thread count; the contacts
// it reports against the particles' forces.
#include <catch2/catch.hpp>

#include <omp.h>

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <map>
#include <numbers>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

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

namespace {

/// 144 grains settling in a box with a bump in its floor under 50 g, reordered at every
/// rebuild, stepped `steps` times.
World<FullModel> settling_pile(int steps) {
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.3, 0.3);
  add_random_packing(w, 12, 12, 0.45e-3, 0.5e-3, 0.0, 0.0, 5, 0.93e-3);
  w.add_wall(Wall::polyline("box", {-0.5e-3, -0.5e-3, 5e-3, 10.7e-3, 10.7e-3},
                            {12e-3, -0.46e-3, -0.42e-3, -0.46e-3, 12e-3}, 0));
  w.set_gravity(0.0, -500.0);
  w.set_reorder_every(1);
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  w.run(steps);
  return w;
}

}  // namespace

TEST_CASE(
    "World::contacts reports every contact once, by ids, with the forces that add up to each particle's force, in "
    "the same order on any thread count",
    "[engine][omp]") {
  const int threads_before = omp_get_max_threads();
  omp_set_num_threads(1);
  const auto one = settling_pile(6000);
  omp_set_num_threads(3);
  const auto three = settling_pile(6000);
  omp_set_num_threads(threads_before);
  REQUIRE(one.statistics().reorders > 2);
  const std::vector<ContactRecord> c = one.contacts();
  const std::vector<ContactRecord> c3 = three.contacts();
  REQUIRE(c.size() == c3.size());
  for (std::size_t k = 0; k < c.size(); ++k) {
    CHECK(c[k].i == c3[k].i);
    CHECK(c[k].j == c3[k].j);
    CHECK(c[k].fn == c3[k].fn);
    CHECK(c[k].ft == c3[k].ft);
  }
  // Each particle's force is gravity's plus its contacts' (j receives fn n + ft t, i the opposite).
  const auto& p = one.particles();
  const ParticleMasses masses = one.particle_masses();
  std::map<std::int64_t, std::array<double, 2>> expected;
  double largest = 0.0;
  std::size_t walls = 0;
  std::map<std::int64_t, std::size_t> index;
  for (std::size_t k = 0; k < one.size(); ++k) {
    expected[p.get<field::Id>()[k]] = {0.0, -500.0 * masses.mass(k)};
    index[p.get<field::Id>()[k]] = k;
  }
  for (std::size_t k = 0; k < c.size(); ++k) {
    const ContactRecord& r = c[k];
    INFO("contact " << k << ": " << r.i << "-" << r.j);
    CHECK_THAT(std::hypot(r.nx, r.ny), within_rel(1.0, 1e-12));
    CHECK(r.overlap > 0.0);
    CHECK(r.fn >= 0.0);
    CHECK(std::abs(r.ft) <= 0.5 * r.fn * (1.0 + 1e-12));
    if (k > 0) CHECK(std::tie(c[k - 1].i, c[k - 1].j, c[k - 1].x) <= std::tie(r.i, r.j, r.x));
    // The point lies along n from i's centre, mid-overlap for a pair, on the wall for a wall.
    const std::size_t a = index.at(r.i);
    const double reach = p.get<field::Radius>()[a] - (r.with_wall() ? 1.0 : 0.5) * r.overlap;
    CHECK_THAT(r.x, within_abs(p.get<field::X>()[a] + reach * r.nx, 1e-15));
    CHECK_THAT(r.y, within_abs(p.get<field::Y>()[a] + reach * r.ny, 1e-15));
    const double fx = r.fn * r.nx - r.ft * r.ny, fy = r.fn * r.ny + r.ft * r.nx;
    largest = std::max(largest, r.fn);
    expected.at(r.i)[0] -= fx;
    expected.at(r.i)[1] -= fy;
    if (r.with_wall()) {
      ++walls;
      CHECK(r.wall() == 0);
    } else {
      CHECK(r.i < r.j);
      expected.at(r.j)[0] += fx;
      expected.at(r.j)[1] += fy;
    }
  }
  CHECK(walls >= 20);
  CHECK(c.size() > 200);
  for (std::size_t k = 0; k < one.size(); ++k) {
    const auto& f = expected.at(p.get<field::Id>()[k]);
    INFO("particle " << p.get<field::Id>()[k]);
    CHECK_THAT(p.get<field::FX>()[k], within_abs(f[0], 1e-12 * largest));
    CHECK_THAT(p.get<field::FY>()[k], within_abs(f[1], 1e-12 * largest));
  }
}

TEST_CASE("World::contacts says which contacts slide, and refuses forces that belong to another list", "[engine]") {
  // A sphere thrown along a floor slides (|ft| = mu fn) until its spin catches up; one that
  // lies still does not; a frictionless contact always slides. Each starts at the overlap
  // where Hertz's force carries its weight: 4/3 E* sqrt(r) d^1.5 = m g.
  const double r = 0.5e-3;
  const double e_star = quartz().young_modulus() / (2.0 * (1.0 - quartz().poisson * quartz().poisson));
  const double weight = 9.81 * quartz().density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double resting = std::pow(weight / (4.0 / 3.0 * e_star * std::sqrt(r)), 2.0 / 3.0);
  const auto on_floor = [&](double mu, double vx) {
    auto w = make_world<FullModel>(quartz(), mu, 0.0, 0.5, 0.5);
    w.add_particle(1, 0.0, r - resting, r, 0, vx, 0.0);
    w.add_wall(Wall::polyline("floor", {-2e-3, 5e-3}, {0.0, 0.0}, 0));
    w.set_gravity(0.0, -9.81);
    w.set_time_step(1e-8);
    w.initialise();
    w.run(2000);
    return w;
  };
  auto thrown = on_floor(0.5, 0.05);
  std::vector<ContactRecord> c = thrown.contacts();
  REQUIRE(c.size() == 1);
  CHECK(c[0].j == -1);
  CHECK(c[0].sliding);
  CHECK(c[0].ft > 0.0);  // on the floor, against the motion: t = (-n_y, n_x) = (1, 0) for n = (0, -1)
  CHECK_THAT(c[0].ft, within_rel(0.5 * c[0].fn, 1e-9));
  c = on_floor(0.5, 0.0).contacts();
  REQUIRE(c.size() == 1);
  CHECK_FALSE(c[0].sliding);
  c = on_floor(0.0, 0.0).contacts();
  REQUIRE(c.size() == 1);
  CHECK(c[0].sliding);
  CHECK(c[0].ft == 0.0);

  thrown.refresh_neighbours();
  CHECK_THROWS_AS(thrown.contacts(), std::logic_error);
  thrown.step();
  CHECK(thrown.contacts().size() == 1);
  auto fresh = make_world<FullModel>(quartz());
  fresh.add_particle(1, 0.0, 0.0, r, 0);
  CHECK_THROWS_AS(fresh.contacts(), std::logic_error);
}

// Walls (core/engine/wall.hpp, core/engine/world/wall_contacts.hpp): the elastic sums a wall
// keeps of its contacts, and a particle sliding across the joint of two segments.
#include <catch2/catch.hpp>

#include <cmath>
#include <utility>
#include <vector>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("A wall sums the elastic part of its contacts' normal forces and their stiffness", "[engine]") {
  // Two spheres pressed into a floor at different depths and moving into it (so the dashpot
  // adds to the wall's force but not to the elastic sum): Hertz, F = 4/3 E* sqrt(R) d^1.5 and
  // k = 2 E* sqrt(R d) with R the sphere's radius against a flat wall.
  auto w = make_world<FullModel>(quartz(), 0.5, 0.1, 0.3, 0.3);
  const double r = 0.5e-3, d1 = 2e-7, d2 = 5e-7;
  w.add_particle(1, 0.0, r - d1, r, 0, 0.0, -0.01);
  w.add_particle(2, 3e-3, r - d2, r, 0, 0.0, -0.02);
  w.add_wall(Wall::polyline("floor", {-2e-3, 5e-3}, {0.0, 0.0}, 0));
  w.add_wall(Wall::polyline("roof", {-2e-3, 5e-3}, {5e-3, 5e-3}, 0));
  w.set_time_step(1e-8);
  w.initialise();
  const double e_star = quartz().young_modulus() / (2.0 * (1.0 - quartz().poisson * quartz().poisson));
  const auto hertz = [&](double d) { return 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(d, 1.5); };
  const auto stiffness = [&](double d) { return 2.0 * e_star * std::sqrt(r * d); };
  const Wall& floor = w.walls()[0];
  CHECK_THAT(floor.elastic_normal_force, within_rel(hertz(d1) + hertz(d2), 1e-6));
  CHECK_THAT(floor.normal_stiffness, within_rel(stiffness(d1) + stiffness(d2), 1e-6));
  CHECK(-floor.fy > 1.01 * floor.elastic_normal_force);  // the dashpot pushes too
  CHECK(w.walls()[1].elastic_normal_force == 0.0);
  CHECK(w.walls()[1].normal_stiffness == 0.0);
}

TEST_CASE("A particle sliding across the joint of two wall segments feels no jump", "[engine]") {
  // A flat wall split at x = 0 into two segments, and a bent one (a peak at x = 0).
  const double r = 0.5e-3;
  auto normal_force_along = [&](std::vector<double> ys) {
    auto w = make_world<FrictionlessModel>(quartz(), 0.0, 0.0);
    w.add_particle(1, -0.3 * r, r - 1e-6, r, 0);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.0, 0.01}, std::move(ys), 0));
    w.set_time_step(1e-9);
    w.initialise();
    std::vector<double> f;
    for (int s = 0; s <= 60; ++s) {
      w.particles().get<field::X>()[0] = -0.3 * r + s * 0.01 * r;
      w.particles().get<field::Y>()[0] = r - 1e-6;
      w.particles().get<field::VX>()[0] = 0.0;
      w.particles().get<field::VY>()[0] = 0.0;
      w.step();
      f.push_back(std::hypot(w.walls()[0].fx, w.walls()[0].fy));
    }
    return f;
  };
  const auto flat = normal_force_along({0.0, 0.0, 0.0});
  for (std::size_t s = 1; s < flat.size(); ++s) CHECK_THAT(flat[s], within_rel(flat[0], 1e-6));
  // Over a blunt peak the force changes smoothly: no step bigger than a few per cent.
  const auto peak = normal_force_along({-2e-5, 0.0, -2e-5});
  for (std::size_t s = 1; s < peak.size(); ++s) CHECK_THAT(peak[s], within_abs(peak[s - 1], 0.05 * flat[0]));
}

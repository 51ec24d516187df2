// World's integration conserves what it must: momentum without walls and gravity, energy
// without damping or friction.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("Without walls and gravity, linear and angular momentum are conserved", "[engine]") {
  auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.5, 0.5);
  add_random_packing(w, 12, 12, 0.4995e-3, 0.5e-3, 0.2, 200.0, 11, 0.9995e-3);
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  auto momentum = [&] {
    const auto& s = w.particles();
    std::array<double, 3> p{0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < w.size(); ++k) {
      const MassProperties mp = mass_properties(MassModel::sphere, s.get<field::Radius>()[k], quartz().density);
      const double vx = s.get<field::VX>()[k], vy = s.get<field::VY>()[k];
      p[0] += mp.mass * vx;
      p[1] += mp.mass * vy;
      p[2] += mp.mass * (s.get<field::X>()[k] * vy - s.get<field::Y>()[k] * vx) + s.get<field::Omega>()[k] * mp.inertia;
    }
    return p;
  };
  const auto before = momentum();
  const double scale = std::abs(before[0]) + std::abs(before[1]) + 1e-12;
  w.run(5000);
  const auto after = momentum();
  REQUIRE(w.neighbours().size() > 100);
  CHECK_THAT(after[0], within_abs(before[0], 1e-12 * scale));
  CHECK_THAT(after[1], within_abs(before[1], 1e-12 * scale));
  CHECK_THAT(after[2], within_abs(before[2], 1e-9 * std::abs(before[2]) + 1e-18));
}

TEST_CASE("Without damping or friction, energy is conserved over 10^5 steps within 0.01 %", "[engine]") {
  auto w = make_world<FrictionlessModel>(quartz(), 0.0, 0.0);
  add_random_packing(w, 8, 8, 0.3e-3, 0.45e-3, 0.5, 0.0, 5, 1e-3);
  const double side = 8e-3;
  w.add_wall(
      Wall::polyline("box", {-0.6e-3, side, side, -0.6e-3, -0.6e-3}, {-0.6e-3, -0.6e-3, side, side, -0.6e-3}, 0));
  w.set_time_step(0.05 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  const double e0 = w.energy().total();
  double worst = 0.0;
  for (int s = 0; s < 100; ++s) {
    w.run(1000);
    worst = std::max(worst, std::abs(w.energy().total() - e0) / e0);
  }
  INFO("largest relative energy error " << worst << " over " << w.steps() << " steps; wall contacts now "
                                        << w.wall_contacts().size());
  CHECK(worst < 1e-4);
}

// Critical time steps (core/engine/time_step.hpp): the damped closed form, and the stability
// limits of a resting contact in its normal and its tangential mode.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("The damped critical step is the stability limit of a resting contact", "[engine][stability]") {
  // The closed form first: 2/omega undamped, 2 (sqrt 2 - 1)/omega at zeta = 1.
  CHECK_THAT(detail::damped_critical_step(4.0, 0.0, 1.0), within_rel(1.0, 1e-12));
  CHECK_THAT(detail::damped_critical_step(1.0, 2.0, 1.0), within_rel(2.0 * (std::sqrt(2.0) - 1.0), 1e-12));
  // Then the engine: a grain resting on a floor under gravity, pushed 1 % deeper than its
  // equilibrium overlap, run at 0.9 and 1.1 of the critical step its contact reports. Below
  // the limit the disturbance stays within the discrete orbit's bound (2.3 times the push at
  // 0.9 undamped) or dies away; above it, it grows until the grain bounces.
  const double r = 0.5e-3, g = 9.81;
  for (const double zeta : {0.0, 0.5, 1.0}) {
    auto disturbance = [&](double fraction) {
      auto w = make_world<FrictionlessModel>(quartz(), 0.0, 0.0, zeta, 0.0);
      const PairParams p = w.pair_table()(0, 0);
      const double m = mass_properties(MassModel::sphere, r, quartz().density).mass;
      const double d0 = hertz_overlap_at_force(m * g, p.e_star, r);
      const double push = 0.01 * d0;
      w.add_particle(1, 0.0, r - d0 - push, r, 0);
      w.add_wall(Wall::polyline("floor", {-0.01, 0.01}, {0.0, 0.0}, 0));
      w.set_gravity(0.0, -g);
      w.set_time_step(1e-12);
      w.initialise();
      w.set_time_step(fraction * w.current_mode_steps().normal);
      double worst = 0.0;
      for (int s = 0; s < 400; ++s) {
        w.step();
        if (s >= 200) worst = std::max(worst, std::abs(r - w.particles().get<field::Y>()[0] - d0));
      }
      return worst / push;
    };
    INFO("zeta = " << zeta);
    CHECK(disturbance(0.9) < 2.5);
    CHECK(disturbance(1.1) > 20.0);
  }
}

TEST_CASE("A stuck contact limits the step near 1.07 sqrt(m/k_t), not 2 sqrt(m/k_t)", "[engine][stability]") {
  // A sphere resting on a floor with friction high enough to stay stuck, nudged sideways: the
  // tangential spring then drives the centre and the spin together (inverse mass 3.5/m).
  // Friction 10 keeps it stuck while the force grows.
  // Undamped, at 0.9 of the tangential critical step the nudge stays bounded; at 1.1 it grows
  // until the contact slides. The undamped normal mode is stable at both (its limit is higher).
  const double r = 0.5e-3, g = 9.81, nudge = 1e-6;  // m/s: far below what slides at friction 10
  auto excursion = [&](double fraction) {
    auto w = make_world<NoRollingModel>(quartz(), 10.0, 0.0, 0.0, 0.0);
    const PairParams p = w.pair_table()(0, 0);
    const double m = mass_properties(MassModel::sphere, r, quartz().density).mass;
    const double d0 = hertz_overlap_at_force(m * g, p.e_star, r);
    w.add_particle(1, 0.0, r - d0, r, 0, nudge, 0.0, 0.0);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.01}, {0.0, 0.0}, 0));
    w.set_gravity(0.0, -g);
    w.set_time_step(1e-12);
    w.initialise();
    const ModeSteps modes = w.current_mode_steps();
    REQUIRE(modes.tangential < modes.normal);
    const double k_t = MindlinTangential::stiffness(p, std::sqrt(r * d0));
    CHECK_THAT(modes.tangential, within_rel(2.0 / std::sqrt(3.5 * k_t / m), 0.01));
    w.set_time_step(fraction * modes.tangential);
    const double omega = std::sqrt(3.5 * k_t / m);
    double worst = 0.0;
    for (int s = 0; s < 400; ++s) {
      w.step();
      if (s >= 200) worst = std::max(worst, std::abs(w.walls()[0].fx));
    }
    // The tangential force, in units of the continuous oscillation's amplitude (the sphere may
    // also roll freely, which moves its centre but loads no spring).
    return worst / (k_t * nudge / omega);
  };
  CHECK(excursion(0.9) < 3.0);
  CHECK(excursion(1.1) > 20.0);
}

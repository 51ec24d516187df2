// The precision policies (core/engine/precision.hpp): on stiff grains far from the origin the
// mixed policy agrees with double, where an all-float state fails.
#include <catch2/catch.hpp>

#include <cmath>

#include "closeness.hpp"
#include "impact.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

namespace {

/// A sphere striking a flat frictional wall at 45 degrees, centred on (origin, origin): its
/// velocities and spin after it leaves (rebound of the normal and tangential motion).
struct Rebound {
  double vx = 0.0, vy = 0.0, omega = 0.0;
  int contact_steps = 0;
};

template <class Precision>
Rebound oblique_rebound(double origin, double speed) {
  const double radius = 0.5e-3;
  auto w = make_world<FullModel, Precision>(quartz(), 0.3, 0.1, 0.3, 0.3);
  const double v = speed / std::sqrt(2.0);
  const double dt = 2e-8;
  w.add_particle(1, origin, origin + radius + 5.0 * v * dt, radius, 0, v, -v);
  w.add_wall(Wall::polyline("floor", {origin - 4 * radius, origin + 4 * radius}, {origin, origin}, 0));
  w.set_time_step(dt);
  w.set_skin(0.5 * radius);
  Rebound r;
  bool touched = false;
  for (int s = 0; s < 200000; ++s) {
    w.step();
    const bool touching = !w.wall_contacts().empty();
    r.contact_steps += touching;
    touched = touched || touching;
    if (touched && !touching) break;
  }
  r.vx = w.particles().template get<field::VX>()[0];
  r.vy = w.particles().template get<field::VY>()[0];
  r.omega = w.particles().template get<field::Omega>()[0];
  return r;
}

}  // namespace

TEST_CASE("On stiff grains at 0.1 m, the mixed policy agrees with double; an all-float state fails",
          "[engine][precision]") {
  // Quartz spheres of 0.5 mm meeting at 0.1 m/s: the largest overlap is about 1.5e-7 m, where a
  // float coordinate near 0.1 m resolves 7.5e-9 m. 100 steps per contact, as a real run takes.
  // Mixed agrees with double within 1e-6 relative (1e-7 for all but the peak force); a float
  // state loses the steps of 2e-9 m each sphere takes: two spheres never meet, and one on a
  // wall rebounds with 0.70 instead of 0.42.
  const double origin = 0.1, radius = 0.5e-3, speed = 0.1, zeta = 0.3, per_contact = 100.0;
  for (const bool wall : {false, true}) {
    const Impact d =
        simulate_impact<FrictionlessModel, DoublePrecision>(quartz(), radius, speed, wall, zeta, origin, per_contact);
    const Impact m =
        simulate_impact<FrictionlessModel, MixedPrecision>(quartz(), radius, speed, wall, zeta, origin, per_contact);
    const Impact f =
        simulate_impact<FrictionlessModel, FloatPrecision>(quartz(), radius, speed, wall, zeta, origin, per_contact);
    INFO((wall ? "on a wall" : "two spheres")
         << ": restitution double " << d.restitution << ", mixed " << m.restitution << ", float " << f.restitution
         << "; largest overlap double " << d.max_overlap << " m, mixed " << m.max_overlap << " m, float "
         << f.max_overlap << " m");
    CHECK(d.max_overlap > 1e-7);
    CHECK_THAT(m.restitution, within_rel(d.restitution, 1e-6));
    CHECK_THAT(m.max_overlap, within_rel(d.max_overlap, 1e-6));
    CHECK_THAT(m.duration, within_rel(d.duration, 1e-6));
    CHECK_THAT(m.max_force, within_rel(d.max_force, 1e-6));
    // Float positions: the steps of 1e-8 m are rounded to whole units of 7.5e-9 m.
    CHECK(std::abs(f.restitution - d.restitution) > 0.05);
  }
  SECTION("an oblique impact with friction and rolling resistance leaves with the same spin") {
    const Rebound d = oblique_rebound<DoublePrecision>(origin, speed);
    const Rebound m = oblique_rebound<MixedPrecision>(origin, speed);
    INFO("double: vx " << d.vx << ", vy " << d.vy << ", omega " << d.omega << " in " << d.contact_steps
                       << " steps; mixed: vx " << m.vx << ", vy " << m.vy << ", omega " << m.omega);
    CHECK(d.omega != 0.0);
    CHECK_THAT(m.vx, within_rel(d.vx, 1e-6));
    CHECK_THAT(m.vy, within_rel(d.vy, 1e-6));
    CHECK_THAT(m.omega, within_rel(d.omega, 1e-6));
  }
}

// The Hertz normal law (kernels/hertz_normal.hpp) against the analytic head-on impact of two
// spheres and of a sphere on a wall: duration, largest overlap and force, and the restitution
// of an undamped contact.
#include <catch2/catch.hpp>

#include "closeness.hpp"
#include "impact.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("A head-on Hertz impact matches the analytic duration, overlap and force within 1 %", "[kernels]") {
  const auto material = GENERATE(quartz(), rubbery());
  const double speed = GENERATE(0.05, 1.0);
  const bool wall = GENERATE(false, true);
  const double radius = 0.5e-3;
  const MassProperties mp = mass_properties(MassModel::sphere, radius, material.density);
  const double e_star = make_pair_params(material, material, 0, 0).e_star;
  const Impact expected =
      wall ? hertz_impact(speed, mp.mass, e_star, radius) : hertz_impact(speed, 0.5 * mp.mass, e_star, 0.5 * radius);
  const Impact got = simulate_impact<FullModel>(material, radius, speed, wall);
  INFO("G = " << material.shear_modulus << " Pa, v = " << speed << " m/s, " << (wall ? "on a wall" : "two spheres"));
  CHECK_THAT(got.duration, within_rel(expected.duration, 0.01));
  CHECK_THAT(got.max_overlap, within_rel(expected.max_overlap, 0.01));
  CHECK_THAT(got.max_force, within_rel(expected.max_force, 0.01));
  SECTION("without damping the restitution is 1 within 0.5 %") { CHECK_THAT(got.restitution, within_abs(1.0, 0.005)); }
}

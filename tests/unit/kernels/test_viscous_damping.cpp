// The viscous dashpots (kernels/viscous_damping.hpp): the restitution against the damping ratio,
// a restitution coefficient converted to a damping ratio, and a dashpot that never pulls.
#include <catch2/catch.hpp>

#include <cmath>

#include "closeness.hpp"
#include "impact.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("The restitution falls monotonically as the damping ratio grows", "[kernels]") {
  const double radius = 0.5e-3;
  double previous = 1.0 + 1e-9;
  for (const double zeta : {0.0, 0.05, 0.1, 0.2, 0.4, 0.7}) {
    const double e = simulate_impact<FrictionlessModel>(quartz(), radius, 0.5, true, zeta).restitution;
    INFO("zeta = " << zeta << ", e = " << e);
    CHECK(e < previous);
    CHECK(e >= 0.0);
    previous = e;
  }
}

TEST_CASE("A restitution coefficient converted to a damping ratio is returned by an impact within 1 %", "[kernels]") {
  const double target = GENERATE(0.1, 0.3, 0.5, 0.8, 0.95);
  const double speed = GENERATE(0.05, 2.0);
  const double zeta = damping_ratio_for_restitution(target);
  const double e = simulate_impact<FrictionlessModel>(quartz(), 0.5e-3, speed, false, zeta).restitution;
  INFO("requested e = " << target << ", zeta = " << zeta << ", measured e = " << e << " at " << speed << " m/s");
  CHECK_THAT(e, within_rel(target, 0.01));
  SECTION("Tsuji's relation, by contrast, misses it for a Hertz contact") {
    if (target == 0.5)
      CHECK(
          simulate_impact<FrictionlessModel>(quartz(), 0.5e-3, speed, false, tsuji_damping_ratio(target)).restitution >
          0.53);
  }
}

TEST_CASE("A critically damped contact never pulls", "[kernels]") {
  const PairParams p = make_pair_params(quartz(), quartz(), 0.5, 0.1);
  FullModel model;
  model.damping = {1.0, 1.0};
  ContactKinematics<double> c{};
  c.overlap = 1e-7;
  c.r_eff = 2.5e-4;
  c.sqrt_rd = std::sqrt(c.r_eff * c.overlap);
  c.m_eff = 1e-7;
  c.v_n = 10.0;  // separating fast: the dashpot alone would pull
  double st = 0.0, sr = 0.0;
  const ContactForce<double> f = model.evaluate(p, c, true, 1e-8, st, sr);
  CHECK(f.f_n == 0.0);
  CHECK(f.f_t == 0.0);
  CHECK(f.m_roll == 0.0);
}

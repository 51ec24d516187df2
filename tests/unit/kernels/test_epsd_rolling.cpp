// The elastic-plastic spring-dashpot rolling resistance (kernels/epsd_rolling.hpp): its limit
// and stiffness, and a disk rolling on a flat wall with and without it.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("The rolling moment is limited to mu_r R* F_n and resists relative rolling", "[kernels]") {
  const double mu_r = 0.2;
  const PairParams p = make_pair_params(quartz(), quartz(), 0.5, mu_r);
  ContactKinematics<double> c{};
  c.overlap = 2e-7;
  c.r_eff = 2.5e-4;
  c.sqrt_rd = std::sqrt(c.r_eff * c.overlap);
  c.m_eff = 1e-6;
  c.i_roll = 1e-14;
  const double f_n = HertzNormal::force(p, c.overlap, c.sqrt_rd);
  FullModel model;
  double st = 0.0, sr = 0.0;
  c.omega_rel = 50.0;
  double m = 0.0;
  for (int s = 0; s < 5000; ++s) m = model.evaluate(p, c, true, 1e-7, st, sr).m_roll;
  CHECK(m < 0.0);
  CHECK_THAT(std::abs(m), within_rel(mu_r * c.r_eff * f_n, 1e-12));
  SECTION("elastic below the limit: M = -k_r theta, k_r = 2.25 k_n mu_r^2 R*^2") {
    double s2 = 0.0;
    c.omega_rel = 1e-3;
    const double mm = model.evaluate(p, c, true, 1e-7, st, s2).m_roll;
    const double k_r = 2.25 * (2.0 * p.e_star * c.sqrt_rd) * mu_r * mu_r * c.r_eff * c.r_eff;
    CHECK_THAT(mm, within_rel(-k_r * 1e-3 * 1e-7, 1e-12));
  }
}

TEST_CASE("A disk rolling on a flat wall stops with rolling resistance and keeps rolling without it", "[kernels]") {
  const double r = 0.5e-3, v0 = 0.01;
  auto roll = [&](auto world) {
    world.add_particle(1, 0.0, r - 1e-8, r, 0, v0, 0.0, -v0 / r);
    world.add_wall(Wall::polyline("floor", {-0.1, 0.1}, {0.0, 0.0}, 0));
    world.set_gravity(0.0, -9.81);
    world.set_skin(0.2 * r);
    world.set_time_step(0.2 * world.mode_steps_at_force(world.estimated_working_force()).critical());
    const auto steps = static_cast<std::int64_t>(0.05 / world.time_step());
    world.run(steps);
    return world.particles().template get<field::VX>()[0];
  };
  const double with = roll(make_world<FullModel>(quartz(), 0.5, 0.3, 0.3, 0.3));
  const double without = roll(make_world<NoRollingModel>(quartz(), 0.5, 0.0, 0.3, 0.3));
  INFO("speed after 0.05 s: with rolling resistance " << with << " m/s, without " << without << " m/s");
  CHECK(std::abs(with) < 1e-4 * v0);
  CHECK(without > 0.9 * v0);
}

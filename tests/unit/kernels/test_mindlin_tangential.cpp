// The Mindlin tangential law (kernels/mindlin_tangential.hpp): the stiffness of a sticking
// contact, the Coulomb cap of a sliding one, and a contact that opens.
#include <catch2/catch.hpp>

#include <cmath>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("A sticking contact follows the Mindlin stiffness; a sliding one is capped at mu F_n", "[kernels]") {
  const PairParams p = make_pair_params(quartz(), quartz(), 0.5, 0.0);
  ContactKinematics<double> c{};
  c.overlap = 2e-7;
  c.r_eff = 2.5e-4;
  c.sqrt_rd = std::sqrt(c.r_eff * c.overlap);
  c.m_eff = 1e-6;
  const double f_n = HertzNormal::force(p, c.overlap, c.sqrt_rd);
  const double k_t = 8.0 * p.g_star * c.sqrt_rd;
  NoRollingModel model;  // undamped
  const double dt = 1e-8;
  double spring = 0.0, unused = 0.0;
  SECTION("sticking: F_t = -k_t * displacement, k_t = 8 G* sqrt(R* d)") {
    c.v_t = 1e-3;
    double f_t = 0.0;
    for (int s = 0; s < 10; ++s) f_t = model.evaluate(p, c, true, dt, spring, unused).f_t;
    const double displacement = 10 * c.v_t * dt;
    REQUIRE(std::abs(f_t) < p.sliding * f_n);
    CHECK_THAT(f_t, within_rel(-k_t * displacement, 1e-12));
  }
  SECTION("sliding: |F_t| = mu F_n, opposing the slip, and the spring sits on the cap") {
    c.v_t = -1.0;
    double f_t = 0.0;
    for (int s = 0; s < 1000; ++s) f_t = model.evaluate(p, c, true, dt, spring, unused).f_t;
    CHECK_THAT(f_t, within_rel(p.sliding * f_n, 1e-12));
    CHECK_THAT(spring, within_rel(p.sliding * f_n, 1e-12));
  }
  SECTION("a contact that opens drops its spring") {
    c.v_t = 1e-3;
    model.evaluate(p, c, true, dt, spring, unused);
    REQUIRE(spring != 0.0);
    model.evaluate(p, c, false, dt, spring, unused);
    CHECK(spring == 0.0);
  }
}

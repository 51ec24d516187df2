// Contact laws against analytic solutions: Hertz impact, restitution, Mindlin stiffness and the
// Coulomb cap, rolling resistance.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// What a head-on impact measured: duration, largest overlap and force, restitution.
struct Impact {
  double duration = 0.0, max_overlap = 0.0, max_force = 0.0, restitution = 0.0;
};

/// The analytic Hertz impact at relative speed v (Johnson 1985, section 11.4):
/// d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) d_max^(3/2),
/// t_c = 2 (d_max / v) int_0^1 dx / sqrt(1 - x^(5/2)) = 2.94324 d_max / v.
Impact hertz_impact(double v, double m_eff, double e_star, double r_eff) {
  Impact a;
  a.max_overlap = std::pow(15.0 * m_eff * v * v / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
  a.max_force = 4.0 / 3.0 * e_star * std::sqrt(r_eff) * std::pow(a.max_overlap, 1.5);
  a.duration = 2.0 * 1.4716178 * a.max_overlap / v;  // 1.4716178 = (2/5) B(2/5, 1/2)
  a.restitution = 1.0;
  return a;
}

/// Two equal spheres approaching head-on at relative speed v (or one sphere onto a flat wall),
/// integrated with dt = t_c / steps_per_contact, centred on (origin, origin).
template <class Model, class Precision = DoublePrecision>
Impact simulate_impact(const ElasticMaterial& m, double radius, double v, bool against_wall, double zeta = 0.0,
                       double origin = 0.0, double steps_per_contact = 2000.0) {
  auto w = make_world<Model, Precision>(m, 0.5, 0.1, zeta, zeta);
  const MassProperties mp = mass_properties(MassModel::sphere, radius, m.density);
  const double e_star = make_pair_params(m, m, 0, 0).e_star;
  const Impact expected =
      against_wall ? hertz_impact(v, mp.mass, e_star, radius) : hertz_impact(v, 0.5 * mp.mass, e_star, 0.5 * radius);
  const double dt = expected.duration / steps_per_contact;
  const double gap = 20.0 * v * dt;
  const double o = origin;
  if (against_wall) {
    w.add_particle(1, o, o + radius + gap, radius, 0, 0.0, -v);
    w.add_wall(Wall::polyline("floor", {o - 2 * radius, o + 2 * radius}, {o, o}, 0));
  } else {
    w.add_particle(1, o - radius - 0.5 * gap, o, radius, 0, 0.5 * v, 0.0);
    w.add_particle(2, o + radius + 0.5 * gap, o, radius, 0, -0.5 * v, 0.0);
  }
  w.set_time_step(dt);
  w.set_skin(0.5 * radius);
  Impact got;
  bool started = false;
  double t_start = 0.0;
  for (int s = 0; s < 100000; ++s) {
    w.step();
    const auto x = w.particles().template get<field::X>();
    const auto y = w.particles().template get<field::Y>();
    const double overlap = against_wall ? radius - (y[0] - o) : 2.0 * radius - std::abs(x[1] - x[0]);
    if (overlap > 0.0 && !started) {
      started = true;
      t_start = w.time() - dt * overlap / (overlap + std::abs(overlap - v * dt));  // linear interpolation
    }
    if (started) {
      got.max_overlap = std::max(got.max_overlap, overlap);
      const double f = against_wall ? w.walls()[0].fy * -1.0 : std::abs(w.particles().template get<field::FX>()[0]);
      got.max_force = std::max(got.max_force, std::abs(f));
      if (overlap <= 0.0) {
        const double t_end = w.time() + dt * overlap / v;  // back to the moment of separation
        got.duration = t_end - t_start;
        break;
      }
    }
  }
  const auto vx = w.particles().template get<field::VX>();
  const auto vy = w.particles().template get<field::VY>();
  got.restitution = against_wall ? vy[0] / v : (vx[1] - vx[0]) / v;
  return got;
}

}  // namespace

TEST_CASE("A head-on Hertz impact matches the analytic duration, overlap and force within 1 %", "[contact][hertz]") {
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
  CHECK_THAT(got.duration, WithinRel(expected.duration, 0.01));
  CHECK_THAT(got.max_overlap, WithinRel(expected.max_overlap, 0.01));
  CHECK_THAT(got.max_force, WithinRel(expected.max_force, 0.01));
  SECTION("without damping the restitution is 1 within 0.5 %") { CHECK_THAT(got.restitution, WithinAbs(1.0, 0.005)); }
}

TEST_CASE("The restitution falls monotonically as the damping ratio grows", "[contact][damping]") {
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

TEST_CASE("A restitution coefficient converted to a damping ratio is returned by an impact within 1 %",
          "[contact][damping]") {
  const double target = GENERATE(0.1, 0.3, 0.5, 0.8, 0.95);
  const double speed = GENERATE(0.05, 2.0);
  const double zeta = damping_ratio_for_restitution(target);
  const double e = simulate_impact<FrictionlessModel>(quartz(), 0.5e-3, speed, false, zeta).restitution;
  INFO("requested e = " << target << ", zeta = " << zeta << ", measured e = " << e << " at " << speed << " m/s");
  CHECK_THAT(e, WithinRel(target, 0.01));
  SECTION("Tsuji's relation, by contrast, misses it for a Hertz contact") {
    if (target == 0.5)
      CHECK(
          simulate_impact<FrictionlessModel>(quartz(), 0.5e-3, speed, false, tsuji_damping_ratio(target)).restitution >
          0.53);
  }
}

TEST_CASE("A critically damped contact never pulls", "[contact][damping]") {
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

TEST_CASE("A sticking contact follows the Mindlin stiffness; a sliding one is capped at mu F_n",
          "[contact][tangential]") {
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
    CHECK_THAT(f_t, WithinRel(-k_t * displacement, 1e-12));
  }
  SECTION("sliding: |F_t| = mu F_n, opposing the slip, and the spring sits on the cap") {
    c.v_t = -1.0;
    double f_t = 0.0;
    for (int s = 0; s < 1000; ++s) f_t = model.evaluate(p, c, true, dt, spring, unused).f_t;
    CHECK_THAT(f_t, WithinRel(p.sliding * f_n, 1e-12));
    CHECK_THAT(spring, WithinRel(p.sliding * f_n, 1e-12));
  }
  SECTION("a contact that opens drops its spring") {
    c.v_t = 1e-3;
    model.evaluate(p, c, true, dt, spring, unused);
    REQUIRE(spring != 0.0);
    model.evaluate(p, c, false, dt, spring, unused);
    CHECK(spring == 0.0);
  }
}

TEST_CASE("The rolling moment is limited to mu_r R* F_n and resists relative rolling", "[contact][rolling]") {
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
  CHECK_THAT(std::abs(m), WithinRel(mu_r * c.r_eff * f_n, 1e-12));
  SECTION("elastic below the limit: M = -k_r theta, k_r = 2.25 k_n mu_r^2 R*^2") {
    double s2 = 0.0;
    c.omega_rel = 1e-3;
    const double mm = model.evaluate(p, c, true, 1e-7, st, s2).m_roll;
    const double k_r = 2.25 * (2.0 * p.e_star * c.sqrt_rd) * mu_r * mu_r * c.r_eff * c.r_eff;
    CHECK_THAT(mm, WithinRel(-k_r * 1e-3 * 1e-7, 1e-12));
  }
}

TEST_CASE("A disk rolling on a flat wall stops with rolling resistance and keeps rolling without it",
          "[contact][rolling]") {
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
          "[contact][precision]") {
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
    CHECK_THAT(m.restitution, WithinRel(d.restitution, 1e-6));
    CHECK_THAT(m.max_overlap, WithinRel(d.max_overlap, 1e-6));
    CHECK_THAT(m.duration, WithinRel(d.duration, 1e-6));
    CHECK_THAT(m.max_force, WithinRel(d.max_force, 1e-6));
    // Float positions: the steps of 1e-8 m are rounded to whole units of 7.5e-9 m.
    CHECK(std::abs(f.restitution - d.restitution) > 0.05);
  }
  SECTION("an oblique impact with friction and rolling resistance leaves with the same spin") {
    const Rebound d = oblique_rebound<DoublePrecision>(origin, speed);
    const Rebound m = oblique_rebound<MixedPrecision>(origin, speed);
    INFO("double: vx " << d.vx << ", vy " << d.vy << ", omega " << d.omega << " in " << d.contact_steps
                       << " steps; mixed: vx " << m.vx << ", vy " << m.vy << ", omega " << m.omega);
    CHECK(d.omega != 0.0);
    CHECK_THAT(m.vx, WithinRel(d.vx, 1e-6));
    CHECK_THAT(m.vy, WithinRel(d.vy, 1e-6));
    CHECK_THAT(m.omega, WithinRel(d.omega, 1e-6));
  }
}

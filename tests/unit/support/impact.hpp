// Head-on impacts the contact tests run: two equal spheres, or one onto a flat wall, against the
// analytic Hertz impact (duration, largest overlap and force, restitution).
#pragma once

#include <algorithm>
#include <cmath>

#include <interphase/interphase.hpp>

#include "worlds.hpp"

namespace interphase::testing {

/// What a head-on impact measured: duration, largest overlap and force, restitution.
struct Impact {
  double duration = 0.0, max_overlap = 0.0, max_force = 0.0, restitution = 0.0;
};

/// The analytic Hertz impact at relative speed v (Johnson 1985, section 11.4):
/// d_max = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5), F_max = 4/3 E* sqrt(R*) d_max^(3/2),
/// t_c = 2 (d_max / v) int_0^1 dx / sqrt(1 - x^(5/2)) = 2.94324 d_max / v.
inline Impact hertz_impact(double v, double m_eff, double e_star, double r_eff) {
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

}  // namespace interphase::testing

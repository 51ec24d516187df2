// Critical time steps of a contact's normal, tangential-rotational and rolling modes (with
// their dashpots), the Hertz overlap at a given force, the Rayleigh estimate reported beside
// them, and the one plan every kind of run takes its time step from.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

namespace interphase {

/// One body of a contact as the time-step estimate sees it; a wall has zero inverse mass and
/// inertia. `lever` is the distance from the centre to the contact point.
struct ContactBody {
  double inv_mass = 0.0;
  double inv_inertia = 0.0;
  double lever = 0.0;
};

/// Dashpot coefficient of each mode of a contact: normal and tangential in N s/m, rolling in
/// N m s/rad; zero for an undamped mode.
struct ModeDashpots {
  double normal = 0.0;
  double tangential = 0.0;
  double rolling = 0.0;
};

/// The stability limit of the engine's integrator for each oscillation a contact adds.
struct ModeSteps {
  double normal = std::numeric_limits<double>::infinity();
  double tangential = std::numeric_limits<double>::infinity();  ///< stuck contact: translation + rotation
  double rolling = std::numeric_limits<double>::infinity();
  [[nodiscard]] double critical() const noexcept { return std::min({normal, tangential, rolling}); }
  /// Each mode's step becomes the smaller of its own and `other`'s.
  void take_smaller(const ModeSteps& other) noexcept {
    normal = std::min(normal, other.normal);
    tangential = std::min(tangential, other.tangential);
    rolling = std::min(rolling, other.rolling);
  }
};

namespace detail {
/// The critical step of one mode x'' = -k lambda x - c lambda x' (lambda: the mode's inverse
/// mass) under velocity Verlet with the dashpot fed the half-step velocity, as World::step
/// does. Its amplification matrix has determinant 1 - 2 zeta h and trace 2 - h^2 - 2 zeta h
/// (h = omega dt, omega^2 = k lambda, zeta = c lambda / (2 omega)); the Jury conditions give
///   dt_crit = (2 / omega) (sqrt(1 + zeta^2) - zeta),
/// 2/omega undamped, 0.414 of it at zeta = 1 (the paper's damping ratio).
inline double damped_critical_step(double k, double c, double lambda) noexcept {
  const double omega_squared = k * lambda;
  if (!(omega_squared > 0.0)) return std::numeric_limits<double>::infinity();
  const double omega = std::sqrt(omega_squared);
  const double zeta = 0.5 * c * lambda / omega;
  return 2.0 / omega * (std::sqrt(1.0 + zeta * zeta) - zeta);
}
}  // namespace detail

/// Modes of a contact with stiffnesses k_n, k_t (N/m) and k_r (N m/rad), and dashpots c:
///   normal      lambda = 1/m_i + 1/m_j
///   tangential  lambda = 1/m_i + 1/m_j + a_i^2/I_i + a_j^2/I_j   (a stuck contact moves the
///               centres and turns the grains: 3.5/m for a sphere on a wall, so that mode limits
///               the step near 1.07 sqrt(m/k_t) rather than 2 sqrt(m/k_t) when undamped)
///   rolling     lambda = 1/I_i + 1/I_j
/// A dashpot set as 2 zeta sqrt(m* k) damps the tangential mode more than zeta, because that
/// mode's inertia is smaller than m*: zeta sqrt(3.5) = 1.87 zeta for a sphere on a wall, which
/// brings its critical step to 0.25 of 2/omega at zeta = 1.
inline ModeSteps contact_mode_steps(double k_n, double k_t, double k_r, const ContactBody& i, const ContactBody& j,
                                    const ModeDashpots& c = {}) noexcept {
  ModeSteps s;
  s.normal = detail::damped_critical_step(k_n, c.normal, i.inv_mass + j.inv_mass);
  s.tangential = detail::damped_critical_step(
      k_t, c.tangential,
      i.inv_mass + j.inv_mass + i.lever * i.lever * i.inv_inertia + j.lever * j.lever * j.inv_inertia);
  s.rolling = detail::damped_critical_step(k_r, c.rolling, i.inv_inertia + j.inv_inertia);
  return s;
}

/// The Hertz overlap that carries force F: d = (3 F / (4 E* sqrt(R*)))^(2/3).
inline double hertz_overlap_at_force(double force, double e_star, double r_eff) noexcept {
  return std::cbrt(std::pow(3.0 * force / (4.0 * e_star * std::sqrt(r_eff)), 2.0));
}

/// The largest Hertz overlap of a head-on impact at relative speed v:
/// d = (15 m* v^2 / (16 E* sqrt(R*)))^(2/5) (Johnson 1985, Eq. 11.24).
inline double hertz_impact_overlap(double speed, double m_eff, double e_star, double r_eff) noexcept {
  return std::pow(15.0 * m_eff * speed * speed / (16.0 * e_star * std::sqrt(r_eff)), 0.4);
}

/// Rayleigh wave time step pi r sqrt(rho/G) / (0.1631 nu + 0.8766), reported beside the
/// stiffness-based step (it is far more conservative for lightly loaded Hertz contacts).
inline double rayleigh_time_step(double radius, double density, double shear_modulus, double poisson) noexcept {
  return std::numbers::pi * radius * std::sqrt(density / shear_modulus) / (0.1631 * poisson + 0.8766);
}

/// How a run's time step was chosen, for its summary.
struct TimeStepPlan {
  double dt = 0.0;             ///< s
  double working_force = 0.0;  ///< N: the contact force the critical step is planned at
  ModeSteps at_working_force;  ///< the critical steps of a contact carrying it, s
  double rayleigh = 0.0;       ///< the Rayleigh step of the smallest particle, s
  double reference = 0.0;      ///< the step `safety` multiplies: the critical step (or the fallback below), s
  bool automatic = true;       ///< false when the scene gave dt itself
};

/// The time step of `w`, set on it: `given` if the scene states one, else `safety` times the
/// critical step of the stiffest contact carrying `working_force` (all modes, dashpots
/// included: World::mode_steps_at_force). Where nothing can touch (no particles, or no
/// stiffness) any step is stable: the Rayleigh step, or 1 us without particles, is taken.
template <class World>
TimeStepPlan plan_time_step(World& w, double safety, double working_force, std::optional<double> given = {}) {
  TimeStepPlan plan;
  plan.working_force = working_force;
  plan.at_working_force = w.mode_steps_at_force(working_force);
  plan.rayleigh = w.rayleigh_step();
  plan.automatic = !given.has_value();
  const double critical = plan.at_working_force.critical();
  plan.reference = std::isfinite(critical) ? critical : (std::isfinite(plan.rayleigh) ? plan.rayleigh : 1e-6);
  plan.dt = given ? *given : safety * plan.reference;
  w.set_time_step(plan.dt);
  return plan;
}

}  // namespace interphase

// Damping slot: viscous dashpots set by critical damping ratios, or none.
#pragma once

#include <cmath>
#include <numbers>
#include <string_view>

#include "simd.hpp"

namespace interphase {

/// No dashpot: the contact is elastic (with friction, still dissipative by sliding).
struct NoDamping {
  static constexpr bool enabled = false;
  static constexpr std::string_view name = "none";
  template <class T>
  INTERPHASE_ALWAYS_INLINE T normal(T, T) const noexcept {
    return T(0);
  }
  template <class T>
  INTERPHASE_ALWAYS_INLINE T tangential(T, T) const noexcept {
    return T(0);
  }
};

/// Dashpots c = 2 zeta sqrt(m* k) with the current tangent stiffness k of each mode, as PFC's
/// "critical damping ratio" (the paper sets zeta = 1.0 for normal and shear). The same
/// tangential ratio sets the rolling dashpot (EpsdRolling).
struct ViscousDamping {
  static constexpr bool enabled = true;
  static constexpr std::string_view name = "viscous";
  double ratio_normal = 0.0;
  double ratio_tangential = 0.0;

  template <class T>
  INTERPHASE_ALWAYS_INLINE T normal(T m_eff, T k) const noexcept {
    return T(2.0 * ratio_normal) * std::sqrt(m_eff * k);
  }
  template <class T>
  INTERPHASE_ALWAYS_INLINE T tangential(T m_eff, T k) const noexcept {
    return T(2.0 * ratio_tangential) * std::sqrt(m_eff * k);
  }
};

/// Tsuji et al.'s (1992) relation, as LIGGGHTS and LAMMPS' "tsuji" damping use it:
/// c = 2 sqrt(5/6) |beta| sqrt(S_n m*), beta = ln e / sqrt(ln^2 e + pi^2), S_n = 2 E* sqrt(R* d),
/// that is zeta = sqrt(5/6) |beta|. It carries over the linear-spring result and misses the
/// requested restitution of a Hertz contact (e = 0.5 asked, 0.55 obtained with no attraction),
/// so the engine uses damping_ratio_for_restitution below; this one is kept for comparison.
inline double tsuji_damping_ratio(double restitution) {
  const double l = std::log(restitution);
  return std::sqrt(5.0 / 6.0) * std::abs(l) / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

/// The restitution of a head-on Hertz impact with dashpot 2 zeta sqrt(m* k_n), k_n = dF/dd, and
/// no attraction (F_n = max(F_e - c v_n, 0)). For this law e depends on zeta alone, not on the
/// speed, size or stiffness (all terms scale alike), so one dimensionless impact
/// d'' = -max(d^(3/2) + 2 zeta sqrt(3/2) d^(1/4) d', 0), d(0) = 0, d'(0) = 1, integrated by
/// RK4, gives it: e = -d' when d returns to zero.
inline double restitution_for_damping_ratio(double zeta) {
  const double c = 2.0 * zeta * std::sqrt(1.5);
  auto accel = [c](double d, double v) {
    const double dp = d > 0.0 ? d : 0.0;
    const double f = dp * std::sqrt(dp) + c * std::sqrt(std::sqrt(dp)) * v;
    return f > 0.0 ? -f : 0.0;
  };
  double d = 0.0, v = 1.0;
  const double h = 5e-4;  // the undamped contact lasts 3.2 time units
  for (int s = 0; s < 200000; ++s) {
    const double k1d = v, k1v = accel(d, v);
    const double k2d = v + 0.5 * h * k1v, k2v = accel(d + 0.5 * h * k1d, v + 0.5 * h * k1v);
    const double k3d = v + 0.5 * h * k2v, k3v = accel(d + 0.5 * h * k2d, v + 0.5 * h * k2v);
    const double k4d = v + h * k3v, k4v = accel(d + h * k3d, v + h * k3v);
    const double dn = d + h / 6.0 * (k1d + 2 * k2d + 2 * k3d + k4d);
    const double vn = v + h / 6.0 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (dn <= 0.0 && s > 0) return vn < 0.0 ? -vn : 0.0;
    d = dn;
    v = vn;
  }
  return 0.0;  // so heavily damped it never separates within the horizon
}

/// The critical damping ratio whose Hertz impact returns restitution e in (0, 1]: the inverse
/// of restitution_for_damping_ratio, by bisection (e falls monotonically with zeta).
inline double damping_ratio_for_restitution(double restitution) {
  if (restitution >= 1.0) return 0.0;
  double lo = 0.0, hi = 2.0;
  for (int it = 0; it < 60; ++it) {
    const double mid = 0.5 * (lo + hi);
    (restitution_for_damping_ratio(mid) > restitution ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace interphase

// The shared contact geometry a driver computes once per contact, and the forces slots return.
#pragma once

#include "simd.hpp"

namespace interphase {

/// Geometry and kinematics of one contact between body i and body j (j may be a wall).
/// n points from i to j, t = (-n_y, n_x); velocities are those of j relative to i.
template <class T>
struct ContactKinematics {
  T overlap;    ///< d = r_i + r_j - |x_j - x_i| (clamped to >= 0 outside contact), m
  T sqrt_rd;    ///< sqrt(R* d), m
  T v_n;        ///< relative normal velocity, > 0 when separating, m/s
  T v_t;        ///< relative tangential velocity at the contact point, m/s
  T omega_rel;  ///< omega_i - omega_j, rad/s (rolling)
  T r_eff;      ///< R* = r_i r_j / (r_i + r_j), or r_i against a wall, m
  T m_eff;      ///< m* = m_i m_j / (m_i + m_j), or m_i against a wall, kg
  T i_roll;     ///< rolling inertia I_r of Ai et al. (2011) Eq. 15, kg m^2 (rolling only)
};

/// What a contact exerts on body j (body i receives the opposite force and its own moment).
template <class T>
struct ContactForce {
  T f_n;     ///< normal force on j along n, >= 0 (no attraction), N
  T f_t;     ///< tangential force on j along t, N
  T m_roll;  ///< rolling-resistance moment on i (j receives -m_roll), N m
};

/// The frame of a contact: the unit normal n from i towards j and the tangent t = (-n_y, n_x).
/// The pair kernel and the wall evaluator project velocities and compose forces through it,
/// so particles and walls follow one sign convention.
template <class T>
struct ContactFrame {
  T nx, ny;
  /// The normal component of j's velocity relative to i's, (dvx, dvy): > 0 when separating.
  INTERPHASE_ALWAYS_INLINE T normal(T dvx, T dvy) const noexcept { return dvx * nx + dvy * ny; }
  /// The tangential component of (dvx, dvy), before the spins' contribution.
  INTERPHASE_ALWAYS_INLINE T tangential(T dvx, T dvy) const noexcept { return -dvx * ny + dvy * nx; }
  /// The force f exerts on j, x and y (i receives the opposite).
  INTERPHASE_ALWAYS_INLINE T force_x(const ContactForce<T>& f) const noexcept { return f.f_n * nx - f.f_t * ny; }
  INTERPHASE_ALWAYS_INLINE T force_y(const ContactForce<T>& f) const noexcept { return f.f_n * ny + f.f_t * nx; }
};

}  // namespace interphase

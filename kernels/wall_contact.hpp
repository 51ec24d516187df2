// The wall evaluator: one particle against a rigid wall feature, through the same contact law
// (ContactModel::evaluate) and the same frame (ContactFrame) as the pair kernel. The wall is
// body j, rigid, of unlimited mass and without spin.
#pragma once

#include <cmath>

#include "contact_model.hpp"
#include "contact_state.hpp"
#include "pair_params.hpp"
#include "segment_contact.hpp"
#include "simd.hpp"

namespace interphase {

/// What the wall evaluator reads of the particle (body i).
struct WallContactParticle {
  double vx, vy;         ///< velocity, m/s
  double omega = 0.0;    ///< spin, rad/s (read only by models with rotation)
  double radius, mass;   ///< m, kg
  double inertia = 0.0;  ///< moment of inertia about the centre, kg m^2 (read only with rolling)
};

/// One wall contact's forces.
struct WallContactForce {
  ContactForce<double> force;  ///< in the contact's frame, on the wall
  double fx, fy;               ///< force on the wall, N (the particle receives the opposite)
  double torque;               ///< torque on the particle, N m
  double sqrt_rd;              ///< sqrt(R* d) with R* the particle's radius, m
};

/// The contact `g` of a particle with a wall moving at (wall_vx, wall_vy); its springs are
/// updated in place. R* is the particle's radius and m* its mass; the lever arm reaches the
/// wall's surface, r - d, since the wall does not deform; I_r is the particle's inertia about
/// that point (Ai et al. 2011, Eq. 15, with the wall's term infinite).
template <class Model>
INTERPHASE_ALWAYS_INLINE inline WallContactForce wall_contact_force(const Model& model, const PairParams& p,
                                                                    const SegmentContact& g,
                                                                    const WallContactParticle& b, double wall_vx,
                                                                    double wall_vy, double dt, double& spring_t,
                                                                    double& spring_r) noexcept {
  const ContactFrame<double> frame{g.nx, g.ny};
  const double lever = b.radius - g.overlap;
  ContactKinematics<double> kin;
  kin.overlap = g.overlap;
  kin.r_eff = b.radius;
  kin.sqrt_rd = std::sqrt(b.radius * g.overlap);
  kin.m_eff = b.mass;
  const double dvx = wall_vx - b.vx, dvy = wall_vy - b.vy;
  kin.v_n = frame.normal(dvx, dvy);
  kin.v_t = frame.tangential(dvx, dvy);
  kin.omega_rel = 0.0;
  kin.i_roll = 0.0;
  if constexpr (Model::needs_rotation) {
    kin.v_t -= b.omega * lever;
    kin.omega_rel = b.omega;
    if constexpr (Model::has_rolling) kin.i_roll = b.inertia + kin.m_eff * lever * lever;
  }
  const ContactForce<double> f = model.evaluate(p, kin, true, dt, spring_t, spring_r);
  return {f, frame.force_x(f), frame.force_y(f), -lever * f.f_t + f.m_roll, kin.sqrt_rd};
}

}  // namespace interphase

// World's integration: velocity Verlet with rotation as loops over the particles (half kick,
// drift), radius growth, the walls' motion, the drift criterion for a rebuild, the clock.
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

/// kick_and_drift of particles [begin, end) with the instruction set and the mass model
/// chosen at run time; the bits of the largest squared drift (see the loop below).
template <class Model, PrecisionPolicy Precision>
inline std::uint64_t World<Model, Precision>::kick_and_drift(IndexRange share, const ParticleMasses& masses, double h,
                                                             double dt) {
  return with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
    return masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE { return kick_and_drift<false>(share, m, h, dt); });
  });
}

template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::check_growth(double factor, const char* caller) {
  if (!(factor > 0.0)) throw std::invalid_argument(std::string("World::") + caller + ": factor must be positive");
}

/// Scales the radii of `share` by `factor`; returns the largest growth of a radius (the
/// largest over several shares is that over their union, bit for bit).
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::scale_radii_of(IndexRange share, double factor) noexcept {
  double* r = store_.template data<field::Radius>();
  double grown = 0.0;
  for (std::size_t k = share.begin; k < share.end; ++k) {
    grown = std::max(grown, std::abs(factor - 1.0) * r[k]);
    r[k] *= factor;
  }
  return grown;
}

/// The largest distance a particle may lie from where it was at the last rebuild, from the
/// bits of the largest squared distance of the float reference positions.
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::drift_of(std::uint64_t squared_bits) const noexcept {
  return std::sqrt(std::bit_cast<double>(squared_bits)) + reference_rounding_;
}

template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::kick_arrays() noexcept -> KickArrays {
  KickArrays a{store_.template data<field::VX>(), store_.template data<field::VY>(), nullptr,
               store_.template data<field::FX>(), store_.template data<field::FY>(), nullptr};
  if constexpr (Model::needs_rotation) {
    a.omega = store_.template data<field::Omega>();
    a.torque = store_.template data<field::Torque>();
  }
  return a;
}

/// Half kick of particle k: v += h F / m, omega += h T / I.
template <class Model, PrecisionPolicy Precision>
template <class Masses>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::kick(const KickArrays& a, const Masses& masses,
                                                                   std::size_t k, double h) noexcept {
  const double inv_m = 1.0 / masses.mass(k);
  a.vx[k] = keep<Precision>(a.vx[k] + h * a.fx[k] * inv_m);
  a.vy[k] = keep<Precision>(a.vy[k] + h * a.fy[k] * inv_m);
  if constexpr (Model::needs_rotation) a.omega[k] = keep<Precision>(a.omega[k] + h * a.torque[k] / masses.inertia(k));
}

/// kick_and_drift for particles [begin, end). Returns the bits of the largest squared drift:
/// non-negative doubles order as their bit patterns do, and an integer max reduction
/// vectorises with every compiler (Clang 14 leaves a double one scalar). With
/// `RestartForces` the forces the kick read become gravity's and the torques zero, the start
/// of the sums pair_phase's scatter adds the pairs to (run()'s region: begin_step_of).
template <class Model, PrecisionPolicy Precision>
template <bool RestartForces, class Masses>
INTERPHASE_ALWAYS_INLINE inline std::uint64_t World<Model, Precision>::kick_and_drift(IndexRange share,
                                                                                      const Masses& masses, double h,
                                                                                      double dt) {
  const KickArrays a = kick_arrays();
  double* x = store_.template data<field::X>();
  double* y = store_.template data<field::Y>();
  const float* xr = store_.template data<field::XRef>();
  const float* yr = store_.template data<field::YRef>();
  [[maybe_unused]] double* rot = nullptr;
  if constexpr (Model::needs_rotation) rot = store_.template data<field::Rotation>();
  [[maybe_unused]] const double gx = gravity_[0], gy = gravity_[1];
  std::uint64_t worst = 0;
#pragma omp simd reduction(max : worst)
  for (std::size_t k = share.begin; k < share.end; ++k) {
    kick(a, masses, k, h);
    if constexpr (RestartForces) {
      a.fx[k] = gx * masses.mass(k);
      a.fy[k] = gy * masses.mass(k);
      if constexpr (Model::needs_rotation) a.torque[k] = 0.0;
    }
    x[k] = keep<Precision>(x[k] + dt * a.vx[k]);
    y[k] = keep<Precision>(y[k] + dt * a.vy[k]);
    const double dx = x[k] - double(xr[k]), dy = y[k] - double(yr[k]);
    const auto drift = std::bit_cast<std::uint64_t>(dx * dx + dy * dy);
    worst = drift > worst ? drift : worst;
    if constexpr (Model::needs_rotation) rot[k] = keep<Precision>(rot[k] + dt * a.omega[k]);
  }
  return worst;
}

/// The half kick alone, for particles [begin, end): a loop of its own, which vectorises (in
/// the force sum's loop the two divisions per particle stood in line behind its branches).
template <class Model, PrecisionPolicy Precision>
template <class Masses>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::kick(IndexRange share, const Masses& masses, double h) {
  const KickArrays a = kick_arrays();
#pragma omp simd
  for (std::size_t k = share.begin; k < share.end; ++k) kick(a, masses, k, h);
}

/// How far the float reference positions may lie from the positions they round: half a
/// float ulp of each coordinate, at most (|x| + |y|) 2^-24.
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::reference_rounding() const noexcept {
  const float* xr = store_.template data<field::XRef>();
  const float* yr = store_.template data<field::YRef>();
  double farthest = 0.0;
  for (std::size_t k = 0; k < size(); ++k)
    farthest = std::max(farthest, std::abs(double(xr[k])) + std::abs(double(yr[k])));
  return farthest * 0x1p-24;
}

/// The clock, and the work the moving walls did over the step.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::finish_step() noexcept {
  for (const auto& wall : walls_) wall_work_ -= (wall.fx * wall.vx + wall.fy * wall.vy) * dt_;
  time_ += dt_;
  ++steps_;
  pair_results_current_ = true;
}

/// Moves the walls by their velocity over a step; returns the farthest any wall now lies
/// from where it was at the last neighbour rebuild.
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::move_walls() noexcept {
  double farthest = 0.0;
  for (std::size_t w = 0; w < walls_.size(); ++w) {
    auto& wall = walls_[w];
    wall.translate(wall.vx * dt_, wall.vy * dt_);
    const double dx = wall.displacement_x - wall_ref_[w][0], dy = wall.displacement_y - wall_ref_[w][1];
    farthest = std::max(farthest, std::sqrt(dx * dx + dy * dy));
  }
  return farthest;
}

/// Whether the lists may miss a contact: a particle and a wall may have closed half the
/// skin each since the last rebuild, and the radii grown by `growth`.
template <class Model, PrecisionPolicy Precision>
inline bool World<Model, Precision>::needs_rebuild(double particle_drift, double wall_drift,
                                                   double growth) const noexcept {
  return particle_drift + wall_drift + growth > 0.5 * skin_;
}

}  // namespace interphase

// The particle-particle contact kernel: for a range of neighbour pairs, the contact geometry,
// the model's forces and the spring updates, written per pair (no scatter, so no conflicts).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <type_traits>

#include "contact_model.hpp"
#include "kernel_isa.hpp"
#include "mass_model.hpp"
#include "pair_params.hpp"
#include "simd.hpp"

namespace interphase {

/// Read-only particle arrays the kernel gathers from (structure of arrays, indexed by particle).
/// `omega` may be null when the model has no rotation. Masses and moments of inertia follow
/// from the radii (mass_model.hpp) rather than being gathered (four loads fewer a pair), and
/// are formed as such, not as inverses: the pair's effective mass and rolling inertia then
/// take two divisions instead of six.
struct PairKernelParticles {
  const double* x;
  const double* y;
  const double* vx;
  const double* vy;
  const double* omega;
  const double* radius;
  const std::int32_t* material;
  /// Per material, c in m = c r^2 (w r + 1 - w), w = `mass_cubic_weight` (mass_model.hpp).
  const double* mass_coefficient;
  double mass_cubic_weight = 1.0;
  double inertia_factor = 0.4;  ///< f in I = f m r^2
  /// The material of every particle when they all share one (the pair constants are then the
  /// same for every pair and are broadcast instead of gathered: 7 fewer loads per pair), or -1.
  std::int32_t uniform_material = -1;
};

/// A list of pairs (i, j) with their springs; springs may be null when the model keeps none.
struct PairKernelPairs {
  const std::int32_t* i;
  const std::int32_t* j;
  double* spring_t;
  double* spring_r;
};

/// Per-pair results: the force on j (i receives its opposite) and the torques on i and j, in
/// the kernel's arithmetic type T (see precision.hpp).
template <class T>
struct PairKernelResults {
  T* fx;
  T* fy;
  T* torque_i;
  T* torque_j;
};
using PairKernelOutput = PairKernelResults<double>;

namespace detail {

/// One pair in arithmetic type T. Positions are subtracted in double, and so is the overlap's
/// cancellation when T is narrower (MixedPrecision); the rest follows in T. Always inlined,
/// so the loop around it can be vectorised.
template <class Model, class T, class Constants>
INTERPHASE_ALWAYS_INLINE inline void pair_contact(const Model& model, const Constants& constants, PairKernelParticles p,
                                                  PairKernelPairs pairs, PairKernelResults<T> out, std::size_t k,
                                                  T dt) {
  const std::int32_t i = pairs.i[k];
  const std::int32_t j = pairs.j[k];
  const double dx_d = p.x[j] - p.x[i];
  const double dy_d = p.y[j] - p.y[i];
  const double d2 = dx_d * dx_d + dy_d * dy_d;
  const T ri = T(p.radius[i]), rj = T(p.radius[j]);
  const T dx = T(dx_d), dy = T(dy_d);
  T dist, raw_overlap;
  if constexpr (std::is_same_v<T, double>) {
    dist = std::sqrt(d2);
    raw_overlap = ri + rj - dist;
  } else {
    const double reach = p.radius[i] + p.radius[j];
    dist = std::sqrt(T(d2));
    raw_overlap = T(reach * reach - d2) / (T(reach) + dist);
  }
  const bool touching = raw_overlap > T(0);
  const T overlap = touching ? raw_overlap : T(0);
  // Coincident centres: any unit normal will do; this one avoids a division by zero.
  const T inv_dist = dist > T(0) ? T(1) / dist : T(0);
  const ContactFrame<T> frame{dist > T(0) ? dx * inv_dist : T(1), dy * inv_dist};

  ContactKinematics<T> c;
  c.overlap = overlap;
  c.r_eff = ri * rj / (ri + rj);
  c.sqrt_rd = std::sqrt(c.r_eff * overlap);
  const T cubic = T(p.mass_cubic_weight);
  const T mi = mass_from(T(constants.mass_coefficient(p, i)), ri, cubic);
  const T mj = mass_from(T(constants.mass_coefficient(p, j)), rj, cubic);
  c.m_eff = mi * mj / (mi + mj);
  const T dvx = T(p.vx[j] - p.vx[i]);
  const T dvy = T(p.vy[j] - p.vy[i]);
  c.v_n = frame.normal(dvx, dvy);
  // Lever arms to the contact point at mid-overlap.
  const T ai = ri - T(0.5) * overlap, aj = rj - T(0.5) * overlap;
  c.v_t = frame.tangential(dvx, dvy);
  c.omega_rel = T(0);
  c.i_roll = T(0);
  if constexpr (Model::needs_rotation) {
    const T wi = T(p.omega[i]), wj = T(p.omega[j]);
    c.v_t -= wi * ai + wj * aj;
    c.omega_rel = wi - wj;
    if constexpr (Model::has_rolling) {
      // I_r = 1 / (1/(I_i + m_i a_i^2) + 1/(I_j + m_j a_j^2))  (Ai et al. 2011, Eq. 15)
      const T f = T(p.inertia_factor);
      const T ii = mi * (f * ri * ri + ai * ai);
      const T ij = mj * (f * rj * rj + aj * aj);
      c.i_roll = ii * ij / (ii + ij);
    }
  }
  const PairParams params = constants(p, i, j);
  T st = T(0), sr = T(0);
  if constexpr (Model::has_friction) st = T(pairs.spring_t[k]);
  if constexpr (Model::has_rolling) sr = T(pairs.spring_r[k]);
  const ContactForce<T> f = model.evaluate(params, c, touching, dt, st, sr);
  if constexpr (Model::has_friction) pairs.spring_t[k] = st;
  if constexpr (Model::has_rolling) pairs.spring_r[k] = sr;
  out.fx[k] = frame.force_x(f);
  out.fy[k] = frame.force_y(f);
  if constexpr (Model::needs_rotation) {
    out.torque_i[k] = -ai * f.f_t + f.m_roll;
    out.torque_j[k] = -aj * f.f_t - f.m_roll;
  }
}

/// The constants of a pair, gathered by the particles' materials.
struct GatheredConstants {
  PairTable::View table;
  INTERPHASE_ALWAYS_INLINE PairParams operator()(const PairKernelParticles& p, std::int32_t i,
                                                 std::int32_t j) const noexcept {
    return table(static_cast<std::size_t>(p.material[i]) * table.materials + static_cast<std::size_t>(p.material[j]));
  }
  INTERPHASE_ALWAYS_INLINE double mass_coefficient(const PairKernelParticles& p, std::int32_t i) const noexcept {
    return p.mass_coefficient[p.material[i]];
  }
};

/// The constants every pair shares when all particles are of one material.
struct UniformConstants {
  PairParams params;
  INTERPHASE_ALWAYS_INLINE PairParams operator()(const PairKernelParticles&, std::int32_t,
                                                 std::int32_t) const noexcept {
    // Member by member: a whole-struct copy inside the loop stops GCC from vectorising it.
    return {params.e_star,    params.g_star,  params.hertz,  params.kn_factor,
            params.kt_factor, params.sliding, params.rolling};
  }
  double mass_coefficient_of_all;
  INTERPHASE_ALWAYS_INLINE double mass_coefficient(const PairKernelParticles&, std::int32_t) const noexcept {
    return mass_coefficient_of_all;
  }
};

/// Pairs [begin, end), vectorised for whatever target the caller is compiled for.
template <class Model, class T>
INTERPHASE_ALWAYS_INLINE inline void pair_forces_body(const Model& model, const PairTable& table,
                                                      const PairKernelParticles& p, const PairKernelPairs& pairs,
                                                      const PairKernelResults<T>& out, std::size_t begin,
                                                      std::size_t end, double dt) {
  // Local copies: the compiler then knows the outputs cannot alias the array pointers.
  const PairKernelParticles pc = p;
  const PairKernelPairs qc = pairs;
  const PairKernelResults<T> oc = out;
  const T h = T(dt);
  // Two plain loops, not one generic lambda: captured by reference, the arrays' pointers may
  // alias the outputs as far as GCC knows, which keeps the full model's loop scalar.
  if (pc.uniform_material >= 0) {
    const auto m = static_cast<std::size_t>(pc.uniform_material);
    const UniformConstants constants{table(m, m), pc.mass_coefficient[m]};
    INTERPHASE_SIMD_LOOP
    for (std::size_t k = begin; k < end; ++k) pair_contact(model, constants, pc, qc, oc, k, h);
  } else {
    const GatheredConstants constants{table.view()};
    INTERPHASE_SIMD_LOOP
    for (std::size_t k = begin; k < end; ++k) pair_contact(model, constants, pc, qc, oc, k, h);
  }
}

}  // namespace detail

/// Pairs [begin, end), vectorised: a SIMD body over batches of pairs plus a scalar tail, with
/// the instruction set of kernel_isa() (kernel_isa.hpp). The arithmetic is that of the
/// results, T.
template <class Model, class T>
void compute_pair_forces(const Model& model, const PairTable& table, const PairKernelParticles& p,
                         const PairKernelPairs& pairs, const PairKernelResults<T>& out, std::size_t begin,
                         std::size_t end, double dt) {
  with_kernel_isa(
      [&]() INTERPHASE_ALWAYS_INLINE { detail::pair_forces_body(model, table, p, pairs, out, begin, end, dt); });
}

/// The same pairs one at a time, never vectorised: the reference the SIMD path is tested against.
template <class Model, class T>
INTERPHASE_NO_VECTORIZE void compute_pair_forces_scalar(const Model& model, const PairTable& table,
                                                        const PairKernelParticles& p, const PairKernelPairs& pairs,
                                                        const PairKernelResults<T>& out, std::size_t begin,
                                                        std::size_t end, double dt) {
  const T h = T(dt);
  if (p.uniform_material >= 0) {
    const auto m = static_cast<std::size_t>(p.uniform_material);
    const detail::UniformConstants constants{table(m, m), p.mass_coefficient[m]};
    INTERPHASE_SCALAR_LOOP
    for (std::size_t k = begin; k < end; ++k) detail::pair_contact(model, constants, p, pairs, out, k, h);
  } else {
    const detail::GatheredConstants constants{table.view()};
    INTERPHASE_SCALAR_LOOP
    for (std::size_t k = begin; k < end; ++k) detail::pair_contact(model, constants, p, pairs, out, k, h);
  }
}

}  // namespace interphase

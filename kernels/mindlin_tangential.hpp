// Tangential slot: Mindlin's no-slip stiffness as an incremental spring with a Coulomb limit,
// or no friction at all.
#pragma once

#include <cmath>
#include <string_view>

#include "pair_params.hpp"
#include "simd.hpp"

namespace interphase {

/// Frictionless contacts: no tangential force, no history, no torque.
struct NoFriction {
  static constexpr bool enabled = false;
  static constexpr std::string_view name = "frictionless";
};

/// Mindlin (1949) no-slip tangential stiffness k_t = 8 G* sqrt(R* d) (Johnson 1985, Eq. 7.32),
/// used incrementally as in PFC's Hertz-Mindlin model: the history is the spring force on j
/// along t, F_s <- F_s - k_t v_t dt. With the dashpot c_t, the total F_t = F_s - c_t v_t is
/// capped at mu F_n; when it slides the spring is reset so that F_s - c_t v_t sits on the cap
/// (as LAMMPS' mindlin model does).
struct MindlinTangential {
  static constexpr bool enabled = true;
  static constexpr std::string_view name = "mindlin";

  template <class T>
  INTERPHASE_ALWAYS_INLINE static T stiffness(const PairParams& p, T sqrt_rd) noexcept {
    return T(p.kt_factor) * sqrt_rd;
  }

  /// Returns F_t on j along t and updates the spring force `spring`.
  template <class T>
  INTERPHASE_ALWAYS_INLINE static T apply(const PairParams& p, T k_t, T c_t, T v_t, T f_n, T dt, T& spring) noexcept {
    const T trial_spring = spring - k_t * v_t * dt;
    const T trial = trial_spring - c_t * v_t;
    const T limit = T(p.sliding) * f_n;
    const bool slides = std::abs(trial) > limit;
    const T capped = std::copysign(limit, trial);
    spring = simd::select(slides, capped + c_t * v_t, trial_spring);
    return simd::select(slides, capped, trial);
  }
};

}  // namespace interphase

// The contact model as a compile-time bundle of slots (normal, damping, tangential, rolling),
// composed in physical order by one driver; a left-out slot costs no code and no storage.
#pragma once

#include <algorithm>
#include <concepts>
#include <string>
#include <string_view>

#include "contact_state.hpp"
#include "epsd_rolling.hpp"
#include "hertz_normal.hpp"
#include "mindlin_tangential.hpp"
#include "pair_params.hpp"
#include "simd.hpp"
#include "viscous_damping.hpp"

namespace interphase {

template <class S>
concept ContactSlot = requires {
  { S::enabled } -> std::convertible_to<bool>;
  { S::name } -> std::convertible_to<std::string_view>;
};

template <class S>
concept NormalSlot = ContactSlot<S> && S::enabled && requires(const PairParams& p, double d) {
  { S::force(p, d, d) } -> std::same_as<double>;
  { S::stiffness(p, d) } -> std::same_as<double>;
  { S::energy(p, d, d) } -> std::same_as<double>;
};

template <class S>
concept DampingSlot = ContactSlot<S> && requires(const S& s, double m, double k) {
  { s.normal(m, k) } -> std::same_as<double>;
  { s.tangential(m, k) } -> std::same_as<double>;
};

template <class S>
concept TangentialSlot = ContactSlot<S> &&(!S::enabled || requires(const PairParams& p, double v, double& h) {
  { S::stiffness(p, v) } -> std::same_as<double>;
  { S::apply(p, v, v, v, v, v, h) } -> std::same_as<double>;
});

template <class S>
concept RollingSlot = ContactSlot<S> &&(!S::enabled || requires(const PairParams& p, double v, double& h) {
  { S::stiffness(p, v, v) } -> std::same_as<double>;
  { S::apply(p, v, v, v, v, v, v, v, h) } -> std::same_as<double>;
});

/// Per-contact history of a model: only the springs its slots keep.
template <bool tangential, bool rolling>
struct ContactHistory {
  double spring_t = 0.0;  ///< tangential spring force (used when `tangential`)
  double spring_r = 0.0;  ///< rolling spring moment (used when `rolling`)
};

template <NormalSlot Normal, DampingSlot Damping, TangentialSlot Tangential, RollingSlot Rolling = NoRolling>
struct ContactModel {
  static_assert(!Rolling::enabled || Tangential::enabled,
                "ContactModel: a rolling-resistance slot (EpsdRolling) needs a tangential friction slot "
                "(MindlinTangential); without friction nothing makes particles roll.");

  using normal_slot = Normal;
  using damping_slot = Damping;
  using tangential_slot = Tangential;
  using rolling_slot = Rolling;

  static constexpr bool has_friction = Tangential::enabled;
  static constexpr bool has_rolling = Rolling::enabled;
  static constexpr bool has_damping = Damping::enabled;
  /// Particles need angular velocity, torque and accumulated rotation only if a slot makes torque.
  static constexpr bool needs_rotation = has_friction || has_rolling;

  [[no_unique_address]] Damping damping{};

  [[nodiscard]] static std::string describe() {
    return std::string(Normal::name) + "+" + std::string(Damping::name) + "+" + std::string(Tangential::name) +
           "+rolling:" + std::string(Rolling::name);
  }

  /// One contact, in physical order: normal (Hertz), damping, friction limit, tangential,
  /// rolling. Springs are updated in place; outside contact (overlap <= 0) everything is zero
  /// and the springs are dropped. No attraction: F_n = max(F_e - c_n v_n, 0).
  template <class T>
  INTERPHASE_ALWAYS_INLINE ContactForce<T> evaluate(const PairParams& p, const ContactKinematics<T>& c, bool touching,
                                                    T dt, T& spring_t, T& spring_r) const noexcept {
    const T k_n = Normal::stiffness(p, c.sqrt_rd);
    const T f_elastic = Normal::force(p, c.overlap, c.sqrt_rd);
    const T c_n = damping.normal(c.m_eff, k_n);
    const T f_n = std::max(f_elastic - c_n * c.v_n, T(0));
    ContactForce<T> out{simd::select(touching, f_n, T(0)), T(0), T(0)};
    if constexpr (has_friction) {
      const T k_t = Tangential::stiffness(p, c.sqrt_rd);
      const T c_t = damping.tangential(c.m_eff, k_t);
      T spring = spring_t;
      const T f_t = Tangential::apply(p, k_t, c_t, c.v_t, f_n, dt, spring);
      spring_t = simd::select(touching, spring, T(0));
      out.f_t = simd::select(touching, f_t, T(0));
    }
    if constexpr (has_rolling) {
      const T k_r = Rolling::stiffness(p, k_n, c.r_eff);
      T ratio = T(0);
      if constexpr (has_damping) ratio = T(damping.ratio_tangential);
      T spring = spring_r;
      const T m_r = Rolling::apply(p, k_r, ratio, c.i_roll, c.omega_rel, c.r_eff, f_n, dt, spring);
      spring_r = simd::select(touching, spring, T(0));
      out.m_roll = simd::select(touching, m_r, T(0));
    }
    return out;
  }
};

/// The bundles the command line dispatches to.
using FullModel = ContactModel<HertzNormal, ViscousDamping, MindlinTangential, EpsdRolling>;
using NoRollingModel = ContactModel<HertzNormal, ViscousDamping, MindlinTangential, NoRolling>;
using FrictionlessModel = ContactModel<HertzNormal, ViscousDamping, NoFriction, NoRolling>;

}  // namespace interphase

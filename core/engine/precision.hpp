// Precision policies: which arithmetic the pair kernel uses and how finely the state is kept.
#pragma once

#include <concepts>
#include <string_view>

#include "../../kernels/simd.hpp"

namespace interphase {

/// Everything in double: the reference.
struct DoublePrecision {
  using kernel_real = double;
  static constexpr bool float_state = false;
  static constexpr std::string_view name = "double";
};

/// Positions, velocities and the sums over contacts in double; the per-pair contact arithmetic
/// and its results in float (the springs are stored in double but updated in float, so they
/// carry float's precision), with the two cancellations that need more kept in double: the
/// position difference x_j - x_i, and the overlap r_i + r_j - |x_j - x_i|, formed as
/// ((r_i + r_j)^2 - |x_j - x_i|^2) / (r_i + r_j + |x_j - x_i|). A float lane per pair doubles
/// the SIMD width; the overlap keeps about float's relative precision even when it is 1e-4 of
/// the radius.
struct MixedPrecision {
  using kernel_real = float;
  static constexpr bool float_state = false;
  static constexpr std::string_view name = "mixed";
};

/// The mixed kernel with the state (positions, velocities, spins, forces) rounded to float
/// after every update: the values float arrays would hold. Not for production: it shows why
/// positions stay double. At 0.1 m a float position resolves 7.5e-9 m, so a stiff grain's
/// step of 1e-9 m is lost and its overlap of 1e-7 m is quantised by several per cent.
struct FloatPrecision {
  using kernel_real = float;
  static constexpr bool float_state = true;
  static constexpr std::string_view name = "float";
};

template <class P>
concept PrecisionPolicy = requires {
  typename P::kernel_real;
  { P::float_state } -> std::convertible_to<bool>;
  { P::name } -> std::convertible_to<std::string_view>;
}
&&std::floating_point<typename P::kernel_real>;

/// A state value as the policy keeps it.
template <PrecisionPolicy P>
INTERPHASE_ALWAYS_INLINE inline double keep(double v) noexcept {
  if constexpr (P::float_state) return static_cast<double>(static_cast<float>(v));
  return v;
}

}  // namespace interphase

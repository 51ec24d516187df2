// Branch-free helpers for contact kernels, so one expression vectorises under `#pragma omp simd`
// and serves double, float and (later) explicit SIMD batch types alike.
#pragma once

#include <cmath>

// `INTERPHASE_SIMD_LOOP` before a loop asks for a vectorised body with a scalar tail;
// `INTERPHASE_SCALAR_LOOP` forbids vectorisation (the reference path a test compares with).
// A kernel body must be inlined into its loop for the loop to vectorise. sqrt vectorises only
// without errno: the CMake target interphase::interphase passes -fno-math-errno on.
#if defined(__GNUC__)
#define INTERPHASE_ALWAYS_INLINE __attribute__((always_inline))
#else
#define INTERPHASE_ALWAYS_INLINE
#endif
#define INTERPHASE_PRAGMA(x) _Pragma(#x)
#define INTERPHASE_SIMD_LOOP INTERPHASE_PRAGMA(omp simd)
#if defined(__clang__)
#define INTERPHASE_SCALAR_LOOP INTERPHASE_PRAGMA(clang loop vectorize(disable) interleave(disable))
#define INTERPHASE_NO_VECTORIZE
#elif defined(__GNUC__)
#define INTERPHASE_SCALAR_LOOP
#define INTERPHASE_NO_VECTORIZE __attribute__((optimize("no-tree-vectorize")))
#else
#define INTERPHASE_SCALAR_LOOP
#define INTERPHASE_NO_VECTORIZE
#endif

namespace interphase::simd {

/// `condition ? a : b` without a branch (the compiler emits a blend).
template <class T>
INTERPHASE_ALWAYS_INLINE inline T select(bool condition, T a, T b) noexcept {
  return condition ? a : b;
}

/// sqrt of a value that is non-negative up to round-off.
template <class T>
INTERPHASE_ALWAYS_INLINE inline T sqrt_clamped(T x) noexcept {
  return std::sqrt(x > T(0) ? x : T(0));
}

template <class T>
INTERPHASE_ALWAYS_INLINE inline T sign_or_zero(T x) noexcept {
  return T((T(0) < x) - (x < T(0)));
}

}  // namespace interphase::simd

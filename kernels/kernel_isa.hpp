// Which instruction set the kernels run with: the contact kernel and the integrator's particle
// loops, each passed to with_kernel_isa(). A portable (baseline x86-64) build compiles them
// three times, for the baseline, for AVX2 + FMA (x86-64-v3's features) and for AVX-512
// (x86-64-v4's), and runs the best the processor has; a build that already targets AVX2 or
// better (-march=native, say) runs what it was compiled for. Define INTERPHASE_NO_DISPATCH to
// compile the kernels once, for the build's own target.
#pragma once

#include <atomic>

#include "simd.hpp"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__)) && !defined(__AVX2__) && \
    !defined(INTERPHASE_NO_DISPATCH)
#define INTERPHASE_KERNEL_DISPATCH 1
// Feature lists, not arch=x86-64-v3/v4: GCC inlines a function only into callers of the same
// arch, and the model's evaluate() must inline into the kernel's loop.
#define INTERPHASE_TARGET_V3 __attribute__((target("avx2,fma,bmi,bmi2,f16c,lzcnt,movbe")))
#if defined(__clang__)
#define INTERPHASE_TARGET_V4 \
  __attribute__((target("avx2,fma,bmi,bmi2,f16c,lzcnt,movbe,avx512f,avx512bw,avx512cd,avx512dq,avx512vl")))
#else
// GCC's generic tuning prefers 256-bit vectors, which would halve AVX-512's width; the kernel
// loops have no cross-lane work, so full-width vectors evaluate twice the pairs an instruction.
#define INTERPHASE_TARGET_V4                                                                   \
  __attribute__((                                                                              \
      target("avx2,fma,bmi,bmi2,f16c,lzcnt,movbe,avx512f,avx512bw,avx512cd,avx512dq,avx512vl," \
             "prefer-vector-width=512")))
#endif
#else
#define INTERPHASE_KERNEL_DISPATCH 0
#endif

namespace interphase {

enum class KernelIsa { baseline, avx2, avx512 };
inline constexpr KernelIsa all_kernel_isas[] = {KernelIsa::baseline, KernelIsa::avx2, KernelIsa::avx512};

[[nodiscard]] constexpr const char* kernel_isa_name(KernelIsa isa) noexcept {
  switch (isa) {
    case KernelIsa::avx2:
      return "avx2";
    case KernelIsa::avx512:
      return "avx512";
    case KernelIsa::baseline:
      break;
  }
  return "baseline";
}

namespace detail {
[[nodiscard]] inline KernelIsa detect_kernel_isa() noexcept {
#if INTERPHASE_KERNEL_DISPATCH
  __builtin_cpu_init();
  if (__builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512bw") && __builtin_cpu_supports("avx512cd") &&
      __builtin_cpu_supports("avx512dq") && __builtin_cpu_supports("avx512vl"))
    return KernelIsa::avx512;
  if (__builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2"))
    return KernelIsa::avx2;
  return KernelIsa::baseline;
#elif defined(__AVX512F__)
  return KernelIsa::avx512;
#elif defined(__AVX2__)
  return KernelIsa::avx2;
#else
  return KernelIsa::baseline;
#endif
}
}  // namespace detail

/// The best instruction set the kernels can use here: the processor's, as far as this build
/// can dispatch, else the build's own.
[[nodiscard]] inline KernelIsa kernel_isa_available() noexcept {
  static const KernelIsa isa = detail::detect_kernel_isa();
  return isa;
}

namespace detail {
inline std::atomic<KernelIsa>& kernel_isa_in_use() noexcept {
  static std::atomic<KernelIsa> isa{kernel_isa_available()};
  return isa;
}
}  // namespace detail
/// The instruction set the kernels run with now.
[[nodiscard]] inline KernelIsa kernel_isa() noexcept {
  return detail::kernel_isa_in_use().load(std::memory_order_relaxed);
}
/// Runs the kernels with at most `isa` from now on (to compare paths, or to reproduce another
/// machine's rounding); `isa` above what is available gives what is available. Returns the
/// instruction set in use after the call. Only a dispatching build can go below its own target.
inline KernelIsa limit_kernel_isa(KernelIsa isa) noexcept {
  const KernelIsa best = kernel_isa_available();
  const KernelIsa chosen = INTERPHASE_KERNEL_DISPATCH && isa < best ? isa : best;
  detail::kernel_isa_in_use().store(chosen, std::memory_order_relaxed);
  return chosen;
}

#if INTERPHASE_KERNEL_DISPATCH
namespace detail {
template <class Body>
INTERPHASE_TARGET_V3 decltype(auto) call_avx2(const Body& body) {
  return body();
}
template <class Body>
INTERPHASE_TARGET_V4 decltype(auto) call_avx512(const Body& body) {
  return body();
}
}  // namespace detail
#endif

/// body(), compiled for the instruction set of kernel_isa(): a portable build compiles body
/// once per instruction set and runs the copy this processor can. body must inline into those
/// copies, so it is a lambda marked always-inline, and so are the functions it calls that do
/// the work (simd.hpp's INTERPHASE_ALWAYS_INLINE):
///     with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE { loop(begin, end); });
template <class Body>
INTERPHASE_ALWAYS_INLINE inline decltype(auto) with_kernel_isa(const Body& body) {
#if INTERPHASE_KERNEL_DISPATCH
  switch (kernel_isa()) {
    case KernelIsa::avx512:
      return detail::call_avx512(body);
    case KernelIsa::avx2:
      return detail::call_avx2(body);
    case KernelIsa::baseline:
      break;
  }
#endif
  return body();
}

}  // namespace interphase

// How the engine splits loops between OpenMP threads: a size below which forking costs more
// than it saves, and the contiguous share of a range each thread takes.
#pragma once

#include <cstddef>

#include <omp.h>

namespace interphase {

/// Below this many particles (or pairs) a loop runs on one thread: forking would cost more
/// than the work. Results do not depend on it (see World::sum_forces).
inline constexpr std::size_t parallel_threshold = 4096;

/// A contiguous part [begin, end) of [0, n).
struct IndexRange {
  std::size_t begin, end;
};

/// Shares start at a multiple of this many items: a whole cache line (64 bytes, the alignment
/// of every AlignedVector) of floats, and so of doubles too. A share starting mid-line makes
/// each of its vector loads and stores straddle two lines, in cache or not.
inline constexpr std::size_t share_alignment = 16;

/// The part of [0, n) the calling thread takes inside a parallel region: thread t of T gets
/// [n t / T, n (t + 1) / T), each end rounded down to a multiple of share_alignment (but the
/// last, n), so the parts are in thread order and cover [0, n) once.
[[nodiscard]] inline IndexRange thread_share(std::size_t n) noexcept {
  const auto t = static_cast<std::size_t>(omp_get_thread_num());
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  const auto cut = [&](std::size_t u) {
    return u == threads ? n : n * u / threads / share_alignment * share_alignment;
  };
  return {cut(t), cut(t + 1)};
}

}  // namespace interphase

// Synchronisation of a parallel region's threads in two halves: a thread arrives (its part
// is written) and later waits (for every other thread's part), doing work of its own between
// the two.
#pragma once

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <thread>
#include <vector>

#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
#include <immintrin.h>
#endif

namespace interphase {

/// A split barrier for the threads of one parallel region. Each thread counts its arrivals on
/// a cache line of its own; wait() returns once every other thread has arrived as often as the
/// caller. All threads must arrive at the same sequence of points, as at a barrier.
/// Why not `#pragma omp barrier`: it cannot be split, and libgomp's wakes its waiters with a
/// futex call even when every thread comes at once, where these counters are read spinning.
class TeamSync {
 public:
  /// Sizes the counters for `threads` and sets them to zero: call from one thread, before a
  /// barrier that the others pass before their first arrive().
  void reset(int threads) {
    slots_.resize(static_cast<std::size_t>(threads));
    for (auto& s : slots_) s.arrivals.store(0, std::memory_order_relaxed);
  }

  /// What the calling thread wrote before is visible to any thread after its next wait().
  void arrive(int thread) noexcept {
    auto& mine = slots_[static_cast<std::size_t>(thread)].arrivals;
    mine.store(mine.load(std::memory_order_relaxed) + 1, std::memory_order_release);
  }

  /// Until every other thread has arrived as often as the caller has.
  void wait(int thread) const noexcept {
    const std::uint64_t target = arrivals_of(thread);
    for (std::size_t u = 0; u < slots_.size(); ++u)
      if (u != static_cast<std::size_t>(thread)) until_arrived(u, target);
  }

  /// Until thread `other` has arrived `ahead` times more than the caller has: threads that
  /// take turns, each arriving after its turn, wait so with `ahead` 1 for the one before them.
  void wait_for(int thread, int other, std::uint64_t ahead) const noexcept {
    until_arrived(static_cast<std::size_t>(other), arrivals_of(thread) + ahead);
  }

  void barrier(int thread) noexcept {
    arrive(thread);
    wait(thread);
  }

 private:
  static constexpr int spin_limit = 1 << 12;  ///< some tens of microseconds of pause instructions

  [[nodiscard]] std::uint64_t arrivals_of(int thread) const noexcept {
    return slots_[static_cast<std::size_t>(thread)].arrivals.load(std::memory_order_relaxed);
  }

  void until_arrived(std::size_t u, std::uint64_t target) const noexcept {
    // Spin briefly (a wait is a few microseconds), then give the core away: with more
    // threads than cores the thread waited for may need it.
    for (int spins = 0; slots_[u].arrivals.load(std::memory_order_acquire) < target;) {
      if (spins < spin_limit) {
        pause();
        ++spins;
      } else {
        std::this_thread::yield();
      }
    }
  }

  static void pause() noexcept {
#if defined(__x86_64__) || defined(_M_X64) || defined(__i386__)
    _mm_pause();
#endif
  }

  /// A copy (of a World, say) starts from zero: the counters mean something only inside
  /// one parallel region, which resets them first.
  struct alignas(64) Slot {
    Slot() = default;
    Slot(const Slot&) noexcept {}
    Slot& operator=(const Slot&) noexcept { return *this; }
    std::atomic<std::uint64_t> arrivals{0};
  };
  std::vector<Slot> slots_;
};

}  // namespace interphase

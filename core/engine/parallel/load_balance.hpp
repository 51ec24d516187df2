// Shares of the particles for threads that do not run at the same speed: each thread's
// contiguous share is sized from how long the threads took over the last steps, so that they
// reach the step's barriers together.
#pragma once

#include <algorithm>
#include <cstddef>
#include <vector>

#include <omp.h>

#include "../parallel.hpp"

namespace interphase {

/// Where a World cuts [0, n) between its threads, moved every few steps towards equal busy
/// time. The particles near a serrated wall cost several times the others, and on a shared
/// virtual machine one core may run slower than the other for minutes at a time, so equal
/// shares would leave the faster thread waiting at every barrier.
/// Results do not depend on where the cuts lie (World::sum_forces), only the run time.
class LoadBalance {
 public:
  /// Steps between two moves of the cuts: long enough for the timing noise of single steps
  /// to average out.
  static constexpr int window = 32;
  /// No thread's share falls below this fraction of an equal share.
  static constexpr double min_relative_share = 0.25;

  /// The calling thread's share of [0, n) inside a parallel region: contiguous, in thread
  /// order, covering [0, n) once, each start a multiple of share_alignment (as thread_share).
  [[nodiscard]] IndexRange share(std::size_t n) const noexcept {
    const auto threads = static_cast<std::size_t>(omp_get_num_threads());
    if (cuts_.size() != threads + 1) return thread_share(n);
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    return {cut(n, t), cut(n, t + 1)};
  }

  /// Adds time the calling thread spent on its share (not waiting) in the current window.
  /// Each thread writes only its own slot; a team of another size than the cuts are for
  /// (one thread between parallel steps, say) is not counted.
  void add_busy(double seconds) noexcept {
    if (static_cast<std::size_t>(omp_get_num_threads()) != busy_.size()) return;
    busy_[static_cast<std::size_t>(omp_get_thread_num())].seconds += seconds;
  }

  /// Called once per step, with the team size the step used: outside the parallel regions,
  /// or inside by one thread at a point where no other thread reads the cuts (World::run).
  /// Every `window` steps the cuts move halfway to where, at the speeds just measured, the
  /// threads would have finished together.
  void end_step(int threads) {
    const auto team = static_cast<std::size_t>(std::max(threads, 1));
    if (team == 1 || fixed_) return;
    if (cuts_.size() != team + 1) {
      reset(team);
      return;
    }
    if (++steps_ < window) return;
    // Each thread's time per unit of share, and the share it would need for equal times.
    std::vector<double> rate(team);
    double total = 0.0;
    for (std::size_t t = 0; t < team; ++t) {
      const double width = cuts_[t + 1] - cuts_[t];
      rate[t] = busy_[t].seconds > 0.0 ? width / busy_[t].seconds : 0.0;
      total += rate[t];
    }
    if (std::all_of(rate.begin(), rate.end(), [](double r) { return r > 0.0; })) {
      const double floor = min_relative_share / static_cast<double>(team);
      double sum = 0.0;
      for (std::size_t t = 0; t < team; ++t) {
        const double width = cuts_[t + 1] - cuts_[t];
        rate[t] = std::max(floor, 0.5 * (width + rate[t] / total));
        sum += rate[t];
      }
      for (std::size_t t = 0; t < team; ++t) cuts_[t + 1] = cuts_[t] + rate[t] / sum;
      cuts_[team] = 1.0;
    }
    steps_ = 0;
    for (auto& b : busy_) b.seconds = 0.0;
  }

  /// Readies the cuts for a team of `threads`, as the first end_step() of a new team size
  /// does: a parallel region that calls end_step() from one thread (World::run) calls this
  /// first, before a barrier, so that end_step() never resizes what the other threads read.
  void ready_for(int threads) {
    const auto team = static_cast<std::size_t>(std::max(threads, 1));
    if (team > 1 && !fixed_ && cuts_.size() != team + 1) reset(team);
  }

  /// The cuts as fractions of the range: thread t takes [fraction(t), fraction(t + 1)).
  [[nodiscard]] const std::vector<double>& fractions() const noexcept { return cuts_; }

  /// Sets the cuts (fractions, ascending from 0 to 1, one more than the threads they are
  /// for; a team of another size gets equal shares). `fixed`: they stay where they are
  /// (for tests, or a caller that knows its cores); otherwise end_step() moves them on.
  /// Empty: equal shares, moved from the next step with more than one thread.
  void set_fractions(std::vector<double> cuts, bool fixed = false) {
    cuts_ = std::move(cuts);
    fixed_ = fixed && !cuts_.empty();
    busy_.assign(cuts_.empty() ? 0 : cuts_.size() - 1, {});
    steps_ = 0;
  }

 private:
  /// One thread's accumulated time, on a cache line of its own: the threads add to their
  /// slots at once.
  struct alignas(64) Busy {
    double seconds = 0.0;
  };

  [[nodiscard]] std::size_t cut(std::size_t n, std::size_t u) const noexcept {
    if (u + 1 == cuts_.size()) return n;
    const auto at = static_cast<std::size_t>(cuts_[u] * static_cast<double>(n));
    return std::min(n, at / share_alignment * share_alignment);
  }

  void reset(std::size_t team) {
    std::vector<double> cuts(team + 1);
    for (std::size_t t = 0; t <= team; ++t) cuts[t] = static_cast<double>(t) / static_cast<double>(team);
    set_fractions(std::move(cuts));
  }

  std::vector<double> cuts_;  ///< empty until the first step with more than one thread
  std::vector<Busy> busy_;
  int steps_ = 0;
  bool fixed_ = false;
};

}  // namespace interphase

// How threads share a loop: thread_share (core/engine/parallel.hpp) and the load balance that
// moves the cuts (core/engine/parallel/load_balance.hpp).
#include <catch2/catch.hpp>

#include <omp.h>

#include <array>
#include <cstddef>
#include <vector>

#include "closeness.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("Thread shares cover the range once, in order, each starting on a cache line", "[engine][omp]") {
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2, 3, 4}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{15}, std::size_t{16}, std::size_t{17},
                                std::size_t{9327}, std::size_t{100001}}) {
      std::vector<IndexRange> parts(static_cast<std::size_t>(threads));
      int team = 0;
#pragma omp parallel num_threads(threads)
      {
        parts[static_cast<std::size_t>(omp_get_thread_num())] = thread_share(n);
#pragma omp single
        team = omp_get_num_threads();
      }
      parts.resize(static_cast<std::size_t>(team));  // the runtime may give fewer threads
      INFO(threads << " threads asked, " << team << " given, n = " << n);
      CHECK(parts.front().begin == 0);
      CHECK(parts.back().end == n);
      for (std::size_t t = 0; t < parts.size(); ++t) {
        CHECK(parts[t].begin <= parts[t].end);
        CHECK(parts[t].begin % share_alignment == 0);
        if (t + 1 < parts.size()) CHECK(parts[t].end == parts[t + 1].begin);
      }
      if (n == 100001) CHECK(parts.back().end - parts.back().begin <= n / parts.size() + share_alignment + 1);
    }
  }
  omp_set_num_threads(saved);
}

TEST_CASE("The load balance moves the cuts until threads of different speeds finish together", "[engine][omp]") {
  // Thread 1 needs three times as long per particle as thread 0: equal times need 3/4 : 1/4.
  LoadBalance balance;
  const std::size_t n = 9327;
  const auto fake_step = [&] {
#pragma omp parallel num_threads(2)
    {
      const IndexRange share = balance.share(n);
      const double per_particle = omp_get_thread_num() == 0 ? 1e-9 : 3e-9;
      balance.add_busy(per_particle * static_cast<double>(share.end - share.begin));
    }
    balance.end_step(2);
  };
  int team = 0;
#pragma omp parallel num_threads(2)
#pragma omp single
  team = omp_get_num_threads();
  if (team < 2) {
    WARN("the OpenMP runtime gives one thread: nothing to balance");
    return;
  }
  for (int s = 0; s < 20 * LoadBalance::window; ++s) fake_step();
  REQUIRE(balance.fractions().size() == 3);
  CHECK_THAT(balance.fractions()[1], within_abs(0.75, 0.01));
  // Fixed cuts stay; the shares still cover [0, n) in order, aligned.
  balance.set_fractions({0.0, 0.1, 1.0}, true);
  for (int s = 0; s < 4 * LoadBalance::window; ++s) fake_step();
  CHECK(balance.fractions()[1] == 0.1);
  std::array<IndexRange, 2> parts{};
#pragma omp parallel num_threads(2)
  parts[static_cast<std::size_t>(omp_get_thread_num())] = balance.share(n);
  CHECK(parts[0].begin == 0);
  CHECK(parts[0].end == 928);  // 932.7 rounded down to a multiple of 16
  CHECK(parts[1].begin == 928);
  CHECK(parts[1].end == n);
  // A team of another size gets equal shares until the cuts are set again.
  balance.set_fractions({});
  balance.end_step(3);
  REQUIRE(balance.fractions().size() == 4);
  CHECK_THAT(balance.fractions()[1], within_rel(1.0 / 3.0, 1e-5));
}

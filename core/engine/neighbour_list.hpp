// A Verlet half neighbour list with a skin, built in parallel from a cell list, with the
// contact springs of each pair carried across rebuilds and reorderings by particle tag.
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include <omp.h>

#include "aligned_vector.hpp"
#include "cell_list.hpp"
#include "parallel.hpp"

namespace interphase {

class NeighbourList {
 public:
  /// Which springs pairs keep (they follow the contact model).
  NeighbourList(bool keep_tangential, bool keep_rolling) : keep_t_(keep_tangential), keep_r_(keep_rolling) {}
  NeighbourList() : NeighbourList(false, false) {}

  /// Keeps the nonzero springs of the current list, by the stable tags of both particles
  /// (`tag` indexed as the list indexes the particles: before they are reordered), for the
  /// next build() to carry over.
  void save_springs(std::span<const std::int32_t> tag) {
    saved_other_.clear();
    saved_t_.clear();
    saved_r_.clear();
    saved_offsets_.clear();
    if (!keep_t_ && !keep_r_) return;
    const auto active = [&](std::size_t k) {
      return (keep_t_ && spring_t_[k] != 0.0) || (keep_r_ && spring_r_[k] != 0.0);
    };
    const auto first_tag = [&](std::size_t k) {
      return static_cast<std::size_t>(tag[static_cast<std::size_t>(i_[k])]);
    };
    // Counted first, then filled: each array allocated once, to its size.
    const std::size_t tags = tag.size();
    saved_offsets_.assign(tags + 1, 0);
    for (std::size_t k = 0; k < i_.size(); ++k)
      if (active(k)) ++saved_offsets_[first_tag(k) + 1];
    for (std::size_t a = 0; a < tags; ++a) saved_offsets_[a + 1] += saved_offsets_[a];
    const auto saved = static_cast<std::size_t>(saved_offsets_[tags]);
    saved_other_.resize(saved);
    if (keep_t_) saved_t_.resize(saved);
    if (keep_r_) saved_r_.resize(saved);
    cursor_.assign(saved_offsets_.begin(), saved_offsets_.end() - 1);
    for (std::size_t k = 0; k < i_.size(); ++k) {
      if (!active(k)) continue;
      const auto s = static_cast<std::size_t>(cursor_[first_tag(k)]++);
      saved_other_[s] = tag[static_cast<std::size_t>(j_[k])];
      if (keep_t_) saved_t_[s] = spring_t_[k];
      if (keep_r_) saved_r_[s] = spring_r_[k];
    }
  }

  /// Lists every pair i < j with |x_i - x_j| < r_i + r_j + skin, ordered by i and then by cell.
  /// `tag` holds each particle's stable tag; the springs save_springs() kept are carried over
  /// to the pairs of the same two particles, the others start at zero.
  /// The result does not depend on the number of threads.
  void build(const CellList& cells, std::span<const double> x, std::span<const double> y,
             std::span<const double> radius, std::span<const std::int32_t> tag, double skin) {
    const std::size_t n = x.size();
    const std::size_t previous_pairs = i_.size();

    const int threads = std::max(1, omp_get_max_threads());
    if (static_cast<int>(scratch_.size()) < threads) scratch_.resize(static_cast<std::size_t>(threads));
#pragma omp parallel num_threads(threads) if (n >= parallel_threshold)
    {
      const int t = omp_get_thread_num();
      const int nt = omp_get_num_threads();
      const auto [begin, end] = thread_share(n);
      auto& local = scratch_[static_cast<std::size_t>(t)];
      local.clear();
      // About as many pairs as last time: one allocation instead of a dozen as the list grows.
      local.reserve((previous_pairs * (end - begin) / std::max<std::size_t>(n, 1)) * 9 / 8 + 64);
      for (std::size_t a = begin; a < end; ++a) {
        const std::int32_t c = cells.cell_of(a);
        const std::int32_t cx = cells.column_of_cell(c), cy = cells.row_of_cell(c);
        for (std::int32_t oy = std::max(cy - 1, 0); oy <= std::min(cy + 1, cells.rows() - 1); ++oy) {
          for (std::int32_t ox = std::max(cx - 1, 0); ox <= std::min(cx + 1, cells.columns() - 1); ++ox) {
            // A cell's points are in index order, so those after a are a suffix: found by a
            // search instead of a test per point that fails unpredictably for half of them.
            const auto points = cells.points(static_cast<std::size_t>(cells.cell_at(ox, oy)));
            for (const std::int32_t b : points.subspan(after(points, a))) {
              const double dx = x[static_cast<std::size_t>(b)] - x[a], dy = y[static_cast<std::size_t>(b)] - y[a];
              const double reach = radius[a] + radius[static_cast<std::size_t>(b)] + skin;
              if (dx * dx + dy * dy < reach * reach) local.push_back({static_cast<std::int32_t>(a), b});
            }
          }
        }
      }
#pragma omp barrier
#pragma omp single
      {
        std::size_t total = 0;
        for (int u = 0; u < nt; ++u) total += scratch_[static_cast<std::size_t>(u)].size();
        i_.resize(total);
        j_.resize(total);
      }
      std::size_t start = 0;
      for (int u = 0; u < t; ++u) start += scratch_[static_cast<std::size_t>(u)].size();
      for (std::size_t k = 0; k < local.size(); ++k) {
        i_[start + k] = local[k][0];
        j_[start + k] = local[k][1];
      }
    }
    build_offsets(n);
    restore_springs(tag);
  }

  [[nodiscard]] std::size_t size() const noexcept { return i_.size(); }
  [[nodiscard]] const std::int32_t* i() const noexcept { return i_.data(); }
  [[nodiscard]] const std::int32_t* j() const noexcept { return j_.data(); }
  [[nodiscard]] double* spring_t() noexcept { return keep_t_ ? spring_t_.data() : nullptr; }
  [[nodiscard]] double* spring_r() noexcept { return keep_r_ ? spring_r_.data() : nullptr; }
  [[nodiscard]] const double* spring_t() const noexcept { return keep_t_ ? spring_t_.data() : nullptr; }
  [[nodiscard]] const double* spring_r() const noexcept { return keep_r_ ? spring_r_.data() : nullptr; }

  /// Pairs owned by particle a (a is their i): [own_begin(a), own_begin(a + 1)).
  [[nodiscard]] std::int32_t own_begin(std::size_t a) const noexcept { return own_offsets_[a]; }
  /// Pairs in which particle a is j, in pair order.
  [[nodiscard]] std::span<const std::int32_t> reverse(std::size_t a) const noexcept {
    return {rev_pairs_.data() + rev_offsets_[a], static_cast<std::size_t>(rev_offsets_[a + 1] - rev_offsets_[a])};
  }

  /// Writes or reads the list and its springs (see state_archive.hpp). What build() only
  /// uses as scratch is left out.
  template <class Archive>
  void serialize(Archive& a) {
    a.expect("springs kept", std::string(keep_t_ ? "t" : "") + (keep_r_ ? "r" : ""));
    a(i_);
    a(j_);
    a(spring_t_);
    a(spring_r_);
    a(own_offsets_);
    a(rev_offsets_);
    a(rev_pairs_);
  }

  /// Frees what only save_springs() and build() need (the saved springs, each thread's new
  /// pairs, a cursor), so that between rebuilds the list holds its state alone; the next
  /// rebuild allocates them again, each in one piece.
  void release_scratch() noexcept {
    release_storage(saved_other_);
    release_storage(saved_t_);
    release_storage(saved_r_);
    release_storage(saved_offsets_);
    release_storage(cursor_);
    for (auto& s : scratch_) release_storage(s);
  }

  /// Bytes of what save_springs() and build() hold as scratch until release_scratch().
  [[nodiscard]] std::size_t scratch_bytes() const noexcept {
    std::size_t b = capacity_bytes(saved_other_) + capacity_bytes(saved_t_) + capacity_bytes(saved_r_) +
                    capacity_bytes(saved_offsets_) + capacity_bytes(cursor_);
    for (const auto& s : scratch_) b += capacity_bytes(s);
    return b;
  }

  /// Bytes held (pairs, springs, offsets).
  [[nodiscard]] std::size_t bytes() const noexcept {
    return i_.bytes() + j_.bytes() + spring_t_.bytes() + spring_r_.bytes() +
           (own_offsets_.capacity() + rev_offsets_.capacity() + rev_pairs_.capacity()) * sizeof(std::int32_t);
  }

 private:
  void build_offsets(std::size_t n) {
    const std::size_t m = i_.size();
    own_offsets_.assign(n + 1, 0);
    rev_offsets_.assign(n + 1, 0);
    for (std::size_t k = 0; k < m; ++k) {
      ++own_offsets_[static_cast<std::size_t>(i_[k]) + 1];
      ++rev_offsets_[static_cast<std::size_t>(j_[k]) + 1];
    }
    for (std::size_t a = 0; a < n; ++a) {
      own_offsets_[a + 1] += own_offsets_[a];
      rev_offsets_[a + 1] += rev_offsets_[a];
    }
    rev_pairs_.resize(m);
    cursor_.assign(rev_offsets_.begin(), rev_offsets_.end() - 1);
    for (std::size_t k = 0; k < m; ++k)
      rev_pairs_[static_cast<std::size_t>(cursor_[static_cast<std::size_t>(j_[k])]++)] = static_cast<std::int32_t>(k);
  }

  /// How many of `points` (ascending) are <= a.
  [[nodiscard]] static std::size_t after(std::span<const std::int32_t> points, std::size_t a) noexcept {
    const auto ia = static_cast<std::int32_t>(a);
    if (points.empty() || points.back() <= ia) return points.size();
    if (points.front() > ia) return 0;
    return static_cast<std::size_t>(std::upper_bound(points.begin(), points.end(), ia) - points.begin());
  }

  /// Where the spring saved for the pair (first, second), by tags in that order, lies; -1 if none.
  [[nodiscard]] std::ptrdiff_t find_saved(std::int32_t first, std::int32_t second) const noexcept {
    const auto f = static_cast<std::size_t>(first);
    if (f + 1 >= saved_offsets_.size()) return -1;
    for (std::int32_t s = saved_offsets_[f]; s < saved_offsets_[f + 1]; ++s)
      if (saved_other_[static_cast<std::size_t>(s)] == second) return s;
    return -1;
  }

  void restore_springs(std::span<const std::int32_t> tag) {
    const std::size_t m = i_.size();
    if (keep_t_) spring_t_.resize(m, 0.0);
    if (keep_r_) spring_r_.resize(m, 0.0);
    if (!keep_t_ && !keep_r_) return;
    std::fill(spring_t_.begin(), spring_t_.end(), 0.0);
    std::fill(spring_r_.begin(), spring_r_.end(), 0.0);
    if (saved_other_.empty()) return;
#pragma omp parallel for schedule(static) if (m >= parallel_threshold)
    for (std::size_t k = 0; k < m; ++k) {
      const std::int32_t ta = tag[static_cast<std::size_t>(i_[k])], tb = tag[static_cast<std::size_t>(j_[k])];
      // The tangential spring is the force on j along t = perp(n): swapping i and j flips both
      // n and the force, so it keeps its sign. The rolling spring is the moment on i: it flips.
      double sign = 1.0;
      std::ptrdiff_t s = find_saved(ta, tb);
      if (s < 0) {
        s = find_saved(tb, ta);
        sign = -1.0;
      }
      if (s < 0) continue;
      if (keep_t_) spring_t_[k] = saved_t_[static_cast<std::size_t>(s)];
      if (keep_r_) spring_r_[k] = sign * saved_r_[static_cast<std::size_t>(s)];
    }
  }

  bool keep_t_, keep_r_;
  AlignedVector<std::int32_t> i_, j_;
  AlignedVector<double> spring_t_, spring_r_;
  std::vector<std::int32_t> own_offsets_, rev_offsets_, rev_pairs_, cursor_;
  /// The springs save_springs() kept, grouped by the tag of the pair's first particle
  /// [saved_offsets_[tag], saved_offsets_[tag + 1]): the second particle's tag and the springs.
  std::vector<std::int32_t> saved_other_, saved_offsets_;
  std::vector<double> saved_t_, saved_r_;
  std::vector<std::vector<std::array<std::int32_t, 2>>> scratch_;
};

}  // namespace interphase

// A uniform grid of square cells over the particles, built as counts, offsets and a
// permutation (a counting sort by cell), the basis of neighbour search and reordering.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

#include "parallel.hpp"

namespace interphase {

class CellList {
 public:
  /// Bins n points into cells of side at least `min_cell` over their bounding box. The grid
  /// is coarsened if it would hold more than about 4 cells per point (a sparse scene).
  void build(std::span<const double> x, std::span<const double> y, double min_cell) {
    const std::size_t n = x.size();
    double x0 = std::numeric_limits<double>::max(), y0 = x0, x1 = -x0, y1 = -x0;
    for (std::size_t k = 0; k < n; ++k) {
      x0 = std::min(x0, x[k]);
      x1 = std::max(x1, x[k]);
      y0 = std::min(y0, y[k]);
      y1 = std::max(y1, y[k]);
    }
    if (n == 0) x0 = y0 = x1 = y1 = 0.0;
    cell_ = min_cell;
    const double width = x1 - x0, height = y1 - y0;
    const double max_cells = 4.0 * static_cast<double>(std::max<std::size_t>(n, 1)) + 16.0;
    while ((std::floor(width / cell_) + 1.0) * (std::floor(height / cell_) + 1.0) > max_cells) cell_ *= 1.5;
    x0_ = x0;
    y0_ = y0;
    nx_ = static_cast<std::int32_t>(width / cell_) + 1;
    ny_ = static_cast<std::int32_t>(height / cell_) + 1;
    by_columns_ = nx_ > ny_;
    const std::size_t cells = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);

    cell_of_.resize(n);
#pragma omp parallel for schedule(static) if (n >= parallel_threshold)
    for (std::size_t k = 0; k < n; ++k) cell_of_[k] = cell_index(x[k], y[k]);

    offsets_.assign(cells + 1, 0);
    for (std::size_t k = 0; k < n; ++k) ++offsets_[static_cast<std::size_t>(cell_of_[k]) + 1];
    for (std::size_t c = 0; c < cells; ++c) offsets_[c + 1] += offsets_[c];
    order_.resize(n);
    cursor_.assign(offsets_.begin(), offsets_.end() - 1);
    // Stable: within a cell, points keep their index order, so the result is deterministic.
    for (std::size_t k = 0; k < n; ++k)
      order_[static_cast<std::size_t>(cursor_[static_cast<std::size_t>(cell_of_[k])]++)] = static_cast<std::int32_t>(k);
  }

  [[nodiscard]] std::int32_t cell_index(double x, double y) const noexcept {
    const auto cx = std::clamp(static_cast<std::int32_t>((x - x0_) / cell_), 0, nx_ - 1);
    const auto cy = std::clamp(static_cast<std::int32_t>((y - y0_) / cell_), 0, ny_ - 1);
    return cell_at(cx, cy);
  }
  /// The cell in column `cx` and row `cy`. Cells are numbered across the grid's shorter side
  /// first (column by column in a grid wider than tall), so that particles sorted by cell lie
  /// in stripes across it: a particle's neighbours in the next stripe are fewer indices away,
  /// and a cut between two threads' particles runs across the short side, through fewer pairs:
  /// fewer boundary particles, whose sums wait for the other thread (World::end_step_of).
  [[nodiscard]] std::int32_t cell_at(std::int32_t cx, std::int32_t cy) const noexcept {
    return by_columns_ ? cx * ny_ + cy : cy * nx_ + cx;
  }
  [[nodiscard]] std::int32_t column_of_cell(std::int32_t c) const noexcept { return by_columns_ ? c / ny_ : c % nx_; }
  [[nodiscard]] std::int32_t row_of_cell(std::int32_t c) const noexcept { return by_columns_ ? c % ny_ : c / nx_; }
  /// Column and row of the cell holding (x, y), unclamped (may lie outside the grid).
  [[nodiscard]] std::int32_t column(double x) const noexcept {
    return static_cast<std::int32_t>(std::floor((x - x0_) / cell_));
  }
  [[nodiscard]] std::int32_t row(double y) const noexcept {
    return static_cast<std::int32_t>(std::floor((y - y0_) / cell_));
  }

  [[nodiscard]] std::int32_t columns() const noexcept { return nx_; }
  [[nodiscard]] std::int32_t rows() const noexcept { return ny_; }
  [[nodiscard]] double cell_size() const noexcept { return cell_; }
  [[nodiscard]] std::size_t cells() const noexcept { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  /// Points of cell c, in index order.
  [[nodiscard]] std::span<const std::int32_t> points(std::size_t c) const noexcept {
    return {order_.data() + offsets_[c], static_cast<std::size_t>(offsets_[c + 1] - offsets_[c])};
  }
  [[nodiscard]] std::int32_t cell_of(std::size_t k) const noexcept { return cell_of_[k]; }
  /// All points sorted by cell: the permutation that reorders particles for locality.
  [[nodiscard]] std::span<const std::int32_t> order() const noexcept { return order_; }
  /// Bytes held.
  [[nodiscard]] std::size_t bytes() const noexcept {
    return (cell_of_.capacity() + offsets_.capacity() + cursor_.capacity() + order_.capacity()) * sizeof(std::int32_t);
  }

 private:
  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  std::int32_t nx_ = 1, ny_ = 1;
  bool by_columns_ = false;  ///< see cell_at
  std::vector<std::int32_t> cell_of_;
  std::vector<std::int32_t> offsets_;
  std::vector<std::int32_t> cursor_;
  std::vector<std::int32_t> order_;
};

}  // namespace interphase

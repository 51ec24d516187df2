// Square bins over points (particle centroids) for the strain module's searches: counts,
// offsets and a permutation, with the binned coordinates copied in bin order for locality.
// The strain module's own, so that it needs nothing of the engine.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace interphase::strain::detail {

class Bins {
 public:
  /// Bins the points into square bins of side `cell` over their bounding box; the side grows
  /// (by 1.5 at a time) while there would be more than 4 bins per point plus 16.
  void build(std::span<const double> x, std::span<const double> y, double cell) {
    const std::size_t n = x.size();
    x0_ = y0_ = 0.0;
    double x1 = 0.0, y1 = 0.0;
    if (n > 0) {
      const auto [xa, xb] = std::minmax_element(x.begin(), x.end());
      const auto [ya, yb] = std::minmax_element(y.begin(), y.end());
      x0_ = *xa, x1 = *xb, y0_ = *ya, y1 = *yb;
    }
    cell_ = cell > 0.0 ? cell : 1.0;
    const double max_bins = 4.0 * static_cast<double>(n) + 16.0;
    while ((std::floor((x1 - x0_) / cell_) + 1.0) * (std::floor((y1 - y0_) / cell_) + 1.0) > max_bins) cell_ *= 1.5;
    nx_ = static_cast<std::int32_t>((x1 - x0_) / cell_) + 1;
    ny_ = static_cast<std::int32_t>((y1 - y0_) / cell_) + 1;

    std::vector<std::int32_t> bin(n);
    offsets_.assign(static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_) + 1, 0);
    for (std::size_t k = 0; k < n; ++k) {
      const auto c = std::min(static_cast<std::int32_t>((x[k] - x0_) / cell_), nx_ - 1);
      const auto r = std::min(static_cast<std::int32_t>((y[k] - y0_) / cell_), ny_ - 1);
      bin[k] = r * nx_ + c;
      ++offsets_[static_cast<std::size_t>(bin[k]) + 1];
    }
    for (std::size_t b = 1; b < offsets_.size(); ++b) offsets_[b] += offsets_[b - 1];
    std::vector<std::int32_t> cursor(offsets_.begin(), offsets_.end() - 1);
    order_.resize(n);
    for (std::size_t k = 0; k < n; ++k)
      order_[static_cast<std::size_t>(cursor[static_cast<std::size_t>(bin[k])]++)] = static_cast<std::int32_t>(k);
    xs_.resize(n);
    ys_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      xs_[s] = x[static_cast<std::size_t>(order_[s])];
      ys_[s] = y[static_cast<std::size_t>(order_[s])];
    }
  }

  /// Column and row of the bin that would hold (x, y), clamped to [-1, columns()] and
  /// [-1, rows()]: a point outside the bins stays outside, on the correct side.
  [[nodiscard]] std::int32_t column(double x) const noexcept { return clamped((x - x0_) / cell_, nx_); }
  [[nodiscard]] std::int32_t row(double y) const noexcept { return clamped((y - y0_) / cell_, ny_); }
  [[nodiscard]] std::int32_t columns() const noexcept { return nx_; }
  [[nodiscard]] std::int32_t rows() const noexcept { return ny_; }
  [[nodiscard]] double cell() const noexcept { return cell_; }
  [[nodiscard]] double left(std::int32_t c) const noexcept { return x0_ + cell_ * c; }
  [[nodiscard]] double bottom(std::int32_t r) const noexcept { return y0_ + cell_ * r; }

  /// Slots [first, last) of bin (c, r), which must lie inside the bins; slot s holds the point
  /// original_index(s) at (x(s), y(s)).
  [[nodiscard]] std::int32_t first(std::int32_t c, std::int32_t r) const noexcept {
    return offsets_[static_cast<std::size_t>(r * nx_ + c)];
  }
  [[nodiscard]] std::int32_t last(std::int32_t c, std::int32_t r) const noexcept {
    return offsets_[static_cast<std::size_t>(r * nx_ + c) + 1];
  }
  [[nodiscard]] double x(std::int32_t s) const noexcept { return xs_[static_cast<std::size_t>(s)]; }
  [[nodiscard]] double y(std::int32_t s) const noexcept { return ys_[static_cast<std::size_t>(s)]; }
  [[nodiscard]] std::int32_t original_index(std::int32_t s) const noexcept {
    return order_[static_cast<std::size_t>(s)];
  }
  [[nodiscard]] std::span<const std::int32_t> order() const noexcept { return order_; }

  /// Calls f(slot) for every point in the bins overlapping the disc of `radius` about (x, y).
  template <class F>
  void for_each_near(double x, double y, double radius, F&& f) const {
    const std::int32_t c0 = std::max(column(x - radius), 0), c1 = std::min(column(x + radius), nx_ - 1);
    const std::int32_t r0 = std::max(row(y - radius), 0), r1 = std::min(row(y + radius), ny_ - 1);
    for (std::int32_t r = r0; r <= r1; ++r)
      for (std::int32_t s = first(c0, r), end = last(c1, r); s < end; ++s) f(s);  // a row's bins are contiguous
  }

 private:
  [[nodiscard]] static std::int32_t clamped(double t, std::int32_t n) noexcept {
    return static_cast<std::int32_t>(std::clamp(std::floor(t), -1.0, static_cast<double>(n)));
  }

  double x0_ = 0.0, y0_ = 0.0, cell_ = 1.0;
  std::int32_t nx_ = 1, ny_ = 1;
  std::vector<std::int32_t> offsets_{0, 0};
  std::vector<std::int32_t> order_;
  std::vector<double> xs_, ys_;
};

}  // namespace interphase::strain::detail

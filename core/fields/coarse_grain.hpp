// Sums of sources spread on a grid by a kernel: a source at a point (a particle's area, mass,
// momentum) or along a segment (a contact's force times its branch vector, spread along the
// branch as Goldhirsch's line integral asks). Each of a fixed number of channels becomes a
// density per unit area whose sum over the grid, times the cell area, is the sum of its
// sources exactly (to rounding): the field's integral is the discrete sum it coarse-grains.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <stdexcept>
#include <vector>

#include "../strain/grid.hpp"
#include "kernel.hpp"

namespace interphase::fields {

class Accumulator {
 public:
  Accumulator(const strain::Grid& grid, const Kernel& kernel, std::size_t channels)
      : grid_(grid), kernel_(kernel), channels_(channels), sums_(grid.size() * channels, 0.0) {}

  [[nodiscard]] const strain::Grid& grid() const noexcept { return grid_; }
  [[nodiscard]] std::size_t channels() const noexcept { return channels_; }

  /// Adds `values` (one per channel) at (x, y).
  void add_point(double x, double y, std::span<const double> values) {
    check(values);
    stencil_.place(grid_, kernel_, x, y);
    deposit(values, 1.0);
  }

  /// Adds `values` spread evenly along the segment from a to b: the integral over s in [0, 1]
  /// of the kernel at a + s (b - a), by the midpoint rule on pieces no longer than half the
  /// smallest of the width and the spacings (a point source for a segment of no length).
  void add_segment(double ax, double ay, double bx, double by, std::span<const double> values) {
    check(values);
    const double length = std::hypot(bx - ax, by - ay);
    const double piece = 0.5 * std::min({kernel_.width, grid_.dx, grid_.dy});
    const auto n = static_cast<int>(std::max(1.0, std::ceil(length / piece)));
    for (int q = 0; q < n; ++q) {
      const double s = (q + 0.5) / n;
      stencil_.place(grid_, kernel_, ax + s * (bx - ax), ay + s * (by - ay));
      deposit(values, 1.0 / n);
    }
  }

  /// Channel c at grid point k, per unit area.
  [[nodiscard]] double at(std::size_t k, std::size_t c) const noexcept { return sums_[k * channels_ + c]; }

 private:
  void check(std::span<const double> values) const {
    if (values.size() != channels_) throw std::invalid_argument("fields::Accumulator: one value per channel");
  }
  void deposit(std::span<const double> values, double share) {
    const double per_area = share / (grid_.dx * grid_.dy);
    stencil_.for_each(grid_, [&](std::size_t k, double w) {
      double* out = sums_.data() + k * channels_;
      for (std::size_t c = 0; c < channels_; ++c) out[c] += values[c] * w * per_area;
    });
  }

  strain::Grid grid_;
  Kernel kernel_;
  std::size_t channels_;
  std::vector<double> sums_;  ///< point-major: sums_[k * channels + c]
  Stencil stencil_;
};

}  // namespace interphase::fields

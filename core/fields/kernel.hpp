// The coarse-graining kernels (Goldhirsch 2010; Weinhart et al. 2012): a Gaussian and Lucy's
// polynomial, of one width w each, and their weights on the points of a grid near a source.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "../error.hpp"
#include "../strain/grid.hpp"

namespace interphase::fields {

enum class KernelShape { gaussian, lucy };

[[nodiscard]] inline std::string_view kernel_name(KernelShape s) noexcept {
  return s == KernelShape::gaussian ? "gaussian" : "lucy";
}

/// A kernel of width w: the Gaussian of standard deviation w in each direction, cut off at 4 w
/// in x and in y, or Lucy's (1 + 3 r/c)(1 - r/c)^3 for r < c with c = sqrt(56/5) w, the
/// radius at which its second moment <r^2> = 5 c^2 / 28 equals the Gaussian's 2 w^2: the two
/// smooth alike at the same width.
struct Kernel {
  KernelShape shape = KernelShape::gaussian;
  double width = 0.0;  ///< w, m

  /// How far from its source the kernel reaches, m.
  [[nodiscard]] double reach() const noexcept {
    return shape == KernelShape::gaussian ? 4.0 * width : std::sqrt(56.0 / 5.0) * width;
  }
  /// The kernel at offset (dx, dy), up to a constant factor (weights are normalised on the grid).
  [[nodiscard]] double operator()(double dx, double dy) const noexcept {
    if (shape == KernelShape::gaussian) return gaussian(dx) * gaussian(dy);
    const double c = reach(), r = std::sqrt(dx * dx + dy * dy) / c;
    if (r >= 1.0) return 0.0;
    const double m = 1.0 - r;
    return (1.0 + 3.0 * r) * m * m * m;
  }
  /// The Gaussian's factor along one axis (zero past the reach).
  [[nodiscard]] double gaussian(double d) const noexcept {
    const double u = d / width;
    return std::abs(u) > 4.0 ? 0.0 : std::exp(-0.5 * u * u);
  }
};

/// A kernel's weights on the grid points near one source: points [i0, i1) x [j0, j1) with
/// weight w[(j - j0) * (i1 - i0) + (i - i0)], summing to one. A source whose kernel touches no
/// point (narrower than the spacing, or off the grid) gives all its weight to the nearest one,
/// so every source is counted whole: the sum of a field over the grid, times the cell area,
/// is the sum of what was spread (the branch-line integral's exactness rests on it).
class Stencil {
 public:
  void place(const strain::Grid& g, const Kernel& k, double x, double y) {
    const double reach = k.reach();
    const auto first = [](double lo, double h, double at) {
      return static_cast<std::int32_t>(std::ceil((at - lo) / h));
    };
    const auto last = [](double lo, double h, double at) {
      return static_cast<std::int32_t>(std::floor((at - lo) / h));
    };
    i0_ = std::max(first(g.x0, g.dx, x - reach), 0);
    i1_ = std::min(last(g.x0, g.dx, x + reach), g.nx - 1) + 1;
    j0_ = std::max(first(g.y0, g.dy, y - reach), 0);
    j1_ = std::min(last(g.y0, g.dy, y + reach), g.ny - 1) + 1;
    weights_.clear();
    double sum = 0.0;
    if (i1_ > i0_ && j1_ > j0_) {
      weights_.resize(static_cast<std::size_t>(i1_ - i0_) * static_cast<std::size_t>(j1_ - j0_));
      if (k.shape == KernelShape::gaussian) {
        // Separable: one row and one column of factors, then their products.
        along_x_.resize(static_cast<std::size_t>(i1_ - i0_));
        for (std::int32_t i = i0_; i < i1_; ++i) along_x_[static_cast<std::size_t>(i - i0_)] = k.gaussian(g.x(i) - x);
        std::size_t at = 0;
        for (std::int32_t j = j0_; j < j1_; ++j) {
          const double fy = k.gaussian(g.y(j) - y);
          for (const double fx : along_x_) sum += weights_[at++] = fx * fy;
        }
      } else {
        std::size_t at = 0;
        for (std::int32_t j = j0_; j < j1_; ++j)
          for (std::int32_t i = i0_; i < i1_; ++i) sum += weights_[at++] = k(g.x(i) - x, g.y(j) - y);
      }
    }
    if (!(sum > 0.0)) {
      i0_ = std::clamp(static_cast<std::int32_t>(std::lround((x - g.x0) / g.dx)), 0, g.nx - 1);
      j0_ = std::clamp(static_cast<std::int32_t>(std::lround((y - g.y0) / g.dy)), 0, g.ny - 1);
      i1_ = i0_ + 1;
      j1_ = j0_ + 1;
      weights_.assign(1, 1.0);
      return;
    }
    for (double& w : weights_) w /= sum;
  }

  /// Calls f(grid index, weight) for every point of the stencil with a weight.
  template <class F>
  void for_each(const strain::Grid& g, F&& f) const {
    std::size_t at = 0;
    for (std::int32_t j = j0_; j < j1_; ++j)
      for (std::int32_t i = i0_; i < i1_; ++i, ++at)
        if (weights_[at] != 0.0) f(g.index(i, j), weights_[at]);
  }

 private:
  std::int32_t i0_ = 0, i1_ = 0, j0_ = 0, j1_ = 0;
  std::vector<double> weights_, along_x_;
};

/// Throws InputError unless `width` is a positive finite number (`what` names it).
inline void check_width(double width, std::string_view what) {
  if (!(width > 0.0) || !std::isfinite(width))
    throw InputError(std::string(what) + ": the kernel's width must be a positive number, got " +
                     strain::detail::shortest(width));
}

}  // namespace interphase::fields

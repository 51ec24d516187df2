// The rectangular grid of points over the reference configuration on which strain is computed
// (Section 3.2, Figure 3.1): uniform spacing dx, dy, points stored row by row (x fastest).
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>

#include "../error.hpp"
#include "particles.hpp"

namespace interphase::strain {

namespace detail {
/// The shortest text that reads back to the same double, for messages.
[[nodiscard]] inline std::string shortest(double v) {
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof buf, v).ptr};
}
}  // namespace detail

/// An axis-aligned rectangle [x0, x1] x [y0, y1].
struct Bounds {
  double x0 = 0.0, y0 = 0.0, x1 = 0.0, y1 = 0.0;
  [[nodiscard]] bool contains(double x, double y) const noexcept { return x >= x0 && x <= x1 && y >= y0 && y <= y1; }
};

/// The extent of the particles themselves (centroids +- radius); an empty set gives all zeros.
[[nodiscard]] inline Bounds extent_of(const Particles& p) noexcept {
  if (p.size() == 0) return {};
  Bounds b{std::numeric_limits<double>::max(), std::numeric_limits<double>::max(),
           std::numeric_limits<double>::lowest(), std::numeric_limits<double>::lowest()};
  for (std::size_t k = 0; k < p.size(); ++k) {
    b.x0 = std::min(b.x0, p.x[k] - p.radius[k]);
    b.x1 = std::max(b.x1, p.x[k] + p.radius[k]);
    b.y0 = std::min(b.y0, p.y[k] - p.radius[k]);
    b.y1 = std::max(b.y1, p.y[k] + p.radius[k]);
  }
  return b;
}

struct Grid {
  double x0 = 0.0, y0 = 0.0;  ///< the first point
  double dx = 1.0, dy = 1.0;
  std::int32_t nx = 0, ny = 0;

  [[nodiscard]] std::size_t size() const noexcept {
    return static_cast<std::size_t>(nx) * static_cast<std::size_t>(ny);
  }
  [[nodiscard]] std::size_t index(std::int32_t i, std::int32_t j) const noexcept {
    return static_cast<std::size_t>(j) * static_cast<std::size_t>(nx) + static_cast<std::size_t>(i);
  }
  [[nodiscard]] std::int32_t column(std::size_t k) const noexcept {
    return static_cast<std::int32_t>(k % static_cast<std::size_t>(nx));
  }
  [[nodiscard]] std::int32_t row(std::size_t k) const noexcept {
    return static_cast<std::int32_t>(k / static_cast<std::size_t>(nx));
  }
  [[nodiscard]] double x(std::int32_t i) const noexcept { return x0 + dx * i; }
  [[nodiscard]] double y(std::int32_t j) const noexcept { return y0 + dy * j; }
  [[nodiscard]] double x_of(std::size_t k) const noexcept { return x(column(k)); }
  [[nodiscard]] double y_of(std::size_t k) const noexcept { return y(row(k)); }
  friend bool operator==(const Grid&, const Grid&) = default;
};

/// The grid of spacing dx, dy over `b`: at least two points a side, centred on the rectangle
/// (equal margins, each under one spacing). Throws InputError for a spacing that is not a
/// positive finite number or a grid of more than 2^31 - 1 points.
[[nodiscard]] inline Grid grid_over(const Bounds& b, double dx, double dy) {
  const auto axis = [](double lo, double hi, double h, const char* name, double& first) {
    if (!(h > 0.0) || !std::isfinite(h))
      throw InputError(std::string("grid spacing ") + name + ": must be a positive number, got " + detail::shortest(h));
    const double width = std::max(hi - lo, 0.0);
    const double n = std::max(std::floor(width / h) + 1.0, 2.0);
    if (n > static_cast<double>(std::numeric_limits<std::int32_t>::max()))
      throw InputError(std::string("grid spacing ") + name + ": " + detail::shortest(h) +
                       " is too fine for the extent " + detail::shortest(width));
    first = lo + 0.5 * (width - (n - 1.0) * h);
    return static_cast<std::int32_t>(n);
  };
  Grid g;
  g.dx = dx;
  g.dy = dy;
  g.nx = axis(b.x0, b.x1, dx, "dx", g.x0);
  g.ny = axis(b.y0, b.y1, dy, "dy", g.y0);
  if (static_cast<double>(g.nx) * static_cast<double>(g.ny) >
      static_cast<double>(std::numeric_limits<std::int32_t>::max()))
    throw InputError("grid spacing: " + std::to_string(g.nx) + " x " + std::to_string(g.ny) +
                     " points is more than 2^31 - 1; use a coarser spacing");
  return g;
}

}  // namespace interphase::strain

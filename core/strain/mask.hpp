// Which grid points lie inside the sample: a user's predicate (a polygon, a rectangle, any
// callable) and an automatic rule for points far from every particle (above the top wall, in
// the rough surface, beyond the edges). Masked points get no strain.
#pragma once

#include <array>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "grid.hpp"
#include "owner.hpp"

namespace interphase::strain {

/// The default of the automatic mask: a point whose least d/r (Eq. 3-3) exceeds 2 is outside
/// the sample, i.e. it is farther than one own radius from the surface of every particle.
/// Points in the voids of a dense packing stay well below it (about 1.15 to 1.5).
inline constexpr double default_mask_ratio = 2.0;

/// A sample-region predicate: true for points (x, y) inside the sample.
template <class P>
concept SamplePredicate = std::predicate<const P&, double, double>;

/// Every point is inside (only the automatic mask applies).
struct Everywhere {
  constexpr bool operator()(double, double) const noexcept { return true; }
};

/// Inside a closed polygon (even-odd rule; vertices in either order; points exactly on an
/// edge may fall either way).
struct Polygon {
  std::vector<std::array<double, 2>> vertices;
  [[nodiscard]] bool operator()(double x, double y) const noexcept {
    bool in = false;
    for (std::size_t i = 0, j = vertices.size() - 1; i < vertices.size(); j = i++) {
      const auto& a = vertices[i];
      const auto& b = vertices[j];
      if ((a[1] > y) != (b[1] > y) && x < a[0] + (y - a[1]) * (b[0] - a[0]) / (b[1] - a[1])) in = !in;
    }
    return in;
  }
};

/// Inside a rectangle (edges included).
struct Rectangle {
  Bounds bounds;
  [[nodiscard]] bool operator()(double x, double y) const noexcept { return bounds.contains(x, y); }
};

/// 1 for grid points inside the sample: `inside(x, y)` holds and the owner's d/r is at most
/// `max_ratio` (pass infinity to switch the automatic rule off).
template <SamplePredicate P = Everywhere>
[[nodiscard]] std::vector<std::uint8_t> sample_mask(const Grid& grid, std::span<const Owner> owners,
                                                    const P& inside = {}, double max_ratio = default_mask_ratio) {
  std::vector<std::uint8_t> mask(grid.size());
  for (std::size_t k = 0; k < grid.size(); ++k)
    mask[k] = owners[k].index >= 0 && owners[k].ratio <= max_ratio && inside(grid.x_of(k), grid.y_of(k));
  return mask;
}

}  // namespace interphase::strain

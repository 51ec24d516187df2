// Falk and Langer's (1998) non-affine displacement D2min of each particle: the residual of the
// best affine map of its neighbours' relative positions from a reference to the current
// configuration, neighbours being the particles within a cutoff in the reference.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <unordered_map>
#include <vector>

namespace interphase::fields {

/// Positions of the same particles in two configurations, index k the same particle in both.
struct MotionPair {
  std::span<const double> x0, y0;  ///< reference
  std::span<const double> x, y;    ///< current
};

/// For each particle i, with neighbours j at reference distance below `cutoff`, d0 = x0_j -
/// x0_i and d = x_j - x_i: J = (sum d d0^T)(sum d0 d0^T)^-1 minimises sum |d - J d0|^2 and
/// D2min_i is that minimum over the number of neighbours, m^2 (the mean squared non-affine
/// displacement). NaN for a particle whose neighbours do not span the plane (fewer than two,
/// or all in a line). Zero, to rounding, for any affine motion of the whole.
[[nodiscard]] inline std::vector<double> d2min(const MotionPair& m, double cutoff) {
  const std::size_t n = m.x0.size();
  std::vector<double> out(n, std::numeric_limits<double>::quiet_NaN());
  if (n == 0 || !(cutoff > 0.0)) return out;
  // Reference positions binned in square cells of the cutoff: neighbours lie in the 3 x 3 block.
  const auto cell_of = [&](double v) { return static_cast<std::int64_t>(std::floor(v / cutoff)); };
  const auto key = [](std::int64_t cx, std::int64_t cy) {
    return (static_cast<std::uint64_t>(cx) << 32) ^ (static_cast<std::uint64_t>(cy) & 0xffffffffu);
  };
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> cells;
  cells.reserve(n);
  for (std::size_t k = 0; k < n; ++k) cells[key(cell_of(m.x0[k]), cell_of(m.y0[k]))].push_back(k);
  const double c2 = cutoff * cutoff;
  // f(ax, ay, bx, by) for each neighbour j of i: a = x0_j - x0_i, b = x_j - x_i.
  const auto for_each_neighbour = [&](std::size_t i, auto&& f) {
    const std::int64_t cx = cell_of(m.x0[i]), cy = cell_of(m.y0[i]);
    for (std::int64_t ox = -1; ox <= 1; ++ox)
      for (std::int64_t oy = -1; oy <= 1; ++oy) {
        const auto it = cells.find(key(cx + ox, cy + oy));
        if (it == cells.end()) continue;
        for (const std::size_t j : it->second) {
          const double ax = m.x0[j] - m.x0[i], ay = m.y0[j] - m.y0[i];
          if (j != i && ax * ax + ay * ay < c2) f(ax, ay, m.x[j] - m.x[i], m.y[j] - m.y[i]);
        }
      }
  };
  for (std::size_t i = 0; i < n; ++i) {
    // X = sum d d0^T and Y = sum d0 d0^T.
    double xxx = 0, xxy = 0, xyx = 0, xyy = 0, yxx = 0, yxy = 0, yyy = 0;
    std::size_t count = 0;
    for_each_neighbour(i, [&](double ax, double ay, double bx, double by) {
      xxx += bx * ax, xxy += bx * ay, xyx += by * ax, xyy += by * ay;
      yxx += ax * ax, yxy += ax * ay, yyy += ay * ay;
      ++count;
    });
    const double det = yxx * yyy - yxy * yxy;
    if (count < 2 || !(det > 1e-12 * (yxx * yyy))) continue;
    // J = X Y^-1.
    const double ixx = yyy / det, ixy = -yxy / det, iyy = yxx / det;
    const double jxx = xxx * ixx + xxy * ixy, jxy = xxx * ixy + xxy * iyy;
    const double jyx = xyx * ixx + xyy * ixy, jyy = xyx * ixy + xyy * iyy;
    // Summed again rather than expanded (sum |d|^2 - tr(J X^T)) so that rounding cannot make
    // it negative or leave a residue where the motion is affine.
    double residual = 0.0;
    for_each_neighbour(i, [&](double ax, double ay, double bx, double by) {
      const double ex = bx - (jxx * ax + jxy * ay), ey = by - (jyx * ax + jyy * ay);
      residual += ex * ex + ey * ey;
    });
    out[i] = residual / static_cast<double>(count);
  }
  return out;
}

}  // namespace interphase::fields

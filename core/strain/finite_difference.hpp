// The displacement gradient on the grid by finite differences: central differences, one-sided
// at the grid's edges and beside masked points, so that points outside the sample never enter.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "grid.hpp"
#include "tensor.hpp"

namespace interphase::strain {

namespace detail {
/// d/ds of (ux, uy) along one grid direction at point k, whose neighbours are k - step and
/// k + step (each usable or not), spacing h. Central difference when both are usable, forward
/// or backward when one is, nothing when neither is.
struct Slope {
  double ux, uy;
};
[[nodiscard]] inline std::optional<Slope> slope(std::span<const double> ux, std::span<const double> uy, std::size_t k,
                                                std::size_t step, bool before, bool after, double h) noexcept {
  if (!before && !after) return std::nullopt;
  const std::size_t lo = before ? k - step : k, hi = after ? k + step : k;
  const double span = h * static_cast<double>((before ? 1 : 0) + (after ? 1 : 0));
  return Slope{(ux[hi] - ux[lo]) / span, (uy[hi] - uy[lo]) / span};
}
}  // namespace detail

/// The gradient at inside point k from the displacements (ux, uy) of the grid points, using
/// only neighbours that are inside. Empty when a direction has no inside neighbour.
[[nodiscard]] inline std::optional<Gradient> grid_gradient(const Grid& g, std::span<const double> ux,
                                                           std::span<const double> uy,
                                                           std::span<const std::uint8_t> inside,
                                                           std::size_t k) noexcept {
  const std::int32_t i = g.column(k), j = g.row(k);
  const std::size_t row = static_cast<std::size_t>(g.nx);
  const auto sx = detail::slope(ux, uy, k, 1, i > 0 && inside[k - 1], i + 1 < g.nx && inside[k + 1], g.dx);
  const auto sy = detail::slope(ux, uy, k, row, j > 0 && inside[k - row], j + 1 < g.ny && inside[k + row], g.dy);
  if (!sx || !sy) return std::nullopt;
  return Gradient{sx->ux, sy->ux, sx->uy, sy->uy};
}

}  // namespace interphase::strain

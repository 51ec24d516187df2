// Finite differences (core/strain/finite_difference.hpp): central inside, one-sided at edges and
// beside masked points, exact for a linear field.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <vector>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE(
    "Finite differences are central inside, one-sided at edges and beside masked points, exact for a linear field",
    "[strain]") {
  const Grid g{0.0, 0.0, 0.5, 0.25, 8, 7};
  std::vector<double> ux(g.size()), uy(g.size());
  std::vector<std::uint8_t> inside(g.size(), 1);
  for (std::size_t k = 0; k < g.size(); ++k) {
    ux[k] = 2.0 * g.x_of(k) - 3.0 * g.y_of(k) + 1.0;
    uy[k] = 0.5 * g.x_of(k) + 4.0 * g.y_of(k);
  }
  for (const std::size_t hole : {g.index(2, 2), g.index(4, 3), g.index(5, 4)}) {
    inside[hole] = 0;
    ux[hole] = uy[hole] = 1e9;  // garbage that must never be read
  }
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (!inside[k]) continue;
    const auto h = grid_gradient(g, ux, uy, inside, k);
    REQUIRE(h.has_value());
    CHECK_THAT(h->xx, within_abs(2.0, 1e-12));
    CHECK_THAT(h->xy, within_abs(-3.0, 1e-12));
    CHECK_THAT(h->yx, within_abs(0.5, 1e-12));
    CHECK_THAT(h->yy, within_abs(4.0, 1e-12));
  }
  inside[g.index(1, 0)] = 0;  // the corner (0, 0) now has no neighbour along x
  CHECK_FALSE(grid_gradient(g, ux, uy, inside, g.index(0, 0)).has_value());
}

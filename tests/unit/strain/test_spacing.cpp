// Grid spacing (core/strain/spacing.hpp, grid.hpp): the grid covers the particles' extent,
// centred, at the spacing its policy gives; a bad spacing is refused.
#include <catch2/catch.hpp>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;
using Catch::Matchers::Contains;

TEST_CASE("The grid covers the particles' extent, centred, at the spacing its policy gives", "[strain]") {
  const Assembly a = lattice_packing(20, 10, 2);
  const Particles p = a.view();
  const double d50 = median_diameter(p);
  CHECK(d50 > 0.35 * mm);
  CHECK(d50 < 1.05 * mm);
  const Grid g = grid_over(p, RelativeSpacing{});
  CHECK(g.dx == d50);
  CHECK(g.dy == d50);
  const Bounds e = extent_of(p);
  CHECK_THAT(g.x0 - e.x0, within_abs(e.x1 - g.x(g.nx - 1), 1e-15));  // equal margins
  CHECK(g.x0 - e.x0 < g.dx);
  CHECK(g.x0 >= e.x0);
  const Grid paper = grid_over(p, AbsoluteSpacing{});
  CHECK(paper.dx == 0.64 * mm);
  CHECK(paper.dy == 0.7 * mm);
  CHECK_THROWS_AS(grid_over(p, AbsoluteSpacing{0.0, 1.0}), InputError);
  CHECK_THROWS_WITH(grid_over(p, AbsoluteSpacing{1e-3, -1.0}), Contains("dy: must be a positive number"));
}

// Masks (core/strain/mask.hpp): points outside a polygon, and points far from every particle,
// get no strain.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <limits>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE("Points outside the sample are masked: by a polygon, and automatically far from every particle", "[strain]") {
  const Assembly ref = lattice_packing(30, 20, 6);
  const Particles p = ref.view();
  Bounds wide = extent_of(p);
  wide.y1 += 5 * mm;  // a strip above the packing, as above a top wall
  const Grid g = grid_over(wide, 0.35 * mm, 0.35 * mm);
  const Polygon below{{{-1.0, -1.0}, {1.0, -1.0}, {1.0, 6 * mm}, {-1.0, 6 * mm}}};
  const StrainField f = compute_strain<GreenStrain>(p, p, g, NearestRatio{}, below);
  const StrainField automatic = compute_strain<GreenStrain>(p, p, g);
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g.y_of(k) > 6 * mm) REQUIRE_FALSE(f.inside[k]);
    if (f.owner[k].ratio > default_mask_ratio) REQUIRE_FALSE(automatic.inside[k]);
    if (!f.inside[k]) REQUIRE(std::isnan(f.strain[k].xx));
  }
  CHECK(f.count_inside() < automatic.count_inside());
  CHECK(automatic.count_inside() < g.size());
  const StrainField everything =
      compute_strain<GreenStrain>(p, p, g, NearestRatio{}, Everywhere{}, std::numeric_limits<double>::infinity());
  CHECK(everything.count_inside() == g.size());
}

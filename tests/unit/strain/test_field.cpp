// Strain fields (core/strain/field.hpp): the increment between two snapshots.
#include <catch2/catch.hpp>

#include <cstddef>
#include <stdexcept>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE("The strain between any two snapshots is the increment: reference -> B -> C", "[strain]") {
  const Assembly a = lattice_packing(40, 30, 9);
  const Gradient hb{0.0, 2.0e-3, 0.0, 0.0}, hc{0.0, 5.0e-3, 0.0, 0.0};
  const Assembly b = affinely(a, hb), c = affinely(a, hc);
  // Over the reference grid: the small-strain increment is the difference of the two fields.
  const StrainField ab = strain_of<SmallStrain>(a, b), ac = strain_of<SmallStrain>(a, c);
  const StrainField bc = increment(ab, ac);
  for (std::size_t k = 0; k < bc.size(); ++k) {
    if (!bc.inside[k]) continue;
    REQUIRE_THAT(bc.strain[k].xy, within_abs(ac.strain[k].xy - ab.strain[k].xy, 1e-15));
    REQUIRE_THAT(bc.ux[k], within_abs(ac.ux[k] - ab.ux[k], 1e-15));
  }
  CHECK_THAT(interior_mean(bc, 2 * mm).xy, within_abs(1.5e-3, 0.05e-3));
  // Directly from B to C, over B's grid.
  CHECK_THAT(interior_mean(strain_of<SmallStrain>(b, c), 2 * mm).xy, within_abs(1.5e-3, 0.05e-3));
  CHECK_THROWS_AS(increment(ab, strain_of<SmallStrain>(a, c, 1.0)), std::invalid_argument);
}

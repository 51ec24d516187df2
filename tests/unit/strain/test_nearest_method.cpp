// The paper's nearest-d/r method (core/strain/nearest_method.hpp, Eqs. 3-1 to 3-4) on rigid and
// affine motions of a packing.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstddef>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE(
    "A rigid translation and rotation of the assembly, particles turning with it, gives zero Green strain "
    "everywhere and exactly cos(theta) - 1 small strain",
    "[strain]") {
  const double theta = GENERATE(0.05, -0.7, 2.5);
  const Assembly ref = lattice_packing(30, 20, 7);
  const double c = std::cos(theta), s = std::sin(theta), cx = 8 * mm, cy = 5 * mm;
  const Assembly cur = moved(
      ref,
      [&](double x, double y) {
        return std::array{cx + c * (x - cx) - s * (y - cy) + 3 * mm, cy + s * (x - cx) + c * (y - cy) - 1 * mm};
      },
      theta);
  INFO("theta = " << theta);

  const StrainField green = strain_of<GreenStrain>(ref, cur);
  CHECK(green.count_inside() > 0.9 * static_cast<double>(green.size()));
  CHECK(max_abs_strain(green) < 1e-12);

  const StrainField small = strain_of<SmallStrain>(ref, cur);
  for (std::size_t k = 0; k < small.size(); ++k) {
    if (!small.inside[k]) continue;
    REQUIRE_THAT(small.strain[k].xx, within_abs(c - 1.0, 1e-12));
    REQUIRE_THAT(small.strain[k].yy, within_abs(c - 1.0, 1e-12));
    REQUIRE_THAT(small.strain[k].xy, within_abs(0.0, 1e-12));
  }
}

TEST_CASE("An affinely deformed packing gives the applied strain on average over the interior", "[strain]") {
  const Gradient h{1.0e-3, 2.0e-3, 0.5e-3, -1.5e-3};
  const Assembly ref = lattice_packing(40, 30, 3);
  const Assembly cur = affinely(ref, h);
  const double spacing = GENERATE(1.0, 0.25);
  INFO("spacing " << spacing << " D50");

  const SymmetricStrain small = interior_mean(strain_of<SmallStrain>(ref, cur, spacing), 2 * mm);
  const SymmetricStrain exact = SmallStrain::of(h);
  CHECK_THAT(small.xx, within_abs(exact.xx, 0.03 * 1e-3));
  CHECK_THAT(small.yy, within_abs(exact.yy, 0.03 * 1e-3));
  CHECK_THAT(small.xy, within_abs(exact.xy, 0.03 * 1e-3));

  const SymmetricStrain green = interior_mean(strain_of<GreenStrain>(ref, cur, spacing), 2 * mm);
  const SymmetricStrain exact_green = GreenStrain::of(h);
  CHECK_THAT(green.xx, within_abs(exact_green.xx, 0.03 * 1e-3));
  CHECK_THAT(green.yy, within_abs(exact_green.yy, 0.03 * 1e-3));
  CHECK_THAT(green.xy, within_abs(exact_green.xy, 0.03 * 1e-3));
}

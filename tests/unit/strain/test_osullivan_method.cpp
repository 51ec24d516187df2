// O'Sullivan's 2003 method (core/strain/osullivan_method.hpp): the affine strain at every
// interior point, zero for a rigid motion.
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

TEST_CASE("The O'Sullivan method returns the affine strain at every interior point and zero for a rigid motion",
          "[strain]") {
  const Assembly ref = lattice_packing(40, 30, 5);
  const Gradient h{1.0e-3, 2.0e-3, 0.5e-3, -1.5e-3};
  const Assembly cur = affinely(ref, h);
  const StrainField f = strain_of<GreenStrain>(ref, cur, 0.5, OSullivan2003{});
  CHECK(f.method == "osullivan");
  CHECK(f.count_inside() > 0.9 * static_cast<double>(f.size()));
  const SymmetricStrain exact = GreenStrain::of(h);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!f.inside[k]) continue;
    REQUIRE_THAT(f.strain[k].xx, within_abs(exact.xx, 1e-12));
    REQUIRE_THAT(f.strain[k].yy, within_abs(exact.yy, 1e-12));
    REQUIRE_THAT(f.strain[k].xy, within_abs(exact.xy, 1e-12));
  }

  const Assembly shifted = moved(ref, [](double x, double y) { return std::array{x + 2 * mm, y - 0.5 * mm}; });
  CHECK(max_abs_strain(strain_of<SmallStrain>(ref, shifted, 0.5, OSullivan2003{})) < 1e-12);

  const double c = std::cos(0.4), s = std::sin(0.4);
  const Assembly turned = moved(
      ref,
      [&](double x, double y) {
        return std::array{c * x - s * y, s * x + c * y};
      },
      0.4);
  CHECK(max_abs_strain(strain_of<GreenStrain>(ref, turned, 0.5, OSullivan2003{})) < 1e-11);
}

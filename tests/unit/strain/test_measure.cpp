// Strain measures (core/strain/measure.hpp): small and Green strains agree to first order.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <utility>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE("Small and Green strains agree to first order: their difference shrinks with the square of the deformation",
          "[strain]") {
  const Assembly ref = lattice_packing(30, 20, 11);
  const auto wavy = [&](double amplitude) {
    return moved(ref, [&](double x, double y) {
      return std::array{x + amplitude * (3 * mm * std::sin(x / (4 * mm)) + y),
                        y + amplitude * 2 * mm * std::cos(y / (3 * mm))};
    });
  };
  const auto difference = [&](double amplitude) {
    const Assembly cur = wavy(amplitude);
    const StrainField e = strain_of<SmallStrain>(ref, cur), g = strain_of<GreenStrain>(ref, cur);
    double d = 0.0, size = 0.0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      if (!e.inside[k]) continue;
      const SymmetricStrain diff = g.strain[k] - e.strain[k];
      d = std::max({d, std::abs(diff.xx), std::abs(diff.yy), std::abs(diff.xy)});
      size = std::max({size, std::abs(e.strain[k].xx), std::abs(e.strain[k].yy), std::abs(e.strain[k].xy)});
    }
    return std::pair{d, size};
  };
  const auto [d1, e1] = difference(1e-4);
  const auto [d2, e2] = difference(1e-3);
  CHECK(d1 < 1e-3 * e1);                        // second order: relative difference of the order of the strain
  CHECK_THAT(d2 / d1, within_rel(100.0, 0.1));  // ten times the deformation, a hundred times the difference
  CHECK_THAT(e2 / e1, within_rel(10.0, 0.01));
}

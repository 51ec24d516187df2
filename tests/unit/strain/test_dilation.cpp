// The dilation angle and the strain increment direction (core/strain/dilation.hpp), of a tensor
// and measured over a region of a strain increment.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE(
    "psi and beta of simple shear with dilation: psi = asin(dv / sqrt(dv^2 + g^2)), beta = 45 - psi/2 in the paper's "
    "frame",
    "[strain]") {
  const double g = 0.01, dv = 0.001;
  const double psi = std::asin(dv / std::hypot(dv, g)) * 180.0 / std::numbers::pi;
  const DilationEstimate paper = dilation_of({0.0, dv, 0.5 * g}, BetaFrom::minus_x);
  CHECK_THAT(paper.psi_deg, within_abs(psi, 1e-10));
  CHECK(paper.psi_deg > 0.0);  // dilation
  CHECK_THAT(paper.beta_deg, within_abs(45.0 - psi / 2.0, 1e-10));
  CHECK_THAT(dilation_of({0.0, dv, 0.5 * g}).beta_deg, within_abs(psi / 2.0 - 45.0, 1e-10));  // from +x
  CHECK(dilation_of({0.0, -dv, 0.5 * g}).psi_deg < 0.0);                                      // contraction
  CHECK(dilation_of({1e-3, 1e-3, 0.0}).psi_deg == 90.0);  // no zero-extension direction: clamped
  CHECK(std::isnan(dilation_of({}).psi_deg));

  // The same from particles: the lower boundary moved towards -x, the sample dilating,
  // between two snapshots after the start (A -> B -> C).
  const Assembly a = lattice_packing(40, 30, 12);
  const auto sheared = [&](double shear) { return affinely(a, {0.0, shear, 0.0, 0.1 * shear}); };
  const Assembly b = sheared(0.002), c = sheared(0.002 + g);
  const StrainField inc = increment(strain_of<SmallStrain>(a, b), strain_of<SmallStrain>(a, c));
  const Bounds region{4 * mm, 4 * mm, 24 * mm, 14 * mm};
  const DilationEstimate measured = mobilised_dilation(inc, region, BetaFrom::minus_x);
  CHECK(measured.points > 500);
  CHECK_THAT(measured.psi_deg, within_abs(psi, 0.3));
  CHECK_THAT(measured.beta_deg, within_abs(45.0 - psi / 2.0, 0.3));
}

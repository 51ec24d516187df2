// The width of a band across its line (core/analysis/method_sharpness.hpp): the full width at
// half maximum of an analytic band at any angle, and each strain method's width on a slip line
// imposed on a jittered packing, where the exact band has none.
#include <catch2/catch.hpp>

#include <cmath>
#include <numbers>

#include <interphase/core/analysis/method_sharpness.hpp>

#include "assemblies.hpp"
#include "band_fields.hpp"

using namespace interphase;
using namespace interphase::analysis;
using namespace interphase::testing;

namespace {

io::Snapshot snapshot_of(const Assembly& a) {
  io::Snapshot s;
  s.id = a.id, s.x = a.x, s.y = a.y, s.radius = a.radius, s.rotation = a.rotation;
  return s;
}

const SlipLineWidth& width_of(const std::vector<SlipLineWidth>& w, const char* method, double spacing, double support) {
  for (const auto& x : w)
    if (x.method == method && x.spacing_d50 == spacing && (std::isnan(support) || x.support_d50 == support)) return x;
  FAIL("no width for " << method << " at spacing " << spacing);
  return w.front();
}

}  // namespace

TEST_CASE("The cross profile of a Gaussian band gives its full width at half maximum at any angle", "[analysis]") {
  const double sigma = 1.5, fwhm = 2.0 * std::sqrt(2.0 * std::log(2.0)) * sigma;
  const strain::Grid g{0.0, 0.0, 0.25, 0.25, 481, 161};  // [0, 120] x [0, 40], D50 = 1
  for (const double angle : {0.0, 30.0, -60.0, 90.0}) {
    CAPTURE(angle);
    const double a = angle * std::numbers::pi / 180.0;
    const double cx = 60.0, cy = 20.0;
    const strain::StrainField f = shear_field(g, [&](double x, double y) {
      const double d = -(x - cx) * std::sin(a) + (y - cy) * std::cos(a);  // distance across the line
      return 0.01 + 0.2 * std::exp(-d * d / (2.0 * sigma * sigma));
    });
    const CrossProfile p = cross_profile(f, {cx, cy, angle, 20.0}, 1.0);
    REQUIRE(p.found);
    CHECK_THAT(p.width_d50(), Catch::Matchers::WithinAbs(fwhm, 0.05));
    CHECK_THAT(0.5 * (p.lower_t + p.upper_t), Catch::Matchers::WithinAbs(0.0, 0.05));
    CHECK_THAT(p.background, Catch::Matchers::WithinAbs(0.01 + 0.2 * std::exp(-4.5 * 4.5 / 4.5), 2e-3));
  }
}

TEST_CASE("A band wider than the span, or none, is not given a width", "[analysis]") {
  const strain::Grid g{0.0, 0.0, 0.5, 0.5, 241, 81};
  const CrossProfile flat = cross_profile(shear_field(g, [](double, double) { return 0.1; }), {60, 20, 0, 20}, 1.0);
  CHECK_FALSE(flat.found);
  CHECK_THAT(flat.reason, Catch::Matchers::Contains("does not exceed"));
  const CrossProfile wide = cross_profile(
      shear_field(g, [](double, double y) { return std::exp(-(y - 20) * (y - 20) / 800.0); }), {60, 20, 0, 20}, 1.0);
  CHECK_FALSE(wide.found);
  CHECK_THAT(wide.reason, Catch::Matchers::Contains("too wide"));
}

TEST_CASE(
    "On an imposed slip line the nearest-d/r band is narrower than O'Sullivan's, whose width grows with its "
    "support",
    "[analysis]") {
  const io::Snapshot ref = snapshot_of(lattice_packing(70, 50, 3));
  SlipLineOptions o;
  o.spacings_d50 = {0.5, 1.0};
  const std::vector<SlipLineWidth> w = slip_line_widths(ref, o);
  REQUIRE(w.size() == 2 * (1 + o.supports_d50.size()));
  for (const auto& x : w) {
    CAPTURE(x.method, x.spacing_d50, x.support_d50, x.profile.reason);
    REQUIRE(x.profile.found);
    CHECK(std::abs(0.5 * (x.profile.lower_t + x.profile.upper_t)) < 1.0);  // centred on the line
    CHECK(x.profile.background < 0.05 * x.profile.peak);                   // rigid blocks either side
  }
  for (const double h : o.spacings_d50) {
    CAPTURE(h);
    const double nearest = width_of(w, "nearest", h, NAN).profile.width_d50();
    double previous = 0.0;
    for (const double r : o.supports_d50) {
      const double os = width_of(w, "osullivan", h, r).profile.width_d50();
      CAPTURE(r, nearest, os);
      CHECK(os > previous);  // a wider support blurs more, on any grid
      previous = os;
      // On a grid of D50/2 the nearest method is the sharper for every support; on one D50
      // both are limited by the grid (a slip spreads over about two spacings), and the
      // smallest support ties with it.
      if (h == 0.5) CHECK(os > nearest);
    }
    // No narrower than the profile can draw a single grid row (half a spacing), and no wider
    // than the two spacings a finite difference spreads a slip over plus the grain that
    // straddles the line.
    CHECK(nearest >= 0.5 * h);
    CHECK(nearest < 2.0 * h + 1.0);
  }
  CHECK(width_of(w, "osullivan", 0.5, 3.0).profile.width_d50() >
        width_of(w, "nearest", 0.5, NAN).profile.width_d50() + 0.5);
  // The slip's size does not matter: small strain is linear in the displacements.
  o.slip_d50 = 0.05;
  o.spacings_d50 = {1.0};
  const auto small = slip_line_widths(ref, o);
  CHECK_THAT(small.front().profile.width_d50(),
             Catch::Matchers::WithinRel(width_of(w, "nearest", 1.0, NAN).profile.width_d50(), 1e-9));
}

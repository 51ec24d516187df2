// Band thickness measures side by side (core/analysis/band_measures.hpp): decay heights, the
// tanh fit and the knee on column profiles of known shape, and the strain strips on a field
// whose band thickens along x.
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <interphase/core/analysis/band_measures.hpp>

#include "band_fields.hpp"
#include "closeness.hpp"

using interphase::testing::within_abs;
using interphase::testing::within_rel;
namespace analysis = interphase::analysis;

namespace {

/// Bins of one D50 from the valleys (z = -0.5) to the top (39.5), v(z) given.
template <class F>
std::vector<analysis::ColumnBin> profile_bins(F&& v) {
  std::vector<analysis::ColumnBin> bins;
  for (int k = -1; k < 40; ++k) {
    const double z = k + 0.5;
    bins.push_back({z, v(z), 2});
  }
  return bins;
}

}  // namespace

TEST_CASE("Decay heights: 10 % and 5 % of the excess over the far field's line", "[analysis]") {
  // A band whose excess falls linearly from 0.6 at the surface to 0 at 12 D50, over a far
  // field of slope -0.01 per D50: the 10 % and 5 % heights are 0.9 and 0.95 of 12 D50, exactly
  // (the lowest bins extrapolate to the surface exactly, the crossings interpolate exactly).
  const auto linear = profile_bins([](double z) {
    const double far = 0.35 - 0.01 * z;
    return far + (z < 0.0 ? 0.6 : std::max(0.0, 0.6 * (1.0 - z / 12.0)));
  });
  analysis::BandMeasures m;
  analysis::decay_heights(linear, {}, m);
  CHECK_THAT(m.surface_excess, within_abs(0.6, 1e-12));
  REQUIRE(m.decay_10.found);
  CHECK_THAT(m.decay_10.z_d50, within_abs(0.9 * 12.0, 1e-9));
  REQUIRE(m.decay_05.found);
  CHECK_THAT(m.decay_05.z_d50, within_abs(0.95 * 12.0, 1e-9));

  // An exponential band of decay length 3.5 D50: ln 10 and ln 20 decay lengths (8.06 and 10.5
  // D50), within the bias of extrapolating its lowest bins to the surface and of the bins.
  const double lambda = 3.5;
  const auto exponential =
      profile_bins([&](double z) { return 0.3 - 0.008 * z + 0.6 * std::exp(-std::max(z, 0.0) / lambda); });
  analysis::BandMeasures e;
  analysis::decay_heights(exponential, {}, e);
  REQUIRE(e.decay_10.found);
  CHECK_THAT(e.decay_10.z_d50, within_abs(lambda * std::log(10.0), 0.3));
  CHECK_THAT(e.decay_05.z_d50, within_abs(lambda * std::log(20.0), 0.4));

  // A rigid column (no band above its far-field line) has none.
  analysis::BandMeasures rigid;
  analysis::decay_heights(profile_bins([](double z) { return 0.5 - 0.01 * z; }), {}, rigid);
  CHECK_FALSE(rigid.decay_10.found);
  CHECK_THAT(rigid.decay_10.reason, Catch::Matchers::Contains("no band"));
}

TEST_CASE("The tanh fit recovers the width of a tanh profile", "[analysis]") {
  for (const double w : {1.5, 3.0, 6.0}) {
    const auto bins = profile_bins([&](double z) { return 0.1 - 0.005 * z + 0.7 * (1.0 - std::tanh(z / w)); });
    const auto fit = analysis::tanh_fit(bins);
    REQUIRE(fit.thickness.found);
    CHECK_THAT(fit.w_d50, within_rel(w, 1e-6));
    CHECK_THAT(fit.amplitude, within_rel(0.7, 1e-6));
    CHECK_THAT(fit.far_slope, within_abs(-0.005, 1e-8));
    CHECK_THAT(fit.thickness.z_d50, within_rel(std::atanh(0.9) * w, 1e-6));
    CHECK(fit.rms < 1e-8);
  }
  const auto flat = analysis::tanh_fit(profile_bins([](double z) { return 0.2 - 0.004 * z; }));
  CHECK_FALSE(flat.thickness.found);
}

TEST_CASE("The knee of a two-slope profile is where the slopes meet", "[analysis]") {
  // Slope -0.08 per D50 up to 5.3 D50, then -0.012: the knee at 5.3 (to the scan's twentieth of a bin).
  const auto bins = profile_bins([](double z) {
    const double zz = std::max(z, 0.0);
    return zz < 5.3 ? 0.9 - 0.08 * zz : 0.9 - 0.08 * 5.3 - 0.012 * (zz - 5.3);
  });
  const auto fit = analysis::knee_fit(bins);
  REQUIRE(fit.knee.found);
  CHECK_THAT(fit.knee.z_d50, within_abs(5.3, 0.05 + 1e-9));
  CHECK_THAT(fit.band_slope, within_abs(-0.08, 2e-3));
  CHECK_THAT(fit.upper_slope, within_abs(-0.012, 1e-3));
  const auto straight = analysis::knee_fit(profile_bins([](double z) { return 0.5 - 0.01 * z; }));
  CHECK_FALSE(straight.knee.found);
}

TEST_CASE("Strain strips give the thickest and the 90th-percentile band along x", "[analysis]") {
  // A band of gamma 1 over the rough section (x from 10 to 110) whose thickness rises from 2 D50
  // at the left to 12 D50 at the right, in 20 strips of 5 D50; the far field 0.05.
  const auto thickness_at = [](double x) { return 2.0 + 10.0 * (x - 10.0) / 100.0; };
  const auto field = interphase::testing::shear_field(
      interphase::testing::unit_grid(), [&](double x, double y) { return y <= thickness_at(x) ? 1.0 : 0.05; });
  const auto strips = analysis::strip_bands(field, interphase::testing::unit_frame());
  CHECK(strips.strips == 20);
  CHECK(strips.found == 20);
  REQUIRE(strips.thickness_d50.size() == 20);
  // Each strip's band is its own thickness near its centre, to a grid row (the grid spacing).
  for (std::size_t s = 0; s < 20; ++s)
    CHECK_THAT(strips.thickness_d50[s], within_abs(thickness_at(10.0 + strips.x_d50[s]), 1.0));
  CHECK(strips.max_d50 == *std::max_element(strips.thickness_d50.begin(), strips.thickness_d50.end()));
  CHECK(strips.max_d50 > 10.5);
  CHECK(strips.p90_d50 <= strips.max_d50);
  CHECK(strips.p90_d50 > strips.median_d50);
  // The whole rows' average reports a mean thickness, below the thickest strip.
  const auto rows = analysis::strain_band(field, interphase::testing::unit_frame());
  REQUIRE(rows.found());
  CHECK(rows.thickness_d50() < strips.max_d50 - 2.0);
}

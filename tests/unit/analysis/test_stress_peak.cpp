// The first peak of a stress ratio curve (core/analysis/stress_peak.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <interphase/core/analysis/stress_peak.hpp>

#include "closeness.hpp"

using interphase::testing::within_abs;

TEST_CASE("The first peak of a stress ratio curve ignores spikes and later, higher swings", "[analysis]") {
  // A rise to 0.6 at 1 mm, softening to 0.45, a one-row spike of 1.5 at 0.4 mm and a broad
  // swing to 0.7 at 5 mm: the first peak is 0.6 at 1 mm.
  std::vector<double> u, r;
  for (int k = 0; k <= 630; ++k) {
    const double x = 0.01 * k;
    double v = x < 1.0 ? 0.6 * x : 0.45 + 0.15 * std::exp(-(x - 1.0) / 0.5);
    if (k == 40) v = 1.5;
    v += 0.25 * std::exp(-(x - 5.0) * (x - 5.0) / 0.05);
    u.push_back(x);
    r.push_back(v);
  }
  const auto p = interphase::analysis::first_peak(u, r, 0.1);
  REQUIRE(p.found);
  CHECK_THAT(p.displacement, within_abs(1.0, 0.06));
  CHECK_THAT(p.ratio, within_abs(0.6, 0.02));
  // A curve that only hardens: its largest value.
  const std::vector<double> uh{0.0, 1.0, 2.0, 3.0}, rh{0.1, 0.3, 0.4, 0.5};
  const auto h = interphase::analysis::first_peak(uh, rh, 0.5);
  CHECK(h.displacement == 3.0);
  CHECK_FALSE(interphase::analysis::first_peak({}, {}, 0.1).found);
}

TEST_CASE("The onset of nonlinearity is where a bilinear rise turns, and a straight line has none", "[analysis]") {
  // A rise of slope 10 to 0.5 mm, then of slope 0.5: the fitted slope over 0.2 mm windows,
  // stepping by 0.1 mm, first falls below half the steepest in the window that starts just
  // before the turn.
  std::vector<double> u, bilinear, straight;
  for (int k = 0; k <= 300; ++k) {
    const double x = 0.01 * k;
    u.push_back(x);
    bilinear.push_back(x < 0.5 ? 10.0 * x : 5.0 + 0.5 * (x - 0.5));
    straight.push_back(2.0 * x);
  }
  const auto onset = interphase::analysis::onset_of_nonlinearity(u, bilinear, 0.2);
  REQUIRE(onset.has_value());
  CHECK(*onset > 0.3);
  CHECK(*onset < 0.5);
  // The turn moves the onset with it.
  std::vector<double> later;
  for (const double x : u) later.push_back(x < 1.5 ? 10.0 * x : 15.0 + 0.5 * (x - 1.5));
  const auto moved = interphase::analysis::onset_of_nonlinearity(u, later, 0.2);
  REQUIRE(moved.has_value());
  CHECK_THAT(*moved - *onset, within_abs(1.0, 0.1));
  CHECK_FALSE(interphase::analysis::onset_of_nonlinearity(u, straight, 0.2).has_value());
  CHECK_FALSE(interphase::analysis::onset_of_nonlinearity(std::vector<double>{0.0}, std::vector<double>{1.0}, 0.2));
}

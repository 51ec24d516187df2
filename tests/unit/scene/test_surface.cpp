// Rough surfaces (core/scene/surface.hpp): regular and irregular saw-tooth profiles, measured
// profiles placed on the section, and their roughness numbers.
#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <vector>

#include <interphase/core/scene/surface.hpp>

#include "closeness.hpp"

using namespace interphase;
using namespace interphase::scene;
using namespace interphase::testing;

TEST_CASE("A regular saw-tooth has exactly the asked height, width and spacing", "[scene]") {
  const double d50 = 0.7e-3;
  const double rt = GENERATE(0.1, 1.0, 5.0), sw = GENERATE(0.5, 2.0, 10.0), sr = GENERATE(0.0, 1.0, 8.0);
  const double x0 = 0.02, length = 0.088;
  const Profile p = regular_saw_tooth({rt * d50, sw * d50, sr * d50, 0.5}, x0, length);
  INFO("R_t/D50 = " << rt << ", S_w/D50 = " << sw << ", S_r/D50 = " << sr);
  REQUIRE(p.x.front() == x0);
  REQUIRE_THAT(p.x.back(), within_rel(x0 + length, 1e-12));
  // Walk the profile: each peak at height R_t, S_w/2 from the valleys beside it, S_r between teeth.
  std::size_t peaks = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    if (p.y[k] == 0.0) continue;
    ++peaks;
    CHECK_THAT(p.y[k], within_rel(rt * d50, 1e-12));
    CHECK_THAT(p.x[k] - p.x[k - 1], within_rel(0.5 * sw * d50, 1e-9));
    CHECK_THAT(p.x[k + 1] - p.x[k], within_rel(0.5 * sw * d50, 1e-9));
    if (k + 2 < p.size() && sr > 0.0 && p.y[k + 2] == 0.0 && k + 3 < p.size() && p.y[k + 3] != 0.0)
      CHECK_THAT(p.x[k + 2] - p.x[k + 1], within_rel(sr * d50, 1e-9));
  }
  const auto whole = static_cast<std::size_t>(std::floor((length + sr * d50) / ((sw + sr) * d50) + 1e-9));
  CHECK(peaks == whole);
  for (std::size_t k = 1; k < p.size(); ++k) CHECK(p.x[k] > p.x[k - 1]);
}

TEST_CASE("The interior asperities leave out the first and the last tooth", "[scene]") {
  const double d50 = 0.7e-3;
  const double sr = GENERATE(0.0, 1.0);
  // Ten teeth 2 D50 wide (S_r apart): segment j joins points j - 1 and j.
  const Profile p = regular_saw_tooth({d50, 2.0 * d50, sr * d50, 0.5}, 0.0, 10 * 2.0 * d50 + 9 * sr * d50);
  const auto seg = interior_of(p.y);
  INFO("S_r/D50 = " << sr);
  // The interior runs from the valley after the first tip to the valley before the last.
  REQUIRE(seg[1] > seg[0]);
  const std::size_t from = seg[0] - 1, to = seg[1] - 1;  // its first and last point
  CHECK(p.y[from] == 0.0);
  CHECK(p.y[to] == 0.0);
  CHECK_THAT(p.x[from], within_rel(2.0 * d50, 1e-9));
  CHECK_THAT(p.x[to], within_rel(9 * 2.0 * d50 + (sr > 0.0 ? 9 : 0) * sr * d50, 1e-9));
  std::size_t tips = 0;
  for (std::size_t k = from; k <= to; ++k) tips += p.y[k] > 0.0;
  CHECK(tips == 8);
  // Shifted down so the tips sit at 0 (datum = "tips"), the same segments.
  std::vector<double> lowered = p.y;
  for (double& y : lowered) y -= d50;
  CHECK(interior_of(lowered) == seg);
  // Two teeth have no interior one; a flat profile has none.
  CHECK(interior_of(regular_saw_tooth({d50, 2.0 * d50, 0.0, 0.5}, 0.0, 4.0 * d50).y) ==
        std::array<std::size_t, 2>{0, 0});
  CHECK(interior_of(std::vector<double>{0.0, 0.0, 0.0}) == std::array<std::size_t, 2>{0, 0});
}

TEST_CASE("Roughness numbers match hand computations", "[scene]") {
  const double d50 = 0.7e-3;
  struct Case {
    double rt, sw, sr, rn;
  };
  // Symmetric teeth of slope s = 2 R_t / S_w: a window of one D50 on a flank rises s D50 (if the
  // flank is at least that long), so R_n = min(s, R_t / D50); R_t is the tooth height.
  const auto c = GENERATE(Case{1.0, 2.0, 0.0, 1.0}, Case{1.0, 4.0, 0.0, 0.5}, Case{0.1, 2.0, 0.0, 0.1},
                          Case{5.0, 2.0, 0.0, 5.0}, Case{1.0, 2.0, 3.0, 1.0}, Case{1.0, 0.5, 1.0, 1.0});
  const Profile p = regular_saw_tooth({c.rt * d50, c.sw * d50, c.sr * d50, 0.5}, 0.0, 0.05);
  const Roughness r = roughness(p, d50);
  INFO("R_t/D50 = " << c.rt << ", S_w/D50 = " << c.sw << ", S_r/D50 = " << c.sr);
  CHECK_THAT(r.rt, within_rel(c.rt * d50, 1e-12));
  CHECK_THAT(r.rn, within_rel(c.rn, 1e-9));
  CHECK_THAT(r.r_max_l, within_rel(c.rn * d50, 1e-9));
}

TEST_CASE("An irregular saw-tooth is reproducible from its seed and stays within its spreads", "[scene]") {
  IrregularSawTooth s;
  s.mean = {0.7e-3, 1.4e-3, 0.7e-3, 0.5};
  s.seed = 42;
  const Profile a = irregular_saw_tooth(s, 0.0, 0.05), b = irregular_saw_tooth(s, 0.0, 0.05);
  CHECK(a.x == b.x);
  CHECK(a.y == b.y);
  s.seed = 43;
  CHECK(irregular_saw_tooth(s, 0.0, 0.05).y != a.y);
  for (const double y : a.y) CHECK(y <= 0.7e-3 * 1.5 + 1e-15);
  for (std::size_t k = 1; k < a.size(); ++k) CHECK(a.x[k] > a.x[k - 1]);
}

TEST_CASE("A measured profile is shifted onto the section, repeated and cut at its end", "[scene]") {
  Profile m;
  m.x = {1.0, 1.001, 1.003};
  m.y = {0.5, 0.5004, 0.5001};
  const Profile p = place_measured_profile(m, 0.02, 0.0071);
  CHECK(p.x.front() == 0.02);
  CHECK_THAT(p.x.back(), within_rel(0.0271, 1e-12));
  CHECK_THAT(*std::min_element(p.y.begin(), p.y.end()), within_abs(0.0, 1e-15));
  CHECK_THAT(*std::max_element(p.y.begin(), p.y.end()), within_rel(0.0004, 1e-9));
  for (std::size_t k = 1; k < p.size(); ++k) CHECK(p.x[k] > p.x[k - 1]);
}

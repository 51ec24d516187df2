// The band study of a finished interface shear run (core/analysis/band_study.hpp) on a synthetic
// record with a known band: which snapshot each measure is read at, the thicknesses, the
// theory inputs from the increment bracketing the peak, and the record's checks.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <interphase/core/analysis/band_study.hpp>
#include <interphase/core/strain/strain.hpp>

#include "closeness.hpp"
#include "units.hpp"

using interphase::testing::within_abs;

namespace {

namespace an = interphase::analysis;

/// A run of a box 60 x 30 D50 (D50 = 1 mm) on a flat base, its rough section between 10 and
/// 50 D50, packed hexagonally; at each snapshot u (mm) the lower boundary has moved u to the
/// left and a band `band_d50` thick on the base shears simply (ux = -u (1 - z/T), the grains
/// turning with it) under a layer at rest. Peaks: the first at `first_peak_mm`, the largest
/// at 2 mm. Column 3 is the grains within 1 D50 of x = 30 D50.
struct StudyRun {
  static constexpr double d50 = 1e-3, length = 60 * d50, height = 30 * d50;
  double band_d50 = 6.0;

  std::vector<std::array<double, 3>> grains() const {  // x, y, radius
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<std::array<double, 3>> g;
    for (int j = 0; (0.5 + j * 0.866) * d50 < height - 0.5 * d50; ++j)
      for (int i = 0; (i + 0.5 + 0.5 * (j % 2)) * d50 < length; ++i)
        g.push_back({(i + 0.5 + 0.5 * (j % 2) + 0.3 * (u(rng) - 0.5)) * d50,
                     (0.5 + j * 0.866 + 0.3 * (u(rng) - 0.5)) * d50, (0.42 + 0.08 * u(rng)) * d50});
    return g;
  }
  /// (ux, rotation) at height y after the boundary moved u (m).
  std::array<double, 2> motion(double y, double u) const {
    const double t = band_d50 * d50;
    if (y >= t) return {0.0, 0.0};
    return {-u * (1.0 - y / t), -0.5 * u / t};
  }
  interphase::io::Snapshot snapshot(double u) const {
    interphase::io::Snapshot s;
    std::int64_t id = 1;
    for (const auto& g : grains()) {
      const auto m = motion(g[1], u);
      s.id.push_back(id++);
      s.x.push_back(g[0] + m[0]);
      s.y.push_back(g[1]);
      s.radius.push_back(g[2]);
      s.rotation.push_back(m[1]);
      for (auto* v : {&s.vx, &s.vy, &s.omega}) v->push_back(0.0);
    }
    return s;
  }
  an::InterfaceShearRecord record(double first_peak_mm = 1.0) const {
    an::InterfaceShearRecord r;
    r.frame.d50 = d50;
    r.frame.surface_top = 0.0;
    r.frame.rough_x0 = 10 * d50, r.frame.rough_x1 = 50 * d50;
    r.frame.box_height = height;
    r.first_peak = an::PeakAt{std::tan(30.0 * interphase::testing::deg), first_peak_mm};
    r.largest_peak = an::PeakAt{0.7, 2.0};
    r.start = snapshot(0.0);
    for (const char* label : {"0.50", "1.00", "2.00"}) {
      const double u_mm = std::stod(label);
      r.snapshots.push_back({u_mm, label, snapshot(u_mm * 1e-3)});
      for (const auto& g : grains())
        if (std::abs(g[0] - 30 * d50) <= d50)
          r.columns.push_back({u_mm, 3, 1e3 * g[1], 1e3 * motion(g[1], u_mm * 1e-3)[0]});
    }
    r.final = an::ShearSnapshot{std::nan(""), "final", snapshot(2e-3)};
    return r;
  }
  static an::BandStudyOptions column_3() {
    an::BandStudyOptions o;
    o.column = 3;
    return o;
  }
};

}  // namespace

TEST_CASE("The band study reads the thickness at twice the peak displacement and the orientations at the peak",
          "[analysis]") {
  const StudyRun run;
  const an::BandStudy s = an::band_study(run.record(), StudyRun::column_3());
  CHECK(s.peak_from == an::PeakSource::first_peak);
  CHECK(s.peak_mm == 1.0);
  CHECK(s.peak().label == "1.00");       // the snapshot nearest the peak
  CHECK(s.thickness().label == "2.00");  // the first at or beyond twice the peak displacement
  REQUIRE(s.snapshots.size() == 3);
  REQUIRE(s.final);
  // The known band, both ways, within one bin or grid spacing.
  REQUIRE(s.thickness().column.found());
  CHECK_THAT(s.thickness().column.thickness_d50(), within_abs(6.0, 1.0));
  REQUIRE(s.thickness().strain.found());
  CHECK_THAT(s.thickness().strain.thickness_d50(), within_abs(6.0, 1.0));
  // Every snapshot's column has its rows, and a uniform layer gives a horizontal S2.
  for (const auto& b : s.snapshots) CHECK(!b.column.bins.empty());
  REQUIRE(s.peak().s2.found);
  CHECK_THAT(s.peak().s2.theta_deg, within_abs(0.0, 1.0));
  // Theory inputs: phi_p = atan(tan 30 deg), and psi_p, beta from the small-strain increment
  // 0.5 -> 1 mm that brackets the peak, over the configuration at 0.5 mm with the surface moved
  // left by 0.5 mm.
  CHECK(s.increment_from_mm == 0.5);
  CHECK(s.increment_to_mm == 1.0);
  CHECK_THAT(s.phi_deg, within_abs(30.0, 1e-9));
  {
    const an::InterfaceShearRecord r = run.record();
    const auto p = interphase::strain::particles_of(r.snapshots[0].particles),
               q = interphase::strain::particles_of(r.snapshots[1].particles);
    const auto grid = interphase::strain::grid_over(interphase::strain::extent_of(p), StudyRun::d50, StudyRun::d50);
    const auto increment = interphase::strain::compute_strain<interphase::strain::SmallStrain>(
        p, q, grid, interphase::strain::NearestRatio{}, an::detail::sample_region(r.frame, r.surface, -0.5e-3));
    const auto lower = an::sampling_regions(r.frame, -0.5e-3).lower_half;
    const auto d = interphase::strain::mobilised_dilation(increment, lower, interphase::strain::BetaFrom::minus_x);
    CHECK(s.lower_half.region.x0 == lower.x0);
    CHECK(s.lower_half.dilation.psi_deg == d.psi_deg);
    CHECK(s.lower_half.dilation.beta_deg == d.beta_deg);
  }
  // Simple shear without dilation: psi_p near 0 and beta = 45 - psi_p / 2 from -x (within 3
  // degrees: the grains' rigid rotations, Eq. 3-4, make the grid displacement jump at their
  // boundaries, which a lattice this regular does not average out).
  CHECK_THAT(s.lower_half.dilation.psi_deg, within_abs(0.0, 3.0));
  CHECK_THAT(s.lower_half.dilation.beta_deg, within_abs(45.0 - 0.5 * s.lower_half.dilation.psi_deg, 0.5));
  // The orientation tables: S2 against the lower half, the ends against their thirds, at the peak.
  REQUIRE(s.orientations.size() == 3);
  CHECK(s.orientations[0].band == "S2");
  CHECK(s.orientations[0].region_id == "lower_half");
  CHECK(s.orientations[0].table == "3.2");
  CHECK(s.orientations[1].region_id == "right_third");
  CHECK(s.orientations[2].region_id == "left_third");
  for (const auto& row : s.orientations) CHECK(row.snapshot_mm == 1.0);
  CHECK(s.orientations[0].closest != "");
}

TEST_CASE("The band study's snapshot choices follow the peak, and a chosen snapshot overrides the thickness rule",
          "[analysis]") {
  const StudyRun run;
  SECTION("a peak between snapshots: the nearest for the orientations, the bracket for the increment") {
    const an::BandStudy s = an::band_study(run.record(0.6), StudyRun::column_3());
    CHECK(s.peak().label == "0.50");
    CHECK(s.thickness().label == "2.00");  // 1.2 mm: the first at or beyond
    CHECK(s.increment_from_mm == 0.5);
    CHECK(s.increment_to_mm == 1.0);
  }
  SECTION("a peak before the first snapshot: the increment from the start of shearing") {
    const an::BandStudy s = an::band_study(run.record(0.3), StudyRun::column_3());
    CHECK(s.peak().label == "0.50");
    CHECK(s.thickness().label == "1.00");
    CHECK(s.increment_from_mm == 0.0);
    CHECK(s.increment_to_mm == 0.5);
  }
  SECTION("without the first peak the largest stands in; beyond the last snapshot the last serves") {
    an::InterfaceShearRecord r = run.record();
    r.first_peak.reset();
    const an::BandStudy s = an::band_study(r, StudyRun::column_3());
    CHECK(s.peak_from == an::PeakSource::largest);
    CHECK(s.peak_ratio == 0.7);
    CHECK(s.peak().label == "2.00");
    CHECK(s.thickness().label == "2.00");
    CHECK(s.increment_from_mm == 1.0);
    CHECK(s.increment_to_mm == 2.0);
  }
  SECTION("a chosen snapshot, within the labels' rounding") {
    an::BandStudyOptions o = StudyRun::column_3();
    o.thickness_mm = 1.004;
    const an::BandStudy s = an::band_study(run.record(), o);
    CHECK(s.thickness().label == "1.00");
    CHECK_THAT(s.thickness().column.thickness_d50(), within_abs(6.0, 1.0));
    o.thickness_mm = 1.5;
    CHECK_THROWS_AS(an::band_study(run.record(), o), std::invalid_argument);
  }
  CHECK(an::snapshot_at(run.record().snapshots, 2.0) == 2u);
  CHECK_FALSE(an::snapshot_at(run.record().snapshots, 2.01));
  CHECK(an::nearest_snapshot(run.record().snapshots, 0.8) == 1u);
}

TEST_CASE("The band study says why a column has no rows, and refuses a record it cannot study", "[analysis]") {
  const StudyRun run;
  an::BandStudyOptions o;
  o.column = 7;
  const an::BandStudy s = an::band_study(run.record(), o);
  CHECK_FALSE(s.snapshots[0].column.found());
  CHECK(s.snapshots[0].column.edges.reason == "columns.csv has no rows for column 7 at 0.50 mm");
  CHECK(s.snapshots[0].strain.found());  // the strain field does not need the column

  an::InterfaceShearRecord r = run.record();
  r.snapshots[1].particles.id.pop_back();
  CHECK_THROWS_AS(an::band_study(r, o), std::invalid_argument);
  r = run.record();
  r.snapshots.clear();
  CHECK_THROWS_AS(an::band_study(r, o), std::invalid_argument);
  r = run.record();
  r.first_peak.reset();
  r.largest_peak.reset();
  CHECK_THROWS_AS(an::band_study(r, o), std::invalid_argument);
}

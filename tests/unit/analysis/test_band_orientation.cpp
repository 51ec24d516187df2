// Theoretical shear band orientations (analysis/band_orientation.hpp) against Tables 3.2 and
// 3.3 of the paper and the limits and identities of Eqs. 3-5 to 3-10.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <interphase/core/analysis/band_orientation.hpp>
#include <interphase/core/error.hpp>

#include "closeness.hpp"
#include "units.hpp"

using namespace interphase::analysis;
using Catch::Matchers::Contains;
using interphase::InputError;
using interphase::testing::deg;
using interphase::testing::within_abs;
using interphase::testing::within_rel;

namespace {

/// One row of Table 3.2 or 3.3: the inputs and the four theoretical columns, as printed.
struct TableRow {
  const char* table;
  const char* simulation;
  double phi, psi, beta;
  double theta_C, theta_R, theta_V, theta_A;
};

// Table 3.2 (S2 band, lower half of the box) and Table 3.3 (S1 band, right third of the
// surface), as printed. The table drops a trailing ".0" ("30", "4" for 4.0), so every number
// is read as rounded to 0.1 degree.
const std::vector<TableRow> table_rows = {
    {"3.2", "A", 30, 4.9, 44, 12.6, 1.0, 6.5, 6.3},   {"3.2", "B", 12.2, 8.9, 40, 1.7, -0.6, 0.8, 0.8},
    {"3.2", "C", 30, 4.5, 40, 12.8, -2.8, 6.6, 6.4},  {"3.2", "D", 25.8, 5.5, 40, 10.2, -2.3, 5.2, 5.1},
    {"3.2", "E", 16.7, 1.6, 42, 7.6, -2.2, 3.8, 3.8}, {"3.2", "F", 24.2, 2.1, 41, 11.1, -3.0, 5.7, 5.5},
    {"3.2", "G", 23, 7.3, 30, 7.9, -11.5, 4.0, 3.9},  {"3.3", "A", 30, 8.6, 49, 10.7, 8.3, 5.5, 5.4},
    {"3.3", "B", 12.2, 4.1, 44, 4.1, 1.1, 2.0, 2.0},  {"3.3", "C", 30, 2.5, 42, 13.8, -1.8, 7.1, 6.9},
    {"3.3", "D", 25.8, 12.7, 47, 6.6, 8.4, 3.3, 3.3}, {"3.3", "E", 16.7, 5.2, 49, 5.8, 6.6, 2.9, 2.9},
    {"3.3", "F", 24.2, 8.3, 47, 8.0, 6.2, 4.1, 4.0},  {"3.3", "G", 23, 12.6, 75, 5.2, 36.3, 2.6, 2.6},
};

enum class Column { C, R, V, A };
const char* column_name(Column c) {
  switch (c) {
    case Column::C:
      return "theta_C";
    case Column::R:
      return "theta_R";
    case Column::V:
      return "theta_V";
    case Column::A:
      return "theta_A";
  }
  return "?";
}
double printed(const TableRow& r, Column c) {
  switch (c) {
    case Column::C:
      return r.theta_C;
    case Column::R:
      return r.theta_R;
    case Column::V:
      return r.theta_V;
    case Column::A:
      return r.theta_A;
  }
  return std::numeric_limits<double>::quiet_NaN();
}
double engine(double phi, double psi, double beta, Column c) {
  const BandOrientations o = band_orientations(phi, psi, beta);
  switch (c) {
    case Column::C:
      return o.theta_C;
    case Column::R:
      return o.theta_R;
    case Column::V:
      return o.theta_V;
    case Column::A:
      return o.theta_A;
  }
  return std::numeric_limits<double>::quiet_NaN();
}

/// The interval a printed cell may lie in if the table is consistent with its inputs: the
/// range the engine's formula takes over the box of inputs that print as the row's phi, psi
/// and beta (each +-half_width, 0.05 for numbers given to 0.1; the box is sampled on an 11^3
/// grid including its corners, exact for the linear theta_C, theta_R, theta_A and, theta_V
/// being monotone in phi and psi there, for it too), widened by 0.05 for the rounding of the
/// printed output (and 1e-9 for binary ties such as 12.55 printed as 12.6).
/// Resulting half-widths: theta_C 0.100, theta_R 0.125, theta_A 0.075, theta_V about 0.08.
struct Interval {
  double lo, hi;
  [[nodiscard]] bool contains(double x) const { return x >= lo && x <= hi; }
  [[nodiscard]] double mid() const { return 0.5 * (lo + hi); }
  [[nodiscard]] double half() const { return 0.5 * (hi - lo); }
};
Interval consistent_interval(const TableRow& r, Column c, double phi_half = 0.05, double psi_half = 0.05,
                             double beta_half = 0.05) {
  constexpr int n = 10;
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      for (int k = 0; k <= n; ++k) {
        const double phi = r.phi + phi_half * (2.0 * i / n - 1.0);
        const double psi = r.psi + psi_half * (2.0 * j / n - 1.0);
        const double beta = r.beta + beta_half * (2.0 * k / n - 1.0);
        const double v = engine(phi, psi, beta, c);
        lo = std::min(lo, v);
        hi = std::max(hi, v);
      }
  constexpr double output_rounding = 0.05 + 1e-9;
  return {lo - output_rounding, hi + output_rounding};
}

/// A cell of the tables that does not follow from its own row's inputs.
struct Inconsistent {
  const char* table;
  const char* simulation;
  Column column;
  const char* why;
};

// Computed from the printed inputs (see the test below); every other cell of both tables,
// all 52 of them, agrees with the formulas within the interval above.
//
// Both exceptions are Roscoe cells of Table 3.2, and both are explained by beta: the paper's
// theta_R needs beta = theta_R + 45 - psi/2, i.e. 43.55 for A and 29.85 for G (+-0.075 over
// the psi and output rounding), which round to the printed 44 and 30. beta is printed in
// whole degrees in all 14 rows, and in the other 12 rows the printed whole degree reproduces
// theta_R to within 0.05, so those rows were evidently computed with the printed beta and
// these two with a beta before rounding (or mistyped). Table 3.2 A's 1.0 is also the value
// the text gives for Simulation A.
const std::vector<Inconsistent> inconsistent_cells = {
    {"3.2", "A", Column::R, "44 - (45 - 4.9/2) = 1.45, not 1.0; 1.0 needs beta = 43.55"},
    {"3.2", "G", Column::R, "30 - (45 - 7.3/2) = -11.35, not -11.5; -11.5 needs beta = 29.85"},
};

bool is_inconsistent(const TableRow& r, Column c) {
  return std::any_of(inconsistent_cells.begin(), inconsistent_cells.end(), [&](const Inconsistent& x) {
    return std::string(x.table) == r.table && std::string(x.simulation) == r.simulation && x.column == c;
  });
}
const TableRow& row_of(const Inconsistent& x) {
  for (const auto& r : table_rows)
    if (std::string(x.table) == r.table && std::string(x.simulation) == r.simulation) return r;
  FAIL("no such table row");
  return table_rows.front();
}

std::string rejection(double phi, double psi, double beta) {
  try {
    (void)band_orientations(phi, psi, beta);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(accepted)";
}

}  // namespace

TEST_CASE("Every theoretical cell of Tables 3.2 and 3.3 follows from its row's inputs within the table's rounding",
          "[analysis]") {
  const TableRow r = GENERATE(from_range(table_rows));
  const Column c = GENERATE(Column::C, Column::R, Column::V, Column::A);
  if (is_inconsistent(r, c)) {
    SUCCEED("listed in inconsistent_cells; checked in the next test");
  } else {
    const Interval ok = consistent_interval(r, c);
    INFO("Table " << r.table << " row " << r.simulation << " " << column_name(c) << ": printed " << printed(r, c)
                  << ", engine at the printed inputs " << engine(r.phi, r.psi, r.beta, c) << ", consistent range ["
                  << ok.lo << ", " << ok.hi << "]");
    CHECK_THAT(printed(r, c), within_abs(ok.mid(), ok.half()));
  }
}

TEST_CASE("Where a table disagrees with its own inputs, the engine follows the formula and the table cell is listed",
          "[analysis]") {
  const Inconsistent x = GENERATE(from_range(inconsistent_cells));
  const TableRow& r = row_of(x);
  INFO("Table " << x.table << " row " << x.simulation << " " << column_name(x.column) << ": " << x.why);
  REQUIRE(x.column == Column::R);  // the only kind found; the checks below are Roscoe's

  // The engine gives Eq. 3-7 at the printed inputs ...
  CHECK_THAT(engine(r.phi, r.psi, r.beta, x.column), within_abs(r.beta - (45.0 - r.psi / 2.0), 1e-12));
  // ... and the printed cell really is outside what the inputs allow (so that this exception
  // cannot outlive a correction of the table or of the formula).
  CHECK_FALSE(consistent_interval(r, x.column).contains(printed(r, x.column)));
  // The explanation: the beta the printed cell needs rounds to the printed whole degree, and
  // with beta known only to +-0.5 the cell is consistent.
  const double beta_needed = r.theta_R + 45.0 - r.psi / 2.0;
  CHECK(std::round(beta_needed) == r.beta);
  CHECK(consistent_interval(r, x.column, 0.05, 0.05, 0.5).contains(printed(r, x.column)));
}

TEST_CASE("Simulation A of the text gives theta_C 12.6, theta_V 6.5, theta_A 6.3 and Roscoe's formula 1.45",
          "[analysis]") {
  const BandOrientations o = band_orientations(30.0, 4.9, 44.0);
  CHECK_THAT(o.theta_C, within_abs(12.55, 1e-12));  // printed 12.6
  CHECK_THAT(o.theta_V, within_abs(6.5, 0.05));
  CHECK_THAT(o.theta_A, within_abs(6.275, 1e-12));  // printed 6.3
  // The text's 1.0 is the inconsistent Table 3.2 A cell above: Eq. 3-7 gives 1.45.
  CHECK_THAT(o.theta_R, within_abs(1.45, 1e-12));
  CHECK_THAT(o.zeta, within_abs(std::asin(std::sin(17.45 * deg) / std::cos(12.55 * deg)) / deg, 1e-12));
}

TEST_CASE("Eq. 3-9 is read with the halves inside the sine and the cosine, the reading that gives theta_V = 6.5 for A",
          "[analysis]") {
  // sin zeta = sin((phi + psi)/2) / cos((phi - psi)/2) -- this engine -- gives 6.50; the other
  // reading of "sin(phi + psi)/2 over cos(phi - psi)/2", (sin(phi + psi)/2) / (cos(phi - psi)/2)
  // = sin(phi + psi) / cos(phi - psi), gives 17.1, far from the paper's 6.5.
  const auto other_theta_V = [](double phi, double psi) {
    return 0.5 * (std::asin(std::sin((phi + psi) * deg) / std::cos((phi - psi) * deg)) / deg - psi);
  };
  CHECK_THAT(other_theta_V(30.0, 4.9), within_abs(17.14, 0.01));
  CHECK_THAT(vardoulakis_angle(30.0, 4.9), within_abs(6.496, 0.001));
  // The other reading misses every theta_V of both tables, by 4.2 to 11.2 degrees, while this
  // one matches them all (the first test).
  const TableRow r = GENERATE(from_range(table_rows));
  INFO("Table " << r.table << " row " << r.simulation);
  CHECK(std::abs(other_theta_V(r.phi, r.psi) - r.theta_V) > 4.0);
}

TEST_CASE("Vardoulakis' solution reduces to Arthur's when phi - psi is small (Eq. 3-10)", "[analysis]") {
  // theta_V - theta_A = tan(m) delta^2 / 16 + O(delta^4) in radians, with m = (phi + psi)/2
  // and delta = phi - psi: the difference vanishes to second order.
  const double m = GENERATE(5.0, 15.0, 30.0, 45.0);
  const double delta = GENERATE(4.0, 2.0, 1.0, 0.5, 0.1);
  const double phi = m + delta / 2.0, psi = m - delta / 2.0;
  INFO("phi " << phi << ", psi " << psi);
  const double difference = vardoulakis_angle(phi, psi) - arthur_angle(phi, psi);
  const double leading_term = std::tan(m * deg) * (delta * deg) * (delta * deg) / 16.0 / deg;
  CHECK_THAT(difference, within_rel(leading_term, 1e-3));
  CHECK(difference < 0.02 * delta);  // a vanishing fraction of theta_A = delta/4 itself
}

TEST_CASE("Roscoe's band lies on the zero extension line: theta_R = beta - (45 - psi/2)", "[analysis]") {
  const double psi = GENERATE(-20.0, -2.5, 0.0, 4.9, 12.6, 40.0);
  const double beta = GENERATE(-30.0, 0.0, 30.0, 44.0, 75.0, 90.0);  // beta - alpha > -90: no reduction
  INFO("psi " << psi << ", beta " << beta);
  CHECK_THAT(roscoe_alpha(psi), within_abs(45.0 - psi / 2.0, 1e-12));
  CHECK_THAT(roscoe_angle(psi, beta), within_abs(beta - (45.0 - psi / 2.0), 1e-12));
  CHECK_THAT(band_orientations(50.0, psi, beta).theta_R, within_abs(beta - (45.0 - psi / 2.0), 1e-12));
}

TEST_CASE("Roscoe's angle is the angle of a line, reduced to (-90, 90]", "[analysis]") {
  // beta = -80, psi = -10: beta - alpha = -80 - 50 = -130, the same line as 50.
  CHECK_THAT(roscoe_angle(-10.0, -80.0), within_abs(50.0, 1e-12));
  CHECK_THAT(roscoe_angle(0.0, -45.0), within_abs(90.0, 1e-12));  // -90 is named 90
  CHECK_THAT(roscoe_angle(0.0, 45.0), within_abs(0.0, 1e-12));    // no dilation: 45 degrees from beta
}

TEST_CASE("Mohr-Coulomb's band depends on phi - psi alone and is twice Arthur's", "[analysis]") {
  const double phi = GENERATE(10.0, 30.0, 60.0);
  const double psi = GENERATE(-15.0, 0.0, 4.9, 9.0);
  const double shift = GENERATE(-5.0, 7.0);
  INFO("phi " << phi << ", psi " << psi << ", shift " << shift);
  CHECK_THAT(mohr_coulomb_angle(phi, psi), within_abs(0.5 * (phi - psi), 1e-12));
  CHECK_THAT(mohr_coulomb_angle(phi + shift, psi + shift), within_abs(mohr_coulomb_angle(phi, psi), 1e-12));
  CHECK_THAT(mohr_coulomb_angle(phi, psi), within_abs(2.0 * arthur_angle(phi, psi), 1e-12));
}

TEST_CASE("Without dilation Mohr-Coulomb gives phi/2, Arthur phi/4 and Vardoulakis asin(tan(phi/2))/2", "[analysis]") {
  const double phi = GENERATE(5.0, 20.0, 30.0, 45.0, 80.0);
  INFO("phi " << phi);
  const BandOrientations o = band_orientations(phi, 0.0, 45.0);
  CHECK_THAT(o.theta_C, within_abs(phi / 2.0, 1e-12));
  CHECK_THAT(o.theta_A, within_abs(phi / 4.0, 1e-12));
  CHECK_THAT(o.theta_V, within_abs(0.5 * std::asin(std::tan(phi / 2.0 * deg)) / deg, 1e-12));
  CHECK_THAT(o.theta_R, within_abs(0.0, 1e-12));
}

TEST_CASE("Vardoulakis lies between Arthur and Mohr-Coulomb when phi + psi > 0, equals Arthur at psi = -phi",
          "[analysis]") {
  // From Eq. 3-9: zeta <= phi exactly when phi <= 90, and zeta >= (phi + psi)/2 exactly when
  // phi + psi >= 0, i.e. theta_A <= theta_V <= theta_C; at psi = -phi, zeta = 0.
  const double phi = GENERATE(1.0, 12.2, 30.0, 60.0, 89.0);
  const double fraction = GENERATE(-0.99, -0.5, 0.0, 0.5, 0.99);
  const double psi = fraction * phi;
  INFO("phi " << phi << ", psi " << psi);
  const BandOrientations o = band_orientations(phi, psi, 0.0);
  CHECK(o.theta_V <= o.theta_C);
  if (phi + psi > 0.0)
    CHECK(o.theta_V >= o.theta_A);
  else
    CHECK(o.theta_V < o.theta_A);
  const BandOrientations mirror = band_orientations(phi, -phi, 0.0);
  CHECK_THAT(mirror.zeta, within_abs(0.0, 1e-12));
  CHECK_THAT(mirror.theta_V, within_abs(mirror.theta_A, 1e-12));
  CHECK_THAT(mirror.theta_V, within_abs(phi / 2.0, 1e-12));
}

TEST_CASE("The edges of the domain are accepted and give finite angles", "[analysis]") {
  CHECK(std::isfinite(band_orientations(89.999999, 89.99999, 90.0).theta_V));  // asin argument near 1
  CHECK(std::isfinite(band_orientations(1e-9, -89.999999, -90.0).theta_V));
  CHECK_NOTHROW(band_orientations(30.0, std::nextafter(30.0, 0.0), 0.0));
  CHECK_THAT(band_orientations(30.0, 4.9, 90.0).theta_R, within_abs(47.45, 1e-12));
  CHECK_THAT(band_orientations(30.0, 4.9, -90.0).theta_R, within_abs(47.45, 1e-12));  // the same axis
}

TEST_CASE("Inputs outside the domain are an InputError naming the parameter and the reason", "[analysis]") {
  struct Bad {
    double phi, psi, beta;
    std::vector<std::string> fragments;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Bad c = GENERATE_REF(values<Bad>({
      {nan, 4.9, 44, {"phi_p (peak friction angle): must be a finite angle in degrees, got nan"}},
      {inf, 4.9, 44, {"phi_p", "must be a finite angle", "got inf"}},
      {0.0, -4.9, 44, {"phi_p (peak friction angle): must be in (0, 90) degrees, got 0"}},
      {-5.0, -10.0, 44, {"phi_p", "must be in (0, 90) degrees, got -5"}},
      {90.0, 4.9, 44, {"phi_p", "must be in (0, 90) degrees, got 90"}},
      {95.0, 4.9, 44, {"phi_p", "got 95"}},
      {30.0, nan, 44, {"psi_p (peak dilation angle): must be a finite angle in degrees, got nan"}},
      {30.0, -inf, 44, {"psi_p", "got -inf"}},
      {30.0, -90.0, 44, {"psi_p (peak dilation angle): must be in (-90, 90) degrees, got -90"}},
      {30.0,
       30.0,
       44,
       {"psi_p (peak dilation angle): must be less than phi_p (peak friction angle) = 30 degrees", "dissipates energy",
        "got 30"}},
      {30.0, 45.5, 44, {"psi_p", "must be less than phi_p", "got 45.5"}},
      {30.0,
       4.9,
       nan,
       {"beta (major principal strain increment direction): must be a finite angle in degrees, got nan"}},
      {30.0, 4.9, 90.5, {"beta", "must be in [-90, 90] degrees (an axis direction, defined modulo 180), got 90.5"}},
      {30.0, 4.9, -135.0, {"beta", "got -135"}},
  }));
  const std::string message = rejection(c.phi, c.psi, c.beta);
  INFO("message: " << message);
  for (const auto& fragment : c.fragments) CHECK_THAT(message, Contains(fragment));
}

TEST_CASE("Each single formula checks the inputs it uses, under the names it is given", "[analysis]") {
  const OrientationInputNames names{.phi = "--phi", .psi = "--psi", .beta = "--beta"};
  CHECK_THROWS_WITH(mohr_coulomb_angle(95.0, 4.9, names), Contains("--phi: must be in (0, 90) degrees, got 95"));
  CHECK_THROWS_WITH(arthur_angle(30.0, 31.0, names), Contains("--psi: must be less than --phi = 30 degrees"));
  CHECK_THROWS_WITH(vardoulakis_angle(30.0, -90.5, names), Contains("--psi: must be in (-90, 90) degrees"));
  CHECK_THROWS_WITH(vardoulakis_zeta(std::numeric_limits<double>::quiet_NaN(), 0.0, names), Contains("--phi"));
  CHECK_THROWS_WITH(roscoe_alpha(90.0, names), Contains("--psi: must be in (-90, 90) degrees, got 90"));
  CHECK_THROWS_WITH(roscoe_angle(4.9, 100.0, names), Contains("--beta: must be in [-90, 90] degrees"));
  CHECK_THROWS_AS(validate_orientation_inputs(30.0, 4.9, 1e300), InputError);
  CHECK_NOTHROW(validate_orientation_inputs(30.0, 4.9, 44.0));
}

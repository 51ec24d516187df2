// Ensemble statistics and verdicts (core/analysis/ensemble_statistics.hpp, verdict.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <vector>

#include <interphase/core/analysis/ensemble_statistics.hpp>
#include <interphase/core/analysis/verdict.hpp>

#include "closeness.hpp"

using interphase::testing::within_abs;
using interphase::testing::within_rel;
namespace analysis = interphase::analysis;

TEST_CASE("Student's t quantiles match the tables and the closed forms", "[analysis]") {
  // One and two degrees of freedom have closed forms: t = tan(pi (p - 1/2)) and
  // t = (2p - 1) sqrt(2 / (4 p (1 - p))).
  for (const double p : {0.6, 0.9, 0.975, 0.995}) {
    CHECK_THAT(analysis::student_t_quantile(p, 1.0), within_rel(std::tan(M_PI * (p - 0.5)), 1e-12));
    CHECK_THAT(analysis::student_t_quantile(p, 2.0),
               within_rel((2 * p - 1) * std::sqrt(2.0 / (4 * p * (1 - p))), 1e-12));
  }
  // Tabulated t(0.975, dof), to the tables' 10 digits.
  CHECK_THAT(analysis::student_t_quantile(0.975, 3.0), within_rel(3.182446305, 1e-9));
  CHECK_THAT(analysis::student_t_quantile(0.975, 7.0), within_rel(2.364624252, 1e-9));
  CHECK_THAT(analysis::student_t_quantile(0.975, 30.0), within_rel(2.042272456, 1e-9));
  CHECK_THAT(analysis::student_t_quantile(0.975, 120.0), within_rel(1.979930405, 1e-9));
  // Far out, the Cornish-Fisher expansion in 1/dof to third order (its error ~1e-16 here).
  CHECK_THAT(analysis::student_t_quantile(0.975, 1e4), within_rel(1.960201239890626, 1e-11));
  // Symmetry and the cdf's inverse.
  CHECK_THAT(analysis::student_t_quantile(0.025, 5.0), within_rel(-analysis::student_t_quantile(0.975, 5.0), 1e-15));
  CHECK_THAT(analysis::student_t_cdf(analysis::student_t_quantile(0.8, 4.5), 4.5), within_abs(0.8, 1e-14));
  CHECK(analysis::student_t_quantile(0.5, 3.0) == 0.0);
  CHECK_THROWS_AS(analysis::student_t_quantile(1.0, 3.0), std::invalid_argument);
  CHECK_THROWS_AS(analysis::student_t_quantile(0.9, 0.0), std::invalid_argument);
}

TEST_CASE("An ensemble's mean, standard deviation and 95 % interval", "[analysis]") {
  const std::vector<double> values{0.55, 0.58, 0.57, 0.60};
  const auto s = analysis::summarize(values);
  CHECK(s.n == 4);
  CHECK_THAT(s.mean, within_rel(0.575, 1e-15));
  // sd^2 = (0.025^2 + 0.005^2 + 0.005^2 + 0.025^2) / 3
  const double sd = std::sqrt((2 * 0.025 * 0.025 + 2 * 0.005 * 0.005) / 3.0);
  REQUIRE(s.sd);
  CHECK_THAT(*s.sd, within_rel(sd, 1e-13));
  REQUIRE(s.ci95);
  CHECK_THAT(*s.ci95, within_rel(3.182446305 * sd / 2.0, 1e-9));
  CHECK_THAT(s.low(), within_rel(0.575 - *s.ci95, 1e-15));

  // A large constant offset leaves the spread alone (two passes, no cancellation).
  std::vector<double> shifted;
  for (const double v : values) shifted.push_back(v + 1e6);
  CHECK_THAT(*analysis::summarize(shifted).sd, within_rel(sd, 1e-7));

  const std::vector<double> one{0.5};
  const auto single = analysis::summarize(one);
  CHECK(single.n == 1);
  CHECK(single.mean == 0.5);
  CHECK_FALSE(single.sd);
  CHECK_FALSE(single.ci95);
  CHECK(analysis::summarize(std::vector<double>{}).n == 0);
}

TEST_CASE("Band orientations are averaged as axes: +89 and -89 degrees lie 2 degrees apart", "[analysis]") {
  // Away from +-90 the axial summary is the plain one.
  const std::vector<double> plain{10.0, 14.0, 12.0, 16.0};
  const auto a = analysis::summarize_axial(plain), b = analysis::summarize(plain);
  CHECK_THAT(a.mean, within_abs(b.mean, 1e-12));
  CHECK_THAT(*a.sd, within_abs(*b.sd, 1e-12));
  // Across +-90: 88, 89, -89 and -88 are four nearly vertical axes about 90 (or -90).
  const std::vector<double> vertical{88.0, 89.0, -89.0, -88.0};
  const auto v = analysis::summarize_axial(vertical);
  CHECK_THAT(std::abs(v.mean), within_abs(90.0, 1e-9));
  CHECK_THAT(*v.sd, within_rel(std::sqrt((4.0 + 1.0 + 1.0 + 4.0) / 3.0), 1e-9));
  // The plain mean would put them at 0, horizontal, with a spread of about 100 degrees.
  CHECK(std::abs(analysis::summarize(vertical).mean) < 1e-12);
  // Off-centre: 80, 85 and -85 average to 86.7 with deviations -6.7, -1.7 and 8.3.
  const std::vector<double> skewed{80.0, 85.0, -85.0};
  const auto k = analysis::summarize_axial(skewed);
  CHECK_THAT(k.mean, within_abs((80.0 + 85.0 + 95.0) / 3.0, 1e-9));
  CHECK(analysis::summarize_axial(std::vector<double>{}).n == 0);
}

TEST_CASE("A verdict agrees, disagrees or cannot be decided from the interval", "[analysis]") {
  const analysis::PaperValue saturation{0.63, 0.63, 0.02};
  const auto of = [](double mean, double ci, std::size_t n = 8) {
    analysis::EnsembleSummary s;
    s.n = n;
    s.mean = mean;
    if (n > 1) {
      s.sd = ci;  // only the interval matters here
      s.ci95 = ci;
    }
    return s;
  };
  // Inside the widened value [0.61, 0.65]: agrees.
  CHECK(analysis::judge(of(0.64, 0.005), saturation).agreement == analysis::Agreement::agrees);
  // Clear of it: disagrees, by the mean's distance from the paper's value.
  const auto far = analysis::judge(of(0.70, 0.01), saturation);
  CHECK(far.agreement == analysis::Agreement::disagrees);
  CHECK_THAT(far.difference, within_abs(0.07, 1e-12));
  CHECK(analysis::describe(far) == "disagrees by +0.07 ± 0.01");
  // Straddling its edge, or wider than it: cannot be decided.
  CHECK(analysis::judge(of(0.66, 0.02), saturation).agreement == analysis::Agreement::undecided);
  CHECK(analysis::judge(of(0.63, 0.05), saturation).agreement == analysis::Agreement::undecided);
  CHECK(analysis::describe(analysis::judge(of(0.63, 0.05, 3), saturation)) == "cannot be decided with 3 samples");
  // One sample is never enough, however close.
  CHECK(analysis::describe(analysis::judge(of(0.63, 0.0, 1), saturation)) == "cannot be decided with 1 sample");
  // A range: anywhere inside it is no difference.
  const analysis::PaperValue band{8.0, 10.0, 0.5};
  const auto inside = analysis::judge(of(9.0, 1.0), band);
  CHECK(inside.agreement == analysis::Agreement::agrees);
  CHECK(inside.difference == 0.0);
  const auto thin = analysis::judge(of(5.0, 1.0), band);
  CHECK(thin.agreement == analysis::Agreement::disagrees);
  CHECK_THAT(thin.difference, within_abs(-3.0, 1e-12));
}

TEST_CASE("A least-squares line gives its slope and its mean at any x with the textbook intervals", "[analysis]") {
  const std::vector<double> x{1, 2, 3, 4, 5}, y{2, 4, 5, 4, 5};
  const analysis::LineFit f = analysis::fit_line(x, y);
  CHECK_THAT(f.slope, Catch::Matchers::WithinAbs(0.6, 1e-12));
  CHECK_THAT(f.intercept, Catch::Matchers::WithinAbs(2.2, 1e-12));
  CHECK_THAT(f.residual_sd, Catch::Matchers::WithinAbs(std::sqrt(2.4 / 3.0), 1e-12));
  const double t3 = 3.182446305284263;  // t(0.975, 3)
  const analysis::EnsembleSummary slope = f.slope_summary();
  REQUIRE(slope.ci95);
  CHECK_THAT(*slope.ci95, Catch::Matchers::WithinRel(t3 * std::sqrt(2.4 / 3.0) / std::sqrt(10.0), 1e-9));
  const analysis::EnsembleSummary mid = f.at(3.0), end = f.at(5.0);
  CHECK_THAT(mid.mean, Catch::Matchers::WithinAbs(4.0, 1e-12));
  CHECK_THAT(*mid.ci95, Catch::Matchers::WithinRel(t3 * std::sqrt(2.4 / 3.0) / std::sqrt(5.0), 1e-9));
  CHECK_THAT(*end.ci95, Catch::Matchers::WithinRel(t3 * std::sqrt(2.4 / 3.0) * std::sqrt(0.2 + 0.4), 1e-9));
  // On an exact line the intervals close; two points give the line without intervals.
  const analysis::LineFit exact = analysis::fit_line(std::vector<double>{0, 1, 2}, std::vector<double>{1, 3, 5});
  CHECK_THAT(exact.slope, Catch::Matchers::WithinAbs(2.0, 1e-12));
  CHECK_THAT(*exact.slope_summary().ci95, Catch::Matchers::WithinAbs(0.0, 1e-12));
  CHECK_FALSE(analysis::fit_line(std::vector<double>{0, 1}, std::vector<double>{1, 2}).at(0.5).ci95);
  CHECK_THROWS_AS(analysis::fit_line(std::vector<double>{1, 1, 1}, std::vector<double>{1, 2, 3}),
                  std::invalid_argument);
  CHECK_THROWS_AS(analysis::fit_line(std::vector<double>{1}, std::vector<double>{1}), std::invalid_argument);
}

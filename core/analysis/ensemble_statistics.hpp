// Statistics of an ensemble of replicate runs (the same case on several grain samples): the
// mean, the sample standard deviation and the half-width of the 95 % confidence interval of the
// mean from Student's t distribution, so that a finding is reported with its uncertainty.
#pragma once

#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <vector>

namespace interphase::analysis {

namespace detail {

/// The continued fraction of the regularized incomplete beta function (modified Lentz), which
/// converges fast for x < (a + 1) / (a + b + 2).
inline double incomplete_beta_fraction(double a, double b, double x) {
  constexpr double tiny = 1e-300;
  constexpr double eps = 1e-16;
  double c = 1.0;
  double d = 1.0 - (a + b) * x / (a + 1.0);
  if (std::abs(d) < tiny) d = tiny;
  d = 1.0 / d;
  double h = d;
  for (int m = 1; m <= 1000; ++m) {
    const double md = m;
    // The even step, then the odd step of the fraction.
    double num = md * (b - md) * x / ((a + 2.0 * md - 1.0) * (a + 2.0 * md));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    h *= d * c;
    num = -(a + md) * (a + b + md) * x / ((a + 2.0 * md) * (a + 2.0 * md + 1.0));
    d = 1.0 + num * d;
    c = 1.0 + num / c;
    d = 1.0 / (std::abs(d) < tiny ? tiny : d);
    c = std::abs(c) < tiny ? tiny : c;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < eps) break;
  }
  return h;
}

/// I_x(a, b), the regularized incomplete beta function, for a, b > 0 and 0 <= x <= 1.
inline double regularized_incomplete_beta(double a, double b, double x) {
  if (x <= 0.0) return 0.0;
  if (x >= 1.0) return 1.0;
  const double log_front = std::lgamma(a + b) - std::lgamma(a) - std::lgamma(b) + a * std::log(x) + b * std::log1p(-x);
  const double front = std::exp(log_front);
  if (x < (a + 1.0) / (a + b + 2.0)) return front * incomplete_beta_fraction(a, b, x) / a;
  return 1.0 - front * incomplete_beta_fraction(b, a, 1.0 - x) / b;
}

}  // namespace detail

/// The cumulative distribution of Student's t with `dof` > 0 degrees of freedom.
inline double student_t_cdf(double t, double dof) {
  const double tail = 0.5 * detail::regularized_incomplete_beta(0.5 * dof, 0.5, dof / (dof + t * t));
  return t >= 0.0 ? 1.0 - tail : tail;
}

/// The quantile t(p, dof) of Student's t, for 0 < p < 1 and dof > 0: the t with
/// student_t_cdf(t, dof) = p, found by bisection to the last bits (the cdf is monotone).
inline double student_t_quantile(double p, double dof) {
  if (!(p > 0.0 && p < 1.0)) throw std::invalid_argument("student_t_quantile: p must lie in (0, 1)");
  if (!(dof > 0.0)) throw std::invalid_argument("student_t_quantile: the degrees of freedom must be positive");
  if (p == 0.5) return 0.0;
  if (p < 0.5) return -student_t_quantile(1.0 - p, dof);
  double lo = 0.0, hi = 1.0;
  while (student_t_cdf(hi, dof) < p) {
    lo = hi;
    hi *= 2.0;
    if (!std::isfinite(hi)) return std::numeric_limits<double>::infinity();
  }
  for (int i = 0; i < 200 && hi - lo > 4.0 * std::numeric_limits<double>::epsilon() * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (student_t_cdf(mid, dof) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

/// What an ensemble says about one quantity: n values, their mean, the sample standard
/// deviation (divisor n - 1) and the half-width of the 95 % interval of the mean,
/// t(0.975, n - 1) sd / sqrt(n). With one value the spread is unknown (no sd, no interval).
struct EnsembleSummary {
  std::size_t n = 0;
  double mean = std::numeric_limits<double>::quiet_NaN();
  std::optional<double> sd;
  std::optional<double> ci95;
  /// The interval's ends, mean -+ ci95 (the mean itself when there is no interval).
  double low() const { return ci95 ? mean - *ci95 : mean; }
  double high() const { return ci95 ? mean + *ci95 : mean; }
};

/// The summary of `values` (each finite; none gives n = 0 and a NaN mean).
inline EnsembleSummary summarize(std::span<const double> values) {
  EnsembleSummary s;
  s.n = values.size();
  if (s.n == 0) return s;
  double sum = 0.0;
  for (const double v : values) sum += v;
  s.mean = sum / static_cast<double>(s.n);
  if (s.n < 2) return s;
  double squares = 0.0;  // two passes: no cancellation for values far from zero
  for (const double v : values) squares += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(squares / static_cast<double>(s.n - 1));
  s.ci95 = student_t_quantile(0.975, static_cast<double>(s.n - 1)) * *s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

/// The summary of axial angles in degrees (a band's orientation: theta and theta + 180 are one
/// line, so values near +90 and -90 lie close together). The mean direction is the doubled-angle
/// mean, half of atan2(sum sin 2 theta, sum cos 2 theta); each value's deviation from it is
/// taken in (-90, 90], and the summary is that of the deviations, shifted back by the mean
/// direction and wrapped into (-90, 90]. For values that do not straddle +-90 it is the plain
/// summary. The spread stays meaningful while the deviations are well inside +-90.
inline EnsembleSummary summarize_axial(std::span<const double> degrees) {
  if (degrees.empty()) return summarize(degrees);
  const double to_rad = std::numbers::pi / 180.0;
  double sx = 0.0, sy = 0.0;
  for (const double a : degrees) sx += std::cos(2.0 * a * to_rad), sy += std::sin(2.0 * a * to_rad);
  const double direction = 0.5 * std::atan2(sy, sx) / to_rad;
  const auto wrap = [](double a) {
    while (a > 90.0) a -= 180.0;
    while (a <= -90.0) a += 180.0;
    return a;
  };
  std::vector<double> deviations;
  for (const double a : degrees) deviations.push_back(wrap(a - direction));
  EnsembleSummary s = summarize(deviations);
  s.mean = wrap(s.mean + direction);
  return s;
}

/// A straight line y = intercept + slope x fitted by least squares to n points, with the 95 %
/// intervals (Student's t, n - 2 degrees of freedom) of its slope and of its mean at any x:
/// how a measure varies across an ensemble of settings, and what it is expected to be at one.
struct LineFit {
  std::size_t n = 0;
  double slope = std::numeric_limits<double>::quiet_NaN(), intercept = std::numeric_limits<double>::quiet_NaN();
  double x_mean = 0.0, sxx = 0.0;                                 ///< the mean of x and the sum of (x - x_mean)^2
  double residual_sd = std::numeric_limits<double>::quiet_NaN();  ///< sqrt(sum of squared residuals / (n - 2))

  /// The slope with its interval (no interval below three points).
  [[nodiscard]] EnsembleSummary slope_summary() const {
    EnsembleSummary s{n, slope, std::nullopt, std::nullopt};
    if (n > 2) s.ci95 = student_t_quantile(0.975, static_cast<double>(n - 2)) * residual_sd / std::sqrt(sxx);
    return s;
  }
  /// The line's mean at x with its interval: t s sqrt(1/n + (x - x_mean)^2 / sxx).
  [[nodiscard]] EnsembleSummary at(double x) const {
    EnsembleSummary s{n, intercept + slope * x, std::nullopt, std::nullopt};
    if (n > 2) {
      s.sd = residual_sd;
      s.ci95 = student_t_quantile(0.975, static_cast<double>(n - 2)) * residual_sd *
               std::sqrt(1.0 / static_cast<double>(n) + (x - x_mean) * (x - x_mean) / sxx);
    }
    return s;
  }
};

/// The least-squares line through (x[k], y[k]). Throws std::invalid_argument for spans of
/// different sizes, fewer than two points, or x all equal.
inline LineFit fit_line(std::span<const double> x, std::span<const double> y) {
  if (x.size() != y.size()) throw std::invalid_argument("fit_line: x and y must have equal sizes");
  if (x.size() < 2) throw std::invalid_argument("fit_line: at least two points are needed");
  LineFit f;
  f.n = x.size();
  const double nd = static_cast<double>(f.n);
  double ym = 0.0;
  for (std::size_t k = 0; k < f.n; ++k) f.x_mean += x[k] / nd, ym += y[k] / nd;
  double sxy = 0.0;
  for (std::size_t k = 0; k < f.n; ++k)
    f.sxx += (x[k] - f.x_mean) * (x[k] - f.x_mean), sxy += (x[k] - f.x_mean) * (y[k] - ym);
  if (!(f.sxx > 0.0)) throw std::invalid_argument("fit_line: the x values are all equal");
  f.slope = sxy / f.sxx;
  f.intercept = ym - f.slope * f.x_mean;
  if (f.n > 2) {
    double squares = 0.0;
    for (std::size_t k = 0; k < f.n; ++k) {
      const double r = y[k] - (f.intercept + f.slope * x[k]);
      squares += r * r;
    }
    f.residual_sd = std::sqrt(squares / (nd - 2.0));
  }
  return f;
}

}  // namespace interphase::analysis

// Band thickness measured several ways, side by side, so that the paper's band can be read
// the way its text and figures read it and the choice of definition is visible (paper
// sections 3.4.2-3.4.3, Figures 3.8, 3.10 and 3.12). shear_band.hpp gives the half-maximum
// rule on the gradient of a column's profile and on the strain field's row averages; this
// header adds, on the same column profile v(z) (v = ux / boundary displacement, bins of one
// spacing, z in D50 above the asperity tips) and the same strain field:
//
//   decay heights   The excess displacement e(z) = v(z) - (a + b z), over the far field's
//                   line (least squares over the upper half of the column, where the paper's
//                   profiles keep one slope up to the top wall whatever the sample height),
//                   falls to 10 % (and 5 %) of its value at the surface, e_s (the line
//                   through the three lowest bins above the tips, at z = 0): the height of the first
//                   lasting crossing (persistence bins in a row below), interpolated. For an
//                   exponential band of decay length lambda these are 2.30 and 3.00 lambda,
//                   where the half-maximum rule on the gradient gives ln 4 = 1.39 lambda.
//   tanh fit        v(z) = a + b z + A (1 - tanh(z / w)) over the bins above the tips, by
//                   least squares (linear in a, b, A for each w; w by a scan and golden
//                   section): the thickness is the height where the fitted excess falls to
//                   10 %, atanh(0.9) w = 1.47 w, comparable with the 10 % decay height but
//                   from every bin at once.
//   knee            A continuous two-line fit, band slope below the knee and upper slope
//                   above it (the paper: above the band the profiles are inclined at one
//                   slope): the knee's height.
//   strain strips   The half-maximum rule on gamma_max averaged along rows of each strip of
//                   strip_d50 along x over the rough section, instead of along whole rows: a
//                   mound-shaped band's row average reports its mean thickness, the strips
//                   its largest (the maximum and the 90th percentile over the strips).
//
// Every height is measured from the asperity tips; valley_depth_d50 (the tips' height above
// the lowest valley, R_t for a regular saw-tooth) added to it gives the same measure from the
// valleys.
#pragma once

#include <Eigen/Core>
#include <Eigen/QR>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include "interphase/core/strain/field.hpp"
#include "shear_band.hpp"

namespace interphase::analysis {

struct BandMeasureOptions {
  double strip_d50 = 5.0;       ///< the width of a strain strip along x
  std::size_t persistence = 3;  ///< a decay crossing needs this many bins in a row below
  double min_drop = 0.1;        ///< least excess displacement at the surface (a fraction of the boundary's)
};

/// A height where a measure puts the band's upper edge, in D50 above the asperity tips; NaN
/// and the reason when not found.
struct BandHeight {
  bool found = false;
  double z_d50 = detail::nan;
  std::string reason;
};

struct TanhFit {
  BandHeight thickness;  ///< atanh(0.9) w: the fitted excess at 10 % of its surface value
  double w_d50 = detail::nan;
  double amplitude = detail::nan;  ///< A: the band's share of the boundary displacement
  double far_slope = detail::nan;  ///< b, per D50
  double rms = detail::nan;        ///< of the residuals
};

struct KneeFit {
  BandHeight knee;
  double band_slope = detail::nan, upper_slope = detail::nan;  ///< dv/dz below and above it, per D50
  double rms = detail::nan;
};

struct StripBands {
  std::size_t strips = 0, found = 0;
  double max_d50 = detail::nan, p90_d50 = detail::nan, median_d50 = detail::nan;
  std::vector<double> x_d50, thickness_d50;  ///< each strip's centre (from rough_x0) and band (NaN: none)
};

/// The measures of this header at one snapshot.
struct BandMeasures {
  double valley_depth_d50 = 0.0;
  double surface_excess = detail::nan;  ///< e_s
  BandHeight decay_10, decay_05;
  TanhFit tanh;
  KneeFit knee;
  StripBands strips;
};

namespace detail {

/// The column's bins at or above the tips.
[[nodiscard]] inline std::vector<ColumnBin> bins_above_tips(std::span<const ColumnBin> bins) {
  std::vector<ColumnBin> out;
  for (const auto& b : bins)
    if (b.z >= 0.0) out.push_back(b);
  return out;
}

/// Least squares of v over the columns of `basis` (one row per bin); the coefficients and the
/// residuals' sum of squares.
struct LinearFit {
  Eigen::VectorXd coefficients;
  double sse = std::numeric_limits<double>::infinity();
};
[[nodiscard]] inline LinearFit least_squares(const Eigen::MatrixXd& basis, const Eigen::VectorXd& v) {
  LinearFit f;
  const Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(basis);
  if (qr.rank() < basis.cols()) return f;
  f.coefficients = qr.solve(v);
  f.sse = (basis * f.coefficients - v).squaredNorm();
  return f;
}

/// Least squares of the bins' v over three functions of z, `basis(z)` giving their values.
template <class Basis>
[[nodiscard]] LinearFit fit_bins(const std::vector<ColumnBin>& b, Basis&& basis) {
  const auto n = static_cast<Eigen::Index>(b.size());
  Eigen::MatrixXd m(n, 3);
  Eigen::VectorXd v(n);
  for (Eigen::Index k = 0; k < n; ++k) {
    const ColumnBin& bin = b[static_cast<std::size_t>(k)];
    const std::array<double, 3> row = basis(bin.z);
    m(k, 0) = row[0], m(k, 1) = row[1], m(k, 2) = row[2];
    v(k) = bin.v;
  }
  return least_squares(m, v);
}

/// Minimises a function of one variable on [lo, hi]: a scan of `n` log-spaced points, then a
/// golden-section search in the bracket around the best. Returns the argument.
template <class F>
[[nodiscard]] double minimise_log_scan(F&& f, double lo, double hi, int n = 64) {
  const double r = std::log(hi / lo);
  int best = 0;
  double fbest = std::numeric_limits<double>::infinity();
  const auto at = [&](int k) { return lo * std::exp(r * k / (n - 1)); };
  for (int k = 0; k < n; ++k)
    if (const double v = f(at(k)); v < fbest) fbest = v, best = k;
  double a = at(std::max(best - 1, 0)), b = at(std::min(best + 1, n - 1));
  const double phi = 0.5 * (std::sqrt(5.0) - 1.0);
  double c = b - phi * (b - a), d = a + phi * (b - a), fc = f(c), fd = f(d);
  for (int it = 0; it < 80 && b - a > 1e-9 * b; ++it) {
    if (fc < fd) {
      b = d, d = c, fd = fc, c = b - phi * (b - a), fc = f(c);
    } else {
      a = c, c = d, fc = fd, d = a + phi * (b - a), fd = f(d);
    }
  }
  return 0.5 * (a + b);
}

[[nodiscard]] inline double percentile(std::vector<double> v, double p) {
  if (v.empty()) return nan;
  std::sort(v.begin(), v.end());
  const double at = p * static_cast<double>(v.size() - 1);
  const auto k = static_cast<std::size_t>(std::floor(at));
  if (k + 1 >= v.size()) return v.back();
  return v[k] + (at - static_cast<double>(k)) * (v[k + 1] - v[k]);
}

}  // namespace detail

/// The decay heights (10 % and 5 %) of a column's excess displacement, and e_s.
inline void decay_heights(std::span<const ColumnBin> bins, const BandMeasureOptions& o, BandMeasures& out) {
  const std::vector<ColumnBin> b = detail::bins_above_tips(bins);
  const auto fail = [&](const std::string& why) {
    for (BandHeight* h : {&out.decay_10, &out.decay_05}) h->reason = why;
  };
  if (b.size() < 6) return fail("fewer than 6 bins above the tips");
  const double top = b.back().z;
  std::vector<const ColumnBin*> far;
  for (const auto& x : b)
    if (x.z > 0.5 * top) far.push_back(&x);
  if (far.size() < 2) return fail("fewer than 2 bins in the upper half for the far field's line");
  Eigen::MatrixXd basis(static_cast<Eigen::Index>(far.size()), 2);
  Eigen::VectorXd v(static_cast<Eigen::Index>(far.size()));
  for (std::size_t k = 0; k < far.size(); ++k) {
    basis(static_cast<Eigen::Index>(k), 0) = 1.0;
    basis(static_cast<Eigen::Index>(k), 1) = far[k]->z;
    v(static_cast<Eigen::Index>(k)) = far[k]->v;
  }
  const detail::LinearFit line = detail::least_squares(basis, v);
  if (!std::isfinite(line.sse)) return fail("the far field's bins all lie at one height");
  std::vector<ProfileSample> e;
  for (const auto& x : b) e.push_back({x.z, x.v - (line.coefficients(0) + line.coefficients(1) * x.z)});
  // The excess at the surface: the line through the three lowest bins, at z = 0 (a bin's
  // centre lies half a bin above its bottom, where the band's excess is already smaller).
  Eigen::Matrix<double, 3, 2> low;
  Eigen::Vector3d low_e;
  for (Eigen::Index k = 0; k < 3; ++k) {
    low(k, 0) = 1.0, low(k, 1) = e[static_cast<std::size_t>(k)].z;
    low_e(k) = e[static_cast<std::size_t>(k)].value;
  }
  out.surface_excess = detail::least_squares(low, low_e).coefficients(0);
  if (!(out.surface_excess >= o.min_drop))
    return fail("no band: the excess displacement at the surface is " + detail::text(out.surface_excess) +
                " of the boundary's, less than " + detail::text(o.min_drop));
  for (auto [h, fraction] : {std::pair{&out.decay_10, 0.10}, std::pair{&out.decay_05, 0.05}}) {
    const double level = fraction * out.surface_excess;
    for (std::size_t k = 1; k < e.size() && !h->found; ++k) {
      bool lasting = true;
      for (std::size_t n = 0; n < std::max<std::size_t>(o.persistence, 1) && k + n < e.size(); ++n)
        lasting = lasting && e[k + n].value < level;
      if (lasting && e[k - 1].value >= level) {
        h->z_d50 = detail::crossing(e[k - 1], e[k], level);
        h->found = true;
      }
    }
    if (!h->found) h->reason = "the excess displacement stays above its level up to the top of the column";
  }
}

/// The tanh fit of a column's profile above the tips.
[[nodiscard]] inline TanhFit tanh_fit(std::span<const ColumnBin> bins, const BandMeasureOptions& o = {}) {
  TanhFit f;
  const std::vector<ColumnBin> b = detail::bins_above_tips(bins);
  if (b.size() < 6) {
    f.thickness.reason = "fewer than 6 bins above the tips";
    return f;
  }
  const auto fit_at = [&](double w) {
    return detail::fit_bins(b, [w](double z) { return std::array{1.0, z, 1.0 - std::tanh(z / w)}; });
  };
  const double top = b.back().z, lo = 0.1, hi = std::max(top, 1.0);
  const double w = detail::minimise_log_scan([&](double x) { return fit_at(x).sse; }, lo, hi);
  const detail::LinearFit best = fit_at(w);
  if (!std::isfinite(best.sse)) {
    f.thickness.reason = "the fit is singular";
    return f;
  }
  f.w_d50 = w;
  f.far_slope = best.coefficients(1);
  f.amplitude = best.coefficients(2);
  f.rms = std::sqrt(best.sse / static_cast<double>(b.size()));
  if (w <= 1.01 * lo || w >= 0.99 * hi)
    f.thickness.reason = "the fitted width lies at the end of its range (" + detail::text(w) + " D50)";
  else if (!(f.amplitude >= o.min_drop))
    f.thickness.reason =
        "no band: the fitted amplitude " + detail::text(f.amplitude) + " is less than " + detail::text(o.min_drop);
  else
    f.thickness = {true, std::atanh(0.9) * w, ""};
  return f;
}

/// The knee of a column's profile above the tips: a continuous two-line fit.
[[nodiscard]] inline KneeFit knee_fit(std::span<const ColumnBin> bins) {
  KneeFit f;
  const std::vector<ColumnBin> b = detail::bins_above_tips(bins);
  if (b.size() < 6) {
    f.knee.reason = "fewer than 6 bins above the tips";
    return f;
  }
  const auto fit_at = [&](double knee) {
    return detail::fit_bins(b, [knee](double z) {
      return std::array{1.0, std::min(z - knee, 0.0), std::max(z - knee, 0.0)};
    });
  };
  // Every knee from the second bin to the third from the top, a twentieth of a bin apart: each
  // line has at least two bins (the sum of squares is not smooth enough in the knee for a
  // bracketing search).
  const double lo = b[1].z, hi = b[b.size() - 3].z, step = (b[1].z - b[0].z) / 20.0;
  double best_knee = detail::nan, best_sse = std::numeric_limits<double>::infinity();
  for (double k = lo; k <= hi + 1e-12; k += step)
    if (const double sse = fit_at(k).sse; sse < best_sse) best_sse = sse, best_knee = k;
  if (!std::isfinite(best_sse)) {
    f.knee.reason = "the fit is singular";
    return f;
  }
  const detail::LinearFit best = fit_at(best_knee);
  f.band_slope = best.coefficients(1);
  f.upper_slope = best.coefficients(2);
  f.rms = std::sqrt(best_sse / static_cast<double>(b.size()));
  if (!(f.band_slope < f.upper_slope && f.band_slope < 0.0))
    f.knee.reason = "no band: the profile is not steeper below the knee than above it";
  else
    f.knee = {true, best_knee, ""};
  return f;
}

/// The half-maximum rule on gamma_max averaged along the rows of each strip of the rough
/// section (strip_d50 wide, the last one what is left if at least half a strip).
[[nodiscard]] inline StripBands strip_bands(const strain::StrainField& f, const BandFrame& frame,
                                            const BandMeasureOptions& mo = {}, const BandOptions& o = {}) {
  StripBands out;
  const double width = mo.strip_d50 * frame.d50;
  if (!(width > 0.0) || !(frame.rough_length() > 0.0)) return out;
  const auto count = static_cast<std::size_t>(std::floor(frame.rough_length() / width + 0.5));
  std::vector<double> found;
  for (std::size_t s = 0; s < count; ++s) {
    const double x0 = frame.rough_x0 + static_cast<double>(s) * width;
    const double x1 = s + 1 == count ? frame.rough_x1 : x0 + width;
    const StrainBand band = strain_band(f, frame, o, x0, x1);
    out.x_d50.push_back((0.5 * (x0 + x1) - frame.rough_x0) / frame.d50);
    out.thickness_d50.push_back(band.found() ? band.thickness_d50() : detail::nan);
    if (band.found()) found.push_back(band.thickness_d50());
  }
  out.strips = count;
  out.found = found.size();
  if (!found.empty()) {
    out.max_d50 = *std::max_element(found.begin(), found.end());
    out.p90_d50 = detail::percentile(found, 0.9);
    out.median_d50 = detail::percentile(found, 0.5);
  }
  return out;
}

/// The column measures of this header on `bins` (shear_band.hpp's ColumnBand::bins) and the
/// strip measures on `field`, with `valley_depth_d50` recorded beside them.
[[nodiscard]] inline BandMeasures band_measures(std::span<const ColumnBin> bins, const strain::StrainField& field,
                                                const BandFrame& frame, double valley_depth_d50,
                                                const BandMeasureOptions& mo = {}, const BandOptions& o = {}) {
  BandMeasures m;
  m.valley_depth_d50 = valley_depth_d50;
  decay_heights(bins, mo, m);
  m.tanh = tanh_fit(bins, mo);
  m.knee = knee_fit(bins);
  m.strips = strip_bands(field, frame, mo, o);
  return m;
}

}  // namespace interphase::analysis

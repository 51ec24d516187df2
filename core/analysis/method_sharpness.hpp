// How sharply a strain method resolves a band: the full width at half maximum of gamma_max
// across a straight band, on an imposed slip line (the exact band has zero width, so the width
// is the method's own blur) and on the rupture bands of a run. The paper's title claim (section
// 3.3) is that the nearest-d/r method captures localisation more sharply than O'Sullivan et
// al.'s (2003) meshfree fit; this header measures both the same way, at the same place.
//
//   cross profile   gamma_max sampled on lines parallel to the band, at offsets t across it
//                   (step_d50 apart, out to +- half_span_d50), each the mean over the band's
//                   length of the nearest inside grid points; the peak is the largest value
//                   within +- peak_window_d50 of the line, the background the median over
//                   |t| >= half_span_d50 / 2, and the width the distance between the first
//                   crossings of the half level, bg + (peak - bg) / 2, on either side of the
//                   peak (interpolated). Those crossings must lie nearer the line than the
//                   far field does, or the band is too wide for the span and has no width.
//   imposed slip    every particle whose centre lies above y_slip moved by `slip` along x, no
//                   rotation: a slip line of zero thickness in the packing's own geometry. The
//                   strain is small strain, linear in the displacements, so the width does not
//                   depend on the slip's size.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numbers>
#include <string>
#include <vector>

#include "interphase/core/io/snapshot_data.hpp"
#include "interphase/core/strain/strain.hpp"
#include "shear_band.hpp"

namespace interphase::analysis {

/// A straight band: a point on it (length unit), its direction counter-clockwise from +x, and
/// the length over which the cross profile is averaged.
struct BandLine {
  double cx = 0.0, cy = 0.0;
  double from_plus_x_deg = 0.0;
  double length = 0.0;
};

/// The line of a band found by principal_axis (its centroid, major axis and length).
[[nodiscard]] inline BandLine line_of(const BandAxis& a, double d50) noexcept {
  return {a.cx, a.cy, a.from_plus_x_deg, a.length_d50 * d50};
}

struct CrossProfileOptions {
  double half_span_d50 = 6.0;    ///< offsets out to +- this, D50
  double step_d50 = 0.25;        ///< between offsets, D50
  double peak_window_d50 = 2.0;  ///< the peak is searched within +- this of the line
};

/// gamma_max across a band; widths in D50.
struct CrossProfile {
  bool found = false;
  std::string reason;
  std::vector<ProfileSample> samples;  ///< z: the offset t across the band (D50, along the left normal); value
  double peak = detail::nan, background = detail::nan;
  double lower_t = detail::nan, upper_t = detail::nan;  ///< the half level's crossings
  [[nodiscard]] double width_d50() const noexcept { return found ? upper_t - lower_t : detail::nan; }
};

/// The cross profile of `f`'s gamma_max across `line` (the rule at the top of this header).
[[nodiscard]] inline CrossProfile cross_profile(const strain::StrainField& f, const BandLine& line, double d50,
                                                const CrossProfileOptions& o = {}) {
  CrossProfile p;
  const strain::Grid& g = f.grid;
  const double a = line.from_plus_x_deg * std::numbers::pi / 180.0;
  const double ux = std::cos(a), uy = std::sin(a);  // along the band
  const double nx = -uy, ny = ux;                   // across it
  const double ds = 0.5 * std::min(g.dx, g.dy);
  const auto along = static_cast<std::int64_t>(std::floor(0.5 * line.length / ds));
  const auto across = static_cast<std::int64_t>(std::floor(o.half_span_d50 / o.step_d50 + 1e-9));
  for (std::int64_t m = -across; m <= across; ++m) {
    const double t = static_cast<double>(m) * o.step_d50;
    double sum = 0.0;
    std::size_t count = 0;
    for (std::int64_t n = -along; n <= along; ++n) {
      const double s = static_cast<double>(n) * ds;
      const double x = line.cx + s * ux + t * d50 * nx, y = line.cy + s * uy + t * d50 * ny;
      const auto i = static_cast<std::int64_t>(std::lround((x - g.x0) / g.dx));
      const auto j = static_cast<std::int64_t>(std::lround((y - g.y0) / g.dy));
      if (i < 0 || j < 0 || i >= g.nx || j >= g.ny) continue;
      const std::size_t k = g.index(static_cast<std::int32_t>(i), static_cast<std::int32_t>(j));
      if (!f.inside[k]) continue;
      const double q = f.at(k).gamma_max;
      if (!std::isfinite(q)) continue;
      sum += q;
      ++count;
    }
    if (count > 0) p.samples.push_back({t, sum / static_cast<double>(count)});
  }
  if (p.samples.size() < 5) {
    p.reason = "fewer than 5 offsets across the band have inside grid points";
    return p;
  }
  std::vector<double> far;
  std::size_t top = p.samples.size();
  for (std::size_t k = 0; k < p.samples.size(); ++k) {
    const ProfileSample& s = p.samples[k];
    if (std::abs(s.z) >= 0.5 * o.half_span_d50) far.push_back(s.value);
    if (std::abs(s.z) <= o.peak_window_d50 && (top == p.samples.size() || s.value > p.samples[top].value)) top = k;
  }
  if (far.empty() || top == p.samples.size()) {
    p.reason = "no inside grid points near the line or far from it";
    return p;
  }
  p.background = detail::median_of(far);
  p.peak = p.samples[top].value;
  if (!(p.peak > p.background)) {
    p.reason = "no band: the peak (" + detail::text(p.peak) + ") does not exceed the background (" +
               detail::text(p.background) + ")";
    return p;
  }
  const double level = p.background + 0.5 * (p.peak - p.background);
  std::size_t lo = top, hi = top;
  while (lo > 0 && p.samples[lo - 1].value >= level) --lo;
  while (hi + 1 < p.samples.size() && p.samples[hi + 1].value >= level) ++hi;
  if (lo == 0 || hi + 1 == p.samples.size()) {
    p.reason = "the half level is not crossed within +- " + detail::text(o.half_span_d50) + " D50 of the line";
    return p;
  }
  p.lower_t = detail::crossing(p.samples[lo - 1], p.samples[lo], level);
  p.upper_t = detail::crossing(p.samples[hi], p.samples[hi + 1], level);
  if (std::max(-p.lower_t, p.upper_t) >= 0.5 * o.half_span_d50) {
    p.reason = "the band reaches the far field (|t| >= " + detail::text(0.5 * o.half_span_d50) +
               " D50), where its background is taken: it is too wide for the span";
    return p;
  }
  p.found = true;
  return p;
}

/// Both methods' widths across one band, on a grid of one spacing: the same line, so the same
/// place, for each.
struct MethodWidths {
  double spacing_d50 = 0.0;
  CrossProfile nearest, osullivan;
};

/// A band of a run and its widths by each method, on the study's grid and on one of half its
/// spacing (the grid's own blur told from the method's).
struct BandSharpness {
  std::string band;  ///< "S1 right end", "S1 left end"
  BandLine line;     ///< from the nearest method's detection on the study's grid
  MethodWidths study_grid, half_grid;
};

/// The mean widths over bands both methods gave a width for.
struct MeanWidths {
  std::size_t bands = 0;
  double nearest_d50 = detail::nan, osullivan_d50 = detail::nan;
};

/// The mean of `widths` over those where both profiles were found.
template <class Range>
[[nodiscard]] MeanWidths mean_widths(const Range& widths) {
  MeanWidths m;
  double a = 0.0, b = 0.0;
  for (const MethodWidths& w : widths)
    if (w.nearest.found && w.osullivan.found) {
      a += w.nearest.width_d50(), b += w.osullivan.width_d50();
      ++m.bands;
    }
  if (m.bands > 0) m.nearest_d50 = a / static_cast<double>(m.bands), m.osullivan_d50 = b / static_cast<double>(m.bands);
  return m;
}

/// `ref` with every particle whose centre lies above `y_slip` moved by `slip` along x.
[[nodiscard]] inline io::Snapshot imposed_slip(const io::Snapshot& ref, double y_slip, double slip) {
  io::Snapshot out = ref;
  for (std::size_t k = 0; k < out.size(); ++k)
    if (out.y[k] > y_slip) out.x[k] += slip;
  return out;
}

/// One method's width on an imposed slip line.
struct SlipLineWidth {
  std::string method;                ///< "nearest" or "osullivan"
  double spacing_d50 = 0.0;          ///< the grid's spacing
  double support_d50 = detail::nan;  ///< O'Sullivan's support radius; NaN for the nearest method
  CrossProfile profile;
};

struct SlipLineOptions {
  std::vector<double> spacings_d50{0.25, 0.5, 1.0};
  std::vector<double> supports_d50{2.0, 3.0, 4.0};
  double slip_d50 = 0.5;    ///< the imposed slip, D50 (the width does not depend on it)
  double margin_d50 = 6.0;  ///< the band's length leaves this much of the packing at either side
  CrossProfileOptions profile;
};

/// The width of each method's band on a slip line imposed at mid-height of `ref` (the middle
/// of its extent), for every grid spacing and, for O'Sullivan's method, every support radius.
[[nodiscard]] inline std::vector<SlipLineWidth> slip_line_widths(const io::Snapshot& ref,
                                                                 const SlipLineOptions& o = {}) {
  const strain::Particles p0 = strain::particles_of(ref);
  const double d50 = strain::median_diameter(p0);
  const strain::Bounds b = strain::extent_of(p0);
  const double y_slip = 0.5 * (b.y0 + b.y1);
  const io::Snapshot moved = imposed_slip(ref, y_slip, o.slip_d50 * d50);
  const strain::Particles p1 = strain::particles_of(moved);
  const BandLine line{0.5 * (b.x0 + b.x1), y_slip, 0.0, std::max(0.0, b.x1 - b.x0 - 2.0 * o.margin_d50 * d50)};
  std::vector<SlipLineWidth> out;
  for (const double h : o.spacings_d50) {
    const strain::Grid grid = strain::grid_over(b, h * d50, h * d50);
    const auto width = [&](std::string method, double support, const strain::StrainField& f) {
      out.push_back({std::move(method), h, support, cross_profile(f, line, d50, o.profile)});
    };
    width("nearest", detail::nan, strain::compute_strain<strain::SmallStrain>(p0, p1, grid));
    for (const double r : o.supports_d50) {
      strain::OSullivan2003 method;
      method.support_d50 = r;
      width("osullivan", r, strain::compute_strain<strain::SmallStrain>(p0, p1, grid, method));
    }
  }
  return out;
}

}  // namespace interphase::analysis

// Shear band measures of the interface shear test (paper sections 3.4.2 to 3.4.5): the band
// thickness from a particle column's displacement profile and from the strain field, the peak
// height of the mound-shaped localisation zone, the orientations of the major band S2 and of
// the local rupture bands at the ends of the surface, and the inputs of the orientation
// theories (phi_p, psi_p, beta) from a run. No file I/O: `interphase bands` reads the run.
//
// Frame and units. Inputs are in one length unit (the run's metres) and in the reference
// configuration of the strain field (the start of shearing), with the rough section at rest.
// Every length in a result is in D50 and every height is measured from the top of the rough
// surface (z = (y - surface_top) / D50), as the paper quotes them ("8 to 10 median particle
// diameters from the surface asperities"). Angles are degrees from the horizontal in the
// convention of band_orientation.hpp and `interphase orient`: the paper's frame, measured
// from -x (the direction the lower boundary moves) turning towards +y, so a band rising
// towards -x has a positive angle (strain::BetaFrom::minus_x, the frame beta comes in).
//
// The thresholds, and why:
//
//   Both thicknesses use one rule on a profile q(z) sampled upward from the surface: the band
//   is the zone around the profile's maximum (searched over the lower half of the sample
//   above the surface, where the interface band forms) in which q exceeds
//       level = q_bg + f (q_0 - q_bg),   f = 0.5 by default,
//   q_bg being the far-field value, the median of q over the upper half of the sample, and
//   q_0 the band's own value, the median of q over the band. The thickness is the height of
//   the level's first lasting crossing above the maximum (interpolated linearly between
//   samples), measured from the surface top.
//   - f = 0.5 (half maximum above the far field) because it puts the edge of a sharp-edged
//     band exactly where it is whatever the symmetric smoothing: binning by one spacing,
//     central differences and the [1 2 1]/4 filter below all spread a step of q symmetrically
//     about its position, and a symmetrically spread step crosses its half-way level at the
//     step. Any other fraction moves the edge by a part of the smoothing width.
//   - q_bg is subtracted because neither profile goes to zero above the band: the paper's
//     columns keep a uniform slope up to the top wall (Figure 3.8b) and the maximum shear
//     strain of a granular assembly is never zero (piecewise rigid grains). A median ignores
//     the thin boundary layer at the top wall; it needs the band to stay in the lower half
//     of the sample, as the paper's 40 D50 samples do for bands of 8 to 10 D50.
//   - q_0 is found from the maximum of the 3-sample running median (a single spike, a row at
//     the asperity tops, is no band) by a few passes, each taking the median of q over the
//     band the previous q_0 gives: the maximum of noisy samples is biased high, the band's
//     median is not, and for a clean box-shaped band the two are equal.
//   - The crossing must last: the profile stays below the level for persistence = 3 samples
//     (the edge is at the first of them), so that a dip of one or two samples inside the
//     band is taken for the noise it is.
//   - No band is reported (found = false, with the reason; lengths NaN) when q_0 is not at
//     least min_contrast = 2 times the far field (uniform shear has no band), when the
//     profile has no positive maximum, or has too few samples; for strain also when q_0 is
//     below min_strain = 1e-6 (round-off of a rigid motion); for columns also when the band
//     takes up less than min_drop = 0.1 of the boundary displacement (a rigid column with
//     noise). An edge in the upper half (beyond_half) means the band is too thick for the
//     sample, the far field taken inside it: the thickness is then unreliable (the paper's
//     sample-height effect, section 3.4.3).
//
//   Mound (c): the connected zone of smoothed gamma_max >= q_bg + f_m (q_0 - q_bg), f_m =
//   0.25, touching the surface over the rough section; its highest point. The quarter level
//   takes the zone sheared distinctly more than the far field, the paper's mound, whose core
//   at the half level is the band (25 against 8 to 10 D50 at peak in the paper).
//
//   Orientation (d): the principal axis of gamma-weighted second moments of a thresholded
//   connected region (the direction of least spread of the weighted points about their
//   centroid is across the band); found only when the weight sits on at least 5 points
//   ((sum w)^2 / sum w^2 >= 5) and the elongation sqrt(lambda_1 / lambda_2) is at least 1.5
//   (a round blob has no direction).
//   - S2: the band-level (f) region touching the surface over the rough section, up to half
//     the box height.
//   - Rupture bands at the ends (S1, S1b, Scarpelli and Wood's notation): in a window over
//     the third of the rough section at that end, from two grid spacings above the S2 strain
//     thickness (S2's own transition and the reach of the smoothing, so that the edge of S2
//     is not taken for a band) up to half the box height, the largest connected region (by
//     weight) of smoothed gamma_max >= q_bg + f (w_max - q_bg), w_max the window's own
//     maximum: the window's half maximum, since local ruptures are weaker than S2 at the
//     surface and the global level would miss them. None unless w_max is at least
//     min_contrast = 2 times q_bg and w_max - q_bg at least min_rupture = 0.1 of q_0 - q_bg
//     (so that round-off or the far field's own scatter is not taken for a band). `window`
//     gives the axis of all band-level points of the whole end third, S2 included: the
//     average of the local bands that the paper's Table 3.3 lists.
//   The strain field is smoothed by a 3 x 3 mean over inside points before thresholding, so
//   that one noisy point neither starts a region nor bridges two; weights are the raw
//   gamma_max. Regions are 4-connected.
//
//   Theory inputs (e): phi_p = atan(peak stress ratio); psi_p and beta from the mean strain
//   increment over a region (strain::mobilised_dilation, beta in the -x frame), in
//   (i) the lower half of the box over the rough section and (ii) the right third of the
//   rough section, half the box height (the paper's two sampling regions), and (iii) the
//   left third for the rupture band at the active end.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "band_orientation.hpp"
#include "interphase/core/strain/dilation.hpp"
#include "interphase/core/strain/field.hpp"
#include "interphase/core/strain/grid.hpp"

namespace interphase::analysis {

namespace detail {
inline constexpr double nan = std::numeric_limits<double>::quiet_NaN();
}  // namespace detail

/// The geometry every measure refers to, in the length unit of the data, at rest (the start
/// of shearing): D50, the top of the rough surface, its x extent and the box.
struct BandFrame {
  double d50 = 0.0;
  double surface_top = 0.0;               ///< the highest point of the rough surface (y)
  double rough_x0 = 0.0, rough_x1 = 0.0;  ///< the rough section, between the dead zones
  double box_height = 0.0;                ///< the top wall's nominal height above the base
  double box_bottom = 0.0;                ///< the base (the dead zones' y)

  [[nodiscard]] double z_of(double y) const noexcept { return (y - surface_top) / d50; }
  [[nodiscard]] double rough_length() const noexcept { return rough_x1 - rough_x0; }
  [[nodiscard]] double half_height() const noexcept { return box_bottom + 0.5 * (box_height - box_bottom); }
};

/// The thresholds stated at the top of this header.
struct BandOptions {
  double level = 0.5;           ///< f: band edge at q_bg + f (q_0 - q_bg)
  double mound_level = 0.25;    ///< f_m: mound outline
  double min_contrast = 2.0;    ///< q_0 must be at least this multiple of q_bg
  double min_drop = 0.1;        ///< columns: least fraction of the boundary displacement across the band
  double min_strain = 1e-6;     ///< strain: least band value of gamma_max (below: round-off of a rigid motion)
  double min_rupture = 0.1;     ///< rupture bands: least (w_max - q_bg) / (q_0 - q_bg)
  std::size_t persistence = 3;  ///< an edge needs this many samples in a row below the level
  double min_elongation = 1.5;  ///< orientation: least sqrt(lambda_1 / lambda_2)
  std::size_t min_points = 5;   ///< orientation: least points in the region
};

/// One sample of a profile against height: z in D50 above the surface top.
struct ProfileSample {
  double z = 0.0, value = 0.0;
};

/// Where a profile's band lies (the rule at the top of this header). Heights in D50 above the
/// surface top; NaN where not found.
struct BandEdges {
  bool found = false;
  std::string reason;         ///< why not, when found is false
  double peak = detail::nan;  ///< q_0: the median of q over the band (see locate_band)
  double peak_z = detail::nan;
  double background = detail::nan;     ///< q_bg
  double level = detail::nan;          ///< q_bg + f (q_0 - q_bg)
  double lower_z = detail::nan;        ///< the level's first crossing below the maximum (or the lowest sample)
  double upper_z = detail::nan;        ///< the level's first crossing above the maximum (or the highest sample)
  bool reaches_top = false;            ///< no crossing above: the band meets the top of the data
  bool beyond_half = false;            ///< the edge lies in the upper half, where the far field is taken: the band is
                                       ///< too thick for the sample (section 3.4.3) and its thickness unreliable
  double thickness_d50 = detail::nan;  ///< max(upper_z, 0): from the surface top
};

namespace detail {

[[nodiscard]] inline double median_of(std::vector<double> v) {
  if (v.empty()) return nan;
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double m = v[mid];
  if (v.size() % 2 == 0) m = 0.5 * (m + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid)));
  return m;
}

/// z where the segment from sample a to sample b crosses `level` (a and b on either side).
[[nodiscard]] inline double crossing(const ProfileSample& a, const ProfileSample& b, double level) noexcept {
  const double dv = b.value - a.value;
  return dv == 0.0 ? 0.5 * (a.z + b.z) : a.z + (level - a.value) / dv * (b.z - a.z);
}

/// Shortest text of a number, for reasons.
[[nodiscard]] inline std::string text(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

/// The [1 2 1]/4 filter over a sampled profile (ends: [2 1]/3), symmetric so that the half
/// level of a step stays where the step is.
[[nodiscard]] inline std::vector<ProfileSample> smooth121(const std::vector<ProfileSample>& s) {
  if (s.size() < 3) return s;
  std::vector<ProfileSample> out = s;
  for (std::size_t k = 0; k < s.size(); ++k) {
    double sum = 2.0 * s[k].value, w = 2.0;
    if (k > 0) sum += s[k - 1].value, w += 1.0;
    if (k + 1 < s.size()) sum += s[k + 1].value, w += 1.0;
    out[k].value = sum / w;
  }
  return out;
}

}  // namespace detail

/// The band of a profile sorted by z (the rule at the top of this header): maximum over
/// 0 <= z <= top/2, far field the median over z > top/2, edges at the first crossings of the
/// level on either side of the maximum. The maximum is that of the 3-sample running median
/// (a single spike is not the band). q_0 starts at that maximum and is then the median of the
/// samples between the edges it gives, repeated until it settles (a few passes): the maximum
/// of noisy samples is biased high, the band's median is not, and for a clean box-shaped
/// band the two are equal. The contrast test uses that q_0.
[[nodiscard]] inline BandEdges locate_band(const std::vector<ProfileSample>& s, const BandOptions& o = {}) {
  BandEdges e;
  constexpr double tol = 1e-9;
  std::size_t above = 0;
  for (const auto& p : s) above += p.z >= -tol;
  if (above < 3) {
    e.reason = "fewer than 3 samples above the surface";
    return e;
  }
  const double top = s.back().z, mid = 0.5 * top;
  // The maximum is taken over the 3-sample running median, which keeps a band's edges where
  // they are but not a single spike (a row at the asperity tops, one stray particle).
  const auto median3 = [&](std::size_t k) {
    if (k == 0 || k + 1 >= s.size()) return s[k].value;
    const double a = s[k - 1].value, b = s[k].value, c = s[k + 1].value;
    return std::max(std::min(a, b), std::min(std::max(a, b), c));
  };
  std::vector<double> far;
  std::size_t peak = s.size();
  for (std::size_t k = 0; k < s.size(); ++k) {
    if (s[k].z > mid)
      far.push_back(s[k].value);
    else if (s[k].z >= -tol && (peak == s.size() || median3(k) > median3(peak)))
      peak = k;
  }
  if (peak == s.size() || far.empty()) {
    e.reason = "no samples in the lower or in the upper half of the sample";
    return e;
  }
  e.peak_z = s[peak].z, e.background = detail::median_of(far);
  if (!(median3(peak) > 0.0)) {
    e.peak = median3(peak);
    e.reason = "no shear: the profile's maximum near the surface is " + detail::text(e.peak);
    return e;
  }
  // A dip of fewer than o.persistence samples below the level is noise inside the band, not
  // its edge.
  const auto edges_at = [&](double level) {
    // Samples k, k + step, ... (o.persistence of them, those that exist) all below the level.
    const auto below = [&](std::size_t k, std::ptrdiff_t step) {
      for (std::size_t n = 0; n < std::max<std::size_t>(o.persistence, 1); ++n) {
        const auto m = static_cast<std::ptrdiff_t>(k) + static_cast<std::ptrdiff_t>(n) * step;
        if (m < 0 || m >= static_cast<std::ptrdiff_t>(s.size())) break;
        if (!(s[static_cast<std::size_t>(m)].value < level)) return false;
      }
      return true;
    };
    e.level = level;
    e.upper_z = top;
    e.reaches_top = true;
    for (std::size_t k = peak + 1; k < s.size(); ++k)
      if (below(k, 1)) {
        e.upper_z = detail::crossing(s[k - 1], s[k], level);
        e.reaches_top = false;
        break;
      }
    e.lower_z = s.front().z;
    for (std::size_t k = peak; k-- > 0;)
      if (below(k, -1)) {
        e.lower_z = detail::crossing(s[k], s[k + 1], level);
        break;
      }
  };
  // q_0 starts as the maximum and becomes the median of q over the band it gives, until that
  // settles: the maximum of noisy samples lies above the band's value, the median does not.
  double q0 = median3(peak);
  for (int pass = 0; pass < 8; ++pass) {
    edges_at(e.background + o.level * (q0 - e.background));
    std::vector<double> in;
    for (const auto& p : s)
      if (p.z >= e.lower_z && p.z <= e.upper_z) in.push_back(p.value);
    const double next = in.empty() ? q0 : detail::median_of(in);
    if (next == q0) break;
    q0 = next;
  }
  e.peak = q0;
  if (!(q0 > e.background) || q0 < o.min_contrast * std::max(e.background, 0.0)) {
    e.reason = "no localisation: the profile near the surface (" + detail::text(q0) + ") is less than " +
               detail::text(o.min_contrast) + " times the far field (" + detail::text(e.background) + ")";
    e.level = e.lower_z = e.upper_z = detail::nan;
    e.reaches_top = false;
    return e;
  }
  edges_at(e.background + o.level * (q0 - e.background));
  e.thickness_d50 = std::max(e.upper_z, 0.0);
  e.beyond_half = e.upper_z > mid;
  e.found = true;
  return e;
}

// ---- (a) Thickness from a column's horizontal displacement profile (Figures 3.8, 3.12) ------

/// One particle of a column: its height at the start of shearing and its horizontal
/// displacement since then.
struct ColumnParticle {
  double y0 = 0.0, ux = 0.0;
};

/// A height bin of the column: its centre z (D50 above the surface top), the mean normalised
/// displacement v = ux / u_boundary of its particles, and how many there are.
struct ColumnBin {
  double z = 0.0, v = 0.0;
  std::size_t count = 0;
};

struct ColumnBand {
  BandEdges edges;                      ///< on the smoothed gradient g = -dv/dz (per D50)
  double drop = detail::nan;            ///< v(surface) - v(upper edge): the boundary displacement's share in the band
  std::vector<ColumnBin> bins;          ///< non-empty bins, upward
  std::vector<ProfileSample> gradient;  ///< g between neighbouring bins, after the [1 2 1]/4 filter
  [[nodiscard]] bool found() const noexcept { return edges.found; }
  [[nodiscard]] double thickness_d50() const noexcept { return edges.thickness_d50; }
};

/// The band of one column (measure (a)). The particles' heights y0 are sorted into bins of
/// `bin_d50` D50 whose edges start at the surface top; v = ux / boundary_displacement is
/// averaged per bin (1 at the moving boundary, 0 for a particle at rest); g = -dv/dz between
/// the centres of neighbouring non-empty bins, filtered [1 2 1]/4, is the profile of the rule
/// at the top of this header (a linear ramp of v over a width W gives g = 1/W inside it).
/// `boundary_displacement` is signed (negative for the paper's leftward motion) and must not
/// be zero. Not found, with the reason, for an empty column or no band.
[[nodiscard]] inline ColumnBand column_band(std::span<const ColumnParticle> column, double boundary_displacement,
                                            const BandFrame& frame, double bin_d50 = 1.0, const BandOptions& o = {}) {
  ColumnBand out;
  if (column.empty()) {
    out.edges.reason = "the column has no particles";
    return out;
  }
  if (!(std::abs(boundary_displacement) > 0.0) || !std::isfinite(boundary_displacement)) {
    out.edges.reason = "the boundary displacement is zero: nothing to normalise by";
    return out;
  }
  if (!(bin_d50 > 0.0) || !(frame.d50 > 0.0)) {
    out.edges.reason = "the bin width and D50 must be positive";
    return out;
  }
  // Bin k holds z in [k, k + 1) bin widths; k may be negative (particles in the valleys).
  double zmin = std::numeric_limits<double>::max(), zmax = std::numeric_limits<double>::lowest();
  for (const auto& p : column) zmin = std::min(zmin, frame.z_of(p.y0)), zmax = std::max(zmax, frame.z_of(p.y0));
  const auto first = static_cast<std::int64_t>(std::floor(zmin / bin_d50));
  const auto last = static_cast<std::int64_t>(std::floor(zmax / bin_d50));
  std::vector<double> sum(static_cast<std::size_t>(last - first + 1), 0.0);
  std::vector<std::size_t> count(sum.size(), 0);
  for (const auto& p : column) {
    const auto k = static_cast<std::size_t>(static_cast<std::int64_t>(std::floor(frame.z_of(p.y0) / bin_d50)) - first);
    sum[k] += p.ux / boundary_displacement;
    ++count[k];
  }
  // Each bin sits at its centre, not at its particles' mean height: two neighbouring bins'
  // mean heights can lie arbitrarily close, and the difference quotient between them would
  // amplify the noise without bound.
  for (std::size_t k = 0; k < sum.size(); ++k)
    if (count[k] > 0)
      out.bins.push_back({(static_cast<double>(first + static_cast<std::int64_t>(k)) + 0.5) * bin_d50,
                          sum[k] / static_cast<double>(count[k]), count[k]});
  std::vector<ProfileSample> g;
  for (std::size_t k = 1; k < out.bins.size(); ++k) {
    const ColumnBin &a = out.bins[k - 1], &b = out.bins[k];
    g.push_back({0.5 * (a.z + b.z), -(b.v - a.v) / (b.z - a.z)});
  }
  out.gradient = detail::smooth121(g);
  out.edges = locate_band(out.gradient, o);
  if (!out.edges.found) return out;
  // v at a height, interpolated between bin centres (held constant beyond them).
  const auto v_at = [&](double z) {
    if (z <= out.bins.front().z) return out.bins.front().v;
    for (std::size_t k = 1; k < out.bins.size(); ++k)
      if (z <= out.bins[k].z) {
        const ColumnBin &a = out.bins[k - 1], &b = out.bins[k];
        return a.v + (z - a.z) / (b.z - a.z) * (b.v - a.v);
      }
    return out.bins.back().v;
  };
  out.drop = v_at(0.0) - v_at(out.edges.upper_z);
  if (!(out.drop >= o.min_drop)) {
    out.edges.found = false;
    out.edges.reason = "no band: it takes up " + detail::text(out.drop) + " of the boundary displacement, less than " +
                       detail::text(o.min_drop);
    out.edges.thickness_d50 = detail::nan;
  }
  return out;
}

// ---- (b) Thickness from the strain field ------------------------------------------------------

/// One grid row's mean gamma_max over the inside points above the rough section.
struct StrainRow {
  double z = 0.0, gamma = 0.0;
  std::size_t points = 0;
};

struct StrainBand {
  BandEdges edges;  ///< on the row-averaged gamma_max
  std::vector<StrainRow> rows;
  [[nodiscard]] bool found() const noexcept { return edges.found; }
  [[nodiscard]] double thickness_d50() const noexcept { return edges.thickness_d50; }
};

/// The band of a strain field (measure (b)): gamma_max averaged along each grid row over the
/// inside points with x0 <= x <= x1 (masked points excluded), rows without such points left
/// out, then the rule at the top of this header. The field's grid lies over the configuration
/// `frame` describes (the start of shearing).
[[nodiscard]] inline StrainBand strain_band(const strain::StrainField& f, const BandFrame& frame, const BandOptions& o,
                                            double x0, double x1) {
  StrainBand out;
  const strain::Grid& g = f.grid;
  std::vector<ProfileSample> s;
  for (std::int32_t j = 0; j < g.ny; ++j) {
    double sum = 0.0;
    std::size_t n = 0;
    for (std::int32_t i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      const double x = g.x(i);
      if (!f.inside[k] || x < x0 || x > x1) continue;
      const double gamma = strain::max_shear(f.strain[k]);
      if (!std::isfinite(gamma)) continue;
      sum += gamma, ++n;
    }
    if (n == 0) continue;
    out.rows.push_back({frame.z_of(g.y(j)), sum / static_cast<double>(n), n});
    s.push_back({out.rows.back().z, out.rows.back().gamma});
  }
  if (out.rows.empty()) {
    out.edges.reason = "no inside grid points over the rough section";
    return out;
  }
  out.edges = locate_band(s, o);
  if (out.edges.found && !(out.edges.peak >= o.min_strain)) {
    const double band_value = out.edges.peak, far = out.edges.background;
    out.edges = {};
    out.edges.peak = band_value, out.edges.background = far;
    out.edges.reason =
        "no shear: the band's gamma_max " + detail::text(band_value) + " is below " + detail::text(o.min_strain);
  }
  return out;
}

/// The band of a strain field over the whole rough section.
[[nodiscard]] inline StrainBand strain_band(const strain::StrainField& f, const BandFrame& frame,
                                            const BandOptions& o = {}) {
  return strain_band(f, frame, o, frame.rough_x0, frame.rough_x1);
}

// ---- Thresholded regions ------------------------------------------------------------------------

/// gamma_max after a 3 x 3 mean over the inside points (NaN outside): the field the regions
/// below are thresholded on.
[[nodiscard]] inline std::vector<double> smoothed_gamma(const strain::StrainField& f) {
  const strain::Grid& g = f.grid;
  std::vector<double> raw(f.size(), detail::nan), out(f.size(), detail::nan);
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f.inside[k]) raw[k] = strain::max_shear(f.strain[k]);
  for (std::int32_t j = 0; j < g.ny; ++j)
    for (std::int32_t i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      if (!std::isfinite(raw[k])) continue;
      double sum = 0.0;
      int n = 0;
      for (std::int32_t dj = -1; dj <= 1; ++dj)
        for (std::int32_t di = -1; di <= 1; ++di) {
          const std::int32_t a = i + di, b = j + dj;
          if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) continue;
          const double v = raw[g.index(a, b)];
          if (std::isfinite(v)) sum += v, ++n;
        }
      out[k] = sum / n;
    }
  return out;
}

/// Labels of the 4-connected regions of `mask` (0 outside every region, 1, 2, ... inside).
[[nodiscard]] inline std::vector<std::int32_t> label_regions(const strain::Grid& g,
                                                             const std::vector<std::uint8_t>& mask) {
  std::vector<std::int32_t> label(mask.size(), 0);
  std::vector<std::size_t> stack;
  std::int32_t next = 0;
  for (std::size_t seed = 0; seed < mask.size(); ++seed) {
    if (!mask[seed] || label[seed]) continue;
    label[seed] = ++next;
    stack.assign(1, seed);
    while (!stack.empty()) {
      const std::size_t k = stack.back();
      stack.pop_back();
      const std::int32_t i = g.column(k), j = g.row(k);
      const auto visit = [&](std::int32_t a, std::int32_t b) {
        if (a < 0 || b < 0 || a >= g.nx || b >= g.ny) return;
        const std::size_t m = g.index(a, b);
        if (mask[m] && !label[m]) label[m] = next, stack.push_back(m);
      };
      visit(i - 1, j), visit(i + 1, j), visit(i, j - 1), visit(i, j + 1);
    }
  }
  return label;
}

// ---- (c) The mound-shaped localisation zone ---------------------------------------------------

struct Mound {
  bool found = false;
  std::string reason;
  double height_d50 = detail::nan;  ///< the highest point of the zone above the surface top
  double x = detail::nan;           ///< where that point is (length unit, reference configuration)
  double level = detail::nan;       ///< the gamma_max threshold used
  std::size_t points = 0;           ///< grid points in the zone
  bool reaches_top = false;         ///< the zone reaches the highest inside row: the height is a lower bound
};

namespace detail {
/// Inside points over the rough section with lo <= y <= hi.
[[nodiscard]] inline bool in_window(const strain::StrainField& f, std::size_t k, double x0, double x1, double lo,
                                    double hi) {
  const double x = f.grid.x_of(k), y = f.grid.y_of(k);
  return f.inside[k] && x >= x0 && x <= x1 && y >= lo && y <= hi;
}
/// The points of the regions of `mask` that touch the surface: hold a point less than
/// max(dy, D50) above the surface top (the first row or two, so that one quiet row right at
/// the asperity tops does not detach the band).
[[nodiscard]] inline std::vector<std::uint8_t> touching_surface(const strain::StrainField& f,
                                                                const std::vector<std::uint8_t>& mask,
                                                                const BandFrame& frame) {
  const strain::Grid& g = f.grid;
  const auto label = label_regions(g, mask);
  const double reach = frame.surface_top + std::max(g.dy, frame.d50);
  std::vector<std::uint8_t> keep;
  for (std::size_t k = 0; k < label.size(); ++k) {
    if (label[k] == 0 || g.y_of(k) >= reach) continue;
    const auto l = static_cast<std::size_t>(label[k]);
    if (keep.size() <= l) keep.resize(l + 1, 0);
    keep[l] = 1;
  }
  std::vector<std::uint8_t> out(mask.size(), 0);
  for (std::size_t k = 0; k < label.size(); ++k) {
    const auto l = static_cast<std::size_t>(label[k]);
    out[k] = label[k] > 0 && l < keep.size() && keep[l];
  }
  return out;
}
}  // namespace detail

/// The mound (measure (c)): the zone of smoothed gamma_max at or above
/// q_bg + f_m (q_0 - q_bg) (q_0, q_bg of `band`, the field's strain profile) over the rough
/// section and above the surface top, 4-connected to the first grid row above the surface;
/// its highest point.
[[nodiscard]] inline Mound mound_of(const strain::StrainField& f, const StrainBand& band, const BandFrame& frame,
                                    const BandOptions& o = {}) {
  Mound m;
  if (!band.found()) {
    m.reason = "no strain band: " + band.edges.reason;
    return m;
  }
  m.level = band.edges.background + o.mound_level * (band.edges.peak - band.edges.background);
  const std::vector<double> s = smoothed_gamma(f);
  std::vector<std::uint8_t> mask(f.size(), 0);
  double top_inside = std::numeric_limits<double>::lowest();
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!detail::in_window(f, k, frame.rough_x0, frame.rough_x1, frame.surface_top, std::numeric_limits<double>::max()))
      continue;
    top_inside = std::max(top_inside, f.grid.y_of(k));
    mask[k] = s[k] >= m.level;
  }
  const auto zone = detail::touching_surface(f, mask, frame);
  double best = std::numeric_limits<double>::lowest();
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!zone[k]) continue;
    ++m.points;
    if (f.grid.y_of(k) > best) best = f.grid.y_of(k), m.x = f.grid.x_of(k);
  }
  if (m.points == 0) {
    m.reason = "no high-strain zone touches the surface";
    m.x = detail::nan;
    return m;
  }
  m.found = true;
  m.height_d50 = frame.z_of(best);
  m.reaches_top = best >= top_inside - 0.5 * f.grid.dy;
  return m;
}

// ---- (d) Orientations ---------------------------------------------------------------------------

/// The angle of a line given counter-clockwise from +x, in the paper's frame of
/// band_orientation.hpp (from -x towards +y): a mirror image, reduced to (-90, 90].
[[nodiscard]] inline double paper_angle(double ccw_from_plus_x_deg) noexcept {
  return strain::detail::axis_angle(-ccw_from_plus_x_deg);
}

/// The principal axis of a weighted set of grid points.
struct BandAxis {
  bool found = false;
  std::string reason;
  double theta_deg = detail::nan;             ///< the major axis, paper's frame (band_orientation.hpp)
  double from_plus_x_deg = detail::nan;       ///< the same axis, counter-clockwise from +x
  double elongation = detail::nan;            ///< sqrt(lambda_1 / lambda_2), infinite for a line
  double cx = detail::nan, cy = detail::nan;  ///< the weighted centroid (length unit)
  double length_d50 = detail::nan;            ///< sqrt(12 lambda_1): the length of a uniform bar of that spread
  double width_d50 = detail::nan;             ///< sqrt(12 lambda_2)
  double level = detail::nan;                 ///< the gamma_max threshold that made the region
  std::size_t points = 0;
};

/// The gamma_max-weighted principal axis of the points where `region` is 1: centroid, second
/// moments C, major axis at 0.5 atan2(2 C_xy, C_xx - C_yy). Weights max(gamma_max, 0); equal
/// weights if all are zero. Not found when the weight sits on fewer than o.min_points points
/// ((sum w)^2 / sum w^2) or the elongation is below o.min_elongation.
[[nodiscard]] inline BandAxis principal_axis(const strain::StrainField& f, const std::vector<std::uint8_t>& region,
                                             const BandFrame& frame, const BandOptions& o = {}) {
  BandAxis a;
  double w = 0.0, sx = 0.0, sy = 0.0;
  std::vector<double> weight(f.size(), 0.0);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!region[k]) continue;
    ++a.points;
    const double gamma = f.inside[k] ? strain::max_shear(f.strain[k]) : 0.0;
    weight[k] = std::isfinite(gamma) ? std::max(gamma, 0.0) : 0.0;
    w += weight[k];
  }
  if (a.points < o.min_points) {
    a.reason = "the region has " + std::to_string(a.points) + " points, fewer than " + std::to_string(o.min_points);
    return a;
  }
  if (!(w > 0.0))
    for (std::size_t k = 0; k < f.size(); ++k) weight[k] = region[k] ? 1.0 : 0.0, w += weight[k];
  // The points that carry the weight: (sum w)^2 / sum w^2, all of them for equal weights.
  double w2 = 0.0;
  for (const double v : weight) w2 += v * v;
  if ((w * w) / w2 < static_cast<double>(o.min_points)) {
    a.reason = "the region's weight sits on fewer than " + std::to_string(o.min_points) + " points";
    return a;
  }
  for (std::size_t k = 0; k < f.size(); ++k) sx += weight[k] * f.grid.x_of(k), sy += weight[k] * f.grid.y_of(k);
  a.cx = sx / w, a.cy = sy / w;
  double cxx = 0.0, cyy = 0.0, cxy = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (weight[k] == 0.0) continue;
    const double dx = f.grid.x_of(k) - a.cx, dy = f.grid.y_of(k) - a.cy;
    cxx += weight[k] * dx * dx, cyy += weight[k] * dy * dy, cxy += weight[k] * dx * dy;
  }
  cxx /= w, cyy /= w, cxy /= w;
  const double centre = 0.5 * (cxx + cyy), radius = std::hypot(0.5 * (cxx - cyy), cxy);
  const double l1 = centre + radius, l2 = std::max(centre - radius, 0.0);
  a.from_plus_x_deg = strain::detail::axis_angle(0.5 * std::atan2(2.0 * cxy, cxx - cyy) * 180.0 / std::numbers::pi);
  a.theta_deg = paper_angle(a.from_plus_x_deg);
  a.elongation = l2 > 0.0 ? std::sqrt(l1 / l2) : std::numeric_limits<double>::infinity();
  a.length_d50 = std::sqrt(12.0 * l1) / frame.d50;
  a.width_d50 = std::sqrt(12.0 * l2) / frame.d50;
  if (!(l1 > 0.0) || !(a.elongation >= o.min_elongation)) {
    a.reason = "the region is not elongated (sqrt(lambda_1/lambda_2) = " + detail::text(a.elongation) + " < " +
               detail::text(o.min_elongation) + "): it has no direction";
    return a;
  }
  a.found = true;
  return a;
}

/// The orientation of the major band S2: the principal axis of the band-level region
/// (smoothed gamma_max >= band.edges.level) over the rough section, from the surface top to
/// half the box height, 4-connected to the first grid row above the surface.
[[nodiscard]] inline BandAxis s2_orientation(const strain::StrainField& f, const StrainBand& band,
                                             const BandFrame& frame, const BandOptions& o = {}) {
  if (!band.found()) {
    BandAxis a;
    a.reason = "no strain band: " + band.edges.reason;
    return a;
  }
  const std::vector<double> s = smoothed_gamma(f);
  std::vector<std::uint8_t> mask(f.size(), 0);
  for (std::size_t k = 0; k < f.size(); ++k)
    mask[k] = detail::in_window(f, k, frame.rough_x0, frame.rough_x1, frame.surface_top, frame.half_height()) &&
              s[k] >= band.edges.level;
  BandAxis a = principal_axis(f, detail::touching_surface(f, mask, frame), frame, o);
  a.level = band.edges.level;
  if (a.points == 0) a.reason = "no band-level region touches the surface";
  return a;
}

enum class SurfaceEnd { left, right };

/// The local rupture bands at one end of the surface.
struct RuptureBand {
  BandAxis band;    ///< the largest region of the window above S2, at the window's half maximum
  BandAxis window;  ///< all band-level points of the whole window (S2 included): the local average
};

/// Rupture bands at one end (measure (d)): windows over the third of the rough section at
/// `end`, half the box height, as stated at the top of this header. `band` is the field's
/// strain profile (its level, far field and thickness).
[[nodiscard]] inline RuptureBand rupture_orientation(const strain::StrainField& f, const StrainBand& band,
                                                     const BandFrame& frame, SurfaceEnd end,
                                                     const BandOptions& o = {}) {
  RuptureBand r;
  if (!band.found()) {
    r.band.reason = r.window.reason = "no strain band: " + band.edges.reason;
    return r;
  }
  const double third = frame.rough_length() / 3.0;
  const double x0 = end == SurfaceEnd::left ? frame.rough_x0 : frame.rough_x1 - third;
  const double x1 = x0 + third;
  const double hi = frame.half_height();
  const std::vector<double> s = smoothed_gamma(f);

  std::vector<std::uint8_t> mask(f.size(), 0);
  for (std::size_t k = 0; k < f.size(); ++k)
    mask[k] = detail::in_window(f, k, x0, x1, frame.surface_top, hi) && s[k] >= band.edges.level;
  r.window = principal_axis(f, mask, frame, o);
  r.window.level = band.edges.level;

  // Above S2: two grid spacings above its strain thickness, one for the band's own transition
  // (its half level is crossed inside a transition a spacing wide) and one for the reach of
  // the 3 x 3 smoothing, so that the edge of S2 does not count as a band of the window.
  const double lo =
      band.edges.reaches_top ? hi : frame.surface_top + band.thickness_d50() * frame.d50 + 2.0 * f.grid.dy;
  double w_max = std::numeric_limits<double>::lowest();
  for (std::size_t k = 0; k < f.size(); ++k)
    if (detail::in_window(f, k, x0, x1, lo, hi) && std::isfinite(s[k])) w_max = std::max(w_max, s[k]);
  if (w_max == std::numeric_limits<double>::lowest()) {
    r.band.reason = "no inside points in the window above the S2 band";
    return r;
  }
  const double bg = band.edges.background;
  if (!(w_max > bg) || w_max < o.min_contrast * std::max(bg, 0.0) ||
      w_max - bg < o.min_rupture * (band.edges.peak - bg)) {
    r.band.reason = "no local band above S2: the window's maximum (" + detail::text(w_max) + ") is less than " +
                    detail::text(o.min_contrast) + " times the far field (" + detail::text(bg) + ") or than " +
                    detail::text(o.min_rupture) + " of S2's excess over it";
    return r;
  }
  const double level = bg + o.level * (w_max - bg);
  for (std::size_t k = 0; k < f.size(); ++k) mask[k] = detail::in_window(f, k, x0, x1, lo, hi) && s[k] >= level;
  const auto label = label_regions(f.grid, mask);
  std::vector<double> weight;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!label[k]) continue;
    if (weight.size() <= static_cast<std::size_t>(label[k])) weight.resize(static_cast<std::size_t>(label[k]) + 1, 0.0);
    weight[static_cast<std::size_t>(label[k])] += s[k];  // smoothed, > level > 0 on every region point
  }
  const auto largest = static_cast<std::int32_t>(std::max_element(weight.begin(), weight.end()) - weight.begin());
  for (std::size_t k = 0; k < f.size(); ++k) mask[k] = label[k] == largest && largest > 0;
  r.band = principal_axis(f, mask, frame, o);
  r.band.level = level;
  return r;
}

// ---- (e) The inputs of the orientation theories (Eqs. 3-5 to 3-10) ------------------------------

/// phi_p = atan(peak stress ratio), degrees; NaN for a ratio that is not positive.
[[nodiscard]] inline double friction_angle_deg(double peak_stress_ratio) noexcept {
  if (!(peak_stress_ratio > 0.0) || !std::isfinite(peak_stress_ratio)) return detail::nan;
  return std::atan(peak_stress_ratio) * 180.0 / std::numbers::pi;
}

/// The paper's sampling regions (section 3.4.5), over the rough section displaced by
/// `shift` along x (the surface's displacement at the configuration the increment is taken
/// over: negative for the paper's leftward motion).
struct SamplingRegions {
  strain::Bounds lower_half;   ///< (i) the lower half of the box over the rough section
  strain::Bounds right_third;  ///< (ii) the right third of the rough section, half the box height
  strain::Bounds left_third;   ///< the left third, likewise (the active end)
};

[[nodiscard]] inline SamplingRegions sampling_regions(const BandFrame& frame, double shift = 0.0) noexcept {
  const double x0 = frame.rough_x0 + shift, x1 = frame.rough_x1 + shift, third = frame.rough_length() / 3.0;
  const double lo = frame.box_bottom, hi = frame.half_height();
  return {{x0, lo, x1, hi}, {x1 - third, lo, x1, hi}, {x0, lo, x0 + third, hi}};
}

/// phi_p, psi_p, beta of one region and the four theoretical orientations they give.
struct RegionTheory {
  strain::Bounds region;
  double phi_deg = detail::nan;
  strain::DilationEstimate dilation;  ///< psi_p and beta (-x frame) of the mean increment
  std::optional<BandOrientations> theory;
  std::string reason;  ///< why there is no theory (no points, inputs outside the theories' domain)
};

/// The theory of one region: psi_p and beta from the mean of `increment` over `region`
/// (strain::mobilised_dilation, beta from -x), then Eqs. 3-5 to 3-10 when the inputs lie in
/// their domain (band_orientation.hpp); otherwise `reason` says which input is out.
[[nodiscard]] inline RegionTheory region_theory(double phi_deg, const strain::StrainField& increment,
                                                const strain::Bounds& region) {
  RegionTheory t;
  t.region = region;
  t.phi_deg = phi_deg;
  t.dilation = strain::mobilised_dilation(increment, region, strain::BetaFrom::minus_x);
  if (t.dilation.points == 0) {
    t.reason = "no inside grid points in the region";
    return t;
  }
  try {
    t.theory = band_orientations(phi_deg, t.dilation.psi_deg, t.dilation.beta_deg);
  } catch (const InputError& e) {
    t.reason = e.what();
  }
  return t;
}

}  // namespace interphase::analysis

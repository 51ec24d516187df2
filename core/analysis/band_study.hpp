// The shear band study of a finished interface shear run (paper sections 3.4.2 to 3.4.5): from
// the run's record in memory, which snapshot each measure is read at, the strain fields, the
// band thicknesses, the mound, the orientations and the inputs of the four theories. The
// measures themselves are shear_band.hpp's; `interphase bands` and `interphase run` fill the
// record (from the run directory's files, or from what the run holds) and write the result.
//
// The choices, and why:
//   - The peak is the paper's: the first maximum of the stress ratio before softening
//     (Figure 3.4, stress_peak.hpp's first_peak); a record without it (an older run, a curve
//     that never clearly softens) falls back to the largest ratio.
//   - Orientations and the mound are read at the snapshot nearest the peak, where the paper
//     reads them (Figures 3.9 and 3.10, Tables 3.2 and 3.3).
//   - The thickness is read after the peak, when the band has formed: at the first snapshot at
//     or beyond twice the peak displacement (the paper's 2 mm for a peak at 1 mm, Figure 3.8),
//     else the last; or at the snapshot the caller names.
//   - The measures side by side (band_measures.hpp) are read at the paper's stages: the
//     column's at 2 mm of shear, where Figures 3.8 and 3.12 show column 9 (else at the
//     thickness snapshot), the strain field's at steady state, the last snapshot, where
//     Figure 3.10 shows the band.
//   - The theory inputs (psi_p, beta) come from the small-strain increment between the two
//     snapshots that bracket the peak (the first at or beyond it and the one before, or the
//     start of shearing), over the configuration at the first of them: the mobilised values
//     at peak that Eqs. 3-5 to 3-10 take. phi_p = atan(peak stress ratio).
//   - The two strain methods are compared on the rupture bands at 0.5 to 1 mm
//     (method_sharpness.hpp): each band found by the nearest method on the study's grid gives
//     the line across which both methods' widths are measured, on that grid and on one of half
//     its spacing, so that the grid's own blur can be told from the method's.
//   - Strain fields are computed inside the sample only: above the rough surface (its profile
//     at rest, shifted with the lower boundary for the increment) or above the base.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "band_measures.hpp"
#include "field_bands.hpp"
#include "interphase/core/io/snapshot_data.hpp"
#include "interphase/core/strain/strain.hpp"
#include "method_sharpness.hpp"
#include "shear_band.hpp"

namespace interphase::analysis {

/// Snapshots are labelled by their shear displacement in mm to two decimals ("0.50"): two
/// displacements closer than this are the same snapshot.
inline constexpr double same_snapshot_mm = 0.005;

/// The paper's stage for the column profiles: Figures 3.8 and 3.12 show column 9 at 2 mm of
/// shear. (Its strain band, Figure 3.10, is at steady state: the last snapshot.)
inline constexpr double paper_column_stage_mm = 2.0;

/// The paper's stage for the first ruptures S1 at both ends (Figure 3.6a, section 3.4.2).
inline constexpr double paper_first_ruptures_mm = 0.5;

/// The stages where the two strain methods' rupture bands are compared (method_sharpness.hpp):
/// the first ruptures, 0.5 to 1 mm, before S2 joins them up.
inline constexpr double sharpness_from_mm = 0.5, sharpness_to_mm = 1.0;

/// One row of the run's particle column table (columns.csv): a particle of a column at a
/// snapshot, lengths in mm.
struct ColumnRow {
  double snapshot_mm = 0.0;  ///< the snapshot's displacement, as labelled
  std::int64_t column = 0;   ///< 1 .. the number of columns, left to right
  double y0_mm = 0.0;        ///< the particle's height at the start of shearing
  double ux_mm = 0.0;        ///< its horizontal displacement since then
};

/// A snapshot taken while shearing.
struct ShearSnapshot {
  double u_mm = 0.0;       ///< the shear displacement, as labelled (the value of `label`); NaN for "final"
  std::string label;       ///< "0.50"; "final" for the end of the run
  io::Snapshot particles;  ///< the particles of the record's `start`, in its order
};

/// A stress peak: the stress ratio and the shear displacement (mm) it is reached at.
struct PeakAt {
  double ratio = 0.0, u_mm = 0.0;
};

/// What a finished interface shear run recorded, as the band study needs it: SI lengths
/// except where a name says mm.
struct InterfaceShearRecord {
  BandFrame frame;                             ///< D50, the surface top, the rough section, the box
  std::vector<std::array<double, 2>> surface;  ///< the rough section's profile at rest (m); empty: a flat base
  std::optional<PeakAt> first_peak;            ///< the first maximum before softening (the paper's peak)
  std::optional<PeakAt> largest_peak;          ///< the largest stress ratio
  std::vector<ColumnRow> columns;              ///< the particle columns at every snapshot
  io::Snapshot start;                          ///< the start of shearing: the reference configuration
  std::vector<ShearSnapshot> snapshots;        ///< by increasing displacement, at least one
  std::optional<ShearSnapshot> final;          ///< the end of the run
};

/// What the caller of the study chooses (`interphase bands --column --spacing --snapshot`).
struct BandStudyOptions {
  int column = 9;                      ///< the particle column of the displacement profile
  double spacing_d50 = 1.0;            ///< strain grid spacing and column bin width, in D50
  std::optional<double> thickness_mm;  ///< the snapshot for the thickness; empty: the rule above
  BandOptions thresholds;              ///< shear_band.hpp's thresholds
  BandMeasureOptions measures;         ///< band_measures.hpp's
  CrossProfileOptions cross_profile;   ///< method_sharpness.hpp's
  double field_width_d50 = 1.0;        ///< the coarse-graining kernel's width for field_bands.hpp
};

/// Which of the record's peaks the study used.
enum class PeakSource { first_peak, largest };

/// The measures at one snapshot.
struct SnapshotBands {
  std::size_t snapshot = 0;  ///< index into the record's snapshots
  double u_mm = 0.0;
  std::string label;
  strain::StrainField nearest, osullivan;  ///< Green strain from the start of shearing, both methods
  ColumnBand column;
  StrainBand strain;
  BandMeasures measures;  ///< band_measures.hpp's, on this snapshot's column and strain field
  Mound mound;
  BandAxis s2;
  RuptureBand left, right;
  /// Between sharpness_from_mm and sharpness_to_mm: the rupture bands found at either end
  /// (left first), each method's width across them.
  std::vector<BandSharpness> sharpness;
  FieldBands fields;  ///< field_bands.hpp's: rotation, dilation and D2min from the start
};

/// One row of the paper's orientation tables (3.2 for S2, 3.3 for the right end): the observed
/// band and its sampling region's theories.
struct OrientationRow {
  std::string band;       ///< "S2", "S1 right end", "S1 left end"
  std::string region_id;  ///< "lower_half", "right_third", "left_third"
  std::string region;     ///< the region in words
  std::string table;      ///< the paper's table, "" for none
  double snapshot_mm = 0.0;
  BandAxis observed;
  RegionTheory theory;
  std::string closest;  ///< the theory closest to the observed angle; "" if either is missing
};

/// Everything the study finds.
struct BandStudy {
  BandFrame frame;  ///< the record's, which every length refers to
  int column = 0;
  double spacing_d50 = 0.0;
  PeakSource peak_from = PeakSource::first_peak;
  double peak_ratio = 0.0, peak_mm = 0.0;
  strain::Grid grid;                     ///< of the total strain fields, over the start of shearing
  std::vector<SnapshotBands> snapshots;  ///< one per record snapshot, in its order
  struct Fields {
    strain::StrainField nearest, osullivan;
  };
  std::optional<Fields> final;    ///< the total strain to the end of the run
  std::size_t at_peak = 0;        ///< the snapshot of the mound and the orientations
  std::size_t for_thickness = 0;  ///< the snapshot of the thickness
  std::size_t column_stage = 0;   ///< the paper's stage for the column measures: 2 mm, else for_thickness
  std::size_t strain_stage = 0;   ///< the paper's stage for the strain measures: steady state, the last snapshot
  double valley_depth_d50 = 0.0;  ///< the asperity tips' height above the lowest valley
  /// The first snapshot whose strain field has a band (its row average near the surface at
  /// least min_contrast times the far field's): where localisation is first seen.
  std::optional<std::size_t> first_localised;
  std::optional<std::size_t> first_ruptures;  ///< the snapshot at 0.5 mm, if the record has one
  /// The methods' mean widths across the rupture bands of every snapshot from
  /// sharpness_from_mm to sharpness_to_mm, on the study's grid and on half its spacing.
  MeanWidths sharpness_study_grid, sharpness_half_grid;
  double increment_from_mm = 0.0, increment_to_mm = 0.0;
  strain::StrainField increment;  ///< small strain between the snapshots bracketing the peak
  double phi_deg = 0.0;           ///< phi_p
  RegionTheory lower_half, right_third, left_third;
  std::vector<OrientationRow> orientations;  ///< S2, the right end, the left end

  [[nodiscard]] const SnapshotBands& peak() const { return snapshots.at(at_peak); }
  [[nodiscard]] const SnapshotBands& thickness() const { return snapshots.at(for_thickness); }
  [[nodiscard]] const SnapshotBands& column_measures() const { return snapshots.at(column_stage); }
  [[nodiscard]] const SnapshotBands& strain_measures() const { return snapshots.at(strain_stage); }
};

/// The index of the snapshot nearest `u_mm` (the first of equals).
[[nodiscard]] inline std::size_t nearest_snapshot(const std::vector<ShearSnapshot>& s, double u_mm) {
  return static_cast<std::size_t>(std::min_element(s.begin(), s.end(),
                                                   [&](const ShearSnapshot& a, const ShearSnapshot& b) {
                                                     return std::abs(a.u_mm - u_mm) < std::abs(b.u_mm - u_mm);
                                                   }) -
                                  s.begin());
}

/// The index of the snapshot labelled `u_mm`; nullopt if there is none.
[[nodiscard]] inline std::optional<std::size_t> snapshot_at(const std::vector<ShearSnapshot>& s, double u_mm) {
  if (s.empty()) return std::nullopt;
  const std::size_t k = nearest_snapshot(s, u_mm);
  if (std::abs(s[k].u_mm - u_mm) >= same_snapshot_mm) return std::nullopt;
  return k;
}

namespace detail {

/// The sample's region at rest: above the rough surface or above the base, shifted by `shift`
/// along x, as a polygon for the strain module's mask.
[[nodiscard]] inline strain::Polygon sample_region(const BandFrame& f,
                                                   const std::vector<std::array<double, 2>>& surface, double shift) {
  const double far = 1e3 * (f.box_height + f.rough_length()), high = 10.0 * f.box_height;
  strain::Polygon p;
  p.vertices.push_back({-far, f.box_bottom});
  for (const auto& q : surface) p.vertices.push_back({q[0] + shift, q[1]});
  p.vertices.push_back({far, f.box_bottom});
  p.vertices.push_back({far, high});
  p.vertices.push_back({-far, high});
  return p;
}

/// The column's particles at displacement u (mm), in the record's length unit.
[[nodiscard]] inline std::vector<ColumnParticle> column_at(const std::vector<ColumnRow>& rows, int column,
                                                           double u_mm) {
  constexpr double mm = 1e-3;
  std::vector<ColumnParticle> c;
  for (const auto& row : rows)
    if (std::abs(row.snapshot_mm - u_mm) < same_snapshot_mm && row.column == column)
      c.push_back({row.y0_mm * mm, row.ux_mm * mm});
  return c;
}

/// The theory whose angle is closest to the observed one ("" if either is missing).
[[nodiscard]] inline std::string closest_theory(const BandAxis& observed, const RegionTheory& t) {
  if (!observed.found || !t.theory) return "";
  const auto& o = *t.theory;
  const std::array<std::pair<const char*, double>, 4> all{
      {{"Mohr-Coulomb", o.theta_C}, {"Roscoe", o.theta_R}, {"Vardoulakis", o.theta_V}, {"Arthur", o.theta_A}}};
  const auto best = std::min_element(all.begin(), all.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.second - observed.theta_deg) < std::abs(b.second - observed.theta_deg);
  });
  return best->first;
}

/// Each method's width across the rupture bands of snapshot `b` (found by the nearest method
/// on the study's grid), on the study's grid and on one of half its spacing.
[[nodiscard]] inline std::vector<BandSharpness> sharpness_of(const SnapshotBands& b, const strain::Particles& p0,
                                                             const io::Snapshot& at, const strain::Polygon& inside,
                                                             const BandFrame& frame, const BandStudyOptions& options) {
  std::vector<BandSharpness> out;
  for (const auto& [name, rupture] : {std::pair{"S1 left end", &b.left}, std::pair{"S1 right end", &b.right}})
    if (rupture->band.found) out.push_back({name, line_of(rupture->band, frame.d50), {}, {}});
  if (out.empty()) return out;
  const strain::Particles q = strain::particles_of(at);
  const double h = 0.5 * options.spacing_d50 * frame.d50;
  const strain::Grid half = strain::grid_over(strain::extent_of(p0), h, h);
  const strain::StrainField near =
      strain::compute_strain<strain::GreenStrain>(p0, q, half, strain::NearestRatio{}, inside);
  const strain::StrainField mls =
      strain::compute_strain<strain::GreenStrain>(p0, q, half, strain::OSullivan2003{}, inside);
  const auto widths = [&](double spacing_d50, const strain::StrainField& fn, const strain::StrainField& fo,
                          const BandLine& line) {
    return MethodWidths{spacing_d50, cross_profile(fn, line, frame.d50, options.cross_profile),
                        cross_profile(fo, line, frame.d50, options.cross_profile)};
  };
  for (auto& band : out) {
    band.study_grid = widths(options.spacing_d50, b.nearest, b.osullivan, band.line);
    band.half_grid = widths(0.5 * options.spacing_d50, near, mls, band.line);
  }
  return out;
}

}  // namespace detail

/// The study of a record (the choices at the top of this header). Throws std::invalid_argument
/// for a record without snapshots or peak, a snapshot whose particles are not the start's, a
/// spacing that is not positive, or a thickness snapshot the record does not have.
[[nodiscard]] inline BandStudy band_study(const InterfaceShearRecord& record, const BandStudyOptions& options = {}) {
  constexpr double mm = 1e-3;
  const BandFrame& frame = record.frame;
  const auto& snaps = record.snapshots;
  if (snaps.empty()) throw std::invalid_argument("band_study: the record has no snapshots");
  if (!record.first_peak && !record.largest_peak) throw std::invalid_argument("band_study: the record has no peak");
  if (!(options.spacing_d50 > 0.0) || !(frame.d50 > 0.0))
    throw std::invalid_argument("band_study: the spacing and D50 must be positive");
  const auto check = [&](const io::Snapshot& s) {
    if (s.id != record.start.id) throw std::invalid_argument("band_study: a snapshot's particles are not the start's");
  };
  for (const auto& s : snaps) check(s.particles);
  if (record.final) check(record.final->particles);

  BandStudy out;
  out.frame = frame;
  out.column = options.column;
  out.spacing_d50 = options.spacing_d50;
  out.peak_from = record.first_peak ? PeakSource::first_peak : PeakSource::largest;
  const PeakAt& peak = record.first_peak ? *record.first_peak : *record.largest_peak;
  out.peak_ratio = peak.ratio;
  out.peak_mm = peak.u_mm;

  // Which snapshots serve which measure.
  out.at_peak = nearest_snapshot(snaps, out.peak_mm);
  out.for_thickness = snaps.size() - 1;
  if (options.thickness_mm) {
    const auto k = snapshot_at(snaps, *options.thickness_mm);
    if (!k) throw std::invalid_argument("band_study: no snapshot at the displacement asked for the thickness");
    out.for_thickness = *k;
  } else {
    for (std::size_t k = 0; k < snaps.size(); ++k)
      if (snaps[k].u_mm >= 2.0 * out.peak_mm - same_snapshot_mm) {
        out.for_thickness = k;
        break;
      }
  }
  out.column_stage = snapshot_at(snaps, paper_column_stage_mm).value_or(out.for_thickness);
  out.strain_stage = snaps.size() - 1;
  if (!record.surface.empty()) {
    double valley = record.surface.front()[1];
    for (const auto& q : record.surface)
      if (q[0] >= frame.rough_x0 && q[0] <= frame.rough_x1) valley = std::min(valley, q[1]);
    out.valley_depth_d50 = std::max(0.0, (frame.surface_top - valley) / frame.d50);
  }
  std::size_t hi = snaps.size() - 1;
  for (std::size_t k = 0; k < snaps.size(); ++k)
    if (snaps[k].u_mm >= out.peak_mm - same_snapshot_mm) {
      hi = k;
      break;
    }
  out.increment_from_mm = hi == 0 ? 0.0 : snaps[hi - 1].u_mm;
  out.increment_to_mm = snaps[hi].u_mm;

  // Total strain fields and the measures at every snapshot.
  const double h = options.spacing_d50 * frame.d50;
  const strain::Particles p0 = strain::particles_of(record.start);
  out.grid = strain::grid_over(strain::extent_of(p0), h, h);
  const strain::Polygon inside = detail::sample_region(frame, record.surface, 0.0);
  const auto total = [&](const io::Snapshot& s) {
    const strain::Particles q = strain::particles_of(s);
    return BandStudy::Fields{
        strain::compute_strain<strain::GreenStrain>(p0, q, out.grid, strain::NearestRatio{}, inside),
        strain::compute_strain<strain::GreenStrain>(p0, q, out.grid, strain::OSullivan2003{}, inside)};
  };
  const BandOptions& o = options.thresholds;
  for (std::size_t k = 0; k < snaps.size(); ++k) {
    const ShearSnapshot& s = snaps[k];
    SnapshotBands b;
    b.snapshot = k;
    b.u_mm = s.u_mm;
    b.label = s.label;
    BandStudy::Fields f = total(s.particles);
    b.nearest = std::move(f.nearest);
    b.osullivan = std::move(f.osullivan);
    b.column = column_band(detail::column_at(record.columns, options.column, s.u_mm), -s.u_mm * mm, frame,
                           options.spacing_d50, o);
    if (b.column.bins.empty())
      b.column.edges.reason =
          "columns.csv has no rows for column " + std::to_string(options.column) + " at " + s.label + " mm";
    b.strain = strain_band(b.nearest, frame, o);
    b.measures = band_measures(b.column.bins, b.nearest, frame, out.valley_depth_d50, options.measures, o);
    b.fields = field_bands(record.start, s.particles, frame, o, {options.field_width_d50, options.spacing_d50});
    b.mound = mound_of(b.nearest, b.strain, frame, o);
    b.s2 = s2_orientation(b.nearest, b.strain, frame, o);
    b.left = rupture_orientation(b.nearest, b.strain, frame, SurfaceEnd::left, o);
    b.right = rupture_orientation(b.nearest, b.strain, frame, SurfaceEnd::right, o);
    if (s.u_mm >= sharpness_from_mm - same_snapshot_mm && s.u_mm <= sharpness_to_mm + same_snapshot_mm)
      b.sharpness = detail::sharpness_of(b, p0, s.particles, inside, frame, options);
    out.snapshots.push_back(std::move(b));
  }
  if (record.final) out.final = total(record.final->particles);
  for (std::size_t k = 0; k < out.snapshots.size() && !out.first_localised; ++k)
    if (out.snapshots[k].strain.found()) out.first_localised = k;
  out.first_ruptures = snapshot_at(snaps, paper_first_ruptures_mm);
  std::vector<MethodWidths> study_grid, half_grid;
  for (const auto& b : out.snapshots)
    for (const auto& band : b.sharpness) study_grid.push_back(band.study_grid), half_grid.push_back(band.half_grid);
  out.sharpness_study_grid = mean_widths(study_grid);
  out.sharpness_half_grid = mean_widths(half_grid);

  // Theory inputs: the small-strain increment between the snapshots bracketing the peak, over
  // the configuration at the first of them, where the surface has moved left by
  // increment_from_mm.
  const io::Snapshot& from = hi == 0 ? record.start : snaps[hi - 1].particles;
  const strain::Particles p = strain::particles_of(from), q = strain::particles_of(snaps[hi].particles);
  const double shift = -out.increment_from_mm * mm;
  const strain::Grid inc_grid = strain::grid_over(strain::extent_of(p), h, h);
  out.increment = strain::compute_strain<strain::SmallStrain>(p, q, inc_grid, strain::NearestRatio{},
                                                              detail::sample_region(frame, record.surface, shift));
  out.phi_deg = friction_angle_deg(out.peak_ratio);
  const SamplingRegions regions = sampling_regions(frame, shift);
  out.lower_half = region_theory(out.phi_deg, out.increment, regions.lower_half);
  out.right_third = region_theory(out.phi_deg, out.increment, regions.right_third);
  out.left_third = region_theory(out.phi_deg, out.increment, regions.left_third);

  const SnapshotBands& at = out.peak();
  const auto row = [&](std::string band, std::string id, std::string region, std::string table,
                       const BandAxis& observed, const RegionTheory& theory) {
    return OrientationRow{std::move(band),
                          std::move(id),
                          std::move(region),
                          std::move(table),
                          at.u_mm,
                          observed,
                          theory,
                          detail::closest_theory(observed, theory)};
  };
  out.orientations = {
      row("S2", "lower_half", "lower half of the box over the rough section", "3.2", at.s2, out.lower_half),
      row("S1 right end", "right_third", "right third of the rough section, half the box height", "3.3", at.right.band,
          out.right_third),
      row("S1 left end", "left_third", "left third of the rough section, half the box height", "", at.left.band,
          out.left_third)};
  return out;
}

}  // namespace interphase::analysis

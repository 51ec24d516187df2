// See band_outputs.hpp.
#include "band_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/csv_table.hpp"
#include "interphase/core/io/grid_writer.hpp"
#include "interphase/core/io/text_file.hpp"
#include "interphase/core/version.hpp"
#include "run_layout.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;
namespace an = analysis;
using json = nlohmann::ordered_json;

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

json number_or_null(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json edges_json(const an::BandEdges& e) {
  json j;
  j["found"] = e.found;
  if (!e.found) j["reason"] = e.reason;
  j["thickness_d50"] = number_or_null(e.thickness_d50);
  j["lower_d50"] = number_or_null(e.lower_z);
  j["upper_d50"] = number_or_null(e.upper_z);
  j["peak_z_d50"] = number_or_null(e.peak_z);
  j["band_value"] = number_or_null(e.peak);
  j["far_field"] = number_or_null(e.background);
  j["level"] = number_or_null(e.level);
  j["reaches_top"] = e.reaches_top;
  j["beyond_half"] = e.beyond_half;
  return j;
}

json column_json(const an::ColumnBand& c) {
  json j = edges_json(c.edges);
  j["drop"] = number_or_null(c.drop);
  json bins = json::array(), grad = json::array();
  for (const auto& b : c.bins) bins.push_back({b.z, b.v, b.count});
  for (const auto& g : c.gradient) grad.push_back({g.z, g.value});
  j["bins_z_v_count"] = bins;
  j["gradient_z_g"] = grad;
  return j;
}

json strain_json(const an::StrainBand& s) {
  json j = edges_json(s.edges);
  json rows = json::array();
  for (const auto& r : s.rows) rows.push_back({r.z, r.gamma, r.points});
  j["rows_z_gamma_points"] = rows;
  return j;
}

/// The fields' bands (field_bands.hpp): each one's edges and, with `rows`, its profile.
json field_bands_json(const an::FieldBands& f, bool rows) {
  json j;
  j["width_d50"] = f.width_d50;
  for (const auto& [name, band] :
       {std::pair{"rotation", &f.rotation}, std::pair{"dilation", &f.dilation}, std::pair{"d2min", &f.d2min}}) {
    json b = edges_json(band->edges);
    if (rows) {
      json each = json::array();
      for (const auto& r : band->rows) each.push_back({r.z, r.value});
      b["rows_z_value"] = std::move(each);
    }
    j[name] = std::move(b);
  }
  return j;
}

json height_json(const an::BandHeight& h) {
  json j;
  j["found"] = h.found;
  if (!h.found) j["reason"] = h.reason;
  j["thickness_d50"] = number_or_null(h.z_d50);
  return j;
}

/// The column's measures side by side (band_measures.hpp), heights from the tips.
json column_measures_json(const an::ColumnBand& c, const an::BandMeasures& m) {
  json j;
  j["half_maximum"] = height_json({c.found(), c.thickness_d50(), c.edges.reason});
  j["surface_excess"] = number_or_null(m.surface_excess);
  j["decay_10"] = height_json(m.decay_10);
  j["decay_05"] = height_json(m.decay_05);
  j["tanh"] = height_json(m.tanh.thickness);
  j["tanh"]["w_d50"] = number_or_null(m.tanh.w_d50);
  j["tanh"]["amplitude"] = number_or_null(m.tanh.amplitude);
  j["tanh"]["far_slope_per_d50"] = number_or_null(m.tanh.far_slope);
  j["tanh"]["rms"] = number_or_null(m.tanh.rms);
  j["knee"] = height_json(m.knee.knee);
  j["knee"]["band_slope_per_d50"] = number_or_null(m.knee.band_slope);
  j["knee"]["upper_slope_per_d50"] = number_or_null(m.knee.upper_slope);
  j["knee"]["rms"] = number_or_null(m.knee.rms);
  return j;
}

/// The strain field's measures side by side, heights from the tips.
json strain_measures_json(const an::StrainBand& s, const an::BandMeasures& m) {
  json j;
  j["half_maximum"] = height_json({s.found(), s.thickness_d50(), s.edges.reason});
  const an::StripBands& st = m.strips;
  j["strips"] = {{"count", st.strips},
                 {"found", st.found},
                 {"max_d50", number_or_null(st.max_d50)},
                 {"p90_d50", number_or_null(st.p90_d50)},
                 {"median_d50", number_or_null(st.median_d50)}};
  json each = json::array();
  for (std::size_t k = 0; k < st.x_d50.size(); ++k) each.push_back({st.x_d50[k], number_or_null(st.thickness_d50[k])});
  j["strips"]["x_d50_thickness_d50"] = each;
  return j;
}

json mound_json(const an::Mound& m, const an::BandFrame& f) {
  json j;
  j["found"] = m.found;
  if (!m.found) j["reason"] = m.reason;
  j["height_d50"] = number_or_null(m.height_d50);
  j["x_d50"] = number_or_null((m.x - f.rough_x0) / f.d50);
  j["x_m"] = number_or_null(m.x);
  j["level"] = number_or_null(m.level);
  j["points"] = m.points;
  j["reaches_top"] = m.reaches_top;
  return j;
}

json axis_json(const an::BandAxis& a) {
  json j;
  j["found"] = a.found;
  if (!a.found) j["reason"] = a.reason;
  j["theta_deg"] = number_or_null(a.theta_deg);
  j["from_plus_x_deg"] = number_or_null(a.from_plus_x_deg);
  j["elongation"] = number_or_null(a.elongation);
  j["length_d50"] = number_or_null(a.length_d50);
  j["width_d50"] = number_or_null(a.width_d50);
  j["centroid_m"] = {number_or_null(a.cx), number_or_null(a.cy)};
  j["level"] = number_or_null(a.level);
  j["points"] = a.points;
  return j;
}

json cross_json(const an::CrossProfile& p) {
  json j;
  j["found"] = p.found;
  if (!p.found) j["reason"] = p.reason;
  j["width_d50"] = number_or_null(p.width_d50());
  j["peak"] = number_or_null(p.peak);
  j["far_field"] = number_or_null(p.background);
  return j;
}

json widths_json(const an::MethodWidths& w) {
  return {{"spacing_d50", w.spacing_d50}, {"nearest", cross_json(w.nearest)}, {"osullivan", cross_json(w.osullivan)}};
}

json sharpness_json(const an::BandSharpness& b) {
  return {{"band", b.band},
          {"line",
           {{"centre_m", {b.line.cx, b.line.cy}},
            {"from_plus_x_deg", b.line.from_plus_x_deg},
            {"length_m", b.line.length}}},
          {"study_grid", widths_json(b.study_grid)},
          {"half_grid", widths_json(b.half_grid)}};
}

json mean_widths_json(const an::MeanWidths& m, double spacing_d50) {
  return {{"spacing_d50", spacing_d50},
          {"bands", m.bands},
          {"nearest_d50", number_or_null(m.nearest_d50)},
          {"osullivan_d50", number_or_null(m.osullivan_d50)}};
}

json bounds_json(const strain::Bounds& b) { return {{"x0_m", b.x0}, {"y0_m", b.y0}, {"x1_m", b.x1}, {"y1_m", b.y1}}; }

json theory_json(const an::RegionTheory& t) {
  json j;
  j["region"] = bounds_json(t.region);
  j["points"] = t.dilation.points;
  j["phi_p_deg"] = number_or_null(t.phi_deg);
  j["psi_p_deg"] = number_or_null(t.dilation.psi_deg);
  j["beta_deg"] = number_or_null(t.dilation.beta_deg);
  if (t.theory) {
    j["theta_C"] = t.theory->theta_C;
    j["theta_R"] = t.theory->theta_R;
    j["theta_V"] = t.theory->theta_V;
    j["theta_A"] = t.theory->theta_A;
  } else {
    j["theta_C"] = j["theta_R"] = j["theta_V"] = j["theta_A"] = nullptr;
    j["reason"] = t.reason;
  }
  return j;
}

std::string fixed(double v, int digits = 1) {
  if (!std::isfinite(v)) return "n/a";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string csv_number(double v) {
  if (!std::isfinite(v)) return "nan";
  std::string s;
  io::append_number(s, v);
  return s;
}

double theta_of(const an::RegionTheory& t, double an::BandOrientations::*m) { return t.theory ? (*t.theory).*m : nan; }

std::string orientations_csv(const std::vector<an::OrientationRow>& rows) {
  std::string s =
      "table,band,region,snapshot_mm,theta_b_deg,phi_p_deg,psi_p_deg,beta_deg,theta_C_deg,theta_R_deg,theta_V_deg,"
      "theta_A_deg,closest\n";
  for (const auto& r : rows) {
    s += r.table + "," + r.band + "," + r.region_id + "," + csv_number(r.snapshot_mm) + "," +
         csv_number(r.observed.found ? r.observed.theta_deg : nan);
    for (const double v :
         {r.theory.phi_deg, r.theory.dilation.psi_deg, r.theory.dilation.beta_deg,
          theta_of(r.theory, &an::BandOrientations::theta_C), theta_of(r.theory, &an::BandOrientations::theta_R),
          theta_of(r.theory, &an::BandOrientations::theta_V), theta_of(r.theory, &an::BandOrientations::theta_A)})
      s += ',', s += csv_number(v);
    s += ',', s += r.closest, s += '\n';
  }
  return s;
}

std::string orientations_md(const fs::path& dir, const an::BandStudy& study) {
  const std::vector<an::OrientationRow>& rows = study.orientations;
  std::ostringstream s;
  s << "# Shear band orientations of " << dir.string() << "\n\n"
    << "Observed orientations theta_b from the principal axes of the strain field at "
    << fixed(rows.front().snapshot_mm, 2) << " mm (the snapshot nearest the peak, " << fixed(study.peak_mm, 2)
    << " mm); theories (Eqs. 3-5 to 3-10) from phi_p = atan(" << fixed(study.peak_ratio, 3)
    << ") and the strain increment from " << fixed(study.increment_from_mm, 2) << " to "
    << fixed(study.increment_to_mm, 2)
    << " mm averaged over each sampling region. Degrees from the horizontal, positive rising towards -x (the direction "
       "the lower "
       "boundary moves), as in `interphase orient`; cf. the paper's Tables 3.2 (S2) and 3.3 (right end).\n\n"
    << "| Band | Region | theta_b | phi_p | psi_p | beta | theta_C | theta_R | theta_V | theta_A | closest |\n"
    << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& r : rows) {
    const auto& t = r.theory;
    s << "| " << r.band << " | " << r.region << " | " << fixed(r.observed.found ? r.observed.theta_deg : nan) << " | "
      << fixed(t.phi_deg) << " | " << fixed(t.dilation.psi_deg) << " | " << fixed(t.dilation.beta_deg) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_C)) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_R)) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_V)) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_A)) << " | " << r.closest << " |\n";
  }
  bool notes = false;
  for (const auto& r : rows) {
    const std::string why = !r.observed.found ? "no observed band: " + r.observed.reason
                                              : (r.theory.theory ? "" : "no theory: " + r.theory.reason);
    if (why.empty()) continue;
    if (!notes) s << "\n";
    notes = true;
    s << "- " << r.band << ": " << why << "\n";
  }
  return s.str();
}

}  // namespace

std::vector<an::ColumnRow> column_rows(std::string_view text, const fs::path& file) {
  const io::CsvColumns t = io::read_csv_columns(text, file.string(), {"snapshot_mm", "column", "y0_mm", "ux_mm"});
  std::vector<an::ColumnRow> rows;
  rows.reserve(t.rows.size());
  for (const auto& row : t.rows) rows.push_back({row[0], std::llround(row[1]), row[2], row[3]});
  return rows;
}

void check_snapshots(const fs::path& snapshots_dir, const std::vector<double>& listed_mm,
                     const std::vector<double>& taken_mm) {
  for (const double u : listed_mm)
    if (std::none_of(taken_mm.begin(), taken_mm.end(),
                     [&](double t) { return std::abs(t - u) < an::same_snapshot_mm; }))
      throw io::input_error((snapshots_dir / snapshot_file_name(u)).string(), 0, "",
                            "cannot read the snapshot: no such file (summary.json lists " + mm_label(u) + " mm)");
  if (taken_mm.empty())
    throw io::input_error(snapshots_dir.string(), 0, "", "no shear snapshots (shear-U.UUmm.csv) in the directory");
}

void check_column(const fs::path& columns_file, const std::vector<an::ColumnRow>& rows, int column) {
  bool any = false;
  int highest = 0;
  for (const auto& row : rows) {
    highest = std::max(highest, static_cast<int>(row.column));
    any = any || row.column == column;
  }
  if (!any)
    throw io::input_error(
        columns_file.string(), 0, "",
        "no rows for particle column " + std::to_string(column) +
            (highest > 0 ? " (columns 1 to " + std::to_string(highest) + ")" : " (the file has no rows)"));
}

void write_band_study(const fs::path& dir, const an::BandStudy& study, json& summary, std::ostream& out) {
  const an::BandFrame& frame = study.frame;
  const an::SnapshotBands& peak = study.peak();
  const an::SnapshotBands& thick = study.thickness();
  const auto strain_name = [](const std::string& method, const std::string& label) {
    return "strain/" + method + "-" + label + (label == "final" ? ".csv" : "mm.csv");
  };
  const std::string increment_name =
      "strain/increment-" + mm_label(study.increment_from_mm) + "-" + mm_label(study.increment_to_mm) + "mm.csv";
  json j;
  j["interphase_version"] = version_string;
  j["run"] = dir.string();
  j["units"] =
      "lengths in D50, heights above the top of the rough surface; angles in degrees from the horizontal, positive "
      "rising towards -x "
      "(the direction the lower boundary moves), as in interphase orient";
  j["definitions"] = {
      {"profile_thickness", "column " + std::to_string(study.column) +
                                ": v = ux / boundary displacement in bins of the spacing from the surface top; g = "
                                "-dv/dz filtered [1 2 1]/4; "
                                "upper edge where g falls (for 3 samples) below far + 0.5 (band - far), far = median "
                                "over the upper half, band = "
                                "median over the band"},
      {"strain_thickness",
       "gamma_max (Green, nearest method) averaged along grid rows over the rough section, inside points only; the "
       "same rule"},
      {"mound",
       "highest point of the zone of 3x3-smoothed gamma_max >= far + 0.25 (band - far) connected to the surface"},
      {"orientation",
       "principal axis of gamma-weighted second moments; S2: band-level zone touching the surface; rupture bands: "
       "largest "
       "zone above S2 in the end third at the window's half maximum"},
      {"theory",
       "phi_p = atan(peak stress ratio); psi_p, beta (from -x) of the mean small-strain increment over each region"},
      {"band_measures",
       "heights from the asperity tips (add valley_depth_d50 for the valleys). Column, at 2 mm of shear (Figures 3.8, "
       "3.12): half_maximum as profile_thickness; decay_10 / decay_05 where v minus the far field's line (least "
       "squares "
       "over the upper half) falls to 10 % / 5 % of its value at the surface; tanh: atanh(0.9) w of the fit v = a + b "
       "z "
       "+ A (1 - tanh(z / w)); knee: of a continuous two-line fit. Strain, at the last snapshot (Figure 3.10): "
       "half_maximum as strain_thickness; strips: the same rule in strips of 5 D50 along x, their max, 90th "
       "percentile and median. Fields, at the last snapshot: the same rule on the row means over the rough section "
       "of |rotation since the start| (rotation), the solid fraction's fall since the start (dilation) and D2min in "
       "D50^2 (field_bands.hpp; a Gaussian of width_d50)"},
      {"method_sharpness",
       "each rupture band found (nearest method, study grid) at 0.5 to 1 mm gives a line; across it, gamma_max of "
       "each method (Green, on the study grid and on half its spacing) averaged along the band; width: the full "
       "width at half the peak's excess over the far field (|t| >= 3 D50); means over the bands both methods gave "
       "a width for (method_sharpness.hpp)"}};
  j["d50_m"] = frame.d50;
  j["surface_top_m"] = frame.surface_top;
  j["rough_section_m"] = {frame.rough_x0, frame.rough_x1};
  j["box_height_m"] = frame.box_height;
  j["column"] = study.column;
  j["spacing_d50"] = study.spacing_d50;
  j["peak_stress_ratio"] = study.peak_ratio;
  j["shear_displacement_at_peak_mm"] = study.peak_mm;
  j["peak_from"] = study.peak_from == an::PeakSource::first_peak ? "first_peak_stress_ratio" : "peak_stress_ratio";
  j["shear_band_thickness_d50"] = {{"snapshot_mm", thick.u_mm},
                                   {"profile", number_or_null(thick.column.thickness_d50())},
                                   {"strain", number_or_null(thick.strain.thickness_d50())}};
  const an::SnapshotBands &column_stage = study.column_measures(), &strain_stage = study.strain_measures();
  j["band_measures"] = {{"valley_depth_d50", study.valley_depth_d50},
                        {"column_snapshot_mm", column_stage.u_mm},
                        {"strain_snapshot_mm", strain_stage.u_mm},
                        {"column", column_measures_json(column_stage.column, column_stage.measures)},
                        {"strain", strain_measures_json(strain_stage.strain, strain_stage.measures)},
                        {"fields", field_bands_json(strain_stage.fields, false)}};
  j["localisation"] = {
      {"first_snapshot_mm", study.first_localised ? json(study.snapshots[*study.first_localised].u_mm) : json(nullptr)},
      {"definition",
       "the first snapshot whose strain band (strain_thickness) is found: its band value is at least min_contrast "
       "times the far field (shear_band.hpp)"}};
  if (study.first_ruptures) {
    const an::SnapshotBands& early = study.snapshots[*study.first_ruptures];
    j["first_ruptures"] = {
        {"snapshot_mm", early.u_mm}, {"right", axis_json(early.right.band)}, {"left", axis_json(early.left.band)}};
  } else {
    j["first_ruptures"] = {{"snapshot_mm", nullptr}, {"reason", "no snapshot at 0.5 mm"}};
  }
  j["method_sharpness"] = {{"window_mm", {an::sharpness_from_mm, an::sharpness_to_mm}},
                           {"study_grid", mean_widths_json(study.sharpness_study_grid, study.spacing_d50)},
                           {"half_grid", mean_widths_json(study.sharpness_half_grid, 0.5 * study.spacing_d50)}};
  j["mound"] = mound_json(peak.mound, frame);
  j["mound"]["snapshot_mm"] = peak.u_mm;
  j["orientations"] = {{"snapshot_mm", peak.u_mm},
                       {"S2", axis_json(peak.s2)},
                       {"rupture_right", axis_json(peak.right.band)},
                       {"rupture_left", axis_json(peak.left.band)},
                       {"window_right", axis_json(peak.right.window)},
                       {"window_left", axis_json(peak.left.window)}};
  j["theory"] = {{"phi_p_deg", number_or_null(study.phi_deg)},
                 {"increment_mm", {study.increment_from_mm, study.increment_to_mm}},
                 {"increment_grid", increment_name},
                 {"lower_half", theory_json(study.lower_half)},
                 {"right_third", theory_json(study.right_third)},
                 {"left_third", theory_json(study.left_third)}};
  json per = json::array();
  for (const auto& b : study.snapshots) {
    json s;
    s["snapshot_mm"] = b.u_mm;
    s["label"] = b.label;
    s["strain_grids"] = {{"nearest", strain_name("nearest", b.label)},
                         {"osullivan", strain_name("osullivan", b.label)}};
    s["profile"] = column_json(b.column);
    s["strain"] = strain_json(b.strain);
    s["measures"] = {{"column", column_measures_json(b.column, b.measures)},
                     {"strain", strain_measures_json(b.strain, b.measures)}};
    s["field_bands"] = field_bands_json(b.fields, true);
    s["mound"] = mound_json(b.mound, frame);
    s["S2"] = axis_json(b.s2);
    s["rupture_right"] = axis_json(b.right.band);
    s["rupture_left"] = axis_json(b.left.band);
    if (!b.sharpness.empty()) {
      json each = json::array();
      for (const auto& band : b.sharpness) each.push_back(sharpness_json(band));
      s["sharpness"] = std::move(each);
    }
    per.push_back(std::move(s));
  }
  j["snapshots"] = std::move(per);

  fs::create_directories(dir / "strain");
  const auto write_grids = [&](const std::string& label, const strain::StrainField& nearest,
                               const strain::StrainField& osullivan) {
    for (const auto& [method, field] : {std::pair{"nearest", &nearest}, std::pair{"osullivan", &osullivan}}) {
      const fs::path csv = dir / strain_name(method, label);
      io::write_grid_csv(csv, *field);
      io::write_grid_vti(io::vti_beside(csv), *field);
    }
  };
  for (const auto& b : study.snapshots) write_grids(b.label, b.nearest, b.osullivan);
  if (study.final) write_grids("final", study.final->nearest, study.final->osullivan);
  io::write_grid_csv(dir / increment_name, study.increment);
  io::write_grid_vti(io::vti_beside(dir / increment_name), study.increment);
  io::write_file_atomically(dir / "bands.json", j.dump(2) + "\n");
  io::write_file_atomically(dir / "orientations.csv", orientations_csv(study.orientations));
  io::write_file_atomically(dir / "orientations.md", orientations_md(dir, study));
  summary["shear_band_thickness_d50"] = number_or_null(thick.column.thickness_d50());
  io::write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");

  out << "bands: " << dir.string() << ", column " << study.column << ", grid " << study.grid.nx << " x "
      << study.grid.ny << " (" << fixed(study.spacing_d50, 2) << " D50)\n"
      << "thickness at " << thick.label << " mm: " << fixed(thick.column.thickness_d50()) << " D50 from the column"
      << (thick.column.found() ? "" : " (" + thick.column.edges.reason + ")") << ", "
      << fixed(thick.strain.thickness_d50()) << " D50 from the strain field"
      << (thick.strain.found() ? "" : " (" + thick.strain.edges.reason + ")") << "\n"
      << "mound at " << peak.label << " mm: " << fixed(peak.mound.height_d50) << " D50\n"
      << "orientations at " << peak.label << " mm: S2 " << fixed(peak.s2.theta_deg) << ", right end "
      << fixed(peak.right.band.theta_deg) << ", left end " << fixed(peak.left.band.theta_deg) << " degrees\n"
      << "wrote " << (dir / "bands.json").string() << ", orientations.csv, orientations.md, strain/ and summary.json\n";
}

}  // namespace interphase::cli

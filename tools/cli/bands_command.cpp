// The `interphase bands` command; see bands_command.hpp. Reading, then computing, then
// writing: a bad input is refused before any file changes.
#include "bands_command.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <map>
#include <optional>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "figures.hpp"
#include "interphase/core/analysis/band_orientation.hpp"
#include "interphase/core/analysis/shear_band.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/grid_writer.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/core/strain/strain.hpp"
#include "interphase/core/version.hpp"
#include "option_number.hpp"
#include "run_layout.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;
namespace an = analysis;
using json = nlohmann::ordered_json;

constexpr double mm = 1e-3;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
/// Snapshot labels are "%.2f" of mm: two displacements this close are the same snapshot.
constexpr double same_mm = 0.005;

// ---- Reading ---------------------------------------------------------------------------------

[[noreturn]] void fail(const fs::path& file, std::size_t line, std::string_view column, const std::string& reason) {
  std::string msg = file.string();
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!column.empty()) msg += "column " + std::string(column) + ": ";
  throw InputError(msg + reason);
}

std::string read_file(const fs::path& path, const std::string& what) {
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (!fs::exists(status)) fail(path, 0, "", "cannot read the " + what + ": no such file");
  if (fs::is_directory(status)) fail(path, 0, "", "cannot read the " + what + ": is a directory");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) fail(path, 0, "", "cannot read the " + what);
  return text.str();
}

/// A CSV file with a header row, read by column name: the named columns of every row as
/// numbers (other columns are ignored, so that files may grow).
struct Table {
  fs::path file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;  ///< the named columns, in the order asked
  std::vector<std::size_t> line;
};

Table read_table(const fs::path& path, const std::string& what, const std::vector<std::string>& columns) {
  const std::string text = read_file(path, what);
  Table t{path, columns, {}, {}};
  io::detail::Lines lines(text);
  std::string_view row;
  if (!lines.next_nonblank(row))
    fail(path, 1, "", "empty file: expected a header row naming " + columns.front() + ", ...");
  std::vector<std::string_view> fields;
  io::detail::split(row, ',', fields);
  const std::size_t header_line = lines.number(), width = fields.size();
  std::vector<std::size_t> at;
  for (const auto& name : columns) {
    const auto it = std::find(fields.begin(), fields.end(), name);
    if (it == fields.end()) fail(path, header_line, name, "missing from the header");
    at.push_back(static_cast<std::size_t>(it - fields.begin()));
  }
  while (lines.next(row)) {
    if (io::detail::trim(row).empty()) continue;
    io::detail::split(row, ',', fields);
    if (fields.size() != width)
      fail(path, lines.number(), "",
           "expected " + std::to_string(width) + " fields as in the header, got " + std::to_string(fields.size()));
    std::vector<double> values;
    for (std::size_t c = 0; c < at.size(); ++c) {
      double v = 0.0;
      if (!io::detail::parse(fields[at[c]], v))
        fail(path, lines.number(), columns[c], "not a number: \"" + std::string(fields[at[c]]) + "\"");
      if (!std::isfinite(v))
        fail(path, lines.number(), columns[c], "must be finite, got " + std::string(fields[at[c]]));
      values.push_back(v);
    }
    t.rows.push_back(std::move(values));
    t.line.push_back(lines.number());
  }
  return t;
}

json read_json(const fs::path& path) {
  const std::string text = read_file(path, "run summary");
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    fail(path, 0, "", std::string("not valid JSON: ") + e.what());
  }
}

const json* find_key(const json& j, const std::string& dotted) {
  const json* at = &j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key = dotted.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
    if (dot == std::string::npos) return at;
    start = dot + 1;
  }
}

std::optional<double> optional_number(const json& j, const fs::path& file, const std::string& key) {
  const json* v = find_key(j, key);
  if (!v) return std::nullopt;
  if (!v->is_number()) fail(file, 0, "", "key " + key + ": must be a number, got " + v->dump());
  const double x = v->get<double>();
  if (!std::isfinite(x)) fail(file, 0, "", "key " + key + ": must be finite");
  return x;
}

double number(const json& j, const fs::path& file, const std::string& key) {
  const auto v = optional_number(j, file, key);
  if (!v) fail(file, 0, "", "key " + key + ": missing");
  return *v;
}

struct SnapshotAt {
  double u_mm;        ///< shear displacement
  std::string label;  ///< "0.50", or "final"
  io::SnapshotFile file;
};

/// The run directory, read and checked.
struct Run {
  fs::path dir;
  json summary;
  an::BandFrame frame;
  double peak_ratio = 0.0, peak_mm = 0.0;
  std::string peak_key;                        ///< the summary key the peak came from
  std::vector<std::array<double, 2>> surface;  ///< the rough section's profile at rest (m); may be empty
  Table columns;
  io::SnapshotFile start;
  std::vector<SnapshotAt> snapshots;  ///< shear-*mm.csv by displacement
  std::optional<SnapshotAt> final;
};

Run read_run(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (fs::exists(dir, ec)) fail(dir, 0, "", "not a directory (expected the output directory of `interphase run`)");
    fail(dir, 0, "", "no such directory (expected the output directory of `interphase run`)");
  }
  Run r;
  r.dir = dir;
  const fs::path summary = dir / "summary.json";
  r.summary = read_json(summary);
  if (!r.summary.is_object()) fail(summary, 0, "", "expected a JSON object");
  an::BandFrame& f = r.frame;
  f.d50 = number(r.summary, summary, "d50_m");
  if (!(f.d50 > 0.0)) fail(summary, 0, "", "key d50_m: must be positive");
  // The paper's peak is the first maximum before softening (first_peak_stress_ratio); older
  // runs, or one that never softens clearly, have only the largest value.
  const json* first_peak = find_key(r.summary, "first_peak_stress_ratio");
  const bool first = first_peak != nullptr && first_peak->is_number();
  r.peak_key = first ? "first_peak_stress_ratio" : "peak_stress_ratio";
  r.peak_ratio = number(r.summary, summary, r.peak_key);
  r.peak_mm =
      number(r.summary, summary, first ? "shear_displacement_at_first_peak_mm" : "shear_displacement_at_peak_mm");

  if (fs::exists(dir / "surface.csv")) {
    const Table s = read_table(dir / "surface.csv", "surface profile", {"x_m", "y_m"});
    if (s.rows.size() < 2)
      fail(s.file, 0, "", "a profile needs at least 2 points, got " + std::to_string(s.rows.size()));
    for (const auto& row : s.rows) r.surface.push_back({row[0], row[1]});
  }
  const auto length = optional_number(r.summary, summary, "box.length_m");
  const auto height = optional_number(r.summary, summary, "box.height_m");
  const auto dead = optional_number(r.summary, summary, "box.dead_zone_m");
  if (length && dead) {
    f.rough_x0 = *dead, f.rough_x1 = *length - *dead;
  } else if (!r.surface.empty()) {
    f.rough_x0 = r.surface.front()[0], f.rough_x1 = r.surface.back()[0];
    for (const auto& p : r.surface) f.rough_x0 = std::min(f.rough_x0, p[0]), f.rough_x1 = std::max(f.rough_x1, p[0]);
  } else {
    fail(summary, 0, "",
         "key box: missing (box.length_m and box.dead_zone_m), and no surface.csv beside it: the rough section is "
         "unknown");
  }
  if (!(f.rough_x1 > f.rough_x0))
    fail(summary, 0, "", "the dead zones leave no rough section (box.length_m, box.dead_zone_m)");
  if (const auto top = optional_number(r.summary, summary, "surface_top_m")) {
    f.surface_top = *top;
  } else if (!r.surface.empty()) {
    f.surface_top = r.surface.front()[1];
    for (const auto& p : r.surface) f.surface_top = std::max(f.surface_top, p[1]);
  } else {
    fail(summary, 0, "", "key surface_top_m: missing, and no surface.csv beside it");
  }

  r.columns = read_table(dir / "columns.csv", "particle columns", {"snapshot_mm", "column", "y0_mm", "ux_mm"});

  const fs::path snaps = dir / "snapshots";
  r.start = io::read_snapshot(snaps / "start.csv");
  if (r.start.snapshot.size() == 0) fail(r.start.file, 0, "", "no particles");
  // The box's height: the summary's, else the top of the sample at the start of shearing.
  if (height) {
    f.box_height = *height;
  } else {
    const auto& s = r.start.snapshot;
    f.box_height = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) f.box_height = std::max(f.box_height, s.y[k] + s.radius[k]);
  }
  if (!(f.box_height > f.surface_top)) fail(summary, 0, "", "the box height must lie above surface_top_m");

  std::vector<double> listed;
  if (const json* l = find_key(r.summary, "snapshots_mm")) {
    if (!l->is_array()) fail(summary, 0, "", "key snapshots_mm: must be a list of numbers");
    for (const auto& v : *l) {
      if (!v.is_number()) fail(summary, 0, "", "key snapshots_mm: must be a list of numbers, got " + v.dump());
      listed.push_back(v.get<double>());
    }
  }
  std::vector<fs::path> files;
  if (fs::is_directory(snaps, ec))
    for (const auto& entry : fs::directory_iterator(snaps)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  for (const auto& p : files) {
    const std::string name = p.filename().string();
    if (!name.starts_with("shear-") || !name.ends_with("mm.csv")) continue;
    const std::string label = name.substr(6, name.size() - 6 - 6);
    double u = 0.0;
    const auto [end, e] = std::from_chars(label.data(), label.data() + label.size(), u);
    if (e != std::errc() || end != label.data() + label.size() || !(u > 0.0)) continue;
    r.snapshots.push_back({u, label, io::read_snapshot(p)});
  }
  for (const double u : listed)
    if (std::none_of(r.snapshots.begin(), r.snapshots.end(),
                     [&](const SnapshotAt& s) { return std::abs(s.u_mm - u) < same_mm; }))
      fail(snaps / snapshot_file_name(u), 0, "",
           "cannot read the snapshot: no such file (summary.json lists " + mm_label(u) + " mm)");
  if (r.snapshots.empty()) fail(snaps, 0, "", "no shear snapshots (shear-U.UUmm.csv) in the directory");
  std::sort(r.snapshots.begin(), r.snapshots.end(),
            [](const SnapshotAt& a, const SnapshotAt& b) { return a.u_mm < b.u_mm; });
  if (fs::exists(snaps / "final.csv")) r.final = SnapshotAt{nan, "final", io::read_snapshot(snaps / "final.csv")};
  return r;
}

// ---- Computing -------------------------------------------------------------------------------

/// The sample's region at rest: above the rough surface (surface.csv) or above the base, as a
/// polygon for the strain module's mask, shifted by `shift` along x.
strain::Polygon sample_region(const Run& r, double shift) {
  const an::BandFrame& f = r.frame;
  const double far = 1e3 * (f.box_height + f.rough_length()), high = 10.0 * f.box_height;
  strain::Polygon p;
  p.vertices.push_back({-far, f.box_bottom});
  for (const auto& q : r.surface) p.vertices.push_back({q[0] + shift, q[1]});
  p.vertices.push_back({far, f.box_bottom});
  p.vertices.push_back({far, high});
  p.vertices.push_back({-far, high});
  return p;
}

struct Fields {
  strain::StrainField nearest, osullivan;
};

Fields total_strain(const Run& r, const SnapshotAt& s, const strain::Grid& grid) {
  const io::Snapshot cur = io::aligned_to(r.start, s.file);
  const strain::Particles p = strain::particles_of(r.start.snapshot), q = strain::particles_of(cur);
  const strain::Polygon inside = sample_region(r, 0.0);
  return {strain::compute_strain<strain::GreenStrain>(p, q, grid, strain::NearestRatio{}, inside),
          strain::compute_strain<strain::GreenStrain>(p, q, grid, strain::OSullivan2003{}, inside)};
}

/// The column's particles at displacement u (mm), in m.
std::vector<an::ColumnParticle> column_at(const Table& t, int column, double u_mm) {
  std::vector<an::ColumnParticle> c;
  for (const auto& row : t.rows)
    if (std::abs(row[0] - u_mm) < same_mm && std::llround(row[1]) == column) c.push_back({row[2] * mm, row[3] * mm});
  return c;
}

struct SnapshotBands {
  const SnapshotAt* at;
  Fields fields;
  an::ColumnBand column;
  an::StrainBand strain;
  an::Mound mound;
  an::BandAxis s2;
  an::RuptureBand left, right;
};

// ---- Writing ---------------------------------------------------------------------------------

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

/// One row of the orientation tables: the observed band and its region's theories.
struct TableRow {
  std::string band, region_id, region, table;
  double snapshot_mm;
  const an::BandAxis* observed;
  const an::RegionTheory* theory;
};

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

/// The theory closest to the observed angle ("" if either is missing).
std::string closest(const TableRow& r) {
  if (!r.observed->found || !r.theory->theory) return "";
  const auto& t = *r.theory->theory;
  const std::array<std::pair<const char*, double>, 4> all{
      {{"Mohr-Coulomb", t.theta_C}, {"Roscoe", t.theta_R}, {"Vardoulakis", t.theta_V}, {"Arthur", t.theta_A}}};
  const auto best = std::min_element(all.begin(), all.end(), [&](const auto& a, const auto& b) {
    return std::abs(a.second - r.observed->theta_deg) < std::abs(b.second - r.observed->theta_deg);
  });
  return best->first;
}

double theta_of(const an::RegionTheory& t, double an::BandOrientations::*m) { return t.theory ? (*t.theory).*m : nan; }

std::string orientations_csv(const std::vector<TableRow>& rows) {
  std::string s =
      "table,band,region,snapshot_mm,theta_b_deg,phi_p_deg,psi_p_deg,beta_deg,theta_C_deg,theta_R_deg,theta_V_deg,"
      "theta_A_deg,closest\n";
  for (const auto& r : rows) {
    s += r.table + "," + r.band + "," + r.region_id + "," + csv_number(r.snapshot_mm) + "," +
         csv_number(r.observed->found ? r.observed->theta_deg : nan);
    for (const double v :
         {r.theory->phi_deg, r.theory->dilation.psi_deg, r.theory->dilation.beta_deg,
          theta_of(*r.theory, &an::BandOrientations::theta_C), theta_of(*r.theory, &an::BandOrientations::theta_R),
          theta_of(*r.theory, &an::BandOrientations::theta_V), theta_of(*r.theory, &an::BandOrientations::theta_A)})
      s += ',', s += csv_number(v);
    s += ',', s += closest(r), s += '\n';
  }
  return s;
}

std::string orientations_md(const std::vector<TableRow>& rows, const Run& run, double lo_mm, double hi_mm) {
  std::ostringstream s;
  s << "# Shear band orientations of " << run.dir.string() << "\n\n"
    << "Observed orientations theta_b from the principal axes of the strain field at "
    << fixed(rows.front().snapshot_mm, 2) << " mm (the snapshot nearest the peak, " << fixed(run.peak_mm, 2)
    << " mm); theories (Eqs. 3-5 to 3-10) from phi_p = atan(" << fixed(run.peak_ratio, 3)
    << ") and the strain increment from " << fixed(lo_mm, 2) << " to " << fixed(hi_mm, 2)
    << " mm averaged over each sampling region. Degrees from the horizontal, positive rising towards -x (the direction "
       "the lower "
       "boundary moves), as in `interphase orient`; cf. the paper's Tables 3.2 (S2) and 3.3 (right end).\n\n"
    << "| Band | Region | theta_b | phi_p | psi_p | beta | theta_C | theta_R | theta_V | theta_A | closest |\n"
    << "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (const auto& r : rows) {
    const auto& t = *r.theory;
    s << "| " << r.band << " | " << r.region << " | " << fixed(r.observed->found ? r.observed->theta_deg : nan) << " | "
      << fixed(t.phi_deg) << " | " << fixed(t.dilation.psi_deg) << " | " << fixed(t.dilation.beta_deg) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_C)) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_R)) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_V)) << " | "
      << fixed(theta_of(t, &an::BandOrientations::theta_A)) << " | " << closest(r) << " |\n";
  }
  bool notes = false;
  for (const auto& r : rows) {
    const std::string why = !r.observed->found ? "no observed band: " + r.observed->reason
                                               : (r.theory->theory ? "" : "no theory: " + r.theory->reason);
    if (why.empty()) continue;
    if (!notes) s << "\n";
    notes = true;
    s << "- " << r.band << ": " << why << "\n";
  }
  return s.str();
}

}  // namespace

CLI::App* add_bands_command(CLI::App& app, BandsArgs& args) {
  CLI::App* cmd = app.add_subcommand("bands",
                                     "Shear band measures of a finished interface shear run: thickness from a particle "
                                     "column and from the strain field, the "
                                     "mound, S2 and end rupture band orientations against the Mohr-Coulomb, Roscoe, "
                                     "Vardoulakis and Arthur solutions; writes "
                                     "RUNDIR/bands.json, orientations.csv, orientations.md, strain/*.csv, "
                                     "figures/bands-*.png and shear_band_thickness_d50 in "
                                     "summary.json");
  cmd->add_option("RUNDIR", args.run_dir, "Output directory of `interphase run` for an interface shear scene")
      ->required();
  cmd->add_option("--column", args.column, "Particle column of the displacement profile, 1 to 16 from the left")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()))
      ->capture_default_str();
  cmd->add_option("--spacing", args.spacing, "Strain grid spacing and column bin width, in D50")
      ->type_name("D50S")
      ->capture_default_str();
  cmd->add_option(
         "--snapshot", args.snapshot,
         "Shear displacement (mm) of the snapshot for the thickness; default: the first at or beyond twice the peak "
         "displacement (the paper's 2 mm for a peak at 1 mm), else the last")
      ->type_name("MM");
  cmd->add_flag("--no-plots", args.no_plots, "Do not draw the figures");
  return cmd;
}

int run_bands(const BandsArgs& args, std::ostream& out) {
  const double spacing_d50 = positive_option_number("--spacing", args.spacing);
  const bool chosen = !args.snapshot.empty();
  const double chosen_mm = chosen ? positive_option_number("--snapshot", args.snapshot) : 0.0;
  const fs::path dir = args.run_dir;
  const Run run = read_run(dir);
  const an::BandFrame& frame = run.frame;

  // Columns: the one asked for must exist.
  bool any = false;
  int highest = 0;
  for (const auto& row : run.columns.rows) {
    highest = std::max(highest, static_cast<int>(std::llround(row[1])));
    any = any || std::llround(row[1]) == args.column;
  }
  if (!any)
    fail(run.columns.file, 0, "",
         "no rows for particle column " + std::to_string(args.column) +
             (highest > 0 ? " (columns 1 to " + std::to_string(highest) + ")" : " (the file has no rows)"));

  // Which snapshots serve which measure.
  const auto& snaps = run.snapshots;
  const auto nearest = [&](double u) {
    return std::min_element(
               snaps.begin(), snaps.end(),
               [&](const SnapshotAt& a, const SnapshotAt& b) { return std::abs(a.u_mm - u) < std::abs(b.u_mm - u); }) -
           snaps.begin();
  };
  const std::size_t at_peak = static_cast<std::size_t>(nearest(run.peak_mm));
  std::size_t for_thickness = snaps.size() - 1;
  if (chosen) {
    for_thickness = static_cast<std::size_t>(nearest(chosen_mm));
    if (std::abs(snaps[for_thickness].u_mm - chosen_mm) >= same_mm) {
      std::string list;
      for (const auto& s : snaps) {
        if (!list.empty()) list += ", ";
        list += s.label;
      }
      throw InputError("--snapshot: no snapshot at " + args.snapshot + " mm in " + (dir / "snapshots").string() +
                       " (snapshots: " + list + " mm)");
    }
  } else {
    for (std::size_t k = 0; k < snaps.size(); ++k)
      if (snaps[k].u_mm >= 2.0 * run.peak_mm - same_mm) {
        for_thickness = k;
        break;
      }
  }
  std::size_t hi = snaps.size() - 1;
  for (std::size_t k = 0; k < snaps.size(); ++k)
    if (snaps[k].u_mm >= run.peak_mm - same_mm) {
      hi = k;
      break;
    }
  const double lo_mm = hi == 0 ? 0.0 : snaps[hi - 1].u_mm, hi_mm = snaps[hi].u_mm;

  // Strain fields and measures at every snapshot.
  const double h = spacing_d50 * frame.d50;
  const strain::Grid grid = strain::grid_over(strain::extent_of(strain::particles_of(run.start.snapshot)), h, h);
  std::vector<SnapshotBands> bands;
  for (const auto& s : snaps) {
    SnapshotBands b{&s, total_strain(run, s, grid), {}, {}, {}, {}, {}, {}};
    b.column = an::column_band(column_at(run.columns, args.column, s.u_mm), -s.u_mm * mm, frame, spacing_d50);
    if (b.column.bins.empty())
      b.column.edges.reason =
          "columns.csv has no rows for column " + std::to_string(args.column) + " at " + s.label + " mm";
    b.strain = an::strain_band(b.fields.nearest, frame);
    b.mound = an::mound_of(b.fields.nearest, b.strain, frame);
    b.s2 = an::s2_orientation(b.fields.nearest, b.strain, frame);
    b.left = an::rupture_orientation(b.fields.nearest, b.strain, frame, an::SurfaceEnd::left);
    b.right = an::rupture_orientation(b.fields.nearest, b.strain, frame, an::SurfaceEnd::right);
    bands.push_back(std::move(b));
  }
  std::optional<Fields> final_fields;
  if (run.final) final_fields = total_strain(run, *run.final, grid);

  // Theory inputs: the small-strain increment between the snapshots bracketing the peak, over
  // the configuration at the first of them, where the surface has moved left by lo_mm.
  const io::SnapshotFile& from = hi == 0 ? run.start : snaps[hi - 1].file;
  const io::Snapshot from_aligned = io::aligned_to(run.start, from),
                     to_aligned = io::aligned_to(run.start, snaps[hi].file);
  const strain::Particles p = strain::particles_of(from_aligned), q = strain::particles_of(to_aligned);
  const double shift = -lo_mm * mm;
  const strain::Grid inc_grid = strain::grid_over(strain::extent_of(p), h, h);
  const strain::StrainField increment =
      strain::compute_strain<strain::SmallStrain>(p, q, inc_grid, strain::NearestRatio{}, sample_region(run, shift));
  const double phi = an::friction_angle_deg(run.peak_ratio);
  const an::SamplingRegions regions = an::sampling_regions(frame, shift);
  const an::RegionTheory lower = an::region_theory(phi, increment, regions.lower_half);
  const an::RegionTheory right = an::region_theory(phi, increment, regions.right_third);
  const an::RegionTheory left = an::region_theory(phi, increment, regions.left_third);

  const SnapshotBands& peak = bands[at_peak];
  const SnapshotBands& thick = bands[for_thickness];
  const std::vector<TableRow> rows{
      {"S2", "lower_half", "lower half of the box over the rough section", "3.2", peak.at->u_mm, &peak.s2, &lower},
      {"S1 right end", "right_third", "right third of the rough section, half the box height", "3.3", peak.at->u_mm,
       &peak.right.band, &right},
      {"S1 left end", "left_third", "left third of the rough section, half the box height", "", peak.at->u_mm,
       &peak.left.band, &left}};

  // bands.json
  const auto strain_name = [](const std::string& method, const std::string& label) {
    return "strain/" + method + "-" + label + (label == "final" ? ".csv" : "mm.csv");
  };
  const std::string increment_name = "strain/increment-" + mm_label(lo_mm) + "-" + mm_label(hi_mm) + "mm.csv";
  json j;
  j["interphase_version"] = version_string;
  j["run"] = dir.string();
  j["units"] =
      "lengths in D50, heights above the top of the rough surface; angles in degrees from the horizontal, positive "
      "rising towards -x "
      "(the direction the lower boundary moves), as in interphase orient";
  j["definitions"] = {
      {"profile_thickness", "column " + std::to_string(args.column) +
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
       "phi_p = atan(peak stress ratio); psi_p, beta (from -x) of the mean small-strain increment over each region"}};
  j["d50_m"] = frame.d50;
  j["surface_top_m"] = frame.surface_top;
  j["rough_section_m"] = {frame.rough_x0, frame.rough_x1};
  j["box_height_m"] = frame.box_height;
  j["column"] = args.column;
  j["spacing_d50"] = spacing_d50;
  j["peak_stress_ratio"] = run.peak_ratio;
  j["shear_displacement_at_peak_mm"] = run.peak_mm;
  j["peak_from"] = run.peak_key;
  j["shear_band_thickness_d50"] = {{"snapshot_mm", thick.at->u_mm},
                                   {"profile", number_or_null(thick.column.thickness_d50())},
                                   {"strain", number_or_null(thick.strain.thickness_d50())}};
  j["mound"] = mound_json(peak.mound, frame);
  j["mound"]["snapshot_mm"] = peak.at->u_mm;
  j["orientations"] = {{"snapshot_mm", peak.at->u_mm},
                       {"S2", axis_json(peak.s2)},
                       {"rupture_right", axis_json(peak.right.band)},
                       {"rupture_left", axis_json(peak.left.band)},
                       {"window_right", axis_json(peak.right.window)},
                       {"window_left", axis_json(peak.left.window)}};
  j["theory"] = {{"phi_p_deg", number_or_null(phi)},  {"increment_mm", {lo_mm, hi_mm}},
                 {"increment_grid", increment_name},  {"lower_half", theory_json(lower)},
                 {"right_third", theory_json(right)}, {"left_third", theory_json(left)}};
  json per = json::array();
  for (const auto& b : bands) {
    json s;
    s["snapshot_mm"] = b.at->u_mm;
    s["label"] = b.at->label;
    s["strain_grids"] = {{"nearest", strain_name("nearest", b.at->label)},
                         {"osullivan", strain_name("osullivan", b.at->label)}};
    s["profile"] = column_json(b.column);
    s["strain"] = strain_json(b.strain);
    s["mound"] = mound_json(b.mound, frame);
    s["S2"] = axis_json(b.s2);
    s["rupture_right"] = axis_json(b.right.band);
    s["rupture_left"] = axis_json(b.left.band);
    per.push_back(std::move(s));
  }
  j["snapshots"] = std::move(per);

  // Everything is read and computed: write.
  fs::create_directories(dir / "strain");
  for (const auto& b : bands) {
    for (const auto& [method, field] :
         {std::pair{"nearest", &b.fields.nearest}, std::pair{"osullivan", &b.fields.osullivan}}) {
      const fs::path csv = dir / strain_name(method, b.at->label);
      io::write_grid_csv(csv, *field);
      io::write_grid_vti(io::vti_beside(csv), *field);
    }
  }
  if (final_fields)
    for (const auto& [method, field] :
         {std::pair{"nearest", &final_fields->nearest}, std::pair{"osullivan", &final_fields->osullivan}}) {
      const fs::path csv = dir / strain_name(method, "final");
      io::write_grid_csv(csv, *field);
      io::write_grid_vti(io::vti_beside(csv), *field);
    }
  io::write_grid_csv(dir / increment_name, increment);
  io::write_grid_vti(io::vti_beside(dir / increment_name), increment);
  io::write_file_atomically(dir / "bands.json", j.dump(2) + "\n");
  io::write_file_atomically(dir / "orientations.csv", orientations_csv(rows));
  io::write_file_atomically(dir / "orientations.md", orientations_md(rows, run, lo_mm, hi_mm));
  json summary = run.summary;
  summary["shear_band_thickness_d50"] = number_or_null(thick.column.thickness_d50());
  io::write_file_atomically(dir / "summary.json", summary.dump(2) + "\n");

  out << "bands: " << dir.string() << ", column " << args.column << ", grid " << grid.nx << " x " << grid.ny << " ("
      << fixed(spacing_d50, 2) << " D50)\n"
      << "thickness at " << thick.at->label << " mm: " << fixed(thick.column.thickness_d50()) << " D50 from the column"
      << (thick.column.found() ? "" : " (" + thick.column.edges.reason + ")") << ", "
      << fixed(thick.strain.thickness_d50()) << " D50 from the strain field"
      << (thick.strain.found() ? "" : " (" + thick.strain.edges.reason + ")") << "\n"
      << "mound at " << peak.at->label << " mm: " << fixed(peak.mound.height_d50) << " D50\n"
      << "orientations at " << peak.at->label << " mm: S2 " << fixed(peak.s2.theta_deg) << ", right end "
      << fixed(peak.right.band.theta_deg) << ", left end " << fixed(peak.left.band.theta_deg) << " degrees\n"
      << "wrote " << (dir / "bands.json").string() << ", orientations.csv, orientations.md, strain/ and summary.json\n";
  if (!args.no_plots) run_plot_script("bands.py", dir, out);
  return 0;
}

}  // namespace interphase::cli

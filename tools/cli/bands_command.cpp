// The `interphase bands` command; see bands_command.hpp. Reading the run directory into the
// record of core/analysis/band_study.hpp, the study, then writing (band_outputs.hpp): a bad
// input is refused before any file changes.
#include "bands_command.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <string>
#include <system_error>
#include <utility>
#include <vector>

#include "band_outputs.hpp"
#include "figures.hpp"
#include "interphase/core/analysis/band_study.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/csv_table.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/core/io/text_file.hpp"
#include "json_file.hpp"
#include "option_number.hpp"
#include "run_layout.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;
namespace an = analysis;
using json = nlohmann::ordered_json;

/// The named columns of a CSV file of the run directory.
io::CsvColumns read_table(const fs::path& path, const std::string& what, const std::vector<std::string>& columns) {
  return io::read_csv_columns(io::read_text_file(path, what), path.string(), columns);
}

/// The run directory, read and checked: the record without its snapshots' particles, which
/// are matched to the start's by id once the options are checked.
struct Run {
  fs::path dir;
  json summary;
  an::InterfaceShearRecord record;
  fs::path columns_file;
  io::SnapshotFile start;
  std::vector<io::SnapshotFile> snapshots;  ///< beside record.snapshots
  std::optional<io::SnapshotFile> final;
};

Run read_run(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    if (fs::exists(dir, ec))
      throw io::input_error(dir.string(), 0, "", "not a directory (expected the output directory of `interphase run`)");
    throw io::input_error(dir.string(), 0, "", "no such directory (expected the output directory of `interphase run`)");
  }
  Run r;
  r.dir = dir;
  const fs::path summary = dir / "summary.json";
  const auto fail = [&](const std::string& reason) { return io::input_error(summary.string(), 0, "", reason); };
  r.summary = read_json_file(summary, "run summary");
  if (!r.summary.is_object()) throw fail("expected a JSON object");
  an::BandFrame& f = r.record.frame;
  f.d50 = json_number(r.summary, summary, "d50_m");
  if (!(f.d50 > 0.0)) throw fail("key d50_m: must be positive");
  // The paper's peak is the first maximum before softening (first_peak_stress_ratio); older
  // runs, or one that never softens clearly, have only the largest value.
  const json* first_peak = find_key(r.summary, "first_peak_stress_ratio");
  if (first_peak != nullptr && first_peak->is_number()) {
    const double ratio = json_number(r.summary, summary, "first_peak_stress_ratio");
    r.record.first_peak = an::PeakAt{ratio, json_number(r.summary, summary, "shear_displacement_at_first_peak_mm")};
  } else {
    const double ratio = json_number(r.summary, summary, "peak_stress_ratio");
    r.record.largest_peak = an::PeakAt{ratio, json_number(r.summary, summary, "shear_displacement_at_peak_mm")};
  }

  auto& surface = r.record.surface;
  if (fs::exists(dir / "surface.csv")) {
    const io::CsvColumns s = read_table(dir / "surface.csv", "surface profile", {"x_m", "y_m"});
    if (s.rows.size() < 2)
      throw io::input_error(s.file, 0, "", "a profile needs at least 2 points, got " + std::to_string(s.rows.size()));
    for (const auto& row : s.rows) surface.push_back({row[0], row[1]});
  }
  const auto length = optional_json_number(r.summary, summary, "box.length_m");
  const auto height = optional_json_number(r.summary, summary, "box.height_m");
  const auto dead = optional_json_number(r.summary, summary, "box.dead_zone_m");
  if (length && dead) {
    f.rough_x0 = *dead, f.rough_x1 = *length - *dead;
  } else if (!surface.empty()) {
    f.rough_x0 = surface.front()[0], f.rough_x1 = surface.back()[0];
    for (const auto& p : surface) f.rough_x0 = std::min(f.rough_x0, p[0]), f.rough_x1 = std::max(f.rough_x1, p[0]);
  } else {
    throw fail(
        "key box: missing (box.length_m and box.dead_zone_m), and no surface.csv beside it: the rough section is "
        "unknown");
  }
  if (!(f.rough_x1 > f.rough_x0)) throw fail("the dead zones leave no rough section (box.length_m, box.dead_zone_m)");
  if (const auto top = optional_json_number(r.summary, summary, "surface_top_m")) {
    f.surface_top = *top;
  } else if (!surface.empty()) {
    f.surface_top = surface.front()[1];
    for (const auto& p : surface) f.surface_top = std::max(f.surface_top, p[1]);
  } else {
    throw fail("key surface_top_m: missing, and no surface.csv beside it");
  }

  r.columns_file = dir / "columns.csv";
  r.record.columns = column_rows(io::read_text_file(r.columns_file, "particle columns"), r.columns_file);

  const fs::path snaps = dir / "snapshots";
  r.start = io::read_snapshot(snaps / "start.csv");
  if (r.start.snapshot.size() == 0) throw io::input_error(r.start.file, 0, "", "no particles");
  // The box's height: the summary's, else the top of the sample at the start of shearing.
  if (height) {
    f.box_height = *height;
  } else {
    const auto& s = r.start.snapshot;
    f.box_height = 0.0;
    for (std::size_t k = 0; k < s.size(); ++k) f.box_height = std::max(f.box_height, s.y[k] + s.radius[k]);
  }
  if (!(f.box_height > f.surface_top)) throw fail("the box height must lie above surface_top_m");

  std::vector<double> listed;
  if (const json* l = find_key(r.summary, "snapshots_mm")) {
    if (!l->is_array()) throw fail("key snapshots_mm: must be a list of numbers");
    for (const auto& v : *l) {
      if (!v.is_number()) throw fail("key snapshots_mm: must be a list of numbers, got " + v.dump());
      listed.push_back(v.get<double>());
    }
  }
  std::vector<fs::path> files;
  if (fs::is_directory(snaps, ec))
    for (const auto& entry : fs::directory_iterator(snaps)) files.push_back(entry.path());
  std::sort(files.begin(), files.end());
  struct Found {
    an::ShearSnapshot at;
    io::SnapshotFile file;
  };
  std::vector<Found> found;
  for (const auto& p : files) {
    const std::string name = p.filename().string();
    if (!name.starts_with("shear-") || !name.ends_with("mm.csv")) continue;
    const std::string label = name.substr(6, name.size() - 6 - 6);
    const auto u = mm_of_label(label);
    if (!u) continue;
    found.push_back({{*u, label, {}}, io::read_snapshot(p)});
  }
  std::vector<double> taken;
  for (const auto& s : found) taken.push_back(s.at.u_mm);
  check_snapshots(snaps, listed, taken);
  std::sort(found.begin(), found.end(), [](const Found& a, const Found& b) { return a.at.u_mm < b.at.u_mm; });
  for (auto& s : found) {
    r.record.snapshots.push_back(std::move(s.at));
    r.snapshots.push_back(std::move(s.file));
  }
  if (fs::exists(snaps / "final.csv")) r.final = io::read_snapshot(snaps / "final.csv");
  return r;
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
  Run run = read_run(dir);
  an::InterfaceShearRecord& record = run.record;

  check_column(run.columns_file, record.columns, args.column);
  if (chosen && !an::snapshot_at(record.snapshots, chosen_mm)) {
    std::string list;
    for (const auto& s : record.snapshots) {
      if (!list.empty()) list += ", ";
      list += s.label;
    }
    throw InputError("--snapshot: no snapshot at " + args.snapshot + " mm in " + (dir / "snapshots").string() +
                     " (snapshots: " + list + " mm)");
  }
  // Every snapshot's particles in the order of start.csv, matched by id.
  for (std::size_t k = 0; k < record.snapshots.size(); ++k)
    record.snapshots[k].particles = io::aligned_to(run.start, run.snapshots[k]);
  if (run.final)
    record.final =
        an::ShearSnapshot{std::numeric_limits<double>::quiet_NaN(), "final", io::aligned_to(run.start, *run.final)};
  record.start = std::move(run.start.snapshot);

  an::BandStudyOptions options;
  options.column = args.column;
  options.spacing_d50 = spacing_d50;
  if (chosen) options.thickness_mm = chosen_mm;
  const an::BandStudy study = an::band_study(record, options);
  write_band_study(dir, study, run.summary, out);
  if (!args.no_plots) run_plot_script("bands.py", dir, out);
  return 0;
}

}  // namespace interphase::cli

// See sweep_tables.hpp.
#include "sweep_tables.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <map>
#include <string_view>

#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/snapshot.hpp"
#include "json_file.hpp"
#include "run_layout.hpp"
#include "run_status.hpp"

namespace interphase::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

json read_json(const fs::path& file) { return try_read_json_file<json>(file); }

/// Where each metric comes from: the run's summary.json or bands.json, at a dotted path.
struct MetricSource {
  const char* name;
  const char* file;  // "summary" or "bands"
  const char* path;
  bool axial = false;  // a band's orientation in degrees: averaged as an axis (summarize_axial)
};

const std::vector<MetricSource>& metric_sources() {
  static const std::vector<MetricSource> sources{
      {"wall_seconds", "summary", "wall_seconds"},
      {"particles", "summary", "particles"},
      {"porosity", "summary", "porosity"},
      {"rt_d50", "summary", "roughness.rt_d50"},
      {"r_max_d50", "summary", "roughness.r_max_d50"},
      {"rn", "summary", "roughness.rn"},
      {"first_peak_stress_ratio", "summary", "first_peak_stress_ratio"},
      {"shear_displacement_at_first_peak_mm", "summary", "shear_displacement_at_first_peak_mm"},
      {"peak_stress_ratio", "summary", "peak_stress_ratio"},
      {"shear_displacement_at_peak_mm", "summary", "shear_displacement_at_peak_mm"},
      {"residual_stress_ratio", "summary", "residual_stress_ratio"},
      {"first_peak_interior_stress_ratio", "summary", "first_peak_interior_stress_ratio"},
      {"residual_interior_stress_ratio", "summary", "residual_interior_stress_ratio"},
      {"max_dilation_mm", "summary", "max_dilation_mm"},
      {"max_inertial_number", "summary", "max_inertial_number"},
      {"onset_of_nonlinearity_mm", "summary", "onset_of_nonlinearity_mm"},
      {"band_snapshot_mm", "bands", "shear_band_thickness_d50.snapshot_mm"},
      {"band_thickness_profile_d50", "bands", "shear_band_thickness_d50.profile"},
      {"band_thickness_strain_d50", "bands", "shear_band_thickness_d50.strain"},
      {"band_column_snapshot_mm", "bands", "band_measures.column_snapshot_mm"},
      {"band_column_half_maximum_d50", "bands", "band_measures.column.half_maximum.thickness_d50"},
      {"band_column_decay_10_d50", "bands", "band_measures.column.decay_10.thickness_d50"},
      {"band_column_decay_05_d50", "bands", "band_measures.column.decay_05.thickness_d50"},
      {"band_column_tanh_d50", "bands", "band_measures.column.tanh.thickness_d50"},
      {"band_column_knee_d50", "bands", "band_measures.column.knee.thickness_d50"},
      {"band_strain_snapshot_mm", "bands", "band_measures.strain_snapshot_mm"},
      {"band_strain_half_maximum_d50", "bands", "band_measures.strain.half_maximum.thickness_d50"},
      {"band_strain_strips_max_d50", "bands", "band_measures.strain.strips.max_d50"},
      {"band_strain_strips_p90_d50", "bands", "band_measures.strain.strips.p90_d50"},
      {"band_rotation_d50", "bands", "band_measures.fields.rotation.thickness_d50"},
      {"band_dilation_d50", "bands", "band_measures.fields.dilation.thickness_d50"},
      {"band_d2min_d50", "bands", "band_measures.fields.d2min.thickness_d50"},
      {"band_valley_depth_d50", "bands", "band_measures.valley_depth_d50"},
      {"localisation_mm", "bands", "localisation.first_snapshot_mm"},
      {"sharpness_nearest_d50", "bands", "method_sharpness.study_grid.nearest_d50"},
      {"sharpness_osullivan_d50", "bands", "method_sharpness.study_grid.osullivan_d50"},
      {"sharpness_half_grid_nearest_d50", "bands", "method_sharpness.half_grid.nearest_d50"},
      {"sharpness_half_grid_osullivan_d50", "bands", "method_sharpness.half_grid.osullivan_d50"},
      {"s2_theta_deg", "bands", "orientations.S2.theta_deg", true},
      {"s1_right_theta_deg", "bands", "orientations.rupture_right.theta_deg", true},
      {"s1_left_theta_deg", "bands", "orientations.rupture_left.theta_deg", true},
      {"s1_right_0_5mm_theta_deg", "bands", "first_ruptures.right.theta_deg", true},
      {"s1_left_0_5mm_theta_deg", "bands", "first_ruptures.left.theta_deg", true},
      {"phi_p_deg", "bands", "theory.phi_p_deg"},
      {"psi_p_deg", "bands", "theory.lower_half.psi_p_deg"},
      {"beta_deg", "bands", "theory.lower_half.beta_deg"},
      {"theta_C", "bands", "theory.lower_half.theta_C"},
      {"theta_R", "bands", "theory.lower_half.theta_R"},
      {"theta_V", "bands", "theory.lower_half.theta_V"},
      {"theta_A", "bands", "theory.lower_half.theta_A"},
      {"right_psi_p_deg", "bands", "theory.right_third.psi_p_deg"},
      {"right_beta_deg", "bands", "theory.right_third.beta_deg"},
      {"right_theta_C", "bands", "theory.right_third.theta_C"},
      {"right_theta_R", "bands", "theory.right_third.theta_R"},
      {"right_theta_V", "bands", "theory.right_third.theta_V"},
      {"right_theta_A", "bands", "theory.right_third.theta_A"},
  };
  return sources;
}

std::optional<double> number_at(const json& j, std::string_view path) {
  const json* at = find_key(j, path);
  if (at == nullptr || !at->is_number()) return std::nullopt;
  return at->get<double>();
}

std::string number_cell(std::optional<double> v) {
  std::string s;
  if (v) io::append_number(s, *v);
  return s;
}

/// A TOML literal as a CSV cell: strings unquoted.
std::string value_cell(const std::string& literal) {
  if (literal.size() >= 2 && literal.front() == '"' && literal.back() == '"')
    return literal.substr(1, literal.size() - 2);
  return literal;
}

/// Appends ",cell" to a CSV line.
void add_cell(std::string& line, std::string_view cell) {
  line += ',';
  line += cell;
}

/// The positions in Sweep::varied of the keys an ensemble is named by.
std::vector<std::size_t> ensemble_key_positions(const Sweep& sweep) {
  std::vector<std::size_t> at;
  for (std::size_t v = 0; v < sweep.varied.size(); ++v)
    if (sweep.varied[v] != sample_seed_key) at.push_back(v);
  return at;
}

}  // namespace

fs::path run_dir(const fs::path& out, const SweepRun& run) { return out / "cases" / run.name; }

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

SweepTables write_sweep_tables(const Sweep& sweep, const fs::path& out) {
  SweepTables t;
  t.runs = read_run_results(sweep, out);
  t.ensembles = ensembles_of(sweep, t.runs);
  io::write_file_atomically(out / "summary.csv", summary_csv(sweep, t.runs));
  io::write_file_atomically(out / "ensemble.csv", ensemble_csv(sweep, t.ensembles));
  return t;
}

RunState state_of(const fs::path& dir) {
  if (fs::exists(dir / "checkpoint.bin")) return RunState::interrupted;
  if (fs::exists(dir / "summary.json")) return RunState::finished;
  return RunState::fresh;
}

std::string status_of_run(const fs::path& dir) {
  if (const json f = read_json(dir / "failed.json"); f.is_object()) {
    const json code = f.value("exit_status", json());
    return "failed (exit " + (code.is_number() ? std::to_string(code.get<int>()) : std::string("?")) + ")";
  }
  switch (state_of(dir)) {
    case RunState::finished:
      return "finished";
    case RunState::interrupted: {
      const auto s = read_run_status(dir / "status.json");
      return s ? "stopped at " + mm_label(s->shear_mm) + " mm" : "stopped";
    }
    case RunState::fresh:
      break;
  }
  return fs::exists(dir / "run.log") ? "incomplete" : "not run";
}

const std::vector<std::string>& sweep_metric_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& m : metric_sources()) n.emplace_back(m.name);
    return n;
  }();
  return names;
}

std::vector<RunResult> read_run_results(const Sweep& sweep, const fs::path& out) {
  std::vector<RunResult> results;
  for (const auto& run : sweep_runs(sweep)) {
    RunResult r{run, status_of_run(run_dir(out, run)), {}};
    const json summary = r.finished() ? read_json(run_dir(out, run) / "summary.json") : json();
    const json bands = r.finished() ? read_json(run_dir(out, run) / "bands.json") : json();
    for (const auto& m : metric_sources())
      r.metrics.push_back(number_at(std::string_view(m.file) == "bands" ? bands : summary, m.path));
    results.push_back(std::move(r));
  }
  return results;
}

std::vector<std::string> ensemble_keys(const Sweep& sweep) {
  std::vector<std::string> keys;
  for (const std::size_t v : ensemble_key_positions(sweep)) keys.push_back(sweep.varied[v]);
  return keys;
}

std::vector<EnsembleResult> ensembles_of(const Sweep& sweep, const std::vector<RunResult>& runs) {
  const auto positions = ensemble_key_positions(sweep);
  std::vector<EnsembleResult> ensembles;
  std::map<std::string, std::vector<const RunResult*>> members;
  for (const auto& r : runs) {
    auto& list = members[r.run.ensemble];
    if (list.empty()) {
      EnsembleResult e;
      e.name = r.run.ensemble;
      for (const std::size_t v : positions) e.values.push_back(sweep.cases[r.run.case_index].values[v]);
      ensembles.push_back(std::move(e));
    }
    list.push_back(&r);
  }
  for (auto& e : ensembles) {
    const auto& list = members[e.name];
    e.finished =
        static_cast<std::size_t>(std::count_if(list.begin(), list.end(), [](auto* r) { return r->finished(); }));
    for (std::size_t m = 0; m < metric_sources().size(); ++m) {
      std::vector<double> values;
      for (const auto* r : list)
        if (r->finished() && r->metrics[m]) values.push_back(*r->metrics[m]);
      e.metrics.push_back(metric_sources()[m].axial ? analysis::summarize_axial(values) : analysis::summarize(values));
    }
  }
  return ensembles;
}

std::string summary_csv(const Sweep& sweep, const std::vector<RunResult>& runs) {
  std::string csv = "case";
  for (const auto& key : sweep.varied) add_cell(csv, csv_field(key));
  for (const char* name : {"replicate", "seed", "status"}) add_cell(csv, name);
  for (const auto& name : sweep_metric_names()) add_cell(csv, name);
  csv += '\n';
  for (const auto& r : runs) {
    csv += csv_field(r.run.name);
    for (const auto& v : sweep.cases[r.run.case_index].values) add_cell(csv, csv_field(value_cell(v)));
    add_cell(csv, std::to_string(r.run.replicate));
    add_cell(csv, std::to_string(r.run.seed));
    add_cell(csv, csv_field(r.status));
    for (const auto& m : r.metrics) add_cell(csv, number_cell(m));
    csv += '\n';
  }
  return csv;
}

std::string ensemble_csv(const Sweep& sweep, const std::vector<EnsembleResult>& ensembles) {
  std::string csv = "case";
  for (const auto& key : ensemble_keys(sweep)) add_cell(csv, csv_field(key));
  add_cell(csv, "n");
  for (const auto& name : sweep_metric_names())
    for (const char* suffix : {"_mean", "_sd", "_ci95", "_n"}) add_cell(csv, name + suffix);
  csv += '\n';
  for (const auto& e : ensembles) {
    csv += csv_field(e.name);
    for (const auto& v : e.values) add_cell(csv, csv_field(value_cell(v)));
    add_cell(csv, std::to_string(e.finished));
    for (const auto& m : e.metrics) {
      add_cell(csv, number_cell(m.n > 0 ? std::optional<double>(m.mean) : std::nullopt));
      add_cell(csv, number_cell(m.sd));
      add_cell(csv, number_cell(m.ci95));
      add_cell(csv, std::to_string(m.n));
    }
    csv += '\n';
  }
  return csv;
}

}  // namespace interphase::cli

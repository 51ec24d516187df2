// See reproduction_report.hpp.
#include "reproduction_report.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <limits>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <tuple>
#include <utility>
#include <vector>

#include "figures.hpp"
#include "interphase/core/analysis/ensemble_statistics.hpp"
#include "interphase/core/analysis/method_sharpness.hpp"
#include "interphase/core/analysis/verdict.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/core/scene/interface_shear_spec.hpp"
#include "json_file.hpp"
#include "sweep_file.hpp"
#include "sweep_tables.hpp"

namespace interphase::cli {
namespace {

namespace fs = std::filesystem;
namespace an = analysis;
using json = nlohmann::ordered_json;

constexpr double inf = std::numeric_limits<double>::infinity();

// ---- The study's data ------------------------------------------------------------------------

struct SweepData {
  Sweep sweep;
  fs::path dir;
  std::vector<RunResult> runs;
  std::vector<EnsembleResult> ensembles;
};

std::size_t metric(std::string_view name) {
  const auto& names = sweep_metric_names();
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) throw std::logic_error("reproduction report: no metric " + std::string(name));
  return static_cast<std::size_t>(it - names.begin());
}

/// A case's condition: the last component of a varied key and its value.
using Condition = std::pair<std::string_view, double>;

bool matches(const SweepData& d, const std::vector<std::string>& values, const std::vector<Condition>& where) {
  const auto keys = ensemble_keys(d.sweep);
  for (const auto& [name, value] : where) {
    bool ok = false;
    for (std::size_t k = 0; k < keys.size(); ++k) {
      const std::string& key = keys[k];
      if (key.size() < name.size() || key.compare(key.size() - name.size(), name.size(), name) != 0) continue;
      try {
        ok = std::abs(std::stod(values[k]) - value) <= 1e-9 * std::max(1.0, std::abs(value));
      } catch (const std::exception&) {
        ok = false;
      }
    }
    if (!ok) return false;
  }
  return true;
}

/// The ensemble of a case, if it has finished runs.
const EnsembleResult* find_case(const SweepData* d, const std::vector<Condition>& where) {
  if (d == nullptr) return nullptr;
  for (const auto& e : d->ensembles)
    if (matches(*d, e.values, where)) return e.finished > 0 ? &e : nullptr;
  return nullptr;
}

/// One metric of a case, replicate by replicate (finished runs that gave it).
std::map<int, double> by_replicate(const SweepData& d, const EnsembleResult& e, std::size_t m) {
  std::map<int, double> out;
  for (const auto& r : d.runs)
    if (r.run.ensemble == e.name && r.finished() && r.metrics[m]) out[r.run.replicate] = *r.metrics[m];
  return out;
}

/// a's metric ma minus b's metric mb, sample by sample (the replicates of one number share
/// their grain seed, so the difference is paired), over the samples both gave.
std::vector<double> sample_differences(const std::map<int, double>& x, const std::map<int, double>& y) {
  std::vector<double> out;
  for (const auto& [rep, v] : x)
    if (const auto it = y.find(rep); it != y.end()) out.push_back(v - it->second);
  return out;
}
std::vector<double> paired(const SweepData& d, const EnsembleResult& a, std::size_t ma, const EnsembleResult& b,
                           std::size_t mb) {
  return sample_differences(by_replicate(d, a, ma), by_replicate(d, b, mb));
}

/// The values of a map, in its order.
std::vector<double> values_of(const std::map<int, double>& m) {
  std::vector<double> out;
  for (const auto& [key, v] : m) out.push_back(v);
  return out;
}

// ---- Text --------------------------------------------------------------------------------------

std::string number(double v, int digits) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

/// "0.571 ± 0.012" (the 95 % half-width), or "0.571 (one sample)", or "n/a".
std::string with_interval(const an::EnsembleSummary& s, int digits) {
  if (s.n == 0) return "n/a";
  if (!s.ci95) return number(s.mean, digits) + " (one sample)";
  return number(s.mean, digits) + " ± " + number(*s.ci95, digits);
}

std::string paper_text(const an::PaperValue& p, int digits) {
  if (p.high == inf) return "> " + number(p.low, digits);
  if (p.low == p.high) return number(p.low, digits);
  return number(p.low, digits) + " to " + number(p.high, digits);
}

json summary_json(const an::EnsembleSummary& s) {
  const auto opt = [](const std::optional<double>& v) { return v ? json(*v) : json(nullptr); };
  return {{"n", s.n}, {"mean", s.n > 0 ? json(s.mean) : json(nullptr)}, {"sd", opt(s.sd)}, {"ci95", opt(s.ci95)}};
}

/// One number the report compares with the paper.
struct Finding {
  std::string id;      ///< short, stable: "saturation", "peak_A"
  std::string what;    ///< in words
  std::string role;    ///< "fitted", "predicted", "check", "test" (the engine's own) or "map" (the calibration map)
  std::string source;  ///< where the engine's number comes from
  an::PaperValue paper;
  an::EnsembleSummary engine;
  an::Verdict verdict;
  int digits = 2;
};

struct Report {
  std::deque<Finding> findings;      ///< a deque: add() hands out references that later adds must not move
  json calibration = json::array();  ///< the calibration map's points, for findings.json
  std::ostringstream md;

  const Finding& add(Finding f) {
    f.verdict = an::judge(f.engine, f.paper);
    findings.push_back(std::move(f));
    return findings.back();
  }
  /// "0.57 ± 0.01 against the paper's 0.58: agrees" for the text.
  std::string sentence(const Finding& f) const {
    const std::string reading =
        f.paper.tolerance > 0.0 ? " (read to ± " + number(f.paper.tolerance, f.digits) + ")" : std::string();
    return with_interval(f.engine, f.digits) + " against the paper's " + paper_text(f.paper, f.digits) + reading +
           ": **" + an::describe(f.verdict, f.digits) + "**";
  }
};

std::string missing(const std::string& name, const fs::path& dir) {
  return "Not run: `interphase sweep tools/scenes/sweeps/" + name + ".toml --out " + (dir / name).string() +
         " --jobs 2 --threads 1 --replicates 8`.";
}

// ---- The paper's numbers --------------------------------------------------------------------

// Tables 3.2 and 3.3 and the simulations' surfaces among the sweeps.
struct PaperSimulation {
  const char* name;
  const char* sweep;
  std::vector<Condition> where;
  double phi_p, s1_right;  ///< Table 3.2's phi_p; Table 3.3's observed theta_b
  double t32[4];           ///< Table 3.2: theta_C, theta_R, theta_V, theta_A
  double t33[4];           ///< Table 3.3
};

const std::vector<PaperSimulation>& paper_simulations() {
  static const std::vector<PaperSimulation> sims{
      {"A", "group-1", {{"rt_d50", 1.0}}, 30.0, 15.0, {12.6, 1.0, 6.5, 6.3}, {10.7, 8.3, 5.5, 5.4}},
      {"B", "group-3", {{"sw_d50", 10.0}}, 12.2, 0.0, {1.7, -0.6, 0.8, 0.8}, {4.1, 1.1, 2.0, 2.0}},
      {"C", "group-1", {{"rt_d50", 5.0}}, 30.0, 0.0, {12.8, -2.8, 6.6, 6.4}, {13.8, -1.8, 7.1, 6.9}},
      {"D", "group-2", {{"sr_d50", 5.0}}, 25.8, 8.0, {10.2, -2.3, 5.2, 5.1}, {6.6, 8.4, 3.3, 3.3}},
      {"E",
       "group-4",
       {{"rt_d50", 0.5}, {"surface.seed", 5.0}},
       16.7,
       6.0,
       {7.6, -2.2, 3.8, 3.8},
       {5.8, 6.6, 2.9, 2.9}},
  };
  return sims;
}

constexpr double stress_ratio_reading = 0.02;  // a stress ratio read off the paper's figures
constexpr double angle_reading = 2.0;          // degrees, the tables' rounding and the figures' reading
constexpr double thickness_reading = 1.0;      // D50, a band edge read off Figures 3.8 and 3.12

// ---- The sections -------------------------------------------------------------------------------

class Study {
 public:
  Study(const fs::path& dir, std::map<std::string, SweepData> sweeps) : dir_(dir), sweeps_(std::move(sweeps)) {}

  /// A Markdown image of a sweep's figure, relative to the report, if it was drawn.
  std::string figure(const std::string& sweep_name, const std::string& png) const {
    const SweepData* d = sweep(sweep_name);
    if (d == nullptr || !fs::exists(d->dir / "figures" / png)) return "";
    const std::string path = fs::relative(d->dir / "figures" / png, dir_).generic_string();
    return "![" + sweep_name + ": " + png + "](" + path + ")\n\n";
  }

  const SweepData* sweep(const std::string& name) const {
    const auto it = sweeps_.find(name);
    return it == sweeps_.end() ? nullptr : &it->second;
  }

  void header(Report& r) const {
    r.md << "# Reproducing the paper's findings\n\n"
         << "Generated by `interphase sweep --report " << dir_.string()
         << "` from the sweeps below. Each finding of the paper (its section 3.4) is set beside the mean of the "
            "engine's grain samples with its 95 % confidence interval (Student's t), and judged from that interval: "
            "**agrees** when the whole interval lies within the paper's value widened by the precision it can be read "
            "to, **disagrees** when the interval misses it, and **cannot be decided** otherwise. The numbers behind "
            "every verdict are in `findings.json`.\n\n"
         << "| sweep | runs finished | grain samples per case | title |\n|---|---|---|---|\n";
    for (const auto& [name, d] : sweeps_) {
      const auto done = std::count_if(d.runs.begin(), d.runs.end(), [](const RunResult& x) { return x.finished(); });
      r.md << "| `" << name << "` | " << done << " of " << d.runs.size() << " | " << d.sweep.replicates << " | "
           << d.sweep.title << " |\n";
    }
    r.md << "\n";
  }

  void localisation(Report& r) const {
    r.md << "## 1. Localisation begins with the onset of nonlinearity, before the peak\n\n"
         << "Paper: strain localisation appears at about 0.5 mm, before the peak at about 1 mm, with the onset of "
            "nonlinear stress-displacement behaviour (Figures 3.4, 3.6).\n\n";
    const SweepData* g1 = sweep("group-1");
    const EnsembleResult* a = find_case(g1, {{"rt_d50", 1.0}});
    if (a == nullptr) {
      r.md << (g1 ? "Simulation A (R_t = 1 D50) has not finished in group-1." : missing("group-1", dir_)) << "\n\n";
      return;
    }
    const auto onset = a->metrics[metric("onset_of_nonlinearity_mm")];
    const auto local = a->metrics[metric("localisation_mm")];
    const auto peak = a->metrics[metric("shear_displacement_at_first_peak_mm")];
    r.md << "Engine, Simulation A: onset of nonlinearity at " << with_interval(onset, 2)
         << " mm; first localised snapshot (a strain band at least twice the far field) at " << with_interval(local, 2)
         << " mm; first peak at " << with_interval(peak, 2) << " mm.\n\n";
    const Finding& when = r.add({"localisation_mm",
                                 "Simulation A: shear displacement of the first localised snapshot",
                                 "predicted",
                                 "group-1, R_t = 1 D50, localisation_mm",
                                 {0.5, 0.5, 0.2},
                                 local,
                                 {},
                                 2});
    // The peak minus the localisation, sample by sample: positive when localisation comes first.
    const auto l = by_replicate(*g1, *a, metric("localisation_mm"));
    const auto p = by_replicate(*g1, *a, metric("shear_displacement_at_first_peak_mm"));
    std::vector<double> lead;
    for (const auto& [rep, u] : l)
      if (p.count(rep)) lead.push_back(p.at(rep) - u);
    const Finding& before = r.add({"localisation_lead_mm",
                                   "Simulation A: first peak minus first localisation (mm)",
                                   "predicted",
                                   "group-1, R_t = 1 D50, per sample",
                                   {0.0, inf, 0.0},
                                   an::summarize(lead),
                                   {},
                                   2});
    r.md << "- Localisation at about 0.5 mm: " << r.sentence(when) << ".\n"
         << "- Localisation before the peak (the peak's displacement minus localisation's, per sample): "
         << r.sentence(before) << ".\n\n"
         << "The snapshots are 0.5, 0.7, 1, 1.5 and 2 mm apart at the start, so localisation is known to the "
            "snapshot, as in the paper's figures.\n\n";
  }

  void peaks(Report& r) const {
    r.md << "## 2. The peak stress ratio rises with roughness and saturates at the material strength\n\n"
         << "Paper: the peak rises with R_t and saturates near 0.63; Simulation A (R_t = 1 D50) peaks at tan 30° = "
            "0.58 (Table 3.2's phi_p); surfaces B (S_w = 10 D50) and E (irregular) mobilise 0.215 and 0.3.\n\n";
    const SweepData* g1 = sweep("group-1");
    if (g1 == nullptr || g1->ensembles.empty()) {
      r.md << missing("group-1", dir_) << "\n\n";
    } else {
      const std::size_t first = metric("first_peak_stress_ratio"), largest = metric("peak_stress_ratio"),
                        residual = metric("residual_stress_ratio");
      r.md << "| R_t/D50 | samples | first peak | largest | residual |\n|---|---|---|---|---|\n";
      for (const auto& e : g1->ensembles)
        r.md << "| " << e.values.at(0) << " | " << e.finished << " | " << with_interval(e.metrics[first], 3) << " | "
             << with_interval(e.metrics[largest], 3) << " | " << with_interval(e.metrics[residual], 3) << " |\n";
      r.md << "\n";
      if (const EnsembleResult* a = find_case(g1, {{"rt_d50", 1.0}})) {
        const Finding& f = r.add({"peak_A",
                                  "Simulation A: first peak stress ratio",
                                  "fitted",
                                  "group-1, R_t = 1 D50, first_peak_stress_ratio",
                                  {0.577, 0.577, stress_ratio_reading},
                                  a->metrics[first],
                                  {},
                                  3});
        r.md << "- Simulation A's first peak (fitted: the rolling resistance was chosen to give it): " << r.sentence(f)
             << ".\n";
      }
      // Saturation: the mean first peak of the three roughest surfaces, sample by sample.
      std::vector<const EnsembleResult*> roughest;
      for (const double rt : {2.0, 3.0, 5.0})
        if (const EnsembleResult* e = find_case(g1, {{"rt_d50", rt}})) roughest.push_back(e);
      if (roughest.size() == 3) {
        std::map<int, std::vector<double>> per;
        for (const auto* e : roughest)
          for (const auto& [rep, v] : by_replicate(*g1, *e, first)) per[rep].push_back(v);
        std::vector<double> saturation;
        for (const auto& [rep, v] : per)
          if (v.size() == 3) saturation.push_back((v[0] + v[1] + v[2]) / 3.0);
        const Finding& f = r.add({"saturation",
                                  "Saturation: mean first peak of R_t = 2, 3 and 5 D50",
                                  "predicted",
                                  "group-1, per sample",
                                  {0.63, 0.63, stress_ratio_reading},
                                  an::summarize(saturation),
                                  {},
                                  3});
        r.md << "- Saturation (the mean first peak of R_t = 2, 3 and 5 D50, per sample): " << r.sentence(f) << ".\n";
      }
      r.md << "\n";
    }
    for (const auto& [label, name, where, value, role] :
         {std::tuple{"B", "group-3", std::vector<Condition>{{"sw_d50", 10.0}}, 0.215, "fitted"},
          std::tuple{"E", "group-4", std::vector<Condition>{{"rt_d50", 0.5}, {"surface.seed", 5.0}}, 0.30,
                     "predicted"}}) {
      const SweepData* d = sweep(name);
      const EnsembleResult* e = find_case(d, where);
      if (e == nullptr) {
        r.md << "- Surface " << label << ": "
             << (d ? std::string("its case has not finished in ") + name + "." : missing(name, dir_)) << "\n";
        continue;
      }
      const Finding& f = r.add({std::string("peak_") + label,
                                std::string("Surface ") + label + ": first peak",
                                role,
                                std::string(name) + ", first_peak_stress_ratio",
                                {value, value, std::string_view(label) == "B" ? 0.01 : stress_ratio_reading},
                                e->metrics[metric("first_peak_stress_ratio")],
                                {},
                                3});
      r.md << "- Surface " << label
           << (std::string_view(label) == "B" ? " (fitted: the asperity faces' friction 0.05 rests on it)"
                                              : " (its heights, widths and gaps are drawn from seed 5, not the "
                                                "paper's surface)")
           << ": " << r.sentence(f) << ".\n";
    }
    r.md << "\n";
    if (fs::exists(dir_ / "figures" / "table31_peaks.png"))
      r.md << "![table31_peaks.png](figures/table31_peaks.png)\n\n";
    r.md << figure("group-1", "sweep_peak.png");
  }

  void thickness(Report& r) const {
    r.md << "## 3. The band thickens with roughness, to 8 to 10 D50 where the material strength is mobilised\n\n"
         << "Paper: thin bands on smooth surfaces; \"the maximum thickness of the intense shear zone\" about 8 to 10 "
            "D50 above the asperities on surfaces A and C, read off column 9 at 2 mm (Figures 3.8 and 3.12) and the "
            "strain field at steady state (Figure 3.10).\n\n"
         << "The measure that reads those words is the height where column 9's excess displacement falls to 10 % "
            "of its value at the surface, at 2 mm (docs/guide/bands.md says why, and gives the others); the strain "
            "field's is the 90th percentile of the strips' band at steady state. The table gives every measure, "
            "from the asperity tips; the last three are the coarse-grained fields' half-maximum bands of the "
            "grains' rotation, the dilation and D2min since the start of shearing, at steady state.\n\n";
    const SweepData* g1 = sweep("group-1");
    if (g1 == nullptr || g1->ensembles.empty()) {
      r.md << missing("group-1", dir_) << "\n\n";
      return;
    }
    const std::vector<std::pair<const char*, const char*>> measures{
        {"band_column_half_maximum_d50", "column, half maximum"},
        {"band_column_decay_10_d50", "column, 10 % decay"},
        {"band_column_decay_05_d50", "column, 5 % decay"},
        {"band_column_tanh_d50", "column, tanh fit"},
        {"band_column_knee_d50", "column, knee"},
        {"band_strain_half_maximum_d50", "strain, rows"},
        {"band_strain_strips_p90_d50", "strain, strips p90"},
        {"band_strain_strips_max_d50", "strain, strips max"},
        {"band_rotation_d50", "rotation"},
        {"band_dilation_d50", "dilation"},
        {"band_d2min_d50", "D2min"}};
    r.md << "| R_t/D50 | first peak |";
    for (const auto& [key, label] : measures) r.md << " " << label << " |";
    r.md << "\n|---|---|";
    for (std::size_t k = 0; k < measures.size(); ++k) r.md << "---|";
    r.md << "\n";
    for (const auto& e : g1->ensembles) {
      r.md << "| " << e.values.at(0) << " | " << with_interval(e.metrics[metric("first_peak_stress_ratio")], 2) << " |";
      for (const auto& [key, label] : measures) {
        const auto& s = e.metrics[metric(key)];
        r.md << " " << with_interval(s, 1) << (s.n < e.finished ? " (" + std::to_string(s.n) + " found)" : "") << " |";
      }
      r.md << "\n";
    }
    r.md << "\n";
    for (const auto& [label, rt] : {std::pair{"A", 1.0}, std::pair{"C", 5.0}}) {
      const EnsembleResult* e = find_case(g1, {{"rt_d50", rt}});
      if (e == nullptr) continue;
      const Finding& column = r.add({std::string("thickness_") + label,
                                     std::string("Simulation ") + label + ": band, column 9 at 2 mm, 10 % decay",
                                     "predicted",
                                     "group-1, band_column_decay_10_d50",
                                     {8.0, 10.0, thickness_reading},
                                     e->metrics[metric("band_column_decay_10_d50")],
                                     {},
                                     1});
      const Finding& strain = r.add({std::string("thickness_strain_") + label,
                                     std::string("Simulation ") + label + ": band, strain strips p90 at steady state",
                                     "predicted",
                                     "group-1, band_strain_strips_p90_d50",
                                     {8.0, 10.0, thickness_reading},
                                     e->metrics[metric("band_strain_strips_p90_d50")],
                                     {},
                                     1});
      const auto field = [&](const char* key) {
        const auto& m = e->metrics[metric(key)];
        return with_interval(m, 1) +
               (m.n < e->finished ? " (" + std::to_string(m.n) + " of " + std::to_string(e->finished) + " found)" : "");
      };
      r.md << "- Simulation " << label << ", column 9: " << r.sentence(column)
           << "; strain field: " << r.sentence(strain)
           << ". From the fields, not judged (the paper reads its band off the columns and the strain): rotation "
           << field("band_rotation_d50") << ", dilation " << field("band_dilation_d50") << ", D2min "
           << field("band_d2min_d50") << " D50.\n";
    }
    r.md << "\n" << figure("group-1", "sweep_thickness.png") << figure("group-1", "sweep_column9.png");
  }

  void height(Report& r) const {
    r.md << "## 4. Below about 40 D50 of sample height the band does not reach its full thickness\n\n"
         << "Paper: the band reaches its full thickness (about 7 mm, 10 D50) once the sample is taller than 28 mm "
            "(40 D50) (Figure 3.8).\n\n";
    const SweepData* h = sweep("height");
    if (h == nullptr || h->ensembles.empty()) {
      r.md << missing("height", dir_) << "\n\n";
      return;
    }
    const std::size_t decay = metric("band_column_decay_10_d50"), half = metric("band_column_half_maximum_d50");
    r.md
        << "| height (mm) | samples | column 9, 10 % decay (D50) | column 9, half maximum (D50) |\n|---|---|---|---|\n";
    for (const auto& e : h->ensembles)
      r.md << "| " << number(1e3 * std::stod(e.values.at(0)), 0) << " | " << e.finished << " | "
           << with_interval(e.metrics[decay], 1) << " | " << with_interval(e.metrics[half], 1) << " |\n";
    r.md << "\n";
    // The full band (the mean of the 35 and 42 mm samples, 50 and 60 D50) minus the band at
    // 21 mm (30 D50), sample by sample: positive when the short sample's band is thinner.
    const EnsembleResult* short_one = find_case(h, {{"height", 0.021}});
    const EnsembleResult* tall_a = find_case(h, {{"height", 0.035}});
    const EnsembleResult* tall_b = find_case(h, {{"height", 0.042}});
    if (short_one && tall_a && tall_b) {
      const auto s = by_replicate(*h, *short_one, decay), a = by_replicate(*h, *tall_a, decay),
                 b = by_replicate(*h, *tall_b, decay);
      std::vector<double> gain;
      for (const auto& [rep, v] : s)
        if (a.count(rep) && b.count(rep)) gain.push_back(0.5 * (a.at(rep) + b.at(rep)) - v);
      const Finding& f = r.add({"height_gain_d50",
                                "Band at 50-60 D50 of height minus the band at 30 D50 (10 % decay)",
                                "predicted",
                                "height, band_column_decay_10_d50, per sample",
                                {0.0, inf, 0.0},
                                an::summarize(gain),
                                {},
                                1});
      r.md << "- The band of the 50 and 60 D50 samples minus that of the 30 D50 sample, per sample: " << r.sentence(f)
           << ".\n";
    }
    // The other half of the claim: from 40 D50 on the band has its full thickness, so the 60 D50
    // sample's band is the 40 D50 sample's (to the reading of a band edge).
    const EnsembleResult* at_40 = find_case(h, {{"height", 0.028}});
    if (at_40 && tall_b) {
      const Finding& f = r.add({"height_full_d50",
                                "Band at 60 D50 of height minus the band at 40 D50 (10 % decay)",
                                "predicted",
                                "height, band_column_decay_10_d50, per sample",
                                {0.0, 0.0, thickness_reading},
                                an::summarize(paired(*h, *tall_b, decay, *at_40, decay)),
                                {},
                                1});
      r.md << "- Full thickness from 40 D50 on (the 60 D50 sample's band minus the 40 D50 sample's, per sample): "
           << r.sentence(f) << ".\n";
    }
    r.md << "\n" << figure("height", "sweep_column9.png");
  }

  void orientations(Report& r) const {
    r.md << "## 5. Orientations: Roscoe's solution for S2 (Table 3.2) and for the right-end ruptures (Table 3.3)\n\n"
         << "Paper: S2 lies along the surface (theta_b = 0) in every simulation and theta_R is the closest of the "
            "four solutions (Table 3.2); at the right end the local ruptures average 0 to 30 degrees and Roscoe's "
            "solution is again the closest (Table 3.3).\n\n"
         << "Why theta_R near 0 is forced for S2: theta_R = beta - 45 + psi/2 is zero when the major principal "
            "strain increment lies at 45 - psi/2 from the surface, which is where a horizontal line of zero "
            "extension puts it. The moving lower boundary imposes zero horizontal extension along itself, so the "
            "lower half's mean increment has e_xx near 0 whatever the material does, and theta_R near 0 follows from "
            "the kinematics, as does S2 along the surface. Table 3.2 is therefore a consistency check of the strain "
            "field and the theory inputs, not a test of the theories; Table 3.3, where the boundary does not fix the "
            "kinematics, is the informative comparison.\n\n";
    static const char* const theories[4] = {"theta_C", "theta_R", "theta_V", "theta_A"};
    r.md << "| simulation | samples | S2 observed | theta_C | theta_R | theta_V | theta_A | paper theta_R | closest |\n"
         << "|---|---|---|---|---|---|---|---|---|\n";
    std::vector<std::pair<std::string, std::string>> right_rows;
    for (const auto& sim : paper_simulations()) {
      const EnsembleResult* e = find_case(sweep(sim.sweep), sim.where);
      if (e == nullptr) {
        r.md << "| " << sim.name << " | 0 | " << (sweep(sim.sweep) ? "not finished" : missing(sim.sweep, dir_))
             << " | | | | | | |\n";
        continue;
      }
      const auto s2 = e->metrics[metric("s2_theta_deg")];
      std::string closest;
      double best = inf;
      r.md << "| " << sim.name << " | " << e->finished << " | " << with_interval(s2, 1) << " |";
      for (const char* t : theories) {
        const auto& th = e->metrics[metric(t)];
        r.md << " " << with_interval(th, 1) << " |";
        if (s2.n > 0 && th.n > 0 && std::abs(th.mean - s2.mean) < best) best = std::abs(th.mean - s2.mean), closest = t;
      }
      r.md << " " << number(sim.t32[1], 1) << " | " << closest << " |\n";
      r.add({std::string("s2_") + sim.name,
             std::string("Simulation ") + sim.name + ": S2 orientation (deg)",
             "check",
             std::string(sim.sweep) + ", s2_theta_deg",
             {0.0, 0.0, angle_reading},
             s2,
             {},
             1});
    }
    r.md << "\n**Table 3.3**, the right end (a third of the rough section, half the box high), at the peak:\n\n"
         << "| simulation | samples | observed | paper observed | psi_p | beta | theta_C | theta_R | theta_V | "
            "theta_A | paper theta_R | closest (engine) |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    static const char* const right[4] = {"right_theta_C", "right_theta_R", "right_theta_V", "right_theta_A"};
    for (const auto& sim : paper_simulations()) {
      const EnsembleResult* e = find_case(sweep(sim.sweep), sim.where);
      if (e == nullptr) continue;
      const auto obs = e->metrics[metric("s1_right_theta_deg")];
      std::string closest;
      double best = inf;
      r.md << "| " << sim.name << " | " << e->finished << " | " << with_interval(obs, 1) << " (" << obs.n
           << " found) | " << number(sim.s1_right, 0) << " | "
           << with_interval(e->metrics[metric("right_psi_p_deg")], 1) << " | "
           << with_interval(e->metrics[metric("right_beta_deg")], 1) << " |";
      for (std::size_t k = 0; k < 4; ++k) {
        const auto& th = e->metrics[metric(right[k])];
        r.md << " " << with_interval(th, 1) << " |";
        if (obs.n > 0 && th.n > 0 && std::abs(th.mean - obs.mean) < best)
          best = std::abs(th.mean - obs.mean), closest = theories[k];
      }
      r.md << " " << number(sim.t33[1], 1) << " | " << closest << " |\n";
      r.add({std::string("s1_right_") + sim.name,
             std::string("Simulation ") + sim.name + ": right-end rupture (deg)",
             "predicted",
             std::string(sim.sweep) + ", s1_right_theta_deg",
             {sim.s1_right, sim.s1_right, angle_reading},
             obs,
             {},
             1});
    }
    r.md << "\n";
  }

  void first_ruptures(Report& r) const {
    r.md << "## 6. The first ruptures S1 at 0.5 mm\n\n"
         << "Paper: at about 0.5 mm the two S1 ruptures make 26° (the right, passive end) and 19° (the left, active "
            "end) with the horizontal (Figure 3.6a).\n\n";
    const EnsembleResult* a = find_case(sweep("group-1"), {{"rt_d50", 1.0}});
    if (a == nullptr) {
      r.md << missing("group-1", dir_) << "\n\n";
      return;
    }
    for (const auto& [side, key, value] :
         {std::tuple{"right", "s1_right_0_5mm_theta_deg", 26.0}, std::tuple{"left", "s1_left_0_5mm_theta_deg", 19.0}}) {
      const auto& s = a->metrics[metric(key)];
      const Finding& f = r.add({std::string("s1_") + side + "_0_5mm",
                                std::string("Simulation A: S1 at the ") + side + " end at 0.5 mm (deg)",
                                "predicted",
                                std::string("group-1, R_t = 1 D50, ") + key,
                                {value, value, angle_reading},
                                s,
                                {},
                                1});
      r.md << "- The " << side << " end: " << r.sentence(f) << " (a band found in " << s.n << " of " << a->finished
           << " samples).\n";
    }
    r.md << "\n";
  }

  void geometry(Report& r) const {
    r.md << "## 7. What the leading tooth adds to the saturation\n\n"
         << "The engine's saturation lies above the paper's 0.63 (section 2). In the paper's box the dead zones are "
            "level with the valleys, so the first asperity stands R_t proud of the dead zone and pushes the sample "
            "like a blade. Two ways to take it out: the stress ratio over the interior asperities only (the first "
            "and last left out), and a surface whose tips are level with the dead zones (`datum = \"tips\"`). "
            "Neither is the paper's; the differences say how much of the gap is geometry.\n\n";
    const SweepData* g = sweep("geometry");
    if (g == nullptr || g->ensembles.empty()) {
      r.md << missing("geometry", dir_) << "\n\n";
      return;
    }
    const std::size_t first = metric("first_peak_stress_ratio"), inner = metric("first_peak_interior_stress_ratio");
    r.md << "| R_t/D50 | datum | samples | first peak | first peak, interior asperities |\n|---|---|---|---|---|\n";
    for (const auto& e : g->ensembles)
      r.md << "| " << e.values.at(0) << " | " << e.values.at(1) << " | " << e.finished << " | "
           << with_interval(e.metrics[first], 3) << " | " << with_interval(e.metrics[inner], 3) << " |\n";
    r.md << "\n";
    const auto of = [&](double rt, const char* datum) -> const EnsembleResult* {
      for (const auto& e : g->ensembles)
        if (matches(*g, e.values, {{"rt_d50", rt}}) && e.values.at(1) == std::string("\"") + datum + "\"" &&
            e.finished > 0)
          return &e;
      return nullptr;
    };
    for (const double rt : {1.0, 3.0, 5.0}) {
      const EnsembleResult *valleys = of(rt, "valleys"), *tips = of(rt, "tips");
      if (valleys == nullptr || tips == nullptr) continue;
      const std::string at = "R_t = " + number(rt, 0) + " D50";
      const Finding& blade = r.add({"tooth_datum_" + number(rt, 0),
                                    "Leading tooth, " + at + ": first peak, valleys minus tips datum",
                                    "test",
                                    "geometry, per sample",
                                    {0.0, 0.0, 0.01},
                                    an::summarize(paired(*g, *valleys, first, *tips, first)),
                                    {},
                                    3});
      const Finding& ends = r.add({"tooth_interior_" + number(rt, 0),
                                   "End teeth, " + at + ": first peak, all asperities minus the interior ones",
                                   "test",
                                   "geometry, valleys datum, per sample",
                                   {0.0, 0.0, 0.01},
                                   an::summarize(paired(*g, *valleys, first, *valleys, inner)),
                                   {},
                                   3});
      r.md << "- " << at << ": valleys minus tips " << with_interval(blade.engine, 3)
           << " (against no effect, ± 0.01: " << an::describe(blade.verdict, 3)
           << "); all asperities minus the interior ones " << with_interval(ends.engine, 3) << " ("
           << an::describe(ends.verdict, 3) << ").\n";
    }
    // The interior asperities' saturation: their first peak on R_t = 3 and 5 D50, sample by sample.
    if (const EnsembleResult* three = of(3.0, "valleys"), *five = of(5.0, "valleys"); three && five) {
      const auto a = by_replicate(*g, *three, inner), b = by_replicate(*g, *five, inner);
      std::vector<double> saturation;
      for (const auto& [rep, v] : a)
        if (b.count(rep)) saturation.push_back(0.5 * (v + b.at(rep)));
      const Finding& f = r.add({"interior_saturation",
                                "Saturation over the interior asperities (R_t = 3 and 5 D50)",
                                "test",
                                "geometry, first_peak_interior_stress_ratio, per sample",
                                {0.63, 0.63, stress_ratio_reading},
                                an::summarize(saturation),
                                {},
                                3});
      r.md << "- The interior asperities' first peak on R_t = 3 and 5 D50, against the paper's saturation: "
           << r.sentence(f) << ".\n";
    }
    r.md << "\nA difference that disagrees with no effect is an effect: its size, set against the gap between the "
            "engine's saturation and the paper's, is the part of the gap the end teeth explain. The interior "
            "asperities' own first peak, set against the paper's 0.63, says whether the sample's strength away "
            "from the ends saturates where the paper's does.\n\n";
  }

  void rate(Report& r) const {
    r.md << "## 8. Rate beyond the peak\n\n"
         << "Simulation A at the default inertial number 5e-4 and at 1.5e-4, 3.3 times slower: the differences "
            "(slower minus default, per sample) of what the study reports. The test is quasi-static where they "
            "lie within the stated tolerance.\n\n";
    const SweepData* d = sweep("rate");
    const EnsembleResult *fast = find_case(d, {{"target_inertial_number", 5e-4}}),
                         *slow = find_case(d, {{"target_inertial_number", 1.5e-4}});
    if (fast == nullptr || slow == nullptr) {
      r.md << (d ? std::string("The rate sweep has not finished both cases.") : missing("rate", dir_)) << "\n\n";
      return;
    }
    for (const auto& [key, what, tolerance, digits] :
         {std::tuple{"first_peak_stress_ratio", "first peak", stress_ratio_reading, 3},
          std::tuple{"residual_stress_ratio", "residual stress ratio", stress_ratio_reading, 3},
          std::tuple{"max_dilation_mm", "largest dilation (mm)", 0.02, 3},
          std::tuple{"band_column_decay_10_d50", "band, column 9 at 2 mm, 10 % decay (D50)", thickness_reading, 1},
          std::tuple{"band_strain_strips_p90_d50", "band, strain strips p90 (D50)", thickness_reading, 1}}) {
      const std::size_t m = metric(key);
      const Finding& f = r.add({std::string("rate_") + key,
                                std::string("Rate, ") + what + ": I = 1.5e-4 minus 5e-4",
                                "test",
                                std::string("rate, ") + key + ", per sample",
                                {0.0, 0.0, tolerance},
                                an::summarize(paired(*d, *slow, m, *fast, m)),
                                {},
                                digits});
      r.md << "- " << what << ": " << with_interval(fast->metrics[m], digits) << " at 5e-4, "
           << with_interval(slow->metrics[m], digits) << " at 1.5e-4; the difference " << r.sentence(f) << ".\n";
    }
    r.md << "\n";
  }

  /// The calibration map (sweeps "calibration" and "preparation"): each setting's Simulation A
  /// against the paper's first peak and band, so that the fitted setting and what no setting
  /// gives are both visible.
  void calibration(Report& r) const {
    r.md << "### The calibration map\n\n"
         << "Simulation A over the free parameters, each point the mean of its grain samples with its 95 % "
            "interval, judged against the paper's first peak (0.577, read to ± "
         << number(stress_ratio_reading, 2) << ") and band (8 to 10 D50 of column 9 at 2 mm, 10 % decay, read to ± "
         << number(thickness_reading, 0)
         << "). The engine's defaults, frozen for every other case, are marked **(frozen)**.\n\n";
    const SweepData *c = sweep("calibration"), *p = sweep("preparation");
    if (c == nullptr && p == nullptr) {
      r.md << missing("calibration", dir_)
           << " (3 samples a point are enough for the map: `[sweep] replicates = "
              "3`)\n\n";
      return;
    }
    const an::PaperValue peak{0.577, 0.577, stress_ratio_reading}, band{8.0, 10.0, thickness_reading};
    const std::size_t first = metric("first_peak_stress_ratio"), decay = metric("band_column_decay_10_d50"),
                      strips = metric("band_strain_strips_p90_d50");
    r.md << "| setting | samples | first peak | column 9 at 2 mm, 10 % decay (D50) | strain strips p90 (D50) | peak "
            "| band |\n|---|---|---|---|---|---|---|\n";
    std::vector<std::string> both;
    std::size_t ruled_out = 0, open = 0;
    for (const SweepData* d : {c, p}) {
      if (d == nullptr) continue;
      const auto keys = ensemble_keys(d->sweep);
      for (const auto& e : d->ensembles) {
        if (e.finished == 0) continue;
        std::string setting;
        bool frozen = true;
        for (std::size_t k = 0; k < keys.size(); ++k) {
          const std::string name = keys[k].substr(keys[k].rfind('.') + 1);
          setting += (setting.empty() ? "" : ", ") + name + " " + e.values[k];
          char* end = nullptr;
          const double v = std::strtod(e.values[k].c_str(), &end);  // a string value is never a default here
          frozen = frozen && *end == '\0' && std::abs(v - frozen_value(name)) <= 1e-9;
        }
        const an::Verdict vp = an::judge(e.metrics[first], peak), vb = an::judge(e.metrics[decay], band);
        if (vp.agreement == an::Agreement::agrees && vb.agreement == an::Agreement::agrees) both.push_back(setting);
        (vp.agreement == an::Agreement::disagrees || vb.agreement == an::Agreement::disagrees ? ruled_out : open) += 1;
        r.md << "| " << setting << (frozen ? " **(frozen)**" : "") << " | " << e.finished << " | "
             << with_interval(e.metrics[first], 3) << " | " << with_interval(e.metrics[decay], 1) << " | "
             << with_interval(e.metrics[strips], 1) << " | " << an::describe(vp, 3) << " | " << an::describe(vb, 1)
             << " |\n";
        r.calibration.push_back({{"sweep", d->sweep.name},
                                 {"setting", setting},
                                 {"frozen", frozen},
                                 {"first_peak", summary_json(e.metrics[first])},
                                 {"band_column_decay_10_d50", summary_json(e.metrics[decay])},
                                 {"band_strain_strips_p90_d50", summary_json(e.metrics[strips])},
                                 {"peak_verdict", an::name_of(vp.agreement)},
                                 {"band_verdict", an::name_of(vb.agreement)}});
      }
    }
    r.md << "\n";
    // Across the whole map, run by run: what band goes with the paper's peak, whatever the setting.
    std::vector<double> peaks, decays, peaks_s, strip_p90;
    for (const SweepData* d : {c, p}) {
      if (d == nullptr) continue;
      for (const auto& run : d->runs) {
        if (!run.finished() || !run.metrics[first]) continue;
        if (run.metrics[decay]) peaks.push_back(*run.metrics[first]), decays.push_back(*run.metrics[decay]);
        if (run.metrics[strips]) peaks_s.push_back(*run.metrics[first]), strip_p90.push_back(*run.metrics[strips]);
      }
    }
    if (fs::exists(dir_ / "figures" / "calibration_map.png"))
      r.md << "![calibration_map.png](figures/calibration_map.png)\n\n";
    if (peaks.size() >= 3 && peaks_s.size() >= 3) {
      const an::LineFit column = an::fit_line(peaks, decays), strain = an::fit_line(peaks_s, strip_p90);
      const Finding& fc = r.add({"map_band_at_paper_peak",
                                 "Calibration map: column 9's band (10 % decay) at the paper's first peak",
                                 "map",
                                 "calibration and preparation, a line through every run's (first peak, "
                                 "band_column_decay_10_d50)",
                                 band,
                                 column.at(peak.low),
                                 {},
                                 1});
      const Finding& fs_ = r.add({"map_strips_at_paper_peak",
                                  "Calibration map: the strain strips' band (p90) at the paper's first peak",
                                  "map",
                                  "calibration and preparation, a line through every run's (first peak, "
                                  "band_strain_strips_p90_d50)",
                                  band,
                                  strain.at(peak.low),
                                  {},
                                  1});
      r.md << "Through every run of the map (" << column.n
           << " runs), a line of the band against the first peak: column 9's band changes by "
           << with_interval(column.slope_summary(), 1)
           << " D50 per unit of stress ratio, and at the paper's peak it is " << r.sentence(fc)
           << "; the strain strips' band changes by " << with_interval(strain.slope_summary(), 1)
           << " and at the paper's peak is " << r.sentence(fs_) << ".\n\n";
    }
    if (!both.empty()) {
      r.md << "Settings that give both the paper's first peak and its band:";
      for (const auto& b : both) r.md << " " << b << ";";
      r.md << " the frozen setting is fitted on the peak alone.\n\n";
    } else {
      r.md << "No setting of the map is shown to give both the paper's first peak and its band: " << ruled_out
           << " are ruled out by one of them, and " << open
           << " cannot be decided with their samples, the line above saying what band the paper's peak brings. The "
              "frozen setting is fitted on Simulation A's first peak alone; every band is a prediction.\n\n";
    }
  }

  /// The engine's default of a calibration parameter (the last component of its key), from
  /// the spec itself; NaN for another key.
  static double frozen_value(const std::string& name) {
    const scene::InterfaceShearSpec defaults;
    if (name == "rolling_friction") return defaults.rolling_friction;
    if (name == "damping_tangential") return defaults.damping_tangential;
    if (name == "friction_surface") return defaults.friction_surface;
    if (name == "friction_preparation") return defaults.friction_preparation;
    return std::numeric_limits<double>::quiet_NaN();
  }

  void strain_method(Report& r) const {
    r.md << "## 9. The strain method's claim: nearest-d/r resolves a band more sharply than O'Sullivan's\n\n"
         << "Paper: the nearest-d/r method captures localisation more sharply than the meshfree method of "
            "O'Sullivan et al. (2003) (its title claim, section 3.3). Measured here as the full width at half "
            "maximum of gamma_max across a band (core/analysis/method_sharpness.hpp), for both methods at the same "
            "place: first on a slip line imposed on each grain sample of Simulation A at rest (the particles above "
            "mid-height moved by D50/2, so the exact band has no width and a method's width is its own blur), then "
            "on the rupture bands of Simulation A's runs at 0.5 to 1 mm. Each finding is the difference "
            "O'Sullivan minus nearest-d/r, sample by sample; the claim holds where it is at least a quarter of a "
            "D50, a difference that can be seen on figures drawn on a grid of one D50 as the paper's are.\n\n";
    const SweepData* g1 = sweep("group-1");
    const EnsembleResult* a = find_case(g1, {{"rt_d50", 1.0}});
    if (a == nullptr) {
      r.md << missing("group-1", dir_) << "\n\n";
      return;
    }
    // The imposed slip line on each sample's packing at the start of shearing.
    std::map<std::string, std::map<int, double>> by_sample;  // "spacing|method" -> width by replicate
    std::vector<std::string> order;
    for (const auto& run : g1->runs) {
      if (run.run.ensemble != a->name || !run.finished()) continue;
      const fs::path start = run_dir(g1->dir, run.run) / "snapshots" / "start.csv";
      if (!fs::exists(start)) continue;
      for (const auto& w : an::slip_line_widths(io::read_snapshot(start).snapshot)) {
        const std::string key =
            w.method == "nearest" ? "nearest-d/r" : "O'Sullivan, support " + number(w.support_d50, 0) + " D50";
        const std::string row = number(w.spacing_d50, 2) + "|" + key;
        const auto [it, first] = by_sample.try_emplace(row);
        if (first) order.push_back(row);
        if (w.profile.found) it->second[run.run.replicate] = w.profile.width_d50();
      }
    }
    if (order.empty()) {
      r.md << "Simulation A's runs in group-1 left no snapshots/start.csv.\n\n";
      return;
    }
    r.md << "| grid spacing (D50) | method | width on the imposed slip line (D50) |\n|---|---|---|\n";
    for (const auto& row : order) {
      const std::size_t bar = row.find('|');
      r.md << "| " << row.substr(0, bar) << " | " << row.substr(bar + 1) << " | "
           << with_interval(an::summarize(values_of(by_sample[row])), 2) << " |\n";
    }
    r.md << "\n";
    // A difference counts when it is at least a quarter of a grain: less cannot be seen on
    // figures drawn on a grid of one D50, as the paper's are.
    const an::PaperValue wider{0.25, inf, 0.0};
    for (const auto& [spacing, what] : {std::pair{"0.50", "D50/2"}, std::pair{"1.00", "1 D50 (the paper's)"}}) {
      const Finding& f =
          r.add({std::string("slip_line_") + (spacing[0] == '0' ? "half_grid" : "grid"),
                 std::string("Imposed slip line, grid ") + what + ": O'Sullivan (3 D50) minus nearest-d/r width (D50)",
                 "predicted",
                 "Simulation A's start.csv, slip_line_widths",
                 wider,
                 an::summarize(sample_differences(by_sample[std::string(spacing) + "|O'Sullivan, support 3 D50"],
                                                  by_sample[std::string(spacing) + "|nearest-d/r"])),
                 {},
                 2});
      r.md << "- Imposed slip line, grid " << what << ": " << r.sentence(f) << ".\n";
    }
    for (const auto& [grid, near, os] :
         {std::tuple{"1 D50 (the study's)", "sharpness_nearest_d50", "sharpness_osullivan_d50"},
          std::tuple{"D50/2", "sharpness_half_grid_nearest_d50", "sharpness_half_grid_osullivan_d50"}}) {
      const std::size_t mn = metric(near), mo = metric(os);
      const Finding& f =
          r.add({std::string("rupture_") + os,
                 std::string("Rupture bands at 0.5-1 mm, grid ") + grid + ": O'Sullivan minus nearest-d/r width (D50)",
                 "predicted",
                 std::string("group-1, R_t = 1 D50, ") + os + " - " + near + ", per sample",
                 wider,
                 an::summarize(paired(*g1, *a, mo, *a, mn)),
                 {},
                 2});
      r.md << "- Rupture bands of the runs, grid " << grid << ": nearest-d/r " << with_interval(a->metrics[mn], 2)
           << " D50, O'Sullivan " << with_interval(a->metrics[mo], 2) << " D50; the difference " << r.sentence(f)
           << ".\n";
    }
    r.md << "\nOn a grid of one D50 the finite differences between grid points spread a slip over about two "
            "spacings whatever the method, so the grid, not the method, sets the width there; the method's own "
            "sharpness shows on finer grids.\n\n";
  }

  void fitted_and_predicted(Report& r) const {
    r.md << "## What was fitted and what is predicted\n\n"
         << "The paper gives no rolling-resistance parameters, so they are free: mu_r = 0.15 was chosen so that "
            "Simulation A's first peak matches the paper's, and the asperity faces' friction 0.05 rests on surface "
            "B's peak. Those two numbers are fitted, not findings; every other number below is a prediction with "
            "those settings frozen, the S2 orientations are a consistency check (section 5), and a \"test\" is a "
            "check of the engine's own (sections 7 and 8), judged against no effect; a \"map\" row reads the "
            "calibration map below, across all its settings.\n\n"
         << "| number | fitted on / predicted | paper | engine (95 %) | verdict |\n|---|---|---|---|---|\n";
    for (const auto& f : r.findings)
      r.md << "| " << f.what << " | " << f.role << " | "
           << (f.role == "test" ? "no effect, ± " + number(f.paper.tolerance, f.digits) : paper_text(f.paper, f.digits))
           << " | " << with_interval(f.engine, f.digits) << " | " << an::describe(f.verdict, f.digits) << " |\n";
    r.md << "\n";
  }

  void differences(Report& r) const {
    r.md << "## Known differences from the paper's model\n\n"
         << "- Contacts: the paper's PFC2D model is reproduced with its unit-thickness disks and Hertz-Mindlin "
            "contacts with G = 29 GPa; its rolling resistance (Wang et al. 2004) is replaced by the EPSD model (Ai "
            "et al. 2011) with mu_r = 0.15, fitted on Simulation A's peak because the paper gives no value.\n"
         << "- Irregular surfaces (group 4, surfaces E and F): heights, widths and gaps uniform about their means "
            "(core/scene/surface.hpp), not the analytical method of the paper's Chapter 5, so a seed does not give "
            "the paper's surface E.\n"
         << "- Measured surfaces (group 5): three synthetic profiles of a spiked geomembrane texture "
            "(tools/scenes/profiles/make_profiles.py) stand in for the paper's stylus-profilometer traces.\n"
         << "- Band thickness: the paper reads it off figures; the engine measures it several stated ways "
            "(core/analysis/band_measures.hpp, docs/guide/bands.md) and compares the one that reads the paper's "
            "words.\n\n";
  }

 private:
  fs::path dir_;
  std::map<std::string, SweepData> sweeps_;
};

json findings_json(const Report& r, const fs::path& dir) {
  json list = json::array();
  for (const auto& f : r.findings) {
    const json paper = {{"low", f.paper.low},
                        {"high", std::isfinite(f.paper.high) ? json(f.paper.high) : json(nullptr)},
                        {"tolerance", f.paper.tolerance}};
    list.push_back({{"id", f.id},
                    {"what", f.what},
                    {"role", f.role},
                    {"source", f.source},
                    {"paper", paper},
                    {"engine", summary_json(f.engine)},
                    {"verdict",
                     {{"agreement", an::name_of(f.verdict.agreement)},
                      {"text", an::describe(f.verdict, f.digits)},
                      {"difference", f.verdict.difference},
                      {"uncertainty", f.verdict.uncertainty}}}});
  }
  return {
      {"report", dir.string()},
      {"definitions",
       "engine: the mean over the grain samples, sd (n - 1) and the 95 % half-width t(0.975, n - 1) sd / sqrt(n); "
       "verdict: agrees when the interval lies within [low - tolerance, high + tolerance], disagrees when it misses "
       "it, undecided otherwise or below two samples (core/analysis/verdict.hpp); high null: no upper bound"},
      {"findings", std::move(list)},
      {"calibration_map", r.calibration}};
}

}  // namespace

int write_reproduction_report(const fs::path& dir, std::ostream& out) {
  if (!fs::is_directory(dir)) throw InputError("--report: " + dir.string() + ": no such directory");
  std::map<std::string, SweepData> sweeps;
  std::vector<fs::path> subdirs;
  for (const auto& entry : fs::directory_iterator(dir))
    if (fs::exists(entry.path() / "sweep.json")) subdirs.push_back(entry.path());
  std::sort(subdirs.begin(), subdirs.end());
  if (subdirs.empty())
    throw InputError("--report: " + dir.string() + " holds no sweep (no subdirectory with a sweep.json)");
  for (const auto& sub : subdirs) {
    const json j = try_read_json_file<json>(sub / "sweep.json");
    if (!j.is_object()) throw InputError((sub / "sweep.json").string() + ": not valid JSON");
    SweepData d{sweep_from_json(j, (sub / "sweep.json").string()), sub, {}, {}};
    SweepTables tables = write_sweep_tables(d.sweep, sub);
    d.runs = std::move(tables.runs);
    d.ensembles = std::move(tables.ensembles);
    out << "collected " << sub.string() << "\n";
    const std::string name = d.sweep.name;
    if (const auto it = sweeps.find(name); it != sweeps.end())
      throw InputError("--report: two sweeps named \"" + name + "\" in " + dir.string() + ": " +
                       it->second.dir.string() + " and " + sub.string() + "; a report takes one of each");
    sweeps.emplace(name, std::move(d));
  }
  const Study study(dir, std::move(sweeps));

  // The figures first (drawn from the sweeps' tables), so that the text links those drawn.
  const bool drawn = run_plot_script("reproduction.py", dir, out);
  Report r;
  study.localisation(r);
  study.peaks(r);
  study.thickness(r);
  study.height(r);
  study.orientations(r);
  study.first_ruptures(r);
  study.geometry(r);
  study.rate(r);
  study.strain_method(r);
  const std::string findings = r.md.str();
  r.md.str("");
  study.calibration(r);  // its findings belong in the table of what was fitted, its text below it
  const std::string map = r.md.str();
  r.md.str("");
  study.header(r);
  study.fitted_and_predicted(r);
  r.md << map << findings;
  study.differences(r);
  io::write_file_atomically(dir / "findings.json", findings_json(r, dir).dump(2) + "\n");
  io::write_file_atomically(dir / "REPRODUCTION.md", r.md.str());
  out << "wrote " << (dir / "findings.json").string() << " and " << (dir / "REPRODUCTION.md").string() << "\n";
  return drawn ? 0 : 1;
}

}  // namespace interphase::cli

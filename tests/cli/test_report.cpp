// interphase sweep --report on a synthetic study: sweeps whose runs' summary.json and
// bands.json hold chosen numbers, so that every figure of the calibration map and of the strain
// methods' section can be checked against its formula, fast enough for the sanitizer builds.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "interphase/core/analysis/ensemble_statistics.hpp"

using namespace interphase::cli_testing;
using Catch::Matchers::Contains;

namespace {

using report_json = nlohmann::json;

/// A sweep directory: sweep.json with one varied key, and a finished run per (value, seed)
/// whose summary.json and bands.json `fill` writes.
template <class Fill>
void synthetic_sweep(const fs::path& dir, const std::string& name, const std::string& key,
                     const std::vector<std::string>& values, int replicates, Fill&& fill) {
  const std::string leaf = key.substr(key.rfind('.') + 1);
  report_json cases = report_json::array();
  for (const auto& v : values)
    cases.push_back({{"name", leaf + "=" + v}, {"overrides", {key + "=" + v}}, {"sample_seed", 1}, {"values", {v}}});
  const report_json sweep = {
      {"base", "scene.toml"},
      {"cases", cases},
      {"name", name},
      {"replicates", replicates},
      {"slurm", {{"account", ""}, {"directives", report_json::array()}, {"partition", ""}, {"time", ""}}},
      {"sweep_file", name + ".toml"},
      {"threads", 1},
      {"title", "synthetic " + name},
      {"varied", {key}}};
  fs::create_directories(dir);
  std::ofstream(dir / "sweep.json") << sweep.dump(2);
  for (std::size_t c = 0; c < values.size(); ++c)
    for (int seed = 1; seed <= replicates; ++seed) {
      const fs::path run = dir / "cases" / (leaf + "=" + values[c] + ",seed=" + std::to_string(seed));
      fs::create_directories(run / "snapshots");
      report_json summary, bands;
      fill(c, seed, summary, bands, run);
      std::ofstream(run / "summary.json") << summary.dump(2);
      std::ofstream(run / "bands.json") << bands.dump(2);
    }
}

/// A jittered lattice of grains of 0.35-1.05 mm as a start.csv.
void write_start(const fs::path& file, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::ofstream out(file);
  out << "id,x,y,radius,rotation,vx,vy,omega\n";
  const double s = 0.7e-3;
  int id = 1;
  for (int j = 0; j < 40; ++j)
    for (int i = 0; i < 60; ++i)
      out << id++ << "," << (i + 0.5 * (j % 2) + 0.3 * (u(rng) - 0.5)) * s << ","
          << (j * std::sqrt(3.0) / 2.0 + 0.3 * (u(rng) - 0.5)) * s << "," << (0.175 + 0.35 * u(rng)) * 1e-3
          << ",0,0,0,0\n";
}

const report_json& finding(const report_json& findings, const std::string& id) {
  for (const auto& f : findings.at("findings"))
    if (f.at("id") == id) return f;
  FAIL("no finding " << id);
  return findings;
}

}  // namespace

TEST_CASE("The report's calibration map and strain-method section follow their formulas on a synthetic study",
          "[cli][sweep]") {
  TempDir dir;
  // The calibration map: first peaks 0.5, 0.6, 0.7 for mu_r 0.1, 0.15, 0.3, the same on every
  // sample; the column's band on the line 10 + 20 (peak - 0.5), the samples -0.5, 0, +0.5 about
  // it; the strips' band 5 everywhere.
  const std::vector<double> peaks{0.5, 0.6, 0.7};
  synthetic_sweep(dir.path() / "calibration", "calibration", "interface_shear.contact.rolling_friction",
                  {"0.1", "0.15", "0.3"}, 3,
                  [&](std::size_t c, int seed, report_json& summary, report_json& bands, const fs::path&) {
                    summary["first_peak_stress_ratio"] = peaks[c];
                    bands["band_measures"]["column"]["decay_10"]["thickness_d50"] =
                        10.0 + 20.0 * (peaks[c] - 0.5) + 0.5 * (seed - 2);
                    bands["band_measures"]["strain"]["strips"]["p90_d50"] = 5.0;
                  });
  // Simulation A (group-1, R_t = 1 D50) on three samples: a packing at rest each, and rupture
  // band widths of 2.0 (nearest) and 2.0 + 0.3 seed (O'Sullivan) on the half grid; the fields'
  // bands 4 + seed (rotation), 5 + 2 seed on two samples (dilation) and 3 (D2min).
  synthetic_sweep(
      dir.path() / "group-1", "group-1", "interface_shear.surface.rt_d50", {"1.0"}, 3,
      [&](std::size_t, int seed, report_json& summary, report_json& bands, const fs::path& run) {
        summary["first_peak_stress_ratio"] = 0.57;
        auto& fields = bands["band_measures"]["fields"];
        fields["rotation"]["thickness_d50"] = 4.0 + seed;
        fields["dilation"]["thickness_d50"] = seed < 3 ? report_json(5.0 + 2.0 * seed) : report_json(nullptr);
        fields["d2min"]["thickness_d50"] = 3.0;
        bands["method_sharpness"]["half_grid"] = {{"nearest_d50", 2.0}, {"osullivan_d50", 2.0 + 0.3 * seed}};
        bands["method_sharpness"]["study_grid"] = {{"nearest_d50", 2.0}, {"osullivan_d50", 2.1}};
        write_start(run / "snapshots" / "start.csv", static_cast<unsigned>(seed));
      });

  const auto report = run_main({"sweep", "--report", dir.path().string()});
  INFO(report.out << report.err);
  REQUIRE(report.status == 0);
  const std::string md = slurp(dir.path() / "REPRODUCTION.md");
  const auto findings = report_json::parse(slurp(dir.path() / "findings.json"));

  // Every setting misses the paper's peak (0.577 +- 0.02) with no spread: all three ruled out.
  CHECK_THAT(md, Contains("| rolling_friction 0.15 **(frozen)** | 3 | 0.600 ± 0.000 |"));
  CHECK_THAT(md, Contains("3 are ruled out by one of them, and 0 cannot be decided"));
  CHECK(findings.at("calibration_map").size() == 3);
  CHECK(findings.at("calibration_map")[1].at("frozen") == true);
  CHECK(findings.at("calibration_map")[1].at("peak_verdict") == "disagrees");
  // The line through the nine runs at the paper's peak: 10 + 20 (0.577 - 0.5), and its interval
  // t(0.975, 7) s sqrt(1/9 + (0.577 - 0.6)^2 / 0.06), s^2 = 1.5 / 7.
  const double t7 = interphase::analysis::student_t_quantile(0.975, 7.0);
  const double expected_ci = t7 * std::sqrt(1.5 / 7.0) * std::sqrt(1.0 / 9.0 + 0.023 * 0.023 / 0.06);
  const auto& column = finding(findings, "map_band_at_paper_peak");
  CHECK(column.at("role") == "map");
  CHECK_THAT(column.at("engine").at("mean").get<double>(), Catch::Matchers::WithinAbs(11.54, 1e-9));
  CHECK_THAT(column.at("engine").at("ci95").get<double>(), Catch::Matchers::WithinRel(expected_ci, 1e-9));
  CHECK(column.at("verdict").at("agreement") == "disagrees");  // 11.54 +- 0.38 misses 7 to 11
  const auto& strips = finding(findings, "map_strips_at_paper_peak");
  CHECK_THAT(strips.at("engine").at("mean").get<double>(), Catch::Matchers::WithinAbs(5.0, 1e-9));
  CHECK(strips.at("verdict").at("text") == "disagrees by -3.0 ± 0.0");

  // The strain methods: the rupture widths' paired difference, 0.6 +- t(0.975, 2) 0.3 / sqrt(3).
  const auto& rupture = finding(findings, "rupture_sharpness_half_grid_osullivan_d50");
  const double t2 = interphase::analysis::student_t_quantile(0.975, 2.0);
  CHECK_THAT(rupture.at("engine").at("mean").get<double>(), Catch::Matchers::WithinAbs(0.6, 1e-12));
  CHECK_THAT(rupture.at("engine").at("ci95").get<double>(),
             Catch::Matchers::WithinRel(t2 * 0.3 / std::sqrt(3.0), 1e-9));
  CHECK(rupture.at("verdict").at("agreement") == "undecided");  // 0.6 +- 0.75 straddles 0.25
  const auto& grid = finding(findings, "rupture_sharpness_osullivan_d50");
  CHECK_THAT(grid.at("engine").at("mean").get<double>(), Catch::Matchers::WithinAbs(0.1, 1e-12));
  // The imposed slip line on each packing: O'Sullivan's band wider than the nearest method's on
  // a D50/2 grid, on all three samples.
  const auto& slip = finding(findings, "slip_line_half_grid");
  CHECK(slip.at("engine").at("n") == 3);
  CHECK(slip.at("engine").at("mean").get<double>() > 0.25);
  CHECK_THAT(md, Contains("| 0.50 | O'Sullivan, support 3 D50 |"));
  // The fields' bands beside the thickness findings: 6 +- t(0.975, 2) / sqrt(3) = 6 +- 2.48,
  // 8 +- t(0.975, 1) sqrt(2) / sqrt(2) = 8 +- 12.71 over the two found, and 3 +- 0.
  CHECK_THAT(md, Contains("rotation 6.0 ± 2.5, dilation 8.0 ± 12.7 (2 of 3 found), D2min 3.0 ± 0.0 D50"));
  CHECK_THAT(md, Contains("| 6.0 ± 2.5 | 8.0 ± 12.7 (2 found) | 3.0 ± 0.0 |"));
  CHECK(fs::exists(dir.path() / "figures" / "calibration_map.png"));
}

// `interphase bands`: a synthetic run with a band of known thickness and orientation, and bad input.
#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "cli_support.hpp"

using namespace interphase::cli_testing;

namespace {
/// A synthetic run directory of an interface shear test, written as `interphase run` writes
/// one: a box 60 x 30 D50 (D50 = 0.7 mm) with dead zones of 10 D50 and a saw-tooth surface 1 D50
/// high, a hexagonal packing above it, and at each snapshot u the prescribed motion of a band
/// `band_d50` thick on the surface: ux = -u (1 - z/T), uy = u tan(5 deg) z/T for z < T (simple
/// shear dilating at 5 degrees, the grains turning with it), and the rigid lift u tan(5 deg)
/// above. Peak stress ratio tan(30 deg) at 1 mm; snapshots at 0.5, 1 and 2 mm.
struct SyntheticRun {
  static constexpr double d50 = 0.7e-3, length = 60 * d50, height = 30 * d50, dead = 10 * d50, top = d50;
  double band_d50 = 8.0;
  fs::path dir;

  struct Grain {
    std::int64_t id;
    double x, y, r;
  };
  std::vector<Grain> grains() const {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<Grain> g;
    std::int64_t id = 1;
    for (int j = 0; (0.5 + j * 0.866) * d50 < height - top - 0.5 * d50; ++j)
      for (int i = 0; (i + 0.5 + 0.5 * (j % 2)) * d50 < length; ++i)
        g.push_back({id++, (i + 0.5 + 0.5 * (j % 2) + 0.3 * (u(rng) - 0.5)) * d50,
                     top + (0.5 + j * 0.866 + 0.3 * (u(rng) - 0.5)) * d50, (0.42 + 0.08 * u(rng)) * d50});
    return g;
  }
  /// (ux, uy, rotation) of a grain at height y after the lower boundary moved u (m) left.
  std::array<double, 3> motion(double y, double u) const {
    const double t = band_d50 * d50, z = std::max(y - top, 0.0), lift = u * std::tan(5.0 * std::numbers::pi / 180.0);
    if (z >= t) return {0.0, lift, 0.0};
    return {-u * (1.0 - z / t), lift * z / t, -0.5 * u / t};
  }
  std::string snapshot(double u) const {
    std::ostringstream s;
    s.precision(17);
    s << "id,x,y,radius,rotation,vx,vy,omega\n";
    for (const auto& g : grains()) {
      const auto m = motion(g.y, u);
      s << g.id << ',' << g.x + m[0] << ',' << g.y + m[1] << ',' << g.r << ',' << m[2] << ",0,0,0\n";
    }
    return s.str();
  }
  std::string columns() const {
    std::ostringstream s;
    s.precision(17);
    s << "snapshot_mm,column,id,x0_mm,y0_mm,x_mm,y_mm,ux_mm,uy_mm\n";
    for (const char* label : {"0.50", "1.00", "2.00"}) {
      const double u = std::stod(label) * 1e-3;
      for (int c = 0; c < 16; ++c)
        for (const auto& g : grains()) {
          if (std::abs(g.x - length * (c + 0.5) / 16) > d50) continue;
          const auto m = motion(g.y, u);
          s << label << ',' << c + 1 << ',' << g.id << ',' << 1e3 * g.x << ',' << 1e3 * g.y << ',' << 1e3 * (g.x + m[0])
            << ',' << 1e3 * (g.y + m[1]) << ',' << 1e3 * m[0] << ',' << 1e3 * m[1] << '\n';
        }
    }
    return s.str();
  }
  std::string summary() const {
    std::ostringstream s;
    s.precision(17);
    s << "{\n  \"particles\": " << grains().size()
      << ",\n  \"steps\": 1000,\n  \"peak_stress_ratio\": " << std::tan(std::numbers::pi / 6)
      << ",\n  \"shear_displacement_at_peak_mm\": 1.0,\n  \"residual_stress_ratio\": 0.4,\n  \"d50_m\": " << d50
      << ",\n  \"box\": {\"length_m\": " << length << ", \"height_m\": " << height << ", \"dead_zone_m\": " << dead
      << "},\n  \"surface_top_m\": " << top << ",\n  \"snapshots_mm\": [0.5, 1.0, 2.0]\n}\n";
    return s.str();
  }
  std::string surface() const {
    std::ostringstream s;
    s.precision(17);
    s << "x_m,y_m\n";
    for (int k = 0; k <= 40; ++k) s << dead + k * d50 << ',' << (k % 2 ? top : 0.0) << '\n';
    return s.str();
  }
  void write(const fs::path& to) {
    dir = to;
    fs::create_directories(dir / "snapshots");
    std::ofstream(dir / "summary.json") << summary();
    std::ofstream(dir / "surface.csv") << surface();
    std::ofstream(dir / "columns.csv") << columns();
    std::ofstream(dir / "snapshots" / "start.csv") << snapshot(0.0);
    for (const double u : {0.5, 1.0, 2.0}) {
      char name[32];
      std::snprintf(name, sizeof name, "shear-%.2fmm.csv", u);
      std::ofstream(dir / "snapshots" / name) << snapshot(u * 1e-3);
    }
    std::ofstream(dir / "snapshots" / "final.csv") << snapshot(2e-3);
  }
};
}  // namespace

TEST_CASE("interphase bands on a synthetic run finds the band, its orientation and the theory inputs", "[cli][bands]") {
  const TempDir dir;
  SyntheticRun run;
  run.write(dir.path() / "run");
  const std::string summary_before = slurp(run.dir / "summary.json");
  const auto r = run_main({"bands", run.dir.string(), "--no-plots"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("thickness at 2.00 mm"));
  const auto j = nlohmann::json::parse(slurp(run.dir / "bands.json"));
  // The thickness at 2 mm (twice the peak displacement), both ways, within one grid spacing.
  CHECK(j.at("shear_band_thickness_d50").at("snapshot_mm").get<double>() == 2.0);
  CHECK_THAT(j.at("shear_band_thickness_d50").at("profile").get<double>(), Catch::Matchers::WithinAbs(8.0, 1.0));
  CHECK_THAT(j.at("shear_band_thickness_d50").at("strain").get<double>(), Catch::Matchers::WithinAbs(8.0, 1.0));
  // A uniform layer: the mound is the band, S2 horizontal, no rupture band above it.
  CHECK(j.at("mound").at("snapshot_mm").get<double>() == 1.0);
  CHECK_THAT(j.at("mound").at("height_d50").get<double>(), Catch::Matchers::WithinAbs(8.5, 1.5));
  CHECK_THAT(j.at("orientations").at("S2").at("theta_deg").get<double>(), Catch::Matchers::WithinAbs(0.0, 1.0));
  CHECK_FALSE(j.at("orientations").at("rupture_right").at("found").get<bool>());
  // Theory inputs: phi_p = atan(tan 30), the increment 0.5 -> 1 mm dilating at 5 degrees in
  // simple shear, so beta = 45 - psi/2 from -x and Roscoe's band is horizontal.
  const auto& t = j.at("theory");
  CHECK_THAT(t.at("phi_p_deg").get<double>(), Catch::Matchers::WithinAbs(30.0, 1e-9));
  CHECK(t.at("increment_mm") == nlohmann::json::array({0.5, 1.0}));
  for (const char* region : {"lower_half", "right_third"}) {
    INFO(region);
    // Within 1.5 degrees: the grains' rigid rotations (Eq. 3-4) make the grid displacement
    // jump at their boundaries, and on a lattice this regular the rows at the region's edges
    // do not average that out (about 1 degree here; 0.1 on a finer grid or a random packing).
    CHECK_THAT(t.at(region).at("psi_p_deg").get<double>(), Catch::Matchers::WithinAbs(5.0, 1.5));
    CHECK_THAT(t.at(region).at("beta_deg").get<double>(), Catch::Matchers::WithinAbs(42.5, 1.5));
    CHECK_THAT(t.at(region).at("theta_R").get<double>(), Catch::Matchers::WithinAbs(0.0, 1.0));
    CHECK_THAT(t.at(region).at("theta_C").get<double>(),
               Catch::Matchers::WithinAbs(0.5 * (30.0 - t.at(region).at("psi_p_deg").get<double>()), 1e-9));
  }
  CHECK(j.at("snapshots").size() == 3);
  // The tables, the strain grids, and summary.json with its keys in order and the new one.
  const std::string csv = slurp(run.dir / "orientations.csv");
  CHECK(csv.rfind("table,band,region,snapshot_mm,theta_b_deg,phi_p_deg,psi_p_deg,beta_deg,theta_C_deg,theta_R_deg,"
                  "theta_V_deg,theta_A_deg",
                  0) == 0);
  CHECK_THAT(csv, Contains("\n3.2,S2,lower_half,1,") && Contains("\n3.3,S1 right end,right_third,1,"));
  std::istringstream lines(csv);
  for (std::string line; std::getline(lines, line);) CHECK(std::count(line.begin(), line.end(), ',') == 12);
  CHECK_THAT(slurp(run.dir / "orientations.md"), Contains("| S2 |") && Contains("theta_R"));
  for (const char* grid : {"nearest-0.50mm.csv", "osullivan-2.00mm.csv", "nearest-final.csv", "nearest-2.00mm.vti",
                           "increment-0.50-1.00mm.csv"})
    CHECK(fs::exists(run.dir / "strain" / grid));
  CHECK(slurp(run.dir / "strain" / "nearest-1.00mm.csv").rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  const auto s = nlohmann::ordered_json::parse(slurp(run.dir / "summary.json"));
  CHECK_THAT(s.at("shear_band_thickness_d50").get<double>(),
             Catch::Matchers::WithinAbs(j.at("shear_band_thickness_d50").at("profile").get<double>(), 1e-12));
  std::vector<std::string> keys;
  for (const auto& [key, value] : s.items()) keys.push_back(key);
  const auto before = nlohmann::ordered_json::parse(summary_before);
  std::vector<std::string> old_keys;
  for (const auto& [key, value] : before.items()) old_keys.push_back(key);
  old_keys.push_back("shear_band_thickness_d50");
  CHECK(keys == old_keys);
  for (const auto& entry : fs::recursive_directory_iterator(run.dir))
    CHECK_THAT(entry.path().string(), !Contains(".tmp-"));

  // A second run replaces the key rather than adding another; --column and --snapshot choose.
  const auto again = run_main({"bands", run.dir.string(), "--no-plots", "--column", "4", "--snapshot", "1.00"});
  INFO(again.err);
  REQUIRE(again.status == 0);
  const auto j2 = nlohmann::json::parse(slurp(run.dir / "bands.json"));
  CHECK(j2.at("column").get<int>() == 4);
  CHECK(j2.at("shear_band_thickness_d50").at("snapshot_mm").get<double>() == 1.0);
  CHECK_THAT(j2.at("shear_band_thickness_d50").at("profile").get<double>(), Catch::Matchers::WithinAbs(8.0, 1.0));
  CHECK(nlohmann::ordered_json::parse(slurp(run.dir / "summary.json")).size() == before.size() + 1);
}

TEST_CASE("interphase bands with bad input returns 2, names the file and the reason, and writes nothing",
          "[cli][bands]") {
  struct BadBands {
    std::string what;
    std::function<void(const fs::path&)> spoil;
    std::vector<std::string> options, fragments;
  };
  const auto replace_in = [](const fs::path& file, const std::string& from, const std::string& to) {
    std::string text = slurp(file);
    const auto at = text.find(from);
    REQUIRE(at != std::string::npos);
    std::ofstream(file, std::ios::binary) << text.replace(at, from.size(), to);
  };
  const auto c = GENERATE_REF(values<BadBands>({
      {"no run directory", [](const fs::path& d) { fs::remove_all(d); }, {}, {"run: no such directory"}},
      {"no summary",
       [](const fs::path& d) { fs::remove(d / "summary.json"); },
       {},
       {"summary.json: cannot read the run summary: no such file"}},
      {"a summary that is not JSON",
       [](const fs::path& d) { std::ofstream(d / "summary.json") << "{\"d50_m\": 0.0007,"; },
       {},
       {"summary.json: not valid JSON"}},
      {"a summary without d50_m",
       [&](const fs::path& d) { replace_in(d / "summary.json", "\"d50_m\"", "\"d_50\""); },
       {},
       {"summary.json: key d50_m: missing"}},
      {"a summary with a text peak",
       [&](const fs::path& d) {
         replace_in(d / "summary.json", "\"shear_displacement_at_peak_mm\": 1.0",
                    "\"shear_displacement_at_peak_mm\": \"1\"");
       },
       {},
       {"summary.json: key shear_displacement_at_peak_mm: must be a number"}},
      {"no columns.csv",
       [](const fs::path& d) { fs::remove(d / "columns.csv"); },
       {},
       {"columns.csv: cannot read the particle columns: no such file"}},
      {"a malformed columns.csv row",
       [&](const fs::path& d) { replace_in(d / "columns.csv", "\n0.50,1,", "\n0.50,one,"); },
       {},
       {"columns.csv:2: column column: not a number: \"one\""}},
      {"a short columns.csv row",
       [](const fs::path& d) { std::ofstream(d / "columns.csv", std::ios::app) << "2.00,9,1,0\n"; },
       {},
       {"columns.csv:", "expected 9 fields as in the header, got 4"}},
      {"columns.csv without ux_mm",
       [&](const fs::path& d) { replace_in(d / "columns.csv", "ux_mm", "u_mm"); },
       {},
       {"columns.csv:1: column ux_mm: missing from the header"}},
      {"a column that is not there",
       [](const fs::path&) {},
       {"--column", "17"},
       {"columns.csv: no rows for particle column 17 (columns 1 to 16)"}},
      {"no start.csv",
       [](const fs::path& d) { fs::remove(d / "snapshots" / "start.csv"); },
       {},
       {"start.csv: cannot read the snapshot: no such file"}},
      {"a listed snapshot missing",
       [](const fs::path& d) { fs::remove(d / "snapshots" / "shear-1.00mm.csv"); },
       {},
       {"shear-1.00mm.csv: cannot read the snapshot: no such file"}},
      {"a malformed snapshot",
       [&](const fs::path& d) { replace_in(d / "snapshots" / "shear-2.00mm.csv", "\n1,", "\n1,x"); },
       {},
       {"shear-2.00mm.csv:2: column x: not a number"}},
      {"a particle missing from a snapshot",
       [&](const fs::path& d) { replace_in(d / "snapshots" / "shear-0.50mm.csv", "\n1,", "\n100000,"); },
       {},
       {"start.csv:2: column id: particle 1 is missing from", "shear-0.50mm.csv"}},
      {"a malformed surface.csv",
       [&](const fs::path& d) { replace_in(d / "surface.csv", "x_m", "x"); },
       {},
       {"surface.csv:1: column x_m: missing from the header"}},
      {"a bad spacing", [](const fs::path&) {}, {"--spacing", "0"}, {"--spacing: must be a positive number, got 0"}},
      {"a snapshot that is not there",
       [](const fs::path&) {},
       {"--snapshot", "3"},
       {"--snapshot: no snapshot at 3 mm", "0.50, 1.00, 2.00"}},
      {"column 0", [](const fs::path&) {}, {"--column", "0"}, {"--column"}},
  }));
  const TempDir dir;
  SyntheticRun run;
  run.write(dir.path() / "run");
  c.spoil(run.dir);
  const std::string summary = fs::exists(run.dir / "summary.json") ? slurp(run.dir / "summary.json") : "";
  std::vector<std::string> args{"bands", run.dir.string(), "--no-plots"};
  args.insert(args.end(), c.options.begin(), c.options.end());
  const auto r = run_main(args);
  INFO(c.what << "\n  stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error:"));
  for (const auto& fragment : c.fragments) CHECK_THAT(r.err, Contains(fragment));
  CHECK_FALSE(fs::exists(run.dir / "bands.json"));
  CHECK_FALSE(fs::exists(run.dir / "strain"));
  if (!summary.empty()) CHECK(slurp(run.dir / "summary.json") == summary);
}

// Stiff and soft grains, extreme size ratios and precision policies, through the command line.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/kernels/viscous_damping.hpp"

#include "cli_support.hpp"

using namespace interphase::cli_testing;

namespace {
/// The largest value of a column of series.csv (after the header), and its last value.
std::pair<double, double> column_extremes(const std::string& csv, const std::string& name) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);
  std::size_t col = 0;
  {
    std::istringstream h(line);
    std::string f;
    for (std::size_t i = 0; std::getline(h, f, ','); ++i)
      if (f == name) col = i;
  }
  double largest = 0.0, last = 0.0;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string f;
    for (std::size_t i = 0; std::getline(r, f, ','); ++i)
      if (i == col) last = std::stod(f);
    largest = std::max(largest, last);
  }
  return {largest, last};
}
}  // namespace

TEST_CASE(
    "From G = 1e6 to 1e12 Pa with dt = auto, impacts return the damping ratio's restitution and a settling packing "
    "stays stable",
    "[cli][stability][slow]") {
  const double zeta = 0.3;
  const double expected = interphase::restitution_for_damping_ratio(zeta);
  std::vector<double> restitutions;
  for (const double g : {1e6, 1e8, 1e10, 1e12}) {
    INFO("G = " << g);
    const TempDir dir;
    std::ostringstream m;
    m << "[[materials]]\nname = \"grain\"\ndensity = 2650.0\nshear_modulus = " << g
      << "\npoisson = 0.3\n\n[[friction]]\npair = [\"grain\", \"grain\"]\nsliding = 0.5\n";
    const std::string material = m.str();
    // Two grains head-on at 1 m/s: the automatic step must resolve the impact at every stiffness.
    std::ostringstream model;
    model << "[model]\ndamping_normal = " << zeta << "\n\n" << material;
    const fs::path impact = dir.write("impact.toml", model.str() + R"(
[[particles]]
id = 1
x = -0.00051
y = 0.0
radius = 0.0005
vx = 0.5
material = "grain"

[[particles]]
id = 2
x = 0.00051
y = 0.0
radius = 0.0005
vx = -0.5
material = "grain"

[time]
duration = 0.002

[output]
every = 100
)");
    const fs::path out = dir.path() / "impact";
    const auto r = run_main({"run", impact.string(), "--out", out.string(), "--no-progress"});
    INFO(r.err);
    REQUIRE(r.status == 0);
    const auto final = interphase::io::read_snapshot(out / "snapshots" / "final.csv").snapshot;
    REQUIRE(final.vx.size() == 2);
    const std::size_t left = final.id[0] == 1 ? 0 : 1;
    // At the automatic step (about ten steps per contact) the restitution comes back 3.6 % low
    // at every stiffness; at t_c / 2000 it is within 1 % (test_contact.cpp).
    const double e = final.vx[1 - left] - final.vx[left];
    CHECK_THAT(e, Catch::Matchers::WithinRel(expected, 0.05));
    restitutions.push_back(e);
    const std::string series = slurp(out / "series.csv");
    CHECK(column_extremes(series, "max_overlap_ratio").first < 0.2);

    // Thirty grains dropped into a box: no energy growth, small overlaps, settled at the end.
    std::ostringstream particles;
    particles << "id,x,y,radius,material\n";
    for (int k = 0; k < 30; ++k)
      particles << k + 1 << ',' << 0.0015 + 0.0015 * (k % 6) + 0.0002 * (k / 6 % 2) << ',' << 0.001 + 0.0012 * (k / 6)
                << ',' << 0.0004 + 0.00005 * (k % 3) << ",grain\n";
    dir.write("grains.csv", particles.str());
    std::ostringstream gravity;
    gravity << "[model]\ndamping_normal = 0.3\ndamping_tangential = 0.3\ngravity = [0.0, -9.81]\n\n" << material;
    const fs::path settle = dir.write("settle.toml", gravity.str() + R"(
[particles_file]
path = "grains.csv"

[[walls]]
points = [[0.0, 0.012], [0.0, 0.0], [0.011, 0.0], [0.011, 0.012]]
material = "grain"

[time]
duration = 0.08

[output]
every = 200
)");
    const fs::path settled = dir.path() / "settle";
    const auto s = run_main({"run", settle.string(), "--out", settled.string(), "--no-progress", "--threads", "1"});
    INFO(s.err);
    REQUIRE(s.status == 0);
    const std::string rows = slurp(settled / "series.csv");
    const auto [kinetic_max, kinetic_end] = column_extremes(rows, "kinetic_energy_j");
    CHECK(kinetic_end < 0.05 * kinetic_max);
    CHECK(column_extremes(rows, "max_overlap_ratio").first < 0.1);
  }
  // The same restitution over six decades of stiffness: the automatic step scales with it.
  const auto [lo, hi] = std::minmax_element(restitutions.begin(), restitutions.end());
  CHECK(*hi - *lo < 0.01 * expected);
}

TEST_CASE(
    "A time step above the critical one stops the run within a few hundred steps with exit 3, the reason and the last "
    "good state",
    "[cli][stability]") {
  const TempDir dir;
  // Sixty quartz grains stacked in touch on a floor, settling under their weight.
  std::ostringstream particles;
  particles << "id,x,y,radius,material\n";
  for (int k = 0; k < 60; ++k)
    particles << k + 1 << ',' << 0.0005 + 0.001 * (k % 10) << ',' << 0.0005 + 0.001 * (k / 10) << ",0.0005,sand\n";
  dir.write("grains.csv", particles.str());
  const std::string scene = head + "[particles_file]\npath = \"grains.csv\"\n\n" + R"([[walls]]
points = [[-0.0001, 0.02], [-0.0001, 0.0], [0.0101, 0.0], [0.0101, 0.02]]
material = "steel"

[time]
steps = 2000
)";
  const fs::path file = dir.write("scene.toml", scene);
  const fs::path probe = dir.path() / "probe";
  REQUIRE(run_main({"run", file.string(), "--out", probe.string(), "--no-progress", "--set", "time.steps=1"}).status ==
          0);
  const double planned =
      nlohmann::json::parse(slurp(probe / "summary.json")).at("dt_critical_at_working_force_s").get<double>();
  REQUIRE(planned > 0.0);
  auto set_dt = [](double dt) {
    std::ostringstream set;
    set << std::setprecision(17) << "time.dt=" << dt;
    return set.str();
  };
  // Below the step planned for the working force the run finishes; the critical step of the
  // contacts it actually has (lighter than planned) is the limit the unstable runs exceed.
  const fs::path stable = dir.path() / "stable";
  const auto ok =
      run_main({"run", file.string(), "--out", stable.string(), "--no-progress", "--set", set_dt(0.5 * planned)});
  INFO(ok.err);
  REQUIRE(ok.status == 0);
  CHECK(column_extremes(slurp(stable / "series.csv"), "max_overlap_ratio").first < 0.05);
  const double critical =
      nlohmann::json::parse(slurp(stable / "summary.json")).at("dt_critical_smallest_observed_s").get<double>();
  REQUIRE(critical > planned);

  const double factor = GENERATE(1.5, 3.0, 10.0);
  const fs::path out = dir.path() / "unstable";
  const auto r =
      run_main({"run", file.string(), "--out", out.string(), "--no-progress", "--set", set_dt(factor * critical)});
  INFO("dt = " << factor << " x the critical step; " << r.err);
  REQUIRE(r.status == 3);
  CHECK_THAT(r.err,
             Contains("particle") && Contains("critical step") && Contains("time.dt") && Contains("last-good.csv"));
  // "step N: ..." names the step of the check that failed; the one before passed.
  const auto at = r.err.find("error: step ");
  REQUIRE(at != std::string::npos);
  const long failed_at = std::stol(r.err.substr(at + 12));
  WARN("dt = " << factor << " x critical: stopped at step " << failed_at);
  CHECK(failed_at <= 200);
  const auto good = interphase::io::read_snapshot(out / "snapshots" / "last-good.csv").snapshot;
  REQUIRE(good.x.size() == 60);
  for (std::size_t k = 0; k < good.x.size(); ++k) CHECK((std::isfinite(good.x[k]) && std::isfinite(good.vx[k])));
  CHECK(fs::exists(out / "series.csv"));
  CHECK_FALSE(fs::exists(out / "summary.json"));
}

TEST_CASE("Degenerate but legal scenes run and give the analytic answer: one particle, zero gravity, zero friction",
          "[cli][run][stability]") {
  const TempDir dir;
  const std::string material = R"([[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3
)";
  auto final_state = [&](const std::string& name, const std::string& scene) {
    const fs::path file = dir.write(name + ".toml", scene);
    const fs::path out = dir.path() / name;
    const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress"});
    INFO(name << ": " << r.err);
    REQUIRE(r.status == 0);
    const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
    CHECK(std::isfinite(summary.at("final_kinetic_energy_j").get<double>()));
    return std::pair{summary, interphase::io::read_snapshot(out / "snapshots" / "final.csv").snapshot};
  };

  SECTION("one particle, no walls, no [[friction]]: a free fall, exact for velocity Verlet") {
    const auto [summary, s] = final_state("one", "[model]\ngravity = [0.0, -9.81]\n\n" + material + R"(
[[particles]]
id = 7
x = 0.0
y = 0.0
radius = 0.0005
vx = 0.01
material = "sand"

[time]
duration = 0.01
)");
    CHECK(summary.at("particles").get<int>() == 1);
    const double t = summary.at("simulated_time_s").get<double>();
    REQUIRE(s.id.size() == 1);
    CHECK_THAT(s.vy[0], Catch::Matchers::WithinRel(-9.81 * t, 1e-9));
    CHECK_THAT(s.y[0], Catch::Matchers::WithinRel(-0.5 * 9.81 * t * t, 1e-9));
    CHECK_THAT(s.x[0], Catch::Matchers::WithinRel(0.01 * t, 1e-9));
  }
  SECTION("zero gravity: two undamped grains collide, momentum and energy come back") {
    const auto [summary, s] = final_state("space", material + R"(
[[friction]]
pair = ["sand", "sand"]
sliding = 0.5

[[particles]]
id = 1
x = -0.0006
y = 0.0
radius = 0.0005
vx = 0.2
material = "sand"

[[particles]]
id = 2
x = 0.0006
y = 0.0001
radius = 0.0005
vx = -0.2
material = "sand"

[time]
duration = 0.005
)");
    REQUIRE(s.id.size() == 2);
    CHECK(std::abs(s.vx[0] + s.vx[1]) < 1e-12);  // equal masses: the momentum stays zero
    CHECK(std::abs(s.vy[0] + s.vy[1]) < 1e-12);
    const double speed2 = s.vx[0] * s.vx[0] + s.vy[0] * s.vy[0] + s.vx[1] * s.vx[1] + s.vy[1] * s.vy[1];
    // Off-centre: some energy goes into spin and sliding friction takes a little; most returns.
    CHECK(speed2 < 2 * 0.2 * 0.2 * (1 + 1e-6));
    CHECK(speed2 > 0.8 * 2 * 0.2 * 0.2);
    CHECK(s.vx[0] < 0.0);  // they rebounded
  }
  SECTION("zero friction: a grain sliding on a floor keeps its speed and never spins") {
    const auto [summary, s] =
        final_state("slide", "[model]\ngravity = [0.0, -9.81]\ndamping_normal = 0.5\n\n" + material + R"(
[[friction]]
pair = ["sand", "sand"]
sliding = 0.0

[[particles]]
id = 1
x = 0.0
y = 0.0005
radius = 0.0005
vx = 0.05
omega = 0.0
material = "sand"

[[walls]]
points = [[-0.01, 0.0], [0.01, 0.0]]
material = "sand"

[time]
duration = 0.02
)");
    REQUIRE(s.id.size() == 1);
    CHECK_THAT(s.vx[0], Catch::Matchers::WithinRel(0.05, 1e-12));
    CHECK(s.omega[0] == 0.0);
    CHECK(std::abs(s.y[0] - 0.0005) < 1e-6);  // resting on the floor, up to its Hertz overlap
  }
}

TEST_CASE("The interface shear test runs in the mixed precision policy and says so", "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  const fs::path out = dir.path() / "mixed";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress", "--no-figures", "--set",
                           "interface_shear.precision=\"mixed\""});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const auto j = nlohmann::json::parse(slurp(out / "summary.json"));
  CHECK(j.at("precision").get<std::string>() == "mixed");
  // A different rounding is a different trajectory of a chaotic system: the same physics, not
  // the same numbers (the tiny box's peaks differ by a few hundredths).
  const double peak = j.at("peak_stress_ratio").get<double>();
  CHECK(peak > 0.2);
  CHECK(peak < 0.8);
}

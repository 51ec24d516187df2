// `interphase sweep`: sweep files, their errors, running cases, resuming, Slurm and collecting.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "interphase/core/error.hpp"
#include "sweep_file.hpp"
#include "sweep_tables.hpp"

using interphase::InputError;

#include "cli_support.hpp"

using namespace interphase::cli_testing;

namespace {

std::string sweep_error(const TempDir& dir, const std::string& sweep) {
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("sweep.toml", sweep);
  try {
    (void)interphase::cli::load_sweep(file);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("no InputError for:\n" << sweep);
  return {};
}
}  // namespace

TEST_CASE("A sweep file's cases are the product of its varied keys, first key outermost", "[cli][sweep]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("group.toml", R"([sweep]
base = "shear.toml"
threads = 2
[sweep.set]
interface_shear.surface.sr_d50 = 0.5
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 2]
[sweep.vary.interface_shear.surface]
seed = { from = 1, to = 3, step = 2 }
[sweep.vary.interface_shear.sample]
seed = [7]
[sweep.vary.interface_shear]
safety = { from = 0.1, to = 0.3, step = 0.1 }
)");
  const auto s = interphase::cli::load_sweep(file);
  CHECK(s.name == "group");  // the file's stem
  CHECK(s.title == "group");
  CHECK(s.threads == 2);
  CHECK(s.base == fs::absolute(dir.path() / "shear.toml").lexically_normal());
  REQUIRE(s.varied == std::vector<std::string>{"interface_shear.surface.rt_d50", "interface_shear.surface.seed",
                                               "interface_shear.sample.seed", "interface_shear.safety"});
  REQUIRE(s.cases.size() == 12);
  // Two last components are both "seed": those keys are named in full.
  CHECK(s.cases[0].name == "rt_d50=0.5,interface_shear.surface.seed=1,interface_shear.sample.seed=7,safety=0.1");
  CHECK(s.cases[2].values ==
        std::vector<std::string>{"0.5", "1", "7", "0.3"});  // 0.1 + 2 x 0.1, tidied; integers stay integers
  CHECK(s.cases[3].values == std::vector<std::string>{"0.5", "3", "7", "0.1"});
  CHECK(s.cases[6].values == std::vector<std::string>{"2", "1", "7", "0.1"});  // the file's integer 2 stays one
  CHECK(s.cases[11].overrides ==
        std::vector<std::string>{"interface_shear.surface.sr_d50=0.5", "interface_shear.surface.rt_d50=2",
                                 "interface_shear.surface.seed=3", "interface_shear.sample.seed=7",
                                 "interface_shear.safety=0.3"});
  // The record in sweep.json reads back to the same sweep.
  const auto back = interphase::cli::sweep_from_json(interphase::cli::sweep_json(s), "sweep.json");
  CHECK(back.cases.size() == s.cases.size());
  CHECK(back.cases[5].overrides == s.cases[5].overrides);
  CHECK(back.varied == s.varied);
}

TEST_CASE("A sweep with no varied key has one case; a string value is named by its file stem", "[cli][sweep]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  dir.write("a.csv", "x,y\n0,0\n0.001,0.0005\n0.002,0\n");
  dir.write("b.csv", "x,y\n0,0\n0.001,0.0002\n0.002,0\n");
  const auto one = interphase::cli::load_sweep(dir.write("one.toml", "[sweep]\nbase = \"shear.toml\"\n"));
  REQUIRE(one.cases.size() == 1);
  CHECK(one.cases[0].name == "base");
  const auto profiles = interphase::cli::load_sweep(dir.write("profiles.toml", R"([sweep]
base = "shear.toml"
[sweep.set]
interface_shear.surface.kind = "measured"
[sweep.vary]
interface_shear.surface.profile = ["a.csv", "b.csv"]
)"));
  REQUIRE(profiles.cases.size() == 2);
  CHECK(profiles.cases[1].name == "profile=b");
  CHECK(profiles.cases[1].values[0] == "\"b.csv\"");
}

TEST_CASE("Replicates run every case on grain samples 1..N, each in its own directory", "[cli][sweep]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("replicated.toml", R"([sweep]
base = "shear.toml"
replicates = 3
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 2.0]
)");
  auto s = interphase::cli::load_sweep(file);
  CHECK(s.replicates == 3);
  const auto runs = interphase::cli::sweep_runs(s);
  REQUIRE(runs.size() == 6);
  CHECK(runs[0].name == "rt_d50=0.5,seed=1");
  CHECK(runs[5].name == "rt_d50=2,seed=3");
  CHECK(runs[4].case_index == 1);
  CHECK(runs[4].replicate == 2);
  CHECK(runs[4].seed == 2);
  CHECK(runs[4].ensemble == "rt_d50=2");
  CHECK(runs[4].overrides ==
        std::vector<std::string>{"interface_shear.surface.rt_d50=2.0", "interface_shear.sample.seed=2"});
  // The record keeps the replicates; a sweep with one keeps the case names and the scene's seed.
  CHECK(interphase::cli::sweep_from_json(interphase::cli::sweep_json(s), "sweep.json").replicates == 3);
  interphase::cli::set_replicates(s, 1, "--replicates");
  const auto single = interphase::cli::sweep_runs(s);
  REQUIRE(single.size() == 2);
  CHECK(single[1].name == "rt_d50=2");
  CHECK(single[1].seed == 1);
  CHECK(single[1].overrides == std::vector<std::string>{"interface_shear.surface.rt_d50=2.0"});
  // With no varied key the runs are named by their seed alone.
  auto one = interphase::cli::load_sweep(dir.write("one.toml", "[sweep]\nbase = \"shear.toml\"\n"));
  interphase::cli::set_replicates(one, 2, "--replicates");
  CHECK(interphase::cli::sweep_runs(one)[1].name == "seed=2");
}

TEST_CASE("A sweep that varies the sample seed has its seeds as replicates and refuses more", "[cli][sweep][input]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const std::string seeds = R"([sweep]
base = "shear.toml"
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 2.0]
"interface_shear.sample.seed" = [4, 5, 6]
)";
  auto s = interphase::cli::load_sweep(dir.write("seeds.toml", seeds));
  const auto runs = interphase::cli::sweep_runs(s);
  REQUIRE(runs.size() == 6);
  CHECK(runs[1].name == "rt_d50=0.5,seed=5");
  CHECK(runs[1].ensemble == "rt_d50=0.5");
  CHECK(runs[1].replicate == 2);
  CHECK(runs[1].seed == 5);
  CHECK(runs[3].ensemble == "rt_d50=2");
  CHECK(runs[3].replicate == 1);
  CHECK(interphase::cli::ensemble_keys(s) == std::vector<std::string>{"interface_shear.surface.rt_d50"});
  CHECK_THROWS_WITH(interphase::cli::set_replicates(s, 2, "--replicates"),
                    Contains("--replicates: the sweep varies interface_shear.sample.seed itself"));
  CHECK_THAT(sweep_error(dir, seeds + "[sweep.replicates]\n"), Contains("sweep.replicates"));
  const std::string in_file =
      "[sweep]\nbase = \"shear.toml\"\nreplicates = 2\n[sweep.vary]\n"
      "\"interface_shear.sample.seed\" = [4, 5]\n";
  CHECK_THAT(sweep_error(dir, in_file),
             Contains("sweep.toml:3: sweep.replicates: the sweep varies interface_shear.sample.seed itself"));
  const std::string set =
      "[sweep]\nbase = \"shear.toml\"\nreplicates = 2\n[sweep.set]\n"
      "\"interface_shear.sample.seed\" = 4\n";
  CHECK_THAT(sweep_error(dir, set), Contains("sweep.toml:3: sweep.replicates: [sweep.set] gives "
                                             "interface_shear.sample.seed, which would make every replicate the same"));
  CHECK_THAT(sweep_error(dir, "[sweep]\nbase = \"shear.toml\"\nreplicates = 0\n"),
             Contains("sweep.toml:3: sweep.replicates: must be in [1, 100000], got 0"));
  auto plain = interphase::cli::load_sweep(dir.write("plain.toml", "[sweep]\nbase = \"shear.toml\"\n"));
  CHECK_THROWS_WITH(interphase::cli::set_replicates(plain, 0, "--replicates"),
                    Contains("--replicates: must be in [1, 100000], got 0"));
}

TEST_CASE("ensemble.csv gives each case's mean, sd and 95 % interval over its finished runs", "[cli][sweep]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  auto s = interphase::cli::load_sweep(dir.write("e.toml", R"([sweep]
base = "shear.toml"
replicates = 3
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 2.0]
)"));
  const auto& names = interphase::cli::sweep_metric_names();
  const auto at = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(names.begin(), names.end(), name) - names.begin());
  };
  const std::size_t peak = at("first_peak_stress_ratio"), band = at("band_thickness_profile_d50");
  REQUIRE(peak < names.size());
  REQUIRE(band < names.size());
  // rt_d50=0.5: peaks 0.50, 0.53, 0.56, a band in two of them; rt_d50=2: one run finished.
  const std::vector<double> peaks{0.50, 0.53, 0.56, 0.7, 0.0, 0.0};
  std::vector<interphase::cli::RunResult> results;
  for (const auto& run : interphase::cli::sweep_runs(s)) {
    interphase::cli::RunResult r{run, "finished", std::vector<std::optional<double>>(names.size())};
    const std::size_t i = results.size();
    if (i >= 4) r.status = "failed (exit 3)";
    if (r.finished()) r.metrics[peak] = peaks[i];
    if (i == 0 || i == 2) r.metrics[band] = 4.0 + static_cast<double>(i);
    results.push_back(r);
  }
  const auto ensembles = interphase::cli::ensembles_of(s, results);
  REQUIRE(ensembles.size() == 2);
  CHECK(ensembles[0].name == "rt_d50=0.5");
  CHECK(ensembles[0].finished == 3);
  const auto& p = ensembles[0].metrics[peak];
  CHECK(p.n == 3);
  CHECK_THAT(p.mean, Catch::Matchers::WithinRel(0.53, 1e-12));
  REQUIRE(p.sd);
  CHECK_THAT(*p.sd, Catch::Matchers::WithinRel(0.03, 1e-12));
  REQUIRE(p.ci95);
  CHECK_THAT(*p.ci95, Catch::Matchers::WithinRel(4.302652729749464 * 0.03 / std::sqrt(3.0), 1e-9));
  CHECK(ensembles[0].metrics[band].n == 2);
  CHECK(ensembles[1].finished == 1);
  CHECK(ensembles[1].metrics[peak].n == 1);
  CHECK_FALSE(ensembles[1].metrics[peak].sd);

  const std::string csv = interphase::cli::ensemble_csv(s, ensembles);
  CHECK(csv.rfind("case,interface_shear.surface.rt_d50,n,wall_seconds_mean,wall_seconds_sd,wall_seconds_ci95,"
                  "wall_seconds_n,",
                  0) == 0);
  CHECK_THAT(csv, Contains(",first_peak_stress_ratio_mean,first_peak_stress_ratio_sd,first_peak_stress_ratio_ci95,"
                           "first_peak_stress_ratio_n,"));
  CHECK_THAT(csv, Contains("\nrt_d50=0.5,0.5,3,"));
  CHECK_THAT(csv, Contains("\nrt_d50=2,2.0,1,"));
  CHECK_THAT(csv, Contains(",0.7,,,1,"));  // one value: a mean, no sd, no interval
  const std::string summary = interphase::cli::summary_csv(s, results);
  CHECK(summary.rfind("case,interface_shear.surface.rt_d50,replicate,seed,status,", 0) == 0);
  CHECK_THAT(summary, Contains("\n\"rt_d50=2,seed=2\",2.0,2,2,failed (exit 3),"));  // quoted: a comma
  CHECK(std::count(summary.begin(), summary.end(), '\n') == 7);
}

TEST_CASE("Each kind of bad sweep file is an InputError naming the file, line, key or case and the reason",
          "[cli][sweep][input]") {
  struct Bad {
    std::string what, sweep;
    std::vector<std::string> fragments;
  };
  const std::string head = "[sweep]\nbase = \"shear.toml\"\n";
  const auto c = GENERATE_REF(values<Bad>({
      {"no [sweep] table", "[vary]\nx = [1]\n", {"sweep.toml:1: vary: unknown table", "known top-level tables: sweep"}},
      {"no sweep table at all", "", {"sweep.toml: sweep: missing table [sweep]"}},
      {"a typo in [sweep]",
       head + "thread = 2\n",
       {"sweep.toml:3: sweep.thread: unknown key; did you mean \"threads\"?"}},
      {"no base", "[sweep]\nname = \"x\"\n", {"sweep.toml", "sweep.base: missing required key"}},
      {"a base that is not there",
       "[sweep]\nbase = \"nope.toml\"\n",
       {"case base", "nope.toml: cannot read the scene file: no such file"}},
      {"zero threads", head + "threads = 0\n", {"sweep.toml:3: sweep.threads: must be in [1, 4096], got 0"}},
      {"an empty list",
       head + "[sweep.vary]\n\"interface_shear.surface.rt_d50\" = []\n",
       {"sweep.toml:4: sweep.vary.interface_shear.surface.rt_d50: an empty list gives no cases"}},
      {"a single value to vary",
       head + "[sweep.vary]\n\"interface_shear.height\" = 0.01\n",
       {"sweep.toml:4: sweep.vary.interface_shear.height: expected a list of values or a range",
        "belongs in [sweep.set]"}},
      {"a list the scene rejects in [sweep.set]",
       head + "[sweep.set]\n\"interface_shear.height\" = [0.01]\n",
       {"case base", "interface_shear.height: expected a number, got array of 1 element"}},
      {"a table in a list",
       head + "[sweep.vary]\n\"interface_shear.height\" = [{a = 1}]\n",
       {"sweep.toml:4: sweep.vary.interface_shear.height[0]: expected a number, string, boolean or an array of them, "
        "got table"}},
      {"a range going down",
       head + "[sweep.vary]\n\"interface_shear.height\" = {from = 0.02, to = 0.01, step = 0.005}\n",
       {"sweep.toml:4: sweep.vary.interface_shear.height.to: must be >= from (0.02), got 0.01"}},
      {"a range with step and count",
       head + "[sweep.vary]\n\"interface_shear.height\" = {from = 0.01, to = 0.02, step = 0.005, count = 2}\n",
       {"sweep.vary.interface_shear.height.count: give either step or count, not both or neither"}},
      {"a range with a typo",
       head + "[sweep.vary]\n\"interface_shear.height\" = {from = 0.01, to = 0.02, stp = 0.005}\n",
       {"sweep.vary.interface_shear.height.stp: unknown key; did you mean \"step\"?"}},
      {"a key in both tables",
       head +
           "[sweep.set]\n\"interface_shear.height\" = 0.01\n[sweep.vary]\n\"interface_shear.height\" = [0.01, 0.02]\n",
       {"sweep.toml:6: sweep.vary.interface_shear.height: is also given in [sweep.set]"}},
      {"a value the scene rejects",
       head + "[sweep.vary]\n\"interface_shear.height\" = [0.01, -0.02]\n",
       {"sweep.toml:3: case height=-0.02: ",
        "shear.toml (--set interface_shear.height): interface_shear.height: must be positive, got -0.02"}},
      {"a key the scene does not know",
       head + "[sweep.vary]\n\"interface_shear.heigth\" = [0.01]\n",
       {"case heigth=0.01", "interface_shear.heigth: unknown key"}},
      {"two cases of one name",
       head + "[sweep.vary]\n\"interface_shear.surface.kind\" = [\"regular\", \"regular\"]\n",
       {"sweep.toml:3: sweep.vary: two cases would share the directory name \"kind=regular\""}},
      {"a TOML syntax error", head + "[sweep.vary\n", {"sweep.toml:3:", "TOML syntax error"}},
  }));
  const TempDir dir;
  const std::string message = sweep_error(dir, c.sweep);
  INFO(c.what << "\n  message: " << message);
  for (const auto& f : c.fragments) CHECK_THAT(message, Contains(f));
}

TEST_CASE("interphase sweep refuses bad options and a base scene that is not an interface shear test, writing nothing",
          "[cli][sweep][input]") {
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write(
      "sweep.toml", "[sweep]\nbase = \"shear.toml\"\n[sweep.vary]\n\"interface_shear.height\" = [0.008, 0.01]\n");
  const fs::path out = dir.path() / "out";
  for (const auto& [args, fragment] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"--case", "2"}, "--case: 2 is out of range: " + file.string() + " has 2 runs (0 to 1)"},
           {{"--stop-at", "-1"}, "--stop-at: must be a positive number, got -1"},
           {{"--jobs", "0"}, "--jobs"},
           {{"--emit", "pbs"}, "--emit"}}) {
    std::vector<std::string> argv{"sweep", file.string(), "--out", out.string()};
    argv.insert(argv.end(), args.begin(), args.end());
    const auto r = run_main(argv);
    INFO(r.err);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Contains(fragment));
    CHECK_FALSE(fs::exists(out));
  }
  dir.write("generic.toml", base);
  const fs::path generic = dir.write("generic-sweep.toml", "[sweep]\nbase = \"generic.toml\"\n");
  const auto r = run_main({"sweep", generic.string(), "--out", out.string()});
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("not an interface shear scene"));
  const auto none = run_main({"sweep", "--collect", out.string()});
  CHECK(none.status == 2);
  CHECK_THAT(none.err, Contains("sweep.json: no such file"));
}

TEST_CASE(
    "interphase sweep runs its cases two at a time, skips finished ones, resumes stopped ones and emits a Slurm array",
    "[cli][sweep][slow]") {
  ::setenv("INTERPHASE_PROGRAM", INTERPHASE_PROGRAM_PATH, 1);  // the cases run the real program, not this test
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("sweep.toml", R"([sweep]
name = "group-1"
title = "asperity height"
base = "shear.toml"
[sweep.vary]
"interface_shear.surface.rt_d50" = [0.5, 1.0]
)");
  const fs::path out = dir.path() / "out";
  const auto first = run_main({"sweep", file.string(), "--out", out.string(), "--jobs", "2", "--no-progress"});
  INFO(first.out << first.err);
  REQUIRE(first.status == 0);
  CHECK_THAT(first.out, Contains("2 cases in") && Contains("0 already finished, 2 to run, 2 at a time"));
  for (const char* name : {"rt_d50=0.5", "rt_d50=1"}) {
    const fs::path c = out / "cases" / name;
    CHECK(fs::exists(c / "summary.json"));
    CHECK(fs::exists(c / "bands.json"));
    CHECK_THAT(slurp(c / "status.json"), Contains("\"stage\":\"finished\""));
    CHECK_THAT(slurp(c / "run.log"), Contains("==== interphase sweep: case"));
  }
  const std::string summary = slurp(out / "summary.csv");
  CHECK(
      summary.rfind("case,interface_shear.surface.rt_d50,replicate,seed,status,wall_seconds,particles,porosity,rt_d50,"
                    "r_max_d50,rn,"
                    "first_peak_stress_ratio",
                    0) == 0);
  CHECK_THAT(summary, Contains("\nrt_d50=0.5,0.5,1,1,finished,") && Contains("\nrt_d50=1,1.0,1,1,finished,"));
  CHECK(std::count(summary.begin(), summary.end(), '\n') == 3);
  for (const char* fig : {"sweep_peak.png", "sweep_thickness.png"}) CHECK(fs::exists(out / "figures" / fig));

  // Again: nothing to do.
  const auto again = run_main({"sweep", file.string(), "--out", out.string(), "--no-progress", "--no-figures"});
  CHECK(again.status == 0);
  CHECK_THAT(again.out, Contains("2 already finished, 0 to run"));

  // Stopped at 0.1 mm, then continued from the checkpoints.
  const fs::path split = dir.path() / "split";
  const auto stopped = run_main({"sweep", file.string(), "--out", split.string(), "--jobs", "2", "--no-progress",
                                 "--no-figures", "--stop-at", "0.1"});
  INFO(stopped.out << stopped.err);
  REQUIRE(stopped.status == 0);
  CHECK_THAT(slurp(split / "summary.csv"), Contains(",stopped at 0.10 mm,"));
  const auto rest =
      run_main({"sweep", file.string(), "--out", split.string(), "--jobs", "2", "--no-progress", "--no-figures"});
  INFO(rest.out << rest.err);
  REQUIRE(rest.status == 0);
  CHECK_THAT(slurp(split / "cases" / "rt_d50=1" / "summary.json"), Contains("\"resumed\": true"));
  CHECK(slurp(split / "cases" / "rt_d50=1" / "series.csv") == slurp(out / "cases" / "rt_d50=1" / "series.csv"));

  // An edited sweep into the same directory is refused before anything runs.
  const fs::path edited = dir.write("edited.toml", slurp(file) + "[sweep.set]\n\"interface_shear.safety\" = 0.3\n");
  const auto refused = run_main({"sweep", edited.string(), "--out", out.string(), "--no-progress"});
  CHECK(refused.status == 2);
  CHECK_THAT(refused.err, Contains("the case directory holds a run of other settings"));

  // The Slurm job array: one task per case, each running `sweep --case $SLURM_ARRAY_TASK_ID`.
  const auto emitted = run_main({"sweep", file.string(), "--out", out.string(), "--emit", "slurm"});
  REQUIRE(emitted.status == 0);
  const std::string script = slurp(out / "slurm" / "sweep.sbatch");
  CHECK_THAT(script, Contains("#SBATCH --array=0-1\n") && Contains("--case \"$SLURM_ARRAY_TASK_ID\""));
  CHECK(slurp(out / "slurm" / "cases.csv") == "task,case,replicate,seed\n0,rt_d50=0.5,1,1\n1,rt_d50=1,1,1\n");
  const auto one = run_main({"sweep", file.string(), "--out", out.string(), "--case", "1", "--no-progress"});
  CHECK(one.status == 0);
  CHECK_THAT(one.out, Contains("1 already finished, 0 to run"));
  const auto collected = run_main({"sweep", "--collect", out.string(), "--no-figures"});
  CHECK(collected.status == 0);
  CHECK(slurp(out / "summary.csv") == summary);

  // The report over every sweep below a directory. Two sweeps of one name cannot both be in it.
  const auto twice = run_main({"sweep", "--report", dir.path().string()});
  CHECK(twice.status == 2);
  CHECK_THAT(twice.err, Contains("two sweeps named \"group-1\""));
  fs::remove_all(split);
  // With this sweep as group-1, R_t = 1 D50 is Simulation A on one grain sample: its findings
  // are there, each undecidable from one sample; the groups not run say how to run them.
  const auto report = run_main({"sweep", "--report", dir.path().string()});
  INFO(report.out << report.err);
  REQUIRE(report.status == 0);
  const std::string md = slurp(dir.path() / "REPRODUCTION.md");
  CHECK_THAT(md, Contains("| `group-1` | 2 of 2 | 1 |"));
  CHECK_THAT(md, Contains("Not run: `interphase sweep tools/scenes/sweeps/group-3.toml"));
  CHECK_THAT(md, Contains("## What was fitted and what is predicted") &&
                     Contains("| Simulation A: first peak stress ratio | fitted | 0.577 |"));
  CHECK_THAT(md, Contains("**Table 3.3**") && Contains("Why theta_R near 0 is forced for S2"));
  const auto findings = nlohmann::json::parse(slurp(dir.path() / "findings.json"));
  const auto& list = findings.at("findings");
  const auto peak = std::find_if(list.begin(), list.end(), [](const auto& f) { return f.at("id") == "peak_A"; });
  REQUIRE(peak != list.end());
  CHECK(peak->at("engine").at("n") == 1);
  CHECK(peak->at("engine").at("ci95").is_null());
  CHECK(peak->at("verdict").at("agreement") == "undecided");
  CHECK(peak->at("verdict").at("text") == "cannot be decided with 1 sample");
  CHECK(peak->at("role") == "fitted");
  const fs::path empty = dir.path() / "empty";
  fs::create_directories(empty);
  const auto nothing = run_main({"sweep", "--report", empty.string()});
  CHECK(nothing.status == 2);
  CHECK_THAT(nothing.err, Contains("holds no sweep"));
}

TEST_CASE("interphase sweep --replicates runs each case on several grain samples and writes their ensemble",
          "[cli][sweep][slow]") {
  ::setenv("INTERPHASE_PROGRAM", INTERPHASE_PROGRAM_PATH, 1);
  const TempDir dir;
  dir.write("shear.toml", tiny_shear());
  const fs::path file = dir.write("sweep.toml", "[sweep]\nbase = \"shear.toml\"\n");
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"sweep", file.string(), "--out", out.string(), "--jobs", "2", "--replicates", "2",
                           "--threads", "1", "--no-progress", "--no-figures"});
  INFO(r.out << r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("1 case x 2 grain samples in"));
  // Each run used its own seed, so the two samples differ.
  std::vector<double> peaks;
  for (const char* name : {"seed=1", "seed=2"}) {
    const auto summary = nlohmann::json::parse(slurp(out / "cases" / name / "summary.json"));
    peaks.push_back(summary.at("first_peak_stress_ratio").get<double>());
  }
  CHECK(peaks[0] != peaks[1]);
  const std::string summary = slurp(out / "summary.csv");
  CHECK_THAT(summary, Contains("\nseed=1,1,1,finished,") && Contains("\nseed=2,2,2,finished,"));
  // ensemble.csv: one row, n = 2, the mean of the two peaks and t(0.975, 1) |a - b| / 2 as the
  // interval's half-width (sd = |a - b| / sqrt 2, over sqrt 2).
  const std::string ensemble = slurp(out / "ensemble.csv");
  std::istringstream lines(ensemble);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  const auto cells = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    return out;
  };
  const auto h = cells(header), v = cells(row);
  REQUIRE(h.size() == v.size());
  const auto value = [&](const std::string& name) {
    const auto it = std::find(h.begin(), h.end(), name);
    REQUIRE(it != h.end());
    return v[static_cast<std::size_t>(it - h.begin())];
  };
  CHECK(value("case") == "base");
  CHECK(value("n") == "2");
  CHECK_THAT(std::stod(value("first_peak_stress_ratio_mean")),
             Catch::Matchers::WithinRel(0.5 * (peaks[0] + peaks[1]), 1e-14));
  CHECK_THAT(std::stod(value("first_peak_stress_ratio_ci95")),
             Catch::Matchers::WithinRel(12.706204736174698 * std::abs(peaks[0] - peaks[1]) / 2.0, 1e-9));
  // --collect reads the replicates from sweep.json.
  const auto collected = run_main({"sweep", "--collect", out.string(), "--no-figures"});
  CHECK(collected.status == 0);
  CHECK(slurp(out / "ensemble.csv") == ensemble);
}

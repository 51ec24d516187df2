// `interphase run`: the files of the contract for both kinds of scene, a rejected scene that
// leaves an earlier run alone, and stopping, resuming and surviving a kill.
#include <catch2/catch.hpp>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cli_support.hpp"

using namespace interphase::cli_testing;

TEST_CASE("interphase run writes the summary, series, trajectory and snapshots of the contract", "[cli][run]") {
  const TempDir dir;
  const fs::path file = dir.write(
      "scene.toml", edit(base, "steps = 100",
                         "steps = 100\n\n[output]\nevery = 25\nsnapshot_every = 50\ncontacts = true\nvtk = true"));
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--threads", "1"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string summary = slurp(out / "summary.json");
  for (const char* key :
       {"\"particles\": 2", "\"steps\": 100", "\"dt_s\"", "\"wall_seconds\"", "\"particle_steps_per_second\"",
        "\"dt_rayleigh_s\"", "\"dt_critical_at_working_force_s\"", "\"model\": \"hertz+viscous+mindlin+rolling:none\""})
    CHECK_THAT(summary, Contains(key));
  const std::string trajectory = slurp(out / "trajectory.csv");
  CHECK(trajectory.rfind("step,time,id,x,y,vx,vy,omega,rotation,fx,fy,torque\n", 0) == 0);
  CHECK(std::count(trajectory.begin(), trajectory.end(), '\n') == 1 + 5 * 2);  // steps 0, 25, 50, 75, 100
  const std::string series = slurp(out / "series.csv");
  CHECK(series.rfind(
            "step,time_s,kinetic_energy_j,elastic_energy_j,contacts,wall_contacts,max_overlap_ratio,wall_wall-0_fx_n",
            0) == 0);
  for (const char* snap : {"initial.csv", "step-50.csv", "step-100.csv", "final.csv"}) {
    INFO(snap);
    const std::string s = slurp(out / "snapshots" / snap);
    CHECK(s.rfind("id,x,y,radius,rotation,vx,vy,omega,fx,fy,torque,mass\n", 0) == 0);
    CHECK(std::count(s.begin(), s.end(), '\n') == 3);
    const std::string contacts = slurp(out / "snapshots" / fs::path(snap).replace_extension().concat("-contacts.csv"));
    CHECK(contacts.rfind("i,j,x,y,nx,ny,fn,ft,overlap,sliding\n", 0) == 0);
    for (const char* part : {"-particles.vtp", "-contacts.vtp", "-walls.vtp"})
      CHECK(fs::exists(out / "paraview" / fs::path(snap).replace_extension().concat(part)));
  }
  // The frames at steps 0, 50 and 100, three parts each: final.csv is step 100's state, written
  // but not listed twice.
  const std::string pvd = slurp(out / "paraview" / "run.pvd");
  CHECK(std::count(pvd.begin(), pvd.end(), '\n') == 5 + 3 * 3);
  CHECK_THAT(pvd, Contains("file=\"step-100-particles.vtp\"") && !Contains("final-particles"));
  for (const auto& entry : fs::recursive_directory_iterator(out))
    CHECK_THAT(entry.path().string(), !Contains(".tmp-"));  // no temporary file left behind
}

TEST_CASE("A rejected scene leaves the files of an earlier run in DIR untouched", "[cli][run]") {
  const TempDir dir;
  const fs::path out = dir.path() / "out";
  const fs::path good = dir.write("good.toml", base);
  REQUIRE(run_main({"run", good.string(), "--out", out.string(), "--no-progress"}).status == 0);
  const std::string before = slurp(out / "summary.json") + slurp(out / "trajectory.csv");
  const fs::path bad = dir.write("bad.toml", edit(base, "shear_modulus = 29.0e9", "shear_modulus = -1"));
  CHECK(run_main({"run", bad.string(), "--out", out.string()}).status == 2);
  CHECK(slurp(out / "summary.json") + slurp(out / "trajectory.csv") == before);
}

TEST_CASE("A listed packing that overlaps too deeply is refused, or run with a warning when it is meant to relax",
          "[cli][run]") {
  const TempDir dir;
  const fs::path out = dir.path() / "out";
  SECTION("two grains") {
    // Particles 1 (r = 0.5 mm) and 2 (r = 0.6 mm) 0.35 mm apart: an overlap of 1.5 radii of the smaller.
    const std::string deep = edit(base, "x = 0.002", "x = 0.00035");
    const auto refused = run_main({"run", dir.write("scene.toml", deep).string(), "--out", out.string()});
    CHECK(refused.status == 2);
    CHECK_THAT(refused.err, Contains("scene.toml: particles 1 and 2 overlap by 1.") &&
                                Contains("of the smaller radius at the start (limit "
                                         "initial_state.max_overlap_fraction = 0.1)") &&
                                Contains("initial_state.overlaps = \"warn\""));
    CHECK_FALSE(fs::exists(out));  // refused before anything is written
    const fs::path relax = dir.write("relax.toml", deep + "\n[initial_state]\noverlaps = \"warn\"\n");
    const auto warned = run_main({"run", relax.string(), "--out", out.string(), "--no-progress"});
    CHECK(warned.status != 2);
    CHECK_THAT(warned.err, Contains("warning: particles 1 and 2 overlap by 1.") &&
                               Contains("the packing relaxes as the run begins"));
    const fs::path loose = dir.write("loose.toml", deep + "\n[initial_state]\nmax_overlap_fraction = 2.0\n");
    const auto allowed = run_main({"run", loose.string(), "--out", out.string(), "--no-progress"});
    CHECK_THAT(allowed.err, !Contains("overlap by"));
  }
  SECTION("a grain and a wall") {
    // Particle 1 (r = 0.5 mm) 0.2 mm above the floor: 0.6 of its radius into it.
    const std::string deep = edit(base, "y = 0.001", "y = 0.0002");
    const auto refused = run_main({"run", dir.write("scene.toml", deep).string(), "--out", out.string()});
    CHECK(refused.status == 2);
    CHECK_THAT(refused.err, Contains("scene.toml: particle 1 overlaps wall 0 (wall-0) by 0.6"));
    CHECK_FALSE(fs::exists(out));
  }
}

TEST_CASE("A legal but degenerate scene (no particles, no walls) runs and reports sensibly", "[cli][run]") {
  const TempDir dir;
  const std::string empty = R"([[materials]]
name = "sand"
density = 2650.0
shear_modulus = 29.0e9
poisson = 0.3

[time]
steps = 10
)";
  const fs::path file = dir.write("empty.toml", empty);
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(slurp(out / "summary.json"), Contains("\"particles\": 0") && Contains("\"steps\": 10"));
}

TEST_CASE("interphase run of a small interface shear test writes the contract's files and keys", "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  const std::string summary = slurp(out / "summary.json");
  for (const char* key : {"\"particles\"", "\"steps\"", "\"dt_s\"", "\"wall_seconds\"", "\"particle_steps_per_second\"",
                          "\"peak_stress_ratio\"", "\"shear_displacement_at_peak_mm\"", "\"residual_stress_ratio\"",
                          "\"first_peak_stress_ratio\"", "\"shear_displacement_at_first_peak_mm\"",
                          "\"max_dilation_mm\"", "\"max_inertial_number\"", "\"porosity\"", "\"rn\": 1.0",
                          "\"first_peak_interior_stress_ratio\"", "\"residual_interior_stress_ratio\""})
    CHECK_THAT(summary, Contains(key));
  const std::string series = slurp(out / "series.csv");
  CHECK(series.rfind("step,time_s,shear_displacement_mm,normal_stress_kpa,shear_stress_kpa", 0) == 0);
  CHECK_THAT(series, Contains(",inertial_number,interior_stress_ratio\n"));
  CHECK(std::count(series.begin(), series.end(), '\n') >= 11);  // the start and every 0.02 mm
  const std::string columns = slurp(out / "columns.csv");
  CHECK(columns.rfind("snapshot_mm,column,id,x0_mm,y0_mm,x_mm,y_mm,ux_mm,uy_mm\n0.10,1,", 0) == 0);
  CHECK_THAT(columns, Contains("\n0.20,16,"));
  for (const char* snap : {"start.csv", "shear-0.10mm.csv", "shear-0.20mm.csv", "final.csv"}) {
    CHECK(fs::exists(out / "snapshots" / snap));
    // Every contact of the sample, the walls' among them (j < 0), beside each snapshot.
    const std::string contacts = slurp(out / "snapshots" / fs::path(snap).replace_extension().concat("-contacts.csv"));
    CHECK(contacts.rfind("i,j,x,y,nx,ny,fn,ft,overlap,sliding\n", 0) == 0);
    CHECK(std::count(contacts.begin(), contacts.end(), '\n') > 100);
    CHECK_THAT(contacts, Contains(",-1,") && Contains(",-2,"));
  }
  CHECK(fs::exists(out / "surface.csv"));
  CHECK_FALSE(fs::exists(out / "checkpoint.bin"));  // a finished run leaves none
  // The figures (tools/install-deps installs python3-matplotlib).
  for (const char* fig : {"stress_ratio_dilation.png", "columns.png", "column_profile.png", "force_chains-0.10mm.png",
                          "fields-0.20mm.png", "force_chains-final.png"})
    CHECK(fs::exists(out / "figures" / fig));
  // The animation (tools/install-deps installs ffmpeg): the scene's 5 frames, decoded by
  // ffprobe; the frames it was made from are gone.
  REQUIRE(fs::exists(out / "figures" / "shear.mp4"));
  CHECK_FALSE(fs::exists(out / "frames"));
  // The frames ffprobe decodes from a run's animation, as it prints their count.
  const auto decoded_frames = [&](const fs::path& run) {
    const fs::path probe = dir.path() / "probe.txt";
    const std::string command =
        "ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames -of csv=p=0 '" +
        (run / "figures" / "shear.mp4").string() + "' > '" + probe.string() + "'";
    REQUIRE(std::system(command.c_str()) == 0);
    return slurp(probe);
  };
  CHECK(decoded_frames(out) == "5\n");

  // Stopped at 0.1 mm and resumed on another thread count: the same outputs, to the byte.
  const fs::path split = dir.path() / "split";
  const auto stopped =
      run_main({"run", file.string(), "--out", split.string(), "--no-progress", "--no-figures", "--stop-at", "0.1"});
  INFO(stopped.err);
  REQUIRE(stopped.status == 0);
  CHECK(fs::exists(split / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(split / "summary.json"));
  CHECK_THAT(stopped.err, Contains("interphase run --resume"));
  const auto resumed = run_main({"run", "--resume", split.string(), "--no-progress", "--no-figures", "--threads", "1"});
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK(slurp(split / "series.csv") == series);
  CHECK(slurp(split / "columns.csv") == columns);
  for (const char* snap :
       {"start.csv", "shear-0.10mm.csv", "shear-0.20mm.csv", "final.csv", "start-contacts.csv",
        "shear-0.10mm-contacts.csv", "final-contacts.csv", "shear-0.10mm-fields.csv", "final-fields.vti"})
    CHECK(slurp(split / "snapshots" / snap) == slurp(out / "snapshots" / snap));
  // ParaView's series too: the frames of the first session listed again, the rest written.
  for (const char* file : {"run.pvd", "start-particles.vtp", "shear-0.20mm-contacts.vtp", "final-walls.vtp"})
    CHECK(slurp(split / "paraview" / file) == slurp(out / "paraview" / file));
  const std::string pvd = slurp(out / "paraview" / "run.pvd");
  CHECK(std::count(pvd.begin(), pvd.end(), '\n') == 5 + 4 * 4);  // start, 0.10, 0.20 and final mm, four parts each
  CHECK_THAT(slurp(split / "summary.json"), Contains("\"resumed\": true"));
  // With figures, stopped at 0.04 mm, between the frames at 0 and 0.05 mm: the resumed session
  // writes the frame due before its first row, and the animation has all 5.
  const fs::path framed = dir.path() / "framed";
  REQUIRE(run_main({"run", file.string(), "--out", framed.string(), "--no-progress", "--stop-at", "0.04"}).status == 0);
  REQUIRE(run_main({"run", "--resume", framed.string(), "--no-progress"}).status == 0);
  CHECK(decoded_frames(framed) == "5\n");
  // A finished run has nothing to resume; a changed scene refuses to resume.
  const auto again = run_main({"run", "--resume", split.string(), "--no-progress"});
  CHECK(again.status == 2);
  CHECK_THAT(again.err, Contains("nothing to resume"));
  const fs::path changed = dir.path() / "changed";
  REQUIRE(
      run_main({"run", file.string(), "--out", changed.string(), "--no-progress", "--no-figures", "--stop-at", "0.05"})
          .status == 0);
  dir.write("shear.toml", slurp(file) + "\n# edited\n");
  const auto refused = run_main({"run", "--resume", changed.string(), "--no-progress"});
  CHECK(refused.status == 2);
  CHECK_THAT(refused.err, Contains("has changed since the run began"));
}

TEST_CASE("A fork of a checkpoint continues it in a new directory with another time step, skin or end", "[cli][run]") {
  TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  const fs::path whole = dir.path() / "whole", split = dir.path() / "split";
  for (const auto& [out, stop] : {std::pair{whole, ""}, std::pair{split, "0.1"}}) {
    std::vector<std::string> args{"run",           file.string(),  "--out",     out.string(),
                                  "--no-progress", "--no-figures", "--threads", "1"};
    if (*stop) args.insert(args.end(), {"--stop-at", stop});
    REQUIRE(run_main(args).status == 0);
  }
  const auto fork = [&](const char* name, std::vector<std::string> sets) {
    std::vector<std::string> args{
        "run",           "--resume",     split.string(), "--out", (dir.path() / name).string(),
        "--no-progress", "--no-figures", "--threads",    "1"};
    for (auto& s : sets) args.insert(args.end(), {"--set", std::move(s)});
    return run_main(args);
  };
  // The settings it had: the uninterrupted run, to the byte, and the forked run untouched.
  const auto same = fork("same", {"interface_shear.safety=0.4", "interface_shear.skin_d50=0.1"});
  INFO(same.err);
  REQUIRE(same.status == 0);
  const fs::path s = dir.path() / "same";
  CHECK(slurp(s / "series.csv") == slurp(whole / "series.csv"));
  CHECK(slurp(s / "snapshots" / "final.csv") == slurp(whole / "snapshots" / "final.csv"));
  CHECK(fs::exists(split / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(split / "summary.json"));
  // Half the time step and an earlier end: the step halves, and the fork says where it began.
  const auto half = fork("half", {"interface_shear.safety=0.2", "interface_shear.shear_displacement=0.00015"});
  INFO(half.err);
  REQUIRE(half.status == 0);
  const auto h = nlohmann::json::parse(slurp(dir.path() / "half" / "summary.json"));
  const auto w = nlohmann::json::parse(slurp(whole / "summary.json"));
  CHECK(h.at("dt_s").get<double>() == 0.5 * w.at("dt_s").get<double>());
  CHECK(h.at("forked_from").at("run") == split.string());
  CHECK_THAT(h.at("forked_from").at("at_mm").get<double>(), Catch::Matchers::WithinAbs(0.1, 0.01));
  CHECK(fs::exists(dir.path() / "half" / "snapshots" / "shear-0.10mm.csv"));
  CHECK_FALSE(fs::exists(dir.path() / "half" / "snapshots" / "shear-0.20mm.csv"));
  // Refused, with exit status 2 and no directory: another key, an end behind, a used directory.
  const auto key = fork("key", {"interface_shear.normal_stress=1e5"});
  CHECK(key.status == 2);
  CHECK_THAT(key.err, Contains("a fork may change only interface_shear.safety"));
  CHECK_FALSE(fs::exists(dir.path() / "key"));
  const auto behind = fork("behind", {"interface_shear.shear_displacement=0.00005"});
  CHECK(behind.status == 2);
  CHECK_THAT(behind.err, Contains("is not beyond the checkpoint's 0.10 mm"));
  CHECK_FALSE(fs::exists(dir.path() / "behind"));
  const auto used = fork("same", {"interface_shear.safety=0.3"});
  CHECK(used.status == 2);
  CHECK_THAT(used.err, Contains("exists and is not empty"));
  const auto no_out = run_main({"run", "--resume", split.string(), "--set", "interface_shear.safety=0.3"});
  CHECK(no_out.status == 2);
  CHECK_THAT(no_out.err, Contains("--set needs --out NEW"));
}

extern char** environ;

TEST_CASE(
    "An interface shear run killed with SIGKILL mid-shear resumes to the same outputs, to the byte; a truncated "
    "checkpoint is refused",
    "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  // A checkpoint every 0.06 s, and a shear slow enough (about 4 s of wall time) to be killed in.
  const std::string often = "interface_shear.checkpoint_minutes=0.001", slow = "interface_shear.shear_velocity=0.001";
  const fs::path whole = dir.path() / "whole";
  REQUIRE(run_main({"run", file.string(), "--out", whole.string(), "--no-progress", "--no-figures", "--set", often,
                    "--set", slow})
              .status == 0);

  // The same run as a process of its own, killed (no chance to clean up) while it is shearing,
  // after it has rewritten its checkpoint a few times since preparation ended.
  const fs::path killed = dir.path() / "killed";
  std::vector<std::string> argv{INTERPHASE_PROGRAM_PATH,
                                "run",
                                file.string(),
                                "--out",
                                killed.string(),
                                "--no-progress",
                                "--no-figures",
                                "--set",
                                often,
                                "--set",
                                slow,
                                "--status-file",
                                (killed / "status.json").string()};
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = 0;
  REQUIRE(posix_spawn(&pid, argv[0].c_str(), nullptr, nullptr, args.data(), environ) == 0);
  bool shearing = false;
  for (int i = 0; i < 6000 && !shearing; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
    std::ifstream status(killed / "status.json");
    std::string text((std::istreambuf_iterator<char>(status)), std::istreambuf_iterator<char>());
    shearing = text.find("\"shearing\"") != std::string::npos;
  }
  REQUIRE(shearing);
  std::this_thread::sleep_for(std::chrono::milliseconds(1000));  // a quarter into the shear, many checkpoints on
  ::kill(pid, SIGKILL);
  int wait_status = 0;
  REQUIRE(::waitpid(pid, &wait_status, 0) == pid);
  REQUIRE(WIFSIGNALED(wait_status));
  REQUIRE(fs::exists(killed / "checkpoint.bin"));
  CHECK_FALSE(fs::exists(killed / "summary.json"));
  // Killed part way: the rows written at its last checkpoint are fewer than the whole run's.
  CHECK(slurp(killed / "series.csv").size() < slurp(whole / "series.csv").size());

  // A truncated copy is refused, naming the file; the checkpoint itself is untouched.
  const fs::path cut = dir.path() / "cut";
  fs::create_directories(cut);
  const std::string bytes = slurp(killed / "checkpoint.bin");
  std::ofstream(cut / "checkpoint.bin", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  const auto truncated = run_main({"run", "--resume", cut.string(), "--no-progress"});
  CHECK(truncated.status == 2);
  CHECK_THAT(truncated.err, Contains((cut / "checkpoint.bin").string()));

  const auto resumed = run_main({"run", "--resume", killed.string(), "--no-progress", "--no-figures"});
  INFO(resumed.err);
  REQUIRE(resumed.status == 0);
  CHECK(slurp(killed / "series.csv") == slurp(whole / "series.csv"));
  CHECK(slurp(killed / "columns.csv") == slurp(whole / "columns.csv"));
  for (const char* snap : {"start.csv", "shear-0.10mm.csv", "shear-0.20mm.csv", "final.csv"})
    CHECK(slurp(killed / "snapshots" / snap) == slurp(whole / "snapshots" / snap));
}

TEST_CASE("A surface with its tips level with the dead zones cuts below them, and the run fills its valleys",
          "[cli][run][slow]") {
  const TempDir dir;
  const fs::path file = dir.write("shear.toml", tiny_shear());
  const fs::path out = dir.path() / "out";
  const auto r = run_main({"run", file.string(), "--out", out.string(), "--no-progress", "--no-figures", "--set",
                           "interface_shear.surface.datum=\"tips\"", "--set", "interface_shear.surface.rt_d50=1.0"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  // surface.csv: x_m,y_m from the tips at 0 down to valleys one D50 below.
  std::istringstream surface(slurp(out / "surface.csv"));
  std::string line;
  std::getline(surface, line);
  double top = -1.0, bottom = 1.0;
  while (std::getline(surface, line)) {
    const double y = std::stod(line.substr(line.find(',') + 1));
    top = std::max(top, y), bottom = std::min(bottom, y);
  }
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  const double d50 = summary.at("d50_m").get<double>();
  CHECK_THAT(top, Catch::Matchers::WithinAbs(0.0, 1e-15));
  CHECK_THAT(bottom, Catch::Matchers::WithinRel(-d50, 1e-9));
  // Grains sit in the valleys, below the dead zones' level.
  std::istringstream start(slurp(out / "snapshots" / "start.csv"));
  std::getline(start, line);
  std::size_t below = 0;
  while (std::getline(start, line)) {
    std::stringstream cells(line);
    std::string id, x, y;
    std::getline(cells, id, ',');
    std::getline(cells, x, ',');
    std::getline(cells, y, ',');
    below += std::stod(y) < 0.0;
  }
  CHECK(below > 0);
  CHECK(summary.at("first_peak_interior_stress_ratio").is_number());
}

// See sweep_command.hpp.
#include "sweep_command.hpp"
#include <algorithm>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "figures.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/snapshot.hpp"
#include "json_file.hpp"
#include "option_number.hpp"
#include "progress.hpp"
#include "reproduction_report.hpp"
#include "run_layout.hpp"
#include "run_status.hpp"
#include "shell_quote.hpp"
#include "stop_request.hpp"
#include "sweep_file.hpp"
#include "sweep_tables.hpp"

extern char** environ;

namespace interphase::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int exit_internal = 1;
constexpr int exit_unstable = 3;
constexpr int exit_interrupted = 130;

/// The program each case runs: $INTERPHASE_PROGRAM, else this one.
fs::path program_path() {
  if (const char* env = std::getenv("INTERPHASE_PROGRAM"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find this program (/proc/self/exe): set INTERPHASE_PROGRAM");
  return exe;
}

/// A JSON file a run writes (null until it has).
json read_json(const fs::path& file) { return try_read_json_file<json>(file); }

/// What the case directory was started with (case.json), so that a rerun of an edited sweep
/// into the same DIR cannot mix the runs of two settings.
json case_record(const Sweep& sweep, const SweepRun& run) {
  return {{"sweep", sweep.name}, {"base", sweep.base.string()}, {"overrides", run.overrides}};
}

void check_case_directories(const Sweep& sweep, const std::vector<SweepRun>& runs, const fs::path& out) {
  for (const auto& run : runs) {
    const fs::path record = run_dir(out, run) / "case.json";
    if (!fs::exists(record)) continue;
    const json was = read_json(record);
    if (was != case_record(sweep, run))
      throw InputError(record.string() +
                       ": the case directory holds a run of other settings (base scene or overrides) than " +
                       sweep.file.string() + " gives for case " + run.name + "; use another --out or remove it");
  }
}

/// A case running as a child process.
struct Running {
  std::size_t index;
  pid_t pid;
  std::chrono::steady_clock::time_point started;
};

/// Starts `interphase run` for run `index` (fresh, or --resume from its checkpoint), its output
/// appended to run.log.
Running launch(const Sweep& sweep, const std::vector<SweepRun>& runs, std::size_t index, const fs::path& out,
               int threads, const std::string& stop_at, bool figures) {
  const SweepRun& k = runs[index];
  const fs::path dir = run_dir(out, k);
  fs::create_directories(dir);
  io::write_file_atomically(dir / "case.json", case_record(sweep, k).dump(2) + "\n");
  std::error_code ignored;
  fs::remove(dir / "failed.json", ignored);
  const std::string program = program_path().string();
  std::vector<std::string> argv{program, "run"};
  if (state_of(dir) == RunState::interrupted) {
    argv.insert(argv.end(), {"--resume", dir.string()});
  } else {
    argv.insert(argv.end(), {sweep.base.string(), "--out", dir.string()});
    // A case draws its figures but no animation (a minute a case), unless its keys ask for one.
    if (std::none_of(k.overrides.begin(), k.overrides.end(),
                     [](const std::string& o) { return o.starts_with("interface_shear.frames="); }))
      argv.insert(argv.end(), {"--set", "interface_shear.frames=0"});
    for (const auto& o : k.overrides) argv.insert(argv.end(), {"--set", o});
  }
  argv.insert(argv.end(),
              {"--threads", std::to_string(threads), "--no-progress", "--status-file", (dir / "status.json").string()});
  if (!stop_at.empty()) argv.insert(argv.end(), {"--stop-at", stop_at});
  if (!figures) argv.push_back("--no-figures");

  {
    std::ofstream log(dir / "run.log", std::ios::app);
    log << "==== interphase sweep: case " << k.name << ":";
    for (const auto& a : argv) log << ' ' << shell_quote(a);
    log << "\n";
  }
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_addopen(&files, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&files, 1, (dir / "run.log").c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
  posix_spawn_file_actions_adddup2(&files, 1, 2);
  std::vector<char*> args;
  for (auto& a : argv) args.push_back(a.data());
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, program.c_str(), &files, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&files);
  if (rc != 0) throw std::runtime_error("cannot start " + program + ": " + std::strerror(rc));
  return {index, pid, std::chrono::steady_clock::now()};
}

/// The exit status of a finished child (128 + signal for one killed by a signal).
int exit_status_of(int wait_status) {
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return exit_internal;
}

/// The last lines of a log, for a failure report.
std::string tail_of(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) out += all[i] + "\n";
  return out;
}

/// "rt_d50=1 (2.10 of 6.30 mm)" for the progress line, and the fraction of the case done by
/// shear displacement (preparation counts as none), from the status its run last wrote.
struct CaseProgress {
  std::string note;
  double fraction = 0.0;
};
CaseProgress progress_of(const std::vector<SweepRun>& runs, const fs::path& out, const Running& r) {
  const SweepRun& k = runs[r.index];
  const auto s = read_run_status(run_dir(out, k) / "status.json");
  if (!s || s->stage == "preparing" || !(s->of_mm > 0.0)) return {k.name + " (preparing)", 0.0};
  return {k.name + " (" + mm_label(s->shear_mm) + " of " + mm_label(s->of_mm) + " mm)",
          std::min(1.0, s->shear_mm / s->of_mm)};
}

// ---- summary.csv, ensemble.csv -------------------------------------------------------------

/// summary.csv, ensemble.csv and, unless told not to, the sweep's figures.
void collect(const Sweep& sweep, const fs::path& out, bool figures, std::ostream& report) {
  (void)write_sweep_tables(sweep, out);
  report << "wrote " << (out / "summary.csv").string() << " and " << (out / "ensemble.csv").string() << "\n";
  if (figures) run_plot_script("sweep.py", out, report);
}

Sweep read_recorded_sweep(const fs::path& out) {
  const fs::path record = out / "sweep.json";
  if (!fs::exists(record))
    throw InputError(record.string() + ": no such file; is " + out.string() + " the --out of a sweep?");
  const json j = read_json(record);
  if (!j.is_object()) throw InputError(record.string() + ": not valid JSON");
  return sweep_from_json(j, record.string());
}

// ---- Slurm ---------------------------------------------------------------------------------

void emit_slurm(const Sweep& sweep, const std::vector<SweepRun>& runs, const fs::path& out, int threads,
                const std::string& stop_at, std::ostream& report) {
  const fs::path dir = fs::absolute(out);
  const fs::path slurm = dir / "slurm";
  fs::create_directories(slurm);
  std::ostringstream s;
  s << "#!/bin/bash\n"
    << "# Written by interphase sweep --emit slurm: one array task per run of " << sweep.file.string() << ".\n"
    << "# Submit with: sbatch " << (slurm / "sweep.sbatch").string() << "\n"
    << "# Afterwards: interphase sweep --collect " << dir.string() << "\n"
    << "#SBATCH --job-name=" << sweep.name << "\n"
    << "#SBATCH --array=0-" << runs.size() - 1 << "\n"
    << "#SBATCH --cpus-per-task=" << threads << "\n"
    << "#SBATCH --ntasks=1\n"
    << "#SBATCH --output=" << (slurm / "%A_%a.out").string() << "\n";
  if (!sweep.slurm.partition.empty()) s << "#SBATCH --partition=" << sweep.slurm.partition << "\n";
  if (!sweep.slurm.time.empty()) s << "#SBATCH --time=" << sweep.slurm.time << "\n";
  if (!sweep.slurm.account.empty()) s << "#SBATCH --account=" << sweep.slurm.account << "\n";
  for (const auto& d : sweep.slurm.directives) s << "#SBATCH " << d << "\n";
  s << "set -euo pipefail\n"
    << "exec " << shell_quote(program_path().string()) << " sweep " << shell_quote(sweep.file.string()) << " --out "
    << shell_quote(dir.string()) << " --replicates " << sweep.replicates
    << " --case \"$SLURM_ARRAY_TASK_ID\" --threads \"${SLURM_CPUS_PER_TASK:-" << threads << "}\" --no-progress"
    << (stop_at.empty() ? "" : " --stop-at " + shell_quote(stop_at)) << "\n";
  std::string cases;
  for (std::size_t i = 0; i < runs.size(); ++i)
    cases += std::to_string(i) + "," + csv_field(runs[i].name) + "," + std::to_string(runs[i].replicate) + "," +
             std::to_string(runs[i].seed) + "\n";
  io::write_file_atomically(slurm / "cases.csv", "task,case,replicate,seed\n" + cases);
  io::write_file_atomically(slurm / "sweep.sbatch", s.str());
  fs::permissions(slurm / "sweep.sbatch", fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  report << "wrote " << (slurm / "sweep.sbatch").string() << " (" << runs.size() << " array tasks, " << threads
         << (threads == 1 ? " CPU" : " CPUs") << " each) and " << (slurm / "cases.csv").string() << "\n"
         << "submit with: sbatch " << (slurm / "sweep.sbatch").string() << "\n"
         << "then gather the results with: interphase sweep --collect " << dir.string() << "\n";
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, SweepArgs& args) {
  CLI::App* sweep =
      app.add_subcommand("sweep", "Run the cases of a sweep file (a parametric study), N at a time, resumable");
  CLI::Option* file = sweep->add_option("SWEEP", args.sweep_file, "The sweep file (TOML)");
  CLI::Option* collect =
      sweep->add_option("--collect", args.collect, "Gather the results of the sweep in DIR (summary.csv, figures)")
          ->type_name("DIR");
  CLI::Option* report =
      sweep->add_option("--report", args.report, "Write DIR/REPRODUCTION.md from the sweeps in DIR's subdirectories")
          ->type_name("DIR");
  file->excludes(collect);
  file->excludes(report);
  collect->excludes(report);
  sweep->add_option("--out", args.out_dir, "Output directory (cases in DIR/cases/NAME/)")->capture_default_str();
  sweep->add_option("--jobs", args.jobs, "Cases run at once")->check(CLI::Range(1, 4096))->capture_default_str();
  sweep->add_option("--threads", args.threads, "Threads per case (default: the sweep file's threads, else 1)")
      ->check(CLI::Range(1, 4096));
  sweep->add_option("--stop-at", args.stop_at, "Stop every case at this shear displacement (mm), with a checkpoint")
      ->type_name("MM");
  sweep
      ->add_option("--replicates", args.replicates,
                   "Grain samples per case, seeds 1..N (default: the sweep file's replicates, else 1)")
      ->check(CLI::Range(1, 100000));
  sweep
      ->add_option("--case", args.case_index,
                   "Run only run I (0-based, as $SLURM_ARRAY_TASK_ID; a case's replicates are consecutive) and "
                   "return its exit status")
      ->check(CLI::NonNegativeNumber);
  sweep
      ->add_option("--emit", args.emit, "Write a job script instead of running: slurm (a job array, one task per case)")
      ->check(CLI::IsMember({"slurm"}));
  sweep->add_flag("--no-progress", args.no_progress, "Do not print a progress line on stderr");
  sweep->add_flag("--no-figures", args.no_figures, "Draw no figures (the cases' or the sweep's)");
  return sweep;
}

int run_sweep(const SweepArgs& args, std::ostream& out) {
  if (!args.collect.empty()) {
    const fs::path dir = args.collect;
    collect(read_recorded_sweep(dir), dir, !args.no_figures, out);
    return 0;
  }
  if (!args.report.empty()) return write_reproduction_report(args.report, out) == 0 ? 0 : exit_internal;
  if (args.sweep_file.empty()) throw InputError("sweep: a SWEEP file, --collect DIR or --report DIR is required");
  std::string stop_at;
  if (!args.stop_at.empty())
    stop_at = std::to_string(positive_option_number("--stop-at", args.stop_at, "a shear displacement in mm"));
  Sweep sweep = load_sweep(args.sweep_file);
  if (args.replicates > 0) set_replicates(sweep, args.replicates, "--replicates");
  const std::vector<SweepRun> runs = sweep_runs(sweep);
  const int threads = args.threads > 0 ? args.threads : sweep.threads;
  if (args.case_index >= 0 && static_cast<std::size_t>(args.case_index) >= runs.size())
    throw InputError("--case: " + std::to_string(args.case_index) + " is out of range: " + args.sweep_file + " has " +
                     std::to_string(runs.size()) + " runs (0 to " + std::to_string(runs.size() - 1) + ")");
  const fs::path dir = args.out_dir;
  check_case_directories(sweep, runs, dir);
  fs::create_directories(dir / "cases");
  io::write_file_atomically(dir / "sweep.json", sweep_json(sweep).dump(2) + "\n");
  if (args.emit == "slurm") {
    emit_slurm(sweep, runs, dir, threads, stop_at, out);
    return 0;
  }

  // The queue: every run not yet finished (or the one asked for).
  std::vector<std::size_t> queue;
  std::size_t already = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (args.case_index >= 0 && i != static_cast<std::size_t>(args.case_index)) continue;
    if (state_of(run_dir(dir, runs[i])) == RunState::finished && !fs::exists(run_dir(dir, runs[i]) / "failed.json"))
      ++already;
    else
      queue.push_back(i);
  }
  const std::string replicates =
      sweep.replicates == 1 ? "" : " x " + std::to_string(sweep.replicates) + " grain samples";
  out << "sweep " << sweep.name << ": " << sweep.cases.size() << (sweep.cases.size() == 1 ? " case" : " cases")
      << replicates << " in " << (dir / "cases").string() << ", " << already << " already finished, " << queue.size()
      << " to run, " << args.jobs << " at a time, " << threads << (threads == 1 ? " thread" : " threads") << " each\n"
      << std::flush;

  const StopRequest interrupt;
  std::vector<Running> running;
  std::map<std::size_t, int> exits;
  Progress progress(!args.no_progress, 1);
  std::size_t next = 0, done = 0;
  const double total = static_cast<double>(queue.size());
  const bool figures = !args.no_figures;
  bool forwarded = false;
  while (next < queue.size() || !running.empty()) {
    while (!interrupt.requested() && next < queue.size() && running.size() < static_cast<std::size_t>(args.jobs))
      running.push_back(launch(sweep, runs, queue[next++], dir, threads, stop_at, figures));
    if (interrupt.requested() && !forwarded) {
      for (const auto& r : running) ::kill(r.pid, SIGTERM);  // each writes its checkpoint and stops
      forwarded = true;
      next = queue.size();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      if (::waitpid(it->pid, &status, WNOHANG) != it->pid) {
        ++it;
        continue;
      }
      const int code = exit_status_of(status);
      const SweepRun& k = runs[it->index];
      const fs::path cdir = run_dir(dir, k);
      exits[it->index] = code;
      ++done;
      const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - it->started).count();
      if (code != 0 && code != exit_interrupted) {
        io::write_file_atomically(cdir / "failed.json",
                                  json{{"exit_status", code}, {"log", (cdir / "run.log").string()}}.dump(2) + "\n");
        progress.finish();
        std::cerr << "interphase: sweep: case " << k.name << " failed (exit status " << code << ") after "
                  << static_cast<long>(seconds) << " s; the end of " << (cdir / "run.log").string() << ":\n"
                  << tail_of(cdir / "run.log", 8);
      } else {
        out << "case " << k.name << ": " << status_of_run(cdir) << " (" << static_cast<long>(seconds) << " s)\n"
            << std::flush;
      }
      it = running.erase(it);
    }
    double fraction = static_cast<double>(done);
    std::string notes;
    for (const auto& r : running) {
      const CaseProgress p = progress_of(runs, dir, r);
      fraction += p.fraction;
      notes += " " + p.note;
    }
    progress.report(total > 0.0 ? fraction / total : 1.0, [&] {
      return std::to_string(done) + " of " + std::to_string(queue.size()) + " runs done" +
             (notes.empty() ? "" : ", running:" + notes);
    });
  }
  progress.finish();

  int worst = 0;
  for (const auto& [index, code] : exits)
    if (code != 0 && code != exit_interrupted)
      worst = code == exit_unstable || worst == exit_unstable ? exit_unstable : exit_internal;
  if (args.case_index >= 0)
    return interrupt.requested() ? exit_interrupted : (exits.empty() ? 0 : exits.begin()->second);
  collect(sweep, dir, figures, out);
  if (interrupt.requested()) {
    std::cerr << "interphase: sweep interrupted; the running cases wrote checkpoints. Continue with the same command: "
                 "interphase sweep "
              << args.sweep_file << " --out " << dir.string() << "\n";
    return exit_interrupted;
  }
  return worst;
}

}  // namespace interphase::cli

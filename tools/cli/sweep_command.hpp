// The `interphase sweep` command: the cases of a sweep file (sweep_file.hpp) as independent
// `interphase run` processes, N at a time, resumable; a Slurm job array for clusters; and the
// collected results (summary.csv and figures).
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>

namespace interphase::cli {

/// The command's options as typed; run_sweep checks them.
struct SweepArgs {
  std::string sweep_file;
  std::string out_dir = "sweep";
  int jobs = 1;
  int threads = 0;      ///< per case; 0: the sweep file's `threads`
  int replicates = 0;   ///< grain samples per case; 0: the sweep file's `replicates`
  std::string stop_at;  ///< mm: stop every case there (with a checkpoint); empty: run to the end
  int case_index = -1;  ///< run this case only (0-based, as SLURM_ARRAY_TASK_ID)
  std::string emit;     ///< "slurm": write the job-array script instead of running
  std::string collect;  ///< DIR: gather the results of a sweep run elsewhere
  std::string report;   ///< DIR: REPRODUCTION.md from the sweeps in DIR's subdirectories
  bool no_progress = false, no_figures = false;
};

/// Adds `sweep SWEEP.toml [--out DIR] [--jobs N] [--threads T] [--replicates N] [--stop-at MM] [--case I]
/// [--emit slurm] [--no-progress] [--no-figures]`, `sweep --collect DIR` and `sweep --report DIR`
/// (every sweep in DIR's subdirectories collected, then DIR/findings.json and DIR/REPRODUCTION.md:
/// the paper's findings beside the engine's, reproduction_report.hpp).
CLI::App* add_sweep_command(CLI::App& app, SweepArgs& args);

/// Runs the sweep. Each run (a case on one grain sample: sweep_runs) runs in DIR/cases/NAME/
/// (`interphase run` with its --set overrides, its output in run.log, its progress in
/// status.json), `jobs` at a time; a run already finished is skipped, one with a checkpoint is
/// resumed, one that failed is retried. DIR/sweep.json records the cases; a run directory that
/// holds a run of other overrides is refused before anything starts. Then DIR/summary.csv (one
/// row per run), DIR/ensemble.csv (one row per case, sweep_tables.hpp) and, unless
/// --no-figures, DIR/figures/sweep-*.png. SIGINT/SIGTERM stop the running cases at their next
/// checkpoint (exit status 130; running the sweep again continues). Returns 0 when every
/// case finished (or stopped at --stop-at), 3 if a case was unstable, 1 if one failed
/// otherwise. Throws InputError for bad input, before any case starts.
int run_sweep(const SweepArgs& args, std::ostream& out);

}  // namespace interphase::cli

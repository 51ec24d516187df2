// The tables a sweep's runs leave: DIR/summary.csv (one row per run) and DIR/ensemble.csv (one
// row per case: the mean, sd and 95 % interval of each metric over its grain samples), read
// from what each run wrote in its directory (summary.json, bands.json).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "interphase/core/analysis/ensemble_statistics.hpp"
#include "sweep_file.hpp"

namespace interphase::cli {

/// The directory of one run of a sweep in DIR.
std::filesystem::path run_dir(const std::filesystem::path& out, const SweepRun& run);

/// Where a run stands, from the files it leaves: a checkpoint (stopped or killed), a summary
/// (finished), or neither.
enum class RunState { fresh, interrupted, finished };
RunState state_of(const std::filesystem::path& dir);

/// "finished", "stopped at 2.00 mm", "running", "failed (exit 3)", "incomplete" or "not run".
std::string status_of_run(const std::filesystem::path& dir);

/// The names of the metrics summary.csv gives for each run, in its column order.
const std::vector<std::string>& sweep_metric_names();

/// What one run gave: its status and, once finished, each metric (in sweep_metric_names'
/// order; none where the run did not find it, as a band on a smooth surface).
struct RunResult {
  SweepRun run;
  std::string status;
  std::vector<std::optional<double>> metrics;
  bool finished() const { return status == "finished"; }
};

/// Every run's result, read from its directory under `out`.
std::vector<RunResult> read_run_results(const Sweep& sweep, const std::filesystem::path& out);

/// The statistics of one ensemble (a case over its grain samples): the varied keys' values
/// (the sample seed left out where the sweep varies it), the number of finished runs, and the
/// summary of each metric over the runs that gave it.
struct EnsembleResult {
  std::string name;
  std::vector<std::string> values;
  std::size_t finished = 0;
  std::vector<analysis::EnsembleSummary> metrics;
};

/// The ensembles of the runs, in the order of their first run.
std::vector<EnsembleResult> ensembles_of(const Sweep& sweep, const std::vector<RunResult>& runs);

/// The varied keys an ensemble is named by: the sweep's, less the sample seed.
std::vector<std::string> ensemble_keys(const Sweep& sweep);

/// A CSV field, quoted where it holds a comma, a quote or a newline.
std::string csv_field(const std::string& s);

/// The runs' results and their ensembles, as the tables below give them.
struct SweepTables {
  std::vector<RunResult> runs;
  std::vector<EnsembleResult> ensembles;
};

/// Reads every run of the sweep in `out` and writes out/summary.csv and out/ensemble.csv.
SweepTables write_sweep_tables(const Sweep& sweep, const std::filesystem::path& out);

/// DIR/summary.csv: case (the run's directory), the varied keys, replicate, seed, status, then
/// the metrics (empty cells where a run has not finished or did not find one).
std::string summary_csv(const Sweep& sweep, const std::vector<RunResult>& runs);

/// DIR/ensemble.csv: case, the ensemble keys, n (finished runs), then for each metric M the
/// columns M_mean, M_sd (divisor n - 1), M_ci95 (t(0.975, n - 1) sd / sqrt(n)) and M_n (the runs
/// that gave M); sd and ci95 are empty below two values.
std::string ensemble_csv(const Sweep& sweep, const std::vector<EnsembleResult>& ensembles);

}  // namespace interphase::cli

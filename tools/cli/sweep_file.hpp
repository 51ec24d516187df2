// A sweep file (TOML): a base scene, overrides for every case, and the keys to vary; its cases
// are the product of the varied values. `interphase sweep` runs them.
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace interphase::cli {

/// One case of a sweep: its name, the value of each varied key (a TOML literal, in the order of
/// Sweep::varied), every override it passes to `interphase run --set`, and the grain sample's
/// seed its scene has with those overrides.
struct SweepCase {
  std::string name;
  std::vector<std::string> values;
  std::vector<std::string> overrides;
  std::int64_t sample_seed = 1;
};

/// The scene key of the grain sample's seed, which replicates vary.
inline constexpr std::string_view sample_seed_key = "interface_shear.sample.seed";

/// [sweep.slurm]: what `interphase sweep --emit slurm` writes into the job script.
struct SlurmOptions {
  std::string partition, time, account;
  std::vector<std::string> directives;  ///< further #SBATCH lines, e.g. "--mem=2G"
};

struct Sweep {
  std::filesystem::path file;  ///< the sweep file, absolute
  std::filesystem::path base;  ///< the base scene, absolute
  std::string name, title;
  int threads = 1;                  ///< per case
  std::vector<std::string> varied;  ///< dotted scene keys, in the file's order
  std::vector<SweepCase> cases;
  int replicates = 1;  ///< grain samples per case (seeds 1..replicates)
  SlurmOptions slurm;
};

/// One run of a sweep: a case on one grain sample. Its directory under DIR/cases/ is the case's
/// name, with ",seed=K" added when the sweep has several replicates; `ensemble` names the set of
/// runs whose statistics ensemble.csv gives (the case, or for a sweep that varies the sample
/// seed itself, the case without its seed).
struct SweepRun {
  std::size_t case_index = 0;
  std::string name;
  std::string ensemble;
  int replicate = 1;  ///< 1-based, within its ensemble
  std::int64_t seed = 1;
  std::vector<std::string> overrides;
};

/// Sets the number of replicates, checking that the sweep leaves the sample seed to them: with
/// more than one, neither [sweep.set] nor [sweep.vary] may give interface_shear.sample.seed (a
/// sweep that varies it has its own replicates: leave `replicates` at 1). Throws InputError
/// naming `where` (the file's key or the command-line option).
void set_replicates(Sweep& sweep, int replicates, const std::string& where);

/// The sweep's runs, the replicates of each case consecutive (an array task's index).
std::vector<SweepRun> sweep_runs(const Sweep& sweep);

/// Reads and validates a sweep file:
///
///   [sweep]
///   name = "group-1"               # default: the file's stem
///   title = "Table 3.1, group 1"   # for figures and reports
///   base = "simulation-A.toml"     # relative to the sweep file
///   threads = 1                    # per case
///   replicates = 1                 # grain samples per case: seeds 1..N
///   [sweep.set]                    # overrides for every case: dotted keys or nested tables
///   "interface_shear.shear_displacement" = 0.002
///   [sweep.vary]                   # lists, or ranges {from, to, step} / {from, to, count}
///   "interface_shear.surface.rt_d50" = [0.1, 0.2, 0.5]
///   [sweep.slurm]                  # partition, time, account, directives = ["--mem=2G"]
///
/// The cases are the product of the varied lists, the first key outermost; each is named
/// `key=value,key=value` from the last component of each key (the file stem for a path). Every
/// case's scene is loaded (load_scene with its overrides) before the sweep is accepted.
/// Throws InputError naming the file, line and key, or the case, and the reason.
Sweep load_sweep(const std::filesystem::path& file);

/// The reader's own lists of the keys each table of a sweep file accepts (for the key
/// reference, scene_reference.hpp), by the table's dotted path: "" for the top level,
/// "sweep", "sweep.slurm", and "sweep.vary.KEY" for a range {from, to, step} of [sweep.vary].
std::map<std::string, std::vector<std::string_view>> sweep_known_keys();

/// The sweep as DIR/sweep.json records it, and back (InputError naming `where` if malformed).
nlohmann::json sweep_json(const Sweep& sweep);
Sweep sweep_from_json(const nlohmann::json& j, const std::string& where);

}  // namespace interphase::cli

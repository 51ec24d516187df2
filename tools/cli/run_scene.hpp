// Runs a loaded generic scene and writes its outputs; the `interphase run` command calls it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "interphase/core/scene/scene_spec.hpp"

namespace interphase::cli {

struct RunOptions {
  std::filesystem::path out_dir = "out";
  int threads = 0;       ///< 0 = OpenMP's default
  bool progress = true;  ///< progress line on stderr for runs longer than a few seconds
  bool figures = true;   ///< draw DIR/figures/ with tools/plot (interface shear runs)
  /// Interface shear: stop at this shear displacement (m), writing a checkpoint to resume from.
  std::optional<double> stop_at;
  /// Interface shear: where to keep the run's progress as JSON (run_status.hpp); empty: nowhere.
  std::filesystem::path status_file;
  /// The scene file and overrides as given, so a checkpoint can find them again.
  std::filesystem::path scene_file;
  std::vector<std::string> overrides;
};

/// Builds the world, runs it and writes DIR/summary.json, DIR/trajectory.csv and
/// DIR/snapshots/. Returns the process exit status (0 on success). Throws InputError for a
/// scene that cannot be built; nothing is written to out_dir before the scene is accepted.
int run_scene(const scene::SceneSpec& spec, const RunOptions& options);

/// The same for an interface shear test (spec.interface_shear is set): run_scene calls it.
/// It writes DIR/checkpoint.bin at the end of preparation, every checkpoint_minutes while
/// shearing, at --stop-at and on SIGINT/SIGTERM (exit status 130), and removes it once the
/// run has finished.
int run_interface_shear(const scene::SceneSpec& spec, const RunOptions& options);

/// `interphase run --resume DIR`: finishes the interrupted interface shear run in DIR from its
/// checkpoint, with the same results as an uninterrupted run. The scene file must be where it
/// was and unchanged (InputError otherwise).
int resume_interface_shear(const std::filesystem::path& dir, RunOptions options);

/// `interphase run --resume DIR --out NEW --set KEY=VALUE ...`: a fork. NEW (new or empty)
/// gets a copy of DIR, and the run continues there from DIR's checkpoint with `changes`, which
/// may set only interface_shear.safety, interface_shear.skin_d50 and
/// interface_shear.shear_displacement; DIR is left as it is. A convergence study forks one
/// checkpoint several ways, so every branch starts from the same grains. InputError (and no
/// NEW) for another key, a NEW that holds files, or an end that is not ahead.
int fork_interface_shear(const std::filesystem::path& dir, const std::vector<std::string>& changes, RunOptions options);

}  // namespace interphase::cli

// The `interphase` command line: parses the arguments, dispatches to the subcommands and maps
// errors to exit statuses (docs/reference/command-line.md).
#pragma once

namespace interphase::cli {

/// `interphase run SCENE.toml [--out DIR] [--set KEY=VALUE]... [--threads N] [--no-progress]`,
/// `interphase strain REF CUR [...]` (strain_command.hpp), `interphase orient --phi --psi --beta`
/// (orient_command.hpp), `interphase bands RUNDIR [...]` (bands_command.hpp), `interphase sweep
/// SWEEP.toml [...]` (sweep_command.hpp), `interphase reference scene-keys` (the Markdown of
/// docs/reference/scene-keys.md, scene_reference.hpp), `interphase --version`, `interphase --help`.
///
/// Returns the process exit status: 0 on success (and for --help and --version), 1 for an
/// internal error, 2 for bad input (a bad scene, an unknown flag, a bad option value),
/// 3 for a run that became unstable. Errors are printed to stderr as `interphase: error: ...`.
int interphase_main(int argc, char** argv);

}  // namespace interphase::cli

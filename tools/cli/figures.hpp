// Draws the figures of a finished run with the plotting scripts of tools/plot (matplotlib).
#pragma once

#include <filesystem>
#include <ostream>
#include <string>

namespace interphase::cli {

/// Runs the plotting script `script` (a file name in plot_directory()) on `run_dir` and copies
/// what it prints (the figures it drew) to `out`. Returns false, with a warning on stderr, when
/// Python with matplotlib or the script cannot be found or the script fails: the run's data
/// stand without their figures.
bool run_plot_script(const std::string& script, const std::filesystem::path& run_dir, std::ostream& out);

/// tools/plot/interface_shear.py: the figures of an interface shear run, in run_dir/figures/.
inline bool draw_run_figures(const std::filesystem::path& run_dir, std::ostream& out) {
  return run_plot_script("interface_shear.py", run_dir, out);
}

/// Where the plotting scripts are: $INTERPHASE_PLOT_DIR, else share/interphase/plot in the
/// installed tree of this program (or of the Python module this code is linked into), else
/// the source tree it was built from.
std::filesystem::path plot_directory();

}  // namespace interphase::cli

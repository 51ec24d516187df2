// The `interphase bands` command: the shear band measures of a finished interface shear run
// (core/analysis/shear_band.hpp): thicknesses, the mound, orientations observed and from the
// four theories, strain maps at every snapshot, and figures.
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>

namespace interphase::cli {

/// The command's options as typed; run_bands parses and checks them.
struct BandsArgs {
  std::string run_dir;
  int column = 9;             ///< the particle column of the displacement profile (1 .. 16, left to right)
  std::string spacing = "1";  ///< grid spacing and profile bin width, in D50
  std::string snapshot;       ///< displacement (mm) of the snapshot for the thickness; empty: the post-peak rule
  bool no_plots = false;
};

/// Adds `bands RUNDIR [--column N] [--spacing D50S] [--snapshot MM] [--no-plots]`.
CLI::App* add_bands_command(CLI::App& app, BandsArgs& args);

/// Reads RUNDIR (summary.json, columns.csv, snapshots/start.csv and shear-*mm.csv, and
/// surface.csv when there is one) into the record of core/analysis/band_study.hpp, runs the
/// study (band_study), then writes (band_outputs.hpp), each file whole or
/// not at all: RUNDIR/bands.json, RUNDIR/orientations.csv, RUNDIR/orientations.md, the strain
/// grids RUNDIR/strain/{nearest,osullivan}-U.UUmm.csv (.vti beside each; Green strain from
/// start.csv; "final" for final.csv) and increment-A-Bmm.csv (the small-strain increment the
/// theory inputs come from), and summary.json with "shear_band_thickness_d50" (its other
/// keys kept, in order). Then, unless --no-plots, draws RUNDIR/figures/bands-*.png with
/// tools/plot/bands.py if /usr/bin/python3 has matplotlib (a warning on stderr otherwise).
/// Returns 0. Throws InputError naming the file (and line, column or key) and the reason for
/// bad input, before anything is written.
int run_bands(const BandsArgs& args, std::ostream& out);

}  // namespace interphase::cli

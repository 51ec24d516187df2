// The `interphase strain` command: the strain field between two snapshots (CSV or LAMMPS
// dump) on a grid over the reference configuration, written as a grid CSV and a .vti.
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>

namespace interphase::cli {

/// The command's options as typed; run_strain parses and checks them, so that a bad value is
/// reported with the option's name and the reason.
struct StrainArgs {
  std::string ref, cur;
  std::string spacing;             ///< "DX[,DY]", each in m or as a multiple of D50 ("0.25d50"); empty: 1 D50
  std::string measure = "green";   ///< small | green
  std::string method = "nearest";  ///< nearest | osullivan
  std::string rotation_column = "rotation";
  std::string out = "strain.csv";
  std::string mask_ratio;  ///< empty: strain::default_mask_ratio; "inf": no automatic mask
  std::string support;     ///< O'Sullivan support radius, m or "Nd50"; empty: 3 D50
  int threads = 0;
};

/// Adds `strain REF CUR [--spacing DX[,DY]] [--measure small|green] [--method nearest|osullivan]
/// [--rotation-column NAME] [--out FILE] [--mask-ratio K] [--support R] [--threads N]`.
CLI::App* add_strain_command(CLI::App& app, StrainArgs& args);

/// Reads both snapshots, computes the field and writes FILE (grid CSV) and FILE with the
/// extension .vti, each atomically, after everything has been read and computed; prints a
/// summary to `out`. Returns 0. Throws InputError naming the file, line and column, or the
/// option, for bad input.
int run_strain(const StrainArgs& args, std::ostream& out);

}  // namespace interphase::cli

// The `interphase fields` command: coarse-grained continuum fields of one snapshot and its
// contacts (core/fields/), on a grid, written as a grid CSV and a .vti; a list of widths
// writes one grid a width and a table of how much the fields change from width to width.
#pragma once

#include <CLI/CLI.hpp>

#include <iosfwd>
#include <string>

namespace interphase::cli {

/// The command's options as typed; run_fields parses and checks them.
struct FieldsArgs {
  std::string snapshot;
  std::string contacts;   ///< FILE, "none", or empty: NAME-contacts.csv beside the snapshot
  std::string reference;  ///< empty: none (no rotation increment, no D2min)
  std::string width = "1";
  std::string kernel = "gaussian";
  std::string spacing;  ///< as strain's --spacing; empty: 1 D50
  std::string out = "fields.csv";
  double thickness = 1.0;
  double d2min_cutoff = 2.5;
  std::string rotation_column = "rotation";
};

/// Adds `fields SNAPSHOT [--contacts FILE|none] [--reference REF] [--width W_D50[,W2,...]]
/// [--kernel gaussian|lucy] [--spacing DX[,DY]] [--thickness T] [--d2min-cutoff C_D50]
/// [--rotation-column NAME] [--out FILE]`.
CLI::App* add_fields_command(CLI::App& app, FieldsArgs& args);

/// Reads the snapshot, its contacts and the reference, computes the fields and writes FILE and
/// its .vti (one width), or FILE-wW.csv and .vti for each width and FILE-widths.csv (several),
/// each atomically once everything is computed; prints a summary to `out`. Returns 0. Throws
/// InputError naming the file, line and column, or the option, for bad input.
int run_fields(const FieldsArgs& args, std::ostream& out);

}  // namespace interphase::cli

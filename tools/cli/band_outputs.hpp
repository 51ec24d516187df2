// The files of the shear band study of an interface shear run (core/analysis/band_study.hpp),
// written by `interphase bands` and at the end of `interphase run`: bands.json, the orientation
// tables, the strain grids and summary.json's thickness; and the checks of a run's record that
// name its files, shared by both so that they say the same.
#pragma once

#include <nlohmann/json.hpp>

#include <filesystem>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include "interphase/core/analysis/band_study.hpp"

namespace interphase::cli {

/// The rows of a run's column table (the text of columns.csv, named `file` in messages): its
/// columns snapshot_mm, column, y0_mm and ux_mm, read as io::read_csv_columns reads them.
std::vector<analysis::ColumnRow> column_rows(std::string_view text, const std::filesystem::path& file);

/// Throws InputError unless every displacement the run lists (summary.json's snapshots_mm) has
/// a snapshot among those taken (their labels' displacements), then unless there is at least one:
/// "DIR/snapshots/shear-1.00mm.csv: cannot read the snapshot: no such file (summary.json lists 1.00 mm)",
/// "DIR/snapshots: no shear snapshots (shear-U.UUmm.csv) in the directory".
void check_snapshots(const std::filesystem::path& snapshots_dir, const std::vector<double>& listed_mm,
                     const std::vector<double>& taken_mm);

/// Throws InputError "DIR/columns.csv: no rows for particle column N (columns 1 to M)" unless
/// the column table has rows for `column`.
void check_column(const std::filesystem::path& columns_file, const std::vector<analysis::ColumnRow>& rows, int column);

/// Writes, each file whole or not at all: DIR/strain/{nearest,osullivan}-LABEL.csv (.vti beside
/// each; "final" for the end of the run), DIR/strain/increment-A-Bmm.csv and .vti, DIR/bands.json,
/// DIR/orientations.csv, DIR/orientations.md, and DIR/summary.json: `summary` with
/// "shear_band_thickness_d50" set in it (its other keys kept, in order); then the study's
/// summary on `out`.
void write_band_study(const std::filesystem::path& dir, const analysis::BandStudy& study,
                      nlohmann::ordered_json& summary, std::ostream& out);

}  // namespace interphase::cli

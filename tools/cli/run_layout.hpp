// Names in an interface shear run directory that the runner writes and `interphase bands`
// reads: one place, so the two cannot disagree.
#pragma once

#include <cstdio>
#include <string>

namespace interphase::cli {

/// "0.50" for 0.5 mm: snapshot names, the snapshot_mm column of columns.csv, messages.
inline std::string mm_label(double millimetres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", millimetres);
  return buf;
}

/// snapshots/shear-0.50mm.csv for the snapshot at 0.5 mm of shear.
inline std::string snapshot_file_name(double millimetres) { return "shear-" + mm_label(millimetres) + "mm.csv"; }

}  // namespace interphase::cli

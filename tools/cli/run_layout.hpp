// Names in an interface shear run directory that the runner writes and `interphase bands`
// reads: one place, so the two cannot disagree.
#pragma once

#include <charconv>
#include <cstdio>
#include <optional>
#include <string>
#include <string_view>
#include <system_error>

namespace interphase::cli {

/// "0.50" for 0.5 mm: snapshot names, the snapshot_mm column of columns.csv, messages.
inline std::string mm_label(double millimetres) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", millimetres);
  return buf;
}

/// The displacement (mm) a snapshot label gives: 0.5 for "0.50"; nullopt for a label that is
/// not a positive number (a displacement below 0.005 mm is labelled "0.00": not a shear snapshot).
inline std::optional<double> mm_of_label(std::string_view label) {
  double u = 0.0;
  const auto [end, e] = std::from_chars(label.data(), label.data() + label.size(), u);
  if (e != std::errc() || end != label.data() + label.size() || !(u > 0.0)) return std::nullopt;
  return u;
}

/// snapshots/shear-0.50mm.csv for the snapshot at 0.5 mm of shear.
inline std::string snapshot_file_name(double millimetres) { return "shear-" + mm_label(millimetres) + "mm.csv"; }

}  // namespace interphase::cli

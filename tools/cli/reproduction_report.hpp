// The reproduction report (`interphase sweep --report DIR`): the paper's findings beside the
// engine's, each with its ensemble's 95 % interval and a verdict the interval supports
// (core/analysis/verdict.hpp), and whether the number was fitted or is predicted. The analysis
// is here, in C++, and written to DIR/findings.json; REPRODUCTION.md is written from it, and
// tools/plot/reproduction.py only draws the figures it links.
#pragma once

#include <filesystem>
#include <ostream>

namespace interphase::cli {

/// Collects every sweep in DIR's subdirectories (summary.csv, ensemble.csv), then writes
/// DIR/findings.json and DIR/REPRODUCTION.md and draws DIR/figures/ and each sweep's figures.
/// A finding whose sweep has not run says which command runs it. Returns 0, or 1 when the
/// figures could not be drawn (the report stands without them). Throws InputError when DIR
/// holds no sweep.
int write_reproduction_report(const std::filesystem::path& dir, std::ostream& out);

}  // namespace interphase::cli

// A verdict on a finding of the paper from an ensemble's 95 % interval: the paper's value (a
// number or a range, read from its text or figures to a stated precision) against the interval
// of the engine's mean. The test is one of equivalence: the finding agrees when the whole
// interval lies within the paper's value widened by its reading precision, disagrees when the
// interval misses that widened value altogether, and cannot be decided otherwise (more samples
// would narrow the interval).
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "ensemble_statistics.hpp"

namespace interphase::analysis {

/// The paper's value of a quantity: the range [low, high] (low == high for one number), and the
/// precision `tolerance` to which it can be read (half the spacing of a figure's grid, or the
/// last digit of a printed number): differences within it are not differences.
struct PaperValue {
  double low = 0.0, high = 0.0, tolerance = 0.0;
};

enum class Agreement { agrees, disagrees, undecided };

struct Verdict {
  Agreement agreement = Agreement::undecided;
  std::size_t n = 0;         ///< the ensemble's size
  double difference = 0.0;   ///< the mean minus the nearest end of the paper's range (0 inside it)
  double uncertainty = 0.0;  ///< the interval's half-width (0 when n < 2)
};

inline Verdict judge(const EnsembleSummary& engine, const PaperValue& paper) {
  Verdict v;
  v.n = engine.n;
  if (engine.n == 0 || !std::isfinite(engine.mean)) return v;
  v.difference = engine.mean < paper.low    ? engine.mean - paper.low
                 : engine.mean > paper.high ? engine.mean - paper.high
                                            : 0.0;
  if (!engine.ci95) return v;  // one sample: no interval, nothing can be decided
  v.uncertainty = *engine.ci95;
  const double lo = paper.low - paper.tolerance, hi = paper.high + paper.tolerance;
  if (engine.low() >= lo && engine.high() <= hi)
    v.agreement = Agreement::agrees;
  else if (engine.high() < lo || engine.low() > hi)
    v.agreement = Agreement::disagrees;
  return v;
}

/// "agrees", "disagrees by +0.07 ± 0.02" or "cannot be decided with 3 samples", the numbers to
/// `digits` decimals.
inline std::string describe(const Verdict& v, int digits = 2) {
  const auto number = [digits](double x, bool sign) {
    char buf[64];
    std::snprintf(buf, sizeof buf, sign ? "%+.*f" : "%.*f", digits, x);
    return std::string(buf);
  };
  switch (v.agreement) {
    case Agreement::agrees:
      return "agrees";
    case Agreement::disagrees:
      return "disagrees by " + number(v.difference, true) + " ± " + number(v.uncertainty, false);
    case Agreement::undecided:
      break;
  }
  return "cannot be decided with " + std::to_string(v.n) + (v.n == 1 ? " sample" : " samples");
}

inline const char* name_of(Agreement a) {
  switch (a) {
    case Agreement::agrees:
      return "agrees";
    case Agreement::disagrees:
      return "disagrees";
    case Agreement::undecided:
      break;
  }
  return "undecided";
}

}  // namespace interphase::analysis

// The peak of a stress ratio curve as the paper reads it (Figure 3.4: the first maximum before
// softening), robust to the stick-slip spikes a DEM series carries; and the onset of its
// nonlinearity, where the paper sees localisation begin (section 3.4.1).
#pragma once

#include <algorithm>
#include <cstddef>
#include <optional>
#include <span>

namespace interphase::analysis {

struct StressPeak {
  bool found = false;
  double ratio = 0.0;         ///< the smoothed ratio at the peak
  double displacement = 0.0;  ///< shear displacement at the peak (units of the input)
};

/// The first peak of `ratio` against `displacement` (increasing): the series is smoothed by a
/// centred running mean over `window` (same units as displacement), and the peak is the first
/// maximum of the smoothed series that is followed by a fall of at least `softening` of its
/// value lasting at least `lasting` (three windows unless given). With no such fall (a curve that hardens to the end)
/// it is the largest smoothed value. The window and the lasting fall keep stick-slip spikes (a grain slipping over an
/// asperity) from being taken for the peak; stopping at the first softening keeps a later, higher swing from replacing
/// it.
inline StressPeak first_peak(std::span<const double> displacement, std::span<const double> ratio, double window,
                             double softening = 0.1, double lasting = -1.0) {
  if (lasting < 0.0) lasting = 3.0 * window;
  const std::size_t n = displacement.size() < ratio.size() ? displacement.size() : ratio.size();
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  StressPeak peak;  // the largest smoothed value so far
  bool falling = false;
  double fall_start = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    // Running mean over [u_k - window/2, u_k + window/2].
    while (hi < n && displacement[hi] <= displacement[k] + 0.5 * window) sum += ratio[hi++];
    while (displacement[lo] < displacement[k] - 0.5 * window) sum -= ratio[lo++];
    const double smooth = sum / static_cast<double>(hi - lo);
    if (!peak.found || smooth > peak.ratio) peak = {true, smooth, displacement[k]};
    if (peak.ratio > 0.0 && smooth <= (1.0 - softening) * peak.ratio) {
      if (!falling) fall_start = displacement[k];
      falling = true;
      if (displacement[k] - fall_start >= lasting) return peak;
    } else {
      falling = false;
    }
  }
  return peak;
}

/// The onset of nonlinearity of a stress ratio curve: the end of its stiff, nearly linear rise.
/// The slope is fitted by least squares over windows of `window` (units of the displacement)
/// that step by half a window, from where the ratio first reaches a tenth of its largest value
/// (past the seating jump of the first rows); the onset is the start of the first window whose
/// slope falls below `fraction` of the steepest slope before it. None if it never does.
inline std::optional<double> onset_of_nonlinearity(std::span<const double> displacement, std::span<const double> ratio,
                                                   double window, double fraction = 0.5) {
  const std::size_t n = std::min(displacement.size(), ratio.size());
  if (n < 2) return std::nullopt;
  const auto slope = [&](double a, double b) -> std::optional<double> {
    double su = 0.0, ss = 0.0;
    std::size_t m = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (a <= displacement[i] && displacement[i] <= b) su += displacement[i], ss += ratio[i], ++m;
    if (m < 2) return std::nullopt;
    const double mu = su / static_cast<double>(m), ms = ss / static_cast<double>(m);
    double num = 0.0, den = 0.0;
    for (std::size_t i = 0; i < n; ++i)
      if (a <= displacement[i] && displacement[i] <= b) {
        num += (displacement[i] - mu) * (ratio[i] - ms);
        den += (displacement[i] - mu) * (displacement[i] - mu);
      }
    if (!(den > 0.0)) return std::nullopt;
    return num / den;
  };
  const double top = *std::max_element(ratio.begin(), ratio.begin() + static_cast<std::ptrdiff_t>(n));
  double a = 0.0;
  for (std::size_t i = 0; i < n; ++i)
    if (ratio[i] >= 0.1 * top) {
      a = displacement[i];
      break;
    }
  double steepest = 0.0;
  for (; a + window <= displacement[n - 1]; a += 0.5 * window) {
    const auto k = slope(a, a + window);
    if (!k) continue;
    if (steepest > 0.0 && *k < fraction * steepest) return a;
    steepest = std::max(steepest, *k);
  }
  return std::nullopt;
}

}  // namespace interphase::analysis

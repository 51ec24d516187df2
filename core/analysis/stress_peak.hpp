// The peak of a stress ratio curve as the paper reads it (Figure 3.4: the first maximum before
// softening), robust to the stick-slip spikes a DEM series carries.
#pragma once

#include <cstddef>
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

}  // namespace interphase::analysis

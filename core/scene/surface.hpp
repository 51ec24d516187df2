// Rough surfaces for the interface shear test: regular and irregular saw-tooth asperities and
// measured profiles as polylines, and the roughness numbers R_t, R_max(L) and R_n.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace interphase::scene {

/// A surface profile: a polyline with increasing x, m. Valleys of a saw-tooth lie at y = 0.
struct Profile {
  std::vector<double> x, y;
  [[nodiscard]] std::size_t size() const noexcept { return x.size(); }
  [[nodiscard]] double length() const noexcept { return x.empty() ? 0.0 : x.back() - x.front(); }
};

/// Regular saw-tooth of Figure 3.3(a): triangles of height R_t and base width S_w, separated by
/// flat gaps S_r, from x0 over `length`; `apex` is where the peak sits across the base (0.5:
/// symmetric). Only whole asperities are laid; the rest of the length stays flat.
struct SawTooth {
  double height = 0.0;   ///< R_t, m
  double width = 0.0;    ///< S_w, m
  double spacing = 0.0;  ///< S_r, m
  double apex = 0.5;     ///< peak position across the base, in (0, 1)
};

inline void append_point(Profile& p, double x, double y) {
  if (!p.x.empty() && std::abs(p.x.back() - x) <= 1e-15 * std::max(1.0, std::abs(x))) {
    p.y.back() = y;
    return;
  }
  p.x.push_back(x);
  p.y.push_back(y);
}

inline Profile regular_saw_tooth(const SawTooth& s, double x0, double length) {
  if (!(s.width > 0.0) || !(s.height >= 0.0) || !(s.spacing >= 0.0) || !(s.apex > 0.0 && s.apex < 1.0))
    throw std::invalid_argument("regular_saw_tooth: needs width > 0, height >= 0, spacing >= 0, apex in (0, 1)");
  Profile p;
  append_point(p, x0, 0.0);
  double x = x0;
  while (x + s.width <= x0 + length + 1e-12 * length) {
    append_point(p, x + s.apex * s.width, s.height);
    append_point(p, x + s.width, 0.0);
    x += s.width;
    if (s.spacing > 0.0 && x + s.spacing <= x0 + length) {
      x += s.spacing;
      append_point(p, x, 0.0);
    } else if (s.spacing > 0.0) {
      break;
    }
  }
  append_point(p, x0 + length, 0.0);
  return p;
}

/// Irregular saw-tooth (Group 4): asperity k has height, width and gap drawn independently and
/// uniformly in mean (1 +- spread) of each, and its apex uniformly in [0.5 - skew/2,
/// 0.5 + skew/2] of its base; reproducible from the seed (std::mt19937_64).
struct IrregularSawTooth {
  SawTooth mean;
  double height_spread = 0.5;
  double width_spread = 0.5;
  double spacing_spread = 0.5;
  double skew = 0.6;
  std::uint64_t seed = 1;
};

inline Profile irregular_saw_tooth(const IrregularSawTooth& s, double x0, double length) {
  std::mt19937_64 rng(s.seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Profile p;
  append_point(p, x0, 0.0);
  double x = x0;
  for (;;) {
    const double h = s.mean.height * (1.0 + s.height_spread * u(rng));
    const double w = s.mean.width * (1.0 + s.width_spread * u(rng));
    const double g = s.mean.spacing * (1.0 + s.spacing_spread * u(rng));
    const double apex = 0.5 + 0.5 * s.skew * u(rng);
    if (w <= 0.0 || x + w > x0 + length) break;
    append_point(p, x + apex * w, std::max(h, 0.0));
    append_point(p, x + w, 0.0);
    x += w;
    if (g > 0.0) {
      if (x + g > x0 + length) break;
      x += g;
      append_point(p, x, 0.0);
    }
  }
  append_point(p, x0 + length, 0.0);
  return p;
}

/// A measured profile placed on the rough section: shifted so it starts at x0 with its lowest
/// point at y = 0, repeated end to end until it covers `length`, and cut there.
inline Profile place_measured_profile(const Profile& measured, double x0, double length) {
  if (measured.size() < 2 || !(measured.length() > 0.0))
    throw std::invalid_argument("place_measured_profile: needs at least two points of increasing x");
  const double ymin = *std::min_element(measured.y.begin(), measured.y.end());
  const double period = measured.length();
  Profile p;
  for (double base = 0.0; base < length; base += period) {
    for (std::size_t k = 0; k < measured.size(); ++k) {
      const double x = base + measured.x[k] - measured.x.front();
      if (x > length) {
        // Cut the segment at the end of the section.
        const double xa = base + measured.x[k - 1] - measured.x.front();
        const double t = (length - xa) / (x - xa);
        append_point(p, x0 + length, measured.y[k - 1] + t * (measured.y[k] - measured.y[k - 1]) - ymin);
        return p;
      }
      append_point(p, x0 + x, measured.y[k] - ymin);
    }
  }
  return p;
}

/// Roughness of a profile.
struct Roughness {
  double rt = 0.0;       ///< largest peak-to-valley height of the whole profile, m
  double r_max_l = 0.0;  ///< R_max(L): largest peak-to-valley height within any window of length L, m
  double gauge = 0.0;    ///< L, m
  double rn = 0.0;       ///< R_n = R_max(L = D50) / D50 (Uesugi and Kishida 1986)
};

namespace detail {
inline double profile_height_at(const Profile& p, double x) {
  if (x <= p.x.front()) return p.y.front();
  if (x >= p.x.back()) return p.y.back();
  const auto it = std::upper_bound(p.x.begin(), p.x.end(), x);
  const auto k = static_cast<std::size_t>(it - p.x.begin());
  const double t = (x - p.x[k - 1]) / (p.x[k] - p.x[k - 1]);
  return p.y[k - 1] + t * (p.y[k] - p.y[k - 1]);
}
/// max - min of the profile over [a, a + L] (vertices inside and the two interpolated ends).
inline double window_range(const Profile& p, double a, double gauge) {
  double lo = std::min(profile_height_at(p, a), profile_height_at(p, a + gauge));
  double hi = std::max(profile_height_at(p, a), profile_height_at(p, a + gauge));
  for (std::size_t k = 0; k < p.size(); ++k)
    if (p.x[k] > a && p.x[k] < a + gauge) {
      lo = std::min(lo, p.y[k]);
      hi = std::max(hi, p.y[k]);
    }
  return hi - lo;
}
}  // namespace detail

/// R_t, R_max over the gauge length and R_n for median diameter d50 (gauge = d50). The window
/// range is piecewise linear in its start, so its maximum lies where a window end meets a
/// vertex: those starts are all tried (exact, O(n^2) for n vertices).
inline Roughness roughness(const Profile& p, double d50) {
  Roughness r;
  if (p.size() < 2) return r;
  r.rt = *std::max_element(p.y.begin(), p.y.end()) - *std::min_element(p.y.begin(), p.y.end());
  r.gauge = d50;
  const double a_max = p.x.back() - d50;
  for (std::size_t k = 0; k < p.size(); ++k)
    for (const double a : {p.x[k], p.x[k] - d50}) {
      if (a < p.x.front() || a > a_max) continue;
      r.r_max_l = std::max(r.r_max_l, detail::window_range(p, a, d50));
    }
  if (a_max < p.x.front()) r.r_max_l = r.rt;  // the profile is shorter than the gauge
  r.rn = r.r_max_l / d50;
  return r;
}

/// The interior asperities of a profile of heights `y`: the points from the bottom of the
/// first tip's falling flank to the bottom of the last tip's rising flank, as the half-open
/// range [first, last) of the segments joining point j - 1 to point j (the interface shear
/// box's numbering of its lower wall). A tip is a point higher than the one before it and not
/// lower than the one after. Empty ({0, 0}) with fewer than three tips: no asperity is then
/// interior.
inline std::array<std::size_t, 2> interior_of(const std::vector<double>& y) {
  std::vector<std::size_t> tips;
  for (std::size_t k = 1; k + 1 < y.size(); ++k)
    if (y[k] > y[k - 1] && y[k] >= y[k + 1]) tips.push_back(k);
  if (tips.size() < 3) return {0, 0};
  std::size_t first = tips.front(), last = tips.back();
  while (first + 1 < y.size() && y[first + 1] < y[first]) ++first;
  while (last > 0 && y[last - 1] < y[last]) --last;
  if (last <= first) return {0, 0};
  return {first + 1, last + 1};
}

}  // namespace interphase::scene

// The band read from coarse-grained fields instead of from displacements or strain: the row
// profiles over the rough section of the grains' rotation since the start of shearing, of the
// dilation (the fall of the solid fraction since the start, on one grid) and of D2min, each
// with shear_band.hpp's half-maximum rule. Three more readings of one band's thickness, from
// quantities the strain field does not contain (core/fields/).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "interphase/core/fields/continuum_fields.hpp"
#include "interphase/core/io/snapshot_data.hpp"
#include "shear_band.hpp"

namespace interphase::analysis {

/// One field's band: its row profile (z in D50 above the asperity tips, the row mean over the
/// rough section) and the edges the half-maximum rule finds on it.
struct FieldBand {
  BandEdges edges;
  std::vector<ProfileSample> rows;
  [[nodiscard]] bool found() const noexcept { return edges.found; }
  [[nodiscard]] double thickness_d50() const noexcept { return edges.thickness_d50; }
};

/// The fields' bands at one snapshot: |mean rotation increment| (rad), dilation (solid
/// fraction at the start minus now) and D2min (in D50^2).
struct FieldBands {
  FieldBand rotation, dilation, d2min;
  double width_d50 = 0.0;  ///< the kernel's
};

struct FieldBandOptions {
  double width_d50 = 1.0;    ///< the kernel's width
  double spacing_d50 = 1.0;  ///< the grid's
  /// The least band value of each profile: below, what the half-maximum rule finds is the
  /// ripple a lattice of grains leaves in a coarse-grained field, not a band.
  double min_rotation = 0.01;   ///< rad
  double min_dilation = 0.005;  ///< of the solid fraction
  double min_d2min = 1e-4;      ///< D50^2
};

/// The bands of `now` (the particles of `start` in its order) against `start`. Rows are kept
/// from the base up to a kernel's reach below the lower of the two samples' tops, so that the
/// top wall's lift (the whole sample's dilation) is not read as a band near the top.
[[nodiscard]] inline FieldBands field_bands(const io::Snapshot& start, const io::Snapshot& now, const BandFrame& frame,
                                            const BandOptions& o = {}, const FieldBandOptions& fo = {}) {
  FieldBands out;
  out.width_d50 = fo.width_d50;
  fields::FieldOptions options;
  options.width_d50 = fo.width_d50;
  options.spacing = strain::RelativeSpacing{fo.spacing_d50, fo.spacing_d50};
  const fields::CoarseFields current = fields::coarse_fields(now, nullptr, &start, options);
  options.grid = current.grid;
  const fields::CoarseFields initial = fields::coarse_fields(start, nullptr, nullptr, options);
  const auto top_of = [](const io::Snapshot& s) {
    double top = -std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < s.size(); ++k) top = std::max(top, s.y[k] + s.radius[k]);
    return top;
  };
  const double ceiling = std::min(top_of(start), top_of(now)) - current.kernel.reach();
  const strain::Grid& g = current.grid;
  const auto& inside = current.column("inside");
  const auto& rotation = current.column("rotation_increment");
  const auto& d2min = current.column("d2min");
  const auto& solid_now = current.column("solid_fraction");
  const auto& solid_start = initial.column("solid_fraction");
  const double d50_squared = current.d50 * current.d50;
  for (std::int32_t j = 0; j < g.ny; ++j) {
    if (g.y(j) > ceiling) continue;
    double sums[3] = {}, counts[3] = {};
    for (std::int32_t i = 0; i < g.nx; ++i) {
      const std::size_t k = g.index(i, j);
      if (inside[k] == 0.0 || g.x(i) < frame.rough_x0 || g.x(i) > frame.rough_x1) continue;
      const double values[3] = {std::abs(rotation[k]), solid_start[k] - solid_now[k], d2min[k] / d50_squared};
      for (int q = 0; q < 3; ++q)
        if (std::isfinite(values[q])) sums[q] += values[q], counts[q] += 1.0;
    }
    FieldBand* bands[3] = {&out.rotation, &out.dilation, &out.d2min};
    for (int q = 0; q < 3; ++q)
      if (counts[q] > 0.0) bands[q]->rows.push_back({frame.z_of(g.y(j)), sums[q] / counts[q]});
  }
  const std::pair<FieldBand*, double> least[3] = {
      {&out.rotation, fo.min_rotation}, {&out.dilation, fo.min_dilation}, {&out.d2min, fo.min_d2min}};
  for (const auto& [b, floor] : least) {
    if (b->rows.empty()) {
      b->edges.reason = "no inside grid points over the rough section";
      continue;
    }
    b->edges = locate_band(b->rows, o);
    if (b->edges.found && !(b->edges.peak >= floor)) {
      const double band_value = b->edges.peak, far = b->edges.background;
      b->edges = {};
      b->edges.peak = band_value, b->edges.background = far;
      b->edges.reason = "no band: its value " + detail::text(band_value) + " is below " + detail::text(floor);
    }
  }
  return out;
}

}  // namespace interphase::analysis

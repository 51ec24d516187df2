// Geometry of a disk against a polyline wall: the closest feature (a segment's interior or a
// vertex), chosen so that each contact is counted once and sliding across a joint has no jump.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>

namespace interphase {

/// Contact geometry of a particle against one feature of a polyline.
struct SegmentContact {
  bool touching = false;
  double overlap = 0.0;       ///< r - distance to the feature, m
  double nx = 0.0, ny = 0.0;  ///< unit normal from the particle centre towards the wall
  double px = 0.0, py = 0.0;  ///< the closest point on the wall
};

/// Projection parameter of point (x, y) on segment a->b, unclamped (0 at a, 1 at b).
inline double segment_parameter(double ax, double ay, double bx, double by, double x, double y) noexcept {
  const double ex = bx - ax, ey = by - ay;
  return ((x - ax) * ex + (y - ay) * ey) / (ex * ex + ey * ey);
}

/// Contact of a disk (centre x, y, radius r) with the point (px, py).
inline SegmentContact point_contact(double px, double py, double x, double y, double r) noexcept {
  SegmentContact c;
  const double dx = px - x, dy = py - y;
  const double d = std::sqrt(dx * dx + dy * dy);
  c.overlap = r - d;
  c.touching = c.overlap > 0.0 && d > 0.0;
  if (c.touching) {
    c.nx = dx / d;
    c.ny = dy / d;
    c.px = px;
    c.py = py;
  }
  return c;
}

/// Features of a polyline with n points: vertex v is feature 2v, the interior of segment s
/// (from point s to s+1) is feature 2s+1, so neighbouring features have neighbouring numbers.
inline constexpr std::int32_t vertex_feature(std::size_t v) noexcept { return static_cast<std::int32_t>(2 * v); }
inline constexpr std::int32_t segment_feature(std::size_t s) noexcept { return static_cast<std::int32_t>(2 * s + 1); }

/// The contact of a disk with segment s of a polyline of `n` points (xs, ys), and — if the disk
/// lies in the Voronoi region of the segment's start vertex (beyond the previous segment's end
/// too, or the polyline's first point) — with that vertex; the last segment also owns the
/// polyline's last vertex. A vertex is thus counted once, by one segment, and on the boundary
/// between a face region and a vertex region both give the same contact.
/// Returns the feature number, or -1 when the disk touches none of this segment's features.
inline std::int32_t polyline_segment_contact(const double* xs, const double* ys, std::size_t n, std::size_t s, double x,
                                             double y, double r, SegmentContact& out) noexcept {
  const double ax = xs[s], ay = ys[s], bx = xs[s + 1], by = ys[s + 1];
  const double t = segment_parameter(ax, ay, bx, by, x, y);
  if (t > 0.0 && t < 1.0) {
    const double px = ax + t * (bx - ax), py = ay + t * (by - ay);
    out = point_contact(px, py, x, y, r);
    return out.touching ? segment_feature(s) : -1;
  }
  if (t <= 0.0) {
    const bool owns = s == 0 || segment_parameter(xs[s - 1], ys[s - 1], ax, ay, x, y) >= 1.0;
    if (!owns) return -1;
    out = point_contact(ax, ay, x, y, r);
    return out.touching ? vertex_feature(s) : -1;
  }
  // t >= 1: the end vertex belongs to the next segment, unless this is the last one.
  if (s + 2 != n) return -1;
  out = point_contact(bx, by, x, y, r);
  return out.touching ? vertex_feature(s + 1) : -1;
}

}  // namespace interphase

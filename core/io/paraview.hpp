// A run's files for ParaView: at each frame the particles (.vtp: points with radius, velocity,
// spin, rotation, displacement since the start, force), the contacts (.vtp: lines between the
// centres, or from a centre to its wall's contact point, with fn, ft, sliding) and the walls
// (.vtp polylines), and DIR/paraview/run.pvd listing every frame's files, so ParaView opens the
// whole run at once as a time series.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include "../engine/wall.hpp"
#include "../engine/world_types.hpp"
#include "snapshot_data.hpp"
#include "vtk_xml.hpp"

namespace interphase::io {

/// Three components from two, for VTK's vectors.
template <class X, class Y>
[[nodiscard]] DataArray planar_vectors(std::string name, std::size_t n, X x, Y y) {
  return DataArray::computed<double>(std::move(name), n, 3, [x, y](std::size_t k, std::span<double> v) {
    v[0] = x(k);
    v[1] = y(k);
    v[2] = 0.0;
  });
}

/// The particles of `now` as points with their arrays; displacement since `start` (the same
/// particles in the same order; null: zero). Views `now` and `start`.
[[nodiscard]] inline PolyData particles_polydata(const Snapshot& now, const Snapshot* start) {
  if (start && start->id != now.id)
    throw std::invalid_argument("particles_polydata: the start must hold the same particles in the same order");
  const std::size_t n = now.size();
  PolyData p;
  p.x = now.x;
  p.y = now.y;
  p.active_scalars = "radius";
  p.active_vectors = "velocity";
  p.point_data.emplace_back("id", std::span<const std::int64_t>(now.id));
  p.point_data.emplace_back("radius", std::span<const double>(now.radius));
  p.point_data.push_back(planar_vectors(
      "velocity", n, [&now](std::size_t k) { return now.vx[k]; }, [&now](std::size_t k) { return now.vy[k]; }));
  p.point_data.emplace_back("omega", std::span<const double>(now.omega));
  p.point_data.emplace_back("rotation", std::span<const double>(now.rotation));
  p.point_data.push_back(planar_vectors(
      "displacement", n, [&now, start](std::size_t k) { return start ? now.x[k] - start->x[k] : 0.0; },
      [&now, start](std::size_t k) { return start ? now.y[k] - start->y[k] : 0.0; }));
  p.point_data.push_back(planar_vectors(
      "force", n, [&now](std::size_t k) { return now.fx[k]; }, [&now](std::size_t k) { return now.fy[k]; }));
  p.point_data.emplace_back("torque", std::span<const double>(now.torque));
  if (now.has_mass()) p.point_data.emplace_back("mass", std::span<const double>(now.mass));
  return p;
}

/// What contacts_polydata's points are: the particles' centres, then the wall contacts' points.
struct ContactPoints {
  std::vector<double> x, y;
};

/// The contacts of `s` as line cells (no vertices): a pair joins the two centres, a wall contact
/// its particle's centre to the contact point; cell arrays fn, ft (N), overlap (m), sliding (0
/// or 1) and wall (-1 for a pair). `points` receives the coordinates the result views.
[[nodiscard]] inline PolyData contacts_polydata(const Snapshot& s, std::span<const ContactRecord> contacts,
                                                ContactPoints& points) {
  std::unordered_map<std::int64_t, std::int64_t> index;
  index.reserve(s.size());
  for (std::size_t k = 0; k < s.size(); ++k) index.emplace(s.id[k], static_cast<std::int64_t>(k));
  points.x.assign(s.x.begin(), s.x.end());
  points.y.assign(s.y.begin(), s.y.end());
  PolyData p;
  p.vertex_per_point = false;
  std::vector<double> fn, ft, overlap;
  std::vector<std::uint8_t> sliding;
  std::vector<std::int32_t> wall;
  for (const ContactRecord& c : contacts) {
    const auto i = index.find(c.i);
    const auto j = c.with_wall() ? index.end() : index.find(c.j);
    if (i == index.end() || (!c.with_wall() && j == index.end()))
      throw std::invalid_argument("contacts_polydata: a contact names a particle the snapshot lacks");
    std::int64_t end = 0;
    if (c.with_wall()) {
      end = static_cast<std::int64_t>(points.x.size());
      points.x.push_back(c.x);
      points.y.push_back(c.y);
    } else {
      end = j->second;
    }
    p.lines.add_segment(i->second, end);
    fn.push_back(c.fn);
    ft.push_back(c.ft);
    overlap.push_back(c.overlap);
    sliding.push_back(c.sliding ? 1 : 0);
    wall.push_back(c.with_wall() ? static_cast<std::int32_t>(c.wall()) : -1);
  }
  p.x = points.x;
  p.y = points.y;
  p.active_scalars = "fn";
  p.cell_data.emplace_back("fn", std::move(fn));
  p.cell_data.emplace_back("ft", std::move(ft));
  p.cell_data.emplace_back("overlap", std::move(overlap));
  p.cell_data.emplace_back("sliding", std::move(sliding));
  p.cell_data.emplace_back("wall", std::move(wall));
  return p;
}

/// The walls as polylines, one cell each with its index (cell array wall). `points` receives
/// the coordinates the result views.
[[nodiscard]] inline PolyData walls_polydata(std::span<const Wall> walls, ContactPoints& points) {
  points.x.clear();
  points.y.clear();
  PolyData p;
  p.vertex_per_point = false;
  std::vector<std::int32_t> index;
  for (std::size_t w = 0; w < walls.size(); ++w) {
    std::vector<std::int64_t> line;
    for (std::size_t k = 0; k < walls[w].x.size(); ++k) {
      line.push_back(static_cast<std::int64_t>(points.x.size()));
      points.x.push_back(walls[w].x[k]);
      points.y.push_back(walls[w].y[k]);
    }
    if (line.size() < 2) continue;
    p.lines.add_polyline(line);
    index.push_back(static_cast<std::int32_t>(w));
  }
  p.x = points.x;
  p.y = points.y;
  p.cell_data.emplace_back("wall", std::move(index));
  return p;
}

/// One frame of a run for ParaView.
struct ParaviewFrame {
  double time = 0.0;  ///< the .pvd's timestep: seconds, or the shear displacement in mm
  std::string name;   ///< the files' stem: paraview/NAME-particles.vtp, -contacts.vtp, -walls.vtp
  const Snapshot* now = nullptr;
  const Snapshot* start = nullptr;  ///< for the displacement; null: zero
  std::span<const ContactRecord> contacts;
  std::span<const Wall> walls;
  std::optional<std::filesystem::path> grid;  ///< a .vti written elsewhere to list as part 3
};

/// DIR/paraview/: each frame's three .vtp files and run.pvd, rewritten atomically after every
/// frame (parts 0 particles, 1 contacts, 2 walls, 3 the frame's grid), so that a run stopped
/// at any point leaves a .pvd of the frames it wrote. A frame at the time of the last one listed
/// (a run's final state, which its last snapshot already shows) is written but not listed, as
/// ParaView takes one data set a part and time.
class ParaviewSeries {
 public:
  explicit ParaviewSeries(const std::filesystem::path& run_dir) : dir_(run_dir / "paraview"), pvd_(dir_ / "run.pvd") {}

  void write(const ParaviewFrame& f) {
    std::filesystem::create_directories(dir_);
    ContactPoints contact_points, wall_points;
    write_vtp(file(f.name, "particles"), particles_polydata(*f.now, f.start));
    write_vtp(file(f.name, "contacts"), contacts_polydata(*f.now, f.contacts, contact_points));
    write_vtp(file(f.name, "walls"), walls_polydata(f.walls, wall_points));
    const auto& listed = pvd_.entries();
    if (listed.empty() || std::abs(listed.back().timestep - f.time) > 1e-9 * std::max(1.0, std::abs(f.time)))
      list(f.time, f.name, f.grid);
  }

  /// Lists a frame written before (by an earlier session of a resumed run) without writing it.
  void list(double time, const std::string& name, const std::optional<std::filesystem::path>& grid) {
    std::vector<PvdSeries::File> files{
        {file(name, "particles"), 0}, {file(name, "contacts"), 1}, {file(name, "walls"), 2}};
    if (grid) files.push_back({*grid, 3});
    pvd_.add(time, files);
  }

  [[nodiscard]] const PvdSeries& series() const noexcept { return pvd_; }

 private:
  [[nodiscard]] std::filesystem::path file(const std::string& name, const char* part) const {
    return dir_ / (name + "-" + part + ".vtp");
  }
  std::filesystem::path dir_;
  PvdSeries pvd_;
};

}  // namespace interphase::io

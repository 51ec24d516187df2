// Writes the sample files that tests/vtk/check_vtk_files.py opens with VTK's own readers, so
// that what ParaView reads is checked, not only what this project's parser reads back:
//   particles.vtp  5 points with vertex cells and 3 lines (2 segments, 1 polyline); point arrays
//                  radius (1), velocity (3), phase (Int32, 1); cell arrays fn (1), kind (UInt8, 1)
//   lines.vtp      the same points with the lines alone (no vertex cells); cell array fn (1)
//   image.vti      a 4 x 3 grid; point arrays value (1, one NaN), gradient (3), index (Int64, 1)
//   grid.vti       a 3 x 2 strain field through io::write_grid_vti (its 12 arrays)
//   series.pvd     frames/frame_0.vtp and frames/frame_1.vtp through io::PvdSeries
// Usage: write_vtk_samples DIRECTORY (created if missing).
#include <cstddef>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <iostream>
#include <limits>
#include <span>
#include <string>
#include <vector>

#include <interphase/core/io/grid_writer.hpp>
#include <interphase/core/io/vtk_xml.hpp>

namespace io = interphase::io;

namespace {

/// Five particles, their vertex cells and three lines between them.
void write_particles(const std::filesystem::path& dir) {
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0, 4.0}, y{0.0, 0.5, 0.0, 0.5, 0.0};
  const std::vector<double> radius{0.3, 0.35, 0.4, 0.45, 0.5};
  io::PolyData p;
  p.x = x;
  p.y = y;
  p.lines.add_segment(0, 1);
  p.lines.add_segment(3, 4);
  const std::vector<std::int64_t> chain{1, 2, 3};
  p.lines.add_polyline(chain);
  p.point_data.emplace_back("radius", radius);
  p.point_data.emplace_back("velocity", std::vector<double>{1, 0, 0, 0, 1, 0, -1, 0, 0, 0, -1, 0, 1, 1, 0}, 3);
  p.point_data.emplace_back("phase", std::vector<std::int32_t>{0, 1, 0, 1, 0});
  p.cell_data.emplace_back("fn", std::vector<double>{0, 0, 0, 0, 0, 1.5, 2.5, 3.5});
  p.cell_data.emplace_back("kind", std::vector<std::uint8_t>{0, 0, 0, 0, 0, 1, 1, 2});
  p.active_scalars = "radius";
  p.active_vectors = "velocity";
  io::write_vtp(dir / "particles.vtp", p);

  p.vertex_per_point = false;
  p.point_data.clear();
  p.cell_data.clear();
  p.cell_data.emplace_back("fn", std::vector<double>{1.5, 2.5, 3.5});
  io::write_vtp(dir / "lines.vtp", p);
}

/// A 4 x 3 image with a NaN, a computed vector array and an Int64 array.
void write_image(const std::filesystem::path& dir) {
  io::ImageData image{4, 3, -1.0, 0.5, 0.25, 0.5, {}, "value", "gradient"};
  std::vector<double> value(12);
  for (std::size_t k = 0; k < value.size(); ++k) value[k] = static_cast<double>(k);
  value[7] = std::numeric_limits<double>::quiet_NaN();
  image.point_data.emplace_back("value", std::move(value));
  image.point_data.push_back(io::DataArray::computed<double>("gradient", 12, 3, [](std::size_t k, std::span<double> v) {
    v[0] = static_cast<double>(k % 4);
    v[1] = static_cast<double>(k / 4);
    v[2] = 0.0;
  }));
  image.point_data.push_back(io::DataArray::computed<std::int64_t>(
      "index", 12, 1, [](std::size_t k, std::span<std::int64_t> v) { v[0] = static_cast<std::int64_t>(k); }));
  io::write_vti(dir / "image.vti", image);
}

/// A 3 x 2 strain field with one masked point, written by the strain grid writer.
void write_strain_grid(const std::filesystem::path& dir) {
  interphase::strain::StrainField f;
  f.grid = interphase::strain::Grid{0.0, 0.0, 0.5, 0.5, 3, 2};
  f.owner = {{0, 0.5}, {1, 0.25}, {-1, std::numeric_limits<double>::infinity()}, {0, 1.0}, {1, 0.0}, {0, 0.75}};
  f.particle_id = {7, 8};
  f.inside = {1, 1, 0, 1, 1, 1};
  f.ux = {0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  f.uy = {0.0, 0.0, 0.0, 0.1, 0.1, 0.1};
  const double nan = std::numeric_limits<double>::quiet_NaN();
  f.strain = {{1e-3, 0, 0}, {2e-3, 0, 0}, {nan, nan, nan}, {0, 1e-3, 0}, {0, 0, 5e-4}, {-1e-3, 1e-3, 0}};
  io::write_grid_vti(dir / "grid.vti", f);
}

/// Two frames in frames/ and the .pvd that lists them, relative to the .pvd's directory.
void write_series(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir / "frames");
  io::PvdSeries series(dir / "series.pvd");
  for (int frame = 0; frame < 2; ++frame) {
    const std::vector<double> x{0.0, 1.0 + frame, 2.0 + 2 * frame}, y{0.0, 0.0, 1.0};
    io::PolyData p;
    p.x = x;
    p.y = y;
    p.lines.add_segment(0, 1);
    p.point_data.emplace_back("radius", std::vector<double>{0.5, 0.5, 0.5});
    const std::filesystem::path file = dir / "frames" / ("frame_" + std::to_string(frame) + ".vtp");
    io::write_vtp(file, p);
    series.add(0.5 * frame, file);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: write_vtk_samples DIRECTORY\n";
    return 2;
  }
  try {
    const std::filesystem::path dir = argv[1];
    std::filesystem::create_directories(dir);
    write_particles(dir);
    write_image(dir);
    write_strain_grid(dir);
    write_series(dir);
  } catch (const std::exception& e) {
    std::cerr << "write_vtk_samples: " << e.what() << '\n';
    return 1;
  }
  return 0;
}

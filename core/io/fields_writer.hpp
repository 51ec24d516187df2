// Writing coarse-grained fields (fields::CoarseFields) as a grid CSV (x,y, then one named column
// per field: docs/reference/outputs.md) and as a binary .vti beside it for ParaView, each
// written atomically; NaN where a mean is undefined.
#pragma once

#include <cstddef>
#include <filesystem>
#include <ostream>
#include <string>

#include "../fields/continuum_fields.hpp"
#include "atomic_file.hpp"
#include "grid_writer.hpp"
#include "snapshot.hpp"
#include "vtk_xml.hpp"

namespace interphase::io {

inline void stream_fields_csv(std::ostream& out, const fields::CoarseFields& f) {
  detail::ChunkedText chunks(out);
  std::string& t = chunks.text();
  t += "x,y";
  for (const auto& name : f.names) t += ',' + name;
  t += '\n';
  for (std::size_t k = 0; k < f.grid.size(); ++k) {
    append_number(t, f.grid.x_of(k));
    t += ',';
    append_number(t, f.grid.y_of(k));
    for (const auto& column : f.columns) {
      t += ',';
      append_number(t, column[k]);
    }
    t += '\n';
    chunks.record_done();
  }
}

inline void write_fields_csv(const std::filesystem::path& path, const fields::CoarseFields& f) {
  AtomicFile file(path);
  stream_fields_csv(file.stream(), f);
  file.commit();
}

/// The fields as VTK ImageData: one point array per column (`inside` as UInt8), solid_fraction
/// the active scalars.
[[nodiscard]] inline ImageData fields_image_data(const fields::CoarseFields& f) {
  const auto& g = f.grid;
  ImageData image{g.nx, g.ny, g.x0, g.y0, g.dx, g.dy, {}, "solid_fraction", ""};
  for (std::size_t c = 0; c < f.names.size(); ++c) {
    if (f.names[c] == "inside") {
      const std::vector<double>& column = f.columns[c];
      image.point_data.push_back(DataArray::computed<std::uint8_t>(
          "inside", g.size(), 1, [&column](std::size_t k, std::span<std::uint8_t> v) { v[0] = column[k] > 0.0; }));
    } else {
      image.point_data.emplace_back(f.names[c], std::span<const double>(f.columns[c]));
    }
  }
  return image;
}

/// The fields file beside snapshot `csv`: snapshots/NAME.csv -> snapshots/NAME-fields.csv.
[[nodiscard]] inline std::filesystem::path fields_beside(const std::filesystem::path& csv) {
  std::filesystem::path p(csv);
  return p.replace_filename(p.stem().string() + "-fields.csv");
}

/// Writes the fields' grid CSV to `csv` and their .vti beside it (vti_beside).
inline void write_fields(const std::filesystem::path& csv, const fields::CoarseFields& f) {
  write_fields_csv(csv, f);
  write_vti(vti_beside(csv), fields_image_data(f));
}

}  // namespace interphase::io

// Writing strain grids: the strain grid CSV (docs/reference/outputs.md: x,y,owner,ux,uy,exx,
// eyy,exy,gamma_max,e_vol, then e1,e2,theta1_deg,ratio,inside) and a VTK ImageData file (.vti,
// XML with the values in binary, vtk_xml.hpp) for ParaView; both written atomically.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <span>
#include <sstream>
#include <string>
#include <string_view>

#include "../strain/field.hpp"
#include "atomic_file.hpp"
#include "snapshot.hpp"
#include "vtk_xml.hpp"

namespace interphase::io {

/// The columns of a grid CSV, in order. Points row by row from the lowest y, x fastest.
/// x, y, ux, uy in the snapshots' length unit (m); strains dimensionless, extension positive;
/// exy the tensor shear component; gamma_max = e1 - e2; e_vol = exx + eyy; theta1_deg the
/// direction of e1, counter-clockwise from +x; owner the id of the owning particle (Eq. 3-3),
/// -1 for none; ratio its d/r; inside 1 for a point in the sample whose strain is defined.
/// The strain columns are "nan" where inside is 0.
inline constexpr std::string_view grid_csv_header =
    "x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,e1,e2,theta1_deg,ratio,inside";

namespace detail {
/// Text built in pieces and handed to a stream about every megabyte, so that a large grid
/// never needs its whole file in memory.
class ChunkedText {
 public:
  explicit ChunkedText(std::ostream& out) : out_(out) { text_.reserve(limit + 4096); }
  ChunkedText(const ChunkedText&) = delete;
  ChunkedText& operator=(const ChunkedText&) = delete;
  ~ChunkedText() { flush(); }
  std::string& text() noexcept { return text_; }
  /// Call between records.
  void record_done() {
    if (text_.size() >= limit) flush();
  }
  void flush() {
    out_.write(text_.data(), static_cast<std::streamsize>(text_.size()));
    text_.clear();
  }

 private:
  static constexpr std::size_t limit = std::size_t{1} << 20;
  std::ostream& out_;
  std::string text_;
};
}  // namespace detail

inline void stream_grid_csv(std::ostream& out, const strain::StrainField& f) {
  detail::ChunkedText chunks(out);
  std::string& t = chunks.text();
  t += grid_csv_header;
  t += '\n';
  for (std::size_t k = 0; k < f.size(); ++k) {
    const strain::PointStrain p = f.at(k);
    append_number(t, f.grid.x_of(k));
    t += ',';
    append_number(t, f.grid.y_of(k));
    t += ',';
    append_number(t, f.owner_id(k));
    for (const double v :
         {f.ux[k], f.uy[k], p.exx, p.eyy, p.exy, p.gamma_max, p.e_vol, p.e1, p.e2, p.theta1_deg, f.owner[k].ratio}) {
      t += ',';
      append_number(t, v);
    }
    t += f.inside[k] ? ",1\n" : ",0\n";
    chunks.record_done();
  }
}

[[nodiscard]] inline std::string grid_csv_text(const strain::StrainField& f) {
  std::ostringstream s;
  stream_grid_csv(s, f);
  return s.str();
}

inline void write_grid_csv(const std::filesystem::path& path, const strain::StrainField& f) {
  AtomicFile file(path);
  stream_grid_csv(file.stream(), f);
  file.commit();
}

/// The VTK ImageData of a field (vtk_xml.hpp): the grid as a one-slice image (origin, spacing),
/// point arrays displacement (ux, uy, 0), exx, eyy, exy, gamma_max, e_vol, e1, e2, theta1_deg,
/// ratio (Float64), owner (Int64) and inside (UInt8), with the CSV's values: the binary block
/// carries NaN, so the strain arrays are NaN where inside is 0, as in the CSV. The arrays are
/// computed from `f` as the file is written: `f` must outlive the ImageData's writing.
[[nodiscard]] inline ImageData grid_image_data(const strain::StrainField& f) {
  const auto& g = f.grid;
  ImageData image{g.nx, g.ny, g.x0, g.y0, g.dx, g.dy, {}, "gamma_max", "displacement"};
  const auto scalar = [&](std::string name, auto value) {
    image.point_data.push_back(DataArray::computed<double>(
        std::move(name), f.size(), 1, [value](std::size_t k, std::span<double> v) { v[0] = value(k); }));
  };
  const auto strain_array = [&](std::string name, double strain::PointStrain::*member) {
    scalar(std::move(name), [&f, member](std::size_t k) { return f.at(k).*member; });
  };
  image.point_data.push_back(
      DataArray::computed<double>("displacement", f.size(), 3, [&f](std::size_t k, std::span<double> v) {
        v[0] = f.ux[k];
        v[1] = f.uy[k];
        v[2] = 0.0;
      }));
  strain_array("exx", &strain::PointStrain::exx);
  strain_array("eyy", &strain::PointStrain::eyy);
  strain_array("exy", &strain::PointStrain::exy);
  strain_array("gamma_max", &strain::PointStrain::gamma_max);
  strain_array("e_vol", &strain::PointStrain::e_vol);
  strain_array("e1", &strain::PointStrain::e1);
  strain_array("e2", &strain::PointStrain::e2);
  strain_array("theta1_deg", &strain::PointStrain::theta1_deg);
  scalar("ratio", [&f](std::size_t k) { return f.owner[k].ratio; });
  image.point_data.push_back(DataArray::computed<std::int64_t>(
      "owner", f.size(), 1, [&f](std::size_t k, std::span<std::int64_t> v) { v[0] = f.owner_id(k); }));
  image.point_data.emplace_back("inside", f.inside);
  return image;
}

/// Writes the .vti of a field (grid_image_data): binary, appended (vtk_xml.hpp).
inline void stream_grid_vti(std::ostream& out, const strain::StrainField& f) { stream_vti(out, grid_image_data(f)); }

/// The bytes of the .vti of a field (stream_grid_vti): XML with a binary block, not text.
[[nodiscard]] inline std::string grid_vti_text(const strain::StrainField& f) {
  std::ostringstream s;
  stream_grid_vti(s, f);
  return s.str();
}

/// Writes the .vti of a field to `path` atomically (stream_grid_vti).
inline void write_grid_vti(const std::filesystem::path& path, const strain::StrainField& f) {
  AtomicFile file(path);
  stream_grid_vti(file.stream(), f);
  file.commit();
}

/// The .vti written beside a grid CSV: the same name with the extension .vti.
[[nodiscard]] inline std::filesystem::path vti_beside(const std::filesystem::path& csv) {
  return std::filesystem::path(csv).replace_extension(".vti");
}

}  // namespace interphase::io

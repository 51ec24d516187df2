// Writing strain grids: the strain grid CSV (docs/reference/outputs.md: x,y,owner,ux,uy,exx,
// eyy,exy,gamma_max,e_vol, then e1,e2,theta1_deg,ratio,inside) and a VTK ImageData file (.vti,
// XML, ASCII) for ParaView; both written atomically.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <ostream>
#include <sstream>
#include <string>
#include <string_view>

#include "../strain/field.hpp"
#include "atomic_file.hpp"
#include "snapshot.hpp"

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
inline void append_finite(std::string& t, double v) { append_number(t, std::isfinite(v) ? v : 0.0); }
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

/// The VTK ImageData file of a field: the grid as a one-slice image (origin, spacing), point
/// arrays displacement (3 components), exx, eyy, exy, gamma_max, e_vol, e1, e2, theta1_deg,
/// ratio, owner and inside. VTK's ASCII reader cannot parse NaN, so values that are NaN in
/// the CSV are written as 0 here: use `inside` (Threshold >= 1) to hide masked points.
inline void stream_grid_vti(std::ostream& out, const strain::StrainField& f) {
  const auto& g = f.grid;
  detail::ChunkedText chunks(out);
  std::string& t = chunks.text();
  const auto numbers = [&](std::initializer_list<double> values) {
    bool first = true;
    for (const double v : values) {
      if (!first) t += ' ';
      detail::append_finite(t, v);
      first = false;
    }
  };
  const std::string extent = "0 " + std::to_string(g.nx - 1) + " 0 " + std::to_string(g.ny - 1) + " 0 0";
  t += "<?xml version=\"1.0\"?>\n<VTKFile type=\"ImageData\" version=\"1.0\" byte_order=\"LittleEndian\">\n";
  t += "  <ImageData WholeExtent=\"" + extent + "\" Origin=\"";
  numbers({g.x0, g.y0, 0.0});
  t += "\" Spacing=\"";
  numbers({g.dx, g.dy, g.dx});
  t += "\">\n    <Piece Extent=\"" + extent + "\">\n      <PointData Scalars=\"gamma_max\" Vectors=\"displacement\">\n";
  const auto array = [&](std::string_view type, std::string_view name, int components, auto&& value) {
    t += "        <DataArray type=\"" + std::string(type) + "\" Name=\"" + std::string(name) +
         "\" NumberOfComponents=\"" + std::to_string(components) + "\" format=\"ascii\">\n";
    for (std::size_t k = 0; k < f.size(); ++k) {
      value(k);
      t += (k + 1) % 8 == 0 || k + 1 == f.size() ? '\n' : ' ';
      chunks.record_done();
    }
    t += "        </DataArray>\n";
  };
  const auto scalar = [&](std::string_view name, double strain::PointStrain::*member) {
    array("Float64", name, 1, [&](std::size_t k) { detail::append_finite(t, f.at(k).*member); });
  };
  array("Float64", "displacement", 3, [&](std::size_t k) { numbers({f.ux[k], f.uy[k], 0.0}); });
  scalar("exx", &strain::PointStrain::exx);
  scalar("eyy", &strain::PointStrain::eyy);
  scalar("exy", &strain::PointStrain::exy);
  scalar("gamma_max", &strain::PointStrain::gamma_max);
  scalar("e_vol", &strain::PointStrain::e_vol);
  scalar("e1", &strain::PointStrain::e1);
  scalar("e2", &strain::PointStrain::e2);
  scalar("theta1_deg", &strain::PointStrain::theta1_deg);
  array("Float64", "ratio", 1, [&](std::size_t k) { detail::append_finite(t, f.owner[k].ratio); });
  array("Int64", "owner", 1, [&](std::size_t k) { append_number(t, f.owner_id(k)); });
  array("UInt8", "inside", 1, [&](std::size_t k) { t += f.inside[k] ? '1' : '0'; });
  t += "      </PointData>\n      <CellData>\n      </CellData>\n    </Piece>\n  </ImageData>\n</VTKFile>\n";
}

[[nodiscard]] inline std::string grid_vti_text(const strain::StrainField& f) {
  std::ostringstream s;
  stream_grid_vti(s, f);
  return s.str();
}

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

// VTK XML files for ParaView: PolyData (.vtp: particles as points, contacts as lines), ImageData
// (.vti: a 2D grid as a one-slice image) and the .pvd collection that makes a run's files one
// time series. Binary, so that values survive exactly (NaN included) and files stay small: every
// data array goes to one <AppendedData encoding="raw"> block after the XML, each preceded by its
// byte count as a UInt64 (header_type="UInt64"), at the `offset` its DataArray element gives,
// counted from the first byte after the block's `_`. Written atomically (atomic_file.hpp).
#pragma once

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <concepts>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <functional>
#include <memory>
#include <ostream>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "atomic_file.hpp"

namespace interphase::io {

// The values are written as they lie in memory and the files say byte_order="LittleEndian".
static_assert(std::endian::native == std::endian::little, "vtk_xml.hpp writes little-endian memory as it is");

/// The element types a DataArray can hold, named as VTK names them.
enum class VtkType { Float64, Float32, Int64, Int32, UInt8 };

/// The C++ types of VtkType: double, float, std::int64_t, std::int32_t, std::uint8_t.
template <class T>
concept VtkValue = std::is_same_v<T, double> || std::is_same_v<T, float> || std::is_same_v<T, std::int64_t> ||
    std::is_same_v<T, std::int32_t> || std::is_same_v<T, std::uint8_t>;

/// The VtkType of a C++ value type.
template <VtkValue T>
inline constexpr VtkType vtk_type_of = std::is_same_v<T, double>         ? VtkType::Float64
                                       : std::is_same_v<T, float>        ? VtkType::Float32
                                       : std::is_same_v<T, std::int64_t> ? VtkType::Int64
                                       : std::is_same_v<T, std::int32_t> ? VtkType::Int32
                                                                         : VtkType::UInt8;

/// The name of a type in a DataArray's `type` attribute.
[[nodiscard]] constexpr std::string_view vtk_type_name(VtkType t) noexcept {
  switch (t) {
    case VtkType::Float64:
      return "Float64";
    case VtkType::Float32:
      return "Float32";
    case VtkType::Int64:
      return "Int64";
    case VtkType::Int32:
      return "Int32";
    case VtkType::UInt8:
      return "UInt8";
  }
  return "";
}

/// The bytes of one value of a type.
[[nodiscard]] constexpr std::size_t vtk_type_size(VtkType t) noexcept {
  switch (t) {
    case VtkType::Float64:
    case VtkType::Int64:
      return 8;
    case VtkType::Float32:
    case VtkType::Int32:
      return 4;
    case VtkType::UInt8:
      return 1;
  }
  return 0;
}

/// A named array of tuples of 1 or 3 values (a scalar or a vector per point or cell), in one of
/// three forms: a view of values that live elsewhere (from a span or an lvalue vector: no copy;
/// they must outlive the writing), values it owns (from a moved-in vector: no copy either), or
/// values computed tuple by tuple while the file is written (`computed`), for quantities that
/// exist nowhere as an array. Copies share the values. Floating-point values may be NaN or
/// infinite: the binary block carries them, and ParaView reads them as such.
class DataArray {
 public:
  /// Views `values`, `components` values per tuple. Throws std::invalid_argument for components
  /// other than 1 or 3, or a size that is not a multiple of components.
  template <VtkValue T>
  DataArray(std::string name, std::span<const T> values, int components = 1)
      : DataArray(std::move(name), vtk_type_of<T>, components, values.size()) {
    bytes_ = std::as_bytes(values);
  }
  /// Views `values` (see the span constructor above).
  template <VtkValue T>
  DataArray(std::string name, std::span<T> values, int components = 1)
      : DataArray(std::move(name), std::span<const T>(values), components) {}
  /// Views the values of `values` (see the span constructor); the vector must outlive the writing.
  template <VtkValue T>
  DataArray(std::string name, const std::vector<T>& values, int components = 1)
      : DataArray(std::move(name), std::span<const T>(values), components) {}
  /// Takes `values` over (moved, not copied).
  template <VtkValue T>
  DataArray(std::string name, std::vector<T>&& values, int components = 1)
      : DataArray(std::move(name), vtk_type_of<T>, components, values.size()) {
    const auto owned = std::make_shared<const std::vector<T>>(std::move(values));
    bytes_ = std::as_bytes(std::span<const T>(*owned));
    owned_ = owned;
  }

  /// An array of `tuples` tuples of `components` values of type T, computed as the file is
  /// written: `fill(k, tuple)` sets the `components` values of `tuple` (a std::span<T>) to those
  /// of tuple k. Called once per tuple, in order; what it reads must outlive the writing.
  template <VtkValue T, std::invocable<std::size_t, std::span<T>> Fill>
  [[nodiscard]] static DataArray computed(std::string name, std::size_t tuples, int components, Fill fill) {
    DataArray a(std::move(name), vtk_type_of<T>, components, tuples * static_cast<std::size_t>(components));
    a.fill_ = [fill = std::move(fill), components](std::size_t first, std::size_t count, std::byte* out) mutable {
      T tuple[3] = {};
      const std::size_t tuple_bytes = sizeof(T) * static_cast<std::size_t>(components);
      for (std::size_t k = 0; k < count; ++k) {
        fill(first + k, std::span<T>(tuple, static_cast<std::size_t>(components)));
        std::memcpy(out + k * tuple_bytes, tuple, tuple_bytes);
      }
    };
    return a;
  }

  /// The array's name, as ParaView lists it.
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// The type of its values.
  [[nodiscard]] VtkType type() const noexcept { return type_; }
  /// Values per tuple: 1 or 3.
  [[nodiscard]] int components() const noexcept { return components_; }
  /// The number of tuples (points or cells it describes).
  [[nodiscard]] std::size_t tuples() const noexcept { return values_ / static_cast<std::size_t>(components_); }
  /// The size of its values in the appended block, without the UInt64 count before them.
  [[nodiscard]] std::size_t byte_count() const noexcept { return values_ * vtk_type_size(type_); }

  /// Writes the values' bytes, byte_count() of them, and nothing else. A computed array is
  /// filled a block of tuples at a time, so it never stands whole in memory.
  void write_bytes(std::ostream& out) const {
    if (!fill_) {
      out.write(reinterpret_cast<const char*>(bytes_.data()), static_cast<std::streamsize>(bytes_.size()));
      return;
    }
    const std::size_t tuple_bytes = vtk_type_size(type_) * static_cast<std::size_t>(components_);
    constexpr std::size_t block_tuples = 8192;
    std::vector<std::byte> block(std::min(block_tuples, tuples()) * tuple_bytes);
    for (std::size_t first = 0; first < tuples(); first += block_tuples) {
      const std::size_t count = std::min(block_tuples, tuples() - first);
      fill_(first, count, block.data());
      out.write(reinterpret_cast<const char*>(block.data()), static_cast<std::streamsize>(count * tuple_bytes));
    }
  }

 private:
  DataArray(std::string name, VtkType type, int components, std::size_t values)
      : name_(std::move(name)), type_(type), components_(components), values_(values) {
    if (components != 1 && components != 3)
      throw std::invalid_argument("VTK array " + name_ + ": components must be 1 or 3, got " +
                                  std::to_string(components));
    if (values % static_cast<std::size_t>(components) != 0)
      throw std::invalid_argument("VTK array " + name_ + ": " + std::to_string(values) +
                                  " values are not a whole number of " + std::to_string(components) + "-tuples");
  }

  std::string name_;
  VtkType type_;
  int components_;
  std::size_t values_;                 ///< tuples * components
  std::span<const std::byte> bytes_;   ///< viewed or owned values; empty for a computed array
  std::shared_ptr<const void> owned_;  ///< keeps a moved-in vector alive; null for a view
  std::function<void(std::size_t first, std::size_t count, std::byte* out)> fill_;  ///< set for computed
};

/// Line cells of a PolyData: segments (a contact between two particles) or polylines of several
/// points, stored as VTK stores them: the point indices of all cells one after the other
/// (connectivity) and, per cell, one past its last index there (offsets).
class LineCells {
 public:
  /// Adds the segment from point a to point b.
  void add_segment(std::int64_t a, std::int64_t b) {
    connectivity_.push_back(a);
    connectivity_.push_back(b);
    offsets_.push_back(static_cast<std::int64_t>(connectivity_.size()));
  }
  /// Adds the polyline through `points`, in order. Throws std::invalid_argument for fewer than two.
  void add_polyline(std::span<const std::int64_t> points) {
    if (points.size() < 2) throw std::invalid_argument("VTK polyline: needs at least two points");
    connectivity_.insert(connectivity_.end(), points.begin(), points.end());
    offsets_.push_back(static_cast<std::int64_t>(connectivity_.size()));
  }
  /// The number of cells.
  [[nodiscard]] std::size_t size() const noexcept { return offsets_.size(); }
  /// The point indices of all cells, cell after cell.
  [[nodiscard]] const std::vector<std::int64_t>& connectivity() const noexcept { return connectivity_; }
  /// Per cell, one past its last entry in connectivity().
  [[nodiscard]] const std::vector<std::int64_t>& offsets() const noexcept { return offsets_; }

 private:
  std::vector<std::int64_t> connectivity_, offsets_;
};

/// Points in the plane with vertex and line cells, for a .vtp. Points are (x[k], y[k], 0), written
/// as 3-component Float64. Cells are numbered as VTK numbers them: the vertices first (cell k is
/// point k's vertex when `vertex_per_point` is set), then the lines in the order added; so each
/// cell_data array has (vertex_per_point ? points : 0) + lines.size() tuples, in that order.
struct PolyData {
  std::span<const double> x, y;                ///< point coordinates; viewed, so they must outlive the writing
  bool vertex_per_point = true;                ///< one vertex cell per point, so that ParaView draws the points
  LineCells lines;                             ///< line cells between points (indices into x, y)
  std::vector<DataArray> point_data;           ///< one tuple per point
  std::vector<DataArray> cell_data;            ///< one tuple per cell, vertices first (see above)
  std::string active_scalars, active_vectors;  ///< point arrays ParaView shows by default; empty for none

  /// The number of points.
  [[nodiscard]] std::size_t points() const noexcept { return x.size(); }
  /// The number of cells: vertices and lines.
  [[nodiscard]] std::size_t cells() const noexcept { return (vertex_per_point ? points() : 0) + lines.size(); }
};

/// A 2D grid of nx x ny points as a one-slice image, for a .vti: point (i, j) at
/// (x0 + i dx, y0 + j dy, 0), points stored row by row from j = 0, i fastest (VTK's order).
struct ImageData {
  std::int32_t nx = 0, ny = 0;                 ///< points along x and y, at least 1 each
  double x0 = 0.0, y0 = 0.0;                   ///< the first point
  double dx = 1.0, dy = 1.0;                   ///< spacing; dx is also written as the (unused) z spacing
  std::vector<DataArray> point_data;           ///< nx * ny tuples each
  std::string active_scalars, active_vectors;  ///< point arrays ParaView shows by default; empty for none

  /// The number of points.
  [[nodiscard]] std::size_t points() const noexcept {
    return static_cast<std::size_t>(std::max(nx, 0)) * static_cast<std::size_t>(std::max(ny, 0));
  }
};

/// One file of a .pvd collection.
struct PvdEntry {
  double timestep = 0.0;  ///< the time ParaView shows it at
  int part = 0;           ///< which part of the scene at that time (0 when there is one file per time)
  std::string file;       ///< the file, relative to the .pvd's directory, '/' separated
};

namespace detail {

/// `text` with the characters XML gives meaning to in an attribute value replaced by entities.
[[nodiscard]] inline std::string xml_escaped(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// The shortest text that reads back to the same double. Throws std::invalid_argument for a
/// value that is not finite: the XML attributes it is for (origin, spacing, time) must be numbers.
[[nodiscard]] inline std::string attribute_number(double v, std::string_view what) {
  if (!std::isfinite(v)) throw std::invalid_argument("VTK file: " + std::string(what) + " must be finite");
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof buf, v).ptr};
}

/// The XML part and the appended block of one file, built together: each array added gets the
/// offset that the bytes before it in the block make, so offsets and block cannot disagree.
class AppendedFile {
 public:
  /// Appends a DataArray element for `a` at `indent` spaces and queues its values.
  void array(const DataArray& a, int indent) {
    xml_.append(static_cast<std::size_t>(indent), ' ');
    xml_ += "<DataArray type=\"";
    xml_ += vtk_type_name(a.type());
    xml_ += "\" Name=\"" + xml_escaped(a.name()) + "\" NumberOfComponents=\"" + std::to_string(a.components()) +
            "\" format=\"appended\" offset=\"" + std::to_string(next_offset_) + "\"/>\n";
    next_offset_ += sizeof(std::uint64_t) + a.byte_count();
    arrays_.push_back(a);
  }
  /// Appends a section `<tag attributes>` holding `arrays`, one tuple per `tuples`. Throws
  /// std::invalid_argument for an array of another length, or two arrays of one name.
  void section(std::string_view tag, std::string_view attributes, std::span<const DataArray> arrays, std::size_t tuples,
               int indent) {
    for (std::size_t i = 0; i < arrays.size(); ++i) {
      if (arrays[i].tuples() != tuples)
        throw std::invalid_argument("VTK " + std::string(tag) + " array " + arrays[i].name() + ": " +
                                    std::to_string(arrays[i].tuples()) + " tuples for " + std::to_string(tuples));
      for (std::size_t j = 0; j < i; ++j)
        if (arrays[j].name() == arrays[i].name())
          throw std::invalid_argument("VTK " + std::string(tag) + ": two arrays named " + arrays[i].name());
    }
    open(tag, attributes, indent);
    for (const DataArray& a : arrays) array(a, indent + 2);
    close(tag, indent);
  }
  /// Appends `<tag attributes>` on a line of its own.
  void open(std::string_view tag, std::string_view attributes, int indent) {
    xml_.append(static_cast<std::size_t>(indent), ' ');
    xml_ += '<';
    xml_ += tag;
    xml_ += attributes;
    xml_ += ">\n";
  }
  /// Appends `</tag>` on a line of its own.
  void close(std::string_view tag, int indent) {
    xml_.append(static_cast<std::size_t>(indent), ' ');
    xml_ += "</";
    xml_ += tag;
    xml_ += ">\n";
  }
  /// Writes the file: the VTKFile element of `type` around the XML added, then the block.
  void write(std::ostream& out, std::string_view type) const {
    std::string head = "<?xml version=\"1.0\"?>\n<VTKFile type=\"";
    head += type;
    head += "\" version=\"1.0\" byte_order=\"LittleEndian\" header_type=\"UInt64\">\n";
    out << head << xml_ << "  <AppendedData encoding=\"raw\">\n   _";
    for (const DataArray& a : arrays_) {
      const std::uint64_t count = a.byte_count();
      char count_bytes[sizeof count];
      std::memcpy(count_bytes, &count, sizeof count);
      out.write(count_bytes, sizeof count);
      a.write_bytes(out);
    }
    out << "\n  </AppendedData>\n</VTKFile>\n";
  }

 private:
  std::string xml_;                ///< the elements inside VTKFile, before AppendedData
  std::vector<DataArray> arrays_;  ///< the arrays in block order
  std::size_t next_offset_ = 0;    ///< where the next array's count goes in the block
};

/// ` Scalars="..." Vectors="..."` for the names given.
[[nodiscard]] inline std::string active_attributes(const std::string& scalars, const std::string& vectors) {
  std::string a;
  if (!scalars.empty()) a += " Scalars=\"" + xml_escaped(scalars) + "\"";
  if (!vectors.empty()) a += " Vectors=\"" + xml_escaped(vectors) + "\"";
  return a;
}

/// The Int64 array 0, 1, ..., n-1 (start = 0) or 1, 2, ..., n (start = 1): the vertex cells'
/// connectivity and offsets, which are never stored.
[[nodiscard]] inline DataArray counting(std::string name, std::size_t n, std::int64_t start) {
  return DataArray::computed<std::int64_t>(std::move(name), n, 1, [start](std::size_t k, std::span<std::int64_t> v) {
    v[0] = static_cast<std::int64_t>(k) + start;
  });
}

}  // namespace detail

/// Writes `p` as a VTK XML PolyData file (.vtp). Throws std::invalid_argument for x and y of
/// different lengths, a line through a point that does not exist, or an array whose number of
/// tuples is not that of the points (point_data) or cells (cell_data).
inline void stream_vtp(std::ostream& out, const PolyData& p) {
  if (p.x.size() != p.y.size())
    throw std::invalid_argument("VTK PolyData: " + std::to_string(p.x.size()) + " x but " + std::to_string(p.y.size()) +
                                " y");
  const auto n = static_cast<std::int64_t>(p.points());
  for (const std::int64_t k : p.lines.connectivity())
    if (k < 0 || k >= n)
      throw std::invalid_argument("VTK PolyData: line through point " + std::to_string(k) + " of " + std::to_string(n));
  const std::size_t verts = p.vertex_per_point ? p.points() : 0;
  detail::AppendedFile f;
  f.open("PolyData", "", 2);
  f.open("Piece",
         " NumberOfPoints=\"" + std::to_string(p.points()) + "\" NumberOfVerts=\"" + std::to_string(verts) +
             "\" NumberOfLines=\"" + std::to_string(p.lines.size()) + "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\"",
         4);
  f.section("PointData", detail::active_attributes(p.active_scalars, p.active_vectors), p.point_data, p.points(), 6);
  f.section("CellData", "", p.cell_data, p.cells(), 6);
  const DataArray points =
      DataArray::computed<double>("Points", p.points(), 3, [&](std::size_t k, std::span<double> v) {
        v[0] = p.x[k];
        v[1] = p.y[k];
        v[2] = 0.0;
      });
  f.section("Points", "", std::span(&points, 1), p.points(), 6);
  if (verts > 0) {
    const DataArray cells[] = {detail::counting("connectivity", verts, 0), detail::counting("offsets", verts, 1)};
    f.open("Verts", "", 6);
    for (const DataArray& a : cells) f.array(a, 8);
    f.close("Verts", 6);
  }
  if (p.lines.size() > 0) {
    f.open("Lines", "", 6);
    f.array(DataArray("connectivity", p.lines.connectivity()), 8);
    f.array(DataArray("offsets", p.lines.offsets()), 8);
    f.close("Lines", 6);
  }
  f.close("Piece", 4);
  f.close("PolyData", 2);
  f.write(out, "PolyData");
}

/// Writes `p` to `path` atomically (stream_vtp).
inline void write_vtp(const std::filesystem::path& path, const PolyData& p) {
  AtomicFile file(path);
  stream_vtp(file.stream(), p);
  file.commit();
}

/// Writes `image` as a VTK XML ImageData file (.vti), WholeExtent "0 nx-1 0 ny-1 0 0". Throws
/// std::invalid_argument for nx or ny under 1, a non-finite origin or spacing, or an array whose
/// number of tuples is not nx * ny.
inline void stream_vti(std::ostream& out, const ImageData& image) {
  if (image.nx < 1 || image.ny < 1)
    throw std::invalid_argument("VTK ImageData: " + std::to_string(image.nx) + " x " + std::to_string(image.ny) +
                                " points; needs at least 1 x 1");
  const std::string extent = "0 " + std::to_string(image.nx - 1) + " 0 " + std::to_string(image.ny - 1) + " 0 0";
  const std::string dx = detail::attribute_number(image.dx, "spacing");
  detail::AppendedFile f;
  f.open("ImageData",
         " WholeExtent=\"" + extent + "\" Origin=\"" + detail::attribute_number(image.x0, "origin") + ' ' +
             detail::attribute_number(image.y0, "origin") + " 0\" Spacing=\"" + dx + ' ' +
             detail::attribute_number(image.dy, "spacing") + ' ' + dx + '"',
         2);
  f.open("Piece", " Extent=\"" + extent + '"', 4);
  f.section("PointData", detail::active_attributes(image.active_scalars, image.active_vectors), image.point_data,
            image.points(), 6);
  f.section("CellData", "", {}, 0, 6);
  f.close("Piece", 4);
  f.close("ImageData", 2);
  f.write(out, "ImageData");
}

/// Writes `image` to `path` atomically (stream_vti).
inline void write_vti(const std::filesystem::path& path, const ImageData& image) {
  AtomicFile file(path);
  stream_vti(file.stream(), image);
  file.commit();
}

/// Writes a .pvd: a VTK Collection of `entries`, in the order given. Throws
/// std::invalid_argument for a timestep that is not finite.
inline void stream_pvd(std::ostream& out, std::span<const PvdEntry> entries) {
  std::string t = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n";
  for (const PvdEntry& e : entries)
    t += "    <DataSet timestep=\"" + detail::attribute_number(e.timestep, "timestep") + "\" group=\"\" part=\"" +
         std::to_string(e.part) + "\" file=\"" + detail::xml_escaped(e.file) + "\"/>\n";
  t += "  </Collection>\n</VTKFile>\n";
  out << t;
}

/// Writes `entries` to `path` atomically (stream_pvd).
inline void write_pvd(const std::filesystem::path& path, std::span<const PvdEntry> entries) {
  AtomicFile file(path);
  stream_pvd(file.stream(), entries);
  file.commit();
}

/// The .pvd of a run's series of files: the run adds each file once written, and the .pvd is
/// rewritten whole and atomically at each addition, so that it always lists exactly the files
/// written so far, even if the run is interrupted. The series starts empty: its first addition
/// replaces whatever .pvd was at the path.
class PvdSeries {
 public:
  /// A series written to `pvd` (nothing is written before the first add).
  explicit PvdSeries(std::filesystem::path pvd) : pvd_(std::move(pvd)) {}

  /// A file of one time step and the part it shows.
  struct File {
    std::filesystem::path path;
    int part = 0;
  };

  /// Adds `file`, the path a file was written to (absolute, or relative to the current
  /// directory as was `pvd`), at `timestep` and `part`, then rewrites the .pvd (add(timestep,
  /// files)).
  void add(double timestep, const std::filesystem::path& file, int part = 0) {
    const File one{file, part};
    add(timestep, std::span<const File>(&one, 1));
  }
  /// Adds every one of `files` at `timestep`, then rewrites the .pvd once. The .pvd names each
  /// relative to its own directory (lexically: both paths made absolute, no links resolved), or
  /// absolute where there is no relative path (another root).
  void add(double timestep, std::span<const File> files) {
    const std::filesystem::path directory = std::filesystem::absolute(pvd_).lexically_normal().parent_path();
    const std::size_t before = entries_.size();
    for (const File& f : files) {
      const std::filesystem::path target = std::filesystem::absolute(f.path).lexically_normal();
      std::filesystem::path relative = target.lexically_relative(directory);
      if (relative.empty()) relative = target;
      entries_.push_back({timestep, f.part, relative.generic_string()});
    }
    try {
      write_pvd(pvd_, entries_);
    } catch (...) {
      entries_.resize(before);  // entries() stays what the .pvd on disk lists
      throw;
    }
  }
  /// The entries so far, in the order added.
  [[nodiscard]] const std::vector<PvdEntry>& entries() const noexcept { return entries_; }
  /// Where the .pvd goes.
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return pvd_; }

 private:
  std::filesystem::path pvd_;
  std::vector<PvdEntry> entries_;
};

}  // namespace interphase::io

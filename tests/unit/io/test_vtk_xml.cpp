// The VTK XML writers (core/io/vtk_xml.hpp): files written to a scratch directory and read back
// with a small parser of their own, checking the XML's counts and offsets against the appended
// block, and the values there. (tests/vtk/ checks the same kind of files with VTK's readers.)
#include <catch2/catch.hpp>

#include <unistd.h>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <interphase/core/io/vtk_xml.hpp>

#include "vtk_appended.hpp"

using namespace interphase;
using namespace interphase::testing;

// Named, not anonymous: the files of io/ compile as one translation unit.
namespace vtk_xml_reading {

/// A directory of its own for one test, removed with everything in it at the end.
struct ScratchDirectory {
  std::filesystem::path path;
  explicit ScratchDirectory(const std::string& name)
      : path(std::filesystem::temp_directory_path() / ("interphase-" + name + "-" + std::to_string(::getpid()))) {
    std::filesystem::remove_all(path);
    std::filesystem::create_directories(path);
  }
  ScratchDirectory(const ScratchDirectory&) = delete;
  ScratchDirectory& operator=(const ScratchDirectory&) = delete;
  ~ScratchDirectory() {
    std::error_code ignored;
    std::filesystem::remove_all(path, ignored);
  }
};

/// What lies between `<tag` and `</tag>` (or the element's `/>`), starting at the tag.
[[nodiscard]] std::string_view element(std::string_view xml, std::string_view tag) {
  const auto with_attributes = xml.find("<" + std::string(tag) + ' ');
  const auto begin =
      with_attributes != std::string_view::npos ? with_attributes : xml.find("<" + std::string(tag) + '>');
  REQUIRE(begin != std::string_view::npos);
  const auto close = xml.find("</" + std::string(tag) + '>', begin);
  return xml.substr(begin, close == std::string_view::npos ? xml.find("/>", begin) + 2 - begin : close - begin);
}

/// True if every start tag in `xml` is closed in order, allowing `left_open` (outermost first)
/// to stay open at the end; declarations (<?...?>) and empty elements (<.../>) need no closing.
[[nodiscard]] bool tags_match(std::string_view xml, const std::vector<std::string>& left_open) {
  std::vector<std::string> open;
  for (auto at = xml.find('<'); at != std::string_view::npos; at = xml.find('<', at + 1)) {
    const auto end = xml.find('>', at);
    if (end == std::string_view::npos) return false;
    const std::string_view tag = xml.substr(at + 1, end - at - 1);
    if (tag.starts_with('?') || tag.ends_with('/')) continue;
    if (tag.starts_with('/')) {
      if (open.empty() || open.back() != tag.substr(1)) return false;
      open.pop_back();
    } else {
      open.emplace_back(tag.substr(0, tag.find(' ')));
    }
  }
  return open == left_open;
}

/// Checks that the arrays follow one another in the block, each at the offset where the one
/// before it ends, and that the last ends where the block does.
void check_block_layout(const AppendedFile& f) {
  std::size_t next = 0;
  for (const std::size_t offset : f.offsets()) {
    CHECK(offset == next);
    next = offset + sizeof(std::uint64_t) + f.count_at(offset);
  }
  CHECK(next == f.block.size());
}

}  // namespace vtk_xml_reading

using namespace vtk_xml_reading;

TEST_CASE("A .vtp holds points, vertex and line cells and point and cell arrays, at the offsets its XML gives",
          "[io]") {
  const ScratchDirectory dir("vtk-xml-vtp");
  const std::vector<double> x{0.0, 1.0, 2.0, 3.0, 4.5}, y{0.5, -1.0, 2.25, 0.0, 1e-9};
  const std::vector<double> radius{0.1, 0.2, 0.3, 0.4, 0.5};
  const std::vector<std::int32_t> phase{3, 1, 4, 1, 5};
  io::PolyData p;
  p.x = x;
  p.y = y;
  p.lines.add_segment(0, 1);
  p.lines.add_segment(3, 4);
  const std::vector<std::int64_t> chain{1, 2, 3};
  p.lines.add_polyline(chain);
  p.point_data.emplace_back("radius", radius);
  p.point_data.emplace_back("velocity", std::vector<double>{1, 2, 0, 3, 4, 0, 5, 6, 0, 7, 8, 0, 9, 10, 0}, 3);
  p.point_data.emplace_back("phase", std::span(phase));
  p.point_data.emplace_back("small", std::vector<float>{0.5f, 1.5f, 2.5f, 3.5f, 4.5f});
  p.cell_data.emplace_back("fn", std::vector<double>{0, 0, 0, 0, 0, 10.0, 20.0, 30.0});
  p.cell_data.emplace_back("kind", std::vector<std::uint8_t>{0, 0, 0, 0, 0, 1, 1, 2});
  p.active_scalars = "radius";
  REQUIRE(p.cells() == 8);
  io::write_vtp(dir.path / "net.vtp", p);

  const AppendedFile f = AppendedFile::read(dir.path / "net.vtp");
  CHECK(f.bytes.rfind("<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\"", 0) == 0);
  const std::string_view head = element(f.xml, "VTKFile");
  CHECK(attribute(head, "version") == "1.0");
  CHECK(attribute(head, "byte_order") == "LittleEndian");
  CHECK(attribute(head, "header_type") == "UInt64");
  CHECK(tags_match(f.xml, {"VTKFile"}));
  CHECK(tags_match(f.bytes.substr(0, f.bytes.find("<AppendedData")) + "</VTKFile>", {}));
  check_block_layout(f);

  const std::string_view piece = element(f.xml, "Piece");
  CHECK(attribute(piece, "NumberOfPoints") == "5");
  CHECK(attribute(piece, "NumberOfVerts") == "5");
  CHECK(attribute(piece, "NumberOfLines") == "3");
  CHECK(attribute(piece, "NumberOfPolys") == "0");
  CHECK(attribute(piece, "NumberOfStrips") == "0");
  CHECK(attribute(element(f.xml, "PointData"), "Scalars") == "radius");

  const std::string_view points = data_array(element(f.xml, "Points"), "Points");
  CHECK(attribute(points, "type") == "Float64");
  CHECK(attribute(points, "NumberOfComponents") == "3");
  CHECK(attribute(points, "format") == "appended");
  CHECK(f.values<double>(points) == std::vector<double>{0, 0.5, 0, 1, -1, 0, 2, 2.25, 0, 3, 0, 0, 4.5, 1e-9, 0});

  const std::string_view verts = element(f.xml, "Verts");
  CHECK(attribute(data_array(verts, "connectivity"), "type") == "Int64");
  CHECK(f.values<std::int64_t>(data_array(verts, "connectivity")) == std::vector<std::int64_t>{0, 1, 2, 3, 4});
  CHECK(f.values<std::int64_t>(data_array(verts, "offsets")) == std::vector<std::int64_t>{1, 2, 3, 4, 5});
  const std::string_view lines = element(f.xml, "Lines");
  CHECK(f.values<std::int64_t>(data_array(lines, "connectivity")) == std::vector<std::int64_t>{0, 1, 3, 4, 1, 2, 3});
  CHECK(f.values<std::int64_t>(data_array(lines, "offsets")) == std::vector<std::int64_t>{2, 4, 7});

  const std::string_view point_data = element(f.xml, "PointData");
  CHECK(f.values<double>(data_array(point_data, "radius")) == radius);
  CHECK(attribute(data_array(point_data, "velocity"), "NumberOfComponents") == "3");
  CHECK(f.values<double>(data_array(point_data, "velocity")).size() == 15);
  CHECK(f.values<double>(data_array(point_data, "velocity"))[4] == 4.0);
  CHECK(attribute(data_array(point_data, "phase"), "type") == "Int32");
  CHECK(f.values<std::int32_t>(data_array(point_data, "phase")) == phase);
  CHECK(attribute(data_array(point_data, "small"), "type") == "Float32");
  CHECK(f.values<float>(data_array(point_data, "small"))[3] == 3.5f);
  const std::string_view cell_data = element(f.xml, "CellData");
  CHECK(f.values<double>(data_array(cell_data, "fn")) == std::vector<double>{0, 0, 0, 0, 0, 10, 20, 30});
  CHECK(attribute(data_array(cell_data, "kind"), "type") == "UInt8");
  CHECK(f.values<std::uint8_t>(data_array(cell_data, "kind")) == std::vector<std::uint8_t>{0, 0, 0, 0, 0, 1, 1, 2});
  CHECK(std::distance(std::filesystem::directory_iterator(dir.path), std::filesystem::directory_iterator{}) ==
        1);  // no temporary left
}

TEST_CASE("A .vtp without vertex cells has lines only, and its cell arrays one tuple per line", "[io]") {
  const ScratchDirectory dir("vtk-xml-lines");
  const std::vector<double> x{0, 1, 2}, y{0, 0, 1};
  io::PolyData p;
  p.x = x;
  p.y = y;
  p.vertex_per_point = false;
  p.lines.add_segment(0, 2);
  p.cell_data.emplace_back("fn", std::vector<double>{7.5});
  io::write_vtp(dir.path / "lines.vtp", p);
  const AppendedFile f = AppendedFile::read(dir.path / "lines.vtp");
  CHECK(attribute(element(f.xml, "Piece"), "NumberOfVerts") == "0");
  CHECK(f.xml.find("<Verts>") == std::string_view::npos);
  CHECK(f.values<double>(data_array(element(f.xml, "CellData"), "fn")) == std::vector<double>{7.5});
  CHECK(tags_match(f.xml, {"VTKFile"}));
  check_block_layout(f);
}

TEST_CASE("The VTK writers refuse arrays that do not fit their points or cells, and lines to missing points", "[io]") {
  const std::vector<double> x{0, 1}, y{0, 1}, three{1, 2, 3};
  CHECK_THROWS_AS(io::DataArray("v", three, 2), std::invalid_argument);
  CHECK_THROWS_AS(io::DataArray("v", std::vector<double>{1, 2, 3, 4}, 3), std::invalid_argument);
  io::PolyData p;
  p.x = x;
  p.y = y;
  std::ostringstream sink;
  p.point_data.emplace_back("radius", three);
  CHECK_THROWS_AS(io::stream_vtp(sink, p), std::invalid_argument);
  p.point_data.clear();
  p.cell_data.emplace_back("fn", std::vector<double>{1, 2});
  p.lines.add_segment(0, 1);  // 3 cells now
  CHECK_THROWS_AS(io::stream_vtp(sink, p), std::invalid_argument);
  p.cell_data.clear();
  p.lines.add_segment(1, 2);
  CHECK_THROWS_AS(io::stream_vtp(sink, p), std::invalid_argument);
  const std::vector<std::int64_t> one{0};
  CHECK_THROWS_AS(p.lines.add_polyline(one), std::invalid_argument);
  io::ImageData image{2, 2, 0, 0, 1, 1, {}, "", ""};
  image.point_data.emplace_back("a", three);
  CHECK_THROWS_AS(io::stream_vti(sink, image), std::invalid_argument);
  image.point_data.clear();
  image.dx = std::numeric_limits<double>::quiet_NaN();
  CHECK_THROWS_AS(io::stream_vti(sink, image), std::invalid_argument);
}

TEST_CASE("A .vti is a one-slice image of the grid whose binary arrays carry NaN", "[io]") {
  const ScratchDirectory dir("vtk-xml-vti");
  const double nan = std::numeric_limits<double>::quiet_NaN();
  io::ImageData image{4, 3, -1.5, 2.0, 0.25, 0.5, {}, "value", ""};
  std::vector<double> value(12);
  for (std::size_t k = 0; k < value.size(); ++k) value[k] = 0.5 * static_cast<double>(k);
  value[5] = nan;
  image.point_data.emplace_back("value", std::span(value));  // a span of mutable values
  image.point_data.push_back(io::DataArray::computed<std::int64_t>(
      "index", 12, 1, [](std::size_t k, std::span<std::int64_t> v) { v[0] = 100 + static_cast<std::int64_t>(k); }));
  image.point_data.push_back(io::DataArray::computed<double>("gradient", 12, 3, [](std::size_t k, std::span<double> v) {
    v[0] = static_cast<double>(k);
    v[1] = -static_cast<double>(k);
    v[2] = 0.0;
  }));
  image.point_data.emplace_back("flag", std::vector<std::uint8_t>(12, 1));
  io::write_vti(dir.path / "grid.vti", image);

  const AppendedFile f = AppendedFile::read(dir.path / "grid.vti");
  CHECK(attribute(element(f.xml, "VTKFile"), "type") == "ImageData");
  CHECK(attribute(element(f.xml, "VTKFile"), "header_type") == "UInt64");
  const std::string_view grid = element(f.xml, "ImageData");
  CHECK(attribute(grid, "WholeExtent") == "0 3 0 2 0 0");
  CHECK(attribute(grid, "Origin") == "-1.5 2 0");
  CHECK(attribute(grid, "Spacing") == "0.25 0.5 0.25");
  CHECK(attribute(element(f.xml, "Piece"), "Extent") == "0 3 0 2 0 0");
  CHECK(tags_match(f.xml, {"VTKFile"}));
  check_block_layout(f);
  const std::vector<double> read = f.values<double>(data_array(f.xml, "value"));
  REQUIRE(read.size() == 12);
  CHECK(std::isnan(read[5]));
  CHECK(read[11] == 5.5);
  CHECK(f.count_at(std::stoull(attribute(data_array(f.xml, "value"), "offset"))) == 12 * sizeof(double));
  CHECK(f.values<std::int64_t>(data_array(f.xml, "index"))[11] == 111);
  CHECK(attribute(data_array(f.xml, "gradient"), "NumberOfComponents") == "3");
  const std::vector<double> gradient = f.values<double>(data_array(f.xml, "gradient"));
  REQUIRE(gradient.size() == 36);
  CHECK(gradient[3 * 7 + 1] == -7.0);
  CHECK(f.values<std::uint8_t>(data_array(f.xml, "flag")) == std::vector<std::uint8_t>(12, 1));
}

TEST_CASE("A computed array longer than the writer's block of tuples is written whole and in order", "[io]") {
  const ScratchDirectory dir("vtk-xml-long");
  const std::int32_t nx = 200, ny = 101;  // 20200 points: more than two blocks
  io::ImageData image{nx, ny, 0, 0, 1, 1, {}, "", ""};
  image.point_data.push_back(io::DataArray::computed<std::int32_t>(
      "k", image.points(), 1, [](std::size_t k, std::span<std::int32_t> v) { v[0] = static_cast<std::int32_t>(k); }));
  io::write_vti(dir.path / "long.vti", image);
  const AppendedFile f = AppendedFile::read(dir.path / "long.vti");
  const std::vector<std::int32_t> k = f.values<std::int32_t>(data_array(f.xml, "k"));
  REQUIRE(k.size() == image.points());
  bool in_order = true;
  for (std::size_t i = 0; i < k.size(); ++i) in_order = in_order && k[i] == static_cast<std::int32_t>(i);
  CHECK(in_order);
  check_block_layout(f);
}

TEST_CASE("A .pvd lists its files relative to its directory, and a series rewrites it after each file", "[io]") {
  const ScratchDirectory dir("vtk-xml-pvd");
  const std::vector<io::PvdEntry> entries{{0.0, 0, "a.vtp"}, {0.5, 1, "sub/b&c.vtp"}};
  io::write_pvd(dir.path / "fixed.pvd", entries);
  const std::string fixed = file_bytes(dir.path / "fixed.pvd");
  CHECK(fixed ==
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"1.0\">\n  <Collection>\n"
        "    <DataSet timestep=\"0\" group=\"\" part=\"0\" file=\"a.vtp\"/>\n"
        "    <DataSet timestep=\"0.5\" group=\"\" part=\"1\" file=\"sub/b&amp;c.vtp\"/>\n"
        "  </Collection>\n</VTKFile>\n");
  CHECK(tags_match(fixed, {}));

  io::PvdSeries series(dir.path / "run.pvd");
  CHECK(!std::filesystem::exists(series.path()));
  std::filesystem::create_directories(dir.path / "frames");
  const std::vector<double> x{0}, y{0};
  io::PolyData p;
  p.x = x;
  p.y = y;
  for (int k = 0; k < 3; ++k) {
    const auto frame = dir.path / "frames" / ("f" + std::to_string(k) + ".vtp");
    io::write_vtp(frame, p);
    series.add(0.25 * k, frame);
    const std::string pvd = file_bytes(series.path());
    CHECK(tags_match(pvd, {}));
    std::size_t listed = 0;
    for (auto at = pvd.find("<DataSet"); at != std::string::npos; at = pvd.find("<DataSet", at + 1)) ++listed;
    CHECK(listed == static_cast<std::size_t>(k + 1));
    CHECK(attribute(std::string_view(pvd).substr(pvd.rfind("<DataSet")), "file") ==
          "frames/f" + std::to_string(k) + ".vtp");
  }
  CHECK(series.entries().size() == 3);
  CHECK(series.entries()[2].timestep == 0.5);
  const std::string last = file_bytes(series.path());
  CHECK(attribute(std::string_view(last).substr(last.find("<DataSet")), "timestep") == "0");
}

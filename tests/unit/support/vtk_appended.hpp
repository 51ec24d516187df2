// A small reader of the VTK XML files core/io/vtk_xml.hpp writes (raw appended data, UInt64
// headers), of the tests' own: attributes, DataArray elements, and the values and byte counts
// of the appended block, each checked against the XML's offsets as it is read.
#pragma once

#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

namespace interphase::testing {

[[nodiscard]] inline std::string file_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  REQUIRE(in);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// The value of attribute `name` in the first element of `xml`, "" if it has none.
[[nodiscard]] inline std::string attribute(std::string_view xml, std::string_view name) {
  const std::string key = " " + std::string(name) + "=\"";
  const auto end_of_element = xml.find('>');
  const auto at = xml.find(key);
  if (at == std::string_view::npos || at > end_of_element) return "";
  const auto begin = at + key.size();
  return std::string(xml.substr(begin, xml.find('"', begin) - begin));
}

/// The DataArray element named `name` in `xml`.
[[nodiscard]] inline std::string_view data_array(std::string_view xml, std::string_view name) {
  const auto at = xml.find("Name=\"" + std::string(name) + '"');
  REQUIRE(at != std::string_view::npos);
  const auto begin = xml.rfind("<DataArray", at);
  return xml.substr(begin, xml.find("/>", at) + 2 - begin);
}

/// A file's two parts: the XML before <AppendedData, and the raw block after its `_`.
struct AppendedFile {
  std::string bytes;
  std::string_view xml, block;

  explicit AppendedFile(std::string text) : bytes(std::move(text)) {
    const std::string_view all(bytes);
    const auto appended = all.find("<AppendedData encoding=\"raw\">");
    REQUIRE(appended != std::string_view::npos);
    xml = all.substr(0, appended);
    const auto underscore = all.find('_', appended);
    REQUIRE(underscore != std::string_view::npos);
    const std::string_view tail = "\n  </AppendedData>\n</VTKFile>\n";
    REQUIRE(all.ends_with(tail));
    block = all.substr(underscore + 1, all.size() - tail.size() - underscore - 1);
  }
  [[nodiscard]] static AppendedFile read(const std::filesystem::path& path) { return AppendedFile(file_bytes(path)); }

  /// The byte count the block holds at `offset`.
  [[nodiscard]] std::uint64_t count_at(std::size_t offset) const {
    REQUIRE(offset + sizeof(std::uint64_t) <= block.size());
    std::uint64_t count = 0;
    std::memcpy(&count, block.data() + offset, sizeof count);  // unaligned: memcpy, not a cast
    return count;
  }
  /// The byte count of the DataArray named `name`.
  [[nodiscard]] std::uint64_t count_of(std::string_view name) const {
    return count_at(std::stoull(attribute(data_array(xml, name), "offset")));
  }

  /// The values of the DataArray element `array`, of type T, checking its offset and count.
  template <class T>
  [[nodiscard]] std::vector<T> values(std::string_view array) const {
    const std::size_t offset = std::stoull(attribute(array, "offset"));
    const std::uint64_t count = count_at(offset);
    REQUIRE(count % sizeof(T) == 0);
    REQUIRE(offset + sizeof count + count <= block.size());
    std::vector<T> v(count / sizeof(T));
    std::memcpy(v.data(), block.data() + offset + sizeof count, count);
    return v;
  }
  /// The values of the DataArray named `name`, of type T.
  template <class T>
  [[nodiscard]] std::vector<T> values_of(std::string_view name) const {
    return values<T>(data_array(xml, name));
  }

  /// The offsets of all DataArray elements, in the order of the XML.
  [[nodiscard]] std::vector<std::size_t> offsets() const {
    std::vector<std::size_t> o;
    for (auto at = xml.find("<DataArray"); at != std::string_view::npos; at = xml.find("<DataArray", at + 1))
      o.push_back(std::stoull(attribute(xml.substr(at), "offset")));
    return o;
  }
};

}  // namespace interphase::testing

// The JSON files the command line reads (a run's summary.json and bands.json, a sweep's records,
// a run's status file): one reader, strict for a file that must be there and right, lenient for
// one another process may not have written yet; and keys looked up by dotted path.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "interphase/core/io/text_file.hpp"

namespace interphase::cli {

/// The JSON document in `path`. Throws InputError "FILE: cannot read the WHAT: reason" or
/// "FILE: not valid JSON: ...".
template <class Json = nlohmann::ordered_json>
[[nodiscard]] Json read_json_file(const std::filesystem::path& path, std::string_view what) {
  const std::string text = io::read_text_file(path, what);
  try {
    return Json::parse(text);
  } catch (const typename Json::parse_error& e) {
    throw io::input_error(path.string(), 0, "", std::string("not valid JSON: ") + e.what());
  }
}

/// The JSON document in `path`, or null where the file cannot be read or is not JSON.
template <class Json = nlohmann::json>
[[nodiscard]] Json try_read_json_file(const std::filesystem::path& path) {
  io::ReadFailure why;
  const auto text = io::try_read_text(path, why);
  if (!text) return Json();
  Json j = Json::parse(*text, nullptr, false);
  return j.is_discarded() ? Json() : j;
}

/// The value at a dotted key path ("box.length_m"); nullptr where an object on the way lacks
/// the key or is no object.
template <class Json>
[[nodiscard]] const Json* find_key(const Json& j, std::string_view dotted) {
  const Json* at = &j;
  std::size_t start = 0;
  while (true) {
    const std::size_t dot = dotted.find('.', start);
    const std::string key(dotted.substr(start, dot == std::string_view::npos ? std::string_view::npos : dot - start));
    if (!at->is_object() || !at->contains(key)) return nullptr;
    at = &(*at)[key];
    if (dot == std::string_view::npos) return at;
    start = dot + 1;
  }
}

/// The finite number at `key`, nullopt where it is missing. Throws InputError "FILE: key KEY:
/// must be a number, got V" or "...: must be finite".
template <class Json>
[[nodiscard]] std::optional<double> optional_json_number(const Json& j, const std::filesystem::path& file,
                                                         const std::string& key) {
  const Json* v = find_key(j, key);
  if (!v) return std::nullopt;
  if (!v->is_number())
    throw io::input_error(file.string(), 0, "", "key " + key + ": must be a number, got " + v->dump());
  const double x = v->template get<double>();
  if (!std::isfinite(x)) throw io::input_error(file.string(), 0, "", "key " + key + ": must be finite");
  return x;
}

/// The finite number at `key`; missing is an InputError "FILE: key KEY: missing".
template <class Json>
[[nodiscard]] double json_number(const Json& j, const std::filesystem::path& file, const std::string& key) {
  const auto v = optional_json_number(j, file, key);
  if (!v) throw io::input_error(file.string(), 0, "", "key " + key + ": missing");
  return *v;
}

}  // namespace interphase::cli

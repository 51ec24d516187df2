// Text input shared by every reader of the library and the command line: a whole file read
// with the reason it could not be, lines with their numbers, fields split and trimmed, numbers
// parsed strictly, and the one message format of bad input, "FILE:LINE: column NAME: reason".
#pragma once

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "../error.hpp"

namespace interphase::io {

/// The error of bad input at a place in a file: "FILE:LINE: column NAME: reason", the line left
/// out where it is 0 (the whole file) and the column where it is empty.
[[nodiscard]] inline InputError input_error(std::string_view file, std::size_t line, std::string_view column,
                                            std::string_view reason) {
  std::string msg(file);
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!column.empty()) msg += "column " + std::string(column) + ": ";
  msg += reason;
  return InputError(msg);
}

/// `s` in double quotes, for a value quoted in a message.
[[nodiscard]] inline std::string quoted(std::string_view s) {
  std::string out;  // appended, not "\"" + s + "\"": GCC 12 misreports that as overlapping (-Wrestrict)
  out.reserve(s.size() + 2);
  out += '"';
  out += s;
  out += '"';
  return out;
}

/// Why a file could not be read.
struct ReadFailure {
  enum class Kind { none, no_such_file, is_directory, cannot_open, read_error };
  Kind kind = Kind::none;
  int error_number = 0;  ///< errno of a failed open; 0 where the system gave none
};

/// The whole file, or nullopt with the reason in `why`.
[[nodiscard]] inline std::optional<std::string> try_read_text(const std::filesystem::path& path, ReadFailure& why) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const auto status = fs::status(path, ec);
  if (ec || !fs::exists(status)) {
    why = {ReadFailure::Kind::no_such_file, 0};
    return std::nullopt;
  }
  if (fs::is_directory(status)) {
    why = {ReadFailure::Kind::is_directory, 0};
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    why = {ReadFailure::Kind::cannot_open, errno};
    return std::nullopt;
  }
  std::string text;
  if (fs::is_regular_file(status)) {
    // One read of the file's size: a particles file may hold millions of rows.
    text.resize(static_cast<std::size_t>(fs::file_size(path, ec)));
    in.read(text.data(), static_cast<std::streamsize>(text.size()));
    text.resize(static_cast<std::size_t>(in.gcount()));
  } else {
    std::ostringstream s;
    s << in.rdbuf();
    text = std::move(s).str();
  }
  if (in.bad()) {
    why = {ReadFailure::Kind::read_error, 0};
    return std::nullopt;
  }
  return text;
}

/// The whole file; throws InputError "FILE: cannot read the WHAT: no such file" (or "is a
/// directory", "permission denied or unreadable").
[[nodiscard]] inline std::string read_text_file(const std::filesystem::path& path, std::string_view what) {
  ReadFailure why;
  auto text = try_read_text(path, why);
  if (text) return std::move(*text);
  const char* reason = why.kind == ReadFailure::Kind::no_such_file   ? "no such file"
                       : why.kind == ReadFailure::Kind::is_directory ? "is a directory"
                                                                     : "permission denied or unreadable";
  throw input_error(path.string(), 0, "", "cannot read the " + std::string(what) + ": " + reason);
}

/// `s` without the blanks (space, tab, CR, LF) at either end.
[[nodiscard]] inline std::string_view trim(std::string_view s) noexcept {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

/// Lines of a text with their 1-based numbers, the CR of a CRLF line end dropped. A UTF-8 byte
/// order mark at the start is skipped unless `skip_bom` is false (the measured profile's
/// header must be exactly "x,y").
class Lines {
 public:
  explicit Lines(std::string_view text, bool skip_bom = true)
      : text_(text), pos_(skip_bom && text.starts_with("\xEF\xBB\xBF") ? 3 : 0) {}
  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    if (line.ends_with('\r')) line.remove_suffix(1);
    pos_ = end + 1;
    ++number_;
    return true;
  }
  /// The next line that is not blank.
  bool next_nonblank(std::string_view& line) {
    while (next(line))
      if (!trim(line).empty()) return true;
    return false;
  }
  /// The number of the line last read; 0 before the first.
  [[nodiscard]] std::size_t number() const noexcept { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t number_ = 0;
};

/// Splits at `separator` (trimming each field) or, for separator ' ', at runs of blanks.
inline void split(std::string_view line, char separator, std::vector<std::string_view>& out) {
  out.clear();
  if (separator != ' ') {
    for (std::size_t start = 0;;) {
      const std::size_t at = line.find(separator, start);
      out.push_back(trim(line.substr(start, at == std::string_view::npos ? std::string_view::npos : at - start)));
      if (at == std::string_view::npos) return;
      start = at + 1;
    }
  }
  std::size_t k = 0;
  while (k < line.size()) {
    while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
    const std::size_t start = k;
    while (k < line.size() && line[k] != ' ' && line[k] != '\t') ++k;
    if (k > start) out.push_back(line.substr(start, k - start));
  }
}

namespace detail {
[[nodiscard]] inline std::string_view without_plus(std::string_view s) noexcept {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  return s;
}
}  // namespace detail

/// A whole field as a number (std::from_chars: no hex, a leading '+' allowed). A number out of
/// the range of double reads as infinity, so that it is reported as not finite. False for
/// anything else.
[[nodiscard]] inline bool parse_number(std::string_view s, double& v) noexcept {
  s = detail::without_plus(s);
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range && p == s.data() + s.size()) {
    v = HUGE_VAL;
    return true;
  }
  return ec == std::errc() && p == s.data() + s.size();
}

/// A whole field as an integer (a leading '+' allowed). False for anything else.
[[nodiscard]] inline bool parse_integer(std::string_view s, std::int64_t& v) noexcept {
  s = detail::without_plus(s);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && p == s.data() + s.size();
}

}  // namespace interphase::io

// CSV input (a header row naming the columns, then one record per row) for every reader of
// the library and the command line: columns found by name with the errors of a repeated,
// missing or unknown name, rows of the header's width, fields read as checked numbers, each
// error naming the file, the line and the column (text_file.hpp's input_error).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "text_file.hpp"

namespace interphase::io {

/// The fields of one row and where they came from; reads a field as a checked value, an error
/// naming `column`.
struct FieldRow {
  const std::string& file;
  std::size_t line;
  const std::vector<std::string_view>& fields;

  /// A finite number: "not a number: "s"" or "must be finite, got s" otherwise.
  [[nodiscard]] double number(std::size_t field, std::string_view column) const {
    double v = 0.0;
    const std::string_view s = fields[field];
    if (!parse_number(s, v)) throw input_error(file, line, column, "not a number: " + quoted(s));
    if (!std::isfinite(v)) throw input_error(file, line, column, "must be finite, got " + std::string(s));
    return v;
  }
  [[nodiscard]] std::int64_t integer(std::size_t field, std::string_view column) const {
    std::int64_t v = 0;
    if (!parse_integer(fields[field], v))
      throw input_error(file, line, column, "expected an integer, got " + quoted(fields[field]));
    return v;
  }
  [[nodiscard]] double positive(std::size_t field, std::string_view column) const {
    const double v = number(field, column);
    if (!(v > 0.0)) throw input_error(file, line, column, "must be positive, got " + std::string(fields[field]));
    return v;
  }
};

/// Where each named column is among a header's fields.
class CsvHeader {
 public:
  CsvHeader() = default;
  CsvHeader(const std::vector<std::string_view>& names, std::string file, std::size_t line)
      : file_(std::move(file)), line_(line), names_(names.begin(), names.end()) {
    for (std::size_t f = 0; f < names.size(); ++f)
      if (!at_.emplace(std::string(names[f]), f).second) twice_.emplace(names[f]);
  }

  /// The column named `name`; nullopt if there is none. A name given twice is an error only
  /// when that column is looked up, so that files may carry columns a reader does not use.
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const {
    const auto f = first(name);
    if (f && twice_.contains(std::string(name))) throw input_error(file_, line_, name, "named twice in the header");
    return f;
  }
  /// The first column named `name`, a repeat allowed; nullopt if there is none.
  [[nodiscard]] std::optional<std::size_t> first(std::string_view name) const {
    const auto it = at_.find(std::string(name));
    if (it == at_.end()) return std::nullopt;
    return it->second;
  }
  /// The error of a required column the header lacks: "column NAME: missing from the header"
  /// followed by `hint`.
  [[nodiscard]] InputError missing(std::string_view name, std::string_view hint = "") const {
    return input_error(file_, line_, name, "missing from the header" + std::string(hint));
  }
  /// Throws for the first column, in header order, that is not in `known` (`reason(name)`
  /// says why; an empty name is called "(empty name)") or that repeats an earlier one.
  void allow_only(std::span<const std::string_view> known,
                  const std::function<std::string(std::string_view)>& reason) const {
    for (std::size_t f = 0; f < names_.size(); ++f) {
      const std::string& name = names_[f];
      if (std::find(known.begin(), known.end(), name) == known.end())
        throw input_error(file_, line_, name.empty() ? std::string_view("(empty name)") : std::string_view(name),
                          reason(name));
      if (*first(name) != f) throw input_error(file_, line_, name, "named twice in the header");
    }
  }

  [[nodiscard]] const std::vector<std::string>& names() const noexcept { return names_; }
  [[nodiscard]] std::size_t size() const noexcept { return names_.size(); }
  /// The names joined by `separator`, for messages.
  [[nodiscard]] std::string list(char separator) const {
    std::string out;
    for (const auto& n : names_) {
      if (!out.empty()) out += separator;
      out += n;
    }
    return out;
  }
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  [[nodiscard]] std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_ = 0;
  std::vector<std::string> names_;
  std::unordered_map<std::string, std::size_t> at_;
  std::unordered_set<std::string> twice_;
};

/// How a CSV text is read.
struct CsvOptions {
  char separator = ',';  ///< ' ' splits at runs of blanks
  bool skip_bom = true;  ///< a UTF-8 byte order mark at the start is skipped
};

/// A CSV text read row by row: the first non-blank line is the header, blank lines are
/// skipped, each row must have the header's width.
class CsvReader {
 public:
  CsvReader(std::string_view text, std::string file, CsvOptions options = {})
      : file_(std::move(file)), options_(options), lines_(text, options.skip_bom) {}

  /// Reads the header, the first non-blank line; false if the text has none.
  bool read_header() {
    if (!lines_.next_nonblank(text_)) return false;
    split(text_, options_.separator, fields_);
    header_ = CsvHeader(fields_, file_, lines_.number());
    return true;
  }
  [[nodiscard]] const CsvHeader& header() const noexcept { return header_; }

  /// Reads the next non-blank row; false at the end. Unless `any_width`, a row whose number of
  /// fields differs from the header's is an error.
  bool next_row(bool any_width = false) {
    if (!lines_.next_nonblank(text_)) return false;
    split(text_, options_.separator, fields_);
    if (!any_width && fields_.size() != header_.size())
      throw error("", "expected " + std::to_string(header_.size()) + " fields as in the header, got " +
                          std::to_string(fields_.size()));
    return true;
  }
  /// The current row's fields, for checked reading.
  [[nodiscard]] FieldRow row() const noexcept { return {file_, lines_.number(), fields_}; }
  [[nodiscard]] const std::vector<std::string_view>& fields() const noexcept { return fields_; }
  /// The current line without its blanks at either end.
  [[nodiscard]] std::string_view text() const noexcept { return trim(text_); }
  /// The number of the line last read (after the end: the number of lines).
  [[nodiscard]] std::size_t line() const noexcept { return lines_.number(); }
  [[nodiscard]] const std::string& file() const noexcept { return file_; }
  /// An error at the current line.
  [[nodiscard]] InputError error(std::string_view column, std::string_view reason) const {
    return input_error(file_, lines_.number(), column, reason);
  }

 private:
  std::string file_;
  CsvOptions options_;
  Lines lines_;
  std::string_view text_;
  std::vector<std::string_view> fields_;
  CsvHeader header_;
};

/// Named numeric columns of a CSV text, in the order asked, and the line of each row.
struct CsvColumns {
  std::string file;
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  std::vector<std::size_t> line;
};

/// The columns `names` of every row as finite numbers; the header may hold other columns (they
/// are ignored, so that files may grow) and repeat a name (the first is read). Errors: an
/// empty file, a name missing from the header, a row of another width, a field that is not a
/// finite number.
[[nodiscard]] inline CsvColumns read_csv_columns(std::string_view text, std::string file,
                                                 const std::vector<std::string>& names) {
  CsvColumns t{std::move(file), names, {}, {}};
  CsvReader csv(text, t.file);
  if (!csv.read_header())
    throw input_error(t.file, 1, "", "empty file: expected a header row naming " + names.front() + ", ...");
  std::vector<std::size_t> at;
  for (const auto& name : names) {
    const auto f = csv.header().first(name);
    if (!f) throw csv.header().missing(name);
    at.push_back(*f);
  }
  while (csv.next_row()) {
    const FieldRow row = csv.row();
    std::vector<double> values;
    values.reserve(at.size());
    for (std::size_t c = 0; c < at.size(); ++c) values.push_back(row.number(at[c], names[c]));
    t.rows.push_back(std::move(values));
    t.line.push_back(csv.line());
  }
  return t;
}

}  // namespace interphase::io

// The scene file's schema tools, shared by every TOML file the command line reads (scenes,
// sweeps): locations for messages ("file:line: key: reason"), typed converters from a node to
// a value, and a Table wrapper that rejects unknown keys (with a did-you-mean) and fetches
// required or optional keys through the converters.
#pragma once

#include <toml++/toml.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <utility>
#include <vector>

#include "interphase/core/error.hpp"
#include "interphase/core/io/text_file.hpp"
#include "interphase/core/scene/scene_spec.hpp"

namespace interphase::cli::schema {

namespace fs = std::filesystem;
using Keys = std::span<const std::string_view>;

constexpr double inf = std::numeric_limits<double>::infinity();

// ---------------------------------------------------------------------------------------------
// Text helpers
// ---------------------------------------------------------------------------------------------

inline std::string fmt(double v) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline std::string quote(std::string_view s) {
  std::string out;
  out.reserve(s.size() + 2);
  out += '"';
  out += s;
  out += '"';
  return out;
}

inline std::string join(Keys words, std::string_view sep = ", ") {
  std::string out;
  for (const auto w : words) {
    if (!out.empty()) out += sep;
    out += w;
  }
  return out;
}

inline std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  return s;
}

inline std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0U : 1U)});
      diag = up;
    }
  }
  return row[b.size()];
}

/// "; did you mean "x"?" when a known word is an obvious typo of `word`, else "".
inline std::string suggest(std::string_view word, Keys known) {
  std::string_view best;
  std::size_t best_distance = std::max<std::size_t>(2, word.size() / 3) + 1;
  for (const auto k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) {
      best_distance = d;
      best = k;
    }
  }
  return best.empty() ? std::string() : "; did you mean " + quote(best) + "?";
}

inline std::string key_path(std::string_view base, std::string_view key) {
  return base.empty() ? std::string(key) : std::string(base) + "." + std::string(key);
}
inline std::string index_path(std::string_view base, std::size_t i) {
  return std::string(base) + "[" + std::to_string(i) + "]";
}

inline std::string type_name(toml::node_type t) {
  std::ostringstream os;
  os << t;
  return os.str();
}

/// "string \"abc\"", "integer 3", "floating-point 2.5", "boolean true", "table", ...
inline std::string describe(const toml::node& n) {
  std::string out = type_name(n.type());
  if (const auto* s = n.as_string()) return out + " " + quote(s->get());
  if (const auto* i = n.as_integer()) return out + " " + std::to_string(i->get());
  if (const auto* b = n.as_boolean()) return out + (b->get() ? " true" : " false");
  if (const auto* f = n.as_floating_point()) {
    std::string v = fmt(f->get());
    if (v.find_first_of(".eni") == std::string::npos) v += ".0";
    return out + " " + v;
  }
  if (const auto* a = n.as_array()) {
    return out + " of " + std::to_string(a->size()) + (a->size() == 1 ? " element" : " elements");
  }
  return out;
}

/// The whole file (io::try_read_text), or nullopt with the reason in `why`.
inline std::optional<std::string> read_text(const fs::path& p, std::string& why) {
  io::ReadFailure failure;
  auto text = io::try_read_text(p, failure);
  if (text) return text;
  switch (failure.kind) {
    case io::ReadFailure::Kind::no_such_file:
      why = "no such file";
      break;
    case io::ReadFailure::Kind::is_directory:
      why = "is a directory, not a file";
      break;
    case io::ReadFailure::Kind::cannot_open:
      why = std::string("cannot be opened for reading") +
            (failure.error_number ? std::string(": ") + std::strerror(failure.error_number) : "");
      break;
    case io::ReadFailure::Kind::read_error:
    case io::ReadFailure::Kind::none:
      why = "read error";
      break;
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// Locations and failures
// ---------------------------------------------------------------------------------------------

constexpr std::string_view override_source_prefix = "--set ";

struct Ctx {
  fs::path path;
  std::string file;  ///< the scene file as the user named it

  /// "file:line", "file (--set KEY)" for a value from an override, "file" where no line applies.
  /// "line N" (or "--set KEY") for a cross-reference inside a message.
  std::string line_of(const toml::node* n) const {
    const auto& src = n->source();
    if (src.path && src.path->starts_with(override_source_prefix)) return *src.path;
    return "line " + std::to_string(src.begin.line);
  }

  std::string where(const toml::node* n) const {
    if (n == nullptr) return file;
    const auto& src = n->source();
    if (src.path && src.path->starts_with(override_source_prefix)) return file + " (" + *src.path + ")";
    if (src.begin.line == 0) return file;
    return file + ":" + std::to_string(src.begin.line);
  }

  [[noreturn]] void fail(const toml::node* at, std::string_view path, std::string_view reason) const {
    std::string msg = where(at);
    msg += ": ";
    if (!path.empty()) {
      msg += path;
      msg += ": ";
    }
    msg += reason;
    throw InputError(msg);
  }
};

// ---------------------------------------------------------------------------------------------
// Typed converters: (node, key path) -> value, or an InputError naming the node
// ---------------------------------------------------------------------------------------------

struct Range {
  double lo = -inf, hi = inf;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const { return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi); }
  std::string text() const {
    if (hi == inf) {
      if (lo == 0.0 && lo_open) return "must be positive";
      return std::string("must be ") + (lo_open ? "> " : ">= ") + fmt(lo);
    }
    return std::string("must be in ") + (lo_open ? "(" : "[") + fmt(lo) + ", " + fmt(hi) + (hi_open ? ")" : "]");
  }
};
constexpr Range any_number{};
constexpr Range positive{0.0, inf, true, false};
constexpr Range non_negative{0.0, inf, false, false};
constexpr Range zero_to_one{0.0, 1.0, true, false};  // (0, 1]
constexpr Range poisson_range{-1.0, 0.5, true, true};

struct IntRange {
  std::int64_t lo = std::numeric_limits<std::int64_t>::min();
  std::int64_t hi = std::numeric_limits<std::int64_t>::max();
  std::string text() const {
    if (hi == std::numeric_limits<std::int64_t>::max()) return "must be >= " + std::to_string(lo);
    return "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
  }
};
constexpr IntRange any_integer{};
constexpr IntRange at_least_one{1};
constexpr IntRange at_least_zero{0};

inline double to_number(const Ctx& c, const toml::node& n, std::string_view path, Range r) {
  double v = 0.0;
  if (const auto* f = n.as_floating_point()) {
    v = f->get();
  } else if (const auto* i = n.as_integer()) {
    v = static_cast<double>(i->get());
  } else {
    c.fail(&n, path, "expected a number, got " + describe(n));
  }
  if (!std::isfinite(v)) c.fail(&n, path, "must be finite, got " + fmt(v));
  if (!r.contains(v)) c.fail(&n, path, r.text() + ", got " + fmt(v));
  return v;
}

inline std::int64_t to_integer(const Ctx& c, const toml::node& n, std::string_view path, IntRange r) {
  const auto* i = n.as_integer();
  if (i == nullptr) c.fail(&n, path, "expected an integer, got " + describe(n));
  const std::int64_t v = i->get();
  if (v < r.lo || v > r.hi) c.fail(&n, path, r.text() + ", got " + std::to_string(v));
  return v;
}

inline std::string to_string(const Ctx& c, const toml::node& n, std::string_view path) {
  const auto* s = n.as_string();
  if (s == nullptr) c.fail(&n, path, "expected a string, got " + describe(n));
  return s->get();
}

inline bool to_bool(const Ctx& c, const toml::node& n, std::string_view path) {
  const auto* b = n.as_boolean();
  if (b == nullptr) c.fail(&n, path, "expected a boolean (true or false), got " + describe(n));
  return b->get();
}

inline const toml::array& to_array(const Ctx& c, const toml::node& n, std::string_view path, std::string_view what) {
  const auto* a = n.as_array();
  if (a == nullptr) c.fail(&n, path, "expected " + std::string(what) + ", got " + describe(n));
  return *a;
}

inline std::array<double, 2> to_vec2(const Ctx& c, const toml::node& n, std::string_view path) {
  constexpr std::string_view what = "an array of 2 numbers [x, y]";
  const auto& a = to_array(c, n, path, what);
  if (a.size() != 2) c.fail(&n, path, "expected " + std::string(what) + ", got " + describe(n));
  return {to_number(c, a[0], index_path(path, 0), any_number), to_number(c, a[1], index_path(path, 1), any_number)};
}

/// "auto" (-> nullopt) or a number in r.
inline std::optional<double> to_auto_or_number(const Ctx& c, const toml::node& n, std::string_view path, Range r) {
  if (const auto* s = n.as_string()) {
    if (s->get() == "auto") return std::nullopt;
    c.fail(&n, path, "expected \"auto\" or a number, got " + describe(n));
  }
  if (!n.is_number()) c.fail(&n, path, "expected \"auto\" or a number, got " + describe(n));
  return to_number(c, n, path, r);
}

template <class E>
struct Choice {
  std::string_view name;
  E value;
};

template <class E, std::size_t N>
E to_choice(const Ctx& c, const toml::node& n, std::string_view path, const std::array<Choice<E>, N>& options) {
  const std::string s = to_string(c, n, path);
  std::array<std::string_view, N> names{};
  for (std::size_t i = 0; i < N; ++i) {
    if (options[i].name == s) return options[i].value;
    names[i] = options[i].name;
  }
  std::string list;
  for (const auto name : names) list += (list.empty() ? "" : ", ") + quote(name);
  c.fail(&n, path, "must be one of " + list + ", got " + quote(s) + suggest(s, names));
}

inline std::size_t find_material(const Ctx& c, const toml::node* at, std::string_view path,
                                 const std::vector<scene::MaterialSpec>& materials, std::string_view name) {
  std::vector<std::string_view> names;
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return i;
    names.push_back(materials[i].name);
  }
  c.fail(at, path,
         "unknown material " + quote(name) +
             (names.empty() ? std::string(" (no [[materials]] are defined)")
                            : " (defined materials: " + join(names) + ")") +
             suggest(name, names));
}

// ---------------------------------------------------------------------------------------------
// A table of the schema: rejects unknown keys on construction, then fetches keys through the
// converters above. Absent optional tables are read as an empty table, so defaults apply.
// ---------------------------------------------------------------------------------------------

inline const toml::table& empty_table() {
  static const toml::table empty;
  return empty;
}

class Table {
 public:
  Table(const Ctx& c, const toml::table& t, std::string path, Keys known)
      : c_(&c), t_(&t), path_(std::move(path)), known_(known) {
    const toml::node* first = nullptr;
    std::string_view first_key;
    for (auto&& [k, v] : t) {
      if (std::find(known_.begin(), known_.end(), k.str()) != known_.end()) continue;
      if (first == nullptr || v.source().begin.line < first->source().begin.line) {
        first = &v;
        first_key = k.str();
      }
    }
    if (first != nullptr) {
      const bool is_table = first->is_table() || first->is_array_of_tables();
      c_->fail(first, this->path(first_key),
               std::string(is_table ? "unknown table" : "unknown key") + suggest(first_key, known_) + " (known " +
                   (path_.empty() ? "top-level tables" : "keys here") + ": " + join(known_) + ")");
    }
  }

  const Ctx& ctx() const { return *c_; }
  const toml::node* get(std::string_view key) const { return t_->get(key); }
  const toml::node* node() const { return t_; }
  std::string path(std::string_view key) const { return key_path(path_, key); }

  /// Fails at `key` if present, else at the table.
  [[noreturn]] void fail(std::string_view key, std::string_view reason) const {
    const toml::node* n = get(key);
    c_->fail(n != nullptr ? n : t_, path(key), reason);
  }

  /// conv(node, path) for a present key, nullopt for an absent one.
  template <class Conv>
  auto opt(std::string_view key, Conv&& conv) const {
    using T = std::invoke_result_t<Conv&, const toml::node&, const std::string&>;
    const toml::node* n = get(key);
    return n != nullptr ? std::optional<T>(conv(*n, path(key))) : std::optional<T>();
  }
  template <class Conv>
  auto req(std::string_view key, Conv&& conv) const {
    const toml::node* n = get(key);
    if (n == nullptr) fail(key, "missing required key");
    return conv(*n, path(key));
  }

  // Converters bound to this table's context, for opt() and req().
  auto num(Range r) const {
    return [c = c_, r](const toml::node& n, const std::string& p) { return to_number(*c, n, p, r); };
  }
  auto integer(IntRange r) const {
    return [c = c_, r](const toml::node& n, const std::string& p) { return to_integer(*c, n, p, r); };
  }
  auto str() const {
    return [c = c_](const toml::node& n, const std::string& p) { return to_string(*c, n, p); };
  }
  auto boolean() const {
    return [c = c_](const toml::node& n, const std::string& p) { return to_bool(*c, n, p); };
  }
  auto vec2() const {
    return [c = c_](const toml::node& n, const std::string& p) { return to_vec2(*c, n, p); };
  }
  template <class E, std::size_t N>
  auto choice(const std::array<Choice<E>, N>& options) const {
    return [c = c_, &options](const toml::node& n, const std::string& p) { return to_choice(*c, n, p, options); };
  }
  auto material(const std::vector<scene::MaterialSpec>& materials) const {
    return [c = c_, &materials](const toml::node& n, const std::string& p) {
      return find_material(*c, &n, p, materials, to_string(*c, n, p));
    };
  }
  /// "auto" or absent -> nullopt, else a number in r.
  std::optional<double> auto_or_number(std::string_view key, Range r) const {
    const toml::node* n = get(key);
    return n != nullptr ? to_auto_or_number(*c_, *n, path(key), r) : std::nullopt;
  }

  /// The sub-table `key` (an empty one when absent).
  Table table(std::string_view key, Keys known) const {
    const toml::node* n = get(key);
    if (n == nullptr) return Table(*c_, empty_table(), path(key), known);
    if (!n->is_table()) c_->fail(n, path(key), "expected a table, got " + describe(*n));
    return Table(*c_, *n->as_table(), path(key), known);
  }

  /// The array of tables `key` ([[key]]), empty when absent.
  std::vector<Table> list(std::string_view key, Keys known) const {
    std::vector<Table> out;
    const toml::node* n = get(key);
    if (n == nullptr) return out;
    const std::string what = "an array of tables ([[" + std::string(key) + "]])";
    const auto& a = to_array(*c_, *n, path(key), what);
    out.reserve(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      const auto* t = a[i].as_table();
      if (t == nullptr) c_->fail(&a[i], index_path(path(key), i), "expected a table, got " + describe(a[i]));
      out.emplace_back(*c_, *t, index_path(path(key), i), known);
    }
    return out;
  }

 private:
  const Ctx* c_;
  const toml::table* t_;
  std::string path_;
  Keys known_;
};
/// `s` as a TOML basic string, quoted and escaped.
inline std::string toml_basic_string(std::string_view s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto u = static_cast<unsigned char>(ch);
    if (ch == '"' || ch == '\\') {
      out += '\\';
      out += ch;
    } else if (u < 0x20 || u == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04X", static_cast<unsigned>(u));
      out += buf;
    } else {
      out += ch;
    }
  }
  return out + "\"";
}

/// Parses TOML text read from `c`; a syntax error is an InputError naming c's file, the line
/// and the column.
inline toml::table parse_text(const Ctx& c, std::string_view text) {
  try {
    return toml::parse(text, std::string_view(c.file));
  } catch (const toml::parse_error& e) {
    throw InputError(c.file + ":" + std::to_string(e.source().begin.line) + ":" +
                     std::to_string(e.source().begin.column) + ": TOML syntax error: " + std::string(e.description()));
  }
}

/// Reads and parses a TOML file; an unreadable file or a syntax error is an InputError naming
/// it (`what`: "scene file", "sweep file"), the line and the column.
inline toml::table parse_file(const Ctx& c, std::string_view what) {
  std::string why;
  const auto text = read_text(c.path, why);
  if (!text) throw InputError(c.file + ": cannot read the " + std::string(what) + ": " + why);
  return parse_text(c, *text);
}

}  // namespace interphase::cli::schema

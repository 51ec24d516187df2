// Reading snapshots back: the snapshot CSV (docs/reference/outputs.md; header row;
// id,x,y,radius,rotation required, other columns ignored) and LAMMPS text dumps (ITEM:
// TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS), each particle remembering its line so that
// every error can name the file, the line and the column; and matching two snapshots'
// particles by id.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <system_error>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "../error.hpp"
#include "snapshot.hpp"

namespace interphase::io {

/// A snapshot with its provenance: the file name used in messages, the line of each particle
/// and the format it was read from ("csv" or "lammps").
struct SnapshotFile {
  Snapshot snapshot;
  std::string file;
  std::vector<std::size_t> line;
  std::string format;
};

struct LammpsOptions {
  /// The per-atom column holding the accumulated rotation about z (rad, counter-clockwise);
  /// "none" takes every rotation as zero (then Eq. 3-4 reduces to the centroid's translation).
  std::string rotation_column = "rotation";
  /// The frame to read; empty: the file must hold exactly one frame.
  std::optional<std::int64_t> timestep;
};

namespace detail {

[[nodiscard]] inline std::string quoted(std::string_view s) {
  std::string out;  // appended, not "\"" + s + "\"": GCC 12 misreports that as overlapping (-Wrestrict)
  out.reserve(s.size() + 2);
  out += '"';
  out += s;
  out += '"';
  return out;
}

[[noreturn]] inline void fail(const std::string& file, std::size_t line, std::string_view column,
                              std::string_view reason) {
  std::string msg = file;
  if (line > 0) msg += ":" + std::to_string(line);
  msg += ": ";
  if (!column.empty()) msg += "column " + std::string(column) + ": ";
  msg += reason;
  throw InputError(msg);
}

[[nodiscard]] inline std::string_view trim(std::string_view s) noexcept {
  const auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && space(s.front())) s.remove_prefix(1);
  while (!s.empty() && space(s.back())) s.remove_suffix(1);
  return s;
}

/// Lines of a text with their 1-based numbers; a UTF-8 byte order mark and CR of CRLF dropped.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text), pos_(text.starts_with("\xEF\xBB\xBF") ? 3 : 0) {}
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
  [[nodiscard]] std::size_t number() const noexcept { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_;
  std::size_t number_ = 0;
};

/// Splits at commas (trimming each field) or, for separator ' ', at runs of blanks.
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

[[nodiscard]] inline std::string_view without_plus(std::string_view s) noexcept {
  if (s.size() > 1 && s[0] == '+' && s[1] != '-') s.remove_prefix(1);
  return s;
}
[[nodiscard]] inline bool parse(std::string_view s, double& v) noexcept {
  s = without_plus(s);
  if (s.empty()) return false;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec == std::errc::result_out_of_range && p == s.data() + s.size()) {
    v = HUGE_VAL;  // reported as not finite
    return true;
  }
  return ec == std::errc() && p == s.data() + s.size();
}
[[nodiscard]] inline bool parse(std::string_view s, std::int64_t& v) noexcept {
  s = without_plus(s);
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return !s.empty() && ec == std::errc() && p == s.data() + s.size();
}

/// The fields of one particle row and where they came from; reads named columns with checks.
struct Row {
  const std::string& file;
  std::size_t line;
  const std::vector<std::string_view>& fields;

  [[nodiscard]] double number(std::size_t field, std::string_view column) const {
    double v = 0.0;
    const std::string_view s = fields[field];
    if (!parse(s, v)) fail(file, line, column, "not a number: " + quoted(s));
    if (!std::isfinite(v)) fail(file, line, column, "must be finite, got " + std::string(s));
    return v;
  }
  [[nodiscard]] std::int64_t integer(std::size_t field, std::string_view column) const {
    std::int64_t v = 0;
    if (!parse(fields[field], v)) fail(file, line, column, "expected an integer, got " + quoted(fields[field]));
    return v;
  }
  [[nodiscard]] double positive(std::size_t field, std::string_view column) const {
    const double v = number(field, column);
    if (!(v > 0.0)) fail(file, line, column, "must be positive, got " + std::string(fields[field]));
    return v;
  }
};

/// Where each named column is among a header's fields. A name given twice is an error only
/// when that column is used.
class Columns {
 public:
  Columns(const std::vector<std::string_view>& names, const std::string& file, std::size_t line)
      : file_(file), line_(line) {
    for (std::size_t f = 0; f < names.size(); ++f) {
      if (!at_.emplace(std::string(names[f]), f).second) twice_.emplace(names[f]);
      if (!list_.empty()) list_ += ' ';
      list_ += names[f];
    }
  }
  [[nodiscard]] std::optional<std::size_t> find(std::string_view name) const {
    const auto it = at_.find(std::string(name));
    if (it == at_.end()) return std::nullopt;
    if (twice_.contains(std::string(name))) fail(file_, line_, name, "named twice in the header");
    return it->second;
  }
  [[nodiscard]] const std::string& list() const noexcept { return list_; }

 private:
  std::string file_;
  std::size_t line_;
  std::unordered_map<std::string, std::size_t> at_;
  std::unordered_set<std::string> twice_;
  std::string list_;
};

/// Appends one particle; `rotation` absent means zero, absent velocities are zero.
struct ParticleFields {
  std::size_t id, x, y, radius;
  std::optional<std::size_t> rotation, vx, vy, omega;
  std::string_view x_name = "x", y_name = "y", radius_name = "radius", rotation_name = "rotation";
  double radius_scale = 1.0;  ///< 0.5 for a diameter column
};

inline void append_particle(SnapshotFile& out, const Row& row, const ParticleFields& c) {
  Snapshot& s = out.snapshot;
  s.id.push_back(row.integer(c.id, "id"));
  s.x.push_back(row.number(c.x, c.x_name));
  s.y.push_back(row.number(c.y, c.y_name));
  s.radius.push_back(c.radius_scale * row.positive(c.radius, c.radius_name));
  s.rotation.push_back(c.rotation ? row.number(*c.rotation, c.rotation_name) : 0.0);
  s.vx.push_back(c.vx ? row.number(*c.vx, "vx") : 0.0);
  s.vy.push_back(c.vy ? row.number(*c.vy, "vy") : 0.0);
  s.omega.push_back(c.omega ? row.number(*c.omega, "omega") : 0.0);
  out.line.push_back(row.line);
}

/// Throws for the second occurrence of an id, naming both lines.
inline void check_unique_ids(const SnapshotFile& s) {
  std::unordered_map<std::int64_t, std::size_t> first;
  first.reserve(s.snapshot.size());
  for (std::size_t k = 0; k < s.snapshot.size(); ++k) {
    const auto [it, fresh] = first.emplace(s.snapshot.id[k], k);
    if (!fresh)
      fail(s.file, s.line[k], "id",
           "duplicate id " + std::to_string(s.snapshot.id[k]) + " (first on line " +
               std::to_string(s.line[it->second]) + ")");
  }
}

[[nodiscard]] inline std::string read_text(const std::filesystem::path& path) {
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (!std::filesystem::exists(status)) fail(path.string(), 0, "", "cannot read the snapshot: no such file");
  if (std::filesystem::is_directory(status)) fail(path.string(), 0, "", "cannot read the snapshot: is a directory");
  std::ifstream in(path, std::ios::binary);
  if (!in) fail(path.string(), 0, "", "cannot read the snapshot: permission denied or unreadable");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace detail

/// The snapshot CSV: a header row naming the columns (any order; id, x, y, radius and
/// rotation required; vx, vy, omega read when present; any other column ignored), one
/// particle per row. Blank lines are skipped.
[[nodiscard]] inline SnapshotFile parse_snapshot_csv(std::string_view text, std::string file) {
  SnapshotFile out;
  out.file = std::move(file);
  out.format = "csv";
  detail::Lines lines(text);
  std::string_view line;
  if (!lines.next_nonblank(line))
    detail::fail(out.file, std::max<std::size_t>(lines.number(), 1), "",
                 "no header row; the first line must name the columns, at least id,x,y,radius,rotation");
  std::vector<std::string_view> fields;
  detail::split(line, ',', fields);
  const detail::Columns columns(fields, out.file, lines.number());
  const std::size_t width = fields.size();
  detail::ParticleFields c{};
  std::array<std::size_t*, 4> required{&c.id, &c.x, &c.y, &c.radius};
  constexpr std::array<std::string_view, 5> names{"id", "x", "y", "radius", "rotation"};
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto f = columns.find(names[k]);
    if (!f)
      detail::fail(out.file, lines.number(), names[k],
                   "missing from the header (required columns: id,x,y,radius,rotation)");
    if (k < required.size())
      *required[k] = *f;
    else
      c.rotation = f;
  }
  c.vx = columns.find("vx"), c.vy = columns.find("vy"), c.omega = columns.find("omega");
  while (lines.next_nonblank(line)) {
    detail::split(line, ',', fields);
    if (fields.size() != width)
      detail::fail(
          out.file, lines.number(), "",
          "expected " + std::to_string(width) + " fields as in the header, got " + std::to_string(fields.size()));
    detail::append_particle(out, {out.file, lines.number(), fields}, c);
  }
  detail::check_unique_ids(out);
  return out;
}

/// A LAMMPS text dump (`dump custom`): ITEM: TIMESTEP, ITEM: NUMBER OF ATOMS, ITEM: BOX BOUNDS
/// (three lines), ITEM: ATOMS with the column names, one atom per line; ITEM: UNITS and
/// ITEM: TIME sections are accepted (TIME sets the snapshot's time). Positions come from the
/// first of xu/yu (unwrapped, so periodic crossings do not look like displacements), x/y,
/// xsu/ysu or xs/ys (scaled by the orthogonal box); the radius from `radius` or half of
/// `diameter`; the rotation from options.rotation_column; vx, vy, omegaz when present.
/// Lengths are taken in the dump's own units.
[[nodiscard]] inline SnapshotFile parse_lammps_dump(std::string_view text, std::string file,
                                                    const LammpsOptions& options = {}) {
  SnapshotFile out;
  out.file = std::move(file);
  out.format = "lammps";
  detail::Lines lines(text);
  std::string_view line;
  std::vector<std::string_view> fields;
  const auto expect_value_line = [&](std::string_view item) {
    if (!lines.next_nonblank(line))
      detail::fail(out.file, lines.number(), "", "end of file after ITEM: " + std::string(item));
    return detail::trim(line);
  };
  const auto integer_after = [&](std::string_view item, std::int64_t& v) {
    const std::string_view s = expect_value_line(item);
    if (!detail::parse(s, v))
      detail::fail(out.file, lines.number(), "",
                   "ITEM: " + std::string(item) + ": expected an integer, got " + detail::quoted(s));
  };
  bool found = false;
  std::vector<std::int64_t> seen_steps;
  while (lines.next_nonblank(line)) {
    const std::string_view item = detail::trim(line);
    if (!item.starts_with("ITEM:"))
      detail::fail(out.file, lines.number(), "",
                   "expected an ITEM: line (ITEM: TIMESTEP begins a frame), got " + detail::quoted(item));
    const std::string_view what = detail::trim(item.substr(5));
    if (what == "UNITS") {
      (void)expect_value_line(what);
      continue;
    }
    if (what == "TIME") {
      const std::string_view s = expect_value_line(what);
      if (!detail::parse(s, out.snapshot.time) || !std::isfinite(out.snapshot.time))
        detail::fail(out.file, lines.number(), "", "ITEM: TIME: expected a finite number, got " + detail::quoted(s));
      continue;
    }
    if (what != "TIMESTEP")
      detail::fail(out.file, lines.number(), "", "expected ITEM: TIMESTEP, got " + detail::quoted(item));
    if (found) {
      if (!options.timestep)
        detail::fail(
            out.file, lines.number(), "",
            "a second frame begins here; a snapshot file must hold one frame (split the dump, or choose a timestep)");
      break;
    }
    std::int64_t step = 0, atoms = 0;
    integer_after("TIMESTEP", step);
    seen_steps.push_back(step);
    const auto header = [&](std::string_view name) {
      if (!lines.next_nonblank(line) || !detail::trim(line).starts_with("ITEM: " + std::string(name)))
        detail::fail(out.file, lines.number(), "", "expected ITEM: " + std::string(name));
      return detail::trim(line);
    };
    header("NUMBER OF ATOMS");
    integer_after("NUMBER OF ATOMS", atoms);
    if (atoms < 0)
      detail::fail(out.file, lines.number(), "",
                   "ITEM: NUMBER OF ATOMS: must not be negative, got " + std::to_string(atoms));
    const bool triclinic = header("BOX BOUNDS").find("xy") != std::string_view::npos;
    std::array<std::array<double, 2>, 3> box{};
    for (auto& axis : box) {
      detail::split(expect_value_line("BOX BOUNDS"), ' ', fields);
      if (fields.size() != (triclinic ? 3u : 2u))
        detail::fail(out.file, lines.number(), "",
                     "ITEM: BOX BOUNDS: expected " + std::string(triclinic ? "3" : "2") + " numbers, got " +
                         std::to_string(fields.size()));
      const detail::Row row{out.file, lines.number(), fields};
      axis = {row.number(0, "box lo"), row.number(1, "box hi")};
    }
    const std::string atoms_line(header("ATOMS"));
    const std::size_t atoms_line_no = lines.number();
    detail::split(std::string_view(atoms_line).substr(std::string_view("ITEM: ATOMS").size()), ' ', fields);
    const detail::Columns columns(fields, out.file, atoms_line_no);
    const std::size_t width = fields.size();
    const bool wanted = !options.timestep || *options.timestep == step;
    if (!wanted) {
      for (std::int64_t a = 0; a < atoms; ++a)
        if (!lines.next_nonblank(line)) break;
      continue;
    }
    found = true;
    out.snapshot.step = step;
    const auto missing = [&](std::string_view column, const std::string& hint) {
      detail::fail(out.file, atoms_line_no, column,
                   "missing from ITEM: ATOMS (columns: " + columns.list() + ")" + hint);
    };
    detail::ParticleFields c{};
    const auto id = columns.find("id");
    if (!id) missing("id", "");
    c.id = *id;
    struct PositionColumns {
      std::string_view x, y;
      bool scaled;
    };
    constexpr std::array<PositionColumns, 4> positions{
        {{"xu", "yu", false}, {"x", "y", false}, {"xsu", "ysu", true}, {"xs", "ys", true}}};
    const auto position = std::find_if(positions.begin(), positions.end(), [&](const PositionColumns& p) {
      return columns.find(p.x) && columns.find(p.y);
    });
    if (position == positions.end())
      missing(columns.find("x") ? "y" : "x", " (positions: xu yu, x y, xsu ysu or xs ys)");
    c.x = *columns.find(position->x), c.y = *columns.find(position->y);
    c.x_name = position->x, c.y_name = position->y;
    const bool scaled = position->scaled;
    if (scaled && triclinic)
      detail::fail(out.file, atoms_line_no, c.x_name,
                   "scaled positions in a triclinic box are not supported; dump x y");
    if (const auto r = columns.find("radius")) {
      c.radius = *r;
    } else if (const auto d = columns.find("diameter")) {
      c.radius = *d, c.radius_name = "diameter", c.radius_scale = 0.5;
    } else {
      missing("radius", " (or diameter)");
    }
    if (options.rotation_column != "none") {
      c.rotation = columns.find(options.rotation_column);
      c.rotation_name = options.rotation_column;
      if (!c.rotation)
        missing(
            options.rotation_column,
            "; name the accumulated-rotation column (--rotation-column NAME), or take rotations as zero with \"none\"");
    }
    c.vx = columns.find("vx"), c.vy = columns.find("vy"), c.omega = columns.find("omegaz");
    for (std::int64_t a = 0; a < atoms; ++a) {
      if (!lines.next_nonblank(line))
        detail::fail(out.file, lines.number(), "",
                     "end of file after " + std::to_string(a) + " of the " + std::to_string(atoms) +
                         " atoms of ITEM: NUMBER OF ATOMS");
      detail::split(line, ' ', fields);
      if (fields.size() != width)
        detail::fail(out.file, lines.number(), "",
                     "expected " + std::to_string(width) + " fields as in ITEM: ATOMS (line " +
                         std::to_string(atoms_line_no) + "), got " + std::to_string(fields.size()));
      detail::append_particle(out, {out.file, lines.number(), fields}, c);
    }
    if (scaled) {
      for (auto& x : out.snapshot.x) x = box[0][0] + x * (box[0][1] - box[0][0]);
      for (auto& y : out.snapshot.y) y = box[1][0] + y * (box[1][1] - box[1][0]);
    }
  }
  if (!found) {
    if (seen_steps.empty())
      detail::fail(out.file, std::max<std::size_t>(lines.number(), 1), "", "no frame (ITEM: TIMESTEP) in the file");
    std::string list;
    for (const auto s : seen_steps) {
      if (!list.empty()) list += ", ";
      list += std::to_string(s);
    }
    detail::fail(out.file, 0, "",
                 "no frame with timestep " + std::to_string(*options.timestep) + " (timesteps: " + list + ")");
  }
  detail::check_unique_ids(out);
  return out;
}

/// Reads a snapshot file, a LAMMPS dump if its first non-blank line begins with "ITEM:",
/// else a snapshot CSV. Throws InputError naming the file, line and column for bad input.
[[nodiscard]] inline SnapshotFile read_snapshot(const std::filesystem::path& path, const LammpsOptions& options = {}) {
  const std::string text = detail::read_text(path);
  detail::Lines lines(text);
  std::string_view first;
  const bool lammps = lines.next_nonblank(first) && detail::trim(first).starts_with("ITEM:");
  return lammps ? parse_lammps_dump(text, path.string(), options) : parse_snapshot_csv(text, path.string());
}

/// The particles of `cur` in the order of `ref`, matched by id (particles of `cur` absent from
/// `ref` are left out). Throws InputError naming ref's file, line and the id column for a
/// reference particle missing from `cur`.
[[nodiscard]] inline Snapshot aligned_to(const SnapshotFile& ref, const SnapshotFile& cur) {
  const Snapshot& c = cur.snapshot;
  std::unordered_map<std::int64_t, std::size_t> where;
  where.reserve(c.size());
  for (std::size_t k = 0; k < c.size(); ++k) where.emplace(c.id[k], k);
  Snapshot out;
  out.time = c.time;
  out.step = c.step;
  for (std::size_t k = 0; k < ref.snapshot.size(); ++k) {
    const auto it = where.find(ref.snapshot.id[k]);
    if (it == where.end())
      detail::fail(ref.file, ref.line[k], "id",
                   "particle " + std::to_string(ref.snapshot.id[k]) + " is missing from " + cur.file);
    const std::size_t j = it->second;
    out.id.push_back(c.id[j]);
    out.x.push_back(c.x[j]);
    out.y.push_back(c.y[j]);
    out.radius.push_back(c.radius[j]);
    out.rotation.push_back(c.rotation[j]);
    out.vx.push_back(c.vx[j]);
    out.vy.push_back(c.vy[j]);
    out.omega.push_back(c.omega[j]);
  }
  return out;
}

}  // namespace interphase::io

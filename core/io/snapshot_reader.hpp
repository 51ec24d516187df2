// Reading snapshots back: the snapshot CSV (docs/reference/outputs.md; header row;
// id,x,y,radius,rotation required, other columns ignored) and LAMMPS text dumps (ITEM:
// TIMESTEP / NUMBER OF ATOMS / BOX BOUNDS / ATOMS), each particle remembering its line so that
// every error can name the file, the line and the column; and matching two snapshots'
// particles by id.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "csv_table.hpp"
#include "snapshot.hpp"
#include "text_file.hpp"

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

/// Appends one particle; `rotation` absent means zero, absent velocities, forces and torques
/// are zero, an absent mass is not stored (Snapshot::has_mass).
struct ParticleFields {
  std::size_t id, x, y, radius;
  std::optional<std::size_t> rotation, vx, vy, omega, fx, fy, torque, mass;
  std::string_view omega_name = "omega", torque_name = "torque";
  std::string_view x_name = "x", y_name = "y", radius_name = "radius", rotation_name = "rotation";
  double radius_scale = 1.0;  ///< 0.5 for a diameter column
};

inline void append_particle(SnapshotFile& out, const FieldRow& row, const ParticleFields& c) {
  Snapshot& s = out.snapshot;
  s.id.push_back(row.integer(c.id, "id"));
  s.x.push_back(row.number(c.x, c.x_name));
  s.y.push_back(row.number(c.y, c.y_name));
  s.radius.push_back(c.radius_scale * row.positive(c.radius, c.radius_name));
  s.rotation.push_back(c.rotation ? row.number(*c.rotation, c.rotation_name) : 0.0);
  s.vx.push_back(c.vx ? row.number(*c.vx, "vx") : 0.0);
  s.vy.push_back(c.vy ? row.number(*c.vy, "vy") : 0.0);
  s.omega.push_back(c.omega ? row.number(*c.omega, c.omega_name) : 0.0);
  s.fx.push_back(c.fx ? row.number(*c.fx, "fx") : 0.0);
  s.fy.push_back(c.fy ? row.number(*c.fy, "fy") : 0.0);
  s.torque.push_back(c.torque ? row.number(*c.torque, c.torque_name) : 0.0);
  if (c.mass) s.mass.push_back(row.positive(*c.mass, "mass"));
  out.line.push_back(row.line);
}

/// Throws for the second occurrence of an id, naming both lines.
inline void check_unique_ids(const SnapshotFile& s) {
  std::unordered_map<std::int64_t, std::size_t> first;
  first.reserve(s.snapshot.size());
  for (std::size_t k = 0; k < s.snapshot.size(); ++k) {
    const auto [it, fresh] = first.emplace(s.snapshot.id[k], k);
    if (!fresh)
      throw input_error(s.file, s.line[k], "id",
                        "duplicate id " + std::to_string(s.snapshot.id[k]) + " (first on line " +
                            std::to_string(s.line[it->second]) + ")");
  }
}

}  // namespace detail

/// The snapshot CSV: a header row naming the columns (any order; id, x, y, radius and
/// rotation required; vx, vy, omega, fx, fy, torque and mass read when present; any other
/// column ignored), one
/// particle per row. Blank lines are skipped.
[[nodiscard]] inline SnapshotFile parse_snapshot_csv(std::string_view text, std::string file) {
  SnapshotFile out;
  out.file = std::move(file);
  out.format = "csv";
  CsvReader csv(text, out.file);
  if (!csv.read_header())
    throw input_error(out.file, std::max<std::size_t>(csv.line(), 1), "",
                      "no header row; the first line must name the columns, at least id,x,y,radius,rotation");
  const CsvHeader& columns = csv.header();
  detail::ParticleFields c{};
  std::array<std::size_t*, 4> required{&c.id, &c.x, &c.y, &c.radius};
  constexpr std::array<std::string_view, 5> names{"id", "x", "y", "radius", "rotation"};
  for (std::size_t k = 0; k < names.size(); ++k) {
    const auto f = columns.find(names[k]);
    if (!f) throw columns.missing(names[k], " (required columns: id,x,y,radius,rotation)");
    if (k < required.size())
      *required[k] = *f;
    else
      c.rotation = f;
  }
  c.vx = columns.find("vx"), c.vy = columns.find("vy"), c.omega = columns.find("omega");
  c.fx = columns.find("fx"), c.fy = columns.find("fy"), c.torque = columns.find("torque"),
  c.mass = columns.find("mass");
  while (csv.next_row()) detail::append_particle(out, csv.row(), c);
  detail::check_unique_ids(out);
  return out;
}

/// A LAMMPS text dump (`dump custom`): ITEM: TIMESTEP, ITEM: NUMBER OF ATOMS, ITEM: BOX BOUNDS
/// (three lines), ITEM: ATOMS with the column names, one atom per line; ITEM: UNITS and
/// ITEM: TIME sections are accepted (TIME sets the snapshot's time). Positions come from the
/// first of xu/yu (unwrapped, so periodic crossings do not look like displacements), x/y,
/// xsu/ysu or xs/ys (scaled by the orthogonal box); the radius from `radius` or half of
/// `diameter`; the rotation from options.rotation_column; vx, vy, omegaz, fx, fy, tqz and mass
/// when present.
/// Lengths are taken in the dump's own units.
[[nodiscard]] inline SnapshotFile parse_lammps_dump(std::string_view text, std::string file,
                                                    const LammpsOptions& options = {}) {
  SnapshotFile out;
  out.file = std::move(file);
  out.format = "lammps";
  Lines lines(text);
  std::string_view line;
  std::vector<std::string_view> fields;
  const auto expect_value_line = [&](std::string_view item) {
    if (!lines.next_nonblank(line))
      throw input_error(out.file, lines.number(), "", "end of file after ITEM: " + std::string(item));
    return trim(line);
  };
  const auto integer_after = [&](std::string_view item, std::int64_t& v) {
    const std::string_view s = expect_value_line(item);
    if (!parse_integer(s, v))
      throw input_error(out.file, lines.number(), "",
                        "ITEM: " + std::string(item) + ": expected an integer, got " + quoted(s));
  };
  bool found = false;
  std::vector<std::int64_t> seen_steps;
  while (lines.next_nonblank(line)) {
    const std::string_view item = trim(line);
    if (!item.starts_with("ITEM:"))
      throw input_error(out.file, lines.number(), "",
                        "expected an ITEM: line (ITEM: TIMESTEP begins a frame), got " + quoted(item));
    const std::string_view what = trim(item.substr(5));
    if (what == "UNITS") {
      (void)expect_value_line(what);
      continue;
    }
    if (what == "TIME") {
      const std::string_view s = expect_value_line(what);
      if (!parse_number(s, out.snapshot.time) || !std::isfinite(out.snapshot.time))
        throw input_error(out.file, lines.number(), "", "ITEM: TIME: expected a finite number, got " + quoted(s));
      continue;
    }
    if (what != "TIMESTEP")
      throw input_error(out.file, lines.number(), "", "expected ITEM: TIMESTEP, got " + quoted(item));
    if (found) {
      if (!options.timestep)
        throw input_error(
            out.file, lines.number(), "",
            "a second frame begins here; a snapshot file must hold one frame (split the dump, or choose a timestep)");
      break;
    }
    std::int64_t step = 0, atoms = 0;
    integer_after("TIMESTEP", step);
    seen_steps.push_back(step);
    const auto header = [&](std::string_view name) {
      if (!lines.next_nonblank(line) || !trim(line).starts_with("ITEM: " + std::string(name)))
        throw input_error(out.file, lines.number(), "", "expected ITEM: " + std::string(name));
      return trim(line);
    };
    header("NUMBER OF ATOMS");
    integer_after("NUMBER OF ATOMS", atoms);
    if (atoms < 0)
      throw input_error(out.file, lines.number(), "",
                        "ITEM: NUMBER OF ATOMS: must not be negative, got " + std::to_string(atoms));
    const bool triclinic = header("BOX BOUNDS").find("xy") != std::string_view::npos;
    std::array<std::array<double, 2>, 3> box{};
    for (auto& axis : box) {
      split(expect_value_line("BOX BOUNDS"), ' ', fields);
      if (fields.size() != (triclinic ? 3u : 2u))
        throw input_error(out.file, lines.number(), "",
                          "ITEM: BOX BOUNDS: expected " + std::string(triclinic ? "3" : "2") + " numbers, got " +
                              std::to_string(fields.size()));
      const FieldRow row{out.file, lines.number(), fields};
      axis = {row.number(0, "box lo"), row.number(1, "box hi")};
    }
    const std::string atoms_line(header("ATOMS"));
    const std::size_t atoms_line_no = lines.number();
    split(std::string_view(atoms_line).substr(std::string_view("ITEM: ATOMS").size()), ' ', fields);
    const CsvHeader columns(fields, out.file, atoms_line_no);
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
      throw input_error(out.file, atoms_line_no, column,
                        "missing from ITEM: ATOMS (columns: " + columns.list(' ') + ")" + hint);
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
      throw input_error(out.file, atoms_line_no, c.x_name,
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
    c.vx = columns.find("vx"), c.vy = columns.find("vy"), c.omega = columns.find("omegaz"), c.omega_name = "omegaz";
    c.fx = columns.find("fx"), c.fy = columns.find("fy"), c.torque = columns.find("tqz"), c.torque_name = "tqz";
    c.mass = columns.find("mass");
    for (std::int64_t a = 0; a < atoms; ++a) {
      if (!lines.next_nonblank(line))
        throw input_error(out.file, lines.number(), "",
                          "end of file after " + std::to_string(a) + " of the " + std::to_string(atoms) +
                              " atoms of ITEM: NUMBER OF ATOMS");
      split(line, ' ', fields);
      if (fields.size() != width)
        throw input_error(out.file, lines.number(), "",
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
      throw input_error(out.file, std::max<std::size_t>(lines.number(), 1), "",
                        "no frame (ITEM: TIMESTEP) in the file");
    std::string list;
    for (const auto s : seen_steps) {
      if (!list.empty()) list += ", ";
      list += std::to_string(s);
    }
    throw input_error(out.file, 0, "",
                      "no frame with timestep " + std::to_string(*options.timestep) + " (timesteps: " + list + ")");
  }
  detail::check_unique_ids(out);
  return out;
}

/// Reads a snapshot file, a LAMMPS dump if its first non-blank line begins with "ITEM:",
/// else a snapshot CSV. Throws InputError naming the file, line and column for bad input.
[[nodiscard]] inline SnapshotFile read_snapshot(const std::filesystem::path& path, const LammpsOptions& options = {}) {
  const std::string text = read_text_file(path, "snapshot");
  Lines lines(text);
  std::string_view first;
  const bool lammps = lines.next_nonblank(first) && trim(first).starts_with("ITEM:");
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
      throw input_error(ref.file, ref.line[k], "id",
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
    out.fx.push_back(c.fx[j]);
    out.fy.push_back(c.fy[j]);
    out.torque.push_back(c.torque[j]);
    if (c.has_mass()) out.mass.push_back(c.mass[j]);
  }
  return out;
}

}  // namespace interphase::io

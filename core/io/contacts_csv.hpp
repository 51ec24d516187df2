// The contacts CSV written beside a snapshot (NAME-contacts.csv: i,j,x,y,nx,ny,fn,ft,overlap,
// sliding, one row per touching contact, World::contacts' order) and its reader, whose errors
// name the file, the line and the column.
#pragma once

#include <cmath>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "../engine/world_types.hpp"
#include "atomic_file.hpp"
#include "csv_table.hpp"
#include "snapshot.hpp"
#include "text_file.hpp"

namespace interphase::io {

inline constexpr std::string_view contacts_csv_header = "i,j,x,y,nx,ny,fn,ft,overlap,sliding";

/// The contacts file beside snapshot `csv`: snapshots/NAME.csv -> snapshots/NAME-contacts.csv.
[[nodiscard]] inline std::filesystem::path contacts_beside(const std::filesystem::path& csv) {
  std::filesystem::path p(csv);
  return p.replace_filename(p.stem().string() + "-contacts.csv");
}

[[nodiscard]] inline std::string contacts_csv_text(std::span<const ContactRecord> contacts) {
  std::string t(contacts_csv_header);
  t += '\n';
  t.reserve(t.size() + contacts.size() * 180);
  for (const ContactRecord& c : contacts) {
    append_number(t, c.i);
    t += ',';
    append_number(t, c.j);
    for (const double v : {c.x, c.y, c.nx, c.ny, c.fn, c.ft, c.overlap}) {
      t += ',';
      append_number(t, v);
    }
    t += c.sliding ? ",1\n" : ",0\n";
  }
  return t;
}

inline void write_contacts_csv(const std::filesystem::path& path, std::span<const ContactRecord> contacts) {
  write_file_atomically(path, contacts_csv_text(contacts));
}

/// Reads a contacts CSV (columns in any order, others ignored). Errors: a missing column, a
/// field that is not a finite number, an id or a sliding flag that is not an integer (sliding
/// 0 or 1), a normal that is not a unit vector, a negative overlap, a contact of a particle
/// with itself.
[[nodiscard]] inline std::vector<ContactRecord> parse_contacts_csv(std::string_view text, const std::string& file) {
  CsvReader csv(text, file);
  if (!csv.read_header())
    throw input_error(file, 1, "", "empty file: expected a header row " + std::string(contacts_csv_header));
  constexpr std::string_view names[] = {"i", "j", "x", "y", "nx", "ny", "fn", "ft", "overlap", "sliding"};
  std::size_t at[std::size(names)];
  for (std::size_t k = 0; k < std::size(names); ++k) {
    const auto f = csv.header().find(names[k]);
    if (!f) throw csv.header().missing(names[k], " (columns: " + std::string(contacts_csv_header) + ")");
    at[k] = *f;
  }
  std::vector<ContactRecord> out;
  while (csv.next_row()) {
    const FieldRow row = csv.row();
    ContactRecord c;
    c.i = row.integer(at[0], "i");
    c.j = row.integer(at[1], "j");
    c.x = row.number(at[2], "x");
    c.y = row.number(at[3], "y");
    c.nx = row.number(at[4], "nx");
    c.ny = row.number(at[5], "ny");
    c.fn = row.number(at[6], "fn");
    c.ft = row.number(at[7], "ft");
    c.overlap = row.number(at[8], "overlap");
    const std::int64_t sliding = row.integer(at[9], "sliding");
    if (sliding != 0 && sliding != 1) throw csv.error("sliding", "must be 0 or 1, got " + std::to_string(sliding));
    c.sliding = sliding == 1;
    if (c.i < 0) throw csv.error("i", "must be a particle id (>= 0), got " + std::to_string(c.i));
    if (c.i == c.j) throw csv.error("j", "a contact of particle " + std::to_string(c.i) + " with itself");
    if (std::abs(std::hypot(c.nx, c.ny) - 1.0) > 1e-6)
      throw csv.error("nx", "the normal (nx, ny) is not a unit vector");
    if (c.overlap < 0.0) throw csv.error("overlap", "must not be negative (a contact that does not touch)");
    out.push_back(c);
  }
  return out;
}

[[nodiscard]] inline std::vector<ContactRecord> read_contacts_csv(const std::filesystem::path& path) {
  return parse_contacts_csv(read_text_file(path, "contacts"), path.string());
}

}  // namespace interphase::io

// The `interphase fields` command; see fields_command.hpp.
#include "fields_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <optional>
#include <ostream>
#include <string_view>
#include <vector>

#include "grid_options.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/fields/continuum_fields.hpp"
#include "interphase/core/io/contacts_csv.hpp"
#include "interphase/core/io/fields_writer.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "option_number.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;

std::vector<double> parse_widths(const std::string& text) {
  std::vector<double> widths;
  std::size_t at = 0;
  while (at <= text.size()) {
    const std::size_t comma = std::min(text.find(',', at), text.size());
    widths.push_back(positive_option_number("--width", std::string_view(text).substr(at, comma - at),
                                            "widths in D50, such as 1 or 0.5,1,2,4"));
    at = comma + 1;
  }
  for (std::size_t k = 1; k < widths.size(); ++k)
    if (!(widths[k] > widths[k - 1])) throw InputError("--width: list the widths in increasing order, got " + text);
  return widths;
}

/// FILE-wW.csv for one width of a sweep.
fs::path with_width(const fs::path& csv, double width) {
  std::string label;
  io::append_number(label, width);
  fs::path p(csv);
  return p.replace_filename(p.stem().string() + "-w" + label + csv.extension().string());
}

/// The fields a width sweep compares, those present.
std::vector<std::string> compared(const fields::CoarseFields& f) {
  std::vector<std::string> names;
  for (const char* n :
       {"solid_fraction", "syy", "sxy", "coordination", "fabric_anisotropy", "rotation_increment", "d2min"})
    if (f.has(n)) names.push_back(n);
  return names;
}

/// The root mean square of b - a over the points inside both where both are finite, over the
/// root mean square of a there.
double relative_change(const fields::CoarseFields& a, const fields::CoarseFields& b, const std::string& name) {
  const auto& x = a.column(name);
  const auto& y = b.column(name);
  const auto& in_a = a.column("inside");
  const auto& in_b = b.column("inside");
  double diff = 0.0, norm = 0.0;
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (in_a[k] == 0.0 || in_b[k] == 0.0 || !std::isfinite(x[k]) || !std::isfinite(y[k])) continue;
    diff += (y[k] - x[k]) * (y[k] - x[k]);
    norm += x[k] * x[k];
  }
  return norm > 0.0 ? std::sqrt(diff / norm) : std::nan("");
}

}  // namespace

CLI::App* add_fields_command(CLI::App& app, FieldsArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "fields",
      "Coarse-grained fields of SNAPSHOT and its contacts: solid fraction, stress (contact and kinetic), fabric, "
      "coordination, rotation and, with --reference, its increment and D2min; writes FILE (grid CSV) and FILE.vti");
  cmd->add_option("SNAPSHOT", args.snapshot, "Snapshot CSV (id,x,y,radius,rotation, ...) or LAMMPS text dump")
      ->required();
  cmd->add_option("--contacts", args.contacts,
                  "Contacts CSV (i,j,x,y,nx,ny,fn,ft,overlap,sliding); default NAME-contacts.csv beside the snapshot; "
                  "none: no stress, fabric or coordination")
      ->type_name("FILE");
  cmd->add_option("--reference", args.reference,
                  "Reference snapshot, particles matched by id: adds rotation_increment and d2min")
      ->type_name("REF");
  cmd->add_option("--width", args.width,
                  "Kernel width w in D50 (the Gaussian's standard deviation), or an increasing list W1,W2,... for a "
                  "width sweep")
      ->type_name("W_D50")
      ->capture_default_str();
  cmd->add_option("--kernel", args.kernel, "gaussian (cut off at 4 w) or lucy (radius 3.35 w, the same variance)")
      ->check(CLI::IsMember({"gaussian", "lucy"}))
      ->capture_default_str();
  cmd->add_option("--spacing", args.spacing, "Grid spacing DX[,DY]: metres or multiples of D50 (0.5d50); default 1 D50")
      ->type_name("DX[,DY]");
  cmd->add_option("--thickness", args.thickness, "Out-of-plane thickness, m: stress = force / (area x thickness)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--d2min-cutoff", args.d2min_cutoff, "D2min's neighbourhood radius in D50 (reference positions)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--rotation-column", args.rotation_column,
                  "LAMMPS dumps: the accumulated-rotation column (rad), or none for zero rotations")
      ->type_name("NAME")
      ->capture_default_str();
  cmd->add_option("--out", args.out, "Grid CSV to write (the .vti goes beside it)")
      ->type_name("FILE")
      ->capture_default_str();
  return cmd;
}

int run_fields(const FieldsArgs& args, std::ostream& out) {
  const std::vector<double> widths = parse_widths(args.width);
  fields::FieldOptions options;
  options.kernel = args.kernel == "lucy" ? fields::KernelShape::lucy : fields::KernelShape::gaussian;
  options.spacing = parse_spacing(args.spacing);
  options.thickness = args.thickness;
  options.d2min_cutoff_d50 = args.d2min_cutoff;
  const fs::path csv = args.out;
  if (csv.extension() == ".vti")
    throw InputError("--out: names the grid CSV; its .vti is written beside it, got " + args.out);

  const io::LammpsOptions lammps{args.rotation_column, {}};
  const io::SnapshotFile snap = io::read_snapshot(args.snapshot, lammps);
  std::optional<std::vector<ContactRecord>> contacts;
  std::string contacts_file = args.contacts;
  if (contacts_file.empty()) {
    contacts_file = io::contacts_beside(args.snapshot).string();
    if (!fs::exists(contacts_file))
      throw InputError(
          args.snapshot + ": no contacts beside it (" + contacts_file +
          "); name them with --contacts FILE, or compute without stresses and fabric with --contacts none");
  }
  if (contacts_file != "none") contacts = io::read_contacts_csv(contacts_file);
  std::optional<io::Snapshot> reference;
  if (!args.reference.empty()) reference = io::aligned_to(snap, io::read_snapshot(args.reference, lammps));

  const double d50 = strain::median_diameter(strain::particles_of(snap.snapshot));
  if (!(d50 > 0.0)) throw InputError(snap.file + ": no particles");
  std::vector<fields::CoarseFields> results;
  const auto start = std::chrono::steady_clock::now();
  for (const double w : widths) {
    options.width_d50 = w;
    if (widths.size() > 1) options.grid_margin = fields::Kernel{options.kernel, widths.back() * d50}.reach();
    results.push_back(fields::coarse_fields(snap.snapshot, contacts ? &*contacts : nullptr,
                                            reference ? &*reference : nullptr, options, contacts_file));
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (csv.has_parent_path()) fs::create_directories(csv.parent_path());
  const fields::CoarseFields& first = results.front();
  out << "fields: " << snap.snapshot.size() << " particles, " << (contacts ? contacts->size() : 0) << " contacts, grid "
      << first.grid.nx << " x " << first.grid.ny << ", " << fields::kernel_name(options.kernel) << " kernel, "
      << seconds / static_cast<double>(widths.size()) << " s a width\n";
  for (const auto& note : first.notes) out << "note: " << note << "\n";
  if (widths.size() == 1) {
    io::write_fields(csv, first);
    out << "wrote " << csv.string() << " and " << io::vti_beside(csv).string() << "\n";
    return 0;
  }
  // The width sweep: each width's grid, and how much each field moves from one width to the next.
  const std::vector<std::string> names = compared(first);
  std::string table = "width_d50";
  for (const auto& n : names) table += ",change_" + n;
  table += '\n';
  out << "width (D50)  relative change from the previous width: " << table.substr(10);
  std::optional<double> settled;
  for (std::size_t k = 0; k < results.size(); ++k) {
    const fs::path file = with_width(csv, widths[k]);
    io::write_fields(file, results[k]);
    io::append_number(table, widths[k]);
    out << widths[k];
    bool small = k > 0;
    for (const auto& n : names) {
      const double change = k > 0 ? relative_change(results[k - 1], results[k], n) : std::nan("");
      table += ',';
      io::append_number(table, change);
      out << "  " << n << " " << change;
      small = small && !(change > 0.05);
    }
    table += '\n';
    out << "\n";
    if (small && !settled) settled = widths[k - 1];
  }
  fs::path summary(csv);
  summary.replace_filename(summary.stem().string() + "-widths.csv");
  io::write_file_atomically(summary, table);
  if (settled)
    out << "every field changes by at most 5 % from width " << *settled << " D50 to the next\n";
  else
    out << "no two neighbouring widths agree within 5 % on every field\n";
  out << "wrote " << widths.size() << " grids (" << with_width(csv, widths.front()).string() << ", ...) and "
      << summary.string() << "\n";
  return 0;
}

}  // namespace interphase::cli

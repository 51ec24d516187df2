// The `interphase strain` command; see strain_command.hpp.
#include "strain_command.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <optional>
#include <ostream>
#include <string_view>

#include "grid_options.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/io/grid_writer.hpp"
#include "interphase/core/io/snapshot_reader.hpp"
#include "interphase/core/strain/strain.hpp"
#include "option_number.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;

double parse_mask_ratio(const std::string& text) {
  if (text.empty()) return strain::default_mask_ratio;
  if (text == "inf") return std::numeric_limits<double>::infinity();
  return positive_option_number("--mask-ratio", text, "a positive number, or inf for no automatic mask");
}

strain::OSullivan2003 parse_support(const StrainArgs& args) {
  strain::OSullivan2003 m;
  if (args.support.empty()) return m;
  if (args.method != "osullivan") throw InputError("--support: applies to --method osullivan only");
  const Length r = parse_length("--support", args.support);
  if (r.in_d50)
    m.support_d50 = r.value;
  else
    m.support = r.value;
  return m;
}

template <class Measure>
strain::StrainField compute(const StrainArgs& args, const strain::Particles& ref, const strain::Particles& cur,
                            const strain::Grid& grid, double mask_ratio) {
  if (args.method == "osullivan")
    return strain::compute_strain<Measure>(ref, cur, grid, parse_support(args), strain::Everywhere{}, mask_ratio);
  return strain::compute_strain<Measure>(ref, cur, grid, strain::NearestRatio{}, strain::Everywhere{}, mask_ratio);
}

std::string mm(double metres) {
  std::string s;
  io::append_number(s, std::round(metres * 1e7) / 1e4);
  return s + " mm";
}

}  // namespace

CLI::App* add_strain_command(CLI::App& app, StrainArgs& args) {
  CLI::App* cmd = app.add_subcommand(
      "strain",
      "Strain field from REF to CUR (Eqs. 3-1 to 3-4) on a grid over REF: writes FILE (grid CSV: "
      "x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,e1,e2,theta1_deg,ratio,inside) and FILE.vti beside it");
  cmd->add_option("REF", args.ref, "Reference snapshot: snapshot CSV (id,x,y,radius,rotation) or LAMMPS text dump")
      ->required();
  cmd->add_option("CUR", args.cur, "Current snapshot, same formats; particles matched by id")->required();
  cmd->add_option("--spacing", args.spacing,
                  "Grid spacing DX[,DY]: metres (0.00064,0.0007) or multiples of D50 (0.25d50); default 1 D50")
      ->type_name("DX[,DY]");
  cmd->add_option("--measure", args.measure, "Strain measure: small (Eq. 3-2) or green (Green-St. Venant, Eq. 3-1)")
      ->check(CLI::IsMember({"small", "green"}))
      ->capture_default_str();
  cmd->add_option("--method", args.method,
                  "nearest: the paper's least-d/r rigid-body method; osullivan: O'Sullivan, Bray & Li 2003")
      ->check(CLI::IsMember({"nearest", "osullivan"}))
      ->capture_default_str();
  cmd->add_option("--rotation-column", args.rotation_column,
                  "LAMMPS dumps: the accumulated-rotation column (rad), or none for zero rotations")
      ->type_name("NAME")
      ->capture_default_str();
  cmd->add_option("--out", args.out,
                  "Grid CSV to write (the .vti goes beside it); default strain.csv in the current directory")
      ->type_name("FILE")
      ->capture_default_str();
  cmd->add_option("--mask-ratio", args.mask_ratio,
                  "Points whose least d/r exceeds K are outside the sample (default 2); inf: no automatic mask")
      ->type_name("K");
  cmd->add_option("--support", args.support, "osullivan: support radius, metres or multiples of D50 (default 3d50)")
      ->type_name("R");
  cmd->add_option("--threads", args.threads, "Number of threads (default: OpenMP's choice)")
      ->check(CLI::Range(1, std::numeric_limits<int>::max()));
  return cmd;
}

int run_strain(const StrainArgs& args, std::ostream& out) {
  const strain::Spacing spacing = parse_spacing(args.spacing);
  const double mask_ratio = parse_mask_ratio(args.mask_ratio);
  (void)parse_support(args);
  const fs::path csv = args.out;
  if (csv.extension() == ".vti")
    throw InputError("--out: names the grid CSV; its .vti is written beside it, got " + args.out);
  if (args.threads > 0) omp_set_num_threads(args.threads);

  const io::LammpsOptions lammps{args.rotation_column, {}};
  const io::SnapshotFile ref = io::read_snapshot(args.ref, lammps);
  const io::SnapshotFile cur = io::read_snapshot(args.cur, lammps);
  const io::Snapshot aligned = io::aligned_to(ref, cur);
  const strain::Particles p = strain::particles_of(ref.snapshot), q = strain::particles_of(aligned);
  if (p.size() == 0) throw InputError(ref.file + ": no particles");
  const strain::Grid grid = strain::grid_over(p, spacing);
  const strain::StrainField field = args.measure == "small"
                                        ? compute<strain::SmallStrain>(args, p, q, grid, mask_ratio)
                                        : compute<strain::GreenStrain>(args, p, q, grid, mask_ratio);

  if (csv.has_parent_path()) fs::create_directories(csv.parent_path());
  io::write_grid_csv(csv, field);
  io::write_grid_vti(io::vti_beside(csv), field);

  double mean = 0.0, peak = 0.0;
  const std::size_t inside = field.count_inside();
  for (std::size_t k = 0; k < field.size(); ++k)
    if (field.inside[k]) {
      const double g = field.at(k).gamma_max;
      mean += g / static_cast<double>(inside);
      peak = std::max(peak, g);
    }
  out << "strain: " << p.size() << " particles, grid " << grid.nx << " x " << grid.ny << " (dx " << mm(grid.dx)
      << ", dy " << mm(grid.dy) << "), " << inside << " of " << grid.size() << " points inside; measure "
      << field.measure << ", method " << field.method << "\n"
      << "gamma_max: mean " << mean << ", max " << peak << "\n"
      << "wrote " << csv.string() << " and " << io::vti_beside(csv).string() << "\n";
  return 0;
}

}  // namespace interphase::cli

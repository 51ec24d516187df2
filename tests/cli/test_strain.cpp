// `interphase strain`: grids from snapshot CSVs and LAMMPS dumps, and bad input.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "cli_support.hpp"

using namespace interphase::cli_testing;

namespace {
/// A 12 x 8 jittered lattice of polydisperse disks as a snapshot CSV, after the simple shear
/// ux = shear * y (rotations -shear/2), listing the particles from `first` on.
std::string strain_snapshot(double shear, std::size_t first = 0, const std::string& header = "id,x,y,radius,rotation") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::string csv = header + "\n";
  for (std::size_t k = 0; k < 96; ++k) {
    const double x = (static_cast<double>(k % 12) + 0.5 * static_cast<double>((k / 12) % 2) + 0.2 * u(rng)) * 7e-4;
    const double y = (static_cast<double>(k / 12) * 0.866 + 0.2 * u(rng)) * 7e-4, r = (1.75 + 3.5 * u(rng)) * 1e-4;
    if (k < first) continue;
    std::ostringstream row;
    row.precision(17);
    row << k + 1 << ',' << x + shear * y << ',' << y << ',' << r << ',' << -0.5 * shear << '\n';
    csv += row.str();
  }
  return csv;
}
/// The same particles as a LAMMPS dump with the rotation in column c_rot.
std::string strain_dump(double shear) {
  std::istringstream csv(strain_snapshot(shear));
  std::string line, dump =
                        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n96\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
                        "ITEM: ATOMS id x y radius c_rot\n";
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    dump += line + "\n";
  }
  return dump;
}
}  // namespace

TEST_CASE("interphase strain writes the grid CSV of the contract and a .vti beside it", "[cli][strain]") {
  const TempDir dir;
  const fs::path ref = dir.write("ref.csv", strain_snapshot(0.0)), cur = dir.write("cur.csv", strain_snapshot(0.01));
  const fs::path out = dir.path() / "fields" / "shear.csv";
  const auto r = run_main(
      {"strain", ref.string(), cur.string(), "--spacing", "0.5d50", "--measure", "small", "--out", out.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("96 particles") && Contains("measure small, method nearest") && Contains("shear.vti"));
  const std::string csv = slurp(out);
  CHECK(csv.rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  CHECK(std::count(csv.begin(), csv.end(), '\n') > 200);
  const std::string vti = slurp(dir.path() / "fields" / "shear.vti");
  CHECK_THAT(vti,
             Contains("<VTKFile type=\"ImageData\"") && Contains("Name=\"gamma_max\"") && Contains("Name=\"inside\""));
  CHECK_THAT(vti, Contains("header_type=\"UInt64\"") && Contains("<AppendedData encoding=\"raw\">"));
  for (const auto& entry : fs::recursive_directory_iterator(dir.path()))
    CHECK_THAT(entry.path().string(), !Contains(".tmp-"));

  const fs::path os = dir.path() / "os.csv";
  const auto o = run_main({"strain", ref.string(), cur.string(), "--method", "osullivan", "--support", "2.5d50",
                           "--out", os.string(), "--threads", "2"});
  INFO(o.err);
  CHECK(o.status == 0);
  CHECK_THAT(o.out, Contains("measure green, method osullivan"));
}

TEST_CASE("interphase strain gives the same grid from LAMMPS dumps as from snapshot CSVs", "[cli][strain]") {
  const TempDir dir;
  const fs::path from_csv = dir.path() / "csv.csv", from_dump = dir.path() / "dump.csv";
  REQUIRE(run_main({"strain", dir.write("a.csv", strain_snapshot(0.0)).string(),
                    dir.write("b.csv", strain_snapshot(0.02)).string(), "--out", from_csv.string()})
              .status == 0);
  const auto r = run_main({"strain", dir.write("a.dump", strain_dump(0.0)).string(),
                           dir.write("b.dump", strain_dump(0.02)).string(), "--rotation-column", "c_rot", "--out",
                           from_dump.string()});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK(slurp(from_csv) == slurp(from_dump));
}

TEST_CASE(
    "interphase strain with bad input returns 2, names the file, line and column or the option, and writes nothing",
    "[cli][strain]") {
  struct BadStrain {
    std::string what, cur;
    std::vector<std::string> options, fragments;
  };
  const auto c = GENERATE_REF(values<BadStrain>({
      {"a particle missing from CUR",
       strain_snapshot(0.01, 2),
       {},
       {"ref.csv:2: column id: particle 1 is missing from", "cur.csv"}},
      {"a NaN in CUR", edit(strain_snapshot(0.01), "\n1,", "\n1,nan"), {}, {"cur.csv:2: column x: not a number"}},
      {"a non-positive radius",
       strain_snapshot(0.01) + "97,0,0,0,0\n",
       {},
       {"cur.csv:98: column radius: must be positive, got 0"}},
      {"a missing column",
       strain_snapshot(0.01, 0, "id,x,y,radius,spin"),
       {},
       {"cur.csv:1: column rotation: missing from the header"}},
      {"a dump without the rotation column",
       strain_dump(0.01),
       {"--rotation-column", "c_spin"},
       {"cur.csv:9: column c_spin: missing from ITEM: ATOMS (columns: id x y radius c_rot)"}},
      {"a bad spacing", strain_snapshot(0.01), {"--spacing", "fine"}, {"--spacing: not a number: \"fine\""}},
      {"a negative spacing",
       strain_snapshot(0.01),
       {"--spacing", "1e-3,-1e-3"},
       {"--spacing: must be a positive number, got -1e-3"}},
      {"mixed spacings",
       strain_snapshot(0.01),
       {"--spacing", "0.5d50,1e-3"},
       {"--spacing: give both spacings in m or both in D50"}},
      {"an unknown measure", strain_snapshot(0.01), {"--measure", "large"}, {"--measure"}},
      {"an unknown method", strain_snapshot(0.01), {"--method", "voronoi"}, {"--method"}},
      {"--support without osullivan",
       strain_snapshot(0.01),
       {"--support", "2d50"},
       {"--support: applies to --method osullivan only"}},
      {"a bad mask ratio",
       strain_snapshot(0.01),
       {"--mask-ratio", "0"},
       {"--mask-ratio: must be a positive number, got 0"}},
      {"--out naming the .vti", strain_snapshot(0.01), {"--out", "field.vti"}, {"--out: names the grid CSV"}},
  }));
  const TempDir dir;
  const fs::path ref = dir.write("ref.csv", strain_snapshot(0.0)), cur = dir.write("cur.csv", c.cur);
  const fs::path out = dir.path() / "field.csv";
  std::vector<std::string> args{"strain", ref.string(), cur.string()};
  if (std::find(c.options.begin(), c.options.end(), "--out") == c.options.end())
    args.insert(args.end(), {"--out", out.string()});
  args.insert(args.end(), c.options.begin(), c.options.end());
  const auto r = run_main(args);
  INFO(c.what << "\n  stderr: " << r.err);
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Contains("interphase: error:"));
  for (const auto& fragment : c.fragments) CHECK_THAT(r.err, Contains(fragment));
  CHECK_FALSE(fs::exists(out));
  CHECK_FALSE(fs::exists(dir.path() / "field.vti"));
}

TEST_CASE("A rejected strain command leaves an earlier grid untouched", "[cli][strain]") {
  const TempDir dir;
  const fs::path ref = dir.write("ref.csv", strain_snapshot(0.0)), out = dir.path() / "field.csv";
  REQUIRE(
      run_main({"strain", ref.string(), dir.write("cur.csv", strain_snapshot(0.01)).string(), "--out", out.string()})
          .status == 0);
  const std::string before = slurp(out) + slurp(dir.path() / "field.vti");
  const fs::path bad = dir.write("bad.csv", strain_snapshot(0.01, 5));
  CHECK(run_main({"strain", ref.string(), bad.string(), "--out", out.string()}).status == 2);
  CHECK(slurp(out) + slurp(dir.path() / "field.vti") == before);
}

TEST_CASE("interphase strain --help names the options and the default output", "[cli][strain]") {
  const auto r = run_main({"strain", "--help"});
  CHECK(r.status == 0);
  CHECK_THAT(r.out, Contains("--spacing") && Contains("--measure") && Contains("--method") &&
                        Contains("--rotation-column") && Contains("strain.csv"));
}

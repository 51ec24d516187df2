// The snapshot readers (core/io/snapshot_reader.hpp): a LAMMPS dump and a snapshot CSV of the
// same particles, the dump's variants, every kind of bad snapshot and a missing particle.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include <interphase/core/io/grid_writer.hpp>
#include <interphase/core/io/snapshot_reader.hpp>
#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;
using Catch::Matchers::Contains;

namespace {

/// `a` as a snapshot CSV and as a LAMMPS dump (columns in another order, extra columns, atoms
/// in reverse order).
std::string as_csv(const Assembly& a) {
  std::string t = "id,x,y,radius,rotation,material\n";
  for (std::size_t k = 0; k < a.size(); ++k) {
    io::append_number(t, a.id[k]);
    for (const double v : {a.x[k], a.y[k], a.radius[k], a.rotation[k]}) t += ',', io::append_number(t, v);
    t += ",sand\n";
  }
  return t;
}
std::string as_dump(const Assembly& a, const std::string& rotation = "c_rot") {
  std::string t = "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n" + std::to_string(a.size()) +
                  "\nITEM: BOX BOUNDS pp pp pp\n-1 1\n-1 1\n-0.5 0.5\nITEM: ATOMS id type radius x y z " + rotation +
                  " vx\n";
  for (std::size_t j = a.size(); j-- > 0;) {
    io::append_number(t, a.id[j]);
    t += " 1 ";
    for (const double v : {a.radius[j], a.x[j], a.y[j], 0.0, a.rotation[j], 0.0}) io::append_number(t, v), t += ' ';
    t += '\n';
  }
  return t;
}

}  // namespace

TEST_CASE("A LAMMPS dump and a snapshot CSV of the same particles give identical fields", "[io]") {
  const Assembly a = lattice_packing(30, 20, 13);
  const Assembly b = moved(
      affinely(a, {2e-3, 1e-3, -3e-3, 0.5e-3}),
      [](double x, double y) {
        return std::array{x, y};
      },
      0.01);
  const io::SnapshotFile ref_csv = io::parse_snapshot_csv(as_csv(a), "a.csv"),
                         cur_csv = io::parse_snapshot_csv(as_csv(b), "b.csv");
  const io::SnapshotFile ref_lmp = io::parse_lammps_dump(as_dump(a), "a.dump", {"c_rot", {}});
  const io::SnapshotFile cur_lmp = io::parse_lammps_dump(as_dump(b), "b.dump", {"c_rot", {}});
  CHECK(ref_lmp.snapshot.step == 1000);
  CHECK(ref_lmp.format == "lammps");
  CHECK(ref_csv.format == "csv");
  const auto compute = [](const io::SnapshotFile& r, const io::SnapshotFile& c) {
    const io::Snapshot aligned = io::aligned_to(r, c);
    const Particles p = particles_of(r.snapshot);
    return io::grid_csv_text(compute_strain<GreenStrain>(p, particles_of(aligned), grid_over(p, RelativeSpacing{})));
  };
  const std::string from_csv = compute(ref_csv, cur_csv);
  CHECK(from_csv.size() > 1000);
  // Atoms listed in another order own the same points under the same ids: the files are equal.
  CHECK(compute(ref_lmp, cur_lmp) == from_csv);
  CHECK(compute(ref_csv, cur_lmp) == from_csv);
}

TEST_CASE("A LAMMPS dump may give scaled positions, diameters, a TIME item, several frames by timestep, or no rotation",
          "[io]") {
  const std::string frame0 =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 2\n-1 1\n0 1\n"
      "ITEM: ATOMS id xs ys diameter\n1 0.25 0.5 0.2\n2 0.75 0.5 0.4\n";
  const std::string frame1 =
      "ITEM: TIME\n0.5\nITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
      "0 2\n-1 1\n0 1\nITEM: ATOMS id xs ys diameter\n1 0.5 0.5 0.2\n";
  const io::SnapshotFile s = io::parse_lammps_dump(frame0, "d", {"none", {}});
  REQUIRE(s.snapshot.size() == 2);
  CHECK(s.snapshot.x[0] == 0.5);
  CHECK(s.snapshot.y[1] == 0.0);
  CHECK(s.snapshot.radius[1] == 0.2);
  CHECK(s.snapshot.rotation[0] == 0.0);
  CHECK(s.line == std::vector<std::size_t>{10, 11});
  const io::SnapshotFile later = io::parse_lammps_dump(frame0 + frame1, "d", {"none", 10});
  CHECK(later.snapshot.step == 10);
  CHECK(later.snapshot.time == 0.5);
  CHECK(later.snapshot.x[0] == 1.0);
}

namespace {
struct BadSnapshot {
  std::string what, text;
  std::vector<std::string> fragments;
};
const std::string csv_head = "id,x,y,radius,rotation\n";
const std::string dump_head =
    "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
    "ITEM: ATOMS id x y radius rot\n";  // lines 1-9
}  // namespace

TEST_CASE("The readers reject each kind of bad snapshot, naming the file, the line and the column", "[io]") {
  const auto c = GENERATE_REF(values<BadSnapshot>({
      {"CSV: empty file", "", {"s:1: no header row"}},
      {"CSV: missing column", "id,x,y,radius\n1,0,0,1\n", {"s:1: column rotation: missing from the header"}},
      {"CSV: a required column twice", "id,x,y,radius,rotation,x\n1,0,0,1,0,0\n", {"s:1: column x: named twice"}},
      {"CSV: wrong field count", csv_head + "1,0,0,1,0\n2,0,0,1\n", {"s:3: expected 5 fields as in the header, got 4"}},
      {"CSV: not a number", csv_head + "1,0,abc,1,0\n", {"s:2: column y: not a number: \"abc\""}},
      {"CSV: NaN", csv_head + "1,0,0,1,nan\n", {"s:2: column rotation: must be finite, got nan"}},
      {"CSV: infinity", csv_head + "1,inf,0,1,0\n", {"s:2: column x: must be finite, got inf"}},
      {"CSV: non-positive radius",
       csv_head + "1,0,0,1,0\n\n2,0,0,0,0\n",
       {"s:4: column radius: must be positive, got 0"}},
      {"CSV: negative radius", csv_head + "1,0,0,-1e-3,0\n", {"s:2: column radius: must be positive, got -1e-3"}},
      {"CSV: non-integer id", csv_head + "1.5,0,0,1,0\n", {"s:2: column id: expected an integer, got \"1.5\""}},
      {"CSV: duplicate id", csv_head + "4,0,0,1,0\n4,1,0,1,0\n", {"s:3: column id: duplicate id 4 (first on line 2)"}},
      {"dump: no TIMESTEP", "ITEM: NUMBER OF ATOMS\n1\n", {"s:1: expected ITEM: TIMESTEP"}},
      {"dump: not an ITEM", "ITEM: TIMESTEP\n1\nhello\n", {"s:3: expected ITEM: NUMBER OF ATOMS"}},
      {"dump: bad timestep", "ITEM: TIMESTEP\none\n", {"s:2: ITEM: TIMESTEP: expected an integer, got \"one\""}},
      {"dump: bad atom count",
       "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n-2\n",
       {"s:4: ITEM: NUMBER OF ATOMS: must not be negative"}},
      {"dump: bad box",
       "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0\n",
       {"s:7: ITEM: BOX BOUNDS: expected 2 numbers, got 1"}},
      {"dump: missing rotation column",
       "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
       "ITEM: ATOMS id x y radius\n",
       {"s:9: column rot: missing from ITEM: ATOMS (columns: id x y radius)", "--rotation-column"}},
      {"dump: missing position",
       "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
       "ITEM: ATOMS id x radius rot\n",
       {"s:9: column y: missing from ITEM: ATOMS"}},
      {"dump: too few atoms", dump_head + "1 0 0 1 0\n", {"s:10: end of file after 1 of the 2 atoms"}},
      {"dump: wrong field count",
       dump_head + "1 0 0 1 0\n2 0 0 1\n",
       {"s:11: expected 5 fields as in ITEM: ATOMS (line 9), got 4"}},
      {"dump: NaN", dump_head + "1 0 0 1 0\n2 0 nan 1 0\n", {"s:11: column y: must be finite, got nan"}},
      {"dump: non-positive radius",
       dump_head + "1 0 0 1 0\n2 0 0 -1 0\n",
       {"s:11: column radius: must be positive, got -1"}},
      {"dump: duplicate id",
       dump_head + "1 0 0 1 0\n1 0 0 1 0\n",
       {"s:11: column id: duplicate id 1 (first on line 10)"}},
      {"dump: two frames", dump_head + "1 0 0 1 0\n2 0 0 1 0\n" + dump_head, {"s:12: a second frame begins here"}},
  }));
  INFO(c.what);
  std::string message;
  try {
    (void)(c.text.starts_with("ITEM") ? io::parse_lammps_dump(c.text, "s", {"rot", {}})
                                      : io::parse_snapshot_csv(c.text, "s"));
    FAIL("accepted: " << c.what);
  } catch (const InputError& e) {
    message = e.what();
  }
  INFO("message: " << message);
  for (const auto& f : c.fragments) CHECK_THAT(message, Contains(f));
}

TEST_CASE("A reference particle missing from the current snapshot is an error naming the reference file, line and id",
          "[io]") {
  const io::SnapshotFile ref = io::parse_snapshot_csv(csv_head + "1,0,0,1,0\n2,1,0,1,0\n3,2,0,1,0\n", "ref.csv");
  const io::SnapshotFile cur = io::parse_snapshot_csv(csv_head + "3,2,0,1,0\n1,0,0,1,0\n9,5,5,1,0\n", "cur.csv");
  CHECK_THROWS_WITH(io::aligned_to(ref, cur), Contains("ref.csv:3: column id: particle 2 is missing from cur.csv"));
  const io::SnapshotFile extra =
      io::parse_snapshot_csv(csv_head + "3,2,0,1,0\n9,5,5,1,0\n2,1,0,1,0\n1,0,0,1,0\n", "cur.csv");
  const io::Snapshot aligned = io::aligned_to(ref, extra);  // extra particles are left out
  CHECK(aligned.id == std::vector<std::int64_t>{1, 2, 3});
  CHECK_THROWS_WITH(motion_between(particles_of(ref.snapshot), particles_of(cur.snapshot)),
                    Contains("particle id 2 of the reference configuration is missing"));
  CHECK_THROWS_WITH(io::read_snapshot("/nonexistent/snap.csv"),
                    Contains("/nonexistent/snap.csv: cannot read the snapshot: no such file"));
}

// `interphase fields`: the fields of a run's snapshot and its contacts, the width sweep's
// grids and table, and bad input named with its file and reason, exit status 2.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

#include "cli_support.hpp"

using namespace interphase::cli_testing;

namespace {

/// A small interface shear run (tiny-shear.toml), once for every test of this file.
const fs::path& fields_run() {
  static const TempDir dir;
  static const fs::path out = [] {
    const fs::path o = dir.path() / "run";
    const auto r = run_main(
        {"run", dir.write("shear.toml", tiny_shear()).string(), "--out", o.string(), "--no-progress", "--no-figures"});
    REQUIRE(r.status == 0);
    return o;
  }();
  return out;
}

}  // namespace

TEST_CASE("interphase fields writes the coarse-grained fields of a snapshot and its contacts", "[cli][fields][slow]") {
  const fs::path snaps = fields_run() / "snapshots";
  // The run itself leaves fields beside every snapshot, against the start of shearing.
  for (const char* name : {"start-fields.csv", "shear-0.10mm-fields.csv", "final-fields.csv", "final-fields.vti"})
    CHECK(fs::exists(snaps / name));
  CHECK_THAT(slurp(snaps / "final-fields.csv"), Contains(",rotation_increment,d2min,inside\n"));
  CHECK_THAT(slurp(snaps / "start-fields.csv"), !Contains("d2min"));

  const TempDir dir;
  const fs::path out = dir.path() / "f.csv";
  const auto r = run_main({"fields", (snaps / "final.csv").string(), "--reference", (snaps / "start.csv").string(),
                           "--out", out.string(), "--thickness", "1"});
  INFO(r.err);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Contains("contacts") && Contains("wrote"));
  const std::string csv = slurp(out);
  CHECK(csv.rfind("x,y,solid_fraction,sxx,syy,sxy,", 0) == 0);
  // The same defaults as the run's own fields (thickness 1 m): the same file.
  CHECK(csv == slurp(snaps / "final-fields.csv"));
  CHECK(fs::exists(fs::path(out).replace_extension(".vti")));

  // A width sweep: a grid a width, on one grid, and the table of changes.
  const auto sweep = run_main({"fields", (snaps / "final.csv").string(), "--width", "0.5,1,2", "--kernel", "lucy",
                               "--out", (dir.path() / "s.csv").string()});
  INFO(sweep.err);
  REQUIRE(sweep.status == 0);
  for (const char* name : {"s-w0.5.csv", "s-w1.csv", "s-w2.csv", "s-w2.vti", "s-widths.csv"})
    CHECK(fs::exists(dir.path() / name));
  const std::string table = slurp(dir.path() / "s-widths.csv");
  CHECK(table.rfind("width_d50,change_solid_fraction,change_syy,change_sxy,change_coordination", 0) == 0);
  CHECK(std::count(table.begin(), table.end(), '\n') == 4);
  const auto lines = [](const std::string& s) { return std::count(s.begin(), s.end(), '\n'); };
  CHECK(lines(slurp(dir.path() / "s-w0.5.csv")) == lines(slurp(dir.path() / "s-w2.csv")));

  // Without contacts: solid fraction and rotation only, said so.
  const auto bare = run_main(
      {"fields", (snaps / "final.csv").string(), "--contacts", "none", "--out", (dir.path() / "b.csv").string()});
  REQUIRE(bare.status == 0);
  CHECK_THAT(bare.out, Contains("no contacts"));
  CHECK_THAT(slurp(dir.path() / "b.csv"), !Contains("sxx"));
}

TEST_CASE("interphase fields names bad input and writes nothing", "[cli][fields]") {
  const TempDir dir;
  const fs::path snap = dir.write("s.csv", "id,x,y,radius,rotation\n1,0,0,0.5e-3,0\n2,1e-3,0,0.5e-3,0\n");
  const fs::path out = dir.path() / "f.csv";
  const auto status_of = [&](std::vector<std::string> args, const std::string& message) {
    args.insert(args.begin(), {"fields", snap.string()});
    args.insert(args.end(), {"--out", out.string()});
    const auto r = run_main(args);
    INFO(r.err);
    CHECK_THAT(r.err, Contains(message));
    CHECK_FALSE(fs::exists(out));
    return r.status;
  };
  CHECK(status_of({}, "no contacts beside it") == 2);
  dir.write("c.csv", "i,j,x,y,nx,ny,fn,ft,overlap,sliding\n1,3,0,0,1,0,1,0,0,0\n");
  CHECK(status_of({"--contacts", (dir.path() / "c.csv").string()}, "particle 3") == 2);
  CHECK(status_of({"--contacts", "none", "--width", "2,1"}, "increasing order") == 2);
  CHECK(status_of({"--contacts", "none", "--width", "-1"}, "--width") == 2);
  CHECK(status_of({"--contacts", "none", "--reference", (dir.path() / "missing.csv").string()}, "missing.csv") == 2);
}

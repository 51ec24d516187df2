// The contacts CSV (core/io/contacts_csv.hpp) and the snapshot CSV's force and mass columns:
// what a run writes reads back to the bit, and every kind of bad contacts file is named.
#include <catch2/catch.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include <interphase/core/io/contacts_csv.hpp>
#include <interphase/core/io/snapshot_reader.hpp>

using namespace interphase;
using Catch::Matchers::Contains;

TEST_CASE("A contacts CSV reads back to the bit, beside its snapshot", "[io]") {
  std::vector<ContactRecord> written(2);
  written[0] = {3, 7, 1.25e-3, -2.5e-4, 0.6, 0.8, 0.1234567890123, -0.01, 1.5e-7, false};
  written[1] = {7, -2, 0.1, 1.0 / 3.0, 0.0, -1.0, 2.0, 1.0, 3e-9, true};
  const auto read = io::parse_contacts_csv(io::contacts_csv_text(written), "c.csv");
  REQUIRE(read.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    CHECK(read[k].i == written[k].i);
    CHECK(read[k].j == written[k].j);
    for (const auto m : {&ContactRecord::x, &ContactRecord::y, &ContactRecord::nx, &ContactRecord::ny,
                         &ContactRecord::fn, &ContactRecord::ft, &ContactRecord::overlap})
      CHECK(read[k].*m == written[k].*m);
    CHECK(read[k].sliding == written[k].sliding);
  }
  CHECK(read[1].with_wall());
  CHECK(read[1].wall() == 1);
  CHECK(io::contacts_beside("run/snapshots/u-1.000mm.csv") ==
        std::filesystem::path("run/snapshots/u-1.000mm-contacts.csv"));
}

TEST_CASE("A bad contacts CSV is named with its line, column and reason", "[io]") {
  const std::string header = "i,j,x,y,nx,ny,fn,ft,overlap,sliding\n";
  const auto error_of = [](const std::string& text) {
    try {
      (void)io::parse_contacts_csv(text, "c.csv");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK_THAT(error_of(""), Contains("c.csv") && Contains("empty file"));
  CHECK_THAT(error_of("i,j,x,y,nx,ny,fn,ft,overlap\n"), Contains("sliding") && Contains("missing"));
  CHECK_THAT(error_of(header + "1,2,0,0,1,0,1,0,0,2\n"), Contains("c.csv:2:") && Contains("0 or 1"));
  CHECK_THAT(error_of(header + "1,2,0,0,1,1,1,0,0,0\n"), Contains("nx") && Contains("unit vector"));
  CHECK_THAT(error_of(header + "1,1,0,0,1,0,1,0,0,0\n"), Contains("with itself"));
  CHECK_THAT(error_of(header + "-1,2,0,0,1,0,1,0,0,0\n"), Contains("particle id"));
  CHECK_THAT(error_of(header + "1,2,0,0,1,0,1,0,-1e-9,0\n"), Contains("overlap") && Contains("negative"));
  CHECK_THAT(error_of(header + "1,2,0,0,1,0,nan,0,0,0\n"), Contains("fn") && Contains("finite"));
  CHECK_THAT(error_of(header + "1,2.5,0,0,1,0,1,0,0,0\n"), Contains("integer"));
}

TEST_CASE("A snapshot CSV carries forces, torques and masses, and a file without masses has none", "[io]") {
  io::Snapshot s;
  s.id = {4, 9};
  s.x = {0.0, 1e-3};
  s.y = {0.0, 0.0};
  s.radius = {5e-4, 4e-4};
  s.rotation = {0.1, -0.2};
  s.vx = s.vy = s.omega = {0.0, 0.0};
  s.fx = {1.5, -1.5};
  s.fy = {0.25, 2.0 / 3.0};
  s.torque = {1e-6, 0.0};
  s.mass = {1.3e-6, 7e-7};
  const auto dir = std::filesystem::temp_directory_path() / "interphase-test-contacts-csv";
  std::filesystem::create_directories(dir);
  io::write_snapshot_csv(dir / "s.csv", s);
  const io::Snapshot back = io::read_snapshot(dir / "s.csv").snapshot;
  CHECK(back.fx == s.fx);
  CHECK(back.fy == s.fy);
  CHECK(back.torque == s.torque);
  CHECK(back.mass == s.mass);
  CHECK(back.has_mass());
  const io::Snapshot bare = io::parse_snapshot_csv("id,x,y,radius,rotation\n1,0,0,1e-3,0\n", "bare.csv").snapshot;
  CHECK_FALSE(bare.has_mass());
  CHECK(bare.fx == std::vector<double>{0.0});
  CHECK_THAT(
      [] {
        try {
          (void)io::parse_snapshot_csv("id,x,y,radius,rotation,mass\n1,0,0,1e-3,0,-1\n", "m.csv");
        } catch (const InputError& e) {
          return std::string(e.what());
        }
        return std::string("no error");
      }(),
      Contains("mass") && Contains("positive"));
  std::filesystem::remove_all(dir);
}

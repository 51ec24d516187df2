// AnyWorld (core/engine/any_world.hpp): rows in id order whatever the store's order, across
// reorders; writes land on the particles named; what a model lacks reads as zero and refuses
// writes.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <random>
#include <stdexcept>
#include <unordered_map>
#include <vector>

#include "interphase/core/engine/any_world.hpp"
#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

namespace {

/// 12 x 8 grains on a lattice with gaps between them, drifting slowly, their ids shuffled,
/// reordered at every rebuild.
template <class Model>
World<Model> shuffled_pile(std::vector<std::int64_t>& ids) {
  auto w = make_world<Model>(quartz(), 0.5, 0.1, 0.3, 0.3);
  ids.resize(96);
  std::iota(ids.begin(), ids.end(), 100);
  std::shuffle(ids.begin(), ids.end(), std::mt19937_64(5));
  for (std::size_t k = 0; k < ids.size(); ++k)
    w.add_particle(ids[k], 1.05e-3 * static_cast<double>(k % 12), 1.05e-3 * static_cast<double>(k / 12),
                   0.4e-3 + 0.001e-3 * static_cast<double>(k), 0, 0.01 * static_cast<double>(k % 5), 0.0);
  w.add_wall(Wall::polyline("box", {-1e-3, -1e-3, 13e-3, 13e-3}, {20e-3, -1e-3, -1e-3, 20e-3}, 0));
  w.set_skin(0.02e-3);
  w.set_reorder_every(1);
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  return w;
}

/// Index in the store of the particle with this id, found by its id alone.
template <class W>
std::size_t index_of_id(const W& w, std::int64_t id) {
  const auto ids = w.particles().template get<field::Id>();
  return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
}

}  // namespace

TEST_CASE("AnyWorld reads every particle in id order across reorders of the store", "[engine]") {
  std::vector<std::int64_t> ids;
  auto w = shuffled_pile<FullModel>(ids);
  AnyWorldOf<World<FullModel>> any(w);
  std::vector<std::int64_t> sorted = ids;
  std::sort(sorted.begin(), sorted.end());
  REQUIRE(any.ids() == sorted);
  REQUIRE(any.rotates());
  std::vector<double> xy(2 * any.size()), v(2 * any.size()), omega(any.size()), radius(any.size()), mass(any.size());
  std::vector<std::int32_t> order, last_order;  // the store's index of each tag
  int reordered = 0;                            // looks at which that order had changed
  for (int look = 0; look < 20; ++look) {
    w.run(200);
    // Two grains far apart trade places (the lattice's gaps exceed any difference of radii):
    // the rebuild this makes reorders the store, so each look sees it in a new order.
    const std::vector<std::size_t> pair{static_cast<std::size_t>(look), static_cast<std::size_t>(95 - look)};
    any.read(ParticleQuantity::position, xy.data());
    const double swapped[4] = {xy[2 * pair[1]], xy[2 * pair[1] + 1], xy[2 * pair[0]], xy[2 * pair[0] + 1]};
    any.write(ParticleQuantity::position, pair, swapped);
    any.read(ParticleQuantity::position, xy.data());
    any.read(ParticleQuantity::velocity, v.data());
    any.read(ParticleQuantity::omega, omega.data());
    any.read(ParticleQuantity::radius, radius.data());
    any.read(ParticleQuantity::mass, mass.data());
    const auto& p = w.particles();
    const auto masses = w.particle_masses();
    for (std::size_t r = 0; r < any.size(); ++r) {
      const std::size_t k = index_of_id(w, any.ids()[r]);
      REQUIRE(xy[2 * r] == p.get<field::X>()[k]);
      REQUIRE(xy[2 * r + 1] == p.get<field::Y>()[k]);
      REQUIRE(v[2 * r + 1] == p.get<field::VY>()[k]);
      REQUIRE(omega[r] == p.get<field::Omega>()[k]);
      REQUIRE(radius[r] == p.get<field::Radius>()[k]);
      REQUIRE(mass[r] == masses.mass(k));
    }
    REQUIRE(xy[2 * pair[0]] == swapped[0]);
    REQUIRE(xy[2 * pair[1] + 1] == swapped[3]);
    REQUIRE(any.row_of(any.ids()[7]) == 7u);
    order.clear();
    for (std::int32_t t = 0; t < static_cast<std::int32_t>(w.size()); ++t) order.push_back(w.index_of_tag(t));
    reordered += order != last_order;
    last_order = order;
  }
  CHECK(w.statistics().reorders >= 20);
  CHECK(reordered >= 10);
  CHECK(!any.row_of(99).has_value());
  // Rows of a list of ids: sorted ones in one pass, others one by one; the first missing named.
  std::vector<std::size_t> rows;
  const std::vector<std::int64_t> ascending{sorted[2], sorted[2], sorted[50], sorted[95]},
      shuffled{sorted[50], sorted[2]};
  CHECK(!any.rows_of(ascending, rows));
  CHECK(rows == std::vector<std::size_t>{2, 2, 50, 95});
  CHECK(!any.rows_of(shuffled, rows));
  CHECK(rows == std::vector<std::size_t>{50, 2});
  const std::vector<std::int64_t> missing_sorted{sorted[3], 5000}, missing_shuffled{sorted[9], 7, sorted[1]};
  CHECK(any.rows_of(missing_sorted, rows) == 5000);
  CHECK(any.rows_of(missing_shuffled, rows) == 7);
  CHECK(any.steps() == w.steps());
}

TEST_CASE("AnyWorld writes land on the particles named, and new positions rebuild the lists", "[engine]") {
  std::vector<std::int64_t> ids;
  auto w = shuffled_pile<FullModel>(ids);
  w.run(300);
  AnyWorldOf<World<FullModel>> any(w);
  const std::vector<std::size_t> rows{3, 40, 95};
  const std::vector<double> v{0.1, -0.2, 0.3, -0.4, 0.5, -0.6};
  any.write(ParticleQuantity::velocity, rows, v.data());
  for (std::size_t m = 0; m < rows.size(); ++m) {
    const std::size_t k = index_of_id(w, any.ids()[rows[m]]);
    CHECK(w.particles().get<field::VX>()[k] == v[2 * m]);
    CHECK(w.particles().get<field::VY>()[k] == v[2 * m + 1]);
  }
  const auto rebuilds = w.statistics().neighbour_rebuilds;
  const std::vector<std::size_t> one{10};
  const double to[2] = {5e-3, 15e-3};
  any.write(ParticleQuantity::position, one, to);
  const std::size_t k = index_of_id(w, any.ids()[10]);
  CHECK(w.particles().get<field::X>()[k] == to[0]);
  CHECK(w.statistics().neighbour_rebuilds == rebuilds + 1);
  CHECK_THROWS_AS(any.contacts(), std::logic_error);  // the forces belong to the old lists
  w.step();
  CHECK_NOTHROW(any.contacts());
  CHECK_THROWS_AS(any.write(ParticleQuantity::radius, one, to), std::invalid_argument);
}

TEST_CASE("AnyWorld of a model without rotation reads zero spins and refuses to set them", "[engine]") {
  std::vector<std::int64_t> ids;
  auto w = shuffled_pile<FrictionlessModel>(ids);
  w.run(100);
  AnyWorldOf<World<FrictionlessModel>> any(w);
  CHECK(!any.rotates());
  std::vector<double> omega(any.size(), 1.0), torque(any.size(), 1.0);
  any.read(ParticleQuantity::omega, omega.data());
  any.read(ParticleQuantity::torque, torque.data());
  CHECK(std::all_of(omega.begin(), omega.end(), [](double x) { return x == 0.0; }));
  CHECK(std::all_of(torque.begin(), torque.end(), [](double x) { return x == 0.0; }));
  const std::vector<std::size_t> one{0};
  const double spin = 1.0;
  CHECK_THROWS_AS(any.write(ParticleQuantity::omega, one, &spin), std::invalid_argument);
}

TEST_CASE("AnyWorld refuses a world whose particles share an id", "[engine]") {
  auto w = make_world<FrictionlessModel>(quartz());
  w.add_particle(4, 0.0, 0.0, 1e-3, 0);
  w.add_particle(4, 5e-3, 0.0, 1e-3, 0);
  CHECK_THROWS_AS(AnyWorldOf<World<FrictionlessModel>>(w), std::invalid_argument);
}

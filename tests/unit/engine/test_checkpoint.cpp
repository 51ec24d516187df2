// Checkpoints (core/engine/world/checkpoint.hpp): a restored state continues bit for bit; a
// damaged one, or one of another model, is refused.
#include <catch2/catch.hpp>

#include <string>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("A restored state continues bit for bit; a damaged one is refused", "[engine]") {
  // A packing falling onto a saw-tooth floor between side walls: pair and wall springs,
  // rebuilds and reorderings all happen in the steps after the save.
  auto build = [] {
    auto w = make_world<FullModel>(quartz(), 0.5, 0.1, 0.3, 0.3);
    add_random_packing(w, 10, 10, 0.3e-3, 0.5e-3, 0.5, 500.0, 5);
    w.add_wall(Wall::polyline("floor", {-1e-3, 2e-3, 4e-3, 6e-3, 8e-3, 11e-3},
                              {-1e-3, -0.5e-3, -1e-3, -0.5e-3, -1e-3, -1e-3}, 0));
    w.add_wall(Wall::polyline("left", {-1e-3, -1e-3}, {20e-3, -1e-3}, 0));
    w.add_wall(Wall::polyline("right", {11e-3, 11e-3}, {-1e-3, 20e-3}, 0, -0.01, 0.0));
    w.set_gravity(0.0, -9.81);
    w.set_reorder_every(2);
    w.set_skin(2e-6);  // frequent rebuilds
    w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
    return w;
  };
  auto original = build();
  original.run(3000);
  const std::string state = original.save_state();
  original.run(4000);

  auto resumed = build();
  resumed.restore_state(state);
  resumed.run(4000);
  REQUIRE(original.statistics().reorders > 2);
  CHECK(resumed.steps() == original.steps());
  const auto& a = original.particles();
  const auto& b = resumed.particles();
  for (std::size_t k = 0; k < original.size(); ++k) {
    REQUIRE(a.get<field::X>()[k] == b.get<field::X>()[k]);
    REQUIRE(a.get<field::Y>()[k] == b.get<field::Y>()[k]);
    REQUIRE(a.get<field::Omega>()[k] == b.get<field::Omega>()[k]);
  }
  CHECK(original.walls()[0].fy == resumed.walls()[0].fy);

  auto other = build();
  CHECK_THROWS_AS(other.restore_state(state.substr(0, state.size() / 2)), StateError);
  auto no_rolling = make_world<NoRollingModel>(quartz());
  CHECK_THROWS_WITH(no_rolling.restore_state(state), Catch::Matchers::Contains("model"));
}

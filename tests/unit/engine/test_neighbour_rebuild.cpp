// Neighbour rebuilds (core/engine/world/neighbour_rebuild.hpp): contact springs carried across
// rebuilds and reorderings, and the memory a rebuild holds.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("Contact springs survive neighbour rebuilds and reorderings", "[engine]") {
  // The same packing, once rebuilt and reordered every 10 steps and once never rebuilt (a skin
  // so large the first list holds every pair that will ever touch): the motion must agree to
  // round-off, which it cannot if a rebuild or a reordering loses or misplaces a spring.
  auto run = [](bool refresh) {
    auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.3, 0.3);
    add_random_packing(w, 16, 10, 0.4995e-3, 0.5e-3, 0.05, 100.0, 7, 0.9995e-3);
    w.add_wall(Wall::polyline("box", {-0.5e-3, -0.5e-3, 15.6e-3, 15.6e-3}, {20e-3, -0.5e-3, -0.5e-3, 20e-3}, 0));
    w.set_gravity(0.0, -1000.0);  // a hundred g, so the contacts carry load and their springs fill
    w.set_skin(refresh ? 0.05e-3 : 5e-3);
    w.set_reorder_every(refresh ? 1 : 0);
    w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
    for (int s = 0; s < 300; ++s) {
      w.run(10);
      if (refresh) w.refresh_neighbours();
    }
    return w;
  };
  const auto often = run(true);
  const auto never = run(false);
  REQUIRE(often.statistics().reorders >= 300);
  REQUIRE(never.statistics().neighbour_rebuilds == 0);
  int springs = 0;
  for (std::size_t k = 0; k < often.neighbours().size(); ++k)
    springs += often.neighbours().spring_t()[k] != 0.0 && often.neighbours().spring_r()[k] != 0.0;
  REQUIRE(springs > 50);
  double worst = 0.0;
  for (std::int32_t tag = 0; tag < static_cast<std::int32_t>(often.size()); ++tag) {
    const auto a = static_cast<std::size_t>(often.index_of_tag(tag)),
               b = static_cast<std::size_t>(never.index_of_tag(tag));
    worst = std::max(worst, std::abs(often.particles().get<field::X>()[a] - never.particles().get<field::X>()[b]));
    worst = std::max(
        worst,
        std::abs(often.particles().get<field::Rotation>()[a] - never.particles().get<field::Rotation>()[b]) * 0.5e-3);
  }
  INFO("largest difference in position (or rotation times radius): " << worst << " m");
  CHECK(worst < 1e-12);
}

TEST_CASE("A neighbour rebuild holds hardly more memory than the state between rebuilds", "[engine]") {
  // The rebuild frees the per-pair results (rewritten by the next force pass) before it
  // allocates its scratch: the springs carried across it, each thread's new pairs, the cells.
  auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.3, 0.3);
  add_random_packing(w, 60, 40, 0.4995e-3, 0.5e-3, 0.05, 100.0, 7, 0.9995e-3);
  w.add_wall(Wall::polyline("box", {-0.5e-3, -0.5e-3, 59.6e-3, 59.6e-3}, {60e-3, -0.5e-3, -0.5e-3, 60e-3}, 0));
  w.set_gravity(0.0, -1000.0);  // loaded contacts, whose springs the rebuild carries
  w.set_reorder_every(1);
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  for (int round = 0; round < 20; ++round) {
    w.run(20);
    w.refresh_neighbours();
  }
  std::size_t springs = 0;
  for (std::size_t k = 0; k < w.neighbours().size(); ++k) springs += w.neighbours().spring_t()[k] != 0.0;
  REQUIRE(springs > w.size());
  const double per_particle = double(w.footprint_bytes()) / double(w.size());
  const double peak_per_particle = double(w.peak_footprint_bytes()) / double(w.size());
  INFO("between rebuilds " << per_particle << " B a particle, at a rebuild's peak " << peak_per_particle << "; "
                           << double(w.neighbours().size()) / double(w.size()) << " pairs, "
                           << double(springs) / double(w.size()) << " springs a particle");
  CHECK(peak_per_particle <= 1.03 * per_particle);
  CHECK(per_particle < 300.0);
}

// World on one, two and three threads (core/engine/parallel/): bit-identical trajectories wherever
// the shares are cut, by step() or run(), with a servo, growing radii and an uneven load.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

TEST_CASE("One and two threads give bit-identical trajectories, wherever the shares are cut, stepped or run",
          "[engine][omp]") {
  // cuts: none (the load balance moves them), or fixed for the pairs and the particles, far
  // apart, so that step()'s threads compute pairs of particles another thread sums (run()
  // cuts a whole step at the pair cuts: a thread sums the particles whose pairs it computed
  // before waiting for the others' pairs, then the rest). `stepwise`: by step() calls instead
  // of run(), which keeps its threads in one region between rebuilds.
  // `servo`: the left wall moves each step by what it received in the last (World::run's
  // before_walls_move, against the same call before each step()). `growth`: the radii grow by
  // this factor before each step (World::run_growing, against scale_radii before step()).
  // `uneven`: thread 0 idles 0.3 ms before each wall move in every other 64 steps, so the load
  // balance moves the cut far and back inside run()'s regions, and particles touching the top
  // wall change threads between two steps of one region (their springs then come from the
  // other thread's scratch).
  std::int64_t automatic_rebuilds = 0;
  auto run = [&](int threads, bool stepwise, std::vector<double> pair_cuts = {}, std::vector<double> particle_cuts = {},
                 bool servo = false, double growth = 1.0, bool uneven = false) {
    omp_set_num_threads(threads);
    auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.5, 0.5);
    // Above parallel_threshold particles and pairs, so that both threads really work.
    add_random_packing(w, 70, 60, 0.4995e-3, 0.5e-3, 0.05, 20.0, 9, 0.9995e-3);
    REQUIRE(w.size() >= parallel_threshold);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.08}, {-0.6e-3, -0.6e-3}, 0, 0.01, 0.0));
    // The first column of particles presses on this one at every height; the cells put them
    // all in thread 0's share.
    w.add_wall(Wall::polyline("left", {-0.499e-3, -0.499e-3}, {-0.01, 0.08}, 0));
    // The top row presses on this one, pushed down: its particles lie at every 120th index, so
    // every thread has wall contacts to join.
    const double top = 59 * 0.9995e-3 + 0.499e-3;
    w.add_wall(Wall::polyline("top", {-0.01, 0.08}, {top, top}, 0, 0.0, -0.05));
    w.set_gravity(0.0, -9.81);
    w.set_reorder_every(1);
    w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
    // A skin of 8e-4 radii: the settling grains' drift calls for a rebuild every 20 steps or so.
    w.set_skin(0.4e-6);
    if (!pair_cuts.empty()) w.fix_share_cuts(pair_cuts, particle_cuts);
    // Forced rebuilds with live springs: the parallel build and the spring restore run too.
    w.initialise();  // so that the first step's servo, too, reads the walls' first forces
    std::int64_t moves = 0;
    const auto push_back_left_wall = [&] {
      if (uneven && moves++ / 64 % 2 == 0)
        for (const double until = omp_get_wtime() + 3e-4; omp_get_wtime() < until;) {
        }
      Wall& left = w.walls()[1];
      left.vx = servo ? -1e-3 * left.elastic_normal_force / (left.normal_stiffness * w.time_step() + 1.0) : 0.0;
    };
    constexpr int rounds = 10;
    for (int round = 0; round < rounds; ++round) {
      if (stepwise) {
        for (int s = 0; s < 100; ++s) {
          if (growth != 1.0) w.scale_radii(growth);
          push_back_left_wall();
          w.step();
        }
      } else if (growth != 1.0) {
        w.run_growing(100, growth, push_back_left_wall);
      } else {
        w.run(100, push_back_left_wall);
      }
      w.refresh_neighbours();
    }
    if (servo) REQUIRE(w.walls()[1].displacement_x < 0.0);
    // Most of the top row still touches the top wall.
    REQUIRE(std::count_if(w.wall_contacts().begin(), w.wall_contacts().end(),
                          [](const WallContact& c) { return c.wall == 2; }) >= 60);
    REQUIRE(w.neighbours().size() >= parallel_threshold);
    automatic_rebuilds = w.statistics().neighbour_rebuilds - rounds;
    return trajectory_state(w);
  };
  const int saved = omp_get_max_threads();
  const auto one = run(1, false);
  const auto two = run(2, false);
  // run() leaves its region for each rebuild a drift calls for, mid-step: this scene has them.
  CHECK(automatic_rebuilds >= 5);
  const auto two_stepwise = run(2, true);
  const auto pairs_low = run(2, false, {0.0, 0.2, 1.0}, {0.0, 0.7, 1.0});
  const auto pairs_high = run(2, false, {0.0, 0.9, 1.0}, {0.0, 0.3, 1.0});
  const auto three = run(3, false, {0.0, 0.1, 0.5, 1.0}, {0.0, 0.6, 0.65, 1.0});
  const auto three_stepwise = run(3, true, {0.0, 0.1, 0.5, 1.0}, {0.0, 0.6, 0.65, 1.0});
  const auto servo_one = run(1, true, {}, {}, true);
  const auto servo_two = run(2, false, {}, {}, true);
  const auto servo_uneven = run(2, false, {}, {}, true, 1.0, true);
  // Radii growing by 1e-9 m a step: a quarter of half the skin in 100 steps.
  constexpr double growth = 1.0 + 2e-6;
  const auto grow_one = run(1, true, {}, {}, true, growth);
  const std::int64_t growing_rebuilds = automatic_rebuilds;
  const auto grow_two = run(2, false, {}, {}, true, growth);
  const auto grow_three = run(3, false, {0.0, 0.1, 0.5, 1.0}, {0.0, 0.6, 0.65, 1.0}, true, growth);
  omp_set_num_threads(saved);
  CHECK(servo_one != one);
  CHECK(servo_one == servo_two);
  CHECK(servo_one == servo_uneven);
  CHECK(grow_one != servo_one);
  CHECK(growing_rebuilds > 0);
  CHECK(grow_one == grow_two);
  CHECK(grow_one == grow_three);
  CHECK(one == two);
  CHECK(one == two_stepwise);
  CHECK(one == pairs_low);
  CHECK(one == pairs_high);
  CHECK(one == three);
  CHECK(one == three_stepwise);
}

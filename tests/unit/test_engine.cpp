// The engine: neighbour lists against brute force, springs across rebuilds and reorderings,
// conservation laws, SIMD against scalar kernels, threads against serial, wall joints.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

/// Pairs of tags the neighbour list holds, and those brute force says it must hold.
template <class Model>
std::pair<std::set<std::pair<int, int>>, std::set<std::pair<int, int>>> listed_and_required(const World<Model>& w) {
  const auto& s = w.particles();
  const auto x = s.template get<field::X>();
  const auto y = s.template get<field::Y>();
  const auto r = s.template get<field::Radius>();
  const auto tag = s.template get<field::Tag>();
  std::set<std::pair<int, int>> listed, required;
  const auto& nl = w.neighbours();
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const int a = tag[static_cast<std::size_t>(nl.i()[k])], b = tag[static_cast<std::size_t>(nl.j()[k])];
    listed.insert({std::min(a, b), std::max(a, b)});
  }
  for (std::size_t a = 0; a < w.size(); ++a)
    for (std::size_t b = a + 1; b < w.size(); ++b)
      if (std::hypot(x[a] - x[b], y[a] - y[b]) < r[a] + r[b])
        required.insert({std::min(tag[a], tag[b]), std::max(tag[a], tag[b])});
  return {listed, required};
}

}  // namespace

TEST_CASE("The neighbour list holds every touching pair that brute force finds, once", "[engine][neighbours]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  auto w = make_world<FullModel>(quartz(), 0.5, 0.1, 0.2, 0.2);
  add_random_packing(w, 30, 20, 0.175e-3, 0.525e-3, 2.0, 500.0, seed);
  w.set_skin(0.1e-3);
  w.set_reorder_every(2);
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  for (int round = 0; round < 6; ++round) {
    const auto [listed, required] = listed_and_required(w);
    INFO("round " << round << ", rebuilds " << w.statistics().neighbour_rebuilds);
    CHECK(listed.size() == w.neighbours().size());  // no duplicates
    CHECK(std::includes(listed.begin(), listed.end(), required.begin(), required.end()));
    w.run(1000);
  }
  CHECK(w.statistics().neighbour_rebuilds > 4);
  CHECK(w.statistics().reorders >= 2);
}

TEST_CASE("Contact springs survive neighbour rebuilds and reorderings", "[engine][history]") {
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

TEST_CASE("A neighbour rebuild holds hardly more memory than the state between rebuilds", "[engine][memory]") {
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

TEST_CASE("Without walls and gravity, linear and angular momentum are conserved", "[engine][conservation]") {
  auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.5, 0.5);
  add_random_packing(w, 12, 12, 0.4995e-3, 0.5e-3, 0.2, 200.0, 11, 0.9995e-3);
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  auto momentum = [&] {
    const auto& s = w.particles();
    std::array<double, 3> p{0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < w.size(); ++k) {
      const MassProperties mp = mass_properties(MassModel::sphere, s.get<field::Radius>()[k], quartz().density);
      const double vx = s.get<field::VX>()[k], vy = s.get<field::VY>()[k];
      p[0] += mp.mass * vx;
      p[1] += mp.mass * vy;
      p[2] += mp.mass * (s.get<field::X>()[k] * vy - s.get<field::Y>()[k] * vx) + s.get<field::Omega>()[k] * mp.inertia;
    }
    return p;
  };
  const auto before = momentum();
  const double scale = std::abs(before[0]) + std::abs(before[1]) + 1e-12;
  w.run(5000);
  const auto after = momentum();
  REQUIRE(w.neighbours().size() > 100);
  CHECK_THAT(after[0], WithinAbs(before[0], 1e-12 * scale));
  CHECK_THAT(after[1], WithinAbs(before[1], 1e-12 * scale));
  CHECK_THAT(after[2], WithinAbs(before[2], 1e-9 * std::abs(before[2]) + 1e-18));
}

TEST_CASE("Without damping or friction, energy is conserved over 10^5 steps within 0.01 %", "[engine][conservation]") {
  auto w = make_world<FrictionlessModel>(quartz(), 0.0, 0.0);
  add_random_packing(w, 8, 8, 0.3e-3, 0.45e-3, 0.5, 0.0, 5, 1e-3);
  const double side = 8e-3;
  w.add_wall(
      Wall::polyline("box", {-0.6e-3, side, side, -0.6e-3, -0.6e-3}, {-0.6e-3, -0.6e-3, side, side, -0.6e-3}, 0));
  w.set_time_step(0.05 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  const double e0 = w.energy().total();
  double worst = 0.0;
  for (int s = 0; s < 100; ++s) {
    w.run(1000);
    worst = std::max(worst, std::abs(w.energy().total() - e0) / e0);
  }
  INFO("largest relative energy error " << worst << " over " << w.steps() << " steps; wall contacts now "
                                        << w.wall_contacts().size());
  CHECK(worst < 1e-4);
}

TEMPLATE_TEST_CASE("The SIMD contact kernel equals the scalar kernel to 1e-13 relative in double, 1e-6 in float",
                   "[kernels][simd]", double, float) {
  auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.7, 0.7);
  add_random_packing(w, 40, 25, 0.4e-3, 0.525e-3, 0.1, 100.0, 3, 0.945e-3);
  w.initialise();
  const auto& nl = w.neighbours();
  const std::size_t m = nl.size();
  std::vector<double> ta(m, 1e-9), tb(m, 1e-9), ra(m, 1e-12), rb(m, 1e-12);
  std::vector<TestType> out_a(4 * m), out_b(4 * m);
  PairKernelPairs pa{nl.i(), nl.j(), ta.data(), ra.data()}, pb{nl.i(), nl.j(), tb.data(), rb.data()};
  PairKernelResults<TestType> oa{out_a.data(), out_a.data() + m, out_a.data() + 2 * m, out_a.data() + 3 * m};
  PairKernelResults<TestType> ob{out_b.data(), out_b.data() + m, out_b.data() + 2 * m, out_b.data() + 3 * m};
  compute_pair_forces_scalar(w.model(), w.pair_table(), w.kernel_particles(), pb, ob, 0, m, 1e-8);
  // Every instruction set this build can dispatch to here, the best last (it stays in use).
  const KernelIsa best = kernel_isa_available();
  for (const KernelIsa isa : all_kernel_isas) {
    if (limit_kernel_isa(isa) != isa) continue;  // not available here
    std::fill(ta.begin(), ta.end(), 1e-9);
    std::fill(ra.begin(), ra.end(), 1e-12);
    compute_pair_forces(w.model(), w.pair_table(), w.kernel_particles(), pa, oa, 0, m, 1e-8);
    double worst = 0.0, scale = 0.0;
    int touching = 0;
    for (std::size_t k = 0; k < 4 * m; ++k) {
      worst = std::max(worst, static_cast<double>(std::abs(out_a[k] - out_b[k])));
      scale = std::max(scale, static_cast<double>(std::abs(out_b[k])));
      touching += k < m && out_b[k] != 0.0;
    }
    for (std::size_t k = 0; k < m; ++k) worst = std::max(worst, std::abs(ta[k] - tb[k]) + std::abs(ra[k] - rb[k]));
    INFO("kernels with " << kernel_isa_name(isa));
    REQUIRE(touching > 100);
    const double tolerance = std::is_same_v<TestType, double> ? 1e-13 : 1e-6;
    CHECK(worst <= tolerance * scale);
  }
  REQUIRE(limit_kernel_isa(best) == best);

  SECTION("the constants broadcast for one material equal those gathered per pair, to the bit") {
    PairKernelParticles gathered = w.kernel_particles();
    REQUIRE(gathered.uniform_material == 0);
    gathered.uniform_material = -1;
    std::vector<double> tc(m, 1e-9), rc(m, 1e-12);
    std::vector<TestType> out_c(4 * m);
    PairKernelPairs pc{nl.i(), nl.j(), tc.data(), rc.data()};
    PairKernelResults<TestType> oc{out_c.data(), out_c.data() + m, out_c.data() + 2 * m, out_c.data() + 3 * m};
    compute_pair_forces(w.model(), w.pair_table(), gathered, pc, oc, 0, m, 1e-8);
    CHECK(out_c == out_a);
    CHECK(tc == ta);
    CHECK(rc == ra);
  }
}

TEST_CASE("Thread shares cover the range once, in order, each starting on a cache line", "[engine][omp]") {
  const int saved = omp_get_max_threads();
  for (const int threads : {1, 2, 3, 4}) {
    for (const std::size_t n : {std::size_t{0}, std::size_t{1}, std::size_t{15}, std::size_t{16}, std::size_t{17},
                                std::size_t{9327}, std::size_t{100001}}) {
      std::vector<IndexRange> parts(static_cast<std::size_t>(threads));
      int team = 0;
#pragma omp parallel num_threads(threads)
      {
        parts[static_cast<std::size_t>(omp_get_thread_num())] = thread_share(n);
#pragma omp single
        team = omp_get_num_threads();
      }
      parts.resize(static_cast<std::size_t>(team));  // the runtime may give fewer threads
      INFO(threads << " threads asked, " << team << " given, n = " << n);
      CHECK(parts.front().begin == 0);
      CHECK(parts.back().end == n);
      for (std::size_t t = 0; t < parts.size(); ++t) {
        CHECK(parts[t].begin <= parts[t].end);
        CHECK(parts[t].begin % share_alignment == 0);
        if (t + 1 < parts.size()) CHECK(parts[t].end == parts[t + 1].begin);
      }
      if (n == 100001) CHECK(parts.back().end - parts.back().begin <= n / parts.size() + share_alignment + 1);
    }
  }
  omp_set_num_threads(saved);
}

TEST_CASE("The load balance moves the cuts until threads of different speeds finish together", "[engine][omp]") {
  // Thread 1 needs three times as long per particle as thread 0: equal times need 3/4 : 1/4.
  LoadBalance balance;
  const std::size_t n = 9327;
  const auto fake_step = [&] {
#pragma omp parallel num_threads(2)
    {
      const IndexRange share = balance.share(n);
      const double per_particle = omp_get_thread_num() == 0 ? 1e-9 : 3e-9;
      balance.add_busy(per_particle * static_cast<double>(share.end - share.begin));
    }
    balance.end_step(2);
  };
  int team = 0;
#pragma omp parallel num_threads(2)
#pragma omp single
  team = omp_get_num_threads();
  if (team < 2) {
    WARN("the OpenMP runtime gives one thread: nothing to balance");
    return;
  }
  for (int s = 0; s < 20 * LoadBalance::window; ++s) fake_step();
  REQUIRE(balance.fractions().size() == 3);
  CHECK(balance.fractions()[1] == Approx(0.75).margin(0.01));
  // Fixed cuts stay; the shares still cover [0, n) in order, aligned.
  balance.set_fractions({0.0, 0.1, 1.0}, true);
  for (int s = 0; s < 4 * LoadBalance::window; ++s) fake_step();
  CHECK(balance.fractions()[1] == 0.1);
  std::array<IndexRange, 2> parts{};
#pragma omp parallel num_threads(2)
  parts[static_cast<std::size_t>(omp_get_thread_num())] = balance.share(n);
  CHECK(parts[0].begin == 0);
  CHECK(parts[0].end == 928);  // 932.7 rounded down to a multiple of 16
  CHECK(parts[1].begin == 928);
  CHECK(parts[1].end == n);
  // A team of another size gets equal shares until the cuts are set again.
  balance.set_fractions({});
  balance.end_step(3);
  REQUIRE(balance.fractions().size() == 4);
  CHECK(balance.fractions()[1] == Approx(1.0 / 3.0));
}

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

TEST_CASE("A wall sums the elastic part of its contacts' normal forces and their stiffness", "[engine][wall]") {
  // Two spheres pressed into a floor at different depths and moving into it (so the dashpot
  // adds to the wall's force but not to the elastic sum): Hertz, F = 4/3 E* sqrt(R) d^1.5 and
  // k = 2 E* sqrt(R d) with R the sphere's radius against a flat wall.
  auto w = make_world<FullModel>(quartz(), 0.5, 0.1, 0.3, 0.3);
  const double r = 0.5e-3, d1 = 2e-7, d2 = 5e-7;
  w.add_particle(1, 0.0, r - d1, r, 0, 0.0, -0.01);
  w.add_particle(2, 3e-3, r - d2, r, 0, 0.0, -0.02);
  w.add_wall(Wall::polyline("floor", {-2e-3, 5e-3}, {0.0, 0.0}, 0));
  w.add_wall(Wall::polyline("roof", {-2e-3, 5e-3}, {5e-3, 5e-3}, 0));
  w.set_time_step(1e-8);
  w.initialise();
  const double e_star = quartz().young_modulus() / (2.0 * (1.0 - quartz().poisson * quartz().poisson));
  const auto hertz = [&](double d) { return 4.0 / 3.0 * e_star * std::sqrt(r) * std::pow(d, 1.5); };
  const auto stiffness = [&](double d) { return 2.0 * e_star * std::sqrt(r * d); };
  const Wall& floor = w.walls()[0];
  CHECK(floor.elastic_normal_force == Approx(hertz(d1) + hertz(d2)).epsilon(1e-6));
  CHECK(floor.normal_stiffness == Approx(stiffness(d1) + stiffness(d2)).epsilon(1e-6));
  CHECK(-floor.fy > 1.01 * floor.elastic_normal_force);  // the dashpot pushes too
  CHECK(w.walls()[1].elastic_normal_force == 0.0);
  CHECK(w.walls()[1].normal_stiffness == 0.0);
}

TEST_CASE(
    "The health check's overlap, the energies and the stiffness monitor's step are those of every contact, walls "
    "included, on any thread count",
    "[engine][health]") {
  // A soft packing of 4,900 grains (some 12,000 listed pairs: its loops run on every thread)
  // on a floor one grain is pressed into, the deepest contact of all; the reference goes
  // through for_each_contact, each contact built whole.
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.3, 0.3);
  add_random_packing(w, 70, 70, 0.4e-3, 0.5e-3, 0.05, 5.0, 17, 0.9e-3);
  const double r_deep = 0.5e-3;
  w.add_particle(9001, 10e-3, -0.5e-3 - r_deep + 0.3 * r_deep, r_deep, 0);
  w.add_wall(Wall::polyline("floor", {-1e-3, 70e-3}, {-0.5e-3, -0.5e-3}, 0));
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  for (int round = 0; round < 2; ++round) {
    double worst = 0.0, normal = 0.0, tangential = 0.0;
    std::size_t deepest = 0, wall_contacts = 0;
    bool deepest_on_wall = false;
    ModeSteps stiffest;
    w.for_each_contact([&](const auto& c) {
      stiffest.take_smaller(w.modes_of(c));
      if (c.overlap / c.r_min > worst) {
        worst = c.overlap / c.r_min;
        deepest = c.i;
        deepest_on_wall = c.wall >= 0;
      }
      const double sd = std::sqrt(c.r_eff * c.overlap);
      normal += FullModel::normal_slot::energy(c.params, c.overlap, sd);
      const double k_t = FullModel::tangential_slot::stiffness(c.params, sd);
      if (k_t > 0.0) tangential += 0.5 * c.spring_t * c.spring_t / k_t;
      wall_contacts += c.wall >= 0;
    });
    INFO("round " << round << ": largest overlap ratio " << worst << ", wall contacts " << wall_contacts);
    REQUIRE(wall_contacts > 0);
    const auto deepest_id = w.particles().get<field::Id>()[deepest];
    if (round == 0) {
      CHECK(deepest_id == 9001);
      CHECK(deepest_on_wall);
      CHECK(worst > 0.25);
    }
    double kinetic = 0.0, rotation = 0.0;
    const ParticleMasses masses = w.particle_masses();
    const auto& ps = w.particles();
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double vx = ps.get<field::VX>()[k], vy = ps.get<field::VY>()[k], omega = ps.get<field::Omega>()[k];
      kinetic += 0.5 * masses.mass(k) * (vx * vx + vy * vy);
      rotation += 0.5 * masses.inertia(k) * omega * omega;
    }
    const int threads_before = omp_get_max_threads();
    REQUIRE(stiffest.critical() < std::numeric_limits<double>::infinity());
    omp_set_num_threads(1);
    const EnergyReport one = w.energy();
    // Summed in blocks: round-off apart from the sums in one line, the same bits on any thread count.
    CHECK_THAT(one.elastic_normal, WithinRel(normal, 1e-12));
    CHECK_THAT(one.elastic_tangential, WithinRel(tangential, 1e-12));
    CHECK_THAT(one.kinetic_translation, WithinRel(kinetic, 1e-12));
    CHECK_THAT(one.kinetic_rotation, WithinRel(rotation, 1e-12));
    for (const int threads : {1, 2, 3}) {
      omp_set_num_threads(threads);
      CHECK(w.max_overlap_ratio() == worst);
      CHECK(w.check_health(worst * 1.01) == worst);
      const ModeSteps modes = w.current_mode_steps();  // the stiffness monitor's
      CHECK(modes.normal == stiffest.normal);
      CHECK(modes.tangential == stiffest.tangential);
      CHECK(modes.rolling == stiffest.rolling);
      const EnergyReport e = w.energy();
      CHECK(e.elastic_normal == one.elastic_normal);
      CHECK(e.elastic_tangential == one.elastic_tangential);
      CHECK(e.kinetic_translation == one.kinetic_translation);
      CHECK(e.kinetic_rotation == one.kinetic_rotation);
      CHECK(e.gravity_potential == one.gravity_potential);
    }
    omp_set_num_threads(threads_before);
    if (round == 1) CHECK((tangential > 0.0 && kinetic > 0.0 && rotation > 0.0));
    CHECK_THROWS_WITH(w.check_health(worst * 0.99),
                      Catch::Contains("particle " + std::to_string(deepest_id) + " (") &&
                          Catch::Contains(deepest_on_wall ? "against wall 0 (floor)" : " and particle "));
    w.run(20);  // springs loaded; the deep grain is pushed back and a pair may be the deepest
  }
}

TEST_CASE("Every instruction set integrates the same trajectory, with one material or two", "[engine][simd]") {
  // The kicks, the drift and the force sum run in the dispatched copies too (with_kernel_isa),
  // the masses from one coefficient or gathered per material (ParticleMasses::visit).
  auto run = [](bool two_materials) {
    PairTable table(2);
    const ElasticMaterial heavy{4000.0, 40.0e9, 0.25};
    table.set(0, 0, make_pair_params(quartz(), quartz(), 0.5, 0.1));
    table.set(0, 1, make_pair_params(quartz(), heavy, 0.4, 0.1));
    table.set(1, 1, make_pair_params(heavy, heavy, 0.3, 0.1));
    FullModel model;
    model.damping = {0.3, 0.3};
    World<FullModel> w(model, {quartz(), heavy}, table);
    add_random_packing(w, 30, 20, 0.4e-3, 0.525e-3, 0.1, 100.0, 5, 0.945e-3, two_materials ? 3 : 0);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.04}, {-0.6e-3, -0.6e-3}, 0, 0.01, 0.0));
    w.set_gravity(0.0, -9.81);
    w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
    w.run(200);
    return trajectory_state(w);
  };
  const KernelIsa best = kernel_isa_available();
  for (const bool two : {false, true}) {
    REQUIRE(limit_kernel_isa(KernelIsa::baseline) <= best);
    const auto reference = run(two);
    for (const KernelIsa isa : all_kernel_isas) {
      if (limit_kernel_isa(isa) != isa) continue;
      const auto state = run(two);
      INFO("instruction set " << kernel_isa_name(isa) << (two ? ", two materials" : ", one material"));
      REQUIRE(state.size() == reference.size());
      // Fused multiply-adds round differently; 200 steps do not amplify that beyond 1e-9.
      double worst = 0.0, scale = 0.0;
      for (std::size_t k = 0; k < state.size(); k += 3) {
        worst = std::max(worst, std::abs(state[k] - reference[k]));
        scale = std::max(scale, std::abs(reference[k]));
      }
      CHECK(worst <= 1e-9 * scale);
      double moved = 0.0;
      for (std::size_t k = 1; k < state.size(); k += 3) moved = std::max(moved, std::abs(reference[k]));
      CHECK(moved > 0.0);
    }
  }
  REQUIRE(limit_kernel_isa(best) == best);
}

TEST_CASE("A particle sliding across the joint of two wall segments feels no jump", "[engine][walls]") {
  // A flat wall split at x = 0 into two segments, and a bent one (a peak at x = 0).
  const double r = 0.5e-3;
  auto normal_force_along = [&](std::vector<double> ys) {
    auto w = make_world<FrictionlessModel>(quartz(), 0.0, 0.0);
    w.add_particle(1, -0.3 * r, r - 1e-6, r, 0);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.0, 0.01}, std::move(ys), 0));
    w.set_time_step(1e-9);
    w.initialise();
    std::vector<double> f;
    for (int s = 0; s <= 60; ++s) {
      w.particles().get<field::X>()[0] = -0.3 * r + s * 0.01 * r;
      w.particles().get<field::Y>()[0] = r - 1e-6;
      w.particles().get<field::VX>()[0] = 0.0;
      w.particles().get<field::VY>()[0] = 0.0;
      w.step();
      f.push_back(std::hypot(w.walls()[0].fx, w.walls()[0].fy));
    }
    return f;
  };
  const auto flat = normal_force_along({0.0, 0.0, 0.0});
  for (std::size_t s = 1; s < flat.size(); ++s) CHECK_THAT(flat[s], WithinRel(flat[0], 1e-6));
  // Over a blunt peak the force changes smoothly: no step bigger than a few per cent.
  const auto peak = normal_force_along({-2e-5, 0.0, -2e-5});
  for (std::size_t s = 1; s < peak.size(); ++s) CHECK(std::abs(peak[s] - peak[s - 1]) < 0.05 * flat[0]);
}

TEST_CASE("The damped critical step is the stability limit of a resting contact", "[engine][stability]") {
  // The closed form first: 2/omega undamped, 2 (sqrt 2 - 1)/omega at zeta = 1.
  CHECK_THAT(detail::damped_critical_step(4.0, 0.0, 1.0), WithinRel(1.0, 1e-12));
  CHECK_THAT(detail::damped_critical_step(1.0, 2.0, 1.0), WithinRel(2.0 * (std::sqrt(2.0) - 1.0), 1e-12));
  // Then the engine: a grain resting on a floor under gravity, pushed 1 % deeper than its
  // equilibrium overlap, run at 0.9 and 1.1 of the critical step its contact reports. Below
  // the limit the disturbance stays within the discrete orbit's bound (2.3 times the push at
  // 0.9 undamped) or dies away; above it, it grows until the grain bounces.
  const double r = 0.5e-3, g = 9.81;
  for (const double zeta : {0.0, 0.5, 1.0}) {
    auto disturbance = [&](double fraction) {
      auto w = make_world<FrictionlessModel>(quartz(), 0.0, 0.0, zeta, 0.0);
      const PairParams p = w.pair_table()(0, 0);
      const double m = mass_properties(MassModel::sphere, r, quartz().density).mass;
      const double d0 = hertz_overlap_at_force(m * g, p.e_star, r);
      const double push = 0.01 * d0;
      w.add_particle(1, 0.0, r - d0 - push, r, 0);
      w.add_wall(Wall::polyline("floor", {-0.01, 0.01}, {0.0, 0.0}, 0));
      w.set_gravity(0.0, -g);
      w.set_time_step(1e-12);
      w.initialise();
      w.set_time_step(fraction * w.current_mode_steps().normal);
      double worst = 0.0;
      for (int s = 0; s < 400; ++s) {
        w.step();
        if (s >= 200) worst = std::max(worst, std::abs(r - w.particles().get<field::Y>()[0] - d0));
      }
      return worst / push;
    };
    INFO("zeta = " << zeta);
    CHECK(disturbance(0.9) < 2.5);
    CHECK(disturbance(1.1) > 20.0);
  }
}

TEST_CASE("A restored state continues bit for bit; a damaged one is refused", "[engine][checkpoint]") {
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

TEST_CASE("A stuck contact limits the step near 1.07 sqrt(m/k_t), not 2 sqrt(m/k_t)", "[engine][stability]") {
  // A sphere resting on a floor with friction high enough to stay stuck, nudged sideways: the
  // tangential spring then drives the centre and the spin together (inverse mass 3.5/m).
  // Friction 10 keeps it stuck while the force grows.
  // Undamped, at 0.9 of the tangential critical step the nudge stays bounded; at 1.1 it grows
  // until the contact slides. The undamped normal mode is stable at both (its limit is higher).
  const double r = 0.5e-3, g = 9.81, nudge = 1e-6;  // m/s: far below what slides at friction 10
  auto excursion = [&](double fraction) {
    auto w = make_world<NoRollingModel>(quartz(), 10.0, 0.0, 0.0, 0.0);
    const PairParams p = w.pair_table()(0, 0);
    const double m = mass_properties(MassModel::sphere, r, quartz().density).mass;
    const double d0 = hertz_overlap_at_force(m * g, p.e_star, r);
    w.add_particle(1, 0.0, r - d0, r, 0, nudge, 0.0, 0.0);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.01}, {0.0, 0.0}, 0));
    w.set_gravity(0.0, -g);
    w.set_time_step(1e-12);
    w.initialise();
    const ModeSteps modes = w.current_mode_steps();
    REQUIRE(modes.tangential < modes.normal);
    const double k_t = MindlinTangential::stiffness(p, std::sqrt(r * d0));
    CHECK_THAT(modes.tangential, WithinRel(2.0 / std::sqrt(3.5 * k_t / m), 0.01));
    w.set_time_step(fraction * modes.tangential);
    const double omega = std::sqrt(3.5 * k_t / m);
    double worst = 0.0;
    for (int s = 0; s < 400; ++s) {
      w.step();
      if (s >= 200) worst = std::max(worst, std::abs(w.walls()[0].fx));
    }
    // The tangential force, in units of the continuous oscillation's amplitude (the sphere may
    // also roll freely, which moves its centre but loads no spring).
    return worst / (k_t * nudge / omega);
  };
  CHECK(excursion(0.9) < 3.0);
  CHECK(excursion(1.1) > 20.0);
}

// ---- Extreme geometries: size ratios, crowded cells, corners, fast particles --------------

#include <array>
#include <iterator>
#include <limits>
#include <random>
#include <vector>

namespace {

using TagPair = std::pair<int, int>;

/// The neighbour list's pairs by tag (smaller first), sorted, duplicates kept.
template <class W>
std::vector<TagPair> listed_tag_pairs(const W& w) {
  const auto tag = w.particles().template get<field::Tag>();
  const auto& nl = w.neighbours();
  std::vector<TagPair> out;
  out.reserve(nl.size());
  for (std::size_t k = 0; k < nl.size(); ++k) {
    const int a = tag[static_cast<std::size_t>(nl.i()[k])], b = tag[static_cast<std::size_t>(nl.j()[k])];
    out.push_back({std::min(a, b), std::max(a, b)});
  }
  std::sort(out.begin(), out.end());
  return out;
}

/// Brute force over all pairs: those with |x_a - x_b| < r_a + r_b + extra, by tag, sorted.
/// extra = 0 gives the touching pairs; extra = skin gives, right after a rebuild, exactly the
/// pairs the list must hold (the same arithmetic as NeighbourList::build).
template <class W>
std::vector<TagPair> brute_tag_pairs(const W& w, double extra) {
  const auto x = w.particles().template get<field::X>();
  const auto y = w.particles().template get<field::Y>();
  const auto r = w.particles().template get<field::Radius>();
  const auto tag = w.particles().template get<field::Tag>();
  std::vector<TagPair> out;
  const std::size_t n = w.size();
  for (std::size_t a = 0; a < n; ++a)
    for (std::size_t b = a + 1; b < n; ++b) {
      const double dx = x[b] - x[a], dy = y[b] - y[a];
      const double reach = r[a] + r[b] + extra;
      if (dx * dx + dy * dy < reach * reach) out.push_back({std::min(tag[a], tag[b]), std::max(tag[a], tag[b])});
    }
  std::sort(out.begin(), out.end());
  return out;
}

bool has_duplicates(const std::vector<TagPair>& sorted) {
  return std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end();
}

/// Required pairs the listed ones lack.
std::vector<TagPair> missing_pairs(const std::vector<TagPair>& listed, const std::vector<TagPair>& required) {
  std::vector<TagPair> out;
  std::set_difference(required.begin(), required.end(), listed.begin(), listed.end(), std::back_inserter(out));
  return out;
}

}  // namespace

TEST_CASE("A 1:20 packing keeps every contact listed, once, and conserves energy", "[engine][stability][extreme]") {
  // 64 large grains (r 0.95..1 mm) on a 2.2 mm square lattice, and in each of its 49
  // interstices a cluster of 45 small ones (r 0.05..0.06 mm, 0.126 mm apart): 2269 grains,
  // r_max / r_min = 20 exactly. Rubber-like, frictionless and undamped, with random velocities
  // (small ones up to 1 m/s per component, large ones, 8000 times heavier, up to 0.02 m/s: a
  // similar kinetic energy per grain) so that small grains cross their interstice and hit the
  // large ones and each other within the run. The total energy (kinetic and Hertz)
  // must stay constant to 1e-3: it grows if the step is unstable, and a contact the list
  // misses for a while is found later at a deep overlap, which adds elastic energy.
  auto w = make_world<FrictionlessModel>(rubbery(), 0.0, 0.0);
  const unsigned seed = GENERATE(1u, 2u);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double big = 1e-3, small = 0.05e-3, pitch = 2.2e-3, sub = 0.126e-3;
  int id = 1;
  for (int j = 0; j < 8; ++j)
    for (int i = 0; i < 8; ++i) {
      const double r = id == 1 ? big : big * (0.95 + 0.05 * u(rng));
      const double vx = 0.02 * (2 * u(rng) - 1), vy = 0.02 * (2 * u(rng) - 1);
      w.add_particle(id++, i * pitch, j * pitch, r, 0, vx, vy);
    }
  const int large = id - 1;
  const double room = pitch / std::sqrt(2.0) - big - 1.2 * small - 0.02e-3;  // for small centres
  bool first_small = true;
  for (int cj = 0; cj < 7; ++cj)
    for (int ci = 0; ci < 7; ++ci)
      for (int b = -3; b <= 3; ++b)
        for (int a = -3; a <= 3; ++a) {
          if (std::hypot(a * sub, b * sub) > room) continue;
          const double r = first_small ? small : small * (1.0 + 0.2 * u(rng));
          first_small = false;
          const double vx = 2 * u(rng) - 1, vy = 2 * u(rng) - 1;
          w.add_particle(id++, (ci + 0.5) * pitch + a * sub, (cj + 0.5) * pitch + b * sub, r, 0, vx, vy);
        }
  REQUIRE(w.size() > 2000);
  const auto radius = w.particles().get<field::Radius>();
  REQUIRE(*std::max_element(radius.begin(), radius.end()) / *std::min_element(radius.begin(), radius.end()) ==
          Approx(20.0));
  w.set_skin(0.2 * small);
  w.set_reorder_every(5);
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  REQUIRE(brute_tag_pairs(w, 0.0).empty());  // nothing touches at the start
  const double e0 = w.energy().total();
  double worst_energy = 0.0, worst_overlap = 0.0;
  std::size_t mixed_contacts = 0, contacts = 0;
  for (int round = 0; round < 6; ++round) {
    w.run(500);
    const auto listed = listed_tag_pairs(w);
    const auto required = brute_tag_pairs(w, 0.0);
    const auto missing = missing_pairs(listed, required);
    INFO("after " << w.steps() << " steps: " << listed.size() << " listed, " << required.size() << " touching, "
                  << missing.size() << " missing, rebuilds " << w.statistics().neighbour_rebuilds);
    CHECK_FALSE(has_duplicates(listed));
    CHECK(missing.empty());
    contacts += required.size();
    for (const auto& p : required) mixed_contacts += (p.first < large) != (p.second < large);
    worst_energy = std::max(worst_energy, std::abs(w.energy().total() - e0) / e0);
    worst_overlap = std::max(worst_overlap, w.max_overlap_ratio());
  }
  INFO("dt " << w.time_step() << " s, " << w.size() << " grains, touching pairs seen " << contacts << " (large-small "
             << mixed_contacts << "), largest relative energy change " << worst_energy << ", largest overlap ratio "
             << worst_overlap << ", rebuilds " << w.statistics().neighbour_rebuilds);
  CHECK(mixed_contacts > 20);  // the 1:20 contacts happened
  CHECK(w.statistics().neighbour_rebuilds > 20);
  CHECK(worst_energy < 1e-3);
  // The deepest head-on impact of two small grains at the largest relative speed (2 sqrt 2
  // m/s), in their radius (d / r does not depend on r at a given speed). A small grain pinched
  // between a large one and another grain goes somewhat deeper (0.085..0.104 r over seeds 1..6;
  // with the large grains at 0.2 m/s a pinched one reached 0.19 r: physics, not a fault).
  const double m_small = mass_properties(MassModel::sphere, small, rubbery().density).mass;
  const double impact =
      hertz_impact_overlap(2.0 * std::sqrt(2.0), 0.5 * m_small, w.pair_table()(0, 0).e_star, 0.5 * small) / small;
  INFO("head-on impact overlap of two small grains at 2.8 m/s: " << impact << " r");
  CHECK(worst_overlap < 1.5 * impact);
  CHECK_NOTHROW(w.check_health(1.5 * impact));
}

TEST_CASE("Two thousand grains in the one cell of a huge grain are listed exactly, and no contact is missed",
          "[engine][stability][extreme]") {
  // 2250 grains (r 0.09..0.1 mm, 0.2 mm apart, a 10 x 9 mm block) beside one of r = 10 mm,
  // which makes the cells 20 mm wide: the centres' bounding box (19.9 x 8.8 mm) is one cell,
  // so the list is built from 2251 grains in one cell. The huge grain drives into the block
  // at 0.5 m/s; the small ones move at up to 1 m/s and spin.
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.2, 0.2);
  add_random_packing(w, 50, 45, 0.09e-3, 0.1e-3, 1.0, 2000.0, 17, 0.2e-3);
  const double R = 10e-3;
  w.add_particle(9999, -R - 0.1e-3 + 2e-6, 4.4e-3, R, 0, 0.5, 0.0, 0.0);  // touches the grain at (0, 4.4 mm)
  const double skin = 0.01e-3;
  w.set_skin(skin);
  w.set_reorder_every(3);
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  auto extent = [&] {
    const auto x = w.particles().get<field::X>();
    const auto y = w.particles().get<field::Y>();
    const auto [x0, x1] = std::minmax_element(x.begin(), x.end());
    const auto [y0, y1] = std::minmax_element(y.begin(), y.end());
    return std::max(*x1 - *x0, *y1 - *y0);
  };
  REQUIRE(extent() < 2.0 * R);  // one cell holds every centre

  const auto listed0 = listed_tag_pairs(w);
  const auto reach0 = brute_tag_pairs(w, skin);
  const std::size_t lacking = missing_pairs(listed0, reach0).size(), extra = missing_pairs(reach0, listed0).size();
  INFO("at the start: " << listed0.size() << " pairs listed, " << reach0.size() << " within reach, " << lacking
                        << " of them not listed, " << extra << " listed beyond reach");
  CHECK_FALSE(has_duplicates(listed0));
  CHECK(lacking == 0);
  CHECK(extra == 0);
  // The lattice's nearest neighbours and a grain by the huge one, not the n^2 / 2 = 2.5e6
  // pairs of the cell: at most the four lattice neighbours of each grain (2 n pairs), of which
  // those whose radii add up to more than 0.2 mm - skin are within reach (about half).
  CHECK(listed0.size() > w.size() / 2);
  CHECK(listed0.size() < 2 * w.size());

  std::size_t missed = 0, duplicated = 0, exact_checks = 0, wrong_after_rebuild = 0, big_contacts = 0;
  const int huge_tag = static_cast<int>(w.size()) - 1;
  for (int s = 0; s < 200; ++s) {
    const auto rebuilds = w.statistics().neighbour_rebuilds;
    w.step();
    const auto listed = listed_tag_pairs(w);
    const auto required = brute_tag_pairs(w, 0.0);
    missed += missing_pairs(listed, required).size();
    duplicated += has_duplicates(listed);
    for (const auto& p : required) big_contacts += p.second == huge_tag;
    if (w.statistics().neighbour_rebuilds != rebuilds) {
      // Rebuilt in this step, after the drift: positions are those the list was built from.
      ++exact_checks;
      wrong_after_rebuild += listed != brute_tag_pairs(w, skin);
    }
  }
  INFO("dt " << w.time_step() << " s, rebuilds " << w.statistics().neighbour_rebuilds << " (" << exact_checks
             << " compared exactly), contacts with the huge grain summed over steps " << big_contacts
             << ", pairs listed now " << w.neighbours().size() << ", largest overlap ratio " << w.max_overlap_ratio());
  CHECK(missed == 0);
  CHECK(duplicated == 0);
  CHECK(wrong_after_rebuild == 0);
  CHECK(exact_checks >= 8);   // rebuilt every 20 steps or so
  CHECK(big_contacts > 200);  // the huge grain kept touching small ones
  CHECK(w.neighbours().size() < 2 * w.size());
  CHECK(extent() < 2.0 * R);
  CHECK_NOTHROW(w.check_health(0.1));
}

TEST_CASE("Grains crowding a wall corner stay inside it, with small overlaps, and come to rest",
          "[engine][stability][extreme]") {
  // Two corners at the origin: a floor and a side wall (two walls) with gravity at 45 degrees
  // into the corner, and a 40 degree V (one polyline, an acute vertex) with gravity down.
  // 200 rubber-like grains (r 0.4..0.5 mm) on a 1.1 mm lattice, nearest the corner first,
  // settle under 10 g with friction and damping. Each wall is a line through the origin,
  // described by its inward normal.
  const int geometry = GENERATE(0, 1);
  const double g = 98.1, r_min = 0.4e-3, r_max = 0.5e-3;
  auto w = make_world<FullModel>(rubbery(), 0.5, 0.1, 0.3, 0.3);
  std::vector<std::array<double, 2>> normals;
  const double L = 50e-3;
  if (geometry == 0) {
    w.add_wall(Wall::polyline("floor", {-1e-3, L}, {0.0, 0.0}, 0));
    w.add_wall(Wall::polyline("side", {0.0, 0.0}, {-1e-3, L}, 0));
    normals = {{0.0, 1.0}, {1.0, 0.0}};
    w.set_gravity(-g / std::sqrt(2.0), -g / std::sqrt(2.0));
  } else {
    const double half = 20.0 * std::acos(-1.0) / 180.0;
    const double sx = std::sin(half), cy = std::cos(half);
    w.add_wall(Wall::polyline("funnel", {-L * sx, 0.0, L * sx}, {L * cy, 0.0, L * cy}, 0));
    normals = {{cy, sx}, {-cy, sx}};  // left arm, right arm
    w.set_gravity(0.0, -g);
  }
  auto clearance = [&](double x, double y) {  // distance of a centre inside both walls
    double d = std::numeric_limits<double>::infinity();
    for (const auto& n : normals) d = std::min(d, n[0] * x + n[1] * y);
    return d;
  };
  std::vector<std::array<double, 2>> sites;
  for (int j = 0; j < 60; ++j)
    for (int i = -30; i < 30; ++i) {
      const double x = (i + 0.5) * 1.1e-3, y = (j + 0.5) * 1.1e-3;
      if (clearance(x, y) > r_max + 0.05e-3) sites.push_back({x, y});
    }
  std::sort(sites.begin(), sites.end(),
            [](const auto& a, const auto& b) { return std::hypot(a[0], a[1]) < std::hypot(b[0], b[1]); });
  REQUIRE(sites.size() >= 200);
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (std::size_t k = 0; k < 200; ++k) {
    const double radius = r_min + (r_max - r_min) * u(rng);
    const double vx = 0.05 * (2 * u(rng) - 1), vy = 0.05 * (2 * u(rng) - 1);
    w.add_particle(static_cast<std::int64_t>(k) + 1, sites[k][0], sites[k][1], radius, 0, vx, vy);
  }
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  w.initialise();
  // Wall contacts brute force: every (grain, wall) whose centre lies within r of one of the
  // wall's segments must have a contact in wall_contacts().
  auto missed_wall_contacts = [&] {
    const auto px = w.particles().get<field::X>();
    const auto py = w.particles().get<field::Y>();
    const auto pr = w.particles().get<field::Radius>();
    const auto tag = w.particles().get<field::Tag>();
    std::set<std::pair<int, int>> found;
    for (const auto& c : w.wall_contacts()) found.insert({c.tag, c.wall});
    std::size_t missed = 0;
    for (std::size_t k = 0; k < w.size(); ++k)
      for (std::size_t wi = 0; wi < w.walls().size(); ++wi) {
        const Wall& wall = w.walls()[wi];
        bool touching = false;
        for (std::size_t sgm = 0; sgm < wall.segments(); ++sgm) {
          const double t = std::clamp(
              segment_parameter(wall.x[sgm], wall.y[sgm], wall.x[sgm + 1], wall.y[sgm + 1], px[k], py[k]), 0.0, 1.0);
          const double cx = wall.x[sgm] + t * (wall.x[sgm + 1] - wall.x[sgm]);
          const double cy = wall.y[sgm] + t * (wall.y[sgm + 1] - wall.y[sgm]);
          touching = touching || std::hypot(cx - px[k], cy - py[k]) < pr[k];
        }
        missed += touching && found.count({tag[k], static_cast<int>(wi)}) == 0;
      }
    return missed;
  };
  double ke_peak = 0.0, ke_late = 0.0, worst_overlap = 0.0;
  std::size_t wall_missed = 0;
  const int steps = 20000;
  for (int s = 0; s < steps; s += 100) {
    w.run(100);
    wall_missed += missed_wall_contacts();
    const double ke = w.energy().kinetic();
    ke_peak = std::max(ke_peak, ke);
    if (s >= steps - 2000) ke_late = std::max(ke_late, ke);
    worst_overlap = std::max(worst_overlap, w.max_overlap_ratio());
    REQUIRE_NOTHROW(w.check_health());
  }
  const auto x = w.particles().get<field::X>();
  const auto y = w.particles().get<field::Y>();
  const auto r = w.particles().get<field::Radius>();
  double worst_wall = -1.0, lowest = 1.0;
  std::size_t at_both = 0;
  for (std::size_t k = 0; k < w.size(); ++k) {
    const double c = clearance(x[k], y[k]);
    worst_wall = std::max(worst_wall, 1.0 - c / r[k]);  // overlap with the nearer wall, in radii
    lowest = std::min(lowest, c / r[k]);
    int touching = 0;
    for (const auto& n : normals) touching += n[0] * x[k] + n[1] * y[k] < r[k];
    at_both += touching == 2;
  }
  INFO("geometry " << geometry << ", dt " << w.time_step() << " s over " << w.steps() << " steps: wall contacts "
                   << w.wall_contacts().size() << ", grains touching both walls " << at_both
                   << ", deepest wall overlap " << worst_wall << " r (lowest clearance " << lowest
                   << " r), deepest overlap of all " << worst_overlap << ", kinetic energy peak " << ke_peak
                   << " J, in the last 2000 steps at most " << ke_late << " J; wall contacts missed (sampled every "
                   << "100 steps) " << wall_missed);
  CHECK(wall_missed == 0);
  CHECK(lowest > 0.0);          // no centre beyond either wall
  CHECK(worst_wall < 0.05);     // wall overlaps below 0.05 r, measured from the geometry
  CHECK(worst_overlap < 0.05);  // every contact, as the engine measures it
  CHECK(w.wall_contacts().size() > 20);
  CHECK(ke_late < 1e-3 * ke_peak);
  CHECK_NOTHROW(w.check_health(0.05));
}

TEST_CASE("A grain crossing several skins in one step is felt on the first step it touches",
          "[engine][stability][extreme]") {
  // A rubber-like grain (r = 0.5 mm) moving at 1 m/s, with the skin set to a fifth of its
  // travel in one step (several skins a step, a small fraction of its radius): the list is
  // rebuilt every step. Frictionless and undamped, so the force is exactly Hertz at the overlap.
  const double r = 0.5e-3, v = 1.0;
  const bool against_wall = GENERATE(false, true);
  auto w = make_world<FrictionlessModel>(rubbery(), 0.0, 0.0);
  const double gap = 0.2e-3;  // between surfaces at the start
  w.add_particle(1, -gap - (against_wall ? r : 2.0 * r), 0.0, r, 0, v, 0.0);
  if (against_wall)
    w.add_wall(Wall::polyline("wall", {0.0, 0.0}, {-5e-3, 5e-3}, 0));
  else
    w.add_particle(2, 0.0, 0.0, r, 0);  // at rest
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  const double travel = v * w.time_step();
  w.set_skin(travel / 5.0);
  REQUIRE(travel < 0.05 * r);
  const PairParams p = w.pair_table()(0, 0);
  const double r_eff = against_wall ? r : 0.5 * r;
  w.initialise();
  int first_overlap = -1, first_force = -1, steps_touching = 0;
  double worst_force_error = 0.0;
  for (int s = 1; s <= 1000; ++s) {
    w.step();
    const auto x = w.particles().get<field::X>();
    const auto fx = w.particles().get<field::FX>();
    const auto mover = static_cast<std::size_t>(w.index_of_tag(0));
    const double overlap = against_wall ? r + x[mover] : 2.0 * r - std::abs(x[1 - mover] - x[mover]);
    const double force = against_wall ? w.walls()[0].fx : fx[1 - mover];  // on the wall / resting grain
    if (overlap > 0.0 && first_overlap < 0) first_overlap = s;
    if (force != 0.0 && first_force < 0) first_force = s;
    if (overlap > 0.0) {
      ++steps_touching;
      const double hertz = 4.0 / 3.0 * p.e_star * std::sqrt(r_eff) * std::pow(overlap, 1.5);
      worst_force_error = std::max(worst_force_error, std::abs(force - hertz) / hertz);
      if (!against_wall) {
        const auto listed = listed_tag_pairs(w);
        const bool just_the_pair = listed.size() == 1 && listed[0] == TagPair{0, 1};
        CHECK(just_the_pair);
      }
    } else {
      CHECK(force == 0.0);
    }
    if (s > first_overlap + 10 && overlap <= 0.0 && first_overlap > 0) break;  // bounced off
  }
  INFO((against_wall ? "against a wall" : "against a grain")
       << ": dt " << w.time_step() << " s, travel per step " << travel / w.skin() << " skins = " << travel / r
       << " r; first overlap at step " << first_overlap << ", first force at step " << first_force << ", touching for "
       << steps_touching << " steps, largest relative deviation from Hertz " << worst_force_error << ", rebuilds "
       << w.statistics().neighbour_rebuilds << " in " << w.steps() << " steps");
  REQUIRE(first_overlap > 1);
  CHECK(first_force == first_overlap);
  CHECK(steps_touching > 5);
  CHECK(worst_force_error < 1e-9);
  CHECK(w.statistics().neighbour_rebuilds > w.steps() / 2);
  // Nothing passed through: off the wall the grain bounced back at its speed; on the grain,
  // the two exchanged their velocities (equal masses, elastic).
  const auto vx = w.particles().get<field::VX>();
  const auto mover = static_cast<std::size_t>(w.index_of_tag(0));
  if (against_wall) {
    CHECK_THAT(vx[mover], WithinRel(-v, 1e-3));
  } else {
    CHECK_THAT(vx[mover], WithinAbs(0.0, 1e-3 * v));
    CHECK_THAT(vx[1 - mover], WithinRel(v, 1e-3));
  }
}

TEST_CASE("A grain crossing twenty skins a step through a field of grains misses no contact",
          "[engine][stability][extreme]") {
  // A 12 x 12 field of resting grains (r 0.4..0.5 mm, 1.6 mm apart) and a projectile
  // (r = 0.3 mm) fired at 3 m/s at a shallow angle through it, the skin a twentieth of its
  // travel per step; particles are reordered at every rebuild. Frictionless and undamped:
  // at every step every touching pair (brute force) must be listed, and a grain feels a
  // force exactly when it touches another.
  auto w = make_world<FrictionlessModel>(rubbery(), 0.0, 0.0);
  add_random_packing(w, 12, 12, 0.4e-3, 0.5e-3, 0.0, 0.0, 23, 1.6e-3);
  const double v = 3.0;
  w.add_particle(999, -1.2e-3, 0.5e-3, 0.3e-3, 0, v * std::cos(0.3), v * std::sin(0.3));
  w.set_time_step(0.1 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  const double travel = v * w.time_step();
  w.set_skin(travel / 20.0);
  w.set_reorder_every(1);
  w.initialise();
  std::size_t missed = 0, wrong_force = 0, contacts = 0, duplicated = 0;
  std::set<int> hit;
  for (int s = 0; s < 3000; ++s) {
    w.step();
    const auto listed = listed_tag_pairs(w);
    const auto required = brute_tag_pairs(w, 0.0);
    missed += missing_pairs(listed, required).size();
    duplicated += has_duplicates(listed);
    contacts += required.size();
    std::vector<char> touching(w.size(), 0);
    for (const auto& pr : required) {
      touching[static_cast<std::size_t>(pr.first)] = touching[static_cast<std::size_t>(pr.second)] = 1;
      hit.insert(pr.first);
      hit.insert(pr.second);
    }
    const auto fx = w.particles().get<field::FX>();
    const auto fy = w.particles().get<field::FY>();
    for (std::int32_t t = 0; t < static_cast<std::int32_t>(w.size()); ++t) {
      const auto k = static_cast<std::size_t>(w.index_of_tag(t));
      wrong_force += (fx[k] != 0.0 || fy[k] != 0.0) != (touching[static_cast<std::size_t>(t)] != 0);
    }
  }
  INFO("dt " << w.time_step() << " s, travel per step " << travel / w.skin() << " skins; touching pair-steps "
             << contacts << ", grains ever touched " << hit.size() << ", rebuilds " << w.statistics().neighbour_rebuilds
             << ", reorders " << w.statistics().reorders);
  CHECK(missed == 0);
  CHECK(duplicated == 0);
  CHECK(wrong_force == 0);
  CHECK(hit.size() > 5);  // the projectile hit several grains (and they hit others)
  CHECK(w.statistics().reorders > 100);
  CHECK_NOTHROW(w.check_health(0.2));
}

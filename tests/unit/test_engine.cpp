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
      if (std::hypot(x[a] - x[b], y[a] - y[b]) < r[a] + r[b]) required.insert({std::min(tag[a], tag[b]), std::max(tag[a], tag[b])});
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
    const auto a = static_cast<std::size_t>(often.index_of_tag(tag)), b = static_cast<std::size_t>(never.index_of_tag(tag));
    worst = std::max(worst, std::abs(often.particles().get<field::X>()[a] - never.particles().get<field::X>()[b]));
    worst = std::max(worst, std::abs(often.particles().get<field::Rotation>()[a] - never.particles().get<field::Rotation>()[b]) * 0.5e-3);
  }
  INFO("largest difference in position (or rotation times radius): " << worst << " m");
  CHECK(worst < 1e-12);
}

TEST_CASE("Without walls and gravity, linear and angular momentum are conserved", "[engine][conservation]") {
  auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.5, 0.5);
  add_random_packing(w, 12, 12, 0.4995e-3, 0.5e-3, 0.2, 200.0, 11, 0.9995e-3);
  w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
  auto momentum = [&] {
    const auto& s = w.particles();
    std::array<double, 3> p{0.0, 0.0, 0.0};
    for (std::size_t k = 0; k < w.size(); ++k) {
      const double m = 1.0 / s.get<field::InvMass>()[k];
      const double vx = s.get<field::VX>()[k], vy = s.get<field::VY>()[k];
      p[0] += m * vx;
      p[1] += m * vy;
      p[2] += m * (s.get<field::X>()[k] * vy - s.get<field::Y>()[k] * vx) + s.get<field::Omega>()[k] / s.get<field::InvInertia>()[k];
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
  w.add_wall(Wall::polyline("box", {-0.6e-3, side, side, -0.6e-3, -0.6e-3}, {-0.6e-3, -0.6e-3, side, side, -0.6e-3}, 0));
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

TEST_CASE("The SIMD contact kernel equals the scalar kernel to 1e-13 relative", "[kernels][simd]") {
  auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.7, 0.7);
  add_random_packing(w, 40, 25, 0.4e-3, 0.525e-3, 0.1, 100.0, 3, 0.945e-3);
  w.initialise();
  const auto& nl = w.neighbours();
  const std::size_t m = nl.size();
  std::vector<double> ta(m, 1e-9), tb(m, 1e-9), ra(m, 1e-12), rb(m, 1e-12);
  std::vector<double> out_a(4 * m), out_b(4 * m);
  PairKernelPairs pa{nl.i(), nl.j(), ta.data(), ra.data()}, pb{nl.i(), nl.j(), tb.data(), rb.data()};
  PairKernelOutput oa{out_a.data(), out_a.data() + m, out_a.data() + 2 * m, out_a.data() + 3 * m};
  PairKernelOutput ob{out_b.data(), out_b.data() + m, out_b.data() + 2 * m, out_b.data() + 3 * m};
  compute_pair_forces(w.model(), w.pair_table(), w.kernel_particles(), pa, oa, 0, m, 1e-8);
  compute_pair_forces_scalar(w.model(), w.pair_table(), w.kernel_particles(), pb, ob, 0, m, 1e-8);
  double worst = 0.0, scale = 0.0;
  int touching = 0;
  for (std::size_t k = 0; k < 4 * m; ++k) {
    worst = std::max(worst, std::abs(out_a[k] - out_b[k]));
    scale = std::max(scale, std::abs(out_b[k]));
    touching += k < m && out_b[k] != 0.0;
  }
  for (std::size_t k = 0; k < m; ++k) worst = std::max(worst, std::abs(ta[k] - tb[k]) + std::abs(ra[k] - rb[k]));
  REQUIRE(touching > 100);
  CHECK(worst <= 1e-13 * scale);
}

TEST_CASE("One and two threads give bit-identical trajectories", "[engine][omp]") {
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    auto w = make_world<FullModel>(quartz(), 0.5, 0.2, 0.5, 0.5);
    // Above parallel_threshold particles and pairs, so that both threads really work.
    add_random_packing(w, 70, 60, 0.4995e-3, 0.5e-3, 0.05, 20.0, 9, 0.9995e-3);
    REQUIRE(w.size() >= parallel_threshold);
    w.add_wall(Wall::polyline("floor", {-0.01, 0.08}, {-0.6e-3, -0.6e-3}, 0, 0.01, 0.0));
    w.set_gravity(0.0, -9.81);
    w.set_reorder_every(1);
    w.set_time_step(0.2 * w.mode_steps_at_force(w.estimated_working_force()).critical());
    w.run(1000);
    REQUIRE(w.neighbours().size() >= parallel_threshold);
    std::vector<double> state;
    for (std::int32_t tag = 0; tag < static_cast<std::int32_t>(w.size()); ++tag) {
      const auto k = static_cast<std::size_t>(w.index_of_tag(tag));
      state.push_back(w.particles().get<field::X>()[k]);
      state.push_back(w.particles().get<field::VY>()[k]);
      state.push_back(w.particles().get<field::Rotation>()[k]);
    }
    return state;
  };
  const int saved = omp_get_max_threads();
  const auto one = run(1);
  const auto two = run(2);
  omp_set_num_threads(saved);
  CHECK(one == two);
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
    w.add_wall(Wall::polyline("floor", {-1e-3, 2e-3, 4e-3, 6e-3, 8e-3, 11e-3}, {-1e-3, -0.5e-3, -1e-3, -0.5e-3, -1e-3, -1e-3}, 0));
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

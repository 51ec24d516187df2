// The interface shear box (core/scene/interface_shear.hpp): its walls and dead zones, the
// packing it places, its preparation and servo, and a smooth surface against a rough one.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <numbers>

#include <interphase/core/scene/interface_shear.hpp>

#include "closeness.hpp"

using namespace interphase;
using namespace interphase::scene;
using namespace interphase::testing;

TEST_CASE("The interface shear box has its rough section between frictionless dead zones", "[scene]") {
  InterfaceShearSpec s;
  s.length = 0.032;
  s.height = 0.010;
  s.dead_zone = 0.006;
  const InterfaceShearTest<FullModel> test(s);
  const auto& walls = test.world().walls();
  REQUIRE(walls.size() == 4);
  const Wall& lower = walls[0];
  const auto [first, last] = test.rough_segments();
  for (std::size_t j = 0; j < lower.segments(); ++j) {
    const bool rough = j >= first && j < last;
    CHECK(lower.segment_material[j] ==
          (rough ? InterfaceShearTest<FullModel>::rough : InterfaceShearTest<FullModel>::dead));
    if (rough) CHECK(lower.x[j] >= s.dead_zone - 1e-12);
    if (rough) CHECK(lower.x[j + 1] <= s.length - s.dead_zone + 1e-12);
  }
  // The boundary extends past the box far enough to close it after the whole shear displacement.
  CHECK(lower.x.back() >= s.length + s.shear_displacement);
  CHECK(test.world().pair_table()(0, InterfaceShearTest<FullModel>::dead).sliding == 0.0);
  // Enough grains to fill the box at the porosity preparation reaches (expected_porosity, just
  // above the paper's 0.12), placed without overlap.
  const auto& p = test.world().particles();
  const auto x = p.get<field::X>(), y = p.get<field::Y>(), r = p.get<field::Radius>();
  double solid = 0.0;
  for (const double v : r) solid += std::numbers::pi * v * v / (s.initial_radius_fraction * s.initial_radius_fraction);
  double below = 0.0;
  const Profile& prof = test.surface();
  for (std::size_t k = 1; k < prof.size(); ++k)
    below += 0.5 * (prof.y[k] + prof.y[k - 1]) * (prof.x[k] - prof.x[k - 1]);
  CHECK_THAT(1.0 - solid / (s.length * s.height - below),
             within_abs(std::max(s.target_porosity, s.expected_porosity), 0.01));
  for (std::size_t a = 0; a < test.world().size(); ++a)
    for (std::size_t b = a + 1; b < test.world().size(); ++b)
      REQUIRE(std::hypot(x[a] - x[b], y[a] - y[b]) >= r[a] + r[b]);
  CHECK_THAT(test.surface_roughness().rn, within_rel(1.0, 1e-9));  // R_t = D50, S_w = 2 D50
}

TEST_CASE("After preparation the servo holds the normal stress within 2 %", "[scene][slow]") {
  InterfaceShearSpec s;
  s.length = 0.016;
  s.height = 0.008;
  s.dead_zone = 0.003;
  InterfaceShearTest<FullModel> test(s);
  test.prepare([](const char*, double) {});
  const PreparationReport& p = test.preparation();
  INFO("porosity " << p.porosity << ", radius fraction " << p.radius_fraction << ", unbalanced force ratio "
                   << p.unbalanced_force_ratio << ", steps " << p.expansion_steps << " + " << p.consolidation_steps);
  CHECK_THAT(p.normal_stress, within_rel(s.normal_stress, 0.02));
  CHECK(p.converged);
  CHECK(p.radius_fraction == 1.0);  // the grains reach their requested sizes
  CHECK(p.porosity < 0.25);
  // Held, not only reached: the stress stays within 2 % over the next 20 000 steps.
  test.shear([&](const ShearState& st) { CHECK_THAT(st.normal_stress, within_rel(s.normal_stress, 0.02)); },
             [](double) {}, [&] { return test.shear_displacement() > 2.0e-5; });
}

TEST_CASE("The servo's time constant is the default step's, whatever the time step, and a fork keeps it", "[scene]") {
  InterfaceShearSpec s;
  s.length = 0.016;
  s.height = 0.008;
  s.dead_zone = 0.003;
  s.max_preparation_steps = 300;  // tau is planned before the first step
  InterfaceShearTest<FullModel> coarse(s);
  coarse.prepare([](const char*, double) {});
  s.safety = 0.1;
  InterfaceShearTest<FullModel> fine(s);
  fine.prepare([](const char*, double) {});
  CHECK(coarse.servo_time_constant() == coarse.world().time_step());  // at the default safety, the step itself
  CHECK(fine.servo_time_constant() == coarse.servo_time_constant());
  CHECK_THAT(fine.world().time_step(), within_rel(0.25 * coarse.world().time_step(), 1e-12));
  // A fork of the coarse run at safety 0.1: a quarter of its step, the same servo.
  InterfaceShearTest<FullModel> fork(s);
  fork.restore_state(coarse.save_state());
  fork.change_accuracy(InterfaceShearSpec::default_safety);
  CHECK(fork.world().time_step() == coarse.world().time_step() * (0.1 / 0.4));
  CHECK(fork.servo_time_constant() == coarse.servo_time_constant());
}

TEST_CASE("Preparation reports every step it took, its expansion stages cut short by the wall stress", "[scene]") {
  InterfaceShearSpec s;
  s.length = 0.016;
  s.height = 0.008;
  s.dead_zone = 0.003;
  // Stage 1 ends at the first of its checks (every 100 steps) at which the grains press on the
  // walls at all, stage 2 at its first check (every 2000) with the grains short of full size,
  // the consolidation at the budget.
  s.jamming_stress_fraction = 1e-9;
  s.expansion_stress_factor = 1e-9;
  s.max_preparation_steps = 6000;
  InterfaceShearTest<FullModel> test(s);
  test.prepare([](const char*, double) {});
  const PreparationReport& p = test.preparation();
  INFO("steps " << p.expansion_steps << " + " << p.consolidation_steps << ", radius fraction " << p.radius_fraction);
  CHECK(p.radius_fraction < 1.0);
  CHECK(p.expansion_steps % 2000 == 1);  // stage 2 stopped after its step of index 2000 k
  CHECK(p.expansion_steps + p.consolidation_steps == test.world().steps());
  CHECK(p.expansion_steps + p.consolidation_steps == s.max_preparation_steps);
}

TEST_CASE("A smooth surface mobilises a clearly lower peak stress ratio than a rough one", "[scene][slow]") {
  // R_t/D50 = 0.1 against Simulation A's R_t/D50 = 1 (S_w/D50 = 2), in a small box sheared
  // 0.4 mm: the rough surface interlocks with the grains, the smooth one lets them slide and
  // roll. Measured with the paper's unit-thickness disks: 0.59 against 0.80.
  auto peak_ratio = [](double rt_d50) {
    InterfaceShearSpec s;
    s.length = 0.024;
    s.height = 0.008;
    s.dead_zone = 0.003;
    s.surface.rt_d50 = rt_d50;
    s.shear_displacement = 0.4e-3;
    s.snapshot_displacements.clear();
    InterfaceShearTest<FullModel> test(s);
    test.prepare([](const char*, double) {});
    double peak = 0.0;
    test.shear([&](const ShearState& st) { peak = std::max(peak, st.stress_ratio); }, [](double) {});
    return peak;
  };
  const double smooth = peak_ratio(0.1), rough = peak_ratio(1.0);
  INFO("peak stress ratio: smooth " << smooth << ", rough " << rough);
  CHECK(smooth < 0.8 * rough);
  CHECK(smooth > 0.0);
}

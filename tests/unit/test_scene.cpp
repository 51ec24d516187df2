// Scene builders: rough surfaces and their roughness numbers, and the interface shear box.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include <interphase/core/scene/interface_shear.hpp>
#include <interphase/core/scene/surface.hpp>

using namespace interphase;
using namespace interphase::scene;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

TEST_CASE("A regular saw-tooth has exactly the asked height, width and spacing", "[scene][surface]") {
  const double d50 = 0.7e-3;
  const double rt = GENERATE(0.1, 1.0, 5.0), sw = GENERATE(0.5, 2.0, 10.0), sr = GENERATE(0.0, 1.0, 8.0);
  const double x0 = 0.02, length = 0.088;
  const Profile p = regular_saw_tooth({rt * d50, sw * d50, sr * d50, 0.5}, x0, length);
  INFO("R_t/D50 = " << rt << ", S_w/D50 = " << sw << ", S_r/D50 = " << sr);
  REQUIRE(p.x.front() == x0);
  REQUIRE_THAT(p.x.back(), WithinRel(x0 + length, 1e-12));
  // Walk the profile: each peak at height R_t, S_w/2 from the valleys beside it, S_r between teeth.
  std::size_t peaks = 0;
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    if (p.y[k] == 0.0) continue;
    ++peaks;
    CHECK_THAT(p.y[k], WithinRel(rt * d50, 1e-12));
    CHECK_THAT(p.x[k] - p.x[k - 1], WithinRel(0.5 * sw * d50, 1e-9));
    CHECK_THAT(p.x[k + 1] - p.x[k], WithinRel(0.5 * sw * d50, 1e-9));
    if (k + 2 < p.size() && sr > 0.0 && p.y[k + 2] == 0.0 && k + 3 < p.size() && p.y[k + 3] != 0.0)
      CHECK_THAT(p.x[k + 2] - p.x[k + 1], WithinRel(sr * d50, 1e-9));
  }
  const auto whole = static_cast<std::size_t>(std::floor((length + sr * d50) / ((sw + sr) * d50) + 1e-9));
  CHECK(peaks == whole);
  for (std::size_t k = 1; k < p.size(); ++k) CHECK(p.x[k] > p.x[k - 1]);
}

TEST_CASE("Roughness numbers match hand computations", "[scene][surface][roughness]") {
  const double d50 = 0.7e-3;
  struct Case {
    double rt, sw, sr, rn;
  };
  // Symmetric teeth of slope s = 2 R_t / S_w: a window of one D50 on a flank rises s D50 (if the
  // flank is at least that long), so R_n = min(s, R_t / D50); R_t is the tooth height.
  const auto c = GENERATE(Case{1.0, 2.0, 0.0, 1.0}, Case{1.0, 4.0, 0.0, 0.5}, Case{0.1, 2.0, 0.0, 0.1},
                          Case{5.0, 2.0, 0.0, 5.0}, Case{1.0, 2.0, 3.0, 1.0}, Case{1.0, 0.5, 1.0, 1.0});
  const Profile p = regular_saw_tooth({c.rt * d50, c.sw * d50, c.sr * d50, 0.5}, 0.0, 0.05);
  const Roughness r = roughness(p, d50);
  INFO("R_t/D50 = " << c.rt << ", S_w/D50 = " << c.sw << ", S_r/D50 = " << c.sr);
  CHECK_THAT(r.rt, WithinRel(c.rt * d50, 1e-12));
  CHECK_THAT(r.rn, WithinRel(c.rn, 1e-9));
  CHECK_THAT(r.r_max_l, WithinRel(c.rn * d50, 1e-9));
}

TEST_CASE("An irregular saw-tooth is reproducible from its seed and stays within its spreads", "[scene][surface]") {
  IrregularSawTooth s;
  s.mean = {0.7e-3, 1.4e-3, 0.7e-3, 0.5};
  s.seed = 42;
  const Profile a = irregular_saw_tooth(s, 0.0, 0.05), b = irregular_saw_tooth(s, 0.0, 0.05);
  CHECK(a.x == b.x);
  CHECK(a.y == b.y);
  s.seed = 43;
  CHECK(irregular_saw_tooth(s, 0.0, 0.05).y != a.y);
  for (const double y : a.y) CHECK(y <= 0.7e-3 * 1.5 + 1e-15);
  for (std::size_t k = 1; k < a.size(); ++k) CHECK(a.x[k] > a.x[k - 1]);
}

TEST_CASE("A measured profile is shifted onto the section, repeated and cut at its end", "[scene][surface]") {
  Profile m;
  m.x = {1.0, 1.001, 1.003};
  m.y = {0.5, 0.5004, 0.5001};
  const Profile p = place_measured_profile(m, 0.02, 0.0071);
  CHECK(p.x.front() == 0.02);
  CHECK_THAT(p.x.back(), WithinRel(0.0271, 1e-12));
  CHECK_THAT(*std::min_element(p.y.begin(), p.y.end()), WithinAbs(0.0, 1e-15));
  CHECK_THAT(*std::max_element(p.y.begin(), p.y.end()), WithinRel(0.0004, 1e-9));
  for (std::size_t k = 1; k < p.size(); ++k) CHECK(p.x[k] > p.x[k - 1]);
}

TEST_CASE("The interface shear box has its rough section between frictionless dead zones", "[scene][interface]") {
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
             WithinAbs(std::max(s.target_porosity, s.expected_porosity), 0.01));
  for (std::size_t a = 0; a < test.world().size(); ++a)
    for (std::size_t b = a + 1; b < test.world().size(); ++b)
      REQUIRE(std::hypot(x[a] - x[b], y[a] - y[b]) >= r[a] + r[b]);
  CHECK_THAT(test.surface_roughness().rn, WithinRel(1.0, 1e-9));  // R_t = D50, S_w = 2 D50
}

TEST_CASE("After preparation the servo holds the normal stress within 2 %", "[scene][interface][slow]") {
  InterfaceShearSpec s;
  s.length = 0.016;
  s.height = 0.008;
  s.dead_zone = 0.003;
  InterfaceShearTest<FullModel> test(s);
  test.prepare([](const char*, double) {});
  const PreparationReport& p = test.preparation();
  INFO("porosity " << p.porosity << ", radius fraction " << p.radius_fraction << ", unbalanced force ratio "
                   << p.unbalanced_force_ratio << ", steps " << p.expansion_steps << " + " << p.consolidation_steps);
  CHECK_THAT(p.normal_stress, WithinRel(s.normal_stress, 0.02));
  CHECK(p.converged);
  CHECK(p.radius_fraction == 1.0);  // the grains reach their requested sizes
  CHECK(p.porosity < 0.25);
  // Held, not only reached: the stress stays within 2 % over the next 20 000 steps.
  test.shear([&](const ShearState& st) { CHECK_THAT(st.normal_stress, WithinRel(s.normal_stress, 0.02)); },
             [](double) {}, [&] { return test.shear_displacement() > 2.0e-5; });
}

TEST_CASE("Preparation reports every step it took, its expansion stages cut short by the wall stress",
          "[scene][interface]") {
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

TEST_CASE("A smooth surface mobilises a clearly lower peak stress ratio than a rough one", "[scene][interface][slow]") {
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

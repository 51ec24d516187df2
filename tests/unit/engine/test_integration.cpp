// The integration (core/engine/world/integration.hpp) in every instruction set World dispatches
// to: the same trajectory with one material or two.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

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

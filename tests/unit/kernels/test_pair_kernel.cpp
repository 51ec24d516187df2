// The pair kernel (kernels/pair_kernel.hpp) in every instruction set it dispatches to, against
// the scalar loop; the constants of one material broadcast against those gathered per pair.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <vector>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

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

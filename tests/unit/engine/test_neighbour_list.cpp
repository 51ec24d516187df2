// The neighbour list (core/engine/neighbour_list.hpp) against brute force: every touching pair,
// once, through rebuilds and reorderings.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <set>
#include <utility>

#include "worlds.hpp"

using namespace interphase;
using namespace interphase::testing;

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

TEST_CASE("The neighbour list holds every touching pair that brute force finds, once", "[engine]") {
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

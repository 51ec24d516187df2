// Owners (core/strain/owner.hpp, Eq. 3-3): the fast search against brute force on random,
// tied and far-away points, and the smaller id on a tie.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstddef>
#include <random>
#include <vector>

#include <interphase/core/strain/strain.hpp>

#include "assemblies.hpp"
#include "closeness.hpp"

using namespace interphase;
using namespace interphase::strain;
using namespace interphase::testing;

TEST_CASE("Every grid point's owner equals the brute-force argmin of d/r on random polydisperse packings", "[strain]") {
  const unsigned seed = GENERATE(1u, 2u, 3u);
  const bool lattice = GENERATE(true, false);
  const Assembly a = lattice ? lattice_packing(40, 25, seed) : scattered_packing(800, seed);
  const Particles p = a.view();
  const Spacing spacing = GENERATE(Spacing{RelativeSpacing{}}, Spacing{RelativeSpacing{0.25, 0.25}},
                                   Spacing{RelativeSpacing{0.37, 0.61}}, Spacing{AbsoluteSpacing{0.64 * mm, 0.7 * mm}});
  const Grid g = grid_over(p, spacing);
  INFO("seed " << seed << (lattice ? " lattice" : " scattered") << ", grid " << g.nx << " x " << g.ny);
  const std::vector<Owner> fast = assign_owners(g, p), slow = assign_owners_brute_force(g, p);
  std::size_t differ = 0;
  for (std::size_t k = 0; k < g.size(); ++k) differ += !(fast[k] == slow[k]);
  CHECK(differ == 0);
}

TEST_CASE("Any point, even far outside the packing, gets the brute-force owner", "[strain]") {
  const Assembly a = scattered_packing(300, 8);
  const Particles p = a.view();
  const OwnerLocator locate(p);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int t = 0; t < 2000; ++t) {
    const double scale = t < 1000 ? 15 * mm : 1.0;
    const double x = 10 * mm + scale * u(rng), y = 5 * mm + scale * u(rng);
    REQUIRE(locate.owner_of(x, y) == owner_brute_force(p, x, y));
  }
}

TEST_CASE("A tie in d/r goes to the particle with the smaller id, whatever the input order", "[strain]") {
  Assembly a;
  a.add(7, -1 * mm, 0.0, 0.5 * mm);
  a.add(3, 1 * mm, 0.0, 0.5 * mm);
  a.add(5, 0.0, 2 * mm, 1.0 * mm);  // d/r = 2 at the origin, the same as the others
  const Particles p = a.view();
  const Owner o = OwnerLocator(p).owner_of(0.0, 0.0);
  CHECK(p.id[static_cast<std::size_t>(o.index)] == 3);
  CHECK(o.ratio == 2.0);
  CHECK(owner_brute_force(p, 0.0, 0.0) == o);
}

TEST_CASE(
    "On a regular lattice, where grid points tie exactly between two or four particles, the search agrees with "
    "brute force and ties go to the smallest id",
    "[strain]") {
  Assembly a;  // unit spacing, radius 1/2, dyadic coordinates: the ties are exact in floating point
  for (int j = 0; j < 12; ++j)
    for (int i = 0; i < 20; ++i) a.add(1000 - (j * 20 + i), i, j, 0.5);
  const Particles p = a.view();
  const Grid g = grid_over(p, AbsoluteSpacing{0.25, 0.25});
  REQUIRE(g.x0 == -0.5);
  const std::vector<Owner> fast = assign_owners(g, p), slow = assign_owners_brute_force(g, p);
  CHECK(fast == slow);
  const Owner centre = fast[g.index(8, 8)];  // (1.5, 1.5): four particles at d/r = sqrt(2)
  CHECK(centre.ratio == std::sqrt(2.0));
  CHECK(p.id[static_cast<std::size_t>(centre.index)] == 1000 - (2 * 20 + 2));  // the smallest of the four ids
}

TEST_CASE("A point inside a particle belongs to it (d/r < 1) unless a smaller ratio claims it", "[strain]") {
  Assembly a;
  a.add(1, 0.0, 0.0, 1.0 * mm);
  a.add(2, 1.2 * mm, 0.0, 0.3 * mm);
  const OwnerLocator locate(a.view());
  CHECK(locate.owner_of(-0.5 * mm, 0.0).index == 0);
  CHECK(locate.owner_of(1.1 * mm, 0.0).index == 1);                            // d/r = 1/3 against 1.1
  CHECK_THAT(locate.owner_of(0.75 * mm, 0.0).ratio, within_rel(0.75, 1e-12));  // 0.75 against 1.5
}

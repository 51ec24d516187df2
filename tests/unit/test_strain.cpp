// The strain module: the paper's nearest-d/r method (Eqs. 3-1 to 3-4) and O'Sullivan 2003 on
// rigid and affine motions, owners against brute force, masks, the dilation angle, and the
// snapshot readers (CSV and LAMMPS dump) with their error messages.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <numeric>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <interphase/core/io/grid_writer.hpp>
#include <interphase/core/io/snapshot_reader.hpp>
#include <interphase/core/strain/strain.hpp>

using namespace interphase;
using namespace interphase::strain;
using Catch::Matchers::Contains;
using Catch::Matchers::WithinAbs;
using Catch::Matchers::WithinRel;

namespace {

constexpr double mm = 1e-3;

/// Particles owned by the test, viewed as strain::Particles.
struct Assembly {
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius, rotation;
  [[nodiscard]] Particles view() const { return particles_of(*this); }
  [[nodiscard]] std::size_t size() const { return id.size(); }
  void add(std::int64_t i, double px, double py, double r, double rot = 0.0) {
    id.push_back(i), x.push_back(px), y.push_back(py), radius.push_back(r), rotation.push_back(rot);
  }
};

/// A jittered hexagonal lattice (spacing 0.7 mm) of disks with diameters uniform in
/// 0.35-1.05 mm, ids shuffled; `nx` x `ny` sites.
Assembly lattice_packing(int nx, int ny, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double s = 0.7 * mm;
  std::vector<std::int64_t> ids(static_cast<std::size_t>(nx * ny));
  std::iota(ids.begin(), ids.end(), 100);
  std::shuffle(ids.begin(), ids.end(), rng);
  Assembly a;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i)
      a.add(ids[a.size()], (i + 0.5 * (j % 2) + 0.3 * (u(rng) - 0.5)) * s,
            (j * std::sqrt(3.0) / 2.0 + 0.3 * (u(rng) - 0.5)) * s, (0.175 + 0.35 * u(rng)) * mm);
  return a;
}

/// Uniformly random centres (overlaps allowed) with radii spread over a factor of ten.
Assembly scattered_packing(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Assembly a;
  for (int k = 0; k < n; ++k) a.add(n - k, 20 * mm * u(rng), 10 * mm * u(rng), (0.05 + 0.475 * u(rng)) * mm);
  return a;
}

/// `a` with each centroid mapped by `f` and each rotation increased by `spin`.
Assembly moved(const Assembly& a, const std::function<std::array<double, 2>(double, double)>& f, double spin = 0.0) {
  Assembly b = a;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto p = f(a.x[k], a.y[k]);
    b.x[k] = p[0], b.y[k] = p[1], b.rotation[k] += spin;
  }
  return b;
}

/// The affine motion X -> X + H X (H a displacement gradient), each particle spun with the
/// continuum's rotation (H_yx - H_xy) / 2.
Assembly affinely(const Assembly& a, const Gradient& h) {
  return moved(
      a,
      [&](double x, double y) {
        return std::array{x + h.xx * x + h.xy * y, y + h.yx * x + h.yy * y};
      },
      0.5 * (h.yx - h.xy));
}

/// Mean of the strain over inside points at least `margin` from the grid's edges.
SymmetricStrain interior_mean(const StrainField& f, double margin) {
  const Grid& g = f.grid;
  const Bounds interior{g.x0 + margin, g.y0 + margin, g.x(g.nx - 1) - margin, g.y(g.ny - 1) - margin};
  SymmetricStrain sum;
  int n = 0;
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!f.inside[k] || !interior.contains(g.x_of(k), g.y_of(k))) continue;
    sum.xx += f.strain[k].xx, sum.yy += f.strain[k].yy, sum.xy += f.strain[k].xy;
    ++n;
  }
  REQUIRE(n > 100);
  return {sum.xx / n, sum.yy / n, sum.xy / n};
}

/// The largest |component| of a strain over the inside points.
double max_abs_strain(const StrainField& f) {
  double m = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f.inside[k]) m = std::max({m, std::abs(f.strain[k].xx), std::abs(f.strain[k].yy), std::abs(f.strain[k].xy)});
  return m;
}

template <class Measure, class Method = NearestRatio>
StrainField strain_of(const Assembly& ref, const Assembly& cur, double spacing_d50 = 0.5, const Method& method = {}) {
  const Particles r = ref.view();
  return compute_strain<Measure>(r, cur.view(), grid_over(r, RelativeSpacing{spacing_d50, spacing_d50}), method);
}

}  // namespace

// ---- rigid and affine motions ------------------------------------------------------------------

TEST_CASE(
    "A rigid translation and rotation of the assembly, particles turning with it, gives zero Green strain "
    "everywhere and exactly cos(theta) - 1 small strain",
    "[strain][nearest][rigid]") {
  const double theta = GENERATE(0.05, -0.7, 2.5);
  const Assembly ref = lattice_packing(30, 20, 7);
  const double c = std::cos(theta), s = std::sin(theta), cx = 8 * mm, cy = 5 * mm;
  const Assembly cur = moved(
      ref,
      [&](double x, double y) {
        return std::array{cx + c * (x - cx) - s * (y - cy) + 3 * mm, cy + s * (x - cx) + c * (y - cy) - 1 * mm};
      },
      theta);
  INFO("theta = " << theta);

  const StrainField green = strain_of<GreenStrain>(ref, cur);
  CHECK(green.count_inside() > 0.9 * static_cast<double>(green.size()));
  CHECK(max_abs_strain(green) < 1e-12);

  const StrainField small = strain_of<SmallStrain>(ref, cur);
  for (std::size_t k = 0; k < small.size(); ++k) {
    if (!small.inside[k]) continue;
    REQUIRE_THAT(small.strain[k].xx, WithinAbs(c - 1.0, 1e-12));
    REQUIRE_THAT(small.strain[k].yy, WithinAbs(c - 1.0, 1e-12));
    REQUIRE_THAT(small.strain[k].xy, WithinAbs(0.0, 1e-12));
  }
}

TEST_CASE("An affinely deformed packing gives the applied strain on average over the interior",
          "[strain][nearest][affine]") {
  const Gradient h{1.0e-3, 2.0e-3, 0.5e-3, -1.5e-3};
  const Assembly ref = lattice_packing(40, 30, 3);
  const Assembly cur = affinely(ref, h);
  const double spacing = GENERATE(1.0, 0.25);
  INFO("spacing " << spacing << " D50");

  const SymmetricStrain small = interior_mean(strain_of<SmallStrain>(ref, cur, spacing), 2 * mm);
  const SymmetricStrain exact = SmallStrain::of(h);
  CHECK_THAT(small.xx, WithinAbs(exact.xx, 0.03 * 1e-3));
  CHECK_THAT(small.yy, WithinAbs(exact.yy, 0.03 * 1e-3));
  CHECK_THAT(small.xy, WithinAbs(exact.xy, 0.03 * 1e-3));

  const SymmetricStrain green = interior_mean(strain_of<GreenStrain>(ref, cur, spacing), 2 * mm);
  const SymmetricStrain exact_green = GreenStrain::of(h);
  CHECK_THAT(green.xx, WithinAbs(exact_green.xx, 0.03 * 1e-3));
  CHECK_THAT(green.yy, WithinAbs(exact_green.yy, 0.03 * 1e-3));
  CHECK_THAT(green.xy, WithinAbs(exact_green.xy, 0.03 * 1e-3));
}

TEST_CASE("Small and Green strains agree to first order: their difference shrinks with the square of the deformation",
          "[strain][measure]") {
  const Assembly ref = lattice_packing(30, 20, 11);
  const auto wavy = [&](double amplitude) {
    return moved(ref, [&](double x, double y) {
      return std::array{x + amplitude * (3 * mm * std::sin(x / (4 * mm)) + y),
                        y + amplitude * 2 * mm * std::cos(y / (3 * mm))};
    });
  };
  const auto difference = [&](double amplitude) {
    const Assembly cur = wavy(amplitude);
    const StrainField e = strain_of<SmallStrain>(ref, cur), g = strain_of<GreenStrain>(ref, cur);
    double d = 0.0, size = 0.0;
    for (std::size_t k = 0; k < e.size(); ++k) {
      if (!e.inside[k]) continue;
      const SymmetricStrain diff = g.strain[k] - e.strain[k];
      d = std::max({d, std::abs(diff.xx), std::abs(diff.yy), std::abs(diff.xy)});
      size = std::max({size, std::abs(e.strain[k].xx), std::abs(e.strain[k].yy), std::abs(e.strain[k].xy)});
    }
    return std::pair{d, size};
  };
  const auto [d1, e1] = difference(1e-4);
  const auto [d2, e2] = difference(1e-3);
  CHECK(d1 < 1e-3 * e1);                       // second order: relative difference of the order of the strain
  CHECK_THAT(d2 / d1, WithinRel(100.0, 0.1));  // ten times the deformation, a hundred times the difference
  CHECK_THAT(e2 / e1, WithinRel(10.0, 0.01));
}

TEST_CASE("The O'Sullivan method returns the affine strain at every interior point and zero for a rigid motion",
          "[strain][osullivan]") {
  const Assembly ref = lattice_packing(40, 30, 5);
  const Gradient h{1.0e-3, 2.0e-3, 0.5e-3, -1.5e-3};
  const Assembly cur = affinely(ref, h);
  const StrainField f = strain_of<GreenStrain>(ref, cur, 0.5, OSullivan2003{});
  CHECK(f.method == "osullivan");
  CHECK(f.count_inside() > 0.9 * static_cast<double>(f.size()));
  const SymmetricStrain exact = GreenStrain::of(h);
  for (std::size_t k = 0; k < f.size(); ++k) {
    if (!f.inside[k]) continue;
    REQUIRE_THAT(f.strain[k].xx, WithinAbs(exact.xx, 1e-12));
    REQUIRE_THAT(f.strain[k].yy, WithinAbs(exact.yy, 1e-12));
    REQUIRE_THAT(f.strain[k].xy, WithinAbs(exact.xy, 1e-12));
  }

  const Assembly shifted = moved(ref, [](double x, double y) { return std::array{x + 2 * mm, y - 0.5 * mm}; });
  CHECK(max_abs_strain(strain_of<SmallStrain>(ref, shifted, 0.5, OSullivan2003{})) < 1e-12);

  const double c = std::cos(0.4), s = std::sin(0.4);
  const Assembly turned = moved(
      ref,
      [&](double x, double y) {
        return std::array{c * x - s * y, s * x + c * y};
      },
      0.4);
  CHECK(max_abs_strain(strain_of<GreenStrain>(ref, turned, 0.5, OSullivan2003{})) < 1e-11);
}

TEST_CASE("The strain between any two snapshots is the increment: reference -> B -> C", "[strain][increment]") {
  const Assembly a = lattice_packing(40, 30, 9);
  const Gradient hb{0.0, 2.0e-3, 0.0, 0.0}, hc{0.0, 5.0e-3, 0.0, 0.0};
  const Assembly b = affinely(a, hb), c = affinely(a, hc);
  // Over the reference grid: the small-strain increment is the difference of the two fields.
  const StrainField ab = strain_of<SmallStrain>(a, b), ac = strain_of<SmallStrain>(a, c);
  const StrainField bc = increment(ab, ac);
  for (std::size_t k = 0; k < bc.size(); ++k) {
    if (!bc.inside[k]) continue;
    REQUIRE_THAT(bc.strain[k].xy, WithinAbs(ac.strain[k].xy - ab.strain[k].xy, 1e-15));
    REQUIRE_THAT(bc.ux[k], WithinAbs(ac.ux[k] - ab.ux[k], 1e-15));
  }
  CHECK_THAT(interior_mean(bc, 2 * mm).xy, WithinAbs(1.5e-3, 0.05e-3));
  // Directly from B to C, over B's grid.
  CHECK_THAT(interior_mean(strain_of<SmallStrain>(b, c), 2 * mm).xy, WithinAbs(1.5e-3, 0.05e-3));
  CHECK_THROWS_AS(increment(ab, strain_of<SmallStrain>(a, c, 1.0)), std::invalid_argument);
}

TEST_CASE("One and two threads give the same field", "[strain][omp]") {
  const Assembly ref = lattice_packing(60, 40, 4);
  const Assembly cur = affinely(ref, {1e-3, 3e-3, -1e-3, 0.0});
  omp_set_num_threads(1);
  const StrainField one = strain_of<GreenStrain>(ref, cur, 0.25),
                    one_os = strain_of<GreenStrain>(ref, cur, 0.5, OSullivan2003{});
  omp_set_num_threads(2);
  const StrainField two = strain_of<GreenStrain>(ref, cur, 0.25),
                    two_os = strain_of<GreenStrain>(ref, cur, 0.5, OSullivan2003{});
  CHECK(one.owner == two.owner);
  CHECK(one.ux == two.ux);
  CHECK(io::grid_csv_text(one) == io::grid_csv_text(two));
  CHECK(io::grid_csv_text(one_os) == io::grid_csv_text(two_os));
}

// ---- owners (Eq. 3-3) ----------------------------------------------------------------------------

TEST_CASE("Every grid point's owner equals the brute-force argmin of d/r on random polydisperse packings",
          "[strain][owner]") {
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

TEST_CASE("Any point, even far outside the packing, gets the brute-force owner", "[strain][owner]") {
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

TEST_CASE("A tie in d/r goes to the particle with the smaller id, whatever the input order", "[strain][owner]") {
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
    "[strain][owner]") {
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

TEST_CASE("A point inside a particle belongs to it (d/r < 1) unless a smaller ratio claims it", "[strain][owner]") {
  Assembly a;
  a.add(1, 0.0, 0.0, 1.0 * mm);
  a.add(2, 1.2 * mm, 0.0, 0.3 * mm);
  const OwnerLocator locate(a.view());
  CHECK(locate.owner_of(-0.5 * mm, 0.0).index == 0);
  CHECK(locate.owner_of(1.1 * mm, 0.0).index == 1);                           // d/r = 1/3 against 1.1
  CHECK_THAT(locate.owner_of(0.75 * mm, 0.0).ratio, WithinRel(0.75, 1e-12));  // 0.75 against 1.5
}

// ---- grid, spacing, mask ---------------------------------------------------------------------------

TEST_CASE("The grid covers the particles' extent, centred, at the spacing its policy gives", "[strain][grid]") {
  const Assembly a = lattice_packing(20, 10, 2);
  const Particles p = a.view();
  const double d50 = median_diameter(p);
  CHECK(d50 > 0.35 * mm);
  CHECK(d50 < 1.05 * mm);
  const Grid g = grid_over(p, RelativeSpacing{});
  CHECK(g.dx == d50);
  CHECK(g.dy == d50);
  const Bounds e = extent_of(p);
  CHECK_THAT(g.x0 - e.x0, WithinAbs(e.x1 - g.x(g.nx - 1), 1e-15));  // equal margins
  CHECK(g.x0 - e.x0 < g.dx);
  CHECK(g.x0 >= e.x0);
  const Grid paper = grid_over(p, AbsoluteSpacing{});
  CHECK(paper.dx == 0.64 * mm);
  CHECK(paper.dy == 0.7 * mm);
  CHECK_THROWS_AS(grid_over(p, AbsoluteSpacing{0.0, 1.0}), InputError);
  CHECK_THROWS_WITH(grid_over(p, AbsoluteSpacing{1e-3, -1.0}), Contains("dy: must be a positive number"));
}

TEST_CASE("Points outside the sample are masked: by a polygon, and automatically far from every particle",
          "[strain][mask]") {
  const Assembly ref = lattice_packing(30, 20, 6);
  const Particles p = ref.view();
  Bounds wide = extent_of(p);
  wide.y1 += 5 * mm;  // a strip above the packing, as above a top wall
  const Grid g = grid_over(wide, 0.35 * mm, 0.35 * mm);
  const Polygon below{{{-1.0, -1.0}, {1.0, -1.0}, {1.0, 6 * mm}, {-1.0, 6 * mm}}};
  const StrainField f = compute_strain<GreenStrain>(p, p, g, NearestRatio{}, below);
  const StrainField automatic = compute_strain<GreenStrain>(p, p, g);
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (g.y_of(k) > 6 * mm) REQUIRE_FALSE(f.inside[k]);
    if (f.owner[k].ratio > default_mask_ratio) REQUIRE_FALSE(automatic.inside[k]);
    if (!f.inside[k]) REQUIRE(std::isnan(f.strain[k].xx));
  }
  CHECK(f.count_inside() < automatic.count_inside());
  CHECK(automatic.count_inside() < g.size());
  const StrainField everything =
      compute_strain<GreenStrain>(p, p, g, NearestRatio{}, Everywhere{}, std::numeric_limits<double>::infinity());
  CHECK(everything.count_inside() == g.size());
}

TEST_CASE(
    "Finite differences are central inside, one-sided at edges and beside masked points, exact for a linear field",
    "[strain][gradient]") {
  const Grid g{0.0, 0.0, 0.5, 0.25, 8, 7};
  std::vector<double> ux(g.size()), uy(g.size());
  std::vector<std::uint8_t> inside(g.size(), 1);
  for (std::size_t k = 0; k < g.size(); ++k) {
    ux[k] = 2.0 * g.x_of(k) - 3.0 * g.y_of(k) + 1.0;
    uy[k] = 0.5 * g.x_of(k) + 4.0 * g.y_of(k);
  }
  for (const std::size_t hole : {g.index(2, 2), g.index(4, 3), g.index(5, 4)}) {
    inside[hole] = 0;
    ux[hole] = uy[hole] = 1e9;  // garbage that must never be read
  }
  for (std::size_t k = 0; k < g.size(); ++k) {
    if (!inside[k]) continue;
    const auto h = grid_gradient(g, ux, uy, inside, k);
    REQUIRE(h.has_value());
    CHECK_THAT(h->xx, WithinAbs(2.0, 1e-12));
    CHECK_THAT(h->xy, WithinAbs(-3.0, 1e-12));
    CHECK_THAT(h->yx, WithinAbs(0.5, 1e-12));
    CHECK_THAT(h->yy, WithinAbs(4.0, 1e-12));
  }
  inside[g.index(1, 0)] = 0;  // the corner (0, 0) now has no neighbour along x
  CHECK_FALSE(grid_gradient(g, ux, uy, inside, g.index(0, 0)).has_value());
}

// ---- principal values, dilation ---------------------------------------------------------------------

TEST_CASE("Principal strains, maximum shear and volumetric strain of simple shear", "[strain][tensor]") {
  const SymmetricStrain e{0.0, 0.0, 0.005};  // du_x/dY = 0.01
  const Principal p = principal(e);
  CHECK_THAT(p.e1, WithinAbs(0.005, 1e-15));
  CHECK_THAT(p.e2, WithinAbs(-0.005, 1e-15));
  CHECK_THAT(p.theta1_deg, WithinAbs(45.0, 1e-12));
  CHECK_THAT(max_shear(e), WithinAbs(0.01, 1e-15));
  CHECK(volumetric(e) == 0.0);
  CHECK_THAT(principal({-1.0, 1.0, 0.0}).theta1_deg, WithinAbs(90.0, 1e-12));
}

TEST_CASE(
    "psi and beta of simple shear with dilation: psi = asin(dv / sqrt(dv^2 + g^2)), beta = 45 - psi/2 in the paper's "
    "frame",
    "[strain][dilation]") {
  const double g = 0.01, dv = 0.001;
  const double psi = std::asin(dv / std::hypot(dv, g)) * 180.0 / std::numbers::pi;
  const DilationEstimate paper = dilation_of({0.0, dv, 0.5 * g}, BetaFrom::minus_x);
  CHECK_THAT(paper.psi_deg, WithinAbs(psi, 1e-10));
  CHECK(paper.psi_deg > 0.0);  // dilation
  CHECK_THAT(paper.beta_deg, WithinAbs(45.0 - psi / 2.0, 1e-10));
  CHECK_THAT(dilation_of({0.0, dv, 0.5 * g}).beta_deg, WithinAbs(psi / 2.0 - 45.0, 1e-10));  // from +x
  CHECK(dilation_of({0.0, -dv, 0.5 * g}).psi_deg < 0.0);                                     // contraction
  CHECK(dilation_of({1e-3, 1e-3, 0.0}).psi_deg == 90.0);  // no zero-extension direction: clamped
  CHECK(std::isnan(dilation_of({}).psi_deg));

  // The same from particles: the lower boundary moved towards -x, the sample dilating,
  // between two snapshots after the start (A -> B -> C).
  const Assembly a = lattice_packing(40, 30, 12);
  const auto sheared = [&](double shear) { return affinely(a, {0.0, shear, 0.0, 0.1 * shear}); };
  const Assembly b = sheared(0.002), c = sheared(0.002 + g);
  const StrainField inc = increment(strain_of<SmallStrain>(a, b), strain_of<SmallStrain>(a, c));
  const Bounds region{4 * mm, 4 * mm, 24 * mm, 14 * mm};
  const DilationEstimate measured = mobilised_dilation(inc, region, BetaFrom::minus_x);
  CHECK(measured.points > 500);
  CHECK_THAT(measured.psi_deg, WithinAbs(psi, 0.3));
  CHECK_THAT(measured.beta_deg, WithinAbs(45.0 - psi / 2.0, 0.3));
}

// ---- readers ----------------------------------------------------------------------------------------

namespace {

/// `a` as a snapshot CSV and as a LAMMPS dump (columns in another order, extra columns, atoms
/// in reverse order).
std::string as_csv(const Assembly& a) {
  std::string t = "id,x,y,radius,rotation,material\n";
  for (std::size_t k = 0; k < a.size(); ++k) {
    io::append_number(t, a.id[k]);
    for (const double v : {a.x[k], a.y[k], a.radius[k], a.rotation[k]}) t += ',', io::append_number(t, v);
    t += ",sand\n";
  }
  return t;
}
std::string as_dump(const Assembly& a, const std::string& rotation = "c_rot") {
  std::string t = "ITEM: TIMESTEP\n1000\nITEM: NUMBER OF ATOMS\n" + std::to_string(a.size()) +
                  "\nITEM: BOX BOUNDS pp pp pp\n-1 1\n-1 1\n-0.5 0.5\nITEM: ATOMS id type radius x y z " + rotation +
                  " vx\n";
  for (std::size_t j = a.size(); j-- > 0;) {
    io::append_number(t, a.id[j]);
    t += " 1 ";
    for (const double v : {a.radius[j], a.x[j], a.y[j], 0.0, a.rotation[j], 0.0}) io::append_number(t, v), t += ' ';
    t += '\n';
  }
  return t;
}

}  // namespace

TEST_CASE("A LAMMPS dump and a snapshot CSV of the same particles give identical fields", "[strain][io]") {
  const Assembly a = lattice_packing(30, 20, 13);
  const Assembly b = moved(
      affinely(a, {2e-3, 1e-3, -3e-3, 0.5e-3}),
      [](double x, double y) {
        return std::array{x, y};
      },
      0.01);
  const io::SnapshotFile ref_csv = io::parse_snapshot_csv(as_csv(a), "a.csv"),
                         cur_csv = io::parse_snapshot_csv(as_csv(b), "b.csv");
  const io::SnapshotFile ref_lmp = io::parse_lammps_dump(as_dump(a), "a.dump", {"c_rot", {}});
  const io::SnapshotFile cur_lmp = io::parse_lammps_dump(as_dump(b), "b.dump", {"c_rot", {}});
  CHECK(ref_lmp.snapshot.step == 1000);
  CHECK(ref_lmp.format == "lammps");
  CHECK(ref_csv.format == "csv");
  const auto compute = [](const io::SnapshotFile& r, const io::SnapshotFile& c) {
    const io::Snapshot aligned = io::aligned_to(r, c);
    const Particles p = particles_of(r.snapshot);
    return io::grid_csv_text(compute_strain<GreenStrain>(p, particles_of(aligned), grid_over(p, RelativeSpacing{})));
  };
  const std::string from_csv = compute(ref_csv, cur_csv);
  CHECK(from_csv.size() > 1000);
  // Atoms listed in another order own the same points under the same ids: the files are equal.
  CHECK(compute(ref_lmp, cur_lmp) == from_csv);
  CHECK(compute(ref_csv, cur_lmp) == from_csv);
}

TEST_CASE("The grid CSV has the contract's columns and one row per point; the .vti one value per point and component",
          "[strain][io]") {
  const Assembly a = lattice_packing(12, 8, 2);
  const Particles p = a.view();
  const StrainField f =
      compute_strain<GreenStrain>(p, affinely(a, {1e-3, 0, 0, 0}).view(), grid_over(p, RelativeSpacing{}));
  REQUIRE(f.count_inside() < f.size());  // some points masked: NaN in the CSV, 0 in the .vti
  const std::string csv = io::grid_csv_text(f);
  CHECK(csv.rfind("x,y,owner,ux,uy,exx,eyy,exy,gamma_max,e_vol,", 0) == 0);
  CHECK(static_cast<std::size_t>(std::count(csv.begin(), csv.end(), '\n')) == f.size() + 1);
  CHECK_THAT(csv, Contains("nan"));
  const std::string vti = io::grid_vti_text(f);
  CHECK_THAT(vti, !Contains("nan"));
  for (const auto& [name, components] : {std::pair{"displacement", 3}, {"gamma_max", 1}, {"owner", 1}, {"inside", 1}}) {
    const auto begin = vti.find('>', vti.find("Name=\"" + std::string(name) + "\"")) + 1;
    std::istringstream values(vti.substr(begin, vti.find("</DataArray>", begin) - begin));
    std::size_t n = 0;
    for (std::string v; values >> v;) ++n;
    CHECK(n == f.size() * static_cast<std::size_t>(components));
  }
}

TEST_CASE("A LAMMPS dump may give scaled positions, diameters, a TIME item, several frames by timestep, or no rotation",
          "[strain][io]") {
  const std::string frame0 =
      "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 2\n-1 1\n0 1\n"
      "ITEM: ATOMS id xs ys diameter\n1 0.25 0.5 0.2\n2 0.75 0.5 0.4\n";
  const std::string frame1 =
      "ITEM: TIME\n0.5\nITEM: TIMESTEP\n10\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS pp pp pp\n"
      "0 2\n-1 1\n0 1\nITEM: ATOMS id xs ys diameter\n1 0.5 0.5 0.2\n";
  const io::SnapshotFile s = io::parse_lammps_dump(frame0, "d", {"none", {}});
  REQUIRE(s.snapshot.size() == 2);
  CHECK(s.snapshot.x[0] == 0.5);
  CHECK(s.snapshot.y[1] == 0.0);
  CHECK(s.snapshot.radius[1] == 0.2);
  CHECK(s.snapshot.rotation[0] == 0.0);
  CHECK(s.line == std::vector<std::size_t>{10, 11});
  const io::SnapshotFile later = io::parse_lammps_dump(frame0 + frame1, "d", {"none", 10});
  CHECK(later.snapshot.step == 10);
  CHECK(later.snapshot.time == 0.5);
  CHECK(later.snapshot.x[0] == 1.0);
}

namespace {
struct BadSnapshot {
  std::string what, text;
  std::vector<std::string> fragments;
};
const std::string csv_head = "id,x,y,radius,rotation\n";
const std::string dump_head =
    "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n2\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
    "ITEM: ATOMS id x y radius rot\n";  // lines 1-9
}  // namespace

TEST_CASE("The readers reject each kind of bad snapshot, naming the file, the line and the column", "[strain][io]") {
  const auto c = GENERATE_REF(values<BadSnapshot>({
      {"CSV: empty file", "", {"s:1: no header row"}},
      {"CSV: missing column", "id,x,y,radius\n1,0,0,1\n", {"s:1: column rotation: missing from the header"}},
      {"CSV: a required column twice", "id,x,y,radius,rotation,x\n1,0,0,1,0,0\n", {"s:1: column x: named twice"}},
      {"CSV: wrong field count", csv_head + "1,0,0,1,0\n2,0,0,1\n", {"s:3: expected 5 fields as in the header, got 4"}},
      {"CSV: not a number", csv_head + "1,0,abc,1,0\n", {"s:2: column y: not a number: \"abc\""}},
      {"CSV: NaN", csv_head + "1,0,0,1,nan\n", {"s:2: column rotation: must be finite, got nan"}},
      {"CSV: infinity", csv_head + "1,inf,0,1,0\n", {"s:2: column x: must be finite, got inf"}},
      {"CSV: non-positive radius",
       csv_head + "1,0,0,1,0\n\n2,0,0,0,0\n",
       {"s:4: column radius: must be positive, got 0"}},
      {"CSV: negative radius", csv_head + "1,0,0,-1e-3,0\n", {"s:2: column radius: must be positive, got -1e-3"}},
      {"CSV: non-integer id", csv_head + "1.5,0,0,1,0\n", {"s:2: column id: expected an integer, got \"1.5\""}},
      {"CSV: duplicate id", csv_head + "4,0,0,1,0\n4,1,0,1,0\n", {"s:3: column id: duplicate id 4 (first on line 2)"}},
      {"dump: no TIMESTEP", "ITEM: NUMBER OF ATOMS\n1\n", {"s:1: expected ITEM: TIMESTEP"}},
      {"dump: not an ITEM", "ITEM: TIMESTEP\n1\nhello\n", {"s:3: expected ITEM: NUMBER OF ATOMS"}},
      {"dump: bad timestep", "ITEM: TIMESTEP\none\n", {"s:2: ITEM: TIMESTEP: expected an integer, got \"one\""}},
      {"dump: bad atom count",
       "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n-2\n",
       {"s:4: ITEM: NUMBER OF ATOMS: must not be negative"}},
      {"dump: bad box",
       "ITEM: TIMESTEP\n1\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0\n",
       {"s:7: ITEM: BOX BOUNDS: expected 2 numbers, got 1"}},
      {"dump: missing rotation column",
       "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
       "ITEM: ATOMS id x y radius\n",
       {"s:9: column rot: missing from ITEM: ATOMS (columns: id x y radius)", "--rotation-column"}},
      {"dump: missing position",
       "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n0\nITEM: BOX BOUNDS pp pp pp\n0 1\n0 1\n0 1\n"
       "ITEM: ATOMS id x radius rot\n",
       {"s:9: column y: missing from ITEM: ATOMS"}},
      {"dump: too few atoms", dump_head + "1 0 0 1 0\n", {"s:10: end of file after 1 of the 2 atoms"}},
      {"dump: wrong field count",
       dump_head + "1 0 0 1 0\n2 0 0 1\n",
       {"s:11: expected 5 fields as in ITEM: ATOMS (line 9), got 4"}},
      {"dump: NaN", dump_head + "1 0 0 1 0\n2 0 nan 1 0\n", {"s:11: column y: must be finite, got nan"}},
      {"dump: non-positive radius",
       dump_head + "1 0 0 1 0\n2 0 0 -1 0\n",
       {"s:11: column radius: must be positive, got -1"}},
      {"dump: duplicate id",
       dump_head + "1 0 0 1 0\n1 0 0 1 0\n",
       {"s:11: column id: duplicate id 1 (first on line 10)"}},
      {"dump: two frames", dump_head + "1 0 0 1 0\n2 0 0 1 0\n" + dump_head, {"s:12: a second frame begins here"}},
  }));
  INFO(c.what);
  std::string message;
  try {
    (void)(c.text.starts_with("ITEM") ? io::parse_lammps_dump(c.text, "s", {"rot", {}})
                                      : io::parse_snapshot_csv(c.text, "s"));
    FAIL("accepted: " << c.what);
  } catch (const InputError& e) {
    message = e.what();
  }
  INFO("message: " << message);
  for (const auto& f : c.fragments) CHECK_THAT(message, Contains(f));
}

TEST_CASE("A reference particle missing from the current snapshot is an error naming the reference file, line and id",
          "[strain][io]") {
  const io::SnapshotFile ref = io::parse_snapshot_csv(csv_head + "1,0,0,1,0\n2,1,0,1,0\n3,2,0,1,0\n", "ref.csv");
  const io::SnapshotFile cur = io::parse_snapshot_csv(csv_head + "3,2,0,1,0\n1,0,0,1,0\n9,5,5,1,0\n", "cur.csv");
  CHECK_THROWS_WITH(io::aligned_to(ref, cur), Contains("ref.csv:3: column id: particle 2 is missing from cur.csv"));
  const io::SnapshotFile extra =
      io::parse_snapshot_csv(csv_head + "3,2,0,1,0\n9,5,5,1,0\n2,1,0,1,0\n1,0,0,1,0\n", "cur.csv");
  const io::Snapshot aligned = io::aligned_to(ref, extra);  // extra particles are left out
  CHECK(aligned.id == std::vector<std::int64_t>{1, 2, 3});
  CHECK_THROWS_WITH(motion_between(particles_of(ref.snapshot), particles_of(cur.snapshot)),
                    Contains("particle id 2 of the reference configuration is missing"));
  CHECK_THROWS_WITH(io::read_snapshot("/nonexistent/snap.csv"),
                    Contains("/nonexistent/snap.csv: cannot read the snapshot: no such file"));
}

// Assemblies of disks the strain and io tests build and move: jittered lattices, scattered
// centres, rigid and affine motions, and the strain between two of them.
#pragma once

#include <catch2/catch.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <numeric>
#include <random>
#include <vector>

#include <interphase/core/strain/strain.hpp>

#include "units.hpp"

namespace interphase::testing {

/// Particles owned by the test, viewed as strain::Particles.
struct Assembly {
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius, rotation;
  [[nodiscard]] strain::Particles view() const { return strain::particles_of(*this); }
  [[nodiscard]] std::size_t size() const { return id.size(); }
  void add(std::int64_t i, double px, double py, double r, double rot = 0.0) {
    id.push_back(i), x.push_back(px), y.push_back(py), radius.push_back(r), rotation.push_back(rot);
  }
};

/// A jittered hexagonal lattice (spacing 0.7 mm) of disks with diameters uniform in
/// 0.35-1.05 mm, ids shuffled; `nx` x `ny` sites.
inline Assembly lattice_packing(int nx, int ny, unsigned seed) {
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
inline Assembly scattered_packing(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  Assembly a;
  for (int k = 0; k < n; ++k) a.add(n - k, 20 * mm * u(rng), 10 * mm * u(rng), (0.05 + 0.475 * u(rng)) * mm);
  return a;
}

/// `a` with each centroid mapped by `f` and each rotation increased by `spin`.
inline Assembly moved(const Assembly& a, const std::function<std::array<double, 2>(double, double)>& f,
                      double spin = 0.0) {
  Assembly b = a;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const auto p = f(a.x[k], a.y[k]);
    b.x[k] = p[0], b.y[k] = p[1], b.rotation[k] += spin;
  }
  return b;
}

/// The affine motion X -> X + H X (H a displacement gradient), each particle spun with the
/// continuum's rotation (H_yx - H_xy) / 2.
inline Assembly affinely(const Assembly& a, const strain::Gradient& h) {
  return moved(
      a,
      [&](double x, double y) {
        return std::array{x + h.xx * x + h.xy * y, y + h.yx * x + h.yy * y};
      },
      0.5 * (h.yx - h.xy));
}

/// Mean of the strain over inside points at least `margin` from the grid's edges.
inline strain::SymmetricStrain interior_mean(const strain::StrainField& f, double margin) {
  const strain::Grid& g = f.grid;
  const strain::Bounds interior{g.x0 + margin, g.y0 + margin, g.x(g.nx - 1) - margin, g.y(g.ny - 1) - margin};
  strain::SymmetricStrain sum;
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
inline double max_abs_strain(const strain::StrainField& f) {
  double m = 0.0;
  for (std::size_t k = 0; k < f.size(); ++k)
    if (f.inside[k]) m = std::max({m, std::abs(f.strain[k].xx), std::abs(f.strain[k].yy), std::abs(f.strain[k].xy)});
  return m;
}

/// The strain from `ref` to `cur` over a grid on `ref` of `spacing_d50` D50 each way.
template <class Measure, class Method = strain::NearestRatio>
strain::StrainField strain_of(const Assembly& ref, const Assembly& cur, double spacing_d50 = 0.5,
                              const Method& method = {}) {
  const strain::Particles r = ref.view();
  return strain::compute_strain<Measure>(
      r, cur.view(), strain::grid_over(r, strain::RelativeSpacing{spacing_d50, spacing_d50}), method);
}

}  // namespace interphase::testing

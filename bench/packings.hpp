// Benchmark scenes: dense 2D packings of a given size.
#pragma once

#include <cmath>
#include <random>

#include <interphase/interphase.hpp>

namespace interphase::bench {

inline ElasticMaterial quartz() { return {2650.0, 29.0e9, 0.3}; }

/// A dense hexagonal packing of about n disks of diameter about 1 mm (radii spread by
/// -0.08 % to +0.12 %, so most lattice neighbours overlap, by at most 0.24 % of a radius: about
/// 2 contacts per particle in a half list, and forces small enough that the packing stays put
/// while it is timed), with small random velocities and spins.
template <class Model, class Precision = DoublePrecision>
World<Model, Precision> dense_packing(std::size_t n, unsigned seed = 1) {
  const ElasticMaterial m = quartz();
  PairTable table(1);
  table.set(0, 0, make_pair_params(m, m, 0.5, 0.1));
  Model model;
  if constexpr (Model::has_damping) model.damping = {0.5, 0.5};
  World<Model, Precision> w(model, {m}, table);
  w.reserve(n);
  const auto nx = static_cast<std::size_t>(std::sqrt(static_cast<double>(n)));
  const std::size_t ny = (n + nx - 1) / nx;
  const double s = 1.0e-3;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::size_t id = 0;
  for (std::size_t j = 0; j < ny && id < n; ++j)
    for (std::size_t i = 0; i < nx && id < n; ++i, ++id) {
      const double x = (static_cast<double>(i) + 0.5 * static_cast<double>(j % 2)) * s;
      const double y = static_cast<double>(j) * s * std::sqrt(3.0) / 2.0;
      const double r = 0.5 * s * (1.0 + 0.002 * u(rng) - 0.0008);
      w.add_particle(static_cast<std::int64_t>(id), x, y, r, 0, 1e-3 * (u(rng) - 0.5), 1e-3 * (u(rng) - 0.5),
                     0.1 * (u(rng) - 0.5));
    }
  w.set_skin(0.1 * s);
  w.set_time_step(0.2 * w.mode_steps_at_force(1.0).critical());
  w.initialise();
  return w;
}

}  // namespace interphase::bench

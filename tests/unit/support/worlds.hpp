// Small worlds the unit tests build: one material or two, random polydisperse packings.
#pragma once

#include <algorithm>
#include <random>
#include <vector>

#include <interphase/interphase.hpp>

namespace interphase::testing {

inline ElasticMaterial quartz() { return {2650.0, 29.0e9, 0.3}; }
inline ElasticMaterial rubbery() { return {1200.0, 5.0e6, 0.45}; }

/// A world of one material (and friction mu, rolling friction mu_r, damping ratios).
template <class Model, class Precision = DoublePrecision>
World<Model, Precision> make_world(ElasticMaterial m, double mu = 0.5, double mu_r = 0.1, double zeta_n = 0.0,
                                   double zeta_t = 0.0) {
  PairTable table(1);
  table.set(0, 0, make_pair_params(m, m, mu, mu_r));
  Model model;
  if constexpr (Model::has_damping) model.damping = {zeta_n, zeta_t};
  return World<Model, Precision>(model, {m}, table);
}

/// Particles on a jittered square lattice of the given spacing (default: 0.98 of the largest
/// diameter) with radii uniform in [r_min, r_max], random velocities up to v_max and spins up
/// to w_max; neighbours overlap where their radii add up to more than the spacing. Material 0,
/// or 1 for every material_1_every-th particle.
template <class Model>
void add_random_packing(World<Model>& w, int nx, int ny, double r_min, double r_max, double v_max, double w_max,
                        unsigned seed, double spacing = 0.0, int material_1_every = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  if (spacing <= 0.0) spacing = 2.0 * r_max * 0.98;
  int id = 1;
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const double r = r_min + (r_max - r_min) * u(rng);
      // Jitter within the gap that no pair can close, so it adds no overlap.
      const double jitter = 0.25 * std::max(0.0, spacing - 2.0 * r_max);
      const double x = i * spacing + jitter * (u(rng) - 0.5);
      const double y = j * spacing + jitter * (u(rng) - 0.5);
      const std::int32_t material = material_1_every > 0 && id % material_1_every == 0 ? 1 : 0;
      w.add_particle(id++, x, y, r, material, v_max * (2 * u(rng) - 1), v_max * (2 * u(rng) - 1),
                     w_max * (2 * u(rng) - 1));
    }
}

/// What trajectory tests compare: each particle's x, vy and rotation, in tag order.
template <class World>
std::vector<double> trajectory_state(const World& w) {
  std::vector<double> state;
  for (std::int32_t tag = 0; tag < static_cast<std::int32_t>(w.size()); ++tag) {
    const auto k = static_cast<std::size_t>(w.index_of_tag(tag));
    state.push_back(w.particles().template get<field::X>()[k]);
    state.push_back(w.particles().template get<field::VY>()[k]);
    state.push_back(w.particles().template get<field::Rotation>()[k]);
  }
  return state;
}

}  // namespace interphase::testing

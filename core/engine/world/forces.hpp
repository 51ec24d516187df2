// World's force sums: the pair kernel's results in blocks, added into the particles' forces in
// a fixed order (gravity, the pairs in pair order, the walls), so no atomics are needed and the
// result depends neither on the thread count nor on where the shares are cut.
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::force_pass() -> ForcePass {
  ForcePass f{size(),
              neighbours_.size(),
              kernel_particles(),
              {neighbours_.i(), neighbours_.j(), nullptr, nullptr},
              {pair_fx_.data(), pair_fy_.data(), nullptr, nullptr},
              particle_masses(),
              !walls_.empty()};
  if constexpr (Model::has_friction) f.kernel_pairs.spring_t = neighbours_.spring_t();
  if constexpr (Model::has_rolling) f.kernel_pairs.spring_r = neighbours_.spring_r();
  if constexpr (Model::needs_rotation) {
    f.out.torque_i = pair_ti_.data();
    f.out.torque_j = pair_tj_.data();
  }
  return f;
}

/// The first pair the pair blocks of the particles from `a` on begin with (see pair_phase).
template <class Model, PrecisionPolicy Precision>
inline std::size_t World<Model, Precision>::pair_blocks_begin(const ForcePass& f, std::size_t a) const noexcept {
  const auto first = static_cast<std::size_t>(neighbours_.own_begin(a));
  return std::min(f.pairs, (first + pair_block - 1) / pair_block * pair_block);
}

/// Adds the results of pairs [begin, end), in pair order, to the forces and torques of the
/// particles of `mine` among their two: a particle all of whose pairs are added so has
/// sum_forces_of's sum, bit for bit (from gravity's force, in the same order). Read back while
/// the block is still in the first-level cache, instead of gathered from memory later through
/// the reverse list, with a gather and two short loops a particle.
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::add_pair_forces(const ForcePass& f, IndexRange mine,
                                                                              std::size_t begin, std::size_t end) {
  double* const fx = store_.template data<field::FX>();
  double* const fy = store_.template data<field::FY>();
  [[maybe_unused]] double* torque = nullptr;
  if constexpr (Model::needs_rotation) torque = store_.template data<field::Torque>();
  const std::int32_t* const pi = f.kernel_pairs.i;
  const std::int32_t* const pj = f.kernel_pairs.j;
  const kernel_real* const rx = f.out.fx;
  const kernel_real* const ry = f.out.fy;
  const kernel_real* const ti = f.out.torque_i;
  const kernel_real* const tj = f.out.torque_j;
  const std::size_t width = mine.end - mine.begin;
  const auto in_mine = [&](std::size_t a) { return a - mine.begin < width; };
  for (std::size_t k = begin; k < end; ++k) {
    const auto i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
    const double px = rx[k], py = ry[k];
    if (in_mine(i)) {
      fx[i] -= px;
      fy[i] -= py;
      if constexpr (Model::needs_rotation) torque[i] += ti[k];
    }
    if (in_mine(j)) {
      fx[j] += px;
      fy[j] += py;
      if constexpr (Model::needs_rotation) torque[j] += tj[k];
    }
  }
}

/// Sums gravity, the per-pair results and the wall forces onto particles [begin, end), in a
/// fixed order (sum_forces_of): no atomics and no dependence on the number of threads or
/// where the shares are cut. The wall forces are read from the first `scratches` threads'
/// scratches, which hold them in particle order one after the other.
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::sum_forces(IndexRange share, const ParticleMasses& masses,
                                                                         int scratches) {
  const auto [begin, end] = share;
  WallForceCursor wall_forces(std::span<const WallScratch>(wall_scratch_).first(static_cast<std::size_t>(scratches)), 0,
                              begin);
  for (std::size_t a = begin; a < end; ++a) sum_forces_of(a, masses, wall_forces);
}

/// The sum onto particle `a` (see sum_forces), its wall forces read from `wall_forces`:
/// gravity, then the pairs in pair order (those it is the second of, all before its own, then
/// its own), the order in which pair_phase's scatter adds them (add_pair_forces), then the
/// walls.
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::sum_forces_of(std::size_t a, const ParticleMasses& masses,
                                                                            WallForceCursor& wall_forces) {
  const double m = masses.mass(a);
  double sx = gravity_[0] * m, sy = gravity_[1] * m, st = 0.0;
  for (const std::int32_t k : neighbours_.reverse(a)) {
    sx += pair_fx_[static_cast<std::size_t>(k)];
    sy += pair_fy_[static_cast<std::size_t>(k)];
    if constexpr (Model::needs_rotation) st += pair_tj_[static_cast<std::size_t>(k)];
  }
  for (std::int32_t k = neighbours_.own_begin(a); k < neighbours_.own_begin(a + 1); ++k) {
    sx -= pair_fx_[static_cast<std::size_t>(k)];
    sy -= pair_fy_[static_cast<std::size_t>(k)];
    if constexpr (Model::needs_rotation) st += pair_ti_[static_cast<std::size_t>(k)];
  }
  double fxa = keep<Precision>(sx), fya = keep<Precision>(sy), ta = keep<Precision>(st);
  while (const ParticleWallForce* f = wall_forces.next_of(a)) add_wall_force(*f, fxa, fya, ta);
  store_.template data<field::FX>()[a] = fxa;
  store_.template data<field::FY>()[a] = fya;
  if constexpr (Model::needs_rotation) store_.template data<field::Torque>()[a] = ta;
}

/// One wall's pull `f` added to a particle's force (fx, fy) and torque.
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::add_wall_force(const ParticleWallForce& f, double& fx,
                                                                             double& fy, double& torque) noexcept {
  fx = keep<Precision>(fx - f.fx);
  fy = keep<Precision>(fy - f.fy);
  torque = keep<Precision>(torque + f.torque);
}

/// sum_forces_of's last part for the particles of `mine`, whose gravity and pairs
/// pair_phase's scatter added up in their forces and torques: the wall forces of the calling
/// thread's scratch (its particles', in particle order).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::finish_scattered_forces(IndexRange mine,
                                                             std::span<const ParticleWallForce> walls) {
  double* fx = store_.template data<field::FX>();
  double* fy = store_.template data<field::FY>();
  [[maybe_unused]] double* torque = nullptr;
  if constexpr (Model::needs_rotation) torque = store_.template data<field::Torque>();
  if constexpr (Precision::float_state) {
    for (std::size_t a = mine.begin; a < mine.end; ++a) {
      fx[a] = keep<Precision>(fx[a]);
      fy[a] = keep<Precision>(fy[a]);
      if constexpr (Model::needs_rotation) torque[a] = keep<Precision>(torque[a]);
    }
  }
  for (const ParticleWallForce& f : walls) {
    const auto a = static_cast<std::size_t>(f.particle);
    double t = 0.0;
    if constexpr (Model::needs_rotation) t = torque[a];
    add_wall_force(f, fx[a], fy[a], t);
    if constexpr (Model::needs_rotation) torque[a] = t;
  }
}

}  // namespace interphase

// What one thread of World's parallel regions does in each phase of a step: its pair blocks
// and wall contacts, its turn at the walls' sums, the sums and kicks of its particles, and, in
// run()'s region, the split step around the wait for the other threads' pairs
// (docs/developer/threading.md).
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

/// After run()'s region, whose threads kept their wall contacts in their scratches (step
/// `slot` holds the last whole step's): those contacts joined in thread order, as
/// wall_contacts_, or, if the region left `stale` in a step whose walls begin_wall_sums
/// readied, as that step's previous contacts (begin_wall_contacts' part).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::join_region_wall_contacts(int slot, bool stale) {
  std::vector<WallContact>& joined = stale ? previous_wall_contacts_ : wall_contacts_;
  wall_contacts_.clear();
  joined.clear();
  append_wall_contacts(joined, team_, slot);
  if (stale) claimed_.assign(previous_wall_contacts_.size(), 0);
}

/// The start of a step in run()'s region for particles `share`: radii scaled by `growth`
/// (none if 1), then kick_and_drift<true>; the largest growth and squared drift go to `slot`
/// (as the largest of them and what it holds already).
template <class Model, PrecisionPolicy Precision>
template <class Masses>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::begin_step_of(IndexRange share, const Masses& masses,
                                                                            double growth, DriftSlot& slot) {
  if (growth != 1.0) slot.grown = std::max(slot.grown, scale_radii_of(share, growth));
  slot.squared_bits = std::max(slot.squared_bits, kick_and_drift<true>(share, masses, 0.5 * dt_, dt_));
}

/// The second half kick of particles `share`, and, if `next_growth` (the next step's
/// radius factor) is not 0, the start of the next step (begin_step_of): 512 particles at a
/// time, so that the second pass finds them in the first-level cache, in pieces that end at
/// multiples of 512, so that every piece but the range's first begins on a cache line (with
/// ThreadBoundary's runs covering whole lines, no vector store then straddles two lines).
template <class Model, PrecisionPolicy Precision>
template <class Masses>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::kick_and_begin_next(IndexRange share,
                                                                                  const Masses& masses,
                                                                                  double next_growth, DriftSlot& slot) {
  constexpr std::size_t piece = 512;
  for (std::size_t b = share.begin; b < share.end;) {
    const IndexRange part{b, std::min(share.end, (b / piece + 1) * piece)};
    b = part.end;
    kick(part, masses, 0.5 * dt_);
    if (next_growth != 0.0) begin_step_of(part, masses, next_growth, slot);
  }
}

/// The particles of `mine` with a pair outside `computed`, and their runs (ThreadBoundary):
/// with one cut, the calling thread found the wall contacts of all of `mine` but computed
/// the pairs in `computed` only (whole blocks, see pair_phase).
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::find_boundary(IndexRange mine, IndexRange computed, ThreadBoundary& out) const {
  std::vector<std::int32_t>& boundary = out.particles;
  boundary.clear();
  const auto outside = [&](std::int32_t k) {
    return static_cast<std::size_t>(k) < computed.begin || static_cast<std::size_t>(k) >= computed.end;
  };
  for (std::size_t a = mine.begin; a < mine.end; ++a) {
    const std::int32_t first = neighbours_.own_begin(a), last = neighbours_.own_begin(a + 1);
    const auto reverse = neighbours_.reverse(a);
    // Own pairs are contiguous, the reverse ones ascending: their ends say it.
    if ((first < last && (outside(first) || outside(last - 1))) ||
        (!reverse.empty() && (outside(reverse.front()) || outside(reverse.back()))))
      boundary.push_back(static_cast<std::int32_t>(a));
  }
  out.deferred.clear();
  constexpr std::size_t line = simd_alignment / sizeof(double);
  for (const std::int32_t b : boundary) {
    const auto a = static_cast<std::size_t>(b);
    const std::size_t begin = std::max(mine.begin, a / line * line), end = std::min(mine.end, (a / line + 1) * line);
    if (!out.deferred.empty() && begin < out.deferred.back().end + ThreadBoundary::merge_gap)
      out.deferred.back().end = end;
    else
      out.deferred.push_back({begin, end});
  }
}

/// Inside run()'s region, once the calling thread has arrived at team_sync_ after computing
/// its pairs: the end of the step for its particles `mine` (sums, second half kick) and,
/// unless `next_growth` is 0, the start of the next (radii scaled by it, first half kick,
/// drift: begin_step_of), its largest growth and drift written to `slot` once every thread
/// has read the slots of this step. First for those outside `boundary`'s deferred runs, whose
/// every pair it computed itself, and so added up (pair_phase's scatter): no other thread
/// reads them now. Meanwhile the other threads may still compute their pairs, reading
/// positions, velocities and radii of their own particles and of the boundary ones of the
/// others only. Then, once every thread has arrived, the boundary particles, their sums
/// gathered, and the kicks and drift of the deferred runs. Each particle's sum is taken as
/// sum_forces takes it, bit for bit. Returns the seconds it waited.
/// The wall forces come from step `wall_slot` of the calling thread's scratch.
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::end_step_of(const ForcePass& f, int thread, IndexRange mine, int wall_slot,
                                                   const ThreadBoundary& boundary, double next_growth,
                                                   DriftSlot& slot) {
  const auto scratch =
      std::span<const WallScratch>(wall_scratch_).subspan(static_cast<std::size_t>(thread), f.walls ? 1 : 0);
  const WallStep* walls = scratch.empty() ? nullptr : &scratch.front().steps[static_cast<std::size_t>(wall_slot)];
  DriftSlot next;
  with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
    // The boundary particles' forces too: theirs are taken again below.
    finish_scattered_forces(
        mine, walls ? std::span<const ParticleWallForce>(walls->forces) : std::span<const ParticleWallForce>());
    f.masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE {
      std::size_t a = mine.begin;
      for (const IndexRange run : boundary.deferred) {
        kick_and_begin_next({a, run.begin}, m, next_growth, next);
        a = run.end;
      }
      kick_and_begin_next({a, mine.end}, m, next_growth, next);
    });
  });
  const double wait_start = omp_get_wtime();
  team_sync_.wait(thread);
  const double waited = omp_get_wtime() - wait_start;
  with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
    WallForceCursor wall_forces(scratch, wall_slot, mine.begin);
    for (const std::int32_t a : boundary.particles) sum_forces_of(static_cast<std::size_t>(a), f.masses, wall_forces);
    f.masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE {
      for (const IndexRange run : boundary.deferred) kick_and_begin_next(run, m, next_growth, next);
    });
  });
  slot = next;
  return waited;
}

/// The calling thread's pair forces and wall contacts, inside a parallel region. A thread's
/// pairs are those of the particles in its pair share (to whole blocks); its wall contacts
/// those of the same particles, kept in its scratch (step `phase.slot`): those first, so that
/// thread 0 may take its turn at the walls' sums at once (take_wall_turn).
/// Returns the end of the pairs it computed (they begin at pair_blocks_begin(pair_share.begin));
/// adds the seconds it waited for its turn at the walls' sums to `turn_waited`.
/// With `scatter`, each block's results are also added to the forces of the share's
/// particles (add_pair_forces), which kick_and_drift<true> restarted.
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline std::size_t World<Model, Precision>::pair_phase(const ForcePass& f, int thread,
                                                                                IndexRange pair_share, WallPhase phase,
                                                                                bool scatter, double* turn_waited) {
  const WallStep* walls = f.walls ? &wall_contacts_of(thread, pair_share, phase) : nullptr;
  if (walls && phase.sums_in_turns && thread == 0) take_wall_turn(thread, *walls);
  const std::size_t pairs_end = pair_blocks_begin(f, pair_share.end);
  for (std::size_t k = pair_blocks_begin(f, pair_share.begin); k < pairs_end; k += pair_block) {
    const std::size_t block_end = std::min(pairs_end, k + pair_block);
    compute_pair_forces(model_, table_, f.kernel_particles, f.kernel_pairs, f.out, k, block_end, dt_);
    if (scatter) add_pair_forces(f, pair_share, k, block_end);
  }
  if (walls && phase.sums_in_turns && thread > 0) {
    const double waited = take_wall_turn(thread, *walls);
    if (turn_waited) *turn_waited += waited;
  }
  return pairs_end;
}

/// The calling thread's turn at the walls' sums (WallPhase::sums_in_turns): after the thread
/// before's, its contacts `walls` added, so in thread order and so in particle order, bit for
/// bit as join_wall_contacts adds them. Thread 0 takes its turn before its pairs, the others
/// after theirs, by when the thread before has mostly taken its own; every thread before
/// arriving at team_sync_, so the sums are whole once every thread has arrived. Returns the
/// seconds it waited for its turn.
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::take_wall_turn(int thread, const WallStep& walls) {
  double waited = 0.0;
  if (thread > 0) {
    const double start = omp_get_wtime();
    wall_turns_.wait_for(thread, thread - 1, 1);
    waited = omp_get_wtime() - start;
  }
  add_to_walls(walls);
  wall_turns_.arrive(thread);
  return waited;
}

/// The wall contacts of the particles of `share`, with their springs and forces, written to
/// the calling thread's scratch (step `phase.slot`, returned).
template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::wall_contacts_of(int thread, IndexRange share, WallPhase phase) -> WallStep& {
  // In thread order, so in particle order when read one scratch after the other.
  WallScratch& local = wall_scratch_[static_cast<std::size_t>(thread)];
  WallStep& out = local.steps[static_cast<std::size_t>(phase.slot)];
  out.share = share;
  out.contacts.clear();
  out.forces.clear();
  out.claimed.clear();
  const auto first = std::lower_bound(wall_candidate_particles_.begin(), wall_candidate_particles_.end(),
                                      static_cast<std::int32_t>(share.begin));
  const auto last = std::lower_bound(first, wall_candidate_particles_.end(), static_cast<std::int32_t>(share.end));
  for (auto q = first; q != last; ++q) {
    const auto k = static_cast<std::size_t>(*q);
    wall_contacts_of(static_cast<std::size_t>(q - wall_candidate_particles_.begin()), out, local.found,
                     springs_of(k, thread, phase));
  }
  return out;
}

/// After the pair phase's barrier: the calling thread's particles' sums and, if `half_kick`
/// > 0, their half kick. Thread 0 first joins the wall contacts while the others sum; what
/// the join writes is read by thread 0 alone until the next barrier.
template <class Model, PrecisionPolicy Precision>
INTERPHASE_ALWAYS_INLINE inline void World<Model, Precision>::sum_phase(const ForcePass& f, int thread,
                                                                        double half_kick) {
  const int scratches = f.walls ? omp_get_num_threads() : 0;
  if (thread == 0) join_wall_contacts(scratches);
  const IndexRange mine = particle_balance_.share(f.particles);
  with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
    sum_forces(mine, f.masses, scratches);
    if (half_kick > 0.0)
      f.masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE { this->kick(mine, m, half_kick); });
  });
}

/// Where particle `k`'s springs are (see WallPhase): with them from the team, in the scratch
/// of the thread whose share held it in the step before, the calling thread's own unless the
/// cut moved. Those are the contacts begin_wall_contacts would have joined, in the same
/// order, so the springs are the same, bit for bit; and each contact is its particle's, so
/// only the thread that now holds the particle marks it.
template <class Model, PrecisionPolicy Precision>
inline auto World<Model, Precision>::springs_of(std::size_t k, int thread, WallPhase phase) noexcept -> SpringSource {
  if (!phase.springs_from_team) return {previous_wall_contacts_, claimed_.data()};
  const auto slot = static_cast<std::size_t>(phase.previous_slot());
  const auto held = [&](std::size_t t) {
    const IndexRange share = wall_scratch_[t].steps[slot].share;
    return k >= share.begin && k < share.end;
  };
  auto t = static_cast<std::size_t>(thread);
  if (!held(t))  // the shares of the step before cover every particle
    for (t = 0; t + 1 < wall_scratch_.size() && !held(t); ++t) {
    }
  WallStep& from = wall_scratch_[t].steps[slot];
  return {from.contacts, from.claimed.data()};
}

}  // namespace interphase

// World's parallel regions: step()'s two forks (kick and drift; forces, sums and the half
// kick) and run()'s one region from one neighbour rebuild to the next. Scheduling lives here:
// the load balance's busy times are measured here and nowhere in the physics
// (docs/developer/threading.md).
// Part of World (core/engine/world.hpp, which includes this file after the class).
#pragma once

namespace interphase {

/// The first half of a velocity-Verlet step in one pass over the particles: half kick
/// (v += h F / m, omega += h T / I) and drift by `dt` (x += dt v, rotation += dt omega).
/// Returns the largest distance any particle may now lie from where it was at the last
/// neighbour rebuild. (The second half kick ends the sum phase, sum_phase.)
template <class Model, PrecisionPolicy Precision>
inline double World<Model, Precision>::kick_and_drift(double h, double dt) {
  const std::size_t n = size();
  const ParticleMasses masses = particle_masses();
  std::uint64_t worst = 0;
  // Busy times count from the fork, so a thread that wakes late gets a smaller share.
  const double start = omp_get_wtime();
#pragma omp parallel reduction(max : worst) if (n >= parallel_threshold)
  {
    worst = kick_and_drift(particle_balance_.share(n), masses, h, dt);
    particle_balance_.add_busy(omp_get_wtime() - start);
  }
  return drift_of(worst);
}

/// Threads a parallel region may get, with a wall scratch, a drift slot and a list of
/// boundary particles for each.
template <class Model, PrecisionPolicy Precision>
inline int World<Model, Precision>::ready_threads() {
  const int threads = std::max(1, omp_get_max_threads());
  if (static_cast<int>(wall_scratch_.size()) < threads) wall_scratch_.resize(static_cast<std::size_t>(threads));
  if (static_cast<int>(drift_slots_.size()) < threads) drift_slots_.resize(static_cast<std::size_t>(threads));
  if (static_cast<int>(boundary_scratch_.size()) < threads) boundary_scratch_.resize(static_cast<std::size_t>(threads));
  return threads;
}

/// Forces and torques of the current state on every particle (begin_wall_contacts() must
/// have readied the wall contacts). With `half_kick` > 0 the same parallel region also gives
/// them the half kick v += half_kick F / m that ends a step.
/// One parallel region for the pairs, the walls, the sums and the kick: a fork costs several
/// barriers.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::compute_forces(double half_kick) {
  const ForcePass f = force_pass();
  const int threads = ready_threads();
  int team = 1;
  const double fork = omp_get_wtime();
#pragma omp parallel num_threads(threads) if (f.parallel())
  {
    const int thread = omp_get_thread_num();
    // Two cuts, each moved until the threads finish together (load_balance.hpp): one for
    // the pairs and walls before the barrier (the particles near a serrated wall cost
    // several times the others), one for the sums and kicks after it.
    pair_phase(f, thread, pair_balance_.share(f.particles));
    pair_balance_.add_busy(omp_get_wtime() - fork);  // from the fork: see kick_and_drift
#pragma omp barrier
    const double start = omp_get_wtime();
    if (thread == 0) team = omp_get_num_threads();
    sum_phase(f, thread, half_kick);
    particle_balance_.add_busy(omp_get_wtime() - start);
  }
  team_ = team;
}

/// Up to `steps` steps in one parallel region, left early when a drift calls for a
/// neighbour rebuild. One cut of the particles (pair_balance_, moved until the threads take
/// as long over a whole step) gives each thread its particles, their pair blocks and wall
/// contacts, sums, kicks and drift; a thread keeps them from the pairs of one step through
/// the drift of the next. A step needs one full barrier, after the drift: the pairs read
/// every position, and every thread takes the rebuild decision from the same numbers, so all
/// leave together. The pairs' results are waited for only after a thread has finished the
/// step of the particles whose every pair it computed itself, and begun the next
/// (end_step_of), by which time the others have mostly finished theirs: the split barrier
/// (TeamSync) turns the wait after the pairs into work.
/// Radii grow by `growth` before each step's kick (each thread its own particles; every
/// thread adds the same largest growth to its copy of growth_since_rebuild_).
template <class Model, PrecisionPolicy Precision>
template <class BeforeWallsMove>
inline auto World<Model, Precision>::run_between_rebuilds(std::int64_t steps, double growth,
                                                          BeforeWallsMove& before_walls_move) -> RegionEnd {
  const ForcePass f = force_pass();
  const int threads = ready_threads();
  const bool grows = growth != 1.0;
  RegionEnd end{0, false};
  double wall_drift = 0.0;
  double grown_since_rebuild = growth_since_rebuild_;
  int team = 1;
#pragma omp parallel num_threads(threads) if (f.parallel())
  {
    const int thread = omp_get_thread_num();
    const int nt = omp_get_num_threads();
    if (thread == 0) {
      team = nt;
      // The cuts change below only where no other thread reads them.
      pair_balance_.ready_for(nt);
      team_sync_.reset(nt);
      wall_turns_.reset(nt);
    }
#pragma omp barrier
    IndexRange mine = pair_balance_.share(f.particles);
    // The boundary particles (end_step_of) of the share they were found for: found again
    // when the cut moves (every LoadBalance::window steps at most).
    ThreadBoundary& boundary = boundary_scratch_[static_cast<std::size_t>(thread)];
    IndexRange boundary_of{1, 0};
    double growth_seen = growth_since_rebuild_;  // this thread's copy
    DriftSlot& slot = drift_slots_[static_cast<std::size_t>(thread)];
    // The first step's growth, kick and drift; end_step_of takes those of the next.
    double start = omp_get_wtime();
    if (steps > 0) {
      slot = {};
      with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
        f.masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE { begin_step_of(mine, m, growth, slot); });
      });
    }
    double busy = omp_get_wtime() - start;  // since this thread last counted it
    for (std::int64_t s = 0; s < steps; ++s) {
      if (thread == 0) {
        start = omp_get_wtime();
        before_walls_move();
        wall_drift = move_walls();
        // After the region's first step the contacts of the step before stay in the scratches.
        if (s == 0)
          begin_wall_contacts();
        else
          begin_wall_sums();
        busy += omp_get_wtime() - start;
      }
      team_sync_.barrier(thread);
      std::uint64_t worst = 0;
      for (int u = 0; u < nt; ++u) worst = std::max(worst, drift_slots_[static_cast<std::size_t>(u)].squared_bits);
      if (grows) {
        double grown = 0.0;
        for (int u = 0; u < nt; ++u) grown = std::max(grown, drift_slots_[static_cast<std::size_t>(u)].grown);
        growth_seen += grown;
      }
      if (needs_rebuild(drift_of(worst), wall_drift, growth_seen)) {
        if (thread == 0) end.stale = true;
        break;
      }
      start = omp_get_wtime();
      // Thread 0 last moved the cuts before its arrival at the barrier just passed.
      mine = pair_balance_.share(f.particles);
      const WallPhase phase{static_cast<int>(s % 2), s > 0, true};
      double turn_waited = 0.0;
      const std::size_t pairs_end = pair_phase(f, thread, mine, phase, true, &turn_waited);
      // Counted before arriving, so that thread 0 reads it after its wait below; without
      // the waits, as the load balance would shrink the share of a thread that waits longer,
      // and so make it wait longer still.
      pair_balance_.add_busy(busy + (omp_get_wtime() - start) - turn_waited);
      team_sync_.arrive(thread);
      start = omp_get_wtime();
      if (mine.begin != boundary_of.begin || mine.end != boundary_of.end) {
        find_boundary(mine, {pair_blocks_begin(f, mine.begin), pairs_end}, boundary);
        boundary_of = mine;
      }
      // The next step's growth, kick and drift too, unless this is the region's last.
      const double waited = end_step_of(f, thread, mine, phase.slot, boundary, s + 1 < steps ? growth : 0.0, slot);
      busy = omp_get_wtime() - start - waited;
      if (thread == 0) {
        // Every thread has read its cut for this step (before arriving); they read the
        // next after the next barrier, which they pass only once thread 0 arrives there.
        pair_balance_.end_step(nt);
        finish_step();
        end.steps_done = s + 1;
      }
    }
    if (thread == 0) grown_since_rebuild = growth_seen;
  }
  team_ = team;
  growth_since_rebuild_ = grown_since_rebuild;
  if (f.walls && end.steps_done > 0) join_region_wall_contacts(static_cast<int>((end.steps_done - 1) % 2), end.stale);
  return end;
}

/// Ends a step whose kick, drift and wall motion are done (and the wall contacts begun):
/// a neighbour rebuild if `stale`, the forces, the second half kick.
template <class Model, PrecisionPolicy Precision>
inline void World<Model, Precision>::complete_step(bool stale) {
  if (stale) {
    rebuild(true);
    order_previous_wall_contacts();
  }
  compute_forces(0.5 * dt_);
  pair_balance_.end_step(team_);
  particle_balance_.end_step(team_);
  finish_step();
}

}  // namespace interphase

// What each thread of World's parallel stepper keeps apart from the others: its wall contacts
// and their forces for two steps, its largest drift, its boundary particles. Each lies on cache
// lines of its own, because the threads write them at once (docs/developer/threading.md).
#pragma once

#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

#include "../../../kernels/segment_contact.hpp"
#include "../aligned_vector.hpp"
#include "../parallel.hpp"
#include "../world_types.hpp"

namespace interphase::detail {

/// A wall's pull on one particle in one contact: what the particle's sum needs (the force
/// on the wall, which the particle receives with the opposite sign, and the torque on the
/// particle) and what the wall's own sums need.
struct ParticleWallForce {
  std::int32_t particle;        ///< index
  double fx, fy;                ///< force on the wall, N
  double torque;                ///< torque on the particle, N m
  double wall_torque;           ///< moment of the force on the wall about its centroid, N m
  double elastic_normal_force;  ///< the elastic part of the normal force, N
  double normal_stiffness;      ///< d(elastic normal force)/d(overlap), N/m
};

struct FoundContact {
  std::int32_t wall, feature;
  SegmentContact g;
};

/// One step's wall contacts of the particles of one thread's share.
struct WallStep {
  IndexRange share{0, 0};
  std::vector<WallContact> contacts;
  std::vector<ParticleWallForce> forces;  ///< one per contact
  std::vector<char> claimed;              ///< per contact: its springs taken by the next step
};

/// What one thread collects of the wall contacts, on cache lines of its own: the threads
/// push onto their scratches at once, and the vectors' ends and capacities of two threads
/// on one line would travel between their cores at every push. Two steps' worth: inside
/// run()'s region the threads take the springs from the step before (steps[(s + 1) % 2])
/// while they write step s's contacts (steps[s % 2]), each in its own caches, and no thread
/// joins the others' contacts until the region ends (WallPhase).
struct alignas(64) WallScratch {
  std::array<WallStep, 2> steps;
  std::vector<FoundContact> found;
};

/// How pair_phase takes a step's wall contacts: which of the scratches' steps it writes
/// them to; where it takes their springs from (the team's other step, in run()'s region
/// after its first step, or previous_wall_contacts_, which begin_wall_contacts readied); and
/// whether each thread adds its contacts to the walls' sums itself (run()'s region, each
/// in its turn: take_wall_turn) or thread 0 joins them all afterwards (join_wall_contacts).
/// In the region no thread reads another's scratch unless the cut moved: the lines of a
/// scratch stay in its thread's caches, only those of the walls' sums travel.
struct WallPhase {
  int slot = 0;
  bool springs_from_team = false;
  bool sums_in_turns = false;
  [[nodiscard]] int previous_slot() const noexcept { return 1 - slot; }
};

/// Reads the wall forces that step `slot` of consecutive scratches holds in particle order
/// one after the other, from the first force on a particle at or after `from` onwards.
class WallForceCursor {
 public:
  WallForceCursor(std::span<const WallScratch> scratches, int slot, std::size_t from)
      : scratches_(scratches), slot_(static_cast<std::size_t>(slot)) {
    for (; scratch_ < scratches_.size(); ++scratch_) {
      const auto& f = forces(scratch_);
      q_ = static_cast<std::size_t>(std::lower_bound(f.begin(), f.end(), from,
                                                     [](const ParticleWallForce& w, std::size_t a) {
                                                       return static_cast<std::size_t>(w.particle) < a;
                                                     }) -
                                    f.begin());
      if (q_ < f.size()) return;
    }
  }
  /// The next force on particle `a` (null when there is none left): call with ascending `a`
  /// (particles may be skipped; their forces are passed over).
  const ParticleWallForce* next_of(std::size_t a) noexcept {
    while (scratch_ < scratches_.size() && static_cast<std::size_t>(forces(scratch_)[q_].particle) < a) advance();
    if (scratch_ == scratches_.size() || static_cast<std::size_t>(forces(scratch_)[q_].particle) != a) return nullptr;
    const ParticleWallForce* found = &forces(scratch_)[q_];
    advance();
    return found;
  }

 private:
  [[nodiscard]] const std::vector<ParticleWallForce>& forces(std::size_t scratch) const noexcept {
    return scratches_[scratch].steps[slot_].forces;
  }
  void advance() noexcept {
    if (++q_ < forces(scratch_).size()) return;
    q_ = 0;
    while (++scratch_ < scratches_.size() && forces(scratch_).empty()) {
    }
  }

  std::span<const WallScratch> scratches_;
  std::size_t slot_;
  std::size_t scratch_ = 0, q_ = 0;
};

/// The previous contacts of a step, where a particle's wall springs are taken from (and
/// marked taken, one flag per contact).
struct SpringSource {
  std::span<const WallContact> contacts;
  char* claimed;
};

/// Each thread's largest squared drift (run_between_rebuilds), on a cache line of its own.
struct alignas(64) DriftSlot {
  std::uint64_t squared_bits = 0;
  double grown = 0.0;  ///< the largest radius growth of the step (run_growing)
};

/// How run() left its parallel region: after `steps_done` whole steps, and, if `stale`,
/// in the middle of the next, drifted and with walls moved, waiting for a rebuild.
struct RegionEnd {
  std::int64_t steps_done;
  bool stale;
};

/// A thread's boundary particles in run()'s region (end_step_of): those of its share with
/// a pair another thread computes, whose sums wait for the other threads' pairs; and the
/// runs of its particles whose kick and drift wait with them: each boundary particle and any
/// gap of fewer than `merge_gap` particles between two, so that a step's kicks before and
/// after the wait are a few long vector loops instead of one per gap (a loop costs as much to
/// start as the kicks of a few dozen particles). The runs cover whole cache lines of the
/// particle arrays (of doubles): no line holds both a particle kicked before the wait and
/// a boundary particle, whose lines the other threads' pairs read. On cache lines of its
/// own, as WallScratch.
struct alignas(64) ThreadBoundary {
  static constexpr std::size_t merge_gap = 64;
  std::vector<std::int32_t> particles;  ///< ascending
  std::vector<IndexRange> deferred;     ///< ascending, covering `particles`
};

}  // namespace interphase::detail

// The simulation: particles, walls, neighbour list and contact springs, and the time loop
// (velocity Verlet with rotation) for one compile-time contact model.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <tuple>
#include <vector>

#include "../../kernels/contact_model.hpp"
#include "../../kernels/mass_model.hpp"
#include "../../kernels/pair_kernel.hpp"
#include "../../kernels/pair_params.hpp"
#include "../../kernels/segment_contact.hpp"
#include "../../kernels/wall_contact.hpp"
#include "../error.hpp"
#include "aligned_vector.hpp"
#include "cell_list.hpp"
#include "neighbour_list.hpp"
#include "parallel.hpp"
#include "parallel/load_balance.hpp"
#include "parallel/team_sync.hpp"
#include "parallel/thread_scratch.hpp"
#include "particle_store.hpp"
#include "precision.hpp"
#include "state_archive.hpp"
#include "time_step.hpp"
#include "wall.hpp"
#include "world_types.hpp"

namespace interphase {

/// `Precision` (precision.hpp) chooses the pair kernel's arithmetic and how finely the state
/// is kept; the default keeps everything in double.
template <class Model, PrecisionPolicy Precision = DoublePrecision>
class World {
 public:
  using model_type = Model;
  using precision_type = Precision;
  using kernel_real = typename Precision::kernel_real;
  using Store = ParticleStore<particle_fields_for<Model>>;

  World(Model model, std::vector<ElasticMaterial> materials, PairTable table, MassModel mass = MassModel::sphere)
      : model_(model),
        materials_(std::move(materials)),
        table_(std::move(table)),
        mass_model_(mass),
        neighbours_(Model::has_friction, Model::has_rolling) {
    if (table_.materials() != materials_.size())
      throw std::invalid_argument("World: the pair table must have one row per material");
    set_mass_coefficients();
  }

  // ---- set-up ------------------------------------------------------------------------------

  /// Adds a particle; returns its tag (its index until the first reordering).
  std::int32_t add_particle(std::int64_t id, double x, double y, double radius, std::int32_t material, double vx = 0.0,
                            double vy = 0.0, double omega = 0.0) {
    if (!(radius > 0.0)) throw std::invalid_argument("World::add_particle: radius must be positive");
    if (material < 0 || static_cast<std::size_t>(material) >= materials_.size())
      throw std::invalid_argument("World::add_particle: unknown material");
    const std::size_t k = store_.size();
    store_.resize(k + 1);
    set<field::X>(k, keep<Precision>(x));
    set<field::Y>(k, keep<Precision>(y));
    set<field::XRef>(k, static_cast<float>(x));
    set<field::YRef>(k, static_cast<float>(y));
    set<field::VX>(k, keep<Precision>(vx));
    set<field::VY>(k, keep<Precision>(vy));
    set<field::Radius>(k, radius);
    set<field::Material>(k, material);
    set<field::Tag>(k, static_cast<std::int32_t>(k));
    set<field::Id>(k, id);
    if constexpr (Model::needs_rotation) set<field::Omega>(k, keep<Precision>(omega));
    index_of_tag_.push_back(static_cast<std::int32_t>(k));
    uniform_material_ = k == 0 ? material : (material == uniform_material_ ? uniform_material_ : -1);
    initialised_ = false;
    return static_cast<std::int32_t>(k);
  }

  /// Room for n particles in all, so that adding them moves no array.
  void reserve(std::size_t n) {
    store_.reserve(n);
    index_of_tag_.reserve(n);
  }

  std::size_t add_wall(Wall wall) {
    if (wall.points() < 2) throw std::invalid_argument("World::add_wall: a wall needs at least two points");
    if (wall.segment_material.size() != wall.segments())
      throw std::invalid_argument("World::add_wall: one material per segment");
    for (const auto m : wall.segment_material)
      if (m < 0 || static_cast<std::size_t>(m) >= materials_.size())
        throw std::invalid_argument("World::add_wall: unknown material");
    wall.segment_fx.assign(wall.segments(), 0.0);
    wall.segment_fy.assign(wall.segments(), 0.0);
    walls_.push_back(std::move(wall));
    initialised_ = false;
    return walls_.size() - 1;
  }

  /// Scales every radius by `factor` (masses and inertias follow; positions stay): radius
  /// expansion for sample preparation. The growth counts towards the neighbour refresh
  /// criterion like a displacement, so small steps of growth cost no rebuild each.
  void scale_radii(double factor) {
    check_growth(factor, "scale_radii");
    growth_since_rebuild_ += scale_radii_of({0, size()}, factor);
  }

  /// Replaces the constants of one material pair (e.g. friction lowered during preparation).
  void set_pair_params(std::size_t a, std::size_t b, const PairParams& p) { table_.set(a, b, p); }

  void set_time_step(double dt) {
    if (!(dt > 0.0)) throw std::invalid_argument("World::set_time_step: dt must be positive");
    dt_ = dt;
  }
  void set_gravity(double gx, double gy) noexcept { gravity_ = {gx, gy}; }
  /// Neighbour skin, m: pairs closer than r_i + r_j + skin are listed.
  void set_skin(double skin) {
    if (!(skin > 0.0)) throw std::invalid_argument("World::set_skin: skin must be positive");
    skin_ = skin;
    initialised_ = false;
  }
  /// Reorder particles by cell when the lists are first built and every `rebuilds` neighbour
  /// rebuilds after (0: never).
  void set_reorder_every(int rebuilds) noexcept { reorder_every_ = std::max(0, rebuilds); }

  /// Builds the neighbour lists and the forces of the initial state. step() calls it if needed.
  void initialise() {
    store_.shrink_to_fit();
    if (skin_ <= 0.0) skin_ = default_skin();
    rebuild(false);
    begin_wall_contacts();
    compute_forces();
    initialised_ = true;
    pair_results_current_ = true;
  }

  // ---- the time loop -----------------------------------------------------------------------

  /// One velocity-Verlet step: half kick, drift (walls move), neighbour refresh if any body
  /// moved more than half the skin, forces, half kick.
  void step() {
    if (!initialised_) initialise();
    const double max_drift = kick_and_drift(0.5 * dt_, dt_);
    const double wall_drift = move_walls();
    begin_wall_contacts();
    complete_step(needs_rebuild(max_drift, wall_drift, growth_since_rebuild_));
  }

  /// Rebuilds the neighbour lists now (counted like an automatic rebuild, so the reordering
  /// schedule applies). The forces of the current state stay as they are: recomputing them
  /// would advance the springs a second time.
  void refresh_neighbours() {
    if (!initialised_) initialise();
    rebuild(true);
  }

  /// Fixes where the threads' shares are cut (fractions of the particles, from 0 to 1, one
  /// more than the threads): `pairs` for the pair and wall forces, `particles` for the sums,
  /// kicks and drift of step(); run() cuts all of a step at `pairs`. Results do not depend on
  /// the cuts; by default they move until the threads finish together (load_balance.hpp).
  /// Empty vectors: back to that.
  void fix_share_cuts(std::vector<double> pairs, std::vector<double> particles) {
    pair_balance_.set_fractions(std::move(pairs), true);
    particle_balance_.set_fractions(std::move(particles), true);
  }

  /// `steps` steps, as many step() calls would make them (bit for bit), with the threads
  /// kept in one parallel region from one neighbour rebuild to the next.
  void run(std::int64_t steps) {
    run(steps, [] {});
  }

  /// `steps` steps, each as `before_walls_move(); step();` would make it on an initialised
  /// World (run initialises one first), bit for bit:
  /// `before_walls_move` may set the walls' velocities from what they received in the last
  /// step (a servo, say). It runs on one thread inside the region, between the others' drift
  /// and their next reading of the walls, so it may read and write the walls (and read this
  /// World's clock and settings) but not the particles, and must not throw.
  template <class BeforeWallsMove>
  void run(std::int64_t steps, BeforeWallsMove&& before_walls_move) {
    run_growing(steps, 1.0, before_walls_move);
  }

  /// As run(steps, before_walls_move), each step as `scale_radii(growth); before_walls_move();
  /// step();` would make it, bit for bit: radius expansion inside the region, each thread
  /// scaling its own particles before their kick.
  template <class BeforeWallsMove>
  void run_growing(std::int64_t steps, double growth, BeforeWallsMove&& before_walls_move) {
    check_growth(growth, "run_growing");
    if (steps <= 0) return;
    if (!initialised_) initialise();
    while (steps > 0) {
      const RegionEnd end = run_between_rebuilds(steps, growth, before_walls_move);
      steps -= end.steps_done;
      if (end.stale) {
        complete_step(true);
        --steps;
      }
    }
  }

  // ---- checkpoints -------------------------------------------------------------------------

  /// The whole state as bytes: particles, walls, neighbour list with its springs, wall
  /// contacts, pair constants, clock and counters. restore_state() on a World of the same
  /// Model with as many materials continues bit for bit as this one would have.
  [[nodiscard]] std::string save_state() const { return save_state_of(*this); }

  /// Replaces this world's state by a saved one; throws StateError if the bytes are not a
  /// state of this Model.
  void restore_state(std::string_view bytes) { restore_state_of(*this, bytes); }

  /// The walk save_state and restore_state share (see state_archive.hpp); public so that a
  /// protocol holding a World can put both in one archive.
  template <class Archive>
  void serialize(Archive& a);

  // ---- state -------------------------------------------------------------------------------

  [[nodiscard]] std::size_t size() const noexcept { return store_.size(); }
  [[nodiscard]] Store& particles() noexcept { return store_; }
  [[nodiscard]] const Store& particles() const noexcept { return store_; }
  [[nodiscard]] std::vector<Wall>& walls() noexcept { return walls_; }
  [[nodiscard]] const std::vector<Wall>& walls() const noexcept { return walls_; }
  [[nodiscard]] const NeighbourList& neighbours() const noexcept { return neighbours_; }
  [[nodiscard]] std::span<const WallContact> wall_contacts() const noexcept { return wall_contacts_; }
  [[nodiscard]] const Model& model() const noexcept { return model_; }
  [[nodiscard]] const PairTable& pair_table() const noexcept { return table_; }
  [[nodiscard]] const std::vector<ElasticMaterial>& materials() const noexcept { return materials_; }
  [[nodiscard]] double time() const noexcept { return time_; }
  [[nodiscard]] std::int64_t steps() const noexcept { return steps_; }
  [[nodiscard]] double time_step() const noexcept { return dt_; }
  [[nodiscard]] double skin() const noexcept { return skin_; }
  [[nodiscard]] std::array<double, 2> gravity() const noexcept { return gravity_; }
  [[nodiscard]] const WorldStatistics& statistics() const noexcept { return stats_; }
  /// Work the moving walls have done on the particles since the start, J (the walls' contact
  /// forces at the end of each step times their displacement in it).
  [[nodiscard]] double wall_work() const noexcept { return wall_work_; }
  [[nodiscard]] MassModel mass_model() const noexcept { return mass_model_; }
  /// Current index of the particle with this tag.
  [[nodiscard]] std::int32_t index_of_tag(std::int32_t tag) const noexcept {
    return index_of_tag_[static_cast<std::size_t>(tag)];
  }

  /// Bytes of the state: particles, neighbour list with its springs, per-pair results.
  [[nodiscard]] std::size_t bytes() const noexcept {
    return store_.bytes() + neighbours_.bytes() + pair_fx_.bytes() + pair_fy_.bytes() + pair_ti_.bytes() +
           pair_tj_.bytes() + index_of_tag_.capacity() * sizeof(std::int32_t);
  }

  /// Everything the world holds now: bytes() and the rest (wall candidates and contacts, and
  /// inside a rebuild the buffers that carry the springs across it, which the rebuild frees
  /// when it is done, as it does its cell list).
  [[nodiscard]] std::size_t footprint_bytes() const noexcept {
    std::size_t b = bytes() + neighbours_.scratch_bytes() + capacity_bytes(wall_candidate_particles_) +
                    capacity_bytes(wall_candidate_offsets_) + capacity_bytes(wall_candidates_) +
                    capacity_bytes(wall_contacts_) + capacity_bytes(previous_wall_contacts_) + capacity_bytes(claimed_);
    for (const auto& s : wall_scratch_) {
      b += capacity_bytes(s.found);
      for (const WallStep& w : s.steps)
        b += capacity_bytes(w.contacts) + capacity_bytes(w.forces) + capacity_bytes(w.claimed);
    }
    return b;
  }

  /// The largest footprint_bytes() yet: the most a rebuild held (its list built, with the
  /// springs carried across it, each thread's new pairs and the cells), or the state after.
  [[nodiscard]] std::size_t peak_footprint_bytes() const noexcept {
    return std::max(peak_footprint_, footprint_bytes());
  }

  /// The energies of the current state (what the energy audit reads every hundred steps). The
  /// sums go over fixed blocks of particles and of pairs, on every thread, each block's from
  /// zero in order and the blocks' then in order: the same bits on any thread count.
  [[nodiscard]] EnergyReport energy() const;

  /// The largest overlap as a fraction of the smaller radius of its contact (0 if none
  /// touches): deepest_contact()'s, in one vector loop over the pairs on every thread (what the
  /// health check reads every hundred steps).
  [[nodiscard]] double max_overlap_ratio() const;

  /// The critical step of the current contacts (all modes), s: what the stiffness monitor
  /// compares the time step with. Infinity when nothing touches. The pairs go in one loop on
  /// every thread (min reductions: the same bits on any thread count).
  [[nodiscard]] ModeSteps current_mode_steps() const;

  /// The critical step expected when the stiffest contact carries `force` N: every pair of
  /// particle materials and radii present (smallest and largest of each material) and every
  /// particle material against every wall material, in all modes.
  [[nodiscard]] ModeSteps mode_steps_at_force(double force) const;

  /// The largest contact force to expect, N, when the scene does not state one: the larger of
  /// a head-on impact at the fastest relative speed (fastest particle or wall, or a free fall
  /// across the scene's height under gravity) and three times the weight of the particles
  /// spread over the columns of particles that carry it.
  [[nodiscard]] double estimated_working_force() const;

  /// The Rayleigh time step of the smallest particle of each material (the smallest of them).
  [[nodiscard]] double rayleigh_step() const;

  /// Throws InstabilityError naming the step and the particle when a position or velocity is
  /// not finite or an overlap exceeds `max_overlap_fraction` of the smaller radius; returns the
  /// largest overlap over its smaller radius (what max_overlap_ratio() gives) when it passes.
  double check_health(double max_overlap_fraction = 0.5) const;

  /// A touching contact of the current state, as the diagnostics see it.
  struct TouchingContact {
    PairParams params;
    double overlap, r_eff, r_min, spring_t, spring_r;
    ContactBody body_i, body_j;  ///< body_j is empty (a wall) for wall contacts
    std::int32_t wall;           ///< the wall's index, or -1 for a pair of particles
    std::size_t i, j;            ///< the particles' indices (j = i for a wall contact)
  };

  /// The critical steps of one touching contact's modes (what current_mode_steps() takes the
  /// smallest of).
  [[nodiscard]] ModeSteps modes_of(const TouchingContact& c) const;

  /// The touching contact with the largest overlap over its smaller radius, if any touches.
  [[nodiscard]] std::optional<TouchingContact> deepest_contact() const;

  /// Calls f(TouchingContact) for every touching pair and wall contact of the current state.
  template <class F>
  void for_each_contact(F&& f) const;

  /// Every touching contact with the forces of the last force pass, ordered by (i, j, x, y)
  /// whatever the particles' order and the thread count (ContactRecord). Throws
  /// std::logic_error before the first force pass and after refresh_neighbours(), whose
  /// list the forces do not belong to until the next step.
  [[nodiscard]] std::vector<ContactRecord> contacts() const;

  // Accumulation in kernels of tests and benchmarks.
  [[nodiscard]] PairKernelParticles kernel_particles() const noexcept {
    PairKernelParticles p{};
    p.x = store_.template data<field::X>();
    p.y = store_.template data<field::Y>();
    p.vx = store_.template data<field::VX>();
    p.vy = store_.template data<field::VY>();
    p.radius = store_.template data<field::Radius>();
    p.material = store_.template data<field::Material>();
    p.mass_coefficient = mass_coefficients_.data();
    p.mass_cubic_weight = cubic_weight(mass_model_);
    p.inertia_factor = inertia_factor(mass_model_);
    p.uniform_material = uniform_material_;
    p.omega = nullptr;
    if constexpr (Model::needs_rotation) p.omega = store_.template data<field::Omega>();
    return p;
  }

  /// The particles' masses and moments of inertia, from their radii and materials.
  [[nodiscard]] ParticleMasses particle_masses() const noexcept {
    return {store_.template data<field::Radius>(),
            store_.template data<field::Material>(),
            mass_coefficients_.data(),
            cubic_weight(mass_model_),
            inertia_factor(mass_model_),
            uniform_material_ >= 0 ? mass_coefficients_[static_cast<std::size_t>(uniform_material_)] : 0.0};
  }

 private:
  // The per-thread scratch of the parallel stepper (parallel/thread_scratch.hpp).
  using ParticleWallForce = detail::ParticleWallForce;
  using FoundContact = detail::FoundContact;
  using WallStep = detail::WallStep;
  using WallScratch = detail::WallScratch;
  using WallPhase = detail::WallPhase;
  using WallForceCursor = detail::WallForceCursor;
  using SpringSource = detail::SpringSource;
  using DriftSlot = detail::DriftSlot;
  using RegionEnd = detail::RegionEnd;
  using ThreadBoundary = detail::ThreadBoundary;

  template <class F>
  void set(std::size_t k, typename F::type v) {
    store_.template data<F>()[k] = v;
  }

  void set_mass_coefficients() {
    mass_coefficients_.clear();
    for (const auto& m : materials_) mass_coefficients_.push_back(mass_coefficient(mass_model_, m.density));
  }

  [[nodiscard]] double default_skin() const {
    const auto* r = store_.template data<field::Radius>();
    double mean = 0.0;
    for (std::size_t k = 0; k < size(); ++k) mean += 2.0 * r[k];
    return size() > 0 ? 0.2 * mean / static_cast<double>(size()) : 1.0;
  }

  // Each group below is defined in the file its heading names; the comments there say why.

  // ---- diagnostics: the contacts seen whole (world/diagnostics.hpp) ------------------------
  [[nodiscard]] static double friction_stiffness(const PairParams& p, double s);
  [[nodiscard]] static double rolling_stiffness(const PairParams& p, double s, double r_eff);
  [[nodiscard]] ModeSteps modes_of(const PairParams& p, double s, double r_eff, const ContactBody& bi,
                                   const ContactBody& bj) const;
  [[nodiscard]] TouchingContact pair_contact(std::size_t k, std::size_t i, std::size_t j, double overlap) const;
  [[nodiscard]] TouchingContact wall_contact(const WallContact& c, std::size_t i, const SegmentContact& g) const;
  template <class Pair>
  void for_each_touching_pair(IndexRange pairs, Pair&& pair) const;
  template <class WallTouch>
  void for_each_touching_wall(WallTouch&& wall) const;
  INTERPHASE_ALWAYS_INLINE static double pair_overlap(const double* x, const double* y, const double* r, std::size_t i,
                                                      std::size_t j) noexcept;
  [[nodiscard]] PairParams wall_pair_params(const WallContact& c, std::size_t i) const noexcept;
  [[nodiscard]] ContactBody body_of(std::size_t k, double lever) const;
  [[nodiscard]] EnergyReport particle_energy(IndexRange share) const;
  [[nodiscard]] EnergyReport pair_energy(IndexRange pairs) const;
  static void add_elastic_energy(EnergyReport& e, const PairParams& p, double overlap, double r_eff, double spring_t);
  INTERPHASE_ALWAYS_INLINE std::uint64_t overlap_ratio_bits(IndexRange pairs) const noexcept;

  // ---- integration: kicks, drift, growth, the walls' motion, the clock (world/integration.hpp)
  /// The arrays a kick reads and writes.
  struct KickArrays {
    double* vx;
    double* vy;
    double* omega;  ///< null without rotation
    double* fx;     ///< written only to restart the sums (kick_and_drift)
    double* fy;
    double* torque;  ///< null without rotation
  };
  [[nodiscard]] KickArrays kick_arrays() noexcept;
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE static void kick(const KickArrays& a, const Masses& masses, std::size_t k,
                                            double h) noexcept;
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE void kick(IndexRange share, const Masses& masses, double h);
  template <bool RestartForces, class Masses>
  INTERPHASE_ALWAYS_INLINE std::uint64_t kick_and_drift(IndexRange share, const Masses& masses, double h, double dt);
  std::uint64_t kick_and_drift(IndexRange share, const ParticleMasses& masses, double h, double dt);
  static void check_growth(double factor, const char* caller);
  double scale_radii_of(IndexRange share, double factor) noexcept;
  [[nodiscard]] double drift_of(std::uint64_t squared_bits) const noexcept;
  [[nodiscard]] double reference_rounding() const noexcept;
  double move_walls() noexcept;
  [[nodiscard]] bool needs_rebuild(double particle_drift, double wall_drift, double growth) const noexcept;
  void finish_step() noexcept;

  // ---- the neighbour rebuild (world/neighbour_rebuild.hpp) ----------------------------------
  void rebuild(bool count);
  void rebuild_lists(bool count);
  void size_pair_results();
  void build_wall_candidates(const CellList& cells, double r_max);

  // ---- wall contacts (world/wall_contacts.hpp) ---------------------------------------------
  static std::size_t owner_segment(const Wall& w, std::int32_t feature) noexcept;
  static bool wall_feature_contact(const Wall& w, std::int32_t feature, double x, double y, double r,
                                   SegmentContact& g) noexcept;
  void begin_wall_contacts();
  void begin_wall_sums();
  void order_previous_wall_contacts();
  void join_wall_contacts(int threads);
  void append_wall_contacts(std::vector<WallContact>& into, int threads, int slot) const;
  void add_to_walls(const WallStep& local);
  void wall_contacts_of(std::size_t q, WallStep& local, std::vector<FoundContact>& found, SpringSource previous);

  // ---- forces: pair blocks and the particles' sums (world/forces.hpp) -----------------------
  /// What the force phases read: fixed from one neighbour rebuild to the next.
  struct ForcePass {
    std::size_t particles, pairs;
    PairKernelParticles kernel_particles;
    PairKernelPairs kernel_pairs;
    PairKernelResults<kernel_real> out;
    ParticleMasses masses;
    bool walls;
    /// Whether the phases run on more than one thread: forking costs more than it saves below
    /// parallel_threshold.
    [[nodiscard]] bool parallel() const noexcept { return std::max(particles, pairs) >= parallel_threshold; }
  };
  /// Per-pair work goes in blocks whose boundaries do not depend on the thread count, so the
  /// vector body and scalar tail see the same pairs and results are bit-identical.
  static constexpr std::size_t pair_block = 256;
  ForcePass force_pass();
  [[nodiscard]] std::size_t pair_blocks_begin(const ForcePass& f, std::size_t a) const noexcept;
  INTERPHASE_ALWAYS_INLINE void add_pair_forces(const ForcePass& f, IndexRange mine, std::size_t begin,
                                                std::size_t end);
  INTERPHASE_ALWAYS_INLINE void sum_forces(IndexRange share, const ParticleMasses& masses, int scratches);
  INTERPHASE_ALWAYS_INLINE void sum_forces_of(std::size_t a, const ParticleMasses& masses,
                                              WallForceCursor& wall_forces);
  INTERPHASE_ALWAYS_INLINE static void add_wall_force(const ParticleWallForce& f, double& fx, double& fy,
                                                      double& torque) noexcept;
  void finish_scattered_forces(IndexRange mine, std::span<const ParticleWallForce> walls);

  // ---- the parallel regions (parallel/forks.hpp) and what each thread does in them
  // (parallel/phases.hpp), with the per-thread scratch of parallel/thread_scratch.hpp ---------
  int ready_threads();
  double kick_and_drift(double h, double dt);
  void compute_forces(double half_kick = 0.0);
  void complete_step(bool stale);
  template <class BeforeWallsMove>
  RegionEnd run_between_rebuilds(std::int64_t steps, double growth, BeforeWallsMove& before_walls_move);
  INTERPHASE_ALWAYS_INLINE std::size_t pair_phase(const ForcePass& f, int thread, IndexRange pair_share,
                                                  WallPhase phase = {}, bool scatter = false,
                                                  double* turn_waited = nullptr);
  INTERPHASE_ALWAYS_INLINE void sum_phase(const ForcePass& f, int thread, double half_kick);
  WallStep& wall_contacts_of(int thread, IndexRange share, WallPhase phase);
  SpringSource springs_of(std::size_t k, int thread, WallPhase phase) noexcept;
  double take_wall_turn(int thread, const WallStep& walls);
  void join_region_wall_contacts(int slot, bool stale);
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE void begin_step_of(IndexRange share, const Masses& masses, double growth, DriftSlot& slot);
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE void kick_and_begin_next(IndexRange share, const Masses& masses, double next_growth,
                                                    DriftSlot& slot);
  void find_boundary(IndexRange mine, IndexRange computed, ThreadBoundary& out) const;
  double end_step_of(const ForcePass& f, int thread, IndexRange mine, int wall_slot, const ThreadBoundary& boundary,
                     double next_growth, DriftSlot& slot);

  Model model_;
  std::vector<ElasticMaterial> materials_;
  PairTable table_;
  MassModel mass_model_;
  std::vector<double> mass_coefficients_;  ///< per material (kernels/mass_model.hpp)
  double reference_rounding_ = 0.0;        ///< see reference_rounding()
  Store store_;
  std::vector<std::int32_t> index_of_tag_;
  std::int32_t uniform_material_ = -1;  ///< the material all particles share, or -1
  std::vector<Wall> walls_;
  std::vector<std::array<double, 2>> wall_ref_;
  NeighbourList neighbours_;
  AlignedVector<kernel_real> pair_fx_, pair_fy_, pair_ti_, pair_tj_;  ///< per-pair results
  /// The particles within reach of a wall segment (indices, ascending), and for the q-th of
  /// them its candidate segments (wall, segment) [offsets[q], offsets[q + 1]).
  std::vector<std::int32_t> wall_candidate_particles_;
  std::vector<std::int32_t> wall_candidate_offsets_;
  std::vector<std::array<std::int32_t, 2>> wall_candidates_;
  std::vector<WallContact> wall_contacts_, previous_wall_contacts_;
  std::vector<char> claimed_;              ///< previous contacts whose springs were taken
  std::vector<WallScratch> wall_scratch_;  ///< one per thread
  TeamSync wall_turns_;                    ///< run()'s region: the threads' turns at the walls' sums
  std::vector<std::array<double, 2>> centroids_;
  std::array<double, 2> gravity_{0.0, 0.0};
  double dt_ = 1e-6;
  double skin_ = 0.0;
  double growth_since_rebuild_ = 0.0;
  int reorder_every_ = 20;
  double time_ = 0.0;
  double wall_work_ = 0.0;
  std::int64_t steps_ = 0;
  bool initialised_ = false;
  bool pair_results_current_ = false;  ///< pair_fx_ ... belong to the current list (contacts())
  WorldStatistics stats_;
  /// Where the threads' shares are cut: in step(), for the pairs and walls, and for the
  /// particles' sums, kicks and drift (pair_phase, sum_phase); in run(), the first for all of a
  /// step (run_between_rebuilds).
  LoadBalance pair_balance_, particle_balance_;
  int team_ = 1;  ///< threads the last force phases ran on
  std::vector<DriftSlot> drift_slots_;
  TeamSync team_sync_;  ///< run()'s barriers
  /// Each thread's particles that wait for other threads' pairs (end_step_of).
  std::vector<ThreadBoundary> boundary_scratch_;
  std::size_t peak_footprint_ = 0;  ///< see peak_footprint_bytes()
};

}  // namespace interphase

// The rooms of World, one concern each (docs/developer/architecture.md).
#include "parallel/forks.hpp"
#include "parallel/phases.hpp"
#include "world/checkpoint.hpp"
#include "world/diagnostics.hpp"
#include "world/forces.hpp"
#include "world/integration.hpp"
#include "world/neighbour_rebuild.hpp"
#include "world/wall_contacts.hpp"

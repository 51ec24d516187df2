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
#include <vector>

#include "../../kernels/contact_model.hpp"
#include "../../kernels/mass_model.hpp"
#include "../../kernels/pair_kernel.hpp"
#include "../../kernels/pair_params.hpp"
#include "../../kernels/segment_contact.hpp"
#include "../error.hpp"
#include "aligned_vector.hpp"
#include "cell_list.hpp"
#include "load_balance.hpp"
#include "neighbour_list.hpp"
#include "parallel.hpp"
#include "particle_store.hpp"
#include "precision.hpp"
#include "state_archive.hpp"
#include "team_sync.hpp"
#include "time_step.hpp"
#include "wall.hpp"

namespace interphase {

/// Fields every model stores; rotation fields only when the model makes torque.
template <class Model>
using particle_fields_for =
    append_fields_if<Model::needs_rotation,
                     FieldList<field::X, field::Y, field::VX, field::VY, field::FX, field::FY, field::Radius,
                               field::XRef, field::YRef, field::Material, field::Tag, field::Id>,
                     field::Omega, field::Torque, field::Rotation>;

/// Energies of the system, J (for balances and tests).
struct EnergyReport {
  double kinetic_translation = 0.0;
  double kinetic_rotation = 0.0;
  double elastic_normal = 0.0;      ///< exact Hertz energy of the current overlaps
  double elastic_tangential = 0.0;  ///< F_s^2 / (2 k_t) of the tangential springs
  double gravity_potential = 0.0;   ///< -sum m g.x
  [[nodiscard]] double kinetic() const noexcept { return kinetic_translation + kinetic_rotation; }
  [[nodiscard]] double total() const noexcept {
    return kinetic() + elastic_normal + elastic_tangential + gravity_potential;
  }
  EnergyReport& operator+=(const EnergyReport& o) noexcept {
    kinetic_translation += o.kinetic_translation;
    kinetic_rotation += o.kinetic_rotation;
    elastic_normal += o.elastic_normal;
    elastic_tangential += o.elastic_tangential;
    gravity_potential += o.gravity_potential;
    return *this;
  }
};

/// A contact of a particle with one feature of a wall, with its springs. Kept from step to
/// step; a contact that moves onto the neighbouring feature of the same wall keeps its springs.
struct WallContact {
  std::int32_t tag = 0;      ///< particle tag
  std::int32_t wall = 0;
  std::int32_t feature = 0;  ///< see segment_contact.hpp
  double spring_t = 0.0;
  double spring_r = 0.0;
};

struct WorldStatistics {
  std::int64_t neighbour_rebuilds = 0;
  std::int64_t reorders = 0;
};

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
  std::int32_t add_particle(std::int64_t id, double x, double y, double radius, std::int32_t material,
                            double vx = 0.0, double vy = 0.0, double omega = 0.0) {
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
  void serialize(Archive& a) {
    a.expect("model", Model::describe());
    a.expect("precision", std::string(Precision::name));
    a.expect("materials", std::to_string(materials_.size()));
    a.expect("mass model", std::string(mass_model_ == MassModel::sphere ? "sphere" : "disk"));
    a(materials_);
    store_.serialize(a);
    if constexpr (Archive::reading) {
      set_mass_coefficients();
      reference_rounding_ = reference_rounding();
      const auto* mat = store_.template data<field::Material>();
      uniform_material_ = size() > 0 ? mat[0] : -1;
      for (std::size_t k = 1; k < size(); ++k)
        if (mat[k] != uniform_material_) uniform_material_ = -1;
    }
    a(index_of_tag_);
    std::uint64_t walls = walls_.size();
    a(walls);
    if constexpr (Archive::reading) walls_.resize(static_cast<std::size_t>(walls));
    for (auto& w : walls_) w.serialize(a);
    a(wall_ref_);
    neighbours_.serialize(a);
    for (auto* v : {&pair_fx_, &pair_fy_, &pair_ti_, &pair_tj_}) a(*v);
    a(wall_candidate_particles_);
    a(wall_candidate_offsets_);
    a(wall_candidates_);
    a(wall_contacts_);
    for (std::size_t i = 0; i < materials_.size(); ++i)
      for (std::size_t j = i; j < materials_.size(); ++j) {
        PairParams p = table_(i, j);
        a(p);
        if constexpr (Archive::reading) table_.set(i, j, p);
      }
    a(gravity_);
    a(dt_);
    a(skin_);
    a(growth_since_rebuild_);
    a(reorder_every_);
    a(time_);
    a(wall_work_);
    a(steps_);
    a(initialised_);
    a(stats_);
  }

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
    std::size_t b = bytes() + neighbours_.scratch_bytes() +
                    capacity_bytes(wall_candidate_particles_) + capacity_bytes(wall_candidate_offsets_) +
                    capacity_bytes(wall_candidates_) + capacity_bytes(wall_contacts_) +
                    capacity_bytes(previous_wall_contacts_) + capacity_bytes(claimed_);
    for (const auto& s : wall_scratch_) {
      b += capacity_bytes(s.found);
      for (const WallStep& w : s.steps) b += capacity_bytes(w.contacts) + capacity_bytes(w.forces) + capacity_bytes(w.claimed);
    }
    return b;
  }

  /// The largest footprint_bytes() yet: the most a rebuild held (its list built, with the
  /// springs carried across it, each thread's new pairs and the cells), or the state after.
  [[nodiscard]] std::size_t peak_footprint_bytes() const noexcept { return std::max(peak_footprint_, footprint_bytes()); }

  /// The energies of the current state (what the energy audit reads every hundred steps). The
  /// sums go over fixed blocks of particles and of pairs, on every thread, each block's from
  /// zero in order and the blocks' then in order: the same bits on any thread count.
  [[nodiscard]] EnergyReport energy() const {
    constexpr std::size_t block = 1024;
    const std::size_t n = size(), pairs = neighbours_.size();
    const std::size_t particle_blocks = (n + block - 1) / block, pair_blocks = (pairs + block - 1) / block;
    std::vector<EnergyReport> part(particle_blocks + pair_blocks);
    const auto range = [&](std::size_t b, std::size_t end) { return IndexRange{b * block, std::min(end, (b + 1) * block)}; };
#pragma omp parallel for schedule(static) if (std::max(n, pairs) >= parallel_threshold)
    for (std::size_t b = 0; b < part.size(); ++b)
      part[b] = b < particle_blocks ? particle_energy(range(b, n)) : pair_energy(range(b - particle_blocks, pairs));
    EnergyReport e;
    for (const EnergyReport& p : part) e += p;
    for_each_touching_wall([&](const WallContact& c, std::size_t i, const SegmentContact& g) {
      const double radius = store_.template data<field::Radius>()[i];
      add_elastic_energy(e, wall_pair_params(c, i), g.overlap, radius, c.spring_t);
    });
    return e;
  }

  /// The largest overlap as a fraction of the smaller radius of its contact (0 if none
  /// touches): deepest_contact()'s, in one vector loop over the pairs on every thread (what the
  /// health check reads every hundred steps).
  [[nodiscard]] double max_overlap_ratio() const {
    const std::size_t pairs = neighbours_.size();
    std::uint64_t worst = 0;
#pragma omp parallel reduction(max : worst) if (pairs >= parallel_threshold)
    {
      const IndexRange share = thread_share(pairs);
      worst = with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE { return overlap_ratio_bits(share); });
    }
    double deepest = std::bit_cast<double>(worst);
    const auto* r = store_.template data<field::Radius>();
    for_each_touching_wall([&](const WallContact&, std::size_t i, const SegmentContact& g) {
      deepest = std::max(deepest, g.overlap / r[i]);
    });
    return deepest;
  }

  /// The critical step of the current contacts (all modes), s: what the stiffness monitor
  /// compares the time step with. Infinity when nothing touches. The pairs go in one loop on
  /// every thread (min reductions: the same bits on any thread count; one thread took
  /// 690-750 us on the 9,327-grain compare scene of the AVX2 VM).
  [[nodiscard]] ModeSteps current_mode_steps() const {
    const std::size_t pairs = neighbours_.size();
    constexpr double none = std::numeric_limits<double>::infinity();
    double normal = none, tangential = none, rolling = none;
#pragma omp parallel reduction(min : normal, tangential, rolling) if (pairs >= parallel_threshold)
    {
      ModeSteps mine;
      for_each_touching_pair(thread_share(pairs), [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
        mine.take_smaller(modes_of(pair_contact(k, i, j, overlap)));
      });
      normal = mine.normal;
      tangential = mine.tangential;
      rolling = mine.rolling;
    }
    ModeSteps worst{normal, tangential, rolling};
    for_each_touching_wall([&](const WallContact& c, std::size_t i, const SegmentContact& g) {
      worst.take_smaller(modes_of(wall_contact(c, i, g)));
    });
    return worst;
  }

  /// The critical step expected when the stiffest contact carries `force` N: every pair of
  /// particle materials and radii present (smallest and largest of each material) and every
  /// particle material against every wall material, in all modes.
  [[nodiscard]] ModeSteps mode_steps_at_force(double force) const {
    ModeSteps worst;
    const std::size_t nm = materials_.size();
    std::vector<double> rmin(nm, std::numeric_limits<double>::infinity()), rmax(nm, 0.0);
    const auto* r = store_.template data<field::Radius>();
    const auto* mat = store_.template data<field::Material>();
    for (std::size_t k = 0; k < size(); ++k) {
      const auto m = static_cast<std::size_t>(mat[k]);
      rmin[m] = std::min(rmin[m], r[k]);
      rmax[m] = std::max(rmax[m], r[k]);
    }
    auto body = [&](std::size_t m, double radius, double lever) {
      const MassProperties mp = mass_properties(mass_model_, radius, materials_[m].density);
      return ContactBody{1.0 / mp.mass, Model::needs_rotation ? 1.0 / mp.inertia : 0.0, lever};
    };
    auto consider = [&](const PairParams& p, std::size_t ma, double ra, std::size_t mb, double rb, bool wall) {
      const double r_eff = wall ? ra : ra * rb / (ra + rb);
      const double overlap = hertz_overlap_at_force(force, p.e_star, r_eff);
      const ContactBody bi = body(ma, ra, ra - (wall ? overlap : 0.5 * overlap));
      const ContactBody bj = wall ? ContactBody{} : body(mb, rb, rb - 0.5 * overlap);
      worst.take_smaller(modes_of(p, std::sqrt(r_eff * overlap), r_eff, bi, bj));
    };
    for (std::size_t a = 0; a < nm; ++a) {
      if (rmax[a] == 0.0) continue;
      for (std::size_t b = a; b < nm; ++b) {
        if (rmax[b] == 0.0) continue;
        for (const double ra : {rmin[a], rmax[a]})
          for (const double rb : {rmin[b], rmax[b]}) consider(table_(a, b), a, ra, b, rb, false);
      }
      for (const auto& w : walls_)
        for (const auto wm : w.segment_material)
          for (const double ra : {rmin[a], rmax[a]}) consider(table_(a, static_cast<std::size_t>(wm)), a, ra, 0, 0.0, true);
    }
    return worst;
  }

  /// The largest contact force to expect, N, when the scene does not state one: the larger of
  /// a head-on impact at the fastest relative speed (fastest particle or wall, or a free fall
  /// across the scene's height under gravity) and three times the weight of the particles
  /// spread over the columns of particles that carry it.
  [[nodiscard]] double estimated_working_force() const {
    const auto* x = store_.template data<field::X>();
    const auto* y = store_.template data<field::Y>();
    const auto* vx = store_.template data<field::VX>();
    const auto* vy = store_.template data<field::VY>();
    const auto* r = store_.template data<field::Radius>();
    const ParticleMasses masses = particle_masses();
    double speed = 0.0, weight = 0.0, mean_d = 0.0, mmin = std::numeric_limits<double>::infinity();
    double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
    const double g = std::hypot(gravity_[0], gravity_[1]);
    for (std::size_t k = 0; k < size(); ++k) {
      double v = std::hypot(vx[k], vy[k]);
      if constexpr (Model::needs_rotation) v += std::abs(store_.template data<field::Omega>()[k]) * r[k];
      speed = std::max(speed, v);
      const double m = masses.mass(k);
      weight += g * m;
      mean_d += 2.0 * r[k];
      mmin = std::min(mmin, m);
      x0 = std::min(x0, x[k] - r[k]);
      x1 = std::max(x1, x[k] + r[k]);
      y0 = std::min(y0, y[k] - r[k]);
      y1 = std::max(y1, y[k] + r[k]);
    }
    if (size() == 0) return 0.0;
    mean_d /= static_cast<double>(size());
    for (const auto& w : walls_) {
      speed = std::max(speed, 2.0 * std::hypot(w.vx, w.vy));
      for (std::size_t p = 0; p < w.points(); ++p) {
        x0 = std::min(x0, w.x[p]);
        x1 = std::max(x1, w.x[p]);
        y0 = std::min(y0, w.y[p]);
        y1 = std::max(y1, w.y[p]);
      }
    }
    double height = 0.0, width = x1 - x0;
    if (g > 0.0) {
      // Extent along gravity and across it.
      const double ux = gravity_[0] / g, uy = gravity_[1] / g;
      height = std::abs(ux * (x1 - x0)) + std::abs(uy * (y1 - y0));
      width = std::abs(uy * (x1 - x0)) + std::abs(ux * (y1 - y0));
      speed = std::max(speed, std::sqrt(2.0 * g * height));
    }
    double e_max = 0.0, r_max = 0.0;
    for (const auto& p : table_.entries()) e_max = std::max(e_max, p.e_star);
    for (std::size_t k = 0; k < size(); ++k) r_max = std::max(r_max, r[k]);
    const double m_eff = 0.5 * mmin;
    const double r_eff = r_max;
    const double impact_overlap = hertz_impact_overlap(speed, m_eff, e_max, r_eff);
    const double impact = 4.0 / 3.0 * e_max * std::sqrt(r_eff) * std::pow(impact_overlap, 1.5);
    const double columns = std::max(1.0, width / std::max(mean_d, 1e-300));
    return std::max(impact, 3.0 * weight / columns);
  }

  /// The Rayleigh time step of the smallest particle of each material (the smallest of them).
  [[nodiscard]] double rayleigh_step() const {
    double dt = std::numeric_limits<double>::infinity();
    const auto* r = store_.template data<field::Radius>();
    const auto* mat = store_.template data<field::Material>();
    for (std::size_t k = 0; k < size(); ++k) {
      const auto& m = materials_[static_cast<std::size_t>(mat[k])];
      dt = std::min(dt, rayleigh_time_step(r[k], m.density, m.shear_modulus, m.poisson));
    }
    return dt;
  }

  /// Throws InstabilityError naming the step and the particle when a position or velocity is
  /// not finite or an overlap exceeds `max_overlap_fraction` of the smaller radius; returns the
  /// largest overlap over its smaller radius (what max_overlap_ratio() gives) when it passes.
  double check_health(double max_overlap_fraction = 0.5) const {
    const auto* x = store_.template data<field::X>();
    const auto* y = store_.template data<field::Y>();
    const auto* vx = store_.template data<field::VX>();
    const auto* vy = store_.template data<field::VY>();
    const auto* id = store_.template data<field::Id>();
    for (std::size_t k = 0; k < size(); ++k) {
      if (!std::isfinite(x[k]) || !std::isfinite(y[k]) || !std::isfinite(vx[k]) || !std::isfinite(vy[k])) {
        std::ostringstream s;
        s << "step " << steps_ << ": particle " << id[k] << " has a non-finite position or velocity; "
          << "the time step " << dt_ << " s is likely above the critical step (" << current_mode_steps().critical()
          << " s for the current contacts): lower time.safety or set a smaller time.dt";
        throw InstabilityError(s.str());
      }
    }
    const double worst = max_overlap_ratio();
    if (worst > max_overlap_fraction) {
      const auto deepest = deepest_contact();
      const auto* r = store_.template data<field::Radius>();
      std::ostringstream s;
      s << "step " << steps_ << ": an overlap reached " << worst << " of the smaller radius of its contact (limit "
        << max_overlap_fraction << "): particle " << id[deepest->i] << " (r = " << r[deepest->i] << " m at " << x[deepest->i] << ", "
        << y[deepest->i] << ")";
      if (deepest->wall >= 0)
        s << " against wall " << deepest->wall << " (" << walls_[static_cast<std::size_t>(deepest->wall)].name << ")";
      else
        s << " and particle " << id[deepest->j] << " (r = " << r[deepest->j] << " m)";
      s << "; the critical step of the current contacts is " << current_mode_steps().critical() << " s against dt = " << dt_
        << " s: lower time.safety or dt if that is close, else the load crushes the grains (softer than the forces on them)";
      throw InstabilityError(s.str());
    }
    return worst;
  }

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
  [[nodiscard]] ModeSteps modes_of(const TouchingContact& c) const {
    return modes_of(c.params, std::sqrt(c.r_eff * c.overlap), c.r_eff, c.body_i, c.body_j);
  }

  /// The touching contact with the largest overlap over its smaller radius, if any touches.
  [[nodiscard]] std::optional<TouchingContact> deepest_contact() const {
    std::optional<TouchingContact> deepest;
    for_each_contact([&](const TouchingContact& c) {
      if (!deepest || c.overlap / c.r_min > deepest->overlap / deepest->r_min) deepest = c;
    });
    return deepest;
  }

  /// Calls f(TouchingContact) for every touching pair and wall contact of the current state.
  template <class F>
  void for_each_contact(F&& f) const {
    for_each_touching_pair({0, neighbours_.size()}, [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
      f(pair_contact(k, i, j, overlap));
    });
    for_each_touching_wall([&](const WallContact& c, std::size_t i, const SegmentContact& g) { f(wall_contact(c, i, g)); });
  }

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
    return {store_.template data<field::Radius>(), store_.template data<field::Material>(), mass_coefficients_.data(),
            cubic_weight(mass_model_), inertia_factor(mass_model_),
            uniform_material_ >= 0 ? mass_coefficients_[static_cast<std::size_t>(uniform_material_)] : 0.0};
  }

 private:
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

  [[nodiscard]] static double friction_stiffness(const PairParams& p, double s) {
    if constexpr (Model::has_friction) return Model::tangential_slot::stiffness(p, s);
    return 0.0;
  }
  [[nodiscard]] static double rolling_stiffness(const PairParams& p, double s, double r_eff) {
    if constexpr (Model::has_rolling)
      return Model::rolling_slot::stiffness(p, Model::normal_slot::stiffness(p, s), r_eff);
    return 0.0;
  }

  /// The critical steps of one contact's modes at s = sqrt(R* d), with the dashpots the
  /// model gives them (the same coefficients the kernels use).
  [[nodiscard]] ModeSteps modes_of(const PairParams& p, double s, double r_eff, const ContactBody& bi,
                                   const ContactBody& bj) const {
    const double k_n = Model::normal_slot::stiffness(p, s);
    const double k_t = friction_stiffness(p, s);
    const double k_r = rolling_stiffness(p, s, r_eff);
    ModeDashpots c;
    if constexpr (Model::has_damping) {
      const double m_eff = 1.0 / (bi.inv_mass + bj.inv_mass);
      c.normal = model_.damping.normal(m_eff, k_n);
      if constexpr (Model::has_friction) c.tangential = model_.damping.tangential(m_eff, k_t);
      if constexpr (Model::has_rolling) {
        // I_r as the kernels form it (Ai et al. 2011, Eq. 15); a wall adds no inertia.
        auto about_contact = [](const ContactBody& b) {
          return b.inv_inertia > 0.0 ? 1.0 / b.inv_inertia + b.lever * b.lever / b.inv_mass : 0.0;
        };
        const double ii = about_contact(bi), ij = about_contact(bj);
        const double i_roll = ij > 0.0 ? ii * ij / (ii + ij) : ii;
        c.rolling = 2.0 * model_.damping.ratio_tangential * std::sqrt(i_roll * k_r);
      }
    }
    return contact_mode_steps(k_n, k_t, k_r, bi, bj, c);
  }

  /// Listed pair k of particles i and j, overlapping by `overlap` > 0, whole.
  [[nodiscard]] TouchingContact pair_contact(std::size_t k, std::size_t i, std::size_t j, double overlap) const {
    const auto* r = store_.template data<field::Radius>();
    const auto* mat = store_.template data<field::Material>();
    return {table_(static_cast<std::size_t>(mat[i]), static_cast<std::size_t>(mat[j])),
            overlap,
            r[i] * r[j] / (r[i] + r[j]),
            std::min(r[i], r[j]),
            Model::has_friction ? neighbours_.spring_t()[k] : 0.0,
            Model::has_rolling ? neighbours_.spring_r()[k] : 0.0,
            body_of(i, r[i] - 0.5 * overlap),
            body_of(j, r[j] - 0.5 * overlap),
            -1,
            i,
            j};
  }

  /// Wall contact c of particle i, touching as g says, whole.
  [[nodiscard]] TouchingContact wall_contact(const WallContact& c, std::size_t i, const SegmentContact& g) const {
    const double radius = store_.template data<field::Radius>()[i];
    return {wall_pair_params(c, i), g.overlap, radius, radius, c.spring_t, c.spring_r, body_of(i, radius - g.overlap),
            ContactBody{}, c.wall, i, i};
  }

  /// pair(k, i, j, overlap) for every listed pair k in `pairs` whose particles i and j touch
  /// (overlap > 0), in order, nothing built for them.
  template <class Pair>
  void for_each_touching_pair(IndexRange pairs, Pair&& pair) const {
    const auto* x = store_.template data<field::X>();
    const auto* y = store_.template data<field::Y>();
    const auto* r = store_.template data<field::Radius>();
    const std::int32_t* pi = neighbours_.i();
    const std::int32_t* pj = neighbours_.j();
    for (std::size_t k = pairs.begin; k < pairs.end; ++k) {
      const auto i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
      const double overlap = pair_overlap(x, y, r, i, j);
      if (overlap > 0.0) pair(k, i, j, overlap);
    }
  }

  /// wall(c, i, g) for every wall contact c whose feature touches its particle i (g: where
  /// and how deep), nothing built for them.
  template <class WallTouch>
  void for_each_touching_wall(WallTouch&& wall) const {
    const auto* x = store_.template data<field::X>();
    const auto* y = store_.template data<field::Y>();
    const auto* r = store_.template data<field::Radius>();
    for (const auto& c : wall_contacts_) {
      const auto i = static_cast<std::size_t>(index_of_tag(c.tag));
      SegmentContact g;
      if (wall_feature_contact(walls_[static_cast<std::size_t>(c.wall)], c.feature, x[i], y[i], r[i], g)) wall(c, i, g);
    }
  }

  /// How far particles i and j overlap (negative: the gap between them).
  INTERPHASE_ALWAYS_INLINE static double pair_overlap(const double* x, const double* y, const double* r, std::size_t i,
                                                      std::size_t j) noexcept {
    const double dx = x[j] - x[i], dy = y[j] - y[i];
    return r[i] + r[j] - std::sqrt(dx * dx + dy * dy);
  }

  /// The constants of wall contact `c` of particle `i`: its material against the touched
  /// segment's.
  [[nodiscard]] PairParams wall_pair_params(const WallContact& c, std::size_t i) const noexcept {
    const Wall& w = walls_[static_cast<std::size_t>(c.wall)];
    return table_(static_cast<std::size_t>(store_.template data<field::Material>()[i]),
                  static_cast<std::size_t>(w.segment_material[owner_segment(w, c.feature)]));
  }

  [[nodiscard]] ContactBody body_of(std::size_t k, double lever) const {
    ContactBody b;
    const ParticleMasses masses = particle_masses();
    b.inv_mass = 1.0 / masses.mass(k);
    if constexpr (Model::needs_rotation) b.inv_inertia = 1.0 / masses.inertia(k);
    b.lever = lever;
    return b;
  }

  /// The segment that owns a feature (a vertex belongs to the segment it starts, the last
  /// vertex to the last segment), whose material and force bin it uses.
  static std::size_t owner_segment(const Wall& w, std::int32_t feature) noexcept {
    const auto f = static_cast<std::size_t>(feature);
    return std::min(f / 2, w.segments() - 1);
  }

  static bool wall_feature_contact(const Wall& w, std::int32_t feature, double x, double y, double r,
                                   SegmentContact& g) noexcept {
    const auto f = static_cast<std::size_t>(feature);
    if (f % 2 == 1) {
      const std::size_t s = f / 2;
      const double t = segment_parameter(w.x[s], w.y[s], w.x[s + 1], w.y[s + 1], x, y);
      g = point_contact(w.x[s] + t * (w.x[s + 1] - w.x[s]), w.y[s] + t * (w.y[s + 1] - w.y[s]), x, y, r);
    } else {
      g = point_contact(w.x[f / 2], w.y[f / 2], x, y, r);
    }
    return g.touching;
  }

  // ---- integration ---------------------------------------------------------------------------

  /// The first half of a velocity-Verlet step in one pass over the particles: half kick
  /// (v += h F / m, omega += h T / I) and drift by `dt` (x += dt v, rotation += dt omega).
  /// Returns the largest distance any particle may now lie from where it was at the last
  /// neighbour rebuild. (The second half kick ends the sum phase, sum_phase.)
  double kick_and_drift(double h, double dt) {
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

  /// kick_and_drift of particles [begin, end) with the instruction set and the mass model
  /// chosen at run time; the bits of the largest squared drift (see the loop below).
  std::uint64_t kick_and_drift(IndexRange share, const ParticleMasses& masses, double h, double dt) {
    return with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
      return masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE { return kick_and_drift<false>(share, m, h, dt); });
    });
  }

  static void check_growth(double factor, const char* caller) {
    if (!(factor > 0.0)) throw std::invalid_argument(std::string("World::") + caller + ": factor must be positive");
  }

  /// Scales the radii of `share` by `factor`; returns the largest growth of a radius (the
  /// largest over several shares is that over their union, bit for bit).
  double scale_radii_of(IndexRange share, double factor) noexcept {
    double* r = store_.template data<field::Radius>();
    double grown = 0.0;
    for (std::size_t k = share.begin; k < share.end; ++k) {
      grown = std::max(grown, std::abs(factor - 1.0) * r[k]);
      r[k] *= factor;
    }
    return grown;
  }

  /// Kinetic energies and gravity's potential of particles `share` (energy()).
  [[nodiscard]] EnergyReport particle_energy(IndexRange share) const {
    EnergyReport e;
    const auto* x = store_.template data<field::X>();
    const auto* y = store_.template data<field::Y>();
    const auto* vx = store_.template data<field::VX>();
    const auto* vy = store_.template data<field::VY>();
    const ParticleMasses masses = particle_masses();
    for (std::size_t k = share.begin; k < share.end; ++k) {
      const double m = masses.mass(k);
      e.kinetic_translation += 0.5 * m * (vx[k] * vx[k] + vy[k] * vy[k]);
      e.gravity_potential -= m * (gravity_[0] * x[k] + gravity_[1] * y[k]);
      if constexpr (Model::needs_rotation) {
        const double w = store_.template data<field::Omega>()[k];
        e.kinetic_rotation += 0.5 * w * w * masses.inertia(k);
      }
    }
    return e;
  }

  /// Elastic energies of the touching pairs among listed pairs `pairs` (energy()).
  [[nodiscard]] EnergyReport pair_energy(IndexRange pairs) const {
    EnergyReport e;
    const auto* r = store_.template data<field::Radius>();
    const auto* mat = store_.template data<field::Material>();
    for_each_touching_pair(pairs, [&](std::size_t k, std::size_t i, std::size_t j, double overlap) {
      add_elastic_energy(e, table_(static_cast<std::size_t>(mat[i]), static_cast<std::size_t>(mat[j])), overlap,
                         r[i] * r[j] / (r[i] + r[j]), Model::has_friction ? neighbours_.spring_t()[k] : 0.0);
    });
    return e;
  }

  /// Adds a contact's elastic energies to `e`: the Hertz energy of its overlap, and
  /// F_s^2 / (2 k_t) of its tangential spring.
  static void add_elastic_energy(EnergyReport& e, const PairParams& p, double overlap, double r_eff, double spring_t) {
    const double s = std::sqrt(r_eff * overlap);
    e.elastic_normal += Model::normal_slot::energy(p, overlap, s);
    if constexpr (Model::has_friction) {
      const double k_t = Model::tangential_slot::stiffness(p, s);
      if (k_t > 0.0) e.elastic_tangential += 0.5 * spring_t * spring_t / k_t;
    }
  }

  /// The bits of the largest overlap over the smaller radius of pairs [begin, end), pairs
  /// apart counting as 0: non-negative doubles order as their bit patterns do, and an integer
  /// max reduction vectorises with every compiler (see kick_and_drift).
  INTERPHASE_ALWAYS_INLINE std::uint64_t overlap_ratio_bits(IndexRange pairs) const noexcept {
    const auto* x = store_.template data<field::X>();
    const auto* y = store_.template data<field::Y>();
    const auto* r = store_.template data<field::Radius>();
    const std::int32_t* pi = neighbours_.i();
    const std::int32_t* pj = neighbours_.j();
    std::uint64_t worst = 0;
#pragma omp simd reduction(max : worst)
    for (std::size_t k = pairs.begin; k < pairs.end; ++k) {
      const auto i = static_cast<std::size_t>(pi[k]), j = static_cast<std::size_t>(pj[k]);
      const double ratio = pair_overlap(x, y, r, i, j) / std::min(r[i], r[j]);
      worst = std::max(worst, std::bit_cast<std::uint64_t>(ratio > 0.0 ? ratio : 0.0));
    }
    return worst;
  }

  /// The largest distance a particle may lie from where it was at the last rebuild, from the
  /// bits of the largest squared distance of the float reference positions.
  [[nodiscard]] double drift_of(std::uint64_t squared_bits) const noexcept {
    return std::sqrt(std::bit_cast<double>(squared_bits)) + reference_rounding_;
  }

  /// The arrays a kick reads and writes.
  struct KickArrays {
    double* vx;
    double* vy;
    double* omega;  ///< null without rotation
    double* fx;  ///< written only to restart the sums (kick_and_drift)
    double* fy;
    double* torque;  ///< null without rotation
  };
  [[nodiscard]] KickArrays kick_arrays() noexcept {
    KickArrays a{store_.template data<field::VX>(), store_.template data<field::VY>(), nullptr,
                 store_.template data<field::FX>(), store_.template data<field::FY>(), nullptr};
    if constexpr (Model::needs_rotation) {
      a.omega = store_.template data<field::Omega>();
      a.torque = store_.template data<field::Torque>();
    }
    return a;
  }
  /// Half kick of particle k: v += h F / m, omega += h T / I.
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE static void kick(const KickArrays& a, const Masses& masses, std::size_t k, double h) noexcept {
    const double inv_m = 1.0 / masses.mass(k);
    a.vx[k] = keep<Precision>(a.vx[k] + h * a.fx[k] * inv_m);
    a.vy[k] = keep<Precision>(a.vy[k] + h * a.fy[k] * inv_m);
    if constexpr (Model::needs_rotation) a.omega[k] = keep<Precision>(a.omega[k] + h * a.torque[k] / masses.inertia(k));
  }

  /// kick_and_drift for particles [begin, end). Returns the bits of the largest squared drift:
  /// non-negative doubles order as their bit patterns do, and an integer max reduction
  /// vectorises with every compiler (Clang 14 leaves a double one scalar). With
  /// `RestartForces` the forces the kick read become gravity's and the torques zero, the start
  /// of the sums pair_phase's scatter adds the pairs to (run()'s region: begin_step_of).
  template <bool RestartForces, class Masses>
  INTERPHASE_ALWAYS_INLINE std::uint64_t kick_and_drift(IndexRange share, const Masses& masses, double h, double dt) {
    const KickArrays a = kick_arrays();
    double* x = store_.template data<field::X>();
    double* y = store_.template data<field::Y>();
    const float* xr = store_.template data<field::XRef>();
    const float* yr = store_.template data<field::YRef>();
    [[maybe_unused]] double* rot = nullptr;
    if constexpr (Model::needs_rotation) rot = store_.template data<field::Rotation>();
    [[maybe_unused]] const double gx = gravity_[0], gy = gravity_[1];
    std::uint64_t worst = 0;
#pragma omp simd reduction(max : worst)
    for (std::size_t k = share.begin; k < share.end; ++k) {
      kick(a, masses, k, h);
      if constexpr (RestartForces) {
        a.fx[k] = gx * masses.mass(k);
        a.fy[k] = gy * masses.mass(k);
        if constexpr (Model::needs_rotation) a.torque[k] = 0.0;
      }
      x[k] = keep<Precision>(x[k] + dt * a.vx[k]);
      y[k] = keep<Precision>(y[k] + dt * a.vy[k]);
      const double dx = x[k] - double(xr[k]), dy = y[k] - double(yr[k]);
      const auto drift = std::bit_cast<std::uint64_t>(dx * dx + dy * dy);
      worst = drift > worst ? drift : worst;
      if constexpr (Model::needs_rotation) rot[k] = keep<Precision>(rot[k] + dt * a.omega[k]);
    }
    return worst;
  }

  /// The half kick alone, for particles [begin, end): a loop of its own, which vectorises (in
  /// the force sum's loop the two divisions per particle stood in line behind its branches).
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE void kick(IndexRange share, const Masses& masses, double h) {
    const KickArrays a = kick_arrays();
#pragma omp simd
    for (std::size_t k = share.begin; k < share.end; ++k) kick(a, masses, k, h);
  }

  /// How far the float reference positions may lie from the positions they round: half a
  /// float ulp of each coordinate, at most (|x| + |y|) 2^-24.
  [[nodiscard]] double reference_rounding() const noexcept {
    const float* xr = store_.template data<field::XRef>();
    const float* yr = store_.template data<field::YRef>();
    double farthest = 0.0;
    for (std::size_t k = 0; k < size(); ++k)
      farthest = std::max(farthest, std::abs(double(xr[k])) + std::abs(double(yr[k])));
    return farthest * 0x1p-24;
  }

  // ---- neighbours --------------------------------------------------------------------------

  void rebuild(bool count) {
    // The per-pair results are dead until the next force pass writes them all: freed first,
    // the rebuild's own scratch (the springs carried across it, each thread's new pairs, the
    // cells) takes their place, and the rebuild's peak stays near the state between rebuilds.
    for (auto* v : {&pair_fx_, &pair_fy_, &pair_ti_, &pair_tj_}) release_storage(*v);
    try {
      rebuild_lists(count);
    } catch (...) {
      size_pair_results();  // an allocation failed: the results still match whichever list is left
      throw;
    }
    size_pair_results();
    peak_footprint_ = std::max(peak_footprint_, footprint_bytes());
  }

  /// Everything of a rebuild but the per-pair results: neighbour list, reordering, reference
  /// positions, wall candidates. Its cell list is freed when it returns.
  void rebuild_lists(bool count) {
    const std::size_t n = size();
    // By the indices the list holds, before the particles are reordered.
    neighbours_.save_springs(store_.template get<field::Tag>());
    double r_max = 0.0;
    const double* r = store_.template data<field::Radius>();
    for (std::size_t k = 0; k < n; ++k) r_max = std::max(r_max, r[k]);
    const double cell = 2.0 * r_max + skin_;
    // Needed only here (for the pairs and the wall candidates): a local, freed when done.
    CellList cells;
    cells.build(store_.template get<field::X>(), store_.template get<field::Y>(), cell);
    if (count) ++stats_.neighbour_rebuilds;
    // Reordered on the first build too: particles read from a file in any order would
    // otherwise keep it until the reorder_every-th rebuild, with scattered gathers.
    if (reorder_every_ > 0 && (!count || stats_.neighbour_rebuilds % reorder_every_ == 0)) {
      store_.permute(cells.order());
      const auto* tag = store_.template data<field::Tag>();
      for (std::size_t k = 0; k < n; ++k) index_of_tag_[static_cast<std::size_t>(tag[k])] = static_cast<std::int32_t>(k);
      cells.build(store_.template get<field::X>(), store_.template get<field::Y>(), cell);
      ++stats_.reorders;
    }
    neighbours_.build(cells, store_.template get<field::X>(), store_.template get<field::Y>(),
                      store_.template get<field::Radius>(), store_.template get<field::Tag>(), skin_);
    peak_footprint_ = std::max(peak_footprint_, footprint_bytes() + cells.bytes());
    neighbours_.release_scratch();
    // Reference positions for the drift criterion.
    // Kept as floats (kick_and_drift adds their rounding to the drift): 8 bytes a particle.
    float* xr = store_.template data<field::XRef>();
    float* yr = store_.template data<field::YRef>();
    const double* xs = store_.template data<field::X>();
    const double* ys = store_.template data<field::Y>();
    for (std::size_t k = 0; k < n; ++k) {
      xr[k] = static_cast<float>(xs[k]);
      yr[k] = static_cast<float>(ys[k]);
    }
    reference_rounding_ = reference_rounding();
    wall_ref_.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w) wall_ref_[w] = {walls_[w].displacement_x, walls_[w].displacement_y};
    build_wall_candidates(cells, r_max);
    growth_since_rebuild_ = 0.0;
  }

  /// The per-pair results sized to the list (their values are the next force pass's).
  void size_pair_results() {
    const std::size_t m = neighbours_.size();
    pair_fx_.resize(m);
    pair_fy_.resize(m);
    if constexpr (Model::needs_rotation) {
      pair_ti_.resize(m);
      pair_tj_.resize(m);
    }
  }

  /// For every particle, the wall segments within r + skin of it, found through the cells.
  void build_wall_candidates(const CellList& cells, double r_max) {
    const std::size_t n = size();
    wall_candidate_particles_.clear();
    wall_candidate_offsets_.assign(1, 0);
    wall_candidates_.clear();
    if (walls_.empty() || n == 0) return;
    // Bin segments into the cells their bounding box (grown by r_max + skin) covers.
    const double grow = r_max + skin_;
    const std::size_t cell_count = cells.cells();
    std::vector<std::int32_t> seg_count(cell_count + 1, 0);
    struct SegmentRef {
      std::int32_t wall, segment;
    };
    std::vector<std::pair<std::int32_t, SegmentRef>> binned;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      const Wall& wall = walls_[w];
      for (std::size_t s = 0; s < wall.segments(); ++s) {
        const double xa = std::min(wall.x[s], wall.x[s + 1]) - grow, xb = std::max(wall.x[s], wall.x[s + 1]) + grow;
        const double ya = std::min(wall.y[s], wall.y[s + 1]) - grow, yb = std::max(wall.y[s], wall.y[s + 1]) + grow;
        const std::int32_t c0 = std::max(cells.column(xa), 0), c1 = std::min(cells.column(xb), cells.columns() - 1);
        const std::int32_t r0 = std::max(cells.row(ya), 0), r1 = std::min(cells.row(yb), cells.rows() - 1);
        for (std::int32_t row = r0; row <= r1; ++row)
          for (std::int32_t col = c0; col <= c1; ++col)
            binned.push_back({cells.cell_at(col, row), {static_cast<std::int32_t>(w), static_cast<std::int32_t>(s)}});
      }
    }
    for (const auto& b : binned) ++seg_count[static_cast<std::size_t>(b.first) + 1];
    for (std::size_t c = 0; c < cell_count; ++c) seg_count[c + 1] += seg_count[c];
    std::vector<SegmentRef> by_cell(binned.size());
    {
      std::vector<std::int32_t> cursor(seg_count.begin(), seg_count.end() - 1);
      for (const auto& b : binned) by_cell[static_cast<std::size_t>(cursor[static_cast<std::size_t>(b.first)]++)] = b.second;
    }
    const double* x = store_.template data<field::X>();
    const double* y = store_.template data<field::Y>();
    const double* r = store_.template data<field::Radius>();
    for (std::size_t k = 0; k < n; ++k) {
      const auto c = static_cast<std::size_t>(cells.cell_of(k));
      const std::size_t before = wall_candidates_.size();
      for (std::int32_t q = seg_count[c]; q < seg_count[c + 1]; ++q) {
        const SegmentRef& ref = by_cell[static_cast<std::size_t>(q)];
        const Wall& wall = walls_[static_cast<std::size_t>(ref.wall)];
        const auto s = static_cast<std::size_t>(ref.segment);
        const double t = std::clamp(segment_parameter(wall.x[s], wall.y[s], wall.x[s + 1], wall.y[s + 1], x[k], y[k]), 0.0, 1.0);
        const double px = wall.x[s] + t * (wall.x[s + 1] - wall.x[s]), py = wall.y[s] + t * (wall.y[s + 1] - wall.y[s]);
        const double reach = r[k] + skin_;
        if ((px - x[k]) * (px - x[k]) + (py - y[k]) * (py - y[k]) < reach * reach) wall_candidates_.push_back({ref.wall, ref.segment});
      }
      if (wall_candidates_.size() == before) continue;
      wall_candidate_particles_.push_back(static_cast<std::int32_t>(k));
      wall_candidate_offsets_.push_back(static_cast<std::int32_t>(wall_candidates_.size()));
    }
  }

  // ---- forces ------------------------------------------------------------------------------

  /// Orders wall contacts (and a tag looked up among them) by their particle's current index.
  struct TagOrder {
    const std::int32_t* index_of_tag;
    bool operator()(const WallContact& c, std::int32_t tag) const noexcept {
      return index_of_tag[c.tag] < index_of_tag[tag];
    }
    bool operator()(std::int32_t tag, const WallContact& c) const noexcept {
      return index_of_tag[tag] < index_of_tag[c.tag];
    }
    bool operator()(const WallContact& a, const WallContact& b) const noexcept {
      return index_of_tag[a.tag] < index_of_tag[b.tag];
    }
  };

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
        q_ = static_cast<std::size_t>(
            std::lower_bound(f.begin(), f.end(), from,
                             [](const ParticleWallForce& w, std::size_t a) { return static_cast<std::size_t>(w.particle) < a; }) -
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
  ForcePass force_pass() {
    ForcePass f{size(), neighbours_.size(), kernel_particles(), {neighbours_.i(), neighbours_.j(), nullptr, nullptr},
                {pair_fx_.data(), pair_fy_.data(), nullptr, nullptr}, particle_masses(), !walls_.empty()};
    if constexpr (Model::has_friction) f.kernel_pairs.spring_t = neighbours_.spring_t();
    if constexpr (Model::has_rolling) f.kernel_pairs.spring_r = neighbours_.spring_r();
    if constexpr (Model::needs_rotation) {
      f.out.torque_i = pair_ti_.data();
      f.out.torque_j = pair_tj_.data();
    }
    return f;
  }
  /// Threads a parallel region may get, with a wall scratch, a drift slot and a list of
  /// boundary particles for each.
  int ready_threads() {
    const int threads = std::max(1, omp_get_max_threads());
    if (static_cast<int>(wall_scratch_.size()) < threads) wall_scratch_.resize(static_cast<std::size_t>(threads));
    if (static_cast<int>(drift_slots_.size()) < threads) drift_slots_.resize(static_cast<std::size_t>(threads));
    if (static_cast<int>(boundary_scratch_.size()) < threads) boundary_scratch_.resize(static_cast<std::size_t>(threads));
    return threads;
  }

  /// Forces and torques of the current state on every particle (begin_wall_contacts() must
  /// have readied the wall contacts). With `half_kick` > 0 the same parallel region also gives
  /// them the half kick v += half_kick F / m that ends a step.
  /// One parallel region for the pairs, the walls, the sums and the kick: forking costs 3-12 us
  /// on this project's 2-core virtual machine (a barrier 1.4-4 us), depending on the hour.
  void compute_forces(double half_kick = 0.0) {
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

  /// Up to `steps` steps in one parallel region, left early when a drift calls for a
  /// neighbour rebuild. One cut of the particles (pair_balance_, moved until the threads take
  /// as long over a whole step) gives each thread its particles, their pair blocks and wall
  /// contacts, sums, kicks and drift; a thread keeps them from the pairs of one step through
  /// the drift of the next. A step needs one full barrier, after the drift: the pairs read
  /// every position, and every thread takes the rebuild decision from the same numbers, so all
  /// leave together. The pairs' results are waited for only after a thread has finished the
  /// step of the particles whose every pair it computed itself, and begun the next
  /// (end_step_of), by which time the others have mostly finished theirs. On this project's
  /// AVX-512 VM (9,327 grains, ~105 us a step on two threads) each thread waited 3.5-4.1 us a
  /// step after the drift and 4.2-4.8 after the pairs behind two OpenMP barriers, 3.2-3.9 and
  /// 0.3-0.6 with this split barrier (the sums then gathered after the pairs); on the AVX2 VM
  /// (~220 us a step) 4.6-7.5 and 1.0-5.2 us, the scattered sums leaving less to do between.
  /// Radii grow by `growth` before each step's kick (each thread its own particles; every
  /// thread adds the same largest growth to its copy of growth_since_rebuild_).
  template <class BeforeWallsMove>
  RegionEnd run_between_rebuilds(std::int64_t steps, double growth, BeforeWallsMove& before_walls_move) {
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

  /// After run()'s region, whose threads kept their wall contacts in their scratches (step
  /// `slot` holds the last whole step's): those contacts joined in thread order, as
  /// wall_contacts_, or, if the region left `stale` in a step whose walls begin_wall_sums
  /// readied, as that step's previous contacts (begin_wall_contacts' part).
  void join_region_wall_contacts(int slot, bool stale) {
    std::vector<WallContact>& joined = stale ? previous_wall_contacts_ : wall_contacts_;
    wall_contacts_.clear();
    joined.clear();
    append_wall_contacts(joined, team_, slot);
    if (stale) claimed_.assign(previous_wall_contacts_.size(), 0);
  }

  /// The start of a step in run()'s region for particles `share`: radii scaled by `growth`
  /// (none if 1), then kick_and_drift<true>; the largest growth and squared drift go to `slot`
  /// (as the largest of them and what it holds already).
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE void begin_step_of(IndexRange share, const Masses& masses, double growth, DriftSlot& slot) {
    if (growth != 1.0) slot.grown = std::max(slot.grown, scale_radii_of(share, growth));
    slot.squared_bits = std::max(slot.squared_bits, kick_and_drift<true>(share, masses, 0.5 * dt_, dt_));
  }

  /// The second half kick of particles `share`, and, if `next_growth` (the next step's
  /// radius factor) is not 0, the start of the next step (begin_step_of): 512 particles at a
  /// time, so that the second pass finds them in the first-level cache, in pieces that end at
  /// multiples of 512, so that every piece but the range's first begins on a cache line.
  /// Counted from the range's start, the pieces after a boundary run (which then ended
  /// anywhere; ThreadBoundary's runs now cover whole lines) split every vector store across two
  /// lines: the second thread's kicks took 1.8 ns a particle against the first's 1.05, and
  /// 1.0-1.1 with both changes (two threads, the compare-lammps scene, AVX-512).
  template <class Masses>
  INTERPHASE_ALWAYS_INLINE void kick_and_begin_next(IndexRange share, const Masses& masses, double next_growth, DriftSlot& slot) {
    constexpr std::size_t piece = 512;
    for (std::size_t b = share.begin; b < share.end;) {
      const IndexRange part{b, std::min(share.end, (b / piece + 1) * piece)};
      b = part.end;
      kick(part, masses, 0.5 * dt_);
      if (next_growth != 0.0) begin_step_of(part, masses, next_growth, slot);
    }
  }

  /// The first pair the pair blocks of the particles from `a` on begin with (see pair_phase).
  [[nodiscard]] std::size_t pair_blocks_begin(const ForcePass& f, std::size_t a) const noexcept {
    const auto first = static_cast<std::size_t>(neighbours_.own_begin(a));
    return std::min(f.pairs, (first + pair_block - 1) / pair_block * pair_block);
  }

  /// A thread's boundary particles in run()'s region (end_step_of): those of its share with
  /// a pair another thread computes, whose sums wait for the other threads' pairs; and the
  /// runs of its particles whose kick and drift wait with them: each boundary particle and any
  /// gap of fewer than `merge_gap` particles between two, so that a step's kicks before and
  /// after the wait are a few long vector loops (one costs tens of ns to start, a particle's
  /// kick and drift 1-2) instead of one per gap. The runs cover whole cache lines of the
  /// particle arrays (of doubles): no line holds both a particle kicked before the wait and
  /// a boundary particle, whose lines the other threads' pairs read. On cache lines of its
  /// own, as WallScratch.
  struct alignas(64) ThreadBoundary {
    static constexpr std::size_t merge_gap = 64;
    std::vector<std::int32_t> particles;  ///< ascending
    std::vector<IndexRange> deferred;     ///< ascending, covering `particles`
  };

  /// The particles of `mine` with a pair outside `computed`, and their runs (ThreadBoundary):
  /// with one cut, the calling thread found the wall contacts of all of `mine` but computed
  /// the pairs in `computed` only (whole blocks, see pair_phase).
  void find_boundary(IndexRange mine, IndexRange computed, ThreadBoundary& out) const {
    std::vector<std::int32_t>& boundary = out.particles;
    boundary.clear();
    const auto outside = [&](std::int32_t k) { return static_cast<std::size_t>(k) < computed.begin || static_cast<std::size_t>(k) >= computed.end; };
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
  double end_step_of(const ForcePass& f, int thread, IndexRange mine, int wall_slot, const ThreadBoundary& boundary,
                     double next_growth, DriftSlot& slot) {
    const auto scratch = std::span<const WallScratch>(wall_scratch_).subspan(static_cast<std::size_t>(thread), f.walls ? 1 : 0);
    const WallStep* walls = scratch.empty() ? nullptr : &scratch.front().steps[static_cast<std::size_t>(wall_slot)];
    DriftSlot next;
    with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
      // The boundary particles' forces too: theirs are taken again below.
      finish_scattered_forces(mine, walls ? std::span<const ParticleWallForce>(walls->forces) : std::span<const ParticleWallForce>());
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

  /// Ends a step whose kick, drift and wall motion are done (and the wall contacts begun):
  /// a neighbour rebuild if `stale`, the forces, the second half kick.
  void complete_step(bool stale) {
    if (stale) {
      rebuild(true);
      order_previous_wall_contacts();
    }
    compute_forces(0.5 * dt_);
    pair_balance_.end_step(team_);
    particle_balance_.end_step(team_);
    finish_step();
  }

  /// The clock, and the work the moving walls did over the step.
  void finish_step() noexcept {
    for (const auto& wall : walls_) wall_work_ -= (wall.fx * wall.vx + wall.fy * wall.vy) * dt_;
    time_ += dt_;
    ++steps_;
  }

  /// Moves the walls by their velocity over a step; returns the farthest any wall now lies
  /// from where it was at the last neighbour rebuild.
  double move_walls() noexcept {
    double farthest = 0.0;
    for (std::size_t w = 0; w < walls_.size(); ++w) {
      auto& wall = walls_[w];
      wall.translate(wall.vx * dt_, wall.vy * dt_);
      const double dx = wall.displacement_x - wall_ref_[w][0], dy = wall.displacement_y - wall_ref_[w][1];
      farthest = std::max(farthest, std::sqrt(dx * dx + dy * dy));
    }
    return farthest;
  }

  /// Whether the lists may miss a contact: a particle and a wall may have closed half the
  /// skin each since the last rebuild, and the radii grown by `growth`.
  [[nodiscard]] bool needs_rebuild(double particle_drift, double wall_drift, double growth) const noexcept {
    return particle_drift + wall_drift + growth > 0.5 * skin_;
  }

  /// Per-pair work goes in blocks whose boundaries do not depend on the thread count, so the
  /// vector body and scalar tail see the same pairs and results are bit-identical.
  static constexpr std::size_t pair_block = 256;

  /// The calling thread's pair forces and wall contacts, inside a parallel region. A thread's
  /// pairs are those of the particles in its pair share (to whole blocks); its wall contacts
  /// those of the same particles, kept in its scratch (step `phase.slot`): those first, so that
  /// thread 0 may take its turn at the walls' sums at once (take_wall_turn).
  /// Returns the end of the pairs it computed (they begin at pair_blocks_begin(pair_share.begin));
  /// adds the seconds it waited for its turn at the walls' sums to `turn_waited`.
  /// With `scatter`, each block's results are also added to the forces of the share's
  /// particles (add_pair_forces), which kick_and_drift<true> restarted.
  INTERPHASE_ALWAYS_INLINE std::size_t pair_phase(const ForcePass& f, int thread, IndexRange pair_share, WallPhase phase = {},
                                                  bool scatter = false, double* turn_waited = nullptr) {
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
  double take_wall_turn(int thread, const WallStep& walls) {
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
  WallStep& wall_contacts_of(int thread, IndexRange share, WallPhase phase) {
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
      wall_contacts_of(static_cast<std::size_t>(q - wall_candidate_particles_.begin()), out, local.found, springs_of(k, thread, phase));
    }
    return out;
  }

  /// Adds the results of pairs [begin, end), in pair order, to the forces and torques of the
  /// particles of `mine` among their two: a particle all of whose pairs are added so has
  /// sum_forces_of's sum, bit for bit (from gravity's force, in the same order). Read back while
  /// the block is still in the first-level cache, instead of gathered from memory later through
  /// the reverse list: those sums took 37 % of a step on one thread (AVX2, 9,327 grains), most
  /// of it on the gathers and the two short loops a particle; these additions take 20 %.
  INTERPHASE_ALWAYS_INLINE void add_pair_forces(const ForcePass& f, IndexRange mine, std::size_t begin, std::size_t end) {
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

  /// After the pair phase's barrier: the calling thread's particles' sums and, if `half_kick`
  /// > 0, their half kick. Thread 0 first joins the wall contacts while the others sum; what
  /// the join writes is read by thread 0 alone until the next barrier.
  INTERPHASE_ALWAYS_INLINE void sum_phase(const ForcePass& f, int thread, double half_kick) {
    const int scratches = f.walls ? omp_get_num_threads() : 0;
    if (thread == 0) join_wall_contacts(scratches);
    const IndexRange mine = particle_balance_.share(f.particles);
    with_kernel_isa([&]() INTERPHASE_ALWAYS_INLINE {
      sum_forces(mine, f.masses, scratches);
      if (half_kick > 0.0)
        f.masses.visit([&](const auto& m) INTERPHASE_ALWAYS_INLINE { this->kick(mine, m, half_kick); });
    });
  }

  /// Sums gravity, the per-pair results and the wall forces onto particles [begin, end), in a
  /// fixed order (sum_forces_of): no atomics and no dependence on the number of threads or
  /// where the shares are cut. The wall forces are read from the first `scratches` threads'
  /// scratches, which hold them in particle order one after the other.
  INTERPHASE_ALWAYS_INLINE void sum_forces(IndexRange share, const ParticleMasses& masses, int scratches) {
    const auto [begin, end] = share;
    WallForceCursor wall_forces(std::span<const WallScratch>(wall_scratch_).first(static_cast<std::size_t>(scratches)), 0, begin);
    for (std::size_t a = begin; a < end; ++a) sum_forces_of(a, masses, wall_forces);
  }

  /// The sum onto particle `a` (see sum_forces), its wall forces read from `wall_forces`:
  /// gravity, then the pairs in pair order (those it is the second of, all before its own, then
  /// its own), the order in which pair_phase's scatter adds them (add_pair_forces), then the
  /// walls.
  INTERPHASE_ALWAYS_INLINE void sum_forces_of(std::size_t a, const ParticleMasses& masses, WallForceCursor& wall_forces) {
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
  INTERPHASE_ALWAYS_INLINE static void add_wall_force(const ParticleWallForce& f, double& fx, double& fy, double& torque) noexcept {
    fx = keep<Precision>(fx - f.fx);
    fy = keep<Precision>(fy - f.fy);
    torque = keep<Precision>(torque + f.torque);
  }

  /// sum_forces_of's last part for the particles of `mine`, whose gravity and pairs
  /// pair_phase's scatter added up in their forces and torques: the wall forces of the calling
  /// thread's scratch (its particles', in particle order).
  void finish_scattered_forces(IndexRange mine, std::span<const ParticleWallForce> walls) {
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

  /// Particle-wall contacts: features found among each particle's candidate segments, springs
  /// carried from the previous step (or from the neighbouring feature the particle slid off).
  /// The particles near walls are shared among the threads (wall_contacts_of); the particles'
  /// sums read the forces from the threads' scratches in particle order, and the contacts are
  /// joined and the walls' sums taken in that order (join_wall_contacts, or in run()'s region
  /// take_wall_turn and join_region_wall_contacts), so the result does not depend on the
  /// number of threads.
  /// This part, before the force phases, clears the walls' sums and readies the previous
  /// contacts. It reads and writes nothing but the walls and their contacts, so one thread may
  /// run it while the others kick and drift, or finish the previous step's sums (which read
  /// only the threads' wall scratches).
  void begin_wall_contacts() {
    begin_wall_sums();
    previous_wall_contacts_.swap(wall_contacts_);
    wall_contacts_.clear();
    if (walls_.empty()) return;
    order_previous_wall_contacts();
    claimed_.assign(previous_wall_contacts_.size(), 0);
  }

  /// begin_wall_contacts' part that readies the walls: their sums cleared, their centroids.
  void begin_wall_sums() {
    for (auto& w : walls_) {
      w.fx = w.fy = w.torque = w.elastic_normal_force = w.normal_stiffness = 0.0;
      std::fill(w.segment_fx.begin(), w.segment_fx.end(), 0.0);
      std::fill(w.segment_fy.begin(), w.segment_fy.end(), 0.0);
    }
    centroids_.resize(walls_.size());
    for (std::size_t w = 0; w < walls_.size(); ++w) centroids_[w] = {walls_[w].centroid_x(), walls_[w].centroid_y()};
  }

  /// The previous contacts in the order of their particles' current indices: the order they
  /// were made in, unless the particles were reordered since.
  void order_previous_wall_contacts() {
    const TagOrder by_index{index_of_tag_.data()};
    if (!std::is_sorted(previous_wall_contacts_.begin(), previous_wall_contacts_.end(), by_index))
      std::stable_sort(previous_wall_contacts_.begin(), previous_wall_contacts_.end(), by_index);
  }

  /// Joins step 0 of the first `threads` scratches in thread order (= particle order) and sums
  /// onto the walls in that order.
  void join_wall_contacts(int threads) {
    append_wall_contacts(wall_contacts_, threads, 0);
    for (int t = 0; t < threads; ++t) add_to_walls(wall_scratch_[static_cast<std::size_t>(t)].steps[0]);
  }

  /// Step `slot`'s contacts of the first `threads` scratches appended to `into`, in thread
  /// order (= particle order).
  void append_wall_contacts(std::vector<WallContact>& into, int threads, int slot) const {
    for (int t = 0; t < threads; ++t) {
      const auto& c = wall_scratch_[static_cast<std::size_t>(t)].steps[static_cast<std::size_t>(slot)].contacts;
      into.insert(into.end(), c.begin(), c.end());
    }
  }

  /// One thread's contacts of a step added to the walls' sums, in particle order.
  void add_to_walls(const WallStep& local) {
    for (std::size_t q = 0; q < local.forces.size(); ++q) {
      const ParticleWallForce& f = local.forces[q];
      const WallContact& c = local.contacts[q];
      Wall& w = walls_[static_cast<std::size_t>(c.wall)];
      const std::size_t seg = owner_segment(w, c.feature);
      w.fx += f.fx;
      w.fy += f.fy;
      w.segment_fx[seg] += f.fx;
      w.segment_fy[seg] += f.fy;
      w.torque += f.wall_torque;
      w.elastic_normal_force += f.elastic_normal_force;
      w.normal_stiffness += f.normal_stiffness;
    }
  }

  /// The previous contacts of a step, where a particle's wall springs are taken from (and
  /// marked taken, one flag per contact).
  struct SpringSource {
    std::span<const WallContact> contacts;
    char* claimed;
  };
  /// Where particle `k`'s springs are (see WallPhase): with them from the team, in the scratch
  /// of the thread whose share held it in the step before, the calling thread's own unless the
  /// cut moved. Those are the contacts begin_wall_contacts would have joined, in the same
  /// order, so the springs are the same, bit for bit; and each contact is its particle's, so
  /// only the thread that now holds the particle marks it.
  SpringSource springs_of(std::size_t k, int thread, WallPhase phase) noexcept {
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

  /// The wall contacts of the q-th particle near a wall, with their springs (from `previous`)
  /// and forces, appended to `local` (`found` a scratch of the calling thread's).
  void wall_contacts_of(std::size_t q, WallStep& local, std::vector<FoundContact>& found, SpringSource previous) {
    const auto k = static_cast<std::size_t>(wall_candidate_particles_[q]);
    const double* x = store_.template data<field::X>();
    const double* y = store_.template data<field::Y>();
    const double* vx = store_.template data<field::VX>();
    const double* vy = store_.template data<field::VY>();
    const double* r = store_.template data<field::Radius>();
    const ParticleMasses masses = particle_masses();
    const auto* mat = store_.template data<field::Material>();
    const auto* tag = store_.template data<field::Tag>();
    found.clear();
    for (std::int32_t c = wall_candidate_offsets_[q]; c < wall_candidate_offsets_[q + 1]; ++c) {
      const auto [wi, s] = wall_candidates_[static_cast<std::size_t>(c)];
      const Wall& w = walls_[static_cast<std::size_t>(wi)];
      SegmentContact g;
      const std::int32_t f =
          polyline_segment_contact(w.x.data(), w.y.data(), w.points(), static_cast<std::size_t>(s), x[k], y[k], r[k], g);
      if (f >= 0) found.push_back({wi, f, g});
    }
    if (found.empty()) return;
    // Springs: the same feature first, then a neighbouring feature of the same wall.
    const auto range = std::equal_range(previous.contacts.begin(), previous.contacts.end(), tag[k], TagOrder{index_of_tag_.data()});
    const auto first = static_cast<std::size_t>(range.first - previous.contacts.begin());
    const auto last = static_cast<std::size_t>(range.second - previous.contacts.begin());
    const std::size_t base = local.contacts.size();
    for (const auto& fnd : found) {
      local.contacts.push_back({tag[k], fnd.wall, fnd.feature, 0.0, 0.0});
      local.claimed.push_back(0);
    }
    for (int pass = 0; pass < 2; ++pass) {
      for (std::size_t f = 0; f < found.size(); ++f) {
        WallContact& c = local.contacts[base + f];
        if (pass == 1 && (c.spring_t != 0.0 || c.spring_r != 0.0)) continue;
        for (std::size_t o = first; o < last; ++o) {
          const WallContact& old = previous.contacts[o];
          if (previous.claimed[o] || old.wall != c.wall) continue;
          const bool match = pass == 0 ? old.feature == c.feature : std::abs(old.feature - c.feature) == 1;
          if (!match) continue;
          c.spring_t = old.spring_t;
          c.spring_r = old.spring_r;
          previous.claimed[o] = 1;
          break;
        }
      }
    }
    for (std::size_t f = 0; f < found.size(); ++f) {
      WallContact& c = local.contacts[base + f];
      const Wall& w = walls_[static_cast<std::size_t>(c.wall)];
      const SegmentContact& g = found[f].g;
      const std::size_t seg = owner_segment(w, c.feature);
      const PairParams& p = table_(static_cast<std::size_t>(mat[k]), static_cast<std::size_t>(w.segment_material[seg]));
      const double lever = r[k] - g.overlap;
      ContactKinematics<double> kin;
      kin.overlap = g.overlap;
      kin.r_eff = r[k];
      kin.sqrt_rd = std::sqrt(r[k] * g.overlap);
      kin.m_eff = masses.mass(k);
      const double dvx = w.vx - vx[k], dvy = w.vy - vy[k];
      kin.v_n = dvx * g.nx + dvy * g.ny;
      kin.v_t = -dvx * g.ny + dvy * g.nx;
      kin.omega_rel = 0.0;
      kin.i_roll = 0.0;
      if constexpr (Model::needs_rotation) {
        const double wk = store_.template data<field::Omega>()[k];
        kin.v_t -= wk * lever;
        kin.omega_rel = wk;
        if constexpr (Model::has_rolling) kin.i_roll = masses.inertia(k) + kin.m_eff * lever * lever;
      }
      const ContactForce<double> force = model_.evaluate(p, kin, true, dt_, c.spring_t, c.spring_r);
      // Force on the wall (j); the particle receives the opposite.
      const double wfx = force.f_n * g.nx - force.f_t * g.ny;
      const double wfy = force.f_n * g.ny + force.f_t * g.nx;
      const auto& centre = centroids_[static_cast<std::size_t>(c.wall)];
      local.forces.push_back({static_cast<std::int32_t>(k), wfx, wfy, -lever * force.f_t + force.m_roll,
                              (g.px - centre[0]) * wfy - (g.py - centre[1]) * wfx,
                              Model::normal_slot::force(p, g.overlap, kin.sqrt_rd),
                              Model::normal_slot::stiffness(p, kin.sqrt_rd)});
    }
  }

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
  std::vector<char> claimed_;                    ///< previous contacts whose springs were taken
  std::vector<WallScratch> wall_scratch_;        ///< one per thread
  TeamSync wall_turns_;                          ///< run()'s region: the threads' turns at the walls' sums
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

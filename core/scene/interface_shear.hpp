// The direct interface shear test of the paper (section 3.3): the box, its rough lower
// boundary between frictionless dead zones, sample preparation by radius expansion, the
// constant-normal-stress servo, and shearing at constant velocity with the measures it reports.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "../../kernels/contact_model.hpp"
#include "../engine/world.hpp"
#include "interface_shear_spec.hpp"
#include "surface.hpp"

namespace interphase::scene {

/// The fraction of the critical step the top-wall servo's time constant is: the default
/// safety, so that at the default step the servo corrects a fraction of its error per step.
inline constexpr double servo_reference_safety = InterfaceShearSpec::default_safety;

/// One row of series.csv.
struct ShearState {
  std::int64_t step = 0;
  double time = 0.0;
  double shear_displacement = 0.0;     ///< m
  double normal_stress = 0.0;          ///< on the top wall, Pa
  double surface_normal_stress = 0.0;  ///< on the rough section, Pa
  double shear_stress = 0.0;           ///< on the rough section, Pa
  double stress_ratio = 0.0;           ///< shear over normal force summed on the asperities
  /// The same over the interior asperities only, the first and last left out (the leading
  /// tooth pushes the sample like a blade, the last one trails); 0 with fewer than three.
  double interior_stress_ratio = 0.0;
  double dilation = 0.0;  ///< rise of the top wall since shearing began, m
  double top_wall_y = 0.0;
  double kinetic_energy = 0.0;
  double unbalanced_force_ratio = 0.0;
  double coordination_number = 0.0;
  double inertial_number = 0.0;
};

/// What preparation reached, for summary.json.
struct PreparationReport {
  std::int64_t expansion_steps = 0, consolidation_steps = 0;
  double porosity = 0.0;         ///< of the box below the top wall, above the surface
  double radius_fraction = 0.0;  ///< final radii over the requested ones
  double normal_stress = 0.0;
  double unbalanced_force_ratio = 0.0;
  double kinetic_energy = 0.0;
  bool converged = false;
};

/// The lower boundary, top and side walls, particles and protocol on a World of Model, in the
/// precision policy Precision.
template <class Model, class Precision = DoublePrecision>
class InterfaceShearTest {
 public:
  /// Materials: the grains, the top and side walls, the dead zones and the rough section.
  static constexpr std::int32_t grain = 0, walls = 1, dead = 2, rough = 3;
  static constexpr std::size_t lower_wall = 0, top_wall = 1, left_wall = 2, right_wall = 3;

  explicit InterfaceShearTest(InterfaceShearSpec spec) : spec_(std::move(spec)), world_(make_world(spec_)) {
    build_walls();
    place_particles();
  }

  [[nodiscard]] World<Model, Precision>& world() noexcept { return world_; }
  [[nodiscard]] const World<Model, Precision>& world() const noexcept { return world_; }
  [[nodiscard]] const InterfaceShearSpec& spec() const noexcept { return spec_; }
  [[nodiscard]] const Profile& surface() const noexcept { return surface_; }
  [[nodiscard]] Roughness surface_roughness() const { return roughness(surface_, spec_.d50()); }
  [[nodiscard]] double shear_velocity() const noexcept { return shear_velocity_; }
  /// Height of the top wall when shearing began (above the dead zones, y = 0), m.
  [[nodiscard]] double top_at_start() const noexcept { return top_start_; }
  [[nodiscard]] const PreparationReport& preparation() const noexcept { return preparation_; }
  /// Rough segments of the lower wall: [first, last).
  [[nodiscard]] std::array<std::size_t, 2> rough_segments() const noexcept { return rough_; }
  /// The lower wall's segments of the interior asperities (all but the first and last); empty
  /// with fewer than three.
  [[nodiscard]] std::array<std::size_t, 2> interior_segments() const noexcept { return interior_; }

  /// Preparation, in four stages, all but the last with reduced friction (friction_preparation)
  /// so that the grains slide into a dense packing:
  ///  1. radius expansion at growth_per_step in a box tall enough for the grains to stay loose
  ///     at full size (growth_height()), until they reach it or jam (the mean wall stress
  ///     reaches jamming_stress_fraction of the target);
  ///  2. growth to full size at a quasi-static rate (preparation_inertial_number) with the top
  ///     wall under the servo, which rises as the grains grow; the growth slows while the mean
  ///     wall stress exceeds the target and pauses at twice it;
  ///  3. consolidation under the servo until stress and unbalanced force settle;
  ///  4. the shearing friction switched on and consolidation again.
  /// The grains end at their requested sizes. Rigid disks stop near a porosity of 0.17; the
  /// paper's 0.12 takes overlaps of a few per cent of the radius, which PFC2D's unit-thickness
  /// disks (the default thickness and mass) have. The grain count is chosen for the porosity
  /// the procedure reaches (expected_porosity) so the sample fills the box height, and the
  /// porosity reached is reported.
  template <class Progress>
  void prepare(Progress&& progress) {
    set_friction(spec_.friction_preparation, spec_.friction_preparation, spec_.friction_preparation,
                 spec_.friction_preparation);
    choose_time_step();
    world_.initialise();
    double fraction = spec_.initial_radius_fraction;
    const std::int64_t budget = spec_.max_preparation_steps;
    std::int64_t s = 0;  // the steps taken, so the index of the next
    const double jammed = spec_.jamming_stress_fraction * spec_.normal_stress;
    // Steps s, s + 1, ... through the next whose index is a multiple of 100, checked after it.
    while (s < budget && fraction < 1.0) {
      s += grow_and_run(s, 100, spec_.growth_per_step, fraction, [] {});
      if ((s - 1) % 100 == 0) {
        if (mean_wall_stress() >= jammed) break;
        if ((s - 1) % 2000 == 0) progress("expanding radii", fraction);
      }
    }
    const double t_p = spec_.d50() * std::sqrt(spec_.density * spec_.density_scaling / spec_.normal_stress);
    const double slow = spec_.preparation_inertial_number * world_.time_step() / t_p;
    // Growing at `slow`, the sample rises at 2 H slow / dt = 2 H I / t_p (its area grows as r^2
    // in a box of fixed length); the servo may move at four times that.
    const double cap = 8.0 * spec_.preparation_inertial_number / spec_.quasi_static_limit;
    while (s < budget && fraction < 1.0) {
      s += grow_and_run(s, 2000, slow, fraction, [&] { servo(cap); });
      if ((s - 1) % 2000 == 0) {
        if (mean_wall_stress() >= spec_.expansion_stress_factor * spec_.normal_stress) break;
        progress("growing under the servo", fraction);
      }
    }
    preparation_.expansion_steps = s;
    preparation_.radius_fraction = fraction;
    const std::int64_t dense = consolidate(s, progress, "consolidating (reduced friction)");
    set_friction(spec_.friction_particles, spec_.friction_surface, spec_.friction_walls, spec_.friction_dead_zone);
    const std::int64_t settled = consolidate(s + dense, progress, "consolidating");
    preparation_.consolidation_steps = dense + settled;
    preparation_.porosity = porosity();
    preparation_.normal_stress = top_stress();
    preparation_.unbalanced_force_ratio = unbalanced_force_ratio();
    preparation_.kinetic_energy = world_.energy().kinetic();
    top_start_ = world_.walls()[top_wall].y.front();
    choose_shear_velocity();
    pick_columns();
  }

  /// Radius expansion (preparation stages 1 and 2): steps from index `s` through the next
  /// whose index is a multiple of `every` (or the budget's end, or full size), each as
  /// `grow(rate); servo(); step();` with grow() scaling the radii by min(1 + rate, 1 /
  /// fraction) and `fraction` by that. The steps at the full rate go through one
  /// World::run_growing (bit for bit the same), the last one or two, where the fraction
  /// reaches 1, one at a time. Returns the steps taken: at least one while s is within the budget
  /// and the fraction below 1.
  template <class Servo>
  std::int64_t grow_and_run(std::int64_t s, std::int64_t every, double rate, double& fraction, Servo&& servo) {
    const std::int64_t wanted = std::min(spec_.max_preparation_steps - s, s % every == 0 ? 1 : every - s % every + 1);
    std::int64_t full_rate = 0;
    double reached = fraction;
    while (full_rate < wanted && 1.0 + rate <= 1.0 / reached) {
      reached *= 1.0 + rate;
      ++full_rate;
    }
    world_.run_growing(full_rate, 1.0 + rate, servo);
    fraction = reached;
    std::int64_t taken = full_rate;
    for (; taken < wanted && fraction < 1.0; ++taken) {
      const double f = std::min(1.0 + rate, 1.0 / fraction);
      world_.scale_radii(f);
      fraction *= f;
      servo();
      world_.step();
    }
    return taken;
  }

  /// Steps under the servo until the top stress is within the tolerance of the target and the
  /// unbalanced force ratio below its limit (checked every 500 steps), or the preparation
  /// budget is spent; returns the steps taken.
  template <class Progress>
  std::int64_t consolidate(std::int64_t spent, Progress&& progress, const char* what) {
    constexpr std::int64_t check_every = 500;
    std::int64_t c = 0;
    preparation_.converged = false;
    while (spent + c < spec_.max_preparation_steps) {
      const std::int64_t n = std::min(check_every, spec_.max_preparation_steps - spent - c);
      world_.run(n, [&] { servo(); });
      c += n;
      if (n < check_every) break;
      const double err = std::abs(top_stress() - spec_.normal_stress) / spec_.normal_stress;
      const double ufr = unbalanced_force_ratio();
      progress(what, std::min(1.0, spec_.unbalanced_force_limit / std::max(ufr, 1e-300)));
      if (err < spec_.consolidation_tolerance && ufr < spec_.unbalanced_force_limit) {
        preparation_.converged = true;
        break;
      }
    }
    return c;
  }

  /// Mean normal stress on the top and side walls, Pa.
  [[nodiscard]] double mean_wall_stress() const {
    const auto& w = world_.walls();
    const double t = spec_.out_of_plane();
    const double h = w[top_wall].y.front();
    return (w[top_wall].fy / spec_.length + (w[right_wall].fx - w[left_wall].fx) / h) / (3.0 * t);
  }

  /// Shears to the requested displacement; calls on_row(state) every output interval (and
  /// once at the start) and on_snapshot(displacement) at each snapshot displacement. Resumes
  /// where a restored state stopped. `stop` (checked after each row) ends the call early;
  /// calling shear again continues.
  template <class OnRow, class OnSnapshot, class Stop>
  void shear(OnRow&& on_row, OnSnapshot&& on_snapshot, Stop&& stop) {
    auto& lower = world_.walls()[lower_wall];
    auto snapshots = spec_.snapshot_displacements;
    std::sort(snapshots.begin(), snapshots.end());
    if (!cursor_.started) {
      cursor_ = {true, lower.displacement_x, 0, 0.0};
      lower.vx = -shear_velocity_;
      on_row(state(0.0));
      if (stop()) return;
    }
    auto displacement = [&] { return cursor_.start_x - lower.displacement_x; };
    // The lower wall advances by the same amount each step: run up to two steps short of the
    // next row, snapshot or the end (its displacement sums rounded steps), then step by step,
    // so that rows and snapshots come at the steps a step-by-step loop gives them.
    const double per_step = shear_velocity_ * world_.time_step();
    while (displacement() < spec_.shear_displacement - 1e-15) {
      double next = std::min(spec_.shear_displacement, cursor_.next_row + spec_.output_interval);
      if (cursor_.next_snapshot < snapshots.size()) next = std::min(next, snapshots[cursor_.next_snapshot]);
      const double ahead = per_step > 0.0 ? std::floor((next - 1e-12 - displacement()) / per_step) - 2.0 : 0.0;
      world_.run(ahead >= 1.0 ? static_cast<std::int64_t>(std::min(ahead, 1e6)) : 1, [&] { servo(); });
      const double u = displacement();
      while (cursor_.next_snapshot < snapshots.size() && u >= snapshots[cursor_.next_snapshot] - 1e-12)
        on_snapshot(snapshots[cursor_.next_snapshot++]);
      if (u >= cursor_.next_row + spec_.output_interval - 1e-15 || u >= spec_.shear_displacement - 1e-15) {
        cursor_.next_row = u;
        on_row(state(u));
        if (stop()) return;
      }
    }
    lower.vx = 0.0;
  }

  template <class OnRow, class OnSnapshot>
  void shear(OnRow&& on_row, OnSnapshot&& on_snapshot) {
    shear(on_row, on_snapshot, [] { return false; });
  }

  /// Shear displacement reached, m (0 before shearing).
  [[nodiscard]] double shear_displacement() const {
    return cursor_.started ? cursor_.start_x - world_.walls()[lower_wall].displacement_x : 0.0;
  }
  [[nodiscard]] bool finished() const {
    return cursor_.started && shear_displacement() >= spec_.shear_displacement - 1e-15;
  }

  /// tau of the top-wall servo (see servo()): it corrects a fraction servo_relaxation of its
  /// stress error in tau, servo_reference_safety of the critical step whatever the time step.
  [[nodiscard]] double servo_time_constant() const noexcept { return servo_step_; }

  /// Scales the time step by spec.safety / safety_was and sets the neighbour skin to
  /// spec.skin_d50: how a fork of a checkpoint changes its accuracy. The step stays the one
  /// preparation planned, at the new fraction of it, so unchanged settings change nothing.
  void change_accuracy(double safety_was) {
    if (!(safety_was > 0.0)) throw std::invalid_argument("change_accuracy: the former safety must be positive");
    world_.set_time_step(world_.time_step() * (spec_.safety / safety_was));
    const double skin = spec_.skin_d50 * spec_.d50();
    if (skin != world_.skin()) world_.set_skin(skin);
  }

  /// The test's whole state (world, preparation, columns, shear progress) as bytes, and back
  /// into a test built from the same spec; see core/engine/state_archive.hpp.
  [[nodiscard]] std::string save_state() const { return save_state_of(*this); }
  void restore_state(std::string_view bytes) { restore_state_of(*this, bytes); }
  template <class Archive>
  void serialize(Archive& a) {
    world_.serialize(a);
    a(preparation_);
    std::uint64_t n = columns_.size();
    a(n);
    if constexpr (Archive::reading) columns_.resize(static_cast<std::size_t>(n));
    for (auto& c : columns_) a(c);
    a(working_force_);
    a(servo_step_);
    a(shear_velocity_);
    a(top_start_);
    a(cursor_);
  }

  /// The measures of one instant (series.csv).
  [[nodiscard]] ShearState state(double shear_displacement) const {
    ShearState st;
    st.step = world_.steps();
    st.time = world_.time();
    st.shear_displacement = shear_displacement;
    st.normal_stress = top_stress();
    const auto& lower = world_.walls()[lower_wall];
    double fx = 0.0, fy = 0.0;
    for (std::size_t s = rough_[0]; s < rough_[1]; ++s) {
      fx += lower.segment_fx[s];
      fy += lower.segment_fy[s];
    }
    const double area = (spec_.length - 2.0 * spec_.dead_zone) * spec_.out_of_plane();
    st.shear_stress = fx / area;  // the boundary moves left; the sample resists towards +x
    st.surface_normal_stress = -fy / area;
    st.stress_ratio = fy < 0.0 ? fx / -fy : 0.0;
    double ix = 0.0, iy = 0.0;
    for (std::size_t s = interior_[0]; s < interior_[1]; ++s) {
      ix += lower.segment_fx[s];
      iy += lower.segment_fy[s];
    }
    st.interior_stress_ratio = iy < 0.0 ? ix / -iy : 0.0;
    st.top_wall_y = world_.walls()[top_wall].y.front();
    st.dilation = st.top_wall_y - top_start_;
    st.kinetic_energy = world_.energy().kinetic();
    st.unbalanced_force_ratio = unbalanced_force_ratio();
    st.coordination_number = coordination_number();
    st.inertial_number = inertial_number(st.normal_stress);
    return st;
  }

  /// I = gamma_dot D50 sqrt(rho / p) with gamma_dot = v / H (the nominal shear rate of the
  /// sample) and rho the (scaled) density that sets the inertia.
  [[nodiscard]] double inertial_number(double pressure) const {
    const double h = world_.walls()[top_wall].y.front();
    if (!(pressure > 0.0) || !(h > 0.0)) return 0.0;
    return shear_velocity_ / h * spec_.d50() * std::sqrt(spec_.density * spec_.density_scaling / pressure);
  }

  /// Tags of the particles of each column, picked after preparation.
  [[nodiscard]] const std::vector<std::vector<std::int32_t>>& columns() const noexcept { return columns_; }

  [[nodiscard]] double top_stress() const {
    return world_.walls()[top_wall].fy / (spec_.length * spec_.out_of_plane());
  }

  /// Porosity of the region between the surface and the top wall, across the box.
  [[nodiscard]] double porosity() const {
    const double top = world_.walls()[top_wall].y.front();
    double solid = 0.0;
    const auto r = world_.particles().template get<field::Radius>();
    for (const double v : r) solid += std::numbers::pi * v * v;
    const double below = surface_area_below();
    const double area = spec_.length * top - below;
    return area > 0.0 ? 1.0 - solid / area : 0.0;
  }

  /// Mean |net force| over particles / mean |contact force| (PFC's unbalanced force ratio).
  [[nodiscard]] double unbalanced_force_ratio() const {
    const auto& p = world_.particles();
    const auto fx = p.template get<field::FX>();
    const auto fy = p.template get<field::FY>();
    double net = 0.0;
    for (std::size_t k = 0; k < world_.size(); ++k) net += std::hypot(fx[k], fy[k]);
    double contact = 0.0;
    std::size_t contacts = 0;
    world_.for_each_contact([&](const auto& c) {
      contact += Model::normal_slot::force(c.params, c.overlap, std::sqrt(c.r_eff * c.overlap));
      ++contacts;
    });
    if (contacts == 0 || world_.size() == 0) return 0.0;
    return (net / static_cast<double>(world_.size())) / (contact / static_cast<double>(contacts));
  }

  /// Z = (2 C_pp + C_pw) / N.
  [[nodiscard]] double coordination_number() const {
    std::size_t pp = 0, pw = 0;
    world_.for_each_contact([&](const auto& c) { ++(c.wall >= 0 ? pw : pp); });
    return world_.size() > 0
               ? (2.0 * static_cast<double>(pp) + static_cast<double>(pw)) / static_cast<double>(world_.size())
               : 0.0;
  }

 private:
  static World<Model, Precision> make_world(const InterfaceShearSpec& s) {
    const ElasticMaterial m{s.density * s.density_scaling, s.shear_modulus, s.poisson};
    PairTable table(4);
    for (std::int32_t a = 0; a < 4; ++a)
      for (std::int32_t b = a; b < 4; ++b)
        table.set(static_cast<std::size_t>(a), static_cast<std::size_t>(b), make_pair_params(m, m, 0.0, 0.0));
    Model model;
    if constexpr (std::is_same_v<typename Model::damping_slot, ViscousDamping>)
      model.damping = {s.damping_normal, s.damping_tangential};
    World<Model, Precision> w(model, {m, m, m, m}, table, s.mass);
    w.set_reorder_every(20);
    return w;
  }

  void set_friction(double particles, double surface_mu, double walls_mu, double dead_mu) {
    const auto& m = world_.materials()[0];
    const auto rolling = [&](double mu) { return mu > 0.0 ? spec_.rolling_friction : 0.0; };
    world_.set_pair_params(grain, grain, make_pair_params(m, m, particles, spec_.rolling_friction));
    world_.set_pair_params(grain, rough, make_pair_params(m, m, surface_mu, rolling(surface_mu)));
    world_.set_pair_params(grain, walls, make_pair_params(m, m, walls_mu, rolling(walls_mu)));
    world_.set_pair_params(grain, dead, make_pair_params(m, m, dead_mu, rolling(dead_mu)));
  }

  /// The lower boundary is one polyline: a run-out, the left dead zone, the rough section, the
  /// right dead zone and a run-out long enough for the whole shear displacement, so the
  /// boundary still closes the box after it has moved left.
  void build_walls() {
    const InterfaceShearSpec& s = spec_;
    const double d50 = s.d50();
    const double x0 = s.dead_zone, x1 = s.length - s.dead_zone;
    if (!(x1 > x0)) throw std::invalid_argument("interface shear: the dead zones leave no rough section");
    const double rough_length = x1 - x0;
    switch (s.surface.kind) {
      case SurfaceKind::regular:
        surface_ = regular_saw_tooth(
            {s.surface.rt_d50 * d50, s.surface.sw_d50 * d50, s.surface.sr_d50 * d50, s.surface.apex}, x0, rough_length);
        break;
      case SurfaceKind::irregular: {
        IrregularSawTooth irr;
        irr.mean = {s.surface.rt_d50 * d50, s.surface.sw_d50 * d50, s.surface.sr_d50 * d50, 0.5};
        irr.height_spread = s.surface.height_spread;
        irr.width_spread = s.surface.width_spread;
        irr.spacing_spread = s.surface.spacing_spread;
        irr.skew = s.surface.skew;
        irr.seed = s.surface.seed;
        surface_ = irregular_saw_tooth(irr, x0, rough_length);
        break;
      }
      case SurfaceKind::measured:
        surface_ = place_measured_profile(s.surface.measured, x0, rough_length);
        break;
    }
    if (s.surface.datum == SurfaceDatum::tips && !surface_.y.empty()) {
      const double tips = *std::max_element(surface_.y.begin(), surface_.y.end());
      for (double& y : surface_.y) y -= tips;
    }
    // Segment 0 runs from the left run-out across the left dead zone, segments 1 .. n-1 follow
    // the n points of the rough section, the last crosses the right dead zone and run-out.
    const double run_out = s.shear_displacement + 4.0 * s.d_max;
    std::vector<double> xs{-4.0 * s.d_max}, ys{0.0};
    xs.insert(xs.end(), surface_.x.begin(), surface_.x.end());
    ys.insert(ys.end(), surface_.y.begin(), surface_.y.end());
    xs.push_back(s.length + run_out);
    ys.push_back(0.0);
    rough_ = {1, surface_.size()};
    interior_ = interior_of(surface_.y);
    Wall lower = Wall::polyline("lower", xs, ys, dead);
    for (std::size_t j = rough_[0]; j < rough_[1]; ++j) lower.segment_material[j] = rough;
    world_.add_wall(std::move(lower));
    // The top wall spans the box and a little more; the side walls rise well above it and stop
    // a small gap above the dead zones, which slide beneath them.
    const double gap = 0.05 * s.d_min;
    world_.add_wall(Wall::polyline("top", {-s.d_max, s.length + s.d_max}, {growth_height(), growth_height()}, walls));
    world_.add_wall(Wall::polyline("left", {0.0, 0.0}, {3.0 * s.height, gap}, walls));
    world_.add_wall(Wall::polyline("right", {s.length, s.length}, {gap, 3.0 * s.height}, walls));
  }

  /// The box height the grains are placed and grown in: tall enough that at full size they
  /// fill it at growth_porosity, loose enough not to jam, so growing them stores no stress
  /// (in a box of the sample's height the side walls would take the growth too and lock in a
  /// lateral stress near the passive limit); the servo then brings the top wall down.
  [[nodiscard]] double growth_height() const {
    const double fill = 1.0 - std::max(spec_.target_porosity, spec_.expected_porosity);
    return spec_.height * fill / (1.0 - std::max(spec_.growth_porosity, 1.0 - fill));
  }

  /// The area under the surface profile (between the dead zones, above y = 0).
  [[nodiscard]] double surface_area_below() const {
    double a = 0.0;
    for (std::size_t k = 1; k < surface_.size(); ++k)
      a += 0.5 * (surface_.y[k] + surface_.y[k - 1]) * (surface_.x[k] - surface_.x[k - 1]);
    return a;
  }

  /// Enough disks, diameters uniform in [d_min, d_max], to fill the box at the target porosity;
  /// placed without overlap at a fraction of their size by random sequential addition.
  void place_particles() {
    const InterfaceShearSpec& s = spec_;
    const double area = s.length * s.height - surface_area_below();
    const double mean_r2 = (s.d_min * s.d_min + s.d_min * s.d_max + s.d_max * s.d_max) / 12.0;
    const auto n = static_cast<std::size_t>(
        std::llround((1.0 - std::max(s.target_porosity, s.expected_porosity)) * area / (std::numbers::pi * mean_r2)));
    std::mt19937_64 rng(s.seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    std::vector<double> radii(n);
    for (auto& r : radii) r = 0.5 * (s.d_min + (s.d_max - s.d_min) * u(rng)) * s.initial_radius_fraction;
    std::sort(radii.begin(), radii.end(), std::greater<>());  // large first: they are the hard ones to fit
    const double rmax = radii.empty() ? 0.0 : radii.front();
    const double cell = 2.0 * rmax;
    const auto nx = static_cast<std::size_t>(s.length / cell) + 1,
               ny = static_cast<std::size_t>(growth_height() / cell) + 1;
    std::vector<std::vector<std::size_t>> grid(nx * ny);
    std::vector<double> px, py;
    const double ymin = *std::max_element(surface_.y.begin(), surface_.y.end());
    for (std::size_t k = 0; k < n; ++k) {
      const double r = radii[k];
      bool placed = false;
      for (int attempt = 0; attempt < 20000 && !placed; ++attempt) {
        const double x = r + (s.length - 2.0 * r) * u(rng);
        const double y = ymin + r + (growth_height() - ymin - 2.0 * r) * u(rng);
        const auto cx = std::min(nx - 1, static_cast<std::size_t>(x / cell));
        const auto cy = std::min(ny - 1, static_cast<std::size_t>(y / cell));
        bool free = true;
        for (std::size_t gy = cy > 0 ? cy - 1 : 0; gy <= std::min(ny - 1, cy + 1) && free; ++gy)
          for (std::size_t gx = cx > 0 ? cx - 1 : 0; gx <= std::min(nx - 1, cx + 1) && free; ++gx)
            for (const std::size_t o : grid[gy * nx + gx])
              if (std::hypot(px[o] - x, py[o] - y) < radii[o] + r) {
                free = false;
                break;
              }
        if (!free) continue;
        grid[cy * nx + cx].push_back(k);
        px.push_back(x);
        py.push_back(y);
        placed = true;
      }
      if (!placed)
        throw std::runtime_error("interface shear: could not place particle " + std::to_string(k) + " of " +
                                 std::to_string(n) + "; lower initial_radius_fraction");
    }
    world_.reserve(n);
    for (std::size_t k = 0; k < n; ++k)
      world_.add_particle(static_cast<std::int64_t>(k + 1), px[k], py[k], radii[k], grain);
  }

  /// The working force: the mean contact force at the target stress (sigma D50 t spread over
  /// about two contacts per grain face) times a force-chain factor of 4.
  void choose_time_step() {
    const double mean_force = spec_.normal_stress * spec_.d50() * spec_.out_of_plane();
    working_force_ = 4.0 * mean_force;
    // For the grains at full size (they start smaller and grow).
    world_.scale_radii(1.0 / spec_.initial_radius_fraction);
    servo_step_ = servo_reference_safety * plan_time_step(world_, spec_.safety, working_force_).reference;
    world_.scale_radii(spec_.initial_radius_fraction);
    world_.set_skin(spec_.skin_d50 * spec_.d50());
  }

  /// The wall speed that keeps the sample quasi-static: the strain rate of an inertial number
  /// equal to quasi_static_limit, over the current sample height.
  [[nodiscard]] double quasi_static_speed() const {
    const double h = world_.walls()[top_wall].y.front();
    return spec_.quasi_static_limit * h / spec_.d50() *
           std::sqrt(spec_.normal_stress / (spec_.density * spec_.density_scaling));
  }

  void choose_shear_velocity() {
    if (spec_.shear_velocity) {
      shear_velocity_ = *spec_.shear_velocity;
      return;
    }
    const double h = world_.walls()[top_wall].y.front();
    shear_velocity_ = spec_.target_inertial_number * h / spec_.d50() *
                      std::sqrt(spec_.normal_stress / (spec_.density * spec_.density_scaling));
  }

  /// Top-wall servo: v = alpha (sigma_e - sigma_target) A / (k tau), with sigma_e the elastic
  /// (Hertz) part of the stress the grains exert on the wall, k the summed normal stiffness of
  /// its contacts and tau = servo_step_, so that a fraction alpha of the error is corrected in
  /// tau whatever the time step: the boundary's relaxation time tau / alpha belongs to the test,
  /// not to the step, and the time step's error converges as the step shrinks (with tau the
  /// step itself, it did not). At the default safety tau is the step, to the bit. The dashpot part
  /// is left out of the error: it follows the wall's own speed and would make the servo chatter.
  /// The speed is capped at `speed_factor` times the quasi-static speed (and a tenth of the
  /// skin per step). It reads only the walls (their sums over the last step's contacts), so
  /// World::run may call it inside its parallel region, before each step moves the walls.
  void servo(double speed_factor = 1.0) {
    Wall& top = world_.walls()[top_wall];
    const double k_sum = top.normal_stiffness, f_elastic = top.elastic_normal_force;
    const double area = spec_.length * spec_.out_of_plane();
    const double dt = world_.time_step();
    const double v_cap = std::min(0.1 * world_.skin() / dt, speed_factor * quasi_static_speed());
    if (k_sum <= 0.0) {
      top.vy = -v_cap;  // nothing touches the wall: approach
      return;
    }
    const double v = spec_.servo_relaxation * (f_elastic / area - spec_.normal_stress) * area / (k_sum * servo_step_);
    top.vy = std::clamp(v, -v_cap, v_cap);
  }

  void pick_columns() {
    columns_.assign(static_cast<std::size_t>(spec_.columns), {});
    const double width = spec_.column_width_d50 * spec_.d50();
    const auto x = world_.particles().template get<field::X>();
    const auto tag = world_.particles().template get<field::Tag>();
    for (int c = 0; c < spec_.columns; ++c) {
      const double centre = spec_.length * (c + 0.5) / spec_.columns;
      for (std::size_t k = 0; k < world_.size(); ++k)
        if (std::abs(x[k] - centre) <= 0.5 * width) columns_[static_cast<std::size_t>(c)].push_back(tag[k]);
      std::sort(columns_[static_cast<std::size_t>(c)].begin(), columns_[static_cast<std::size_t>(c)].end());
    }
  }

  InterfaceShearSpec spec_;
  World<Model, Precision> world_;
  Profile surface_;
  std::array<std::size_t, 2> rough_{0, 0};
  std::array<std::size_t, 2> interior_{0, 0};
  PreparationReport preparation_;
  std::vector<std::vector<std::int32_t>> columns_;
  /// Where shearing stands: started, the lower wall's displacement at the start, the next
  /// snapshot and the displacement of the last row.
  struct ShearCursor {
    bool started = false;
    double start_x = 0.0;
    std::size_t next_snapshot = 0;
    double next_row = 0.0;
  };
  double working_force_ = 0.0;
  double servo_step_ = 0.0;  ///< tau of the servo: servo_reference_safety of the critical step
  double shear_velocity_ = 0.0;
  double top_start_ = 0.0;
  ShearCursor cursor_;
};

}  // namespace interphase::scene

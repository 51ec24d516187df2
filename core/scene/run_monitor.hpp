// The checks a run makes as it goes, one set for every kind of run: the initial state of a
// listed packing, the health check (no non-finite state, no overlap beyond a stated fraction,
// and the energy audit where the run keeps one), the stiffness monitor (the current contacts'
// critical step against the time step), and the last state that passed, kept for the
// post-mortem of a run that goes unstable.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "../engine/energy_audit.hpp"
#include "../error.hpp"
#include "../io/snapshot.hpp"
#include "scene_spec.hpp"

namespace interphase::scene {

/// What a run's checks hold it to.
struct MonitorSettings {
  /// Health check: the deepest overlap a contact may reach, as a fraction of its smaller radius.
  double max_overlap_fraction = 0.5;
  /// The fraction of the critical step the time step was planned at.
  double safety = 0.2;
  /// The stiffness monitor warns (once) when dt exceeds `safety` of the current contacts'
  /// critical step by this factor: the contacts are then stiffer than the plan assumed.
  double stiffness_warning_factor = 1.5;
  /// Whether the health check also runs the energy audit (energy_audit.hpp). A protocol that
  /// feeds energy in through a servo accounts for it itself and leaves this off.
  bool energy_audit = false;
};

/// The checks of one run of `World`. The health check throws InstabilityError; the initial
/// check throws InputError; the stiffness monitor returns its warning for the caller to show.
template <class World>
class RunMonitor {
 public:
  RunMonitor(const World& w, MonitorSettings settings) : settings_(settings) {
    if (settings_.energy_audit) audit_.emplace(w);
  }

  /// The initial state of a packing the scene lists: the deepest contact must stay within
  /// `max_fraction` of its smaller radius. Beyond it, `refuse` throws InputError naming
  /// `source` and both bodies; `warn` returns the same finding as a warning. `w` must be
  /// initialised (its neighbour lists built).
  [[nodiscard]] static std::optional<std::string> check_initial_state(const World& w, double max_fraction,
                                                                      InitialOverlaps policy, std::string_view source) {
    const auto deepest = w.deepest_contact();
    if (!deepest || !(deepest->overlap / deepest->r_min > max_fraction)) return std::nullopt;
    const auto* id = w.particles().template data<field::Id>();
    std::ostringstream m;
    if (deepest->wall >= 0)
      m << "particle " << id[deepest->i] << " overlaps wall " << deepest->wall << " ("
        << w.walls()[static_cast<std::size_t>(deepest->wall)].name << ")";
    else
      m << "particles " << id[deepest->i] << " and " << id[deepest->j] << " overlap";
    m << " by " << deepest->overlap / deepest->r_min << " of the smaller radius at the start (limit "
      << "initial_state.max_overlap_fraction = " << max_fraction << ")";
    if (policy == InitialOverlaps::warn) return m.str() + "; the packing relaxes as the run begins";
    m << ": released at once, the contact would throw them apart; separate them, or set initial_state.overlaps = "
         "\"warn\" for a packing meant to relax";
    throw InputError(std::string(source) + ": " + m.str());
  }

  /// The health check (World::check_health, and the energy audit if the settings ask for it).
  /// A state that passes becomes the last good one. Returns the deepest overlap over its
  /// smaller radius.
  double check_health(const World& w) {
    const double worst = w.check_health(settings_.max_overlap_fraction);
    if (audit_) audit_->check(w);
    max_overlap_ratio_ = std::max(max_overlap_ratio_, worst);
    keep_as_last_good(w);
    return worst;
  }

  /// Keeps the state of `w` as the last good one without checking it (a run's start).
  void keep_as_last_good(const World& w) {
    if (!last_good_) last_good_.emplace();
    io::snapshot_into(w, *last_good_);
    last_good_step_ = w.steps();
  }

  /// The stiffness monitor: the current contacts' critical step, recorded; the first time dt
  /// exceeds stiffness_warning_factor x safety of it, the warning (without the advice, which
  /// names the scene's own key).
  [[nodiscard]] std::optional<std::string> check_stiffness(const World& w) {
    const double now = observe_stiffness(w);
    const double dt = w.time_step();
    if (warned_ || !std::isfinite(now) || !(dt > settings_.stiffness_warning_factor * settings_.safety * now))
      return std::nullopt;
    warned_ = true;
    std::ostringstream m;
    m << "step " << w.steps() << ": the contacts are stiffer than planned; dt = " << dt << " s is " << dt / now
      << " of the current critical step " << now << " s (planned: " << settings_.safety << ")";
    return m.str();
  }

  /// Forgets what the checks have seen so far (the deepest overlap, the smallest critical step):
  /// a protocol that reports them for one stage only (the interface shear test: the shear)
  /// starts that stage with it.
  void reset_record() noexcept {
    smallest_critical_ = std::numeric_limits<double>::infinity();
    max_overlap_ratio_ = 0.0;
  }

  /// Records the current contacts' critical step (the smallest one is reported) and returns it, s.
  double observe_stiffness(const World& w) {
    const double now = w.current_mode_steps().critical();
    smallest_critical_ = std::min(smallest_critical_, now);
    return now;
  }

  /// The smallest critical step of the contacts the stiffness monitor has seen, s (infinity if none).
  [[nodiscard]] double smallest_critical() const noexcept { return smallest_critical_; }
  /// The deepest overlap over its smaller radius the health check has seen.
  [[nodiscard]] double max_overlap_ratio() const noexcept { return max_overlap_ratio_; }
  /// The state at the last check it passed, if any.
  [[nodiscard]] const io::Snapshot* last_good() const noexcept { return last_good_ ? &*last_good_ : nullptr; }
  [[nodiscard]] std::int64_t last_good_step() const noexcept { return last_good_step_; }

  /// The monitor's part of a checkpoint: the smallest critical step, the deepest overlap and
  /// whether it has warned. The last good state is not part of it, so after a resume
  /// last_good() is null until a check passes.
  template <class Archive>
  void serialize(Archive& a) {
    a(smallest_critical_);
    a(max_overlap_ratio_);
    a(warned_);
  }

 private:
  MonitorSettings settings_;
  std::optional<EnergyAudit> audit_;
  std::optional<io::Snapshot> last_good_;
  std::int64_t last_good_step_ = 0;
  double smallest_critical_ = std::numeric_limits<double>::infinity();
  double max_overlap_ratio_ = 0.0;
  bool warned_ = false;
};

}  // namespace interphase::scene

// A generic scene's World held for Python's interphase.Simulation: built, its time step
// planned and its initial state judged as `interphase run` does, and stepped with the same
// health check (every 100 steps) and stiffness monitor (every 500).
#pragma once

#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "interphase/core/engine/any_world.hpp"
#include "interphase/core/error.hpp"
#include "interphase/core/scene/build_world.hpp"
#include "interphase/core/scene/run_monitor.hpp"

namespace interphase::python {

class Simulation {
 public:
  virtual ~Simulation() = default;
  /// Steps `steps` steps, checking the state at every hundredth step of the world's count
  /// (InstabilityError, with the time step and its margin, for a state gone wrong).
  virtual void advance(std::int64_t steps) = 0;
  /// The energy audit starts again, at the next step, from the state as it is then: after the
  /// state was set from outside (velocities, positions), which gives or takes energy the audit
  /// cannot know of.
  virtual void restart_audit() noexcept = 0;
  [[nodiscard]] virtual AnyWorld& world() noexcept = 0;
  /// The steps of the scene's [time] table (time.steps, or time.duration over dt).
  [[nodiscard]] virtual std::int64_t scene_steps() const noexcept = 0;
  [[nodiscard]] virtual std::string model() const = 0;
  /// World::save_state(): the whole state as bytes.
  [[nodiscard]] virtual std::string save_state() const = 0;
  /// Continues from a state save_state() gave, bit for bit (StateError for bytes that are not a
  /// state of this model); the energy audit starts again from it.
  virtual void restore_state(std::string_view bytes) = 0;
};

template <class Model>
class SimulationOf final : public Simulation {
 public:
  explicit SimulationOf(const scene::SceneSpec& spec)
      : world_(scene::build_world<Model>(spec)), plan_(scene::plan_time_step(world_, spec)), safety_(spec.time.safety) {
    scene_steps_ = scene::scene_steps(spec, plan_.dt);
    if (const auto warning = scene::time_step_warning(plan_)) std::cerr << "interphase: warning: " << *warning << "\n";
    world_.initialise();
    const auto& initial = spec.initial_state;
    if (const auto warning =
            Monitor::check_initial_state(world_, initial.max_overlap_fraction, initial.overlaps, spec.source.string()))
      std::cerr << "interphase: warning: " << *warning << "\n";
    view_.emplace(world_);
    start_audit();
  }

  void advance(std::int64_t steps) override {
    constexpr std::int64_t health_every = 100, monitor_every = 500;
    const std::int64_t end = world_.steps() + steps;
    if (audit_stale_) start_audit();
    try {
      while (world_.steps() < end) {
        const std::int64_t next = std::min(end, (world_.steps() / health_every + 1) * health_every);
        world_.run(next - world_.steps());
        if (world_.steps() % health_every != 0) continue;
        monitor_->check_health(world_);
        if (world_.steps() % monitor_every == 0)
          if (const auto warning = monitor_->check_stiffness(world_))
            std::cerr << "interphase: warning: " << *warning
                      << "; set time.working_force higher or time.safety lower\n";
      }
    } catch (const InstabilityError& e) {
      std::ostringstream m;
      m << e.what() << ". The time step is " << plan_.dt << " s ("
        << (plan_.automatic ? "chosen automatically" : "time.dt")
        << "); the critical step expected at the working force " << plan_.working_force << " N is "
        << plan_.at_working_force.critical() << " s. The last state that passed the check was at step "
        << monitor_->last_good_step();
      throw InstabilityError(m.str());
    }
  }

  void restart_audit() noexcept override { audit_stale_ = true; }

  [[nodiscard]] AnyWorld& world() noexcept override { return *view_; }
  [[nodiscard]] std::int64_t scene_steps() const noexcept override { return scene_steps_; }
  [[nodiscard]] std::string model() const override { return Model::describe(); }
  [[nodiscard]] std::string save_state() const override { return world_.save_state(); }
  void restore_state(std::string_view bytes) override {
    world_.restore_state(bytes);
    view_.emplace(world_);  // the restored state may hold other particles
    restart_audit();
  }

 private:
  using Monitor = scene::RunMonitor<World<Model>>;

  void start_audit() {
    monitor_.emplace(world_, scene::MonitorSettings{0.5, safety_, 1.5, true});
    monitor_->keep_as_last_good(world_);
    monitor_->observe_stiffness(world_);
    audit_stale_ = false;
  }

  World<Model> world_;
  TimeStepPlan plan_;
  double safety_;
  std::int64_t scene_steps_ = 0;
  std::optional<AnyWorldOf<World<Model>>> view_;  ///< on world_, once it is initialised
  std::optional<Monitor> monitor_;
  bool audit_stale_ = false;
};

/// The simulation of a generic scene (not an interface shear test), for its model bundle.
inline std::unique_ptr<Simulation> open_simulation(const scene::SceneSpec& spec) {
  if (spec.interface_shear)
    throw InputError(spec.source.string() + ": an [interface_shear] scene: open it with interphase.InterfaceShear");
  switch (scene::choose_bundle(spec)) {
    case scene::ModelBundle::full:
      return std::make_unique<SimulationOf<FullModel>>(spec);
    case scene::ModelBundle::no_rolling:
      return std::make_unique<SimulationOf<NoRollingModel>>(spec);
    case scene::ModelBundle::frictionless:
      return std::make_unique<SimulationOf<FrictionlessModel>>(spec);
  }
  throw std::logic_error("open_simulation: unknown model bundle");
}

}  // namespace interphase::python

// The time step of a generic scene: given (time.dt), or time.safety times the critical step at
// the working force (time.working_force, or the world's own estimate of it).
#pragma once

#include <cmath>

#include "interphase/core/engine/time_step.hpp"
#include "interphase/core/scene/scene_spec.hpp"

namespace interphase::cli {

/// How the time step was chosen, for the summary.
struct TimeStepChoice {
  double dt = 0.0;
  double working_force = 0.0;
  ModeSteps at_working_force;
  double rayleigh = 0.0;
  bool automatic = true;
};

template <class World>
TimeStepChoice choose_time_step(World& w, const scene::SceneSpec& spec) {
  TimeStepChoice c;
  c.working_force = spec.time.working_force ? *spec.time.working_force : w.estimated_working_force();
  c.at_working_force = w.mode_steps_at_force(c.working_force);
  c.rayleigh = w.rayleigh_step();
  c.automatic = !spec.time.dt.has_value();
  if (spec.time.dt) {
    c.dt = *spec.time.dt;
  } else {
    const double critical = c.at_working_force.critical();
    // Nothing can touch (no particles, or no stiffness): any step is stable; take the Rayleigh one.
    c.dt = spec.time.safety * (std::isfinite(critical) ? critical : (std::isfinite(c.rayleigh) ? c.rayleigh : 1e-6));
  }
  w.set_time_step(c.dt);
  return c;
}

}  // namespace interphase::cli

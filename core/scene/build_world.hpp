// Builds a World from a validated generic scene description: materials and pair constants,
// the contact-model bundle the scene needs, particles, walls and settings; and its time step.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <optional>
#include <sstream>
#include <string>
#include <type_traits>
#include <vector>

#include "../../kernels/contact_model.hpp"
#include "../../kernels/pair_params.hpp"
#include "../engine/world.hpp"
#include "scene_spec.hpp"

namespace interphase::scene {

/// The prebuilt contact-model bundles a scene file can select.
enum class ModelBundle { full, no_rolling, frictionless };

/// Rolling resistance on: the full model. Otherwise friction somewhere: Hertz-Mindlin without
/// rolling. No friction at all: Hertz alone (no rotation is stored or integrated).
inline ModelBundle choose_bundle(const SceneSpec& spec) {
  if (spec.model.rolling == RollingModel::epsd) return ModelBundle::full;
  const bool friction =
      std::any_of(spec.friction.begin(), spec.friction.end(), [](const FrictionSpec& f) { return f.sliding > 0.0; });
  return friction ? ModelBundle::no_rolling : ModelBundle::frictionless;
}

inline std::string bundle_name(ModelBundle b) {
  switch (b) {
    case ModelBundle::full:
      return FullModel::describe();
    case ModelBundle::no_rolling:
      return NoRollingModel::describe();
    case ModelBundle::frictionless:
      return FrictionlessModel::describe();
  }
  return "?";
}

/// The critical damping ratios a scene asks for (from its restitution, when it gives one).
inline ViscousDamping damping_of(const ModelSpec& m) {
  if (m.restitution) {
    const double zeta = damping_ratio_for_restitution(*m.restitution);
    return {zeta, zeta};
  }
  return {m.damping_normal, m.damping_tangential};
}

template <class Model>
World<Model> build_world(const SceneSpec& spec) {
  std::vector<ElasticMaterial> materials;
  for (const auto& m : spec.materials) materials.push_back({m.density, m.shear_modulus, m.poisson});
  PairTable table(materials.size());
  for (std::size_t a = 0; a < materials.size(); ++a)
    for (std::size_t b = a; b < materials.size(); ++b)
      table.set(a, b, make_pair_params(materials[a], materials[b], 0.0, 0.0));
  for (const auto& f : spec.friction)
    table.set(f.material_a, f.material_b,
              make_pair_params(materials[f.material_a], materials[f.material_b], f.sliding, f.rolling));
  Model model;
  if constexpr (std::is_same_v<typename Model::damping_slot, ViscousDamping>) model.damping = damping_of(spec.model);
  World<Model> w(model, materials, table,
                 spec.model.mass == MassModel::sphere ? interphase::MassModel::sphere : interphase::MassModel::disk);
  w.reserve(spec.particles.size());
  for (const auto& p : spec.particles)
    w.add_particle(p.id, p.x, p.y, p.radius, static_cast<std::int32_t>(p.material), p.vx, p.vy, p.omega);
  for (const auto& wall : spec.walls) {
    std::vector<double> xs, ys;
    for (const auto& pt : wall.points) {
      xs.push_back(pt[0]);
      ys.push_back(pt[1]);
    }
    w.add_wall(Wall::polyline(wall.name, std::move(xs), std::move(ys), static_cast<std::int32_t>(wall.material),
                              wall.velocity[0], wall.velocity[1]));
  }
  w.set_gravity(spec.model.gravity[0], spec.model.gravity[1]);
  if (spec.neighbours.skin) w.set_skin(*spec.neighbours.skin);
  w.set_reorder_every(spec.neighbours.reorder_every);
  return w;
}

/// The steps of the scene's [time] table at time step `dt`: time.steps, or time.duration over
/// dt rounded up (at least one).
inline std::int64_t scene_steps(const SceneSpec& spec, double dt) {
  if (spec.time.steps) return *spec.time.steps;
  return std::max<std::int64_t>(1, static_cast<std::int64_t>(std::ceil(*spec.time.duration / dt - 1e-9)));
}

/// The warning a given time.dt above the critical step at the working force deserves, if any.
inline std::optional<std::string> time_step_warning(const TimeStepPlan& ts) {
  const double critical = ts.at_working_force.critical();
  if (ts.automatic || !std::isfinite(critical) || !(ts.dt > critical)) return std::nullopt;
  std::ostringstream m;
  m << "time.dt = " << ts.dt << " s is above the critical step " << critical << " s expected at the working force "
    << ts.working_force << " N; the run may become unstable";
  return m.str();
}

/// The scene's time step, set on `w`: time.dt if given, else time.safety of the critical step at
/// time.working_force (or, absent, the world's own estimate of the largest contact force).
template <class World>
TimeStepPlan plan_time_step(World& w, const SceneSpec& spec) {
  const double force = spec.time.working_force ? *spec.time.working_force : w.estimated_working_force();
  return interphase::plan_time_step(w, spec.time.safety, force, spec.time.dt);
}

}  // namespace interphase::scene

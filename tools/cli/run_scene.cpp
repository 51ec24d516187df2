// Runs a generic scene: builds the world for the scene's contact-model bundle, chooses the
// time step, steps with a progress line, and writes summary.json, series.csv, trajectory.csv
// and snapshots (each file written whole or not at all).
#include "run_scene.hpp"

#include <omp.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>

#include "interphase/core/error.hpp"
#include "interphase/core/io/atomic_file.hpp"
#include "interphase/core/io/contacts_csv.hpp"
#include "interphase/core/io/paraview.hpp"
#include "interphase/core/io/snapshot.hpp"
#include "interphase/core/scene/build_world.hpp"
#include "interphase/core/scene/run_monitor.hpp"
#include "interphase/core/version.hpp"
#include "progress.hpp"

namespace interphase::cli {

namespace {

namespace fs = std::filesystem;
using io::append_number;

/// Rows of trajectory.csv: every particle, every `output.every` steps.
template <class World>
void append_trajectory(std::string& out, const World& w) {
  const auto& p = w.particles();
  using Store = std::decay_t<decltype(p)>;
  for (std::int32_t t = 0; t < static_cast<std::int32_t>(w.size()); ++t) {
    const auto k = static_cast<std::size_t>(w.index_of_tag(t));
    append_number(out, w.steps());
    out += ',';
    append_number(out, w.time());
    out += ',';
    append_number(out, p.template get<field::Id>()[k]);
    double omega = 0.0, rotation = 0.0, torque = 0.0;
    if constexpr (Store::template has<field::Omega>) {
      omega = p.template get<field::Omega>()[k];
      rotation = p.template get<field::Rotation>()[k];
      torque = p.template get<field::Torque>()[k];
    }
    for (const double v : {p.template get<field::X>()[k], p.template get<field::Y>()[k], p.template get<field::VX>()[k],
                           p.template get<field::VY>()[k], omega, rotation, p.template get<field::FX>()[k],
                           p.template get<field::FY>()[k], torque}) {
      out += ',';
      append_number(out, v);
    }
    out += '\n';
  }
}

template <class World>
std::string series_header(const World& w) {
  std::string h = "step,time_s,kinetic_energy_j,elastic_energy_j,contacts,wall_contacts,max_overlap_ratio";
  for (const auto& wall : w.walls())
    h += ",wall_" + wall.name + "_fx_n,wall_" + wall.name + "_fy_n,wall_" + wall.name + "_x_m,wall_" + wall.name +
         "_y_m";
  return h + '\n';
}

template <class World>
void append_series(std::string& out, const World& w) {
  const EnergyReport e = w.energy();
  std::size_t contacts = 0;
  w.for_each_contact([&](const auto& c) { contacts += c.wall < 0; });  // pairs of particles
  append_number(out, w.steps());
  for (const double v : {w.time(), e.kinetic(), e.elastic_normal + e.elastic_tangential, static_cast<double>(contacts),
                         static_cast<double>(w.wall_contacts().size()), w.max_overlap_ratio()}) {
    out += ',';
    append_number(out, v);
  }
  for (const auto& wall : w.walls())
    for (const double v : {wall.fx, wall.fy, wall.displacement_x, wall.displacement_y}) {
      out += ',';
      append_number(out, v);
    }
  out += '\n';
}

template <class Model>
int run_with(const scene::SceneSpec& spec, const RunOptions& options) {
  auto world = scene::build_world<Model>(spec);
  const TimeStepPlan ts = scene::plan_time_step(world, spec);
  const std::int64_t total_steps = scene::scene_steps(spec, ts.dt);
  const double critical = ts.at_working_force.critical();
  if (const auto warning = scene::time_step_warning(ts)) std::cerr << "interphase: warning: " << *warning << "\n";

  world.initialise();
  using Monitor = scene::RunMonitor<decltype(world)>;
  const auto initial = spec.initial_state;
  if (const auto warning =
          Monitor::check_initial_state(world, initial.max_overlap_fraction, initial.overlaps, spec.source.string()))
    std::cerr << "interphase: warning: " << *warning << "\n";

  // Everything the scene needs has been accepted: only now touch the output directory.
  const fs::path out = options.out_dir;
  fs::create_directories(out / "snapshots");
  // A snapshot, its contacts beside it (output.contacts) and its ParaView frame (output.vtk,
  // listed in paraview/run.pvd at the simulated time).
  std::optional<io::Snapshot> first_frame;  // the displacements are from it
  io::ParaviewSeries paraview(out);
  const auto write_snapshot = [&](const std::string& name) {
    const fs::path file = out / "snapshots" / (name + ".csv");
    const io::Snapshot snap = io::snapshot_of(world);
    io::write_snapshot_csv(file, snap);
    if (!spec.output.contacts && !spec.output.vtk) return;
    const std::vector<ContactRecord> contacts = world.contacts();
    if (spec.output.contacts) io::write_contacts_csv(io::contacts_beside(file), contacts);
    if (!spec.output.vtk) return;
    if (!first_frame) first_frame = snap;
    paraview.write({world.time(), name, &snap, &*first_frame, contacts, world.walls(), std::nullopt});
  };
  write_snapshot("initial");

  io::AtomicFile trajectory(out / "trajectory.csv");
  io::AtomicFile series(out / "series.csv");
  trajectory.stream() << "step,time,id,x,y,vx,vy,omega,rotation,fx,fy,torque\n";
  series.stream() << series_header(world);
  std::string buffer;
  auto write_rows = [&] {
    buffer.clear();
    if (spec.output.trajectory) {
      append_trajectory(buffer, world);
      trajectory.stream() << buffer;
      buffer.clear();
    }
    append_series(buffer, world);
    series.stream() << buffer;
  };
  write_rows();

  // The health check (a NaN, an overlap beyond half the smaller radius, or more kinetic energy
  // than the run was given: energy_audit.hpp) every 100 steps: above the critical step an
  // oscillation grows by 1.1 to 2.5 times a step, so a run that goes wrong stops within a few
  // hundred steps, with the last state that passed kept. The stiffness monitor every 500.
  constexpr std::int64_t health_every = 100, monitor_every = 500;
  Monitor monitor(world, scene::MonitorSettings{0.5, spec.time.safety, 1.5, true});
  monitor.keep_as_last_good(world);
  const auto check_health = [&] { monitor.check_health(world); };
  const auto check_stiffness = [&] {
    if (const auto warning = monitor.check_stiffness(world))
      std::cerr << "\ninterphase: warning: " << *warning << "; set time.working_force higher or time.safety lower\n";
  };
  monitor.observe_stiffness(world);

  Progress progress(options.progress, total_steps);
  const auto start = std::chrono::steady_clock::now();
  try {
    // In runs of steps up to the next thing to do (World::run keeps its threads in one
    // parallel region from one neighbour rebuild to the next, at most health_every steps).
    const auto next_event = [&](std::int64_t s) {
      std::int64_t next = total_steps;
      for (const std::int64_t every : {health_every, monitor_every, spec.output.every, spec.output.snapshot_every})
        if (every > 0) next = std::min(next, (s / every + 1) * every);
      return next;
    };
    for (std::int64_t s = 0; s < total_steps;) {
      const std::int64_t next = next_event(s);
      world.run(next - s);
      s = next;
      if (s % health_every == 0) check_health();
      if (s % monitor_every == 0) check_stiffness();
      if (s % spec.output.every == 0) write_rows();
      if (spec.output.snapshot_every > 0 && s % spec.output.snapshot_every == 0)
        write_snapshot("step-" + std::to_string(s));
      progress.update(s, [&] {
        std::ostringstream m;
        m << "t = " << world.time() << " s";
        return m.str();
      });
    }
    check_health();
    check_stiffness();
  } catch (const InstabilityError& e) {
    // Keep what was written up to here: it describes the run until it went wrong.
    progress.finish();
    trajectory.commit();
    series.commit();
    const fs::path kept = out / "snapshots" / "last-good.csv";
    io::write_snapshot_csv(kept, *monitor.last_good());
    std::ostringstream m;
    m << e.what() << ". The time step is " << ts.dt << " s (" << (ts.automatic ? "chosen automatically" : "time.dt")
      << "); the critical step expected at the working force " << ts.working_force << " N is " << critical
      << " s. The last state that passed the check (step " << monitor.last_good_step() << ") is in " << kept.string()
      << "; series.csv and trajectory.csv run up to the failure";
    throw InstabilityError(m.str());
  }
  progress.finish();
  const double wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (total_steps % spec.output.every != 0) write_rows();
  trajectory.commit();
  series.commit();
  write_snapshot("final");

  const EnergyReport e = world.energy();
  nlohmann::ordered_json j;
  j["interphase_version"] = version_string;
  j["scene"] = spec.source.string();
  j["model"] = Model::describe();
  j["particles"] = world.size();
  j["walls"] = world.walls().size();
  j["steps"] = world.steps();
  j["simulated_time_s"] = world.time();
  j["dt_s"] = ts.dt;
  j["dt_choice"] = ts.automatic ? "auto" : "given";
  j["dt_safety"] = spec.time.safety;
  j["working_force_n"] = ts.working_force;
  j["dt_critical_at_working_force_s"] = std::isfinite(critical) ? nlohmann::json(critical) : nlohmann::json(nullptr);
  j["dt_critical_modes_s"] = {
      {"normal", std::isfinite(ts.at_working_force.normal) ? nlohmann::json(ts.at_working_force.normal)
                                                           : nlohmann::json(nullptr)},
      {"tangential", std::isfinite(ts.at_working_force.tangential) ? nlohmann::json(ts.at_working_force.tangential)
                                                                   : nlohmann::json(nullptr)},
      {"rolling", std::isfinite(ts.at_working_force.rolling) ? nlohmann::json(ts.at_working_force.rolling)
                                                             : nlohmann::json(nullptr)}};
  j["dt_rayleigh_s"] = std::isfinite(ts.rayleigh) ? nlohmann::json(ts.rayleigh) : nlohmann::json(nullptr);
  j["dt_critical_smallest_observed_s"] = std::isfinite(monitor.smallest_critical())
                                             ? nlohmann::json(monitor.smallest_critical())
                                             : nlohmann::json(nullptr);
  j["wall_seconds"] = wall_seconds;
  j["particle_steps_per_second"] =
      wall_seconds > 0.0 ? static_cast<double>(world.size()) * static_cast<double>(world.steps()) / wall_seconds : 0.0;
  j["threads"] = omp_get_max_threads();
  j["kernel_isa"] = kernel_isa_name(kernel_isa());
  j["neighbour_rebuilds"] = world.statistics().neighbour_rebuilds;
  j["reorders"] = world.statistics().reorders;
  j["skin_m"] = world.skin();
  j["mass_model"] = spec.model.mass == scene::MassModel::sphere ? "sphere" : "disk";
  j["out_of_plane_thickness_m"] = spec.model.thickness;
  j["final_kinetic_energy_j"] = e.kinetic();
  j["final_elastic_energy_j"] = e.elastic_normal + e.elastic_tangential;
  j["final_max_overlap_ratio"] = world.max_overlap_ratio();
  j["memory_bytes"] = world.bytes();
  j["memory_footprint_bytes"] = world.footprint_bytes();
  j["memory_peak_bytes"] = world.peak_footprint_bytes();
  io::write_file_atomically(out / "summary.json", j.dump(2) + "\n");
  return 0;
}

}  // namespace

int run_scene(const scene::SceneSpec& spec, const RunOptions& options) {
  if (spec.interface_shear) return run_interface_shear(spec, options);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  switch (scene::choose_bundle(spec)) {
    case scene::ModelBundle::full:
      return run_with<FullModel>(spec, options);
    case scene::ModelBundle::no_rolling:
      return run_with<NoRollingModel>(spec, options);
    case scene::ModelBundle::frictionless:
      return run_with<FrictionlessModel>(spec, options);
  }
  return 1;
}

}  // namespace interphase::cli

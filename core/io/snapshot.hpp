// A snapshot: the particle state that strain calculations and other tools read (ids, positions,
// radii, accumulated rotations), taken from a World and written as CSV.
#pragma once

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "../engine/particle_store.hpp"
#include "atomic_file.hpp"
#include "snapshot_data.hpp"

namespace interphase::io {

/// Overwrites `s` with the snapshot of a world's current state (rotation, spin and torque are
/// zero for a model without them; forces are those of the last force pass), in the memory it
/// holds already: a run that keeps its last good
/// state every hundred steps (the command line's health check) allocates it once.
template <class World>
void snapshot_into(const World& w, Snapshot& s) {
  s.time = w.time();
  s.step = w.steps();
  const std::size_t n = w.size();
  s.id.resize(n);
  s.x.resize(n);
  s.y.resize(n);
  s.radius.resize(n);
  s.rotation.assign(n, 0.0);
  s.vx.resize(n);
  s.vy.resize(n);
  s.omega.assign(n, 0.0);
  s.fx.resize(n);
  s.fy.resize(n);
  s.torque.assign(n, 0.0);
  s.mass.resize(n);
  const auto& p = w.particles();
  const auto masses = w.particle_masses();
  using Store = std::decay_t<decltype(p)>;
  for (std::size_t t = 0; t < n; ++t) {
    const auto k = static_cast<std::size_t>(w.index_of_tag(static_cast<std::int32_t>(t)));
    s.id[t] = p.template get<field::Id>()[k];
    s.x[t] = p.template get<field::X>()[k];
    s.y[t] = p.template get<field::Y>()[k];
    s.radius[t] = p.template get<field::Radius>()[k];
    s.vx[t] = p.template get<field::VX>()[k];
    s.vy[t] = p.template get<field::VY>()[k];
    s.fx[t] = p.template get<field::FX>()[k];
    s.fy[t] = p.template get<field::FY>()[k];
    s.mass[t] = masses.mass(k);
    if constexpr (Store::template has<field::Rotation>) {
      s.rotation[t] = p.template get<field::Rotation>()[k];
      s.omega[t] = p.template get<field::Omega>()[k];
      s.torque[t] = p.template get<field::Torque>()[k];
    }
  }
}

/// The snapshot of a world's current state (snapshot_into).
template <class World>
Snapshot snapshot_of(const World& w) {
  Snapshot s;
  snapshot_into(w, s);
  return s;
}

/// Shortest text that reads back to the same double.
inline void append_number(std::string& out, double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}
inline void append_number(std::string& out, std::int64_t v) {
  char buf[24];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

/// The snapshot CSV (docs/reference/outputs.md): `id,x,y,radius,rotation` then
/// `vx,vy,omega,fx,fy,torque` and `mass` when the snapshot has masses, SI units.
inline void write_snapshot_csv(const std::filesystem::path& path, const Snapshot& s) {
  const bool masses = s.has_mass();
  std::string text = masses ? "id,x,y,radius,rotation,vx,vy,omega,fx,fy,torque,mass\n"
                            : "id,x,y,radius,rotation,vx,vy,omega,fx,fy,torque\n";
  text.reserve(text.size() + s.size() * 200);
  for (std::size_t k = 0; k < s.size(); ++k) {
    append_number(text, s.id[k]);
    for (const double v :
         {s.x[k], s.y[k], s.radius[k], s.rotation[k], s.vx[k], s.vy[k], s.omega[k], s.fx[k], s.fy[k], s.torque[k]}) {
      text += ',';
      append_number(text, v);
    }
    if (masses) {
      text += ',';
      append_number(text, s.mass[k]);
    }
    text += '\n';
  }
  write_file_atomically(path, text);
}

}  // namespace interphase::io

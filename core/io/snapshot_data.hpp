// The snapshot type alone (ids, positions, radii, rotations, velocities, forces, masses), for code
// that reads or analyses snapshots without the engine that snapshot.hpp takes them from.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace interphase::io {

/// One configuration, ordered by the particles' stable tags. SI units: m, rad, m/s, rad/s, N,
/// N m, kg. A file without velocities, forces or torques reads them as zero; `mass` is empty
/// when the file has none (no default would be right).
struct Snapshot {
  double time = 0.0;
  std::int64_t step = 0;
  std::vector<std::int64_t> id;
  std::vector<double> x, y, radius, rotation, vx, vy, omega, fx, fy, torque, mass;
  [[nodiscard]] std::size_t size() const noexcept { return id.size(); }
  [[nodiscard]] bool has_mass() const noexcept { return !id.empty() && mass.size() == id.size(); }
};

}  // namespace interphase::io

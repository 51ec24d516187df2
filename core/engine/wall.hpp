// A rigid polyline wall: its points, a material per segment, a prescribed velocity, and the
// force and torque it received in the last step.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace interphase {

struct Wall {
  std::string name;
  std::vector<double> x, y;                           ///< current points, m
  std::vector<std::int32_t> segment_material;         ///< one material index per segment
  double vx = 0.0, vy = 0.0;                          ///< prescribed velocity, m/s
  double displacement_x = 0.0, displacement_y = 0.0;  ///< total translation since creation, m

  // Received in the last step (sum of all its contacts), N and N m; the torque is about the
  // wall's current centroid (mean of its points). On cache lines of their own: while one
  // thread adds its contacts to these sums, another may still read the points and velocity.
  alignas(64) double fx = 0.0;
  double fy = 0.0, torque = 0.0;
  std::vector<double> segment_fx, segment_fy;  ///< the same force split by the segment that owns each contact
  /// Summed over the same contacts: the elastic part of their normal forces (N) and their
  /// normal stiffnesses (N/m), what a servo that holds a wall's load needs.
  double elastic_normal_force = 0.0, normal_stiffness = 0.0;

  /// A wall of one material.
  static Wall polyline(std::string name, std::vector<double> xs, std::vector<double> ys, std::int32_t material,
                       double vx = 0.0, double vy = 0.0) {
    Wall w;
    w.name = std::move(name);
    w.x = std::move(xs);
    w.y = std::move(ys);
    w.segment_material.assign(w.segments(), material);
    w.vx = vx;
    w.vy = vy;
    return w;
  }

  [[nodiscard]] std::size_t points() const noexcept { return x.size(); }
  [[nodiscard]] std::size_t segments() const noexcept { return x.size() < 2 ? 0 : x.size() - 1; }

  void translate(double dx, double dy) {
    for (auto& v : x) v += dx;
    for (auto& v : y) v += dy;
    displacement_x += dx;
    displacement_y += dy;
  }

  /// Writes or reads the whole wall (see core/engine/state_archive.hpp).
  template <class Archive>
  void serialize(Archive& a) {
    a(name);
    a(x);
    a(y);
    a(segment_material);
    for (double* v :
         {&vx, &vy, &displacement_x, &displacement_y, &fx, &fy, &torque, &elastic_normal_force, &normal_stiffness})
      a(*v);
    a(segment_fx);
    a(segment_fy);
  }

  [[nodiscard]] double centroid_x() const noexcept { return mean(x); }
  [[nodiscard]] double centroid_y() const noexcept { return mean(y); }

 private:
  static double mean(const std::vector<double>& v) noexcept {
    double s = 0.0;
    for (const double e : v) s += e;
    return v.empty() ? 0.0 : s / static_cast<double>(v.size());
  }
};

}  // namespace interphase

// The rigid-body motion of each reference particle between two configurations (centroid
// displacement and rotation increment, matched by id), and the displacement it gives a point
// on the particle's original or extended rigid body (Eq. 3-4).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include "../error.hpp"
#include "particles.hpp"
#include "tensor.hpp"

namespace interphase::strain {

struct Displacement {
  double x = 0.0, y = 0.0;
};

/// Per reference particle k: centroid displacement (ux, uy) and rotation increment omega
/// (current minus reference accumulated rotation), stored as cos(omega) - 1 and sin(omega).
struct Motion {
  std::vector<double> ux, uy, cos_m1, sin;

  [[nodiscard]] std::size_t size() const noexcept { return ux.size(); }

  /// Eq. 3-4: u_g = u_p + d (cos(theta0 + omega) - cos(theta0), sin(theta0 + omega) - sin(theta0)),
  /// with d and theta0 the distance and phase angle of the point from the centroid in the
  /// reference configuration; equivalently u_p + (R(omega) - I)(X_g - X_p).
  [[nodiscard]] Displacement of_point(std::size_t k, double rx, double ry) const noexcept {
    return {ux[k] + cos_m1[k] * rx - sin[k] * ry, uy[k] + sin[k] * rx + cos_m1[k] * ry};
  }
  /// R(omega_k) - I, the gradient of particle k's rigid-body displacement.
  [[nodiscard]] Gradient rotation_part(std::size_t k) const noexcept { return {cos_m1[k], -sin[k], sin[k], cos_m1[k]}; }
};

/// The motion from `ref` to `cur`, particles matched by id (in any order; particles of `cur`
/// absent from `ref` are ignored: they own no point of the reference configuration). Throws
/// InputError for a reference particle missing from `cur` and for a duplicate id in either.
[[nodiscard]] inline Motion motion_between(const Particles& ref, const Particles& cur) {
  ref.check_sizes();
  cur.check_sizes();
  const auto index_by_id = [](const Particles& p, const char* which) {
    std::unordered_map<std::int64_t, std::size_t> where;
    where.reserve(p.size());
    for (std::size_t k = 0; k < p.size(); ++k)
      if (!where.emplace(p.id[k], k).second)
        throw InputError(std::string(which) + " configuration: duplicate particle id " + std::to_string(p.id[k]));
    return where;
  };
  const std::size_t n = ref.size();
  (void)index_by_id(ref, "reference");
  std::vector<std::size_t> match(n);
  if (n == cur.size() && std::equal(ref.id.begin(), ref.id.end(), cur.id.begin())) {
    for (std::size_t k = 0; k < n; ++k) match[k] = k;
  } else {
    const auto where = index_by_id(cur, "current");
    for (std::size_t k = 0; k < n; ++k) {
      const auto it = where.find(ref.id[k]);
      if (it == where.end())
        throw InputError("current configuration: particle id " + std::to_string(ref.id[k]) +
                         " of the reference configuration is missing");
      match[k] = it->second;
    }
  }
  Motion m;
  m.ux.resize(n), m.uy.resize(n), m.cos_m1.resize(n), m.sin.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const std::size_t c = match[k];
    const double omega = cur.rotation[c] - ref.rotation[k];
    const double half = std::sin(0.5 * omega);
    m.ux[k] = cur.x[c] - ref.x[k];
    m.uy[k] = cur.y[c] - ref.y[k];
    m.cos_m1[k] = -2.0 * half * half;  // cos(omega) - 1 without cancellation
    m.sin[k] = std::sin(omega);
  }
  return m;
}

}  // namespace interphase::strain

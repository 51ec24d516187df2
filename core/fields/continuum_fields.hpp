// Continuum fields of one snapshot and its contacts, coarse-grained on a grid (Goldhirsch 2010;
// Weinhart et al. 2012): solid fraction, the contact stress with the branch-line integral (its
// integral over the grid is the Love-Weber sum, to rounding), the kinetic stress, density and
// velocity, the fabric of contact normals with its strong and weak parts, coordination, mean
// rotation and spin, and, given a reference, the rotation's increment and Falk and Langer's
// D2min. Stresses are compressive positive, per the out-of-plane thickness.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "../engine/world_types.hpp"
#include "../error.hpp"
#include "../io/snapshot_data.hpp"
#include "../strain/grid.hpp"
#include "../strain/particles.hpp"
#include "../strain/spacing.hpp"
#include "coarse_grain.hpp"
#include "d2min.hpp"
#include "kernel.hpp"

namespace interphase::fields {

struct FieldOptions {
  KernelShape kernel = KernelShape::gaussian;
  double width_d50 = 1.0;                               ///< the kernel's width w, in D50
  strain::Spacing spacing = strain::RelativeSpacing{};  ///< the grid's, as the strain module's
  double thickness = 1.0;                               ///< out of plane, m: stress = force / (area x thickness)
  double d2min_cutoff_d50 = 2.5;                        ///< D2min's neighbourhood, in D50
  double inside_solid_fraction = 0.05;                  ///< below it a point is outside the sample
  double fabric_contacts_per_d50_squared = 0.1;         ///< below this contact density, no fabric
  /// How far the grid reaches past the particles, m; 0: the kernel's reach. A width sweep
  /// gives every width the widest one's, so that all share one grid.
  double grid_margin = 0.0;
  /// The grid itself, instead of one over the particles: fields of two snapshots on one grid
  /// (a change of solid fraction, say).
  std::optional<strain::Grid> grid;
};

/// The fields on their grid, as named columns of one value per grid point (row by row from the
/// lowest y, x fastest); NaN where a mean is undefined (outside the sample, no contacts).
struct CoarseFields {
  strain::Grid grid;
  double d50 = 0.0;
  Kernel kernel;
  std::vector<std::string> names;
  std::vector<std::vector<double>> columns;
  std::vector<std::string> notes;  ///< what was left out and why (no masses, no reference)

  [[nodiscard]] bool has(std::string_view name) const noexcept {
    return std::find(names.begin(), names.end(), name) != names.end();
  }
  /// The column named `name`; throws std::out_of_range for a field that was not computed.
  [[nodiscard]] const std::vector<double>& column(std::string_view name) const {
    const auto it = std::find(names.begin(), names.end(), name);
    if (it == names.end()) throw std::out_of_range("fields: no column " + std::string(name));
    return columns[static_cast<std::size_t>(it - names.begin())];
  }
  std::vector<double>& add(std::string name) {
    names.push_back(std::move(name));
    columns.emplace_back(grid.size(), 0.0);
    return columns.back();
  }
};

/// The grid of the fields: the strain module's over the particles (centroids +- radius), widened
/// on every side by the kernel's reach so that no particle's or contact's weight is cut off.
[[nodiscard]] inline strain::Grid fields_grid(const strain::Particles& p, const strain::Spacing& spacing,
                                              double reach) {
  const auto [dx, dy] = std::visit([&](const auto& s) { return s.resolve(p); }, spacing);
  strain::Bounds b = strain::extent_of(p);
  b.x0 -= reach, b.y0 -= reach, b.x1 += reach, b.y1 += reach;
  return strain::grid_over(b, dx, dy);
}

namespace detail {

/// 2D fabric F = mean n n^T over contacts: its components, the anisotropy a of
/// E(theta) = (1 + a cos 2(theta - theta_a)) / (2 pi) (Rothenburg and Bathurst 1989; a = 2 |dev F|
/// for trace one) and theta_a in degrees, counter-clockwise from +x.
struct Fabric {
  double xx, yy, xy, anisotropy, angle_deg;
};
[[nodiscard]] inline Fabric fabric_of(double count, double nxx, double nxy, double nyy) {
  const double xx = nxx / count, yy = nyy / count, xy = nxy / count;
  return {xx, yy, xy, 2.0 * std::hypot(xx - yy, 2.0 * xy),
          0.5 * std::atan2(2.0 * xy, xx - yy) * 180.0 / std::numbers::pi};
}

}  // namespace detail

/// The fields of snapshot `s` and its `contacts` (ContactRecord, ids of `s`; null: none known,
/// and the stresses, fabric and coordination are left out), with `reference` (the same
/// particles in the same order, io::aligned_to) for the rotation increment and D2min. Throws
/// InputError for a contact naming a particle the snapshot lacks (`contacts_source` names the
/// file), std::invalid_argument for a reference of other particles.
[[nodiscard]] inline CoarseFields coarse_fields(const io::Snapshot& s, const std::vector<ContactRecord>* known,
                                                const io::Snapshot* reference, const FieldOptions& o,
                                                std::string_view contacts_source = "contacts") {
  const std::span<const ContactRecord> contacts =
      known ? std::span<const ContactRecord>(*known) : std::span<const ContactRecord>();
  const strain::Particles p = strain::particles_of(s);
  if (p.size() == 0) throw InputError("fields: the snapshot has no particles");
  if (reference && reference->id != s.id)
    throw std::invalid_argument("fields::coarse_fields: the reference must hold the snapshot's particles in its order");
  check_width(o.width_d50, "fields");
  if (!(o.thickness > 0.0)) throw InputError("fields: the thickness must be positive");
  CoarseFields f;
  f.d50 = strain::median_diameter(p);
  f.kernel = {o.kernel, o.width_d50 * f.d50};
  f.grid = o.grid ? *o.grid : fields_grid(p, o.spacing, o.grid_margin > 0.0 ? o.grid_margin : f.kernel.reach());
  const strain::Grid& g = f.grid;
  const std::size_t n = s.size();
  const bool masses = s.has_mass();
  std::unordered_map<std::int64_t, std::size_t> index;
  index.reserve(n);
  for (std::size_t k = 0; k < n; ++k) index.emplace(s.id[k], k);
  const auto particle = [&](std::int64_t id) {
    const auto it = index.find(id);
    if (it == index.end())
      throw InputError(std::string(contacts_source) + ": a contact names particle " + std::to_string(id) +
                       ", which the snapshot lacks");
    return it->second;
  };

  // Per particle: its contacts, and its D2min from the reference.
  std::vector<double> z(n, 0.0);
  for (const ContactRecord& c : contacts) {
    z[particle(c.i)] += 1.0;
    if (!c.with_wall()) z[particle(c.j)] += 1.0;
  }
  std::vector<double> d2;
  if (reference) d2 = d2min({reference->x, reference->y, s.x, s.y}, o.d2min_cutoff_d50 * f.d50);

  // Particles: area, count, mass, momentum, m v v, contacts, rotation, spin, its increment, D2min.
  enum {
    area,
    count,
    mass,
    px,
    py,
    mxx,
    mxy,
    myy,
    contacts_of,
    rotation,
    spin,
    increment,
    non_affine,
    non_affine_count,
    particle_channels
  };
  Accumulator grains(g, f.kernel, particle_channels);
  std::vector<double> v(particle_channels);
  // A snapshot built by hand may leave out the velocities: zero, as a reader takes them.
  const auto or_zero = [n](const std::vector<double>& values, std::size_t k) {
    return values.size() == n ? values[k] : 0.0;
  };
  for (std::size_t k = 0; k < n; ++k) {
    const double m = masses ? s.mass[k] : 0.0;
    const double vx = or_zero(s.vx, k), vy = or_zero(s.vy, k);
    v[area] = std::numbers::pi * s.radius[k] * s.radius[k];
    v[count] = 1.0;
    v[mass] = m;
    v[px] = m * vx, v[py] = m * vy;
    v[mxx] = m * vx * vx, v[mxy] = m * vx * vy, v[myy] = m * vy * vy;
    v[contacts_of] = z[k];
    v[rotation] = s.rotation[k];
    v[spin] = or_zero(s.omega, k);
    v[increment] = reference ? s.rotation[k] - reference->rotation[k] : 0.0;
    const bool defined = reference && std::isfinite(d2[k]);
    v[non_affine] = defined ? d2[k] : 0.0;
    v[non_affine_count] = defined ? 1.0 : 0.0;
    grains.add_point(s.x[k], s.y[k], v);
  }
  // Contacts: f (x) b along the branch, from the centre of i to that of j or to the wall's point.
  Accumulator branches(g, f.kernel, 4);
  // Contact points of particle pairs: count and n n, all and strong (fn above the mean).
  enum { all, all_xx, all_xy, all_yy, strong, strong_xx, strong_xy, strong_yy, point_channels };
  Accumulator points(g, f.kernel, point_channels);
  double mean_fn = 0.0, pairs = 0.0;
  for (const ContactRecord& c : contacts)
    if (!c.with_wall()) mean_fn += c.fn, pairs += 1.0;
  mean_fn = pairs > 0.0 ? mean_fn / pairs : 0.0;
  std::vector<double> w(point_channels);
  for (const ContactRecord& c : contacts) {
    const std::size_t i = particle(c.i);
    const double fx = c.fn * c.nx - c.ft * c.ny, fy = c.fn * c.ny + c.ft * c.nx;
    const double ex = c.with_wall() ? c.x : s.x[particle(c.j)], ey = c.with_wall() ? c.y : s.y[particle(c.j)];
    const double bx = ex - s.x[i], by = ey - s.y[i];
    const double sigma[4] = {fx * bx, fx * by, fy * bx, fy * by};
    branches.add_segment(s.x[i], s.y[i], ex, ey, sigma);
    if (c.with_wall()) continue;
    const bool strong_one = c.fn > mean_fn;
    const double nn[3] = {c.nx * c.nx, c.nx * c.ny, c.ny * c.ny};
    w[all] = 1.0, w[all_xx] = nn[0], w[all_xy] = nn[1], w[all_yy] = nn[2];
    w[strong] = strong_one ? 1.0 : 0.0;
    for (int q = 0; q < 3; ++q) w[strong_xx + q] = strong_one ? nn[q] : 0.0;
    points.add_point(c.x, c.y, w);
  }

  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double t = o.thickness;
  const std::size_t size = g.size();
  std::vector<double> inside(size);
  for (std::size_t k = 0; k < size; ++k) inside[k] = grains.at(k, area) >= o.inside_solid_fraction ? 1.0 : 0.0;
  const auto mean_of = [&](std::size_t k, std::size_t channel, std::size_t over) {
    return inside[k] > 0.0 && grains.at(k, over) > 0.0 ? grains.at(k, channel) / grains.at(k, over) : nan;
  };
  const auto column = [&](std::string name, auto&& value) {
    std::vector<double>& out = f.add(std::move(name));
    for (std::size_t k = 0; k < size; ++k) out[k] = value(k);
  };
  const auto kinetic = [&](std::size_t k, std::size_t moment, std::size_t a, std::size_t b) {
    const double m = grains.at(k, mass);
    return m > 0.0 ? (grains.at(k, moment) - grains.at(k, a) * grains.at(k, b) / m) / t : 0.0;
  };
  const auto stress = [&](std::size_t k, int component) {
    const double sxy = 0.5 * (branches.at(k, 1) + branches.at(k, 2));
    const double c[3] = {branches.at(k, 0), branches.at(k, 3), sxy};
    double total = c[component] / t;
    if (masses) {
      constexpr std::size_t moment[3] = {mxx, myy, mxy}, a[3] = {px, py, px}, b[3] = {px, py, py};
      total += kinetic(k, moment[component], a[component], b[component]);
    }
    return total;
  };
  column("solid_fraction", [&](std::size_t k) { return grains.at(k, area); });
  if (!known) f.notes.push_back("no contacts: the stresses, the fabric and the coordination are left out");
  if (known) {
    column("sxx", [&](std::size_t k) { return stress(k, 0); });
    column("syy", [&](std::size_t k) { return stress(k, 1); });
    column("sxy", [&](std::size_t k) { return stress(k, 2); });
    column("s_skew", [&](std::size_t k) { return 0.5 * (branches.at(k, 1) - branches.at(k, 2)) / t; });
    const auto principal = [&](std::size_t k, int what) {
      if (inside[k] == 0.0) return nan;
      const double sxx = stress(k, 0), syy = stress(k, 1), sxy = stress(k, 2);
      const double pressure = 0.5 * (sxx + syy), q = std::hypot(0.5 * (sxx - syy), sxy);
      if (what == 0) return pressure;
      if (what == 1) return q;
      if (what == 2) return pressure > 0.0 ? q / pressure : nan;
      return 0.5 * std::atan2(2.0 * sxy, sxx - syy) * 180.0 / std::numbers::pi;
    };
    column("pressure", [&](std::size_t k) { return principal(k, 0); });
    column("shear_stress", [&](std::size_t k) { return principal(k, 1); });
    column("stress_ratio", [&](std::size_t k) { return principal(k, 2); });
    column("sigma1_angle_deg", [&](std::size_t k) { return principal(k, 3); });
  }
  if (masses) {
    if (known) {
      column("sxx_kinetic", [&](std::size_t k) { return kinetic(k, mxx, px, px); });
      column("syy_kinetic", [&](std::size_t k) { return kinetic(k, myy, py, py); });
      column("sxy_kinetic", [&](std::size_t k) { return kinetic(k, mxy, px, py); });
    }
    column("density", [&](std::size_t k) { return grains.at(k, mass) / t; });
    column("vx", [&](std::size_t k) { return mean_of(k, px, mass); });
    column("vy", [&](std::size_t k) { return mean_of(k, py, mass); });
  } else {
    f.notes.push_back(
        "the snapshot has no masses (no mass column): the kinetic stress, density and velocity are "
        "left out, and sxx, syy, sxy are the contact stress alone");
  }
  if (known) {
    column("coordination", [&](std::size_t k) { return mean_of(k, contacts_of, count); });
    const double enough = o.fabric_contacts_per_d50_squared / (f.d50 * f.d50);
    const auto fabric = [&](std::size_t k, std::size_t first, bool weak, int what) {
      double c = points.at(k, first), xx = points.at(k, first + 1), xy = points.at(k, first + 2),
             yy = points.at(k, first + 3);
      if (weak) {
        c = points.at(k, all) - c, xx = points.at(k, all_xx) - xx, xy = points.at(k, all_xy) - xy;
        yy = points.at(k, all_yy) - yy;
      }
      if (inside[k] == 0.0 || !(c >= enough)) return nan;
      const detail::Fabric fab = detail::fabric_of(c, xx, xy, yy);
      const double parts[5] = {fab.xx, fab.yy, fab.xy, fab.anisotropy, fab.angle_deg};
      return parts[what];
    };
    constexpr const char* parts[5] = {"xx", "yy", "xy", "anisotropy", "angle_deg"};
    for (int q = 0; q < 5; ++q)
      column(std::string("fabric_") + parts[q], [&](std::size_t k) { return fabric(k, all, false, q); });
    for (int q = 0; q < 5; ++q)
      column(std::string("strong_fabric_") + parts[q], [&](std::size_t k) { return fabric(k, strong, false, q); });
    for (int q = 0; q < 5; ++q)
      column(std::string("weak_fabric_") + parts[q], [&](std::size_t k) { return fabric(k, strong, true, q); });
  }
  column("rotation", [&](std::size_t k) { return mean_of(k, rotation, count); });
  column("spin", [&](std::size_t k) { return mean_of(k, spin, count); });
  if (reference) {
    column("rotation_increment", [&](std::size_t k) { return mean_of(k, increment, count); });
    column("d2min", [&](std::size_t k) { return mean_of(k, non_affine, non_affine_count); });
  } else {
    f.notes.push_back("no reference snapshot: rotation_increment and d2min are left out");
  }
  f.names.push_back("inside");
  f.columns.push_back(std::move(inside));
  return f;
}

/// The Love-Weber sum of the contacts, sum f (x) b (xx, xy, yx, yy; f on j, b from i's centre to
/// j's or to the wall's point), N m: the contact stress field's integral over the grid times
/// the thickness.
[[nodiscard]] inline std::array<double, 4> love_weber_sum(const io::Snapshot& s,
                                                          std::span<const ContactRecord> contacts) {
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t k = 0; k < s.size(); ++k) index.emplace(s.id[k], k);
  std::array<double, 4> sum{};
  for (const ContactRecord& c : contacts) {
    const std::size_t i = index.at(c.i);
    const double fx = c.fn * c.nx - c.ft * c.ny, fy = c.fn * c.ny + c.ft * c.nx;
    const double bx = (c.with_wall() ? c.x : s.x[index.at(c.j)]) - s.x[i];
    const double by = (c.with_wall() ? c.y : s.y[index.at(c.j)]) - s.y[i];
    sum[0] += fx * bx, sum[1] += fx * by, sum[2] += fy * bx, sum[3] += fy * by;
  }
  return sum;
}

}  // namespace interphase::fields

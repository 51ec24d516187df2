// The comparison method of O'Sullivan, Bray and Li (2003): a meshfree moving-least-squares fit
// of the particles' displacements with cubic spline weights over a circular support, particle
// rotation included, differentiated exactly at each grid point (the paper's Figure 3.7).
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string_view>

#include "detail/bins.hpp"
#include "kinematics.hpp"

namespace interphase::strain {

namespace detail {
/// The cubic spline weight of normalised distance s = d / support, and its derivative dw/ds.
/// Its scale does not matter: a moving least squares fit is unchanged by scaling all weights.
struct SplineWeight {
  double w, dw;
};
[[nodiscard]] inline SplineWeight cubic_spline(double s) noexcept {
  if (s <= 0.5) return {2.0 / 3.0 - 4.0 * s * s + 4.0 * s * s * s, -8.0 * s + 12.0 * s * s};
  if (s < 1.0) return {4.0 / 3.0 - 4.0 * s + 4.0 * s * s - 4.0 / 3.0 * s * s * s, -4.0 + 8.0 * s - 4.0 * s * s};
  return {0.0, 0.0};
}

using Vec3 = std::array<double, 3>;
/// Sums over a support; an index a * 3 + b into a symmetric 3x3 uses only a <= b.
struct MlsSums {
  std::array<double, 9> m{}, mx{}, my{};  ///< sum w p p^T and its derivatives
  std::array<Vec3, 2> s{}, sx{}, sy{};    ///< sum w p u_a, and with dw/dX, dw/dY
  std::array<Vec3, 4> t{};                ///< sum w p (R - I)_ak, ak = xx, xy, yx, yy
  double weight = 0.0;
  std::size_t nodes = 0;
};

[[nodiscard]] inline Vec3 solve_symmetric(const std::array<double, 9>& m, const Vec3& b, double det) noexcept {
  const double a00 = m[0], a01 = m[1], a02 = m[2], a11 = m[4], a12 = m[5], a22 = m[8];
  const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
  const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
  return {(c00 * b[0] + c01 * b[1] + c02 * b[2]) / det, (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det,
          (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det};
}
[[nodiscard]] inline double dot(const Vec3& a, const Vec3& b) noexcept {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
[[nodiscard]] inline Vec3 times(const std::array<double, 9>& m, const Vec3& v) noexcept {
  return {m[0] * v[0] + m[1] * v[1] + m[2] * v[2], m[1] * v[0] + m[4] * v[1] + m[5] * v[2],
          m[2] * v[0] + m[5] * v[1] + m[8] * v[2]};
}
}  // namespace detail

/// u^h(X) = sum_i phi_i(X) u_i(X), with phi_i the moving-least-squares shape functions of a
/// linear basis and cubic spline weights of support `support`, centred on the particles'
/// reference centroids. The value of particle i at X is the displacement of X carried by its
/// rigid body, u_i(X) = u_i + (R(omega_i) - I)(X - X_i) (Eq. 3-4's motion: this is how
/// rotation enters), so any rigid motion of the assembly is reproduced exactly, as is any
/// affine field. The gradient is the exact derivative of u^h:
/// sum_i grad(phi_i) u_i(X) + sum_i phi_i (R_i - I). A point whose support holds too few
/// particles, or collinear ones, has no gradient.
struct OSullivan2003 {
  static constexpr std::string_view name = "osullivan";
  double support = 0.0;      ///< support radius, length units; 0: support_d50 x D50
  double support_d50 = 3.0;  ///< support radius in D50 when `support` is 0 (our default)

  [[nodiscard]] double support_radius(const Particles& ref) const {
    return support > 0.0 ? support : support_d50 * median_diameter(ref);
  }

  template <StrainMeasure Measure>
  [[nodiscard]] GridKinematics kinematics(const MethodInput& in) const {
    const Grid& g = in.grid;
    const std::size_t n = g.size();
    const double radius = support_radius(in.ref);
    detail::Bins bins;
    bins.build(in.ref.x, in.ref.y, 0.5 * radius);
    GridKinematics out;
    out.ux.assign(n, std::numeric_limits<double>::quiet_NaN());
    out.uy = out.ux;
    out.strain.resize(n);
    out.defined.assign(n, 0);
    const auto count = static_cast<std::int64_t>(n);
#pragma omp parallel for schedule(dynamic, 256) if (count >= 1024)
    for (std::int64_t s = 0; s < count; ++s) {
      const auto k = static_cast<std::size_t>(s);
      if (in.owners[k].index < 0) continue;
      const detail::MlsSums sums = gather(in, bins, radius, g.x_of(k), g.y_of(k));
      fit<Measure>(sums, radius, in.inside[k] != 0, out, k);
    }
    return out;
  }

 private:
  [[nodiscard]] static detail::MlsSums gather(const MethodInput& in, const detail::Bins& bins, double radius, double x,
                                              double y) {
    detail::MlsSums a;
    const double inv_r = 1.0 / radius;
    bins.for_each_near(x, y, radius, [&](std::int32_t slot) {
      const double xi = (bins.x(slot) - x) * inv_r, eta = (bins.y(slot) - y) * inv_r;
      const double s2 = xi * xi + eta * eta;
      if (s2 >= 1.0) return;
      const double dist = std::sqrt(s2);
      const auto [w, dw] = detail::cubic_spline(dist);
      // d w / d X_k at the evaluation point: dw/ds * (X_k - X_ik) / (support * |X - X_i|).
      const double scale = dist > 0.0 ? -dw * inv_r / dist : 0.0;
      const double wx = scale * xi, wy = scale * eta;
      const auto q = static_cast<std::size_t>(bins.original_index(slot));
      const Displacement u = in.motion.of_point(q, -xi * radius, -eta * radius);
      const Gradient rot = in.motion.rotation_part(q);
      const detail::Vec3 p{1.0, xi, eta};
      for (int r = 0; r < 3; ++r) {
        for (int c = r; c < 3; ++c) {
          const double pp = p[static_cast<std::size_t>(r)] * p[static_cast<std::size_t>(c)];
          const auto at = static_cast<std::size_t>(r * 3 + c);
          a.m[at] += w * pp, a.mx[at] += wx * pp, a.my[at] += wy * pp;
        }
        const auto rr = static_cast<std::size_t>(r);
        a.s[0][rr] += w * p[rr] * u.x, a.s[1][rr] += w * p[rr] * u.y;
        a.sx[0][rr] += wx * p[rr] * u.x, a.sx[1][rr] += wx * p[rr] * u.y;
        a.sy[0][rr] += wy * p[rr] * u.x, a.sy[1][rr] += wy * p[rr] * u.y;
        a.t[0][rr] += w * p[rr] * rot.xx, a.t[1][rr] += w * p[rr] * rot.xy;
        a.t[2][rr] += w * p[rr] * rot.yx, a.t[3][rr] += w * p[rr] * rot.yy;
      }
      a.weight += w;
      ++a.nodes;
    });
    for (auto* m : {&a.m, &a.mx, &a.my}) (*m)[3] = (*m)[1], (*m)[6] = (*m)[2], (*m)[7] = (*m)[5];
    return a;
  }

  /// Solves the moment equations and writes u^h and, for an inside point, its gradient.
  template <class Measure>
  static void fit(const detail::MlsSums& a, double radius, bool inside, GridKinematics& out, std::size_t k) {
    const auto& m = a.m;
    const double det =
        m[0] * (m[4] * m[8] - m[5] * m[5]) - m[1] * (m[1] * m[8] - m[5] * m[2]) + m[2] * (m[1] * m[5] - m[4] * m[2]);
    if (a.nodes < 3 || !(det > 1e-9 * a.weight * a.weight * a.weight)) return;
    const detail::Vec3 gamma = detail::solve_symmetric(m, {1.0, 0.0, 0.0}, det);
    const auto gamma_k = [&](const std::array<double, 9>& mk, int axis) {
      detail::Vec3 b = detail::times(mk, gamma);
      for (auto& v : b) v = -v;
      b[static_cast<std::size_t>(axis)] += 1.0 / radius;
      return detail::solve_symmetric(m, b, det);
    };
    const detail::Vec3 gx = gamma_k(a.mx, 1), gy = gamma_k(a.my, 2);
    out.ux[k] = detail::dot(gamma, a.s[0]);
    out.uy[k] = detail::dot(gamma, a.s[1]);
    if (!inside) return;
    const auto d = [&](int comp, const detail::Vec3& gk, const std::array<detail::Vec3, 2>& sk, int rot) {
      const auto c = static_cast<std::size_t>(comp);
      return detail::dot(gk, a.s[c]) + detail::dot(gamma, sk[c]) +
             detail::dot(gamma, a.t[static_cast<std::size_t>(rot)]);
    };
    out.strain[k] = Measure::of({d(0, gx, a.sx, 0), d(0, gy, a.sy, 1), d(1, gx, a.sx, 2), d(1, gy, a.sy, 3)});
    out.defined[k] = 1;
  }
};

}  // namespace interphase::strain

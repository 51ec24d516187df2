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

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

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

/// Sums over a support, in the normalised coordinates p = (1, xi, eta) of the linear basis.
struct MlsSums {
  Eigen::Matrix3d m = Eigen::Matrix3d::Zero();   ///< the moment matrix sum w p p^T
  Eigen::Matrix3d mx = Eigen::Matrix3d::Zero();  ///< its derivatives along X and Y: sum dw/dX p p^T
  Eigen::Matrix3d my = Eigen::Matrix3d::Zero();
  std::array<Eigen::Vector3d, 2> s{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};   ///< sum w p u_a
  std::array<Eigen::Vector3d, 2> sx{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< with dw/dX
  std::array<Eigen::Vector3d, 2> sy{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};  ///< with dw/dY
  /// sum w p (R - I)_ak, ak = xx, xy, yx, yy
  std::array<Eigen::Vector3d, 4> t{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
                                   Eigen::Vector3d::Zero()};
  double weight = 0.0;
  std::size_t nodes = 0;
};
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
      const Eigen::Vector3d p(1.0, xi, eta);
      const Eigen::Matrix3d pp = p * p.transpose();
      a.m += w * pp;
      a.mx += wx * pp;
      a.my += wy * pp;
      a.s[0] += w * u.x * p, a.s[1] += w * u.y * p;
      a.sx[0] += wx * u.x * p, a.sx[1] += wx * u.y * p;
      a.sy[0] += wy * u.x * p, a.sy[1] += wy * u.y * p;
      a.t[0] += w * rot.xx * p, a.t[1] += w * rot.xy * p;
      a.t[2] += w * rot.yx * p, a.t[3] += w * rot.yy * p;
      a.weight += w;
      ++a.nodes;
    });
    return a;
  }

  /// Solves the moment equations and writes u^h and, for an inside point, its gradient. With
  /// gamma = M^-1 p(0) (M the moment matrix, p(0) = (1, 0, 0) the basis at the point), the
  /// shape functions are phi_i = w_i p_i . gamma, and their derivatives follow from
  /// d gamma / dX_k = M^-1 (dp(0)/dX_k - dM/dX_k gamma), dp(0)/dX_k being 1/support in the
  /// k-th basis slot. A support with too few particles, or collinear ones, leaves M (nearly)
  /// singular: no fit there.
  template <class Measure>
  static void fit(const detail::MlsSums& a, double radius, bool inside, GridKinematics& out, std::size_t k) {
    if (a.nodes < 3 || !(a.m.determinant() > 1e-9 * a.weight * a.weight * a.weight)) return;
    const Eigen::LDLT<Eigen::Matrix3d> moments(a.m);
    const Eigen::Vector3d gamma = moments.solve(Eigen::Vector3d::UnitX());
    const auto gamma_k = [&](const Eigen::Matrix3d& mk, int axis) -> Eigen::Vector3d {
      Eigen::Vector3d b = -(mk * gamma);
      b[axis] += 1.0 / radius;
      return moments.solve(b);
    };
    const Eigen::Vector3d gx = gamma_k(a.mx, 1), gy = gamma_k(a.my, 2);
    out.ux[k] = gamma.dot(a.s[0]);
    out.uy[k] = gamma.dot(a.s[1]);
    if (!inside) return;
    const auto d = [&](int comp, const Eigen::Vector3d& gk, const std::array<Eigen::Vector3d, 2>& sk, int rot) {
      const auto c = static_cast<std::size_t>(comp);
      return gk.dot(a.s[c]) + gamma.dot(sk[c]) + gamma.dot(a.t[static_cast<std::size_t>(rot)]);
    };
    out.strain[k] = Measure::of({d(0, gx, a.sx, 0), d(0, gy, a.sy, 1), d(1, gx, a.sx, 2), d(1, gy, a.sy, 3)});
    out.defined[k] = 1;
  }
};

}  // namespace interphase::strain

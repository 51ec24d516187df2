// The mobilised dilation angle psi and the direction beta of the major principal strain
// increment, averaged over a rectangular sampling region (section 3.4.5 of the paper: psi_p and
// beta feed the shear band orientations of Eqs. 3-5 to 3-10).
//
// Sign conventions. Strain tensors here are extension positive (Eqs. 3-1, 3-2 as written);
// e1 >= e2 are the principal increments in that convention, so e2 is the most compressive.
// The paper writes psi = asin(-(de1 + de2) / (de1 - de2)) in the soil-mechanics convention,
// compression positive with de1 the major (most compressive) increment; in extension-positive
// terms that is psi = asin((de1 + de2) / (de1 - de2)). Either way psi > 0 for dilation.
// When both principal increments have the same sign (no zero-extension direction exists) psi
// is clamped to +-90 degrees; a zero increment gives NaN.
//
// beta is the direction of the major principal strain increment in the paper's sense: the
// most compressive one (it makes the angle pi/4 - psi/2 of Roscoe's Eq. 3-6 with the zero
// extension line). It is an axis, reported in (-90, 90] degrees, measured either
// counter-clockwise from +x (BetaFrom::plus_x), or from -x turning towards +y
// (BetaFrom::minus_x, the paper's frame, where the lower boundary moves towards -x: for a
// sample sheared that way with a horizontal zero extension line beta = 45 - psi/2, and
// -(45 - psi/2) from +x). The minus_x value is what `interphase orient --beta` takes.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>

#include "field.hpp"
#include "grid.hpp"
#include "tensor.hpp"

namespace interphase::strain {

enum class BetaFrom { plus_x, minus_x };

namespace detail {
/// An axis direction (defined modulo 180 degrees) in (-90, 90].
[[nodiscard]] inline double axis_angle(double deg) noexcept {
  double a = std::fmod(deg, 180.0);
  if (a > 90.0) a -= 180.0;
  if (a <= -90.0) a += 180.0;
  return a;
}
}  // namespace detail

struct DilationEstimate {
  double psi_deg = std::numeric_limits<double>::quiet_NaN();
  double beta_deg = std::numeric_limits<double>::quiet_NaN();
  SymmetricStrain mean;    ///< the averaged strain increment
  std::size_t points = 0;  ///< grid points averaged
};

/// psi and beta of one strain increment tensor.
[[nodiscard]] inline DilationEstimate dilation_of(const SymmetricStrain& de, BetaFrom from = BetaFrom::plus_x) {
  DilationEstimate d;
  d.mean = de;
  const Principal p = principal(de);
  const double diff = p.e1 - p.e2, sum = p.e1 + p.e2;
  if (diff > 0.0)
    d.psi_deg = std::asin(std::clamp(sum / diff, -1.0, 1.0)) * 180.0 / std::numbers::pi;
  else if (sum != 0.0)
    d.psi_deg = sum > 0.0 ? 90.0 : -90.0;
  if (diff > 0.0) {
    const double compressive = p.theta1_deg + 90.0;  // counter-clockwise from +x
    d.beta_deg = detail::axis_angle(from == BetaFrom::plus_x ? compressive : -compressive);  // -x frame: mirrored
  }
  return d;
}

/// psi and beta of the mean strain increment over the inside grid points of `region` (edges
/// included): the tensor components are averaged, then psi and beta taken from the mean, which
/// on a uniform grid is the area average. `increment` is a field of strain increments: one
/// computed between two successive snapshots, or strain::increment of two fields.
[[nodiscard]] inline DilationEstimate mobilised_dilation(const StrainField& increment, const Bounds& region,
                                                         BetaFrom from = BetaFrom::plus_x) {
  SymmetricStrain sum;
  std::size_t n = 0;
  for (std::size_t k = 0; k < increment.size(); ++k) {
    if (!increment.inside[k] || !region.contains(increment.grid.x_of(k), increment.grid.y_of(k))) continue;
    sum.xx += increment.strain[k].xx, sum.yy += increment.strain[k].yy, sum.xy += increment.strain[k].xy;
    ++n;
  }
  if (n == 0) return {};
  const double inv = 1.0 / static_cast<double>(n);
  DilationEstimate d = dilation_of({sum.xx * inv, sum.yy * inv, sum.xy * inv}, from);
  d.points = n;
  return d;
}

}  // namespace interphase::strain

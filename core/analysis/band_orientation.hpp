// Theoretical shear band orientations of the direct interface shear test: Mohr-Coulomb,
// Roscoe, Vardoulakis and Arthur (paper section 3.4.5, Eqs. 3-5 to 3-10), in degrees.
#pragma once

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>
#include <string>
#include <string_view>

#include "interphase/core/error.hpp"

namespace interphase::analysis {

// Conventions (all angles in degrees at this API, as the paper's tables give them):
//
//   phi   phi_p, the peak mobilised (plane strain) friction angle; from a run, atan of the
//         peak stress ratio.
//   psi   psi_p, the peak mobilised dilation angle (positive for dilation).
//   beta  the angle from the horizontal to the major principal strain increment direction.
//   theta the angle from the horizontal to the shear band, in the same sense as beta.
//
// Every solution assumes coaxial principal stress and strain increment directions, as the
// paper does.
//
// Domain, checked by validate_orientation_inputs (an InputError names the parameter):
//   - all finite;
//   - 0 < phi < 90: a cohesionless material needs some friction to form a band, and phi = 90
//     is an infinite stress ratio;
//   - -90 < psi < phi: psi < phi is the physical bound, not only a convenience. The plastic
//     work rate of a shearing layer under normal stress sigma_n is
//     sigma_n gamma_dot (tan phi - tan psi) (Taylor's energy balance; Rowe's stress-dilatancy
//     gives the same order), which is positive for a frictional granular material only if
//     psi < phi. At psi = phi every band angle but Roscoe's collapses to zero and for
//     psi > phi they turn negative, outside what the theories describe. Negative psi
//     (contraction, loose packings) is allowed down to -90;
//   - -90 <= beta <= 90: beta is the direction of an axis, defined modulo 180 degrees, and
//     this is one whole period (both ends name the same axis).
//   The asin of Eq. 3-9 needs no separate condition: sin((phi+psi)/2) / cos((phi-psi)/2) <= 1
//   holds exactly when max(phi, psi) <= 90 and >= -1 when min(phi, psi) >= -90, so the domain
//   above keeps it inside [-1, 1]; round-off is clamped before the asin.

/// The four theoretical orientations of one set of inputs, degrees from the horizontal.
struct BandOrientations {
  double theta_C = 0.0;  ///< Mohr-Coulomb, Eq. 3-5
  double theta_R = 0.0;  ///< Roscoe, Eqs. 3-6 and 3-7
  double theta_V = 0.0;  ///< Vardoulakis, Eqs. 3-8 and 3-9
  double theta_A = 0.0;  ///< Arthur, Eq. 3-10
  double zeta = 0.0;     ///< the auxiliary angle zeta of Eq. 3-9
};

/// How the three inputs are named in error messages; the command line passes its option
/// names ("--phi", ...), the library's own defaults are the paper's symbols.
struct OrientationInputNames {
  std::string_view phi = "phi_p (peak friction angle)";
  std::string_view psi = "psi_p (peak dilation angle)";
  std::string_view beta = "beta (major principal strain increment direction)";
};

namespace detail {

inline double radians(double degrees) noexcept { return degrees * (std::numbers::pi / 180.0); }
inline double degrees(double radians) noexcept { return radians * (180.0 / std::numbers::pi); }

/// The shortest text that reads back as `value` ("95", "0.1", "nan", "inf").
inline std::string format_angle(double value) {
  char buffer[32];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
  return std::string(buffer, result.ptr);
}

[[noreturn]] inline void reject(std::string_view name, std::string_view reason, double value) {
  throw InputError(std::string(name) + ": " + std::string(reason) + ", got " + format_angle(value));
}

inline void check_finite(std::string_view name, double value) {
  if (!std::isfinite(value)) reject(name, "must be a finite angle in degrees", value);
}

inline void check_phi(double phi, std::string_view name) {
  check_finite(name, phi);
  if (!(phi > 0.0 && phi < 90.0)) reject(name, "must be in (0, 90) degrees", phi);
}

inline void check_psi(double psi, std::string_view name) {
  check_finite(name, psi);
  if (!(psi > -90.0 && psi < 90.0)) reject(name, "must be in (-90, 90) degrees", psi);
}

inline void check_psi_below_phi(double phi, double psi, const OrientationInputNames& names) {
  if (!(psi < phi)) {
    reject(names.psi,
           "must be less than " + std::string(names.phi) + " = " + format_angle(phi) +
               " degrees (a granular material dissipates energy while it shears only if the "
               "dilation angle is below the friction angle)",
           psi);
  }
}

inline void check_beta(double beta, std::string_view name) {
  check_finite(name, beta);
  if (!(beta >= -90.0 && beta <= 90.0)) {
    reject(name, "must be in [-90, 90] degrees (an axis direction, defined modulo 180)", beta);
  }
}

inline void check_phi_psi(double phi, double psi, const OrientationInputNames& names) {
  check_phi(phi, names.phi);
  check_psi(psi, names.psi);
  check_psi_below_phi(phi, psi, names);
}

/// An angle of a line reduced to (-90, 90] degrees.
inline double reduce_line_angle(double theta) noexcept {
  theta = std::fmod(theta, 180.0);  // (-180, 180)
  if (theta > 90.0) theta -= 180.0;
  if (theta <= -90.0) theta += 180.0;
  return theta;
}

}  // namespace detail

/// Throws InputError, naming the parameter and the reason, unless the inputs lie in the
/// domain stated at the top of this header.
inline void validate_orientation_inputs(double phi, double psi, double beta, const OrientationInputNames& names = {}) {
  detail::check_phi_psi(phi, psi, names);
  detail::check_beta(beta, names.beta);
}

/// Mohr-Coulomb, Eq. 3-5: theta_C = (phi - psi) / 2, the band along the planes of maximum
/// mobilised stress obliquity. Degrees in, degrees out.
inline double mohr_coulomb_angle(double phi, double psi, const OrientationInputNames& names = {}) {
  detail::check_phi_psi(phi, psi, names);
  return 0.5 * (phi - psi);
}

/// Roscoe, Eq. 3-6: alpha = 45 - psi/2, the angle from the major principal strain increment
/// direction to the zero extension line. Degrees in, degrees out.
inline double roscoe_alpha(double psi, const OrientationInputNames& names = {}) {
  detail::check_psi(psi, names.psi);
  return 45.0 - 0.5 * psi;
}

/// Roscoe, Eq. 3-7: theta_R = beta - (45 - psi/2), the band along the zero extension line.
/// The result is the angle of a line, reduced to (-90, 90]; for every input with
/// beta - alpha > -90 (all the paper's cases) that is Eq. 3-7 as written. Degrees in and out.
inline double roscoe_angle(double psi, double beta, const OrientationInputNames& names = {}) {
  detail::check_beta(beta, names.beta);
  detail::check_psi(psi, names.psi);
  return detail::reduce_line_angle((beta - 45.0) + 0.5 * psi);  // beta - alpha, summed so as to round less
}

/// Vardoulakis' auxiliary angle, Eq. 3-9, degrees:
///   sin zeta = sin((phi + psi) / 2) / cos((phi - psi) / 2).
/// The paper prints this as "sin(phi_p + psi_p)/2 over cos(phi_p - psi_p)/2"; the halves
/// belong inside the sine and the cosine. Read the other way (sin(phi + psi) / cos(phi - psi),
/// the two halves cancelling) Simulation A (phi 30, psi 4.9) would give theta_V = 17.1 instead
/// of the paper's 6.5; the reading used here gives 6.50 and reproduces every theta_V of
/// Tables 3.2 and 3.3 within their rounding (tests/unit/analysis/test_band_orientation.cpp).
inline double vardoulakis_zeta(double phi, double psi, const OrientationInputNames& names = {}) {
  detail::check_phi_psi(phi, psi, names);
  const double s = std::sin(detail::radians(0.5 * (phi + psi))) / std::cos(detail::radians(0.5 * (phi - psi)));
  return detail::degrees(std::asin(std::clamp(s, -1.0, 1.0)));  // |s| <= 1 on the domain; clamp round-off
}

/// Vardoulakis' bifurcation solution, Eq. 3-8: theta_V = (zeta - psi) / 2 with zeta from
/// Eq. 3-9. For small phi - psi it tends to Arthur's (phi - psi) / 4 (Eq. 3-10; the paper's
/// text says "Equation (3-7)" there, meaning 3-8): theta_V - theta_A = tan((phi+psi)/2)
/// (phi - psi)^2 / 16 + O((phi - psi)^3), in radians. Degrees in, degrees out.
inline double vardoulakis_angle(double phi, double psi, const OrientationInputNames& names = {}) {
  return 0.5 * (vardoulakis_zeta(phi, psi, names) - psi);
}

/// Arthur, Eq. 3-10: theta_A = (phi - psi) / 4, the bisector of the maximum stress obliquity
/// and zero extension directions. Degrees in, degrees out.
inline double arthur_angle(double phi, double psi, const OrientationInputNames& names = {}) {
  detail::check_phi_psi(phi, psi, names);
  return 0.25 * (phi - psi);
}

/// All four solutions (and zeta) for one set of inputs, validated once. Degrees in and out.
inline BandOrientations band_orientations(double phi, double psi, double beta,
                                          const OrientationInputNames& names = {}) {
  validate_orientation_inputs(phi, psi, beta, names);
  BandOrientations o;
  o.theta_C = mohr_coulomb_angle(phi, psi, names);
  o.theta_R = roscoe_angle(psi, beta, names);
  o.zeta = vardoulakis_zeta(phi, psi, names);
  o.theta_V = 0.5 * (o.zeta - psi);
  o.theta_A = arthur_angle(phi, psi, names);
  return o;
}

}  // namespace interphase::analysis

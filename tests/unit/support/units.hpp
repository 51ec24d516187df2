// Units the tests write their numbers in: lengths in millimetres, angles in degrees.
#pragma once

#include <numbers>

namespace interphase::testing {

inline constexpr double mm = 1e-3;                       // in metres
inline constexpr double deg = std::numbers::pi / 180.0;  // in radians

}  // namespace interphase::testing

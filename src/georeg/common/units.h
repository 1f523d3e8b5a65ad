#pragma once
// Unit conversion constants shared by the modules.
#include <numbers>

namespace georeg {

/// Radians per degree.
inline constexpr double kRadPerDeg = std::numbers::pi / 180.0;

}  // namespace georeg

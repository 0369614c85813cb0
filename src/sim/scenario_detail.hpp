/// @file scenario_detail.hpp  Small helpers shared by the scenario files (internal header).
#pragma once

#include "drqn/core/math.hpp"
#include "drqn/sim/scenario.hpp"

#include <cmath>

namespace drqn::sim::detail {

inline constexpr double kDeg = core::kPi / 180.0;
/// Rounded to millimetres / decimetres (generated layouts round-trip through YAML exactly).
inline double q3(double v) { return std::round(v * 1000.0) / 1000.0; }
inline double q1(double v) { return std::round(v * 10.0) / 10.0; }

/// The radius of the circle around an obstacle's footprint.
inline double boundingRadius(const ObstacleSpec& o) {
  switch (o.type) {
    case ObstacleType::Cylinder:
    case ObstacleType::RoundTable:
    case ObstacleType::RoundChair:
      return o.radius_m;
    default:
      return 0.5 * std::hypot(o.size_x_m, o.size_y_m);
  }
}

}  // namespace drqn::sim::detail

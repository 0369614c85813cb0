/// @file test_helpers.hpp  Small scenario builders shared by the sim tests.
#pragma once

#include "drqn/sim/scenario.hpp"

namespace drqn::sim::test {

/// A large empty arena (walls far beyond the camera's range), start at the origin facing +x.
inline Scenario emptyArena(double size_m = 20.0) {
  Scenario s;
  s.name = "test";
  s.arena.size_x_m = size_m;
  s.arena.size_y_m = size_m;
  s.goal_x_m = 0.25 * size_m;
  s.goal_y_m = 0.0;
  return s;
}

inline ObstacleSpec boxAt(double x, double y, double sx, double sy, double h, double z = 0.0) {
  ObstacleSpec o;
  o.type = ObstacleType::Box;
  o.x_m = x;
  o.y_m = y;
  o.size_x_m = sx;
  o.size_y_m = sy;
  o.height_m = h;
  o.z_m = z;
  return o;
}

inline ObstacleSpec cylinderAt(double x, double y, double r, double h) {
  ObstacleSpec o;
  o.type = ObstacleType::Cylinder;
  o.x_m = x;
  o.y_m = y;
  o.radius_m = r;
  o.height_m = h;
  return o;
}

inline ObstacleSpec roundTableAt(double x, double y, double r, double h) {
  ObstacleSpec o;
  o.type = ObstacleType::RoundTable;
  o.x_m = x;
  o.y_m = y;
  o.radius_m = r;
  o.height_m = h;
  return o;
}

}  // namespace drqn::sim::test

/// @file collision.hpp  Why an episode ended in a collision: which obstacle (and which part of
/// it) the robot hit, and what the costmap the policy acted on showed where it hit.
#pragma once

#include "drqn/sim/scenario.hpp"
#include "drqn/sim/world.hpp"

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace drqn::nav {

/// The cause of one collision.
struct CollisionCause {
  /// The strongest cell state of the costmap, under the part of the robot's disk that overlaps
  /// the obstacle: OBSTACLE if any such cell was one, else UNKNOWN if any was, else FREE (free
  /// or the robot's footprint).
  enum class Map { Obstacle, Unknown, Free };
  int obstacle = -1;          ///< index of the scenario obstacle hit, -1 = an arena wall
  std::string type = "wall";  ///< its type name (sim::toString), or "wall"
  bool elevated = false;      ///< the part hit starts above the floor: a table top, a seat, an overhang
  Map map = Map::Unknown;
};

/// "obstacle", "unknown" or "free".
const char* toString(CollisionCause::Map map);

/// The primitive the robot's body overlaps most deeply at `hit` (primitives of the world at the
/// collision), and the cells of the costmap `image` (rows x cols, DESIGN.md encoding, cell edge
/// resolution_m, egocentric at `sensed`: the pose of the last sensing before the colliding step)
/// that touch both the body's disk and that primitive's footprint. Throws Error when no
/// primitive overlaps the body.
CollisionCause diagnoseCollision(const sim::Scenario& scenario,
                                 const std::vector<sim::Primitive>& primitives,
                                 const sim::RobotBody& body, const sim::Pose2D& hit,
                                 const std::uint8_t* image, int rows, int cols,
                                 double resolution_m, const sim::Pose2D& sensed);

/// Collisions of one scenario, counted.
struct CollisionSummary {
  int collisions = 0;
  int in_costmap = 0;  ///< Map::Obstacle: the obstacle was in the costmap the policy acted on
  int unknown = 0;     ///< Map::Unknown: the robot drove into cells it had not seen
  int free = 0;        ///< Map::Free: seen as free (missed by the sensing, or moved)
  int elevated = 0;    ///< parts above the floor
  std::map<std::string, int> by_type;
};

CollisionSummary summarizeCollisions(const std::vector<CollisionCause>& causes);

/// One line: "N collisions: the costmap showed the obstacle in A, unknown cells in B, free cells
/// in C; D on parts above the floor; by type: desk 3, wall 1".
std::string collisionLine(const CollisionSummary& summary);

}  // namespace drqn::nav

/// @file world.hpp  The simulated world: vertical primitives (oriented boxes, upright
/// cylinders) in a Bullet collision world, with exact robot collision and clearance queries
/// and an analytic ray caster.
#pragma once

#include "drqn/perception/robot.hpp"
#include "drqn/sim/types.hpp"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace drqn::sim {

struct Scenario;

/// One solid: an extrusion of a 2D footprint over a height interval [z_min_m, z_max_m].
/// Box: a rectangle of half sizes (half_x_m, half_y_m) centred at (x_m, y_m) and rotated by
/// yaw_rad. Cylinder: a disc of radius half_x_m (half_y_m is ignored). World frame, metres.
struct Primitive {
  enum class Shape { Box, Cylinder };
  Shape shape = Shape::Box;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double half_x_m = 0.0;
  double half_y_m = 0.0;
  double z_min_m = 0.0;
  double z_max_m = 0.0;
  int obstacle = -1;  ///< index of the scenario obstacle it belongs to, -1 for arena walls

  /// Distance in the ground plane from (x, y) to the footprint, 0 inside. Metres.
  double footprintDistance(double x, double y) const;
  /// Axis-aligned bounds of the footprint: {x_min, y_min, x_max, y_max}, metres.
  std::array<double, 4> footprintBounds() const;
};

/// Geometry of the robot body for collision and clearance: an upright cylinder standing on
/// the ground.
using perception::RobotBody;

/// Result of an analytic ray cast. The ray is o + t*d with d not necessarily unit length, so
/// t is in units of |d| (with d = optical direction scaled to z = 1, t is the z-depth).
struct RayHit {
  double t = 0.0;                               ///< ray parameter of the first hit
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  ///< outward unit normal at the hit
  int primitive = -1;                           ///< index into primitives(), -1 = ground
};

/// A Bullet collision world built from a scenario: a ground slab (top at z = 0), the arena
/// walls and every obstacle expanded to primitives. Moving obstacles follow their waypoint
/// loops as a function of time (setTime). Not thread-safe; one World per environment.
class World {
 public:
  /// Builds the world of a scenario (validated first: throws Error on bad values).
  explicit World(const Scenario& scenario);
  ~World();
  World(World&&) noexcept;
  World& operator=(World&&) noexcept;
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// The primitives at the current time (walls first, then obstacles in scenario order).
  const std::vector<Primitive>& primitives() const { return current_; }
  /// True if some obstacle moves.
  bool hasMovingObstacles() const { return moving_; }
  /// Moves the moving obstacles to their positions at time t_s (seconds since reset) and
  /// updates the Bullet objects.
  void setTime(double t_s);
  double time() const { return time_s_; }

  /// Bullet contact test of the robot cylinder (full height, standing on the ground, ground
  /// excluded) against every obstacle and wall. Contacts with penetration depth below
  /// 1e-4 m (Bullet's numerical contact band) are ignored.
  bool collides(const Pose2D& pose, const RobotBody& body = {}) const;
  /// The same test in closed form: some primitive overlaps the body's height interval and its
  /// footprint is closer than the radius to the robot centre.
  bool collidesAnalytic(const Pose2D& pose, const RobotBody& body = {}) const;
  /// Exact Euclidean distance in 3D from the robot cylinder's surface to the nearest
  /// obstacle or wall (the ground excluded), 0 when they overlap. Metres. For two vertical
  /// extrusions it is hypot(footprint gap, height gap), computed per primitive.
  double clearance(const Pose2D& pose, const RobotBody& body = {}) const;

  /// Analytic first hit of the ray o + t*d, t in (0, t_max], against primitives and the
  /// ground plane z = 0. Returns false if nothing is hit. A ray starting inside a primitive
  /// hits it at t = 0.
  bool raycast(const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double t_max,
               RayHit& hit) const;
  /// Ray against one primitive only (same conventions); used by the camera's culled loop.
  static bool intersect(const Primitive& p, const Eigen::Vector3d& origin,
                        const Eigen::Vector3d& dir, double t_max, RayHit& hit);
  /// Bullet's closest-hit rayTest from `from` to `to` (the reference for the analytic
  /// caster). Returns the hit fraction in [0, 1] along the segment, or a negative value if
  /// nothing is hit.
  double rayTestBullet(const Eigen::Vector3d& from, const Eigen::Vector3d& to) const;

 private:
  struct Motion {
    std::vector<std::array<double, 2>> loop;  // closed polyline of centre offsets, metres
    std::vector<double> cumulative;           // arc length at each vertex
    double speed_mps = 0.0;
    std::vector<int> primitives;              // indices into base_/current_
  };
  struct Bullet;
  std::vector<Primitive> base_, current_;
  std::vector<Motion> motions_;
  bool moving_ = false;
  double time_s_ = 0.0;
  std::unique_ptr<Bullet> bullet_;
};

}  // namespace drqn::sim

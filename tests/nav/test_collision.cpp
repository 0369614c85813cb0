#include "drqn/nav/eval/collision.hpp"

#include "drqn/costmap/types.hpp"
#include "drqn/nav/eval/evaluate.hpp"
#include "drqn/sim/env.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace drqn::nav {
namespace {

constexpr double kPi = 3.14159265358979323846;

// A box primitive of obstacle 0 spanning x 0.8..1.2, y -0.2..0.2; the robot (radius 0.25) at
// (0.6, 0) overlaps it by 0.05 m.
struct Contact {
  sim::Scenario scenario;
  std::vector<sim::Primitive> primitives;
  sim::Pose2D hit{0.6, 0.0, 0.0};
  std::vector<std::uint8_t> image = std::vector<std::uint8_t>(60 * 60, costmap::FREE);
  Contact() {
    sim::ObstacleSpec box;
    box.type = sim::ObstacleType::Box;
    scenario.obstacles.push_back(box);
    sim::Primitive p;
    p.x_m = 1.0;
    p.half_x_m = p.half_y_m = 0.2;
    p.z_max_m = 0.5;
    p.obstacle = 0;
    primitives.push_back(p);
  }
  CollisionCause diagnose(const sim::Pose2D& sensed) const {
    return diagnoseCollision(scenario, primitives, sim::RobotBody{}, hit, image.data(), 60, 60, 0.1, sensed);
  }
};

TEST(CollisionCause, CellsUnderTheContactDecide) {
  Contact c;
  const sim::Pose2D origin{0.0, 0.0, 0.0};
  // World (0.85, 0.05), inside the box and 0.255 m from the robot's centre: row 21, column 29.
  c.image[21 * 60 + 29] = costmap::OBSTACLE;
  c.image[0] = costmap::UNKNOWN;  // far from the contact: no effect
  CollisionCause cause = c.diagnose(origin);
  EXPECT_EQ(cause.obstacle, 0);
  EXPECT_EQ(cause.type, "box");
  EXPECT_FALSE(cause.elevated);
  EXPECT_EQ(cause.map, CollisionCause::Map::Obstacle);
  c.image[21 * 60 + 29] = costmap::UNKNOWN;
  EXPECT_EQ(c.diagnose(origin).map, CollisionCause::Map::Unknown);
  c.image[21 * 60 + 29] = costmap::FOOTPRINT;
  EXPECT_EQ(c.diagnose(origin).map, CollisionCause::Map::Free);
  // An obstacle cell beside the box (world (0.85, 0.45)) is not under the contact.
  c.image[21 * 60 + 25] = costmap::OBSTACLE;
  EXPECT_EQ(c.diagnose(origin).map, CollisionCause::Map::Free);
}

TEST(CollisionCause, ImageIsReadInTheFrameOfTheSensingPose) {
  Contact c;
  // Sensed at (0.6, -1) facing +y: world (0.85, 0.05) is 1.05 m ahead and 0.25 m to the right,
  // row 19, column 32.
  const sim::Pose2D sensed{0.6, -1.0, 0.5 * kPi};
  c.image[19 * 60 + 32] = costmap::OBSTACLE;
  EXPECT_EQ(c.diagnose(sensed).map, CollisionCause::Map::Obstacle);
  EXPECT_EQ(c.diagnose(sim::Pose2D{}).map, CollisionCause::Map::Free);
}

TEST(CollisionCause, DeepestOverlapWinsAndWallsAreNamed) {
  Contact c;
  sim::Primitive wall;
  wall.x_m = 0.6;
  wall.y_m = -0.1;
  wall.half_x_m = 2.0;
  wall.half_y_m = 0.05;
  wall.z_max_m = 1.0;
  c.primitives.push_back(wall);  // 0.05 m from the centre: deeper than the box's 0.2
  const CollisionCause cause = c.diagnose(sim::Pose2D{});
  EXPECT_EQ(cause.obstacle, -1);
  EXPECT_EQ(cause.type, "wall");
}

TEST(CollisionCause, PartsAboveTheFloorAreElevated) {
  Contact c;
  c.primitives[0].z_min_m = 0.7;
  c.primitives[0].z_max_m = 0.75;
  EXPECT_TRUE(c.diagnose(sim::Pose2D{}).elevated);
  c.primitives[0].z_min_m = 1.4;  // above the robot's 1.35 m: no contact
  c.primitives[0].z_max_m = 1.5;
  EXPECT_THROW(c.diagnose(sim::Pose2D{}), Error);
}

TEST(CollisionCause, NoOverlapIsAnError) {
  Contact c;
  c.hit.x_m = 0.0;
  EXPECT_THROW(c.diagnose(sim::Pose2D{}), Error);
}

TEST(CollisionCause, SummaryCountsAndLine) {
  CollisionCause a, b, w;
  a.type = "desk";
  a.elevated = true;
  a.map = CollisionCause::Map::Obstacle;
  b.type = "desk";
  b.map = CollisionCause::Map::Unknown;
  w.map = CollisionCause::Map::Free;
  const CollisionSummary s = summarizeCollisions({a, b, w});
  EXPECT_EQ(s.collisions, 3);
  EXPECT_EQ(s.in_costmap, 1);
  EXPECT_EQ(s.unknown, 1);
  EXPECT_EQ(s.free, 1);
  EXPECT_EQ(s.elevated, 1);
  EXPECT_EQ(collisionLine(s),
            "3 collisions: the costmap showed the obstacle in 1, unknown cells in 1, free cells in 1; "
            "1 on parts above the floor; by type: desk 2, wall 1");
}

// Episodes in an empty 10 m arena, driving straight ahead (action 24, 0.6 m/s) from (-2, 0).
sim::EnvConfig arenaWith(const sim::ObstacleSpec& obstacle) {
  sim::Scenario s;
  s.name = "one-obstacle";
  s.arena.size_x_m = s.arena.size_y_m = 10.0;
  s.start_x_m = -2.0;
  s.goal_x_m = 3.0;
  s.obstacles.push_back(obstacle);
  sim::EnvConfig env;
  env.noise.enabled = false;
  env.scenario.fixed = s;
  return env;
}

CollisionCause driveInto(const sim::ObstacleSpec& obstacle) {
  EvalOptions opt;
  opt.episodes = 1;
  opt.threads = 1;
  const auto r = runEpisodes(arenaWith(obstacle), ScriptedPolicy({24}), opt);
  EXPECT_EQ(r.size(), 1u);
  EXPECT_TRUE(r[0].collision);
  EXPECT_TRUE(r[0].cause.has_value());
  return r[0].cause.value_or(CollisionCause{});
}

TEST(CollisionCause, AnObstacleSeenAheadIsInTheCostmap) {
  sim::ObstacleSpec box;
  box.type = sim::ObstacleType::Box;
  box.x_m = -0.2;  // front face 1.6 m ahead of the start
  box.size_x_m = box.size_y_m = 0.4;
  box.height_m = 0.5;
  const CollisionCause cause = driveInto(box);
  EXPECT_EQ(cause.obstacle, 0);
  EXPECT_EQ(cause.type, "box");
  EXPECT_FALSE(cause.elevated);
  EXPECT_EQ(cause.map, CollisionCause::Map::Obstacle);
}

TEST(CollisionCause, AnObstacleInTheBlindZoneIsUnknown) {
  sim::ObstacleSpec box;
  box.type = sim::ObstacleType::Box;
  box.x_m = -1.35;  // front face 0.45 m ahead: nearer than the camera's 0.8 m
  box.size_x_m = box.size_y_m = 0.4;
  box.height_m = 0.5;
  const CollisionCause cause = driveInto(box);
  EXPECT_EQ(cause.obstacle, 0);
  EXPECT_EQ(cause.map, CollisionCause::Map::Unknown);
}

TEST(CollisionCause, ADeskTopIsElevatedAndSeen) {
  sim::ObstacleSpec desk;
  desk.type = sim::ObstacleType::Desk;
  desk.x_m = 0.5;  // a 1.2 m wide desk across the path, its edge 1.9 m ahead
  desk.size_x_m = 0.8;
  desk.size_y_m = 1.2;
  desk.yaw_deg = 0;
  desk.height_m = 0.75;
  const CollisionCause cause = driveInto(desk);
  EXPECT_EQ(cause.type, "desk");
  EXPECT_TRUE(cause.elevated);
  EXPECT_EQ(cause.map, CollisionCause::Map::Obstacle);
}

}  // namespace
}  // namespace drqn::nav

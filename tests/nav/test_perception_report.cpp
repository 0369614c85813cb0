// The perception report on hand-built scenes: exact cell counts of tables the camera sees and
// does not see, shown free, as obstacles or outside the costmap.
#include "drqn/nav/eval/perception_report.hpp"

#include "drqn/core/math.hpp"
#include "drqn/costmap/types.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace drqn::nav {
namespace {

sim::Primitive box(double x, double y, double half, double z_min, double z_max) {
  sim::Primitive p;
  p.x_m = x;
  p.y_m = y;
  p.half_x_m = p.half_y_m = half;
  p.z_min_m = z_min;
  p.z_max_m = z_max;
  p.obstacle = 0;
  return p;
}

// In the robot frame of a robot at the origin facing +x (turned by `yaw` about the origin, a
// multiple of 90 degrees so that the boxes keep their cells on the world grid):
//  A: a table top 0.70-0.75 m high, 1.78-2.22 m ahead: in the view of the camera (0.6 m high,
//     pitched 5 deg down), 6 x 6 true cells of 0.1 m;
//  B: a slab 1.10-1.15 m high, 0.98-1.42 m ahead: above the view, 6 x 6 cells;
//  C: a low box 0.3-0.5 m high, 3.38-3.62 m ahead: in view but beyond the 6 m costmap, 4 x 4.
std::vector<sim::Primitive> scene(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  auto at = [&](double ahead, double half, double z0, double z1) { return box(c * ahead, s * ahead, half, z0, z1); };
  return {at(2.0, 0.22, 0.70, 0.75), at(1.2, 0.22, 1.10, 1.15), at(3.5, 0.12, 0.3, 0.5)};
}

constexpr int kRows = 60, kCols = 60;  // the default 6 m costmap at 0.1 m

TEST(PerceptionReport, CountsTheCellsOfTablesInAndOutOfView) {
  for (double yaw : {0.0, 0.5 * core::kPi, core::kPi, -0.5 * core::kPi}) {  // the scene turns with the robot
    perception::SensingConfig sensing;
    PerceptionAuditor auditor(sensing, 3.5);
    const std::vector<std::uint8_t> free_map(kRows * kCols, costmap::FREE);
    const core::Pose2D pose{0.0, 0.0, yaw};
    for (int k = 0; k < 3; ++k) auditor.observe(scene(yaw), pose, free_map.data(), kRows, kCols);
    const auto& r = auditor.report();
    SCOPED_TRACE(yaw);
    // A is in view from the first frame: seen (>= 3 frames) at the third step only.
    EXPECT_EQ(r.cells[1][PerceptionReport::Free], 36);
    // B never is; A's first two steps too.
    EXPECT_EQ(r.cells[0][PerceptionReport::Free], 36 * 3 + 36 * 2);
    // C lies outside the costmap: shown unknown.
    EXPECT_EQ(r.cells[0][PerceptionReport::Unknown], 16 * 2);
    EXPECT_EQ(r.cells[1][PerceptionReport::Unknown], 16);
    EXPECT_EQ(r.cells[0][PerceptionReport::Obstacle] + r.cells[1][PerceptionReport::Obstacle], 0);
    EXPECT_EQ(r.totalCells(), (36 + 36 + 16) * 3);
    EXPECT_EQ(r.totalCollisions(), 0);
  }
}

TEST(PerceptionReport, CountsOnlyTheCellsNearTheRobot) {
  // Within 0.25 + 1.0 m of the robot: B's cells up to 1.25 m ahead (x = 0.95, 1.05, 1.15,
  // 1.25 at |y| <= 0.25 within the disk) and none of A's or C's.
  perception::SensingConfig sensing;
  PerceptionAuditor auditor(sensing, 1.0);
  const std::vector<std::uint8_t> map(kRows * kCols, costmap::OBSTACLE);
  auditor.observe(scene(0.0), core::Pose2D{}, map.data(), kRows, kCols);
  int expected = 0;
  for (double x : {0.95, 1.05, 1.15, 1.25, 1.35, 1.45})
    for (double y : {-0.25, -0.15, -0.05, 0.05, 0.15, 0.25}) expected += std::hypot(x, y) <= 1.25;
  EXPECT_EQ(auditor.report().cells[0][PerceptionReport::Obstacle], expected);
  EXPECT_EQ(auditor.report().totalCells(), expected);
}

TEST(PerceptionReport, ShowsWhatTheCostmapShowed) {
  // The costmap shows A's cells (rows 7-12 from the top at 0.1 m: 2.25 down to 1.75 m ahead,
  // columns 27-32: y from 0.25 to -0.25) as obstacles, the rest unknown.
  perception::SensingConfig sensing;
  PerceptionAuditor auditor(sensing, 3.5);
  std::vector<std::uint8_t> map(kRows * kCols, costmap::UNKNOWN);
  for (int r = 7; r <= 12; ++r)
    for (int c = 27; c <= 32; ++c) map[static_cast<std::size_t>(r * kCols + c)] = costmap::OBSTACLE;
  for (int k = 0; k < 3; ++k) auditor.observe(scene(0.0), core::Pose2D{}, map.data(), kRows, kCols);
  const auto& r = auditor.report();
  EXPECT_EQ(r.cells[1][PerceptionReport::Obstacle], 36);
  EXPECT_EQ(r.cells[0][PerceptionReport::Obstacle], 36 * 2);
  EXPECT_EQ(r.cells[0][PerceptionReport::Unknown], 36 * 3 + 16 * 2);
  EXPECT_EQ(r.cells[1][PerceptionReport::Unknown], 16);
}

TEST(PerceptionReport, ClassifiesCollisionsBySeenAndShown) {
  perception::SensingConfig sensing;
  PerceptionAuditor auditor(sensing, 0.5);
  const std::vector<std::uint8_t> free_map(kRows * kCols, costmap::FREE);
  for (int k = 0; k < 3; ++k) auditor.observe(scene(0.0), core::Pose2D{}, free_map.data(), kRows, kCols);
  // Into B (never in view), shown free: not a perception bug of the filters, the camera never saw it.
  auditor.collision(scene(0.0), core::Pose2D{0.8, 0.0, 0.0}, free_map.data(), kRows, kCols, core::Pose2D{});
  // Into A (in view for 3 frames), shown free: a perception bug.
  auditor.collision(scene(0.0), core::Pose2D{1.6, 0.0, 0.0}, free_map.data(), kRows, kCols, core::Pose2D{});
  // Into A, shown as an obstacle: the policy's.
  const std::vector<std::uint8_t> full(kRows * kCols, costmap::OBSTACLE);
  auditor.collision(scene(0.0), core::Pose2D{1.6, 0.0, 0.0}, full.data(), kRows, kCols, core::Pose2D{});
  const auto& r = auditor.report();
  EXPECT_EQ(r.collisions[0][PerceptionReport::Free], 1);
  EXPECT_EQ(r.collisions[1][PerceptionReport::Free], 1);
  EXPECT_EQ(r.collisions[1][PerceptionReport::Obstacle], 1);
  EXPECT_EQ(r.totalCollisions(), 3);
}

}  // namespace
}  // namespace drqn::nav

// Small worlds drawn as ASCII: the column projection of points into cells, with clearing off
// so that only marking is seen. '#' OBSTACLE, '.' FREE, '?' UNKNOWN, 'o' FOOTPRINT.
#include "costmap_test_util.hpp"

#include <limits>

namespace drqn::costmap::test {
namespace {

const pointcloud::DepthCamera kCamera;

TEST(CostmapMarking, FreshMapIsUnknownWithFootprint) {
  LocalCostmap map;
  ASSERT_EQ(map.rows(), 60);
  ASSERT_EQ(map.cols(), 60);
  expectRegion(map, 27, 27,
               {"??????",  //
                "?oooo?",  //
                "?oooo?",  //
                "?oooo?",  //
                "?oooo?",  //
                "??????"});
  EXPECT_EQ(countOf(map, FOOTPRINT), 16);
  EXPECT_EQ(countOf(map, UNKNOWN), 3600 - 16);
}

TEST(CostmapMarking, WallTwoMetresAhead) {
  LocalCostmap map(markOnly());
  // A wall face 2.0-2.05 m ahead, 2 m wide, 0.1-0.9 m high.
  map.update(cloudOf(slab(2.0, 2.05, -1.0, 1.0, {0.1, 0.3, 0.5, 0.7, 0.9})), {}, kCamera);
  expectRegion(map, 8, 18,
               {"????????????????????????",  //
                "??####################??",  // row 9: x in [2.0, 2.1)
                "????????????????????????"});
  EXPECT_EQ(countOf(map, OBSTACLE), 20);
  EXPECT_EQ(countOf(map, FREE), 0);
}

TEST(CostmapMarking, TableTopAndLegElsewhereAreObstacles) {
  LocalCostmap map(markOnly());
  // A desk top at 0.75 m over x in [1.2, 1.6), y in [0.6, 1.0) with the floor visible below
  // it, and a leg (0.05-0.7 m) elsewhere, at (2.05, -0.55).
  auto pts = slab(1.2, 1.6, 0.6, 1.0, {0.75, 0.0});
  append(pts, {{2.05f, -0.55f, 0.05f}, {2.05f, -0.55f, 0.3f}, {2.05f, -0.55f, 0.7f}});
  map.update(cloudOf(pts), {}, kCamera);
  expectRegion(map, 8, 19,
               {"??????????????????",  //
                "????????????????#?",  // row 9: the leg (column 35)
                "??????????????????",  //
                "??????????????????",  //
                "??????????????????",  //
                "??????????????????",  //
                "?####?????????????",  // rows 14-17: the top's columns 20-23
                "?####?????????????",  //
                "?####?????????????",  //
                "?####?????????????",  //
                "??????????????????"});
  EXPECT_EQ(countOf(map, OBSTACLE), 17);
}

TEST(CostmapMarking, FloorOnlyIsFree) {
  LocalCostmap map(markOnly());
  map.update(cloudOf(slab(1.0, 2.0, -0.5, 0.5, {0.0, 0.04})), {}, kCamera);
  expectRegion(map, 9, 24,
               {"????????????",  //
                "?..........?",  // rows 10-19: x in [1.0, 2.0)
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "?..........?",  //
                "????????????"});
  EXPECT_EQ(countOf(map, FREE), 100);
  EXPECT_EQ(countOf(map, OBSTACLE), 0);
}

TEST(CostmapMarking, HeightThresholds) {
  LocalCostmap map(markOnly());
  map.update(cloudOf({{1.05f, 0.05f, 0.049f},    // floor: FREE (col 29)
                      {1.05f, -0.15f, 0.05f},    // lowest obstacle height (col 31)
                      {1.05f, -0.35f, 1.35f},    // highest obstacle height (col 33)
                      {1.05f, -0.55f, 1.351f},   // above the robot: ignored (col 35)
                      {1.05f, -0.75f, -0.2f}}),  // below the floor: floor (col 37)
             {}, kCamera);
  expectRegion(map, 18, 28,
               {"???????????",  //
                "?.?#?#???.?",  // row 19: x in [1.0, 1.1)
                "???????????"});
  EXPECT_EQ(countOf(map, OBSTACLE), 2);
  EXPECT_EQ(countOf(map, FREE), 2);
}

TEST(CostmapMarking, PointsBehindTheRobot) {
  LocalCostmap map(markOnly());
  map.update(cloudOf({{-1.55f, 0.25f, 0.3f}, {-2.95f, -2.95f, 0.2f}, {-0.75f, 1.25f, 0.0f}}), {},
             kCamera);
  EXPECT_EQ(map.at(45, 27), OBSTACLE);
  EXPECT_EQ(map.at(59, 59), OBSTACLE);
  EXPECT_EQ(map.at(37, 17), FREE);
  EXPECT_EQ(countOf(map, OBSTACLE), 2);
  EXPECT_EQ(countOf(map, FREE), 1);
}

TEST(CostmapMarking, CellBoundariesAndNegativeCoordinatesUseFloor) {
  LocalCostmap map(markOnly());
  map.update(cloudOf({{2.0f, 0.0f, 0.3f},      // x = 2.0 is in [2.0, 2.1): row 9, col 29
                      {-0.5f, -0.5f, 0.3f},    // floor(-5) = -5: row 34, col 34
                      {-0.25f, -0.05f, 0.3f},  // floor(-2.5) = -3 -> row 32; y -> col 30
                      {2.95f, 2.95f, 0.3f},    // row 0, col 0
                      {-3.0f, -3.0f, 0.3f},    // -3.0 is inside: row 59, col 59
                      {0.0f, -3.0f, 0.3f},     // row 29, col 59
                      {3.0f, 0.0f, 0.3f},      // x = 3.0 is outside the window
                      {0.0f, 3.0f, 0.3f}}),    // y = 3.0 is outside the window
             {}, kCamera);
  EXPECT_EQ(map.at(9, 29), OBSTACLE);
  EXPECT_EQ(map.at(10, 29), UNKNOWN);  // (3 - x)/0.1 floored would put it here
  EXPECT_EQ(map.at(34, 34), OBSTACLE);
  EXPECT_EQ(map.at(32, 30), OBSTACLE);
  EXPECT_EQ(map.at(31, 29), FOOTPRINT);  // truncation toward zero would have marked it
  EXPECT_EQ(map.at(0, 0), OBSTACLE);
  EXPECT_EQ(map.at(59, 59), OBSTACLE);
  EXPECT_EQ(map.at(29, 59), OBSTACLE);
  EXPECT_EQ(countOf(map, OBSTACLE), 6);
}

TEST(CostmapMarking, CellOfFollowsTheImageOrientation) {
  LocalCostmap map;
  int r = -1, c = -1;
  ASSERT_TRUE(map.cellOf(2.95, 2.95, r, c));
  EXPECT_EQ(r, 0);
  EXPECT_EQ(c, 0);
  ASSERT_TRUE(map.cellOf(0.0, 0.0, r, c));
  EXPECT_EQ(r, 29);
  EXPECT_EQ(c, 29);
  ASSERT_TRUE(map.cellOf(-0.01, -0.01, r, c));
  EXPECT_EQ(r, 30);
  EXPECT_EQ(c, 30);
  ASSERT_TRUE(map.cellOf(-3.0, -3.0, r, c));
  EXPECT_EQ(r, 59);
  EXPECT_EQ(c, 59);
  EXPECT_FALSE(map.cellOf(3.0, 0.0, r, c));
  EXPECT_FALSE(map.cellOf(0.0, -3.0001, r, c));
}

TEST(CostmapMarking, ObstacleOverFootprintStaysObstacle) {
  LocalCostmap map(markOnly());
  map.update(cloudOf({{0.05f, 0.05f, 0.5f}, {-0.15f, -0.15f, 0.0f}}), {}, kCamera);
  EXPECT_EQ(map.at(29, 29), OBSTACLE);
  EXPECT_EQ(map.at(31, 31), FOOTPRINT);  // free under the robot: drawn as footprint
  EXPECT_EQ(countOf(map, FOOTPRINT), 15);
}

TEST(CostmapMarking, NonFiniteAndOutOfWindowPointsAreSkipped) {
  LocalCostmap map(markOnly());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  map.update(cloudOf({{nan, 0.f, 0.3f}, {1.05f, nan, 0.3f}, {1.05f, 0.05f, nan},
                      {inf, 0.f, 0.3f}, {10.f, 0.f, 0.3f}, {1.05f, 0.05f, 0.3f}}),
             {}, kCamera);
  EXPECT_EQ(countOf(map, OBSTACLE), 1);
  EXPECT_EQ(map.at(19, 29), OBSTACLE);
}

TEST(CostmapMarking, OtherSizesKeepTheOrientationRule) {
  CostmapConfig cfg = markOnly();
  cfg.size_m = 4.0;
  cfg.resolution_m = 0.2;
  LocalCostmap map(cfg);
  ASSERT_EQ(map.rows(), 20);
  map.update(cloudOf({{1.9f, 1.9f, 0.3f}, {-0.1f, 0.1f, 0.3f}}), {}, kCamera);
  EXPECT_EQ(map.at(0, 0), OBSTACLE);
  EXPECT_EQ(map.at(10, 9), OBSTACLE);
  // The 0.25 m circle holds the four central cell centres; the obstacle covers one of them.
  EXPECT_EQ(countOf(map, FOOTPRINT), 3);
}

}  // namespace
}  // namespace drqn::costmap::test

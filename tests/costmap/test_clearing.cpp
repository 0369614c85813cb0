// Clearing by raytracing from the camera: what the camera saw through, within its field of
// view and valid depth range, becomes FREE; nothing else does.
#include "costmap_test_util.hpp"

namespace drqn::costmap::test {
namespace {

const pointcloud::DepthCamera kCamera;  // Kinect v1 defaults: 57 x 43 deg, 0.8-4.0 m

TEST(CostmapClearing, ObstacleThatMovedAwayIsCleared) {
  LocalCostmap map;
  map.update(cloudOf(slab(2.0, 2.1, -0.2, 0.2, {0.1, 0.2, 0.3, 0.4, 0.5})), {}, kCamera);
  expectRegion(map, 9, 27, {"?####?"});
  // The box is gone: the camera now sees the floor behind its old place.
  map.update(cloudOf(slab(2.4, 2.9, -0.4, 0.4, {0.0})), {}, kCamera, 0.2);
  expectRegion(map, 9, 27, {"......"});
  EXPECT_EQ(countOf(map, OBSTACLE), 0);
}

TEST(CostmapClearing, ObstacleOutsideTheFieldOfViewOrTooNearIsKept) {
  LocalCostmap map;
  // Far to the left (azimuth 61 deg, outside the 57 deg field of view), and 0.45 m ahead
  // (nearer than the 0.8 m minimum depth).
  map.update(cloudOf({{0.85f, 1.55f, 0.2f}, {0.85f, 1.55f, 0.4f}, {0.45f, 0.05f, 0.3f}}), {},
             kCamera);
  ASSERT_EQ(map.at(21, 14), OBSTACLE);
  ASSERT_EQ(map.at(25, 29), OBSTACLE);
  // Floor seen everywhere within the field of view.
  map.update(cloudOf(slab(0.8, 3.0, -1.6, 1.6, {0.0})), {}, kCamera, 0.2);
  EXPECT_EQ(map.at(21, 14), OBSTACLE);
  EXPECT_EQ(map.at(25, 29), OBSTACLE);
  EXPECT_EQ(countOf(map, OBSTACLE), 2);
}

TEST(CostmapClearing, TableTopIsNotErasedByRaysPassingUnderIt) {
  LocalCostmap map;
  map.update(cloudOf(slab(1.5, 1.8, -0.2, 0.2, {0.75})), {}, kCamera);
  expectRegion(map, 11, 27, {"??????", "?####?", "?####?", "?####?"});
  // Nearer now the top is out of view; the floor under and behind it is seen.
  map.update(cloudOf(slab(1.0, 2.6, -0.4, 0.4, {0.0})), {}, kCamera, 0.2);
  expectRegion(map, 11, 27, {"......", ".####.", ".####.", ".####.", "......"});
}

TEST(CostmapClearing, RaysClearOnlyWithinTheFieldOfViewAndValidRange) {
  LocalCostmap map;
  // A wall 2.5 m ahead and no floor points: any FREE cell comes from raytracing.
  map.update(cloudOf(slab(2.5, 2.55, -1.2, 1.2, {0.2, 0.4, 0.6, 0.8, 1.0})), {}, kCamera);
  EXPECT_EQ(map.at(4, 29), OBSTACLE);   // the wall, x in [2.5, 2.6)
  EXPECT_EQ(map.at(14, 29), FREE);      // seen through, 1.5 m ahead
  EXPECT_EQ(map.at(14, 22), FREE);      // 1.5 m ahead, 0.65 m left
  EXPECT_EQ(map.at(2, 29), UNKNOWN);    // behind the wall
  EXPECT_EQ(map.at(25, 29), UNKNOWN);   // nearer than the minimum depth
  EXPECT_EQ(map.at(20, 5), UNKNOWN);    // outside the field of view
  EXPECT_EQ(map.at(45, 29), UNKNOWN);   // behind the robot
  const double half_fov = 0.5 * kCamera.hfov_rad;
  int free_cells = 0;
  for (int r = 0; r < 60; ++r) {
    for (int c = 0; c < 60; ++c) {
      if (map.at(r, c) != FREE) continue;
      ++free_cells;
      // Some corner of the cell lies in the wedge, beyond 0.6 m (0.8 m depth, pitched).
      bool in_wedge = false;
      double max_x = -10;
      for (int dr = 0; dr <= 1; ++dr) {
        for (int dc = 0; dc <= 1; ++dc) {
          const double x = 3.0 - 0.1 * (r + dr), y = 3.0 - 0.1 * (c + dc);
          max_x = std::max(max_x, x);
          if (x > 0 && std::abs(std::atan2(y, x)) <= half_fov + 1e-9) in_wedge = true;
        }
      }
      EXPECT_TRUE(in_wedge) << "FREE cell (" << r << ", " << c << ") outside the field of view";
      EXPECT_GE(max_x, 0.6) << "FREE cell (" << r << ", " << c << ") in the near blind zone";
    }
  }
  EXPECT_GT(free_cells, 150);
}

TEST(CostmapClearing, RaysStopBeforeTheObstacleTheyHit) {
  LocalCostmap map;
  map.update(cloudOf(slab(2.0, 2.1, -0.5, 0.5, {0.2, 0.4})), {}, kCamera);
  // The same wall seen again from the same place keeps every one of its cells.
  map.update(cloudOf(slab(2.0, 2.1, -0.5, 0.5, {0.2, 0.4})), {}, kCamera, 0.2);
  expectRegion(map, 8, 24,
               {"????????????",  // behind the wall
                "?##########?",  // the wall, x in [2.0, 2.1)
                "?..........?"});
}

TEST(CostmapClearing, HeightMarginKeepsAStepUnderGrazingRays) {
  // A step one memory cell deep, its points 0.055-0.075 m high (face and top, depth noise),
  // then the floor behind it: the rays to x = 2.325 m pass 0.071-0.084 m over the step's
  // cell, inside its heights but above their middle (0.065 m).
  const auto step = cloudOf(slab(2.0, 2.05, -0.2, 0.2, {0.055, 0.075}));
  const auto floor = cloudOf(slab(2.3, 2.35, -0.2, 0.2, {0.0}));
  for (const double margin : {0.0, 0.02}) {
    CostmapConfig config;
    config.clearing_height_margin_m = margin;
    LocalCostmap map(config);
    map.update(step, {}, kCamera);
    expectRegion(map, 9, 27, {"?####?"});
    map.update(floor, {}, kCamera, 0.2);
    expectRegion(map, 9, 28, {margin > 0 ? "####" : "...."});
  }
  // With the margin a box that moved away, and a lone point (a band of one height), are
  // still cleared by the rays that pass through them.
  CostmapConfig with_margin;
  with_margin.clearing_height_margin_m = 0.02;
  LocalCostmap map(with_margin);
  map.update(cloudOf(slab(2.0, 2.1, -0.2, 0.2, {0.1, 0.2, 0.3, 0.4, 0.5})), {}, kCamera);
  map.update(cloudOf(slab(2.4, 2.9, -0.4, 0.4, {0.0})), {}, kCamera, 0.2);
  expectRegion(map, 9, 27, {"......"});
  LocalCostmap speck(with_margin);
  // One point 0.3 m high at 2.025 m; the ray to the floor at x = 4.05 m crosses it at 0.3 m.
  speck.update(cloudOf({{2.025f, 0.025f, 0.3f}}), {}, kCamera);
  ASSERT_EQ(speck.at(9, 29), OBSTACLE);
  speck.update(cloudOf({{4.05f, 0.05f, 0.0f}}), {}, kCamera, 0.2);
  EXPECT_EQ(speck.at(9, 29), FREE);
}

TEST(CostmapClearing, ClearingCanBeSwitchedOff) {
  LocalCostmap map(markOnly());
  map.update(cloudOf(slab(2.0, 2.1, -0.2, 0.2, {0.3})), {}, kCamera);
  map.update(cloudOf(slab(2.4, 2.9, -0.4, 0.4, {0.0})), {}, kCamera, 0.2);
  expectRegion(map, 9, 27, {"?####?"});
  EXPECT_EQ(map.at(14, 29), UNKNOWN);
}

TEST(CostmapClearing, MountedCameraRaysStartAtTheCamera) {
  // A wall 2.5 m ahead. Seen from the centre, the cell 2.05 m ahead and 0.85 m right is at
  // azimuth 22.5 deg (inside the view); from a camera mounted 0.5 m left it is at 33 deg.
  const auto wall = cloudOf(slab(2.5, 2.55, -1.5, 1.5, {0.3}));
  LocalCostmap centred;
  centred.update(wall, {}, kCamera);
  EXPECT_EQ(centred.at(9, 38), FREE);
  pointcloud::DepthCamera cam;
  cam.mount.y_m = 0.5;
  LocalCostmap shifted;
  shifted.update(wall, {}, cam);
  EXPECT_EQ(shifted.at(9, 38), UNKNOWN);
  EXPECT_EQ(shifted.at(14, 24), FREE);  // 1.55 m ahead of the camera
}

}  // namespace
}  // namespace drqn::costmap::test

// The 2D-slice option (slice_2d): only points in a thin horizontal band at the camera's height
// mark obstacles, what a planar laser would see. '#' OBSTACLE, '.' FREE, '?' UNKNOWN.
#include "costmap_test_util.hpp"

#include <yaml-cpp/yaml.h>

namespace drqn::costmap::test {
namespace {

const pointcloud::DepthCamera kCamera;

CostmapConfig sliced(CostmapConfig c) {
  c.slice_2d = true;
  c.slice_min_height_m = 0.55;
  c.slice_max_height_m = 0.65;
  return c;
}

// A table top (0.72 m and 0.75 m, its edge and top) over x in [1.2, 1.6), y in [0.6, 1.0),
// rows 14-17 and columns 20-23, the floor visible under it, and one thin central leg at
// (1.35, 0.75) (row 16, column 22) with points from 0.05 m to 0.7 m.
std::vector<P> tableWithLeg() {
  auto pts = slab(1.2, 1.6, 0.6, 1.0, {0.72, 0.75, 0.0});
  for (double z : {0.05, 0.2, 0.4, 0.6, 0.7}) pts.push_back({1.35f, 0.75f, static_cast<float>(z)});
  return pts;
}

TEST(CostmapSlice, TableTopIsAnObstacleIn3DButOnlyTheLegIn2D) {
  LocalCostmap full(markOnly());
  full.update(cloudOf(tableWithLeg()), {}, kCamera);
  expectRegion(full, 13, 19,
               {"??????",  //
                "?####?",  // rows 14-17: the top's columns 20-23
                "?####?",  //
                "?####?",  //
                "?####?",  //
                "??????"});
  EXPECT_EQ(countOf(full, OBSTACLE), 16);

  LocalCostmap flat(sliced(markOnly()));
  flat.update(cloudOf(tableWithLeg()), {}, kCamera);
  expectRegion(flat, 13, 19,
               {"??????",  //
                "?....?",  // the floor under the top is FREE
                "?....?",  //
                "?..#.?",  // row 16, column 22: the leg (its 0.6 m point)
                "?....?",  //
                "??????"});
  EXPECT_EQ(countOf(flat, OBSTACLE), 1);
  EXPECT_EQ(flat.at(16, 22), OBSTACLE);
  EXPECT_EQ(countOf(flat, FREE), 15);
}

TEST(CostmapSlice, BandEdgesAreInclusiveAndLowStepsVanish) {
  // A low step (0.1 m), points exactly on both band edges, and one just above the band.
  LocalCostmap flat(sliced(markOnly()));
  flat.update(cloudOf({{2.05f, 0.05f, 0.1f},      // row 9, column 29: below the band
                       {2.05f, -0.05f, 0.55f},    // row 9, column 30: lower edge
                       {2.05f, -0.15f, 0.65f},    // row 9, column 31: upper edge
                       {2.05f, -0.25f, 0.66f}}),  // row 9, column 32: above the band
              {}, kCamera);
  expectRegion(flat, 9, 28, {"??##??"});
  EXPECT_EQ(countOf(flat, OBSTACLE), 2);
}

TEST(CostmapSlice, ClearingIsTheSame) {
  // With raytrace clearing on, the 2D map's FREE cells are the 3D map's plus the cells of the
  // table top that only the floor under it marks; nothing else differs.
  LocalCostmap full;
  LocalCostmap flat(sliced(CostmapConfig{}));
  auto pts = tableWithLeg();
  append(pts, slab(0.8, 2.8, -1.0, 1.0, {0.0}, 0.1));  // floor ahead: rays to clear along
  full.update(cloudOf(pts), {}, kCamera);
  flat.update(cloudOf(pts), {}, kCamera);
  int only_flat_free = 0;
  for (int r = 0; r < full.rows(); ++r) {
    for (int c = 0; c < full.cols(); ++c) {
      const bool top = r >= 14 && r <= 17 && c >= 20 && c <= 23;
      if (top && !(r == 16 && c == 22)) {
        EXPECT_EQ(full.at(r, c), OBSTACLE) << r << "," << c;
        EXPECT_EQ(flat.at(r, c), FREE) << r << "," << c;
        ++only_flat_free;
      } else {
        EXPECT_EQ(full.at(r, c), flat.at(r, c)) << r << "," << c;
      }
    }
  }
  EXPECT_EQ(only_flat_free, 15);
  EXPECT_EQ(flat.at(16, 22), OBSTACLE);
}

TEST(CostmapSlice, YamlKeysAndValidation) {
  const CostmapConfig c =
      CostmapConfig::fromYaml(YAML::Load("{slice_2d: true, slice_min_height: 0.5, slice_max_height: 0.7}"));
  EXPECT_TRUE(c.slice_2d);
  EXPECT_DOUBLE_EQ(c.slice_min_height_m, 0.5);
  EXPECT_DOUBLE_EQ(c.slice_max_height_m, 0.7);
  EXPECT_FALSE(CostmapConfig::fromYaml(YAML::Load("{size: 6.0}")).slice_2d);
  auto message = [](const char* yaml) {
    try {
      CostmapConfig::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{slice_2d: true, slice_min_height: 0.01}").find("slice_min_height_m"), std::string::npos);
  EXPECT_NE(message("{slice_2d: true, slice_max_height: 1.5}").find("slice_max_height_m"), std::string::npos);
  EXPECT_NE(message("{slice_2d: true, slice_min_height: 0.6, slice_max_height: 0.6}").find("slice_max_height_m"),
            std::string::npos);
  EXPECT_NE(message("{slice_2d: maybe}").find("slice_2d"), std::string::npos);
  // Out-of-range bounds are only checked when the slice is on.
  EXPECT_NO_THROW(CostmapConfig::fromYaml(YAML::Load("{slice_2d: false, slice_max_height: 2.0}")));
  // They are finite even then.
  EXPECT_NE(message("{slice_2d: false, slice_max_height: .inf}").find("slice_max_height_m"), std::string::npos);
}

}  // namespace
}  // namespace drqn::costmap::test

// Configuration, bad input, decay, exports (image, tensor) and the frame stack.
#include "costmap_test_util.hpp"

#include <yaml-cpp/yaml.h>

#include <cstring>
#include <limits>

namespace drqn::costmap::test {
namespace {

const pointcloud::DepthCamera kCamera;

std::vector<std::uint8_t> snapshot(const LocalCostmap& map) {
  return {map.data(), map.data() + map.rows() * map.cols()};
}

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CostmapInput, NonFinitePoseThrowsAndLeavesTheMapUnchanged) {
  LocalCostmap map;
  map.update(cloudOf(slab(2.0, 2.1, -0.2, 0.2, {0.3})), {0.5, 0.5, 0.1}, kCamera);
  const auto before = snapshot(map);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Pose2D bad : {Pose2D{nan, 0, 0}, Pose2D{0, inf, 0}, Pose2D{0, 0, nan}}) {
    const std::string msg = errorOf([&] { map.update({}, bad, kCamera); });
    EXPECT_NE(msg.find("not finite"), std::string::npos) << msg;
    EXPECT_NE(msg.find("pose"), std::string::npos) << msg;
  }
  EXPECT_EQ(snapshot(map), before);
  EXPECT_DOUBLE_EQ(map.pose().x_m, 0.5);
  EXPECT_THROW(map.update({}, {}, kCamera, nan), Error);
  EXPECT_EQ(snapshot(map), before);
}

TEST(CostmapInput, EmptyCloudOnlyRolls) {
  LocalCostmap fresh;
  fresh.update({}, {1.0, 2.0, 3.0}, kCamera);
  EXPECT_TRUE(fresh.hasPose());
  EXPECT_EQ(countOf(fresh, UNKNOWN), 3600 - 16);
  LocalCostmap map;
  map.update(cloudOf(slab(1.5, 2.5, -0.5, 0.5, {0.0, 0.3})), {}, kCamera);
  const auto before = snapshot(map);
  map.update({}, {}, kCamera, 1.0);  // same pose: nothing rolls, nothing is cleared
  EXPECT_EQ(snapshot(map), before);
  LocalCostmap moved = map;
  moved.update(pointcloud::Cloud{}, {0.1, 0, 0}, kCamera, 2.0);
  EXPECT_EQ(countOf(moved, OBSTACLE), countOf(map, OBSTACLE));
  EXPECT_EQ(moved.at(20, 29), map.at(19, 29));
}

TEST(CostmapInput, DecreasingStampAndBadCameraThrow) {
  LocalCostmap map;
  map.update({}, {}, kCamera, 5.0);
  const std::string msg = errorOf([&] { map.update({}, {}, kCamera, 4.0); });
  EXPECT_NE(msg.find("stamp 4"), std::string::npos) << msg;
  pointcloud::DepthCamera bad;
  bad.width = 0;
  EXPECT_THROW(map.update({}, {}, bad, 6.0), Error);
  map.reset();
  EXPECT_NO_THROW(map.update({}, {}, kCamera, 0.0));  // reset() restarts time
}

TEST(CostmapConfigTest, ValidateNamesTheBadField) {
  auto expectBad = [](CostmapConfig c, const std::string& field) {
    const std::string msg = errorOf([&] { c.validate(); });
    EXPECT_NE(msg.find(field), std::string::npos) << "'" << msg << "' should name " << field;
    EXPECT_THROW(LocalCostmap{c}, Error);
  };
  CostmapConfig c;
  EXPECT_NO_THROW(c.validate());
  EXPECT_EQ(c.cells(), 60);
  c.resolution_m = 0;
  expectBad(c, "resolution_m");
  c = {};
  c.size_m = 6.05;
  expectBad(c, "size_m");
  c = {};
  c.size_m = 5.9;  // 59 cells: the robot would not sit on a cell corner
  expectBad(c, "size_m");
  c = {};
  c.max_height_m = 0.01;
  expectBad(c, "max_height_m");
  c = {};
  c.floor_height_m = std::numeric_limits<double>::quiet_NaN();
  expectBad(c, "floor_height_m");
  c = {};
  c.memory_subdivision = 0;
  expectBad(c, "memory_subdivision");
  c = {};
  c.robot_radius_m = -0.1;
  expectBad(c, "robot_radius_m");
  c = {};
  c.decay_time_s = 0;
  expectBad(c, "decay_time_s");
  c = {};
  c.clearing_margin_m = -1;
  expectBad(c, "clearing_margin_m");
  c = {};
  c.clearing_height_margin_m = -0.01;
  expectBad(c, "clearing_height_margin_m");
}

TEST(CostmapConfigTest, FromYaml) {
  const auto c = CostmapConfig::fromYaml(YAML::Load(
      "{size: 4.0, resolution: 0.05, floor_height: 0.04, max_height: 1.2, robot_radius: 0.3,"
      " memory_subdivision: 3, raytrace_clearing: false, clearing_margin: 0.1, decay: true,"
      " decay_time: 3, clearing_height_margin: 0.02}"));
  EXPECT_DOUBLE_EQ(c.size_m, 4.0);
  EXPECT_DOUBLE_EQ(c.resolution_m, 0.05);
  EXPECT_DOUBLE_EQ(c.floor_height_m, 0.04);
  EXPECT_DOUBLE_EQ(c.max_height_m, 1.2);
  EXPECT_DOUBLE_EQ(c.robot_radius_m, 0.3);
  EXPECT_EQ(c.memory_subdivision, 3);
  EXPECT_FALSE(c.raytrace_clearing);
  EXPECT_DOUBLE_EQ(c.clearing_margin_m, 0.1);
  EXPECT_DOUBLE_EQ(c.clearing_height_margin_m, 0.02);
  EXPECT_TRUE(c.decay);
  EXPECT_DOUBLE_EQ(c.decay_time_s, 3.0);
  EXPECT_EQ(c.cells(), 80);
  const auto d = CostmapConfig::fromYaml(YAML::Node());
  EXPECT_DOUBLE_EQ(d.size_m, 6.0);
  EXPECT_NE(errorOf([] { CostmapConfig::fromYaml(YAML::Load("{sise: 4.0}")); }).find("'sise'"),
            std::string::npos);
  EXPECT_NE(errorOf([] { CostmapConfig::fromYaml(YAML::Load("{resolution: abc}")); })
                .find("costmap.resolution: bad value 'abc' (line 1)"),
            std::string::npos);
  EXPECT_NE(errorOf([] { CostmapConfig::fromYaml(YAML::Load("{size: 5.9}")); }).find("size_m"),
            std::string::npos);
  EXPECT_THROW(CostmapConfig::fromYaml(YAML::Load("[1, 2]")), Error);
}

TEST(CostmapDecay, OldObstaclesDecayOnlyWhenEnabled) {
  CostmapConfig cfg = markOnly();
  cfg.decay = true;
  cfg.decay_time_s = 2.0;
  LocalCostmap map(cfg);
  LocalCostmap keep(markOnly());
  const auto box = cloudOf({{1.55f, 0.05f, 0.3f}});
  const auto other = cloudOf({{1.55f, -1.05f, 0.3f}});
  map.update(box, {}, kCamera, 0.0);
  keep.update(box, {}, kCamera, 0.0);
  map.update(other, {}, kCamera, 1.5);
  EXPECT_EQ(map.at(14, 29), OBSTACLE);
  map.update({}, {}, kCamera, 2.0);  // exactly 2 s old: kept
  EXPECT_EQ(map.at(14, 29), OBSTACLE);
  map.update({}, {}, kCamera, 2.5);
  EXPECT_EQ(map.at(14, 29), UNKNOWN);
  EXPECT_EQ(map.at(14, 40), OBSTACLE);  // marked at 1.5 s
  map.update(box, {}, kCamera, 3.0);    // seen again: fresh
  map.update({}, {}, kCamera, 4.5);
  EXPECT_EQ(map.at(14, 29), OBSTACLE);
  EXPECT_EQ(map.at(14, 40), UNKNOWN);
  keep.update({}, {}, kCamera, 1000.0);
  EXPECT_EQ(keep.at(14, 29), OBSTACLE);
}

TEST(CostmapExport, ImageTensorAndCopies) {
  LocalCostmap map;
  map.update(cloudOf({{1.55f, 0.05f, 0.3f}, {1.25f, 0.05f, 0.0f}}), {}, kCamera);
  const cv::Mat img = map.image();
  ASSERT_EQ(img.type(), CV_8UC1);
  ASSERT_EQ(img.rows, 60);
  ASSERT_EQ(img.cols, 60);
  EXPECT_EQ(0, std::memcmp(img.data, map.data(), 3600));
  EXPECT_EQ(img.at<std::uint8_t>(14, 29), OBSTACLE);
  std::vector<float> t(3600);
  map.toTensor(t.data());
  for (int k = 0; k < 3600; ++k) ASSERT_FLOAT_EQ(t[k], map.data()[k] / 255.0f);
  EXPECT_FLOAT_EQ(t[14 * 60 + 29], 1.0f);
  EXPECT_FLOAT_EQ(t[17 * 60 + 29], 0.0f);           // floor
  EXPECT_FLOAT_EQ(t[0], 128.0f / 255.0f);           // unknown
  EXPECT_FLOAT_EQ(t[29 * 60 + 29], 64.0f / 255.0f);  // footprint
  EXPECT_THROW(map.at(60, 0), Error);
  EXPECT_THROW(map.at(0, -1), Error);
  // Copies are deep; the image copy does not follow the map.
  LocalCostmap copy = map;
  map.update(cloudOf({{2.55f, 0.05f, 0.3f}}), {}, kCamera);
  EXPECT_EQ(copy.at(4, 29), UNKNOWN);
  EXPECT_EQ(map.at(4, 29), OBSTACLE);
  EXPECT_EQ(img.at<std::uint8_t>(4, 29), UNKNOWN);
  map.reset();
  EXPECT_FALSE(map.hasPose());
  EXPECT_EQ(countOf(map, UNKNOWN), 3600 - 16);
}

TEST(CostmapFrameStack, PadsWithTheOldestAndKeepsTheLastThree) {
  FrameStack stack;
  EXPECT_EQ(stack.depth(), 3);
  EXPECT_TRUE(stack.empty());
  EXPECT_THROW(stack.frame(0), Error);
  std::vector<float> t(3 * 3600);
  EXPECT_THROW(stack.toTensor(t.data()), Error);
  auto frameOf = [](std::uint8_t v) { return cv::Mat(60, 60, CV_8UC1, cv::Scalar(v)); };
  stack.push(frameOf(10));
  EXPECT_EQ(stack.size(), 1);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(stack.frame(i).at<std::uint8_t>(0, 0), 10);
  stack.push(frameOf(20));
  EXPECT_EQ(stack.frame(0).at<std::uint8_t>(0, 0), 10);
  EXPECT_EQ(stack.frame(1).at<std::uint8_t>(0, 0), 10);
  EXPECT_EQ(stack.frame(2).at<std::uint8_t>(0, 0), 20);
  stack.push(frameOf(30));
  stack.push(frameOf(40));
  EXPECT_EQ(stack.size(), 3);
  stack.toTensor(t.data());
  EXPECT_FLOAT_EQ(t[0], 20 / 255.0f);
  EXPECT_FLOAT_EQ(t[3600 + 17], 30 / 255.0f);
  EXPECT_FLOAT_EQ(t[2 * 3600 + 3599], 40 / 255.0f);
  EXPECT_THROW(stack.push(cv::Mat(40, 40, CV_8UC1, cv::Scalar(0))), Error);
  EXPECT_THROW(stack.push(cv::Mat(60, 60, CV_32FC1, cv::Scalar(0))), Error);
  EXPECT_THROW(stack.frame(3), Error);
  LocalCostmap map;
  stack.clear();
  stack.push(map);
  EXPECT_EQ(stack.frame(2).at<std::uint8_t>(29, 29), FOOTPRINT);
  EXPECT_THROW(FrameStack(0), Error);
}

}  // namespace
}  // namespace drqn::costmap::test

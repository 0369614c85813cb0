// Golden images: committed sample clouds (filtered, robot frame) -> the committed PNGs, byte
// for byte, through the library and through the drqn-costmap driver; and the driver's
// handling of bad input (a one-line error, no output file).
#include "costmap_test_util.hpp"

#include "drqn/pointcloud/io.hpp"
#include "temp_dir.hpp"

#include <opencv2/imgcodecs.hpp>

#include <sys/wait.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <iterator>

namespace drqn::costmap::test {
namespace {

const std::string kSamples = std::string(DRQN_SOURCE_DIR) + "/data/samples/";
const std::string kTmp = (drqn::test::tempDir() / "costmap_test_").string();

std::vector<char> bytesOf(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

bool exists(const std::string& path) { return std::ifstream(path).good(); }

// Set DRQN_UPDATE_GOLDEN=1 to rewrite the golden files from the current code (then review
// them and commit them).
bool updateGolden() {
  const char* v = std::getenv("DRQN_UPDATE_GOLDEN");
  return v != nullptr && std::string(v) == "1";
}

struct Sample {
  const char* name;
  int min_obstacles;  // sanity bounds of the golden image itself
  int min_free;
};

// costmap_kinect_like: the synthetic frame of data/samples/kinect_like.pcd (floor, walls, a
// table, a box) filtered in the robot frame; costmap_real_kinect: a real Kinect v1 frame
// (PCL's test data), not taken from this robot's mount, so mostly obstacles.
class CostmapGolden : public ::testing::TestWithParam<Sample> {};

TEST_P(CostmapGolden, LibraryOutputMatchesTheGoldenPng) {
  const std::string base = kSamples + GetParam().name;
  const auto cloud = pointcloud::loadPcd(base + ".pcd");
  ASSERT_GT(cloud.size(), 100u);
  LocalCostmap map;
  map.update(cloud, {}, pointcloud::DepthCamera{});
  if (updateGolden()) writePng(base + ".png", map.image());
  const std::string out = kTmp + GetParam().name + ".png";
  std::remove(out.c_str());
  writePng(out, map.image());
  const auto golden = bytesOf(base + ".png");
  ASSERT_FALSE(golden.empty()) << "missing golden " << base << ".png";
  EXPECT_TRUE(bytesOf(out) == golden) << out << " differs from " << base << ".png";
  // The golden image itself is a real map: obstacles, free space and the footprint.
  const cv::Mat g = cv::imread(base + ".png", cv::IMREAD_UNCHANGED);
  ASSERT_EQ(g.type(), CV_8UC1);
  ASSERT_EQ(g.rows, 60);
  int obstacles = 0, free_cells = 0, footprint = 0;
  for (int k = 0; k < 3600; ++k) {
    obstacles += g.data[k] == OBSTACLE;
    free_cells += g.data[k] == FREE;
    footprint += g.data[k] == FOOTPRINT;
  }
  EXPECT_GE(obstacles, GetParam().min_obstacles);
  EXPECT_GE(free_cells, GetParam().min_free);
  EXPECT_EQ(footprint, 16);
}

INSTANTIATE_TEST_SUITE_P(Samples, CostmapGolden,
                         ::testing::Values(Sample{"costmap_kinect_like", 200, 300},
                                           Sample{"costmap_real_kinect", 100, 5}));

#ifdef DRQN_COSTMAP_TOOL
struct ToolRun {
  int code;
  std::string err;
};

ToolRun run(const std::string& args) {
  const std::string err_path = kTmp + "stderr.txt";
  const std::string cmd = std::string(DRQN_COSTMAP_TOOL) + " " + args + " >/dev/null 2>" + err_path;
  const int status = std::system(cmd.c_str());
  const auto err = bytesOf(err_path);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, std::string(err.begin(), err.end())};
}

TEST(CostmapTool, TurnsTheSampleIntoTheGoldenPng) {
  const std::string out = kTmp + "tool.png";
  std::remove(out.c_str());
  const ToolRun r = run(kSamples + "costmap_kinect_like.pcd " + out);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(bytesOf(out) == bytesOf(kSamples + "costmap_kinect_like.png"));
  const ToolRun c = run(kSamples + "costmap_kinect_like.pcd " + out + " --color --scale 4");
  ASSERT_EQ(c.code, 0) << c.err;
  const cv::Mat img = cv::imread(out, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 240);
}

TEST(CostmapTool, SequenceWithPoses) {
  // The same cloud twice, the second after driving 0.3 m forward: the map equals the
  // library's for the same two updates.
  const std::string in = kSamples + "costmap_kinect_like.pcd";
  const std::string poses = kTmp + "poses.csv", out = kTmp + "seq.png";
  {
    std::ofstream f(poses);
    f << "x,y,yaw,stamp\n0,0,0,0\n0.3,0,0,0.2\n";
  }
  std::remove(out.c_str());
  const ToolRun r = run(in + " " + out + " --frames " + in + " --poses " + poses);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto cloud = pointcloud::loadPcd(in);
  LocalCostmap map;
  map.update(cloud, {}, pointcloud::DepthCamera{}, 0.0);
  map.update(cloud, {0.3, 0, 0}, pointcloud::DepthCamera{}, 0.2);
  const cv::Mat got = cv::imread(out, cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(got.empty());
  EXPECT_EQ(0, std::memcmp(got.data, map.data(), 3600));
}

TEST(CostmapTool, BadInputGivesOneLineAndNoOutput) {
  const std::string out = kTmp + "bad.png";
  const std::string in = kSamples + "costmap_kinect_like.pcd";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kSamples + "does_not_exist.pcd " + out, "does_not_exist.pcd"},
      {in + " " + out + " --pose 1,nan,0", "nan"},
      {in + " " + out + " --pose 1,2", "x,y,yaw"},
      {in + " " + out + " --frames " + kSamples + "missing2.pcd --poses " + kTmp + "poses.csv",
       "missing2.pcd"},
      {in + " " + out + " --color --scale 1", "--scale"},
      {in + " " + DRQN_BINARY_DIR + "/no_such_dir/out.png", "no_such_dir"},
  };
  {
    std::ofstream f(kTmp + "poses.csv");
    f << "0,0,0\n0.3,0,0\n";
  }
  for (const auto& [args, needle] : cases) {
    std::remove(out.c_str());
    const ToolRun r = run(args);
    EXPECT_NE(r.code, 0) << args;
    EXPECT_FALSE(exists(out)) << args;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << " -> " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
  EXPECT_EQ(run("--help").code, 0);
  EXPECT_NE(run("").code, 0);
}
#endif

TEST(CostmapPng, WriteIsAtomicAndNamesTheFile) {
  const std::string bad = std::string(DRQN_BINARY_DIR) + "/no_such_dir/x.png";
  try {
    writePng(bad, cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)));
    FAIL() << "no exception";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
  const std::string out = kTmp + "atomic.png";
  writePng(out, cv::Mat(4, 4, CV_8UC1, cv::Scalar(7)));
  const cv::Mat back = cv::imread(out, cv::IMREAD_UNCHANGED);
  EXPECT_EQ(back.at<std::uint8_t>(3, 3), 7);
  EXPECT_THROW(writePng(out, cv::Mat()), Error);
}

TEST(CostmapRender, ColoursFootprintFrustumAndLegend) {
  LocalCostmap map;
  map.update(cloudOf(slab(2.0, 2.1, -0.5, 0.5, {0.3})), {}, pointcloud::DepthCamera{});
  const cv::Mat img = renderColor(map, pointcloud::DepthCamera{}, 8);
  ASSERT_EQ(img.type(), CV_8UC3);
  EXPECT_EQ(img.cols, 480);
  EXPECT_EQ(img.rows, 480 + 30);  // legend strip
  auto px = [&](int r, int c) { return img.at<cv::Vec3b>(r * 8 + 2, c * 8 + 2); };
  EXPECT_EQ(px(9, 29), cv::Vec3b(40, 40, 190));    // obstacle
  EXPECT_EQ(px(28, 28), cv::Vec3b(200, 120, 30));  // footprint
  EXPECT_EQ(px(2, 2), cv::Vec3b(150, 150, 150));   // unknown
  EXPECT_EQ(px(14, 29), cv::Vec3b(255, 255, 255)); // free
  // The field-of-view outline crosses row 14 (1.5 m ahead) near +-28.5 deg: y = +-0.81 m.
  int green = 0;
  for (int u = 0; u < 480; ++u) {
    const cv::Vec3b v = img.at<cv::Vec3b>(14 * 8 + 4, u);
    green += v[1] > 100 && v[0] < 80 && v[2] < 80;
  }
  EXPECT_GE(green, 2);
  EXPECT_THROW(renderColor(map, pointcloud::DepthCamera{}, 1), Error);
  EXPECT_EQ(renderColor(map, pointcloud::DepthCamera{}, 2).rows, 120);  // no legend
}

}  // namespace
}  // namespace drqn::costmap::test

#include "run.hpp"

#include "drqn/pointcloud.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <cstdio>

namespace {

namespace fs = std::filesystem;
using drqn::test::run;

const std::string kExe = DRQN_FILTER_EXE;
const std::string kSample = std::string(DRQN_SOURCE_DIR) + "/data/samples/kinect_like_80x60.pcd";

fs::path freshDir(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / ("drqn_test_filter_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(DrqnFilter, HelpExitsZero) {
  const auto r = run(kExe + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--reference-pcl"), std::string::npos);
  EXPECT_NE(r.output.find("--sor-k"), std::string::npos);
}

TEST(DrqnFilter, ReferencePclWritesTheSameCloud) {
  const auto d = freshDir("same");
  const std::string a = (d / "a.pcd").string(), b = (d / "b.pcd").string();
  ASSERT_EQ(run(kExe + " --camera-frame " + kSample + " " + a).exit_code, 0);
  ASSERT_EQ(run(kExe + " --camera-frame --reference-pcl " + kSample + " " + b).exit_code, 0);
  const auto ca = drqn::pointcloud::loadPcd(a), cb = drqn::pointcloud::loadPcd(b);
  ASSERT_EQ(ca.size(), cb.size());
  ASSERT_GT(ca.size(), 1000u);
  for (std::size_t i = 0; i < ca.size(); ++i) {
    ASSERT_NEAR(ca[i].x, cb[i].x, 1e-5f);
    ASSERT_NEAR(ca[i].y, cb[i].y, 1e-5f);
    ASSERT_NEAR(ca[i].z, cb[i].z, 1e-5f);
  }
}

// --rescue-neighbors gives the library's pipeline with the rescue, which keeps more points
// (3 128 against 2 920 on this frame, docs/pointcloud.md).
TEST(DrqnFilter, RescueWritesTheLibrarysCloud) {
  const auto d = freshDir("rescue");
  const std::string a = (d / "a.pcd").string(), b = (d / "b.pcd").string();
  ASSERT_EQ(run(kExe + " --camera-frame --sor-k 10 " + kSample + " " + a).exit_code, 0);
  ASSERT_EQ(run(kExe + " --camera-frame --sor-k 10 --rescue-neighbors 2 " + kSample + " " + b).exit_code, 0);
  drqn::pointcloud::PipelineConfig cfg;
  cfg.sor_k = 10;
  cfg.rescue_neighbors = 2;
  drqn::pointcloud::Cloud in = drqn::pointcloud::loadPcd(kSample), expected;
  drqn::pointcloud::transformCloud(in, drqn::pointcloud::CameraMount{}.cameraToRobot(), in);
  drqn::pointcloud::Pipeline(cfg).run(in, expected);
  const auto plain = drqn::pointcloud::loadPcd(a), rescued = drqn::pointcloud::loadPcd(b);
  ASSERT_EQ(rescued.size(), expected.size());
  EXPECT_EQ(plain.size(), 2920u);
  EXPECT_EQ(rescued.size(), 3128u);
  for (std::size_t i = 0; i < rescued.size(); ++i) {
    ASSERT_EQ(rescued[i].x, expected[i].x);
    ASSERT_EQ(rescued[i].y, expected[i].y);
    ASSERT_EQ(rescued[i].z, expected[i].z);
  }
}

TEST(DrqnFilter, TimingLineFormat) {
  const auto d = freshDir("timing");
  const auto r = run(kExe + " --timing --repeat 3 " + kSample + " " + (d / "o.pcd").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto at = r.output.find("timing: ");
  ASSERT_NE(at, std::string::npos) << r.output;
  double voxel = -1, sor = -1, height = -1, total = -1;
  char end = 0;
  ASSERT_EQ(std::sscanf(r.output.c_str() + at, "timing: voxel=%lf sor=%lf height=%lf total=%lf%c", &voxel,
                        &sor, &height, &total, &end),
            5)
      << r.output;
  EXPECT_EQ(end, '\n');
  EXPECT_GE(voxel, 0);
  EXPECT_GE(sor, 0);
  EXPECT_GE(height, 0);
  EXPECT_GE(total, voxel);
}

void expectFailureWithoutOutput(const std::string& args, const std::string& needle) {
  const auto d = freshDir("bad");
  const std::string out = (d / "out.pcd").string();
  const auto r = run(kExe + " " + args + " " + out);
  EXPECT_NE(r.exit_code, 0) << args;
  EXPECT_NE(r.output.find(needle), std::string::npos) << "'" << needle << "' not in: " << r.output;
  EXPECT_FALSE(fs::exists(out)) << args;
  EXPECT_TRUE(fs::is_empty(d)) << "left files behind: " << args;
}

TEST(DrqnFilter, BadInputIsAOneLineErrorAndWritesNothing) {
  expectFailureWithoutOutput("/nonexistent/in.pcd", "/nonexistent/in.pcd");
  expectFailureWithoutOutput("--leaf 0 " + kSample, "leaf");
  expectFailureWithoutOutput("--leaf -0.05 " + kSample, "leaf");
  expectFailureWithoutOutput("--sor-k 0 " + kSample, "sor_k");
  expectFailureWithoutOutput("--rescue-neighbors -1 " + kSample, "rescue_neighbors");
  expectFailureWithoutOutput("--rescue-radius 0 --rescue-neighbors 2 " + kSample, "rescue_radius");
  const auto d = freshDir("corrupt");
  const std::string corrupt = (d / "corrupt.pcd").string();
  std::ofstream(corrupt) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\n"
                            "WIDTH 100\nHEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 100\nDATA binary\nxx";
  expectFailureWithoutOutput(corrupt, "truncated");
}

TEST(DrqnFilter, RefusesToOverwriteItsInput) {
  const auto d = freshDir("inplace");
  const std::string in = (d / "in.pcd").string();
  fs::copy_file(kSample, in);
  const auto before = fs::file_size(in);
  const auto r = run(kExe + " " + in + " " + in);
  EXPECT_NE(r.exit_code, 0);
  EXPECT_EQ(fs::file_size(in), before);
}

}  // namespace

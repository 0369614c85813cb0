// drqn::Navigator on bad and real-world input (NaN-only and empty clouds, out-of-order and
// stale stamps, pose jumps, dropped frames, models that do not fit), its YAML configuration,
// and a goal behind the robot.
#include "drqn/nav/deploy/navigator.hpp"

#include "drqn/costmap/costmap.hpp"
#include "drqn/pointcloud/io.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/sim/env.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>

namespace drqn {
namespace {

namespace fs = std::filesystem;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;

constexpr double kPi = 3.14159265358979323846;
const std::string kSamples = std::string(DRQN_SOURCE_DIR) + "/data/samples";
const std::string kShippedModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";

std::string modelFile(const std::string& name, rl::NetworkConfig cfg, std::uint64_t seed = 1) {
  cfg.convs = {{8, 8, 4}, {16, 4, 2}, {16, 3, 1}};
  if (cfg.lstm_hidden > 0) cfg.lstm_hidden = 32;
  cfg.fc = {32};
  const fs::path path = drqn::test::tempDir() / ("drqn_test_navigator_input_" + name + ".bin");
  rl::saveModel(rl::Network<float>(cfg, seed), path.string());
  return path.string();
}

const std::string& tinyModel() {
  static const std::string path = modelFile("tiny", rl::drqnConfig());
  return path;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const NavigatorError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("other exception: ") + e.what();
  }
  return "no error";
}

bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

Cloud nanCloud(int w, int h) {
  Cloud c(static_cast<std::uint32_t>(w), static_cast<std::uint32_t>(h));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (auto& p : c.points) p.x = p.y = p.z = nan;
  c.is_dense = false;
  return c;
}

// A wall 2 m ahead in the camera frame: z = 2 everywhere in a 80 x 60 grid (the default mount
// sees it across the image).
Cloud wallCloud() {
  Cloud c(80, 60);
  for (int v = 0; v < 60; ++v) {
    for (int u = 0; u < 80; ++u) {
      auto& p = c.at(u, v);
      p.z = 2.0f;
      p.x = static_cast<float>((u - 39.5) / 80.0 * 2.0);
      p.y = static_cast<float>((v - 29.5) / 80.0 * 2.0);
    }
  }
  return c;
}

bool isStop(const NavResult& r) { return r.command.v == 0.0 && r.command.omega == 0.0 && r.diag.action == -1; }

// ---- bad and real-world input ----------------------------------------------------------------

TEST(NavigatorInput, NanOnlyAndEmptyCloudsOnlyRollTheMap) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  const Goal goal{3.0, 0.0};
  const NavResult a = nav.update(nanCloud(640, 480), Odometry{0, 0, 0, 0, 0, 0.0}, goal, 0.0);
  EXPECT_EQ(a.diag.status, NavStatus::Ok) << a.diag.message;
  EXPECT_EQ(a.diag.points_in, 640u * 480u);
  EXPECT_EQ(a.diag.points_kept, 0u);
  ASSERT_EQ(a.diag.costmap.type(), CV_8UC1);
  ASSERT_EQ(a.diag.costmap.rows, 60);
  ASSERT_EQ(a.diag.costmap.cols, 60);
  // Nothing seen: UNKNOWN everywhere but the footprint, exactly the fresh map's image.
  const cv::Mat fresh = costmap::LocalCostmap(NavigatorConfig{}.costmap).image();
  EXPECT_EQ(cv::countNonZero(a.diag.costmap != fresh), 0);
  EXPECT_EQ(cv::countNonZero(a.diag.costmap == costmap::UNKNOWN), 3600 - cv::countNonZero(fresh == costmap::FOOTPRINT));
  EXPECT_EQ(a.diag.q_values.size(), 28u);
  EXPECT_GE(a.diag.action, 0);
  EXPECT_GE(a.command.v, 0.0);

  const NavResult b = nav.update(Cloud(), Odometry{0.05, 0, 0, 0.2, 0, 0.2}, goal, 0.2);
  EXPECT_EQ(b.diag.status, NavStatus::Ok) << b.diag.message;
  EXPECT_EQ(b.diag.points_in, 0u);
  EXPECT_EQ(b.diag.points_kept, 0u);
  EXPECT_EQ(b.diag.q_values.size(), 28u);
}

TEST(NavigatorInput, OutOfOrderStampsAreIgnoredWithAStop) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  const Goal goal{3.0, 0.0};
  ASSERT_EQ(nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 1.0}, goal, 1.0).diag.status, NavStatus::Ok);
  const NavResult back = nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 1.0}, goal, 0.8);
  EXPECT_EQ(back.diag.status, NavStatus::TimeWentBackwards);
  EXPECT_TRUE(isStop(back));
  EXPECT_TRUE(contains(back.diag.message, "0.8")) << back.diag.message;
  EXPECT_TRUE(back.diag.costmap.empty());
  EXPECT_TRUE(back.diag.q_values.empty());
  const NavResult same = nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 1.0}, goal, 1.0);
  EXPECT_EQ(same.diag.status, NavStatus::TimeWentBackwards);
  const NavResult odom_back = nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 0.9}, goal, 1.2);
  EXPECT_EQ(odom_back.diag.status, NavStatus::TimeWentBackwards);
  EXPECT_TRUE(contains(odom_back.diag.message, "odometry stamp")) << odom_back.diag.message;
  // The next frame in order is used; one period later, so no frame counts as dropped.
  const NavResult next = nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 1.2}, goal, 1.2);
  EXPECT_EQ(next.diag.status, NavStatus::Ok) << next.diag.message;
  EXPECT_EQ(next.diag.dropped_frames, 0);
}

TEST(NavigatorInput, StaleOdometryAndStaleCloudStop) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  const Goal goal{3.0, 0.0};
  const NavResult odom = nav.update(wallCloud(), Odometry{0, 0, 0, 0.4, 0, 0.0}, goal, 0.6);
  EXPECT_EQ(odom.diag.status, NavStatus::StaleOdometry);
  EXPECT_TRUE(isStop(odom));
  EXPECT_TRUE(contains(odom.diag.message, "0.6 s older than the cloud")) << odom.diag.message;
  const NavResult cloud = nav.update(wallCloud(), Odometry{0, 0, 0, 0.4, 0, 1.4}, goal, 0.8);
  EXPECT_EQ(cloud.diag.status, NavStatus::StaleCloud);
  EXPECT_TRUE(isStop(cloud));
  // Within the limits (0.5 s by default) the frame is used.
  EXPECT_EQ(nav.update(wallCloud(), Odometry{0, 0, 0, 0.4, 0, 0.9}, goal, 1.3).diag.status, NavStatus::Ok);
  EXPECT_EQ(nav.update(wallCloud(), Odometry{0, 0, 0, 0.4, 0, 1.9}, goal, 1.5).diag.status, NavStatus::Ok);
}

TEST(NavigatorInput, PoseJumpStopsAndStartsAFreshMap) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  Navigator fresh(tinyModel(), NavigatorConfig{});
  const Goal goal{3.0, 0.0};
  ASSERT_EQ(nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 0.0}, goal, 0.0).diag.status, NavStatus::Ok);
  ASSERT_EQ(nav.update(wallCloud(), Odometry{0.1, 0, 0, 0.6, 0, 0.2}, goal, 0.2).diag.status, NavStatus::Ok);
  // 0.6 m/s * 0.2 s + 0.3 m = 0.42 m allowed; 1.0 m is a jump.
  const NavResult jump = nav.update(wallCloud(), Odometry{1.1, 0, 0, 0.6, 0, 0.4}, goal, 0.4);
  EXPECT_EQ(jump.diag.status, NavStatus::PoseJump);
  EXPECT_TRUE(isStop(jump));
  EXPECT_TRUE(contains(jump.diag.message, "moved 1 m")) << jump.diag.message;
  // Heading: 0.9 rad/s * 0.2 s + 30° = 0.70 rad allowed.
  Navigator turn(tinyModel(), NavigatorConfig{});
  ASSERT_EQ(turn.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 0.0}, goal, 0.0).diag.status, NavStatus::Ok);
  EXPECT_EQ(turn.update(wallCloud(), Odometry{0, 0, 0.69, 0, 0, 0.2}, goal, 0.2).diag.status, NavStatus::Ok);
  EXPECT_EQ(turn.update(wallCloud(), Odometry{0, 0, 0.69 + 0.75, 0, 0, 0.4}, goal, 0.4).diag.status,
            NavStatus::PoseJump);
  // After the jump the navigator starts over: the same as a fresh one from that frame on.
  const Odometry o1{1.1, 0, 0, 0, 0, 0.6}, o2{1.2, 0, 0, 0.6, 0, 0.8};
  const NavResult a1 = nav.update(wallCloud(), o1, goal, 0.6), b1 = fresh.update(wallCloud(), o1, goal, 0.6);
  const NavResult a2 = nav.update(wallCloud(), o2, goal, 0.8), b2 = fresh.update(wallCloud(), o2, goal, 0.8);
  ASSERT_EQ(a1.diag.status, NavStatus::Ok);
  EXPECT_EQ(cv::countNonZero(a1.diag.costmap != b1.diag.costmap), 0);
  EXPECT_EQ(cv::countNonZero(a2.diag.costmap != b2.diag.costmap), 0);
  EXPECT_EQ(a1.diag.q_values, b1.diag.q_values);
  EXPECT_EQ(a2.diag.q_values, b2.diag.q_values);
}

TEST(NavigatorInput, DroppedFramesAreCountedAndALongGapRestartsTheHistory) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  const Goal goal{3.0, 0.0};
  ASSERT_EQ(nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 0.0}, goal, 0.0).diag.status, NavStatus::Ok);
  const NavResult two = nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 0.6}, goal, 0.6);
  EXPECT_EQ(two.diag.status, NavStatus::Ok);
  EXPECT_EQ(two.diag.dropped_frames, 2);
  EXPECT_FALSE(two.diag.history_restarted);
  const NavResult gap = nav.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 2.0}, goal, 2.0);
  EXPECT_EQ(gap.diag.status, NavStatus::Ok);
  EXPECT_EQ(gap.diag.dropped_frames, 6);
  EXPECT_TRUE(gap.diag.history_restarted);
  EXPECT_TRUE(contains(gap.diag.message, "restarted")) << gap.diag.message;
  // A restarted history is the first frame of a fresh navigator that already has the map.
  Navigator fresh(tinyModel(), NavigatorConfig{});
  const NavResult f = fresh.update(wallCloud(), Odometry{0, 0, 0, 0, 0, 2.0}, goal, 2.0);
  EXPECT_EQ(cv::countNonZero(f.diag.costmap != gap.diag.costmap), 0);  // static robot, same wall
  EXPECT_EQ(f.diag.q_values, gap.diag.q_values);
}

TEST(NavigatorInput, NonFiniteInputIsRejectedByName) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  const Goal goal{3.0, 0.0};
  const NavResult s = nav.update(wallCloud(), Odometry{}, goal, nan);
  EXPECT_EQ(s.diag.status, NavStatus::InvalidInput);
  EXPECT_TRUE(isStop(s));
  EXPECT_TRUE(contains(s.diag.message, "stamp")) << s.diag.message;
  EXPECT_TRUE(contains(nav.update(wallCloud(), Odometry{nan, 0, 0, 0, 0, 0}, goal, 0.0).diag.message, "odometry x"));
  EXPECT_TRUE(contains(nav.update(wallCloud(), Odometry{0, 0, inf, 0, 0, 0}, goal, 0.0).diag.message, "odometry yaw"));
  EXPECT_TRUE(contains(nav.update(wallCloud(), Odometry{0, 0, 0, 0, nan, 0}, goal, 0.0).diag.message, "odometry omega"));
  EXPECT_TRUE(contains(nav.update(wallCloud(), Odometry{}, Goal{0, inf}, 0.0).diag.message, "goal y"));
  // None of them was taken as a frame: the first good one is frame 0.
  const NavResult ok = nav.update(wallCloud(), Odometry{}, goal, 0.0);
  EXPECT_EQ(ok.diag.status, NavStatus::Ok);
  // A cloud with infinite coordinates is filtered out, not an error.
  Cloud weird = wallCloud();
  weird.at(3, 3).x = static_cast<float>(inf);
  EXPECT_EQ(nav.update(weird, Odometry{0, 0, 0, 0, 0, 0.2}, goal, 0.2).diag.status, NavStatus::Ok);
}

TEST(NavigatorInput, GoalReachedStops) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  const NavResult r = nav.update(wallCloud(), Odometry{1.0, 1.0, 0, 0.4, 0, 0}, Goal{1.2, 1.1}, 0.0);
  EXPECT_EQ(r.diag.status, NavStatus::GoalReached);
  EXPECT_TRUE(isStop(r));
  EXPECT_FALSE(r.diag.costmap.empty());
  EXPECT_NEAR(r.diag.goal_distance_m, std::hypot(0.2, 0.1), 1e-12);
}

TEST(NavigatorInput, ResetEqualsAFreshNavigator) {
  Navigator nav(tinyModel(), NavigatorConfig{});
  Navigator fresh(tinyModel(), NavigatorConfig{});
  const Goal goal{3.0, 1.0};
  for (int k = 0; k < 4; ++k) nav.update(wallCloud(), Odometry{0.1 * k, 0, 0, 0.4, 0, 0.2 * k}, goal, 0.2 * k);
  nav.reset();
  for (int k = 0; k < 3; ++k) {
    const Odometry o{-0.5 + 0.1 * k, 0.2, 0.1, 0.4, 0.3, 0.1 * k};
    const NavResult a = nav.update(wallCloud(), o, goal, 0.1 * k), b = fresh.update(wallCloud(), o, goal, 0.1 * k);
    ASSERT_EQ(a.diag.status, NavStatus::Ok);
    EXPECT_EQ(a.diag.q_values, b.diag.q_values);
    EXPECT_EQ(cv::countNonZero(a.diag.costmap != b.diag.costmap), 0);
  }
}

// A real Kinect v1 frame (organized 640 x 480 with NaNs): the costmap is the golden image of
// the costmap module (the same filters and costmap from the same frame at the origin).
TEST(NavigatorInput, RealKinectFrameGivesTheGoldenCostmap) {
  const Cloud frame = pointcloud::loadPcd(kSamples + "/kinect/frame_20121214T142255.814212.pcd");
  ASSERT_EQ(frame.width, 640u);
  ASSERT_EQ(frame.height, 480u);
  // The golden image's sensing: the first contract's mount (15 degrees down), no outlier rescue.
  NavigatorConfig c;
  c.mount = pointcloud::CameraMount{};
  c.pipeline = pointcloud::PipelineConfig{};
  Navigator nav(tinyModel(), c);
  const NavResult r = nav.update(frame, Odometry{}, Goal{2.0, 0.0}, 0.0);
  ASSERT_EQ(r.diag.status, NavStatus::Ok) << r.diag.message;
  EXPECT_EQ(r.diag.points_kept, 879u);  // data/samples/README.md
  const cv::Mat golden = cv::imread(kSamples + "/costmap_real_kinect.png", cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(golden.empty());
  EXPECT_EQ(cv::countNonZero(r.diag.costmap != golden), 0);
  EXPECT_GT(r.diag.ms_filter, 0.0);
  EXPECT_GE(r.diag.ms_total, r.diag.ms_filter + r.diag.ms_costmap + r.diag.ms_policy);
}

// ---- models that do not fit -------------------------------------------------------------------

TEST(NavigatorModel, MismatchesAreClearErrors) {
  rl::NetworkConfig small = rl::drqnConfig();
  small.map_height = small.map_width = 40;
  const std::string m40 = modelFile("map40", small);
  const std::string e40 = errorOf([&] { Navigator(m40, NavigatorConfig{}); });
  EXPECT_TRUE(contains(e40, m40)) << e40;
  EXPECT_TRUE(contains(e40, "40x40")) << e40;
  EXPECT_TRUE(contains(e40, "60x60")) << e40;
  // The same model fits a 4 m costmap at 0.1 m.
  NavigatorConfig four;
  four.costmap.size_m = 4.0;
  EXPECT_NO_THROW(Navigator(m40, four));

  rl::NetworkConfig state5 = rl::drqnConfig();
  state5.state_dim = 5;
  EXPECT_TRUE(contains(errorOf([&] { Navigator(modelFile("state5", state5), NavigatorConfig{}); }), "state of 5"));
  rl::NetworkConfig actions9 = rl::drqnConfig();
  actions9.num_actions = 9;
  EXPECT_TRUE(contains(errorOf([&] { Navigator(modelFile("actions9", actions9), NavigatorConfig{}); }), "9 actions"));
  rl::NetworkConfig wide = rl::drqnConfig();
  wide.map_width = 80;
  const std::string ew = errorOf([&] { Navigator(modelFile("wide", wide), NavigatorConfig{}); });
  EXPECT_TRUE(contains(ew, "60x80")) << ew;

  const std::string missing = (drqn::test::tempDir() / "drqn_no_such_model.bin").string();
  const std::string em = errorOf([&] { Navigator(missing, NavigatorConfig{}); });
  EXPECT_TRUE(contains(em, missing)) << em;
  const fs::path junk = drqn::test::tempDir() / "drqn_test_navigator_junk.bin";
  {
    std::ofstream f(junk, std::ios::binary);
    f << "not a model file at all";
  }
  const std::string ej = errorOf([&] { Navigator(junk.string(), NavigatorConfig{}); });
  EXPECT_TRUE(contains(ej, junk.string())) << ej;
  // A truncated copy of a good model.
  const fs::path cut = drqn::test::tempDir() / "drqn_test_navigator_cut.bin";
  {
    std::ifstream in(tinyModel(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream out(cut, std::ios::binary);
    out << bytes.substr(0, bytes.size() / 2);
  }
  const std::string ec = errorOf([&] { Navigator(cut.string(), NavigatorConfig{}); });
  EXPECT_TRUE(contains(ec, cut.string())) << ec;
}

// ---- configuration ----------------------------------------------------------------------------

std::string configError(const std::string& yaml) {
  return errorOf([&] { NavigatorConfig::fromYaml(YAML::Load(yaml)); });
}

TEST(NavigatorConfigYaml, UnknownKeysAndBadValuesAreNamed) {
  EXPECT_TRUE(contains(configError("{speed: 3}"), "unknown key 'speed'"));
  EXPECT_TRUE(contains(configError("{limits: {stale_odom: 1}}"), "unknown key 'limits.stale_odom'"));
  EXPECT_TRUE(contains(configError("{camera: {focal: 500}}"), "unknown key 'camera.focal'"));
  EXPECT_TRUE(contains(configError("{camera: {fx: 500, fy: 500, hfov_deg: 57}}"), "not both"));
  EXPECT_TRUE(contains(configError("{camera: {fx: 500}}"), "fx and fy"));
  EXPECT_TRUE(contains(configError("{camera: {width: 640, height: 480, fx: 500, fy: 500, cx: 700}}"), "camera.cx"));
  EXPECT_TRUE(contains(configError("{camera: {width: 64.5}}"), "camera.width"));
  EXPECT_TRUE(contains(configError("{limits: {stale_odometry: -1}}"), "limits.stale_odometry"));
  EXPECT_TRUE(contains(configError("{goal_tolerance: fast}"), "goal_tolerance"));
  EXPECT_TRUE(contains(configError("{velocity_source: gps}"), "velocity_source"));
  EXPECT_TRUE(contains(configError("{waypoints: yes}"), "waypoints"));
  EXPECT_TRUE(contains(configError("{controller: {recovery: {window: 0}}}"), "window"));
  EXPECT_TRUE(contains(configError("{controller: {recovery: {controller: teleop}}}"), "teleop"));
  EXPECT_TRUE(contains(configError("{controller: {recovery: {patience: 3}}}"), "patience"));
  EXPECT_TRUE(contains(configError("{costmap: {size: -6}}"), "costmap"));
  EXPECT_TRUE(contains(configError("{pipeline: {leaf: 0}}"), "pipeline"));
  EXPECT_TRUE(contains(configError("{camera: {mount: {tilt: 3}}}"), "camera.mount"));
  EXPECT_TRUE(contains(configError("{robot: {radius: 0.3}, costmap: {robot_radius: 0.25}}"), "robot.radius"));
  EXPECT_TRUE(contains(configError("{robot: {height: 1.0}, pipeline: {max_height: 1.35}}"), "robot.height"));
  EXPECT_TRUE(contains(configError("{frame_stack: 0}"), "frame_stack"));
  const std::string missing = errorOf([] { NavigatorConfig::load("/nonexistent/navigator.yaml"); });
  EXPECT_TRUE(contains(missing, "/nonexistent/navigator.yaml")) << missing;
}

TEST(NavigatorConfigYaml, ValuesAreRead) {
  const NavigatorConfig c = NavigatorConfig::fromYaml(YAML::Load(R"(
camera: {width: 640, height: 480, fx: 525, fy: 526, cx: 319.5, cy: 239.5, min_range: 0.5, max_range: 3.5,
         mount: {x: 0.1, z: 0.8, pitch: 10}}
robot: {radius: 0.3, height: 1.2}
costmap: {size: 4.0}
limits: {stale_odometry: 0.25, max_yaw_jump_deg: 45}
velocity_source: command
goal_tolerance: 0.2
)"));
  EXPECT_EQ(c.intrinsics.width, 640);
  EXPECT_EQ(c.intrinsics.fx, 525.0);
  EXPECT_EQ(c.intrinsics.fy, 526.0);
  EXPECT_EQ(c.min_range_m, 0.5);
  EXPECT_EQ(c.mount.x_m, 0.1);
  EXPECT_EQ(c.mount.z_m, 0.8);
  EXPECT_NEAR(c.mount.pitch_rad, 10.0 * kPi / 180.0, 1e-15);
  EXPECT_EQ(c.robot_radius_m, 0.3);
  EXPECT_EQ(c.costmap.robot_radius_m, 0.3);
  EXPECT_FLOAT_EQ(c.pipeline.max_height_m, 1.2f);
  EXPECT_EQ(c.costmap.size_m, 4.0);
  EXPECT_EQ(c.stale_odometry_s, 0.25);
  EXPECT_NEAR(c.max_yaw_jump_rad, kPi / 4, 1e-15);
  EXPECT_EQ(c.velocity_source, NavigatorConfig::VelocitySource::Command);
  EXPECT_EQ(c.goal_tolerance_m, 0.2);
  // The clearing frustum encloses every pixel: 2 atan(320 / 525).
  EXPECT_NEAR(c.camera().hfov_rad, 2 * std::atan(320.0 / 525.0), 1e-15);
  // Field of view instead of a focal length; defaults are the Kinect v1 at 640 x 480.
  const std::string fov = "{width: 80, height: 60, hfov_deg: 57, vfov_deg: 43}";
  const NavigatorConfig f = NavigatorConfig::fromYaml(YAML::Load("{camera: " + fov + "}"));
  const pointcloud::DepthCamera kinect80 = pointcloud::DepthCamera::fromYaml(YAML::Load(fov));
  EXPECT_EQ(f.intrinsics.fx, kinect80.fx());
  EXPECT_EQ(f.intrinsics.cy, kinect80.cy());
  const NavigatorConfig d;
  EXPECT_EQ(d.intrinsics.width, 640);
  EXPECT_NEAR(d.intrinsics.fx, 320.0 / std::tan(28.5 * kPi / 180.0), 1e-9);
}

TEST(NavigatorConfigYaml, ToYamlReadsBackExactly) {
  sim::EnvConfig env;
  env.camera.mount.pitch_rad = 0.3;  // not a round number of degrees
  env.camera.mount.y_m = 0.0123;
  env.costmap.decay = true;
  env.pipeline.sor_std = 0.7;
  NavigatorConfig c = NavigatorConfig::fromSensing(env, env.reward.goal_tolerance_m);
  c.max_yaw_jump_rad = 0.4;
  c.velocity_source = NavigatorConfig::VelocitySource::Command;
  c.controller_from_model = false;
  c.controller.planner.enabled = true;
  c.controller.recovery.enabled = true;
  c.controller.recovery.window_steps = 31;
  c.controller.recovery.progress_m = 0.45;
  c.controller.recovery.controller = nav::RecoveryConfig::Controller::Greedy;
  c.controller.tracker.enabled = true;
  c.controller.tracker.horizon_m = 1.25;
  c.controller.tracker.speed_mps = 0.4;
  const NavigatorConfig b = NavigatorConfig::fromYaml(YAML::Load(c.toYaml()));
  EXPECT_EQ(b.toYaml(), c.toYaml());
  EXPECT_EQ(b.intrinsics.fx, c.intrinsics.fx);
  EXPECT_EQ(b.intrinsics.fy, c.intrinsics.fy);
  EXPECT_EQ(b.mount.pitch_rad, 0.3);
  EXPECT_EQ(b.mount.y_m, 0.0123);
  EXPECT_EQ(b.pipeline.leaf_m, c.pipeline.leaf_m);
  EXPECT_EQ(b.pipeline.sor_std, 0.7);
  EXPECT_TRUE(b.costmap.decay);
  EXPECT_EQ(b.velocity_source, NavigatorConfig::VelocitySource::Command);
  EXPECT_TRUE(b.controller.planner.enabled);
  EXPECT_TRUE(b.controller.recovery.enabled);
  EXPECT_EQ(b.controller.recovery.window_steps, 31);
  EXPECT_EQ(b.controller.recovery.progress_m, 0.45);
  EXPECT_EQ(b.controller.recovery.controller, nav::RecoveryConfig::Controller::Greedy);
  EXPECT_TRUE(b.controller.tracker.enabled);
  EXPECT_EQ(b.controller.tracker.horizon_m, 1.25);
  EXPECT_EQ(b.controller.tracker.speed_mps, 0.4);
  EXPECT_NEAR(b.max_yaw_jump_rad, 0.4, 1e-15);
  EXPECT_EQ(b.camera().width, 80);
  EXPECT_EQ(b.frame_stack, 3);
}

TEST(NavigatorDepth, DepthImageGivesThePointcloudModulesCloud) {
  const pointcloud::DepthCamera cam;  // 80 x 60
  std::vector<std::uint16_t> mm(80 * 60);
  for (std::size_t i = 0; i < mm.size(); ++i) mm[i] = static_cast<std::uint16_t>(500 + (i * 37) % 4000);
  mm[7] = 0;
  pointcloud::Cloud expected, got;
  pointcloud::depthToCloud(mm, cam, expected);
  sim::EnvConfig env;
  const NavigatorConfig c = NavigatorConfig::fromSensing(env, env.reward.goal_tolerance_m);
  cv::Mat img(60, 80, CV_16UC1, mm.data());
  depthImageToCloud(img, c, got);
  ASSERT_EQ(got.width, 80u);
  ASSERT_EQ(got.height, 60u);
  ASSERT_EQ(got.size(), expected.size());
  EXPECT_EQ(std::memcmp(got.points.data(), expected.points.data(), expected.size() * sizeof(pcl::PointXYZ)), 0);
  EXPECT_TRUE(std::isnan(got[7].z));
  EXPECT_TRUE(contains(errorOf([&] { depthImageToCloud(cv::Mat(60, 81, CV_16UC1, cv::Scalar(0)), c, got); }), "81x60"));
  EXPECT_TRUE(contains(errorOf([&] { depthImageToCloud(cv::Mat(60, 80, CV_8UC1, cv::Scalar(0)), c, got); }), "16-bit"));
}

TEST(NavigatorStatus, Names) {
  EXPECT_STREQ(toString(NavStatus::Ok), "ok");
  EXPECT_STREQ(toString(NavStatus::GoalReached), "goal_reached");
  EXPECT_STREQ(toString(NavStatus::StaleOdometry), "stale_odometry");
  EXPECT_STREQ(toString(NavStatus::StaleCloud), "stale_cloud");
  EXPECT_STREQ(toString(NavStatus::TimeWentBackwards), "time_went_backwards");
  EXPECT_STREQ(toString(NavStatus::PoseJump), "pose_jump");
  EXPECT_STREQ(toString(NavStatus::InvalidInput), "invalid_input");
}

// ---- a goal behind the robot ------------------------------------------------------------------

// The shipped model in an empty arena with the goal 2.5 m straight behind the robot.
struct BehindRun {
  std::vector<Command> commands;
  NavStatus last = NavStatus::Ok;
  bool facing = false;         // the goal came within turn_in_place_deg (90°) of the heading
  double turn_radius_m = 0.0;  // farthest from the start before that
  int recovering_while_turning = 0;
  std::string trace;
};

BehindRun goalBehind(const nav::RecoveryConfig& recovery = {}) {
  sim::Scenario s;
  s.name = "empty";
  s.arena.size_x_m = s.arena.size_y_m = 10.0;
  s.start_x_m = 1.0;
  s.goal_x_m = -1.5;
  sim::EnvConfig cfg;
  cfg.scenario.fixed = s;
  sim::Env env(cfg);
  env.reset(0);
  NavigatorConfig nc = NavigatorConfig::fromSensing(cfg, cfg.reward.goal_tolerance_m);
  nc.controller_from_model = false;
  nc.controller.recovery = recovery;
  Navigator nav(kShippedModel, nc);
  const Goal goal{s.goal_x_m, s.goal_y_m};
  BehindRun run;
  for (;;) {
    const sim::Pose2D p = env.pose();
    const double bearing = std::remainder(std::atan2(goal.y - p.y_m, goal.x - p.x_m) - p.yaw_rad, 2 * M_PI);
    if (std::abs(bearing) <= M_PI / 2) run.facing = true;
    if (!run.facing) run.turn_radius_m = std::max(run.turn_radius_m, std::hypot(p.x_m - s.start_x_m, p.y_m - s.start_y_m));
    const NavResult r = nav.update(env.lastCameraCloud(), Odometry{p.x_m, p.y_m, p.yaw_rad, env.velocity().v_mps,
                                                                 env.velocity().w_radps, env.time()},
                                   goal, env.time());
    run.last = r.diag.status;
    if (r.diag.status != NavStatus::Ok || env.episodeOver()) break;
    if (!run.facing && r.diag.recovering) ++run.recovering_while_turning;
    run.commands.push_back(r.command);
    env.step(r.diag.action);
  }
  for (const Command& c : run.commands)
    run.trace += "(" + std::to_string(c.v).substr(0, 3) + "," + std::to_string(c.omega).substr(0, 4) + ") ";
  return run;
}

// No command reverses (the action set cannot): the robot first turns on the spot, then drives
// to the goal, and the Navigator reports it reached.
TEST(NavigatorBehaviour, GoalBehindTheRobotTurnsInPlaceThenDrives) {
  const BehindRun run = goalBehind();
  ASSERT_FALSE(run.commands.empty());
  for (const Command& c : run.commands) EXPECT_GE(c.v, 0.0);
  // it turns in place toward the goal first (turn_in_place_deg), then the policy drives there
  EXPECT_EQ(run.commands[0].v, 0.0) << run.trace;
  EXPECT_NE(run.commands[0].omega, 0.0) << run.trace;
  EXPECT_TRUE(run.facing) << run.trace;
  EXPECT_LT(run.turn_radius_m, 1e-9) << run.trace;  // in place
  EXPECT_EQ(run.last, NavStatus::GoalReached) << run.trace;
}

// Turning in place toward the goal (about 17 frames) is no stall, even with a 3-frame window.
TEST(NavigatorBehaviour, TurningInPlaceTowardTheGoalIsNoStall) {
  nav::RecoveryConfig rc;
  rc.enabled = true;
  rc.window_steps = 3;
  const BehindRun run = goalBehind(rc);
  ASSERT_GT(run.commands.size(), 5u);
  EXPECT_EQ(run.recovering_while_turning, 0) << run.trace;
  EXPECT_LT(run.turn_radius_m, 1e-9) << run.trace;
  EXPECT_EQ(run.last, NavStatus::GoalReached) << run.trace;
}

}  // namespace
}  // namespace drqn

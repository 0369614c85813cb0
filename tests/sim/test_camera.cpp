/// @file test_camera.cpp  The raycast camera against analytic geometry (noise off), against
/// Bullet's rayTest, and the noise statistics against the formula.
#include "drqn/pointcloud/camera.hpp"
#include "drqn/sim/camera.hpp"
#include "test_helpers.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>

using namespace drqn::sim;
using drqn::pointcloud::DepthCamera;
using drqn::sim::test::boxAt;
using drqn::sim::test::cylinderAt;
using drqn::sim::test::emptyArena;
using drqn::sim::test::roundTableAt;

namespace {
constexpr double kDeg = 3.14159265358979323846 / 180.0;

NoiseConfig noNoise() {
  NoiseConfig n;
  n.enabled = false;
  return n;
}
DepthCamera levelCamera(int w = 80, int h = 60) {
  DepthCamera c;
  c.width = w;
  c.height = h;
  c.mount.pitch_rad = 0.0;
  return c;
}
// A wall whose face is the plane x = d (robot at the origin facing +x), 4 m wide, 2 m high.
Scenario wallAt(double d) {
  Scenario s = emptyArena();
  s.obstacles.push_back(boxAt(d + 0.05, 0.0, 0.1, 8.0, 2.0));
  return s;
}
std::vector<float> render(const Scenario& s, const DepthCamera& cam, const Pose2D& pose = {},
                          const NoiseConfig& noise = noNoise(), std::uint64_t seed = 1) {
  World w(s);
  RaycastCamera camera(cam, noise);
  Rng rng(seed);
  std::vector<float> depth;
  camera.render(w, pose, rng, depth);
  return depth;
}
}  // namespace

TEST(Camera, WallTwoMetresAheadGivesZTwoAtTheCentre) {
  // Level camera: every pixel on a wall perpendicular to the axis has z = 2.0.
  const auto d = render(wallAt(2.0), levelCamera());
  for (int v = 29; v <= 30; ++v) {
    for (int u = 39; u <= 40; ++u) EXPECT_FLOAT_EQ(d[static_cast<std::size_t>(v * 80 + u)], 2.0f);
  }
  // Default mount (pitched down 15 deg), odd size so that pixel (40, 30) is the optical
  // axis: the axis meets the wall 2 m ahead at z = 2 / cos(15 deg).
  DepthCamera cam;
  cam.width = 81;
  cam.height = 61;
  const auto d2 = render(wallAt(2.0), cam);
  EXPECT_NEAR(d2[30 * 81 + 40], 2.0 / std::cos(15.0 * kDeg), 1e-6);
}

TEST(Camera, EveryPixelMatchesTheIntrinsics) {
  // Default pitched camera against the wall x = 2.5: pixel (u, v) casts optical ray
  // ((u - cx)/fx, (v - cy)/fy, 1); its z-depth is where that ray meets the plane.
  DepthCamera cam;
  const auto d = render(wallAt(2.5), cam);
  const Eigen::Isometry3d T = cam.mount.cameraToRobot();
  int checked = 0;
  for (int v = 0; v < cam.height; ++v) {
    for (int u = 0; u < cam.width; ++u) {
      const Eigen::Vector3d ray((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy(), 1.0);
      const Eigen::Vector3d dir = T.linear() * ray;
      const Eigen::Vector3d o = T.translation();
      double z_wall = (2.5 - o.x()) / dir.x();
      const double z_ground = dir.z() < 0 ? -o.z() / dir.z() : 1e9;
      const double z = std::min(z_wall, z_ground);
      const float got = d[static_cast<std::size_t>(v * cam.width + u)];
      if (z < cam.min_range_m || z > cam.max_range_m) {
        EXPECT_EQ(got, 0.f);
      } else {
        EXPECT_NEAR(got, z, 1e-5) << u << "," << v;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 3000);
  // The corner pixels' rays span the field of view: atan(cx / fx) = 28.5 deg.
  EXPECT_NEAR(std::atan(cam.cx() / cam.fx()) * 2.0, cam.hfov_rad, 0.02);
  // depthToCloud of the image puts every valid pixel back on the wall (x = 2.5) or floor.
  std::vector<std::uint16_t> mm;
  RaycastCamera::toMillimetres(d, mm);
  drqn::pointcloud::Cloud cloud, robot;
  drqn::pointcloud::depthToCloud(mm, cam, cloud);
  drqn::pointcloud::transformCloud(cloud, T, robot);
  for (const auto& p : robot.points) {
    if (!std::isfinite(p.x)) continue;
    EXPECT_TRUE(std::abs(p.x - 2.5) < 2e-3 || std::abs(p.z) < 2e-3) << p.x << " " << p.z;
  }
}

TEST(Camera, WallNearerThanMinRangeGivesNoValidPixel) {
  const auto d = render(wallAt(0.6), DepthCamera{});
  for (float z : d) EXPECT_EQ(z, 0.f);
  const auto d2 = render(wallAt(0.6), levelCamera());
  for (float z : d2) EXPECT_EQ(z, 0.f);
}

TEST(Camera, HorizontalFieldOfViewIs57Degrees) {
  // A thin tall pole 2 m away at 35 deg is outside the 28.5 deg half-angle, at 25 deg inside.
  const Scenario empty = emptyArena();
  const auto base = render(empty, levelCamera());
  for (double az : {35.0, -35.0, 25.0, -25.0}) {
    Scenario s = emptyArena();
    s.obstacles.push_back(cylinderAt(2.0 * std::cos(az * kDeg), 2.0 * std::sin(az * kDeg), 0.05, 1.5));
    const auto d = render(s, levelCamera());
    int changed = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      if (d[i] != base[i]) {
        ++changed;
        EXPECT_NEAR(d[i], 2.0 * std::cos(az * kDeg) - 0.05, 0.06);
      }
    }
    if (std::abs(az) > 30.0) EXPECT_EQ(changed, 0) << "azimuth " << az;
    else EXPECT_GT(changed, 10) << "azimuth " << az;
  }
}

TEST(Camera, TableTopSeenFromThreeMetresNotFromHalfAMetre) {
  const DepthCamera cam;  // 0.60 m, pitched down 15 deg: top ray 6.5 deg above horizontal
  auto topPixels = [&](double edge_distance) {
    Scenario with = emptyArena(), without = emptyArena();
    with.obstacles.push_back(roundTableAt(edge_distance + 0.5, 0.0, 0.5, 0.75));
    const auto a = render(with, cam), b = render(without, cam);
    const Eigen::Isometry3d T = cam.mount.cameraToRobot();
    int top = 0;
    for (int v = 0; v < cam.height; ++v) {
      for (int u = 0; u < cam.width; ++u) {
        const auto i = static_cast<std::size_t>(v * cam.width + u);
        if (a[i] == b[i] || a[i] == 0.f) continue;
        const Eigen::Vector3d p = T * (Eigen::Vector3d((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy(), 1.0) * a[i]);
        if (p.z() > 0.7205) ++top;  // the top spans 0.72-0.75 m; the foot ends at 0.72 m
      }
    }
    return top;
  };
  EXPECT_GT(topPixels(3.0), 5);
  EXPECT_EQ(topPixels(0.5), 0);
}

TEST(Camera, CulledCasterEqualsBruteForceAndBullet) {
  Scenario s = emptyArena(8.5);  // no wall exactly at the 4.0 m range limit
  s.obstacles.push_back(boxAt(1.8, 0.4, 0.6, 0.4, 0.8));
  s.obstacles.back().yaw_deg = 25.0;
  s.obstacles.push_back(cylinderAt(2.4, -0.9, 0.3, 1.2));
  s.obstacles.push_back(roundTableAt(3.0, 0.8, 0.45, 0.74));
  ObstacleSpec desk;
  desk.type = ObstacleType::Desk;
  desk.x_m = 1.6;
  desk.y_m = -0.2;
  desk.size_x_m = 1.2;
  desk.size_y_m = 0.6;
  desk.height_m = 0.75;
  desk.yaw_deg = 80.0;
  s.obstacles.push_back(desk);
  World w(s);
  for (const DepthCamera& cam : {DepthCamera{}, levelCamera(160, 120)}) {
    RaycastCamera camera(cam, noNoise());
    Rng rng(3);
    for (const Pose2D& pose : {Pose2D{0.0, 0.0, 0.0}, Pose2D{-1.0, 0.5, 0.3}, Pose2D{3.0, -2.0, 2.2}}) {
      std::vector<float> fast, bullet;
      camera.render(w, pose, rng, fast);
      camera.renderBullet(w, pose, bullet);
      const Eigen::Isometry3d T = camera.cameraToWorld(pose);
      int agree = 0, valid = 0;
      for (int v = 0; v < cam.height; ++v) {
        for (int u = 0; u < cam.width; ++u) {
          const auto i = static_cast<std::size_t>(v * cam.width + u);
          const Eigen::Vector3d d = T.linear() * Eigen::Vector3d((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy(), 1.0);
          RayHit hit;
          float brute = 0.f;
          if (w.raycast(T.translation(), d, 1e9, hit) && hit.t >= cam.min_range_m && hit.t <= cam.max_range_m)
            brute = static_cast<float>(hit.t);
          ASSERT_EQ(fast[i], brute) << "pixel " << u << "," << v;
          valid += fast[i] > 0.f;
          agree += std::abs(fast[i] - bullet[i]) < 1e-2f;
        }
      }
      // Bullet's convex cast errs by millimetres on cylinders and misses some grazing hits.
      EXPECT_GE(agree, static_cast<int>(0.98 * cam.width * cam.height));
      EXPECT_GT(valid, 0);
    }
  }
}

TEST(Camera, AxialNoiseMatchesTheFormulaWithin10Percent) {
  NoiseConfig noise;  // full model, but no dropouts or speckles in the statistics
  noise.dropout_prob = 0.0;
  noise.speckle_prob = 0.0;
  for (double dist : {1.0, 2.0, 3.0}) {
    const Scenario s = wallAt(dist);
    World w(s);
    RaycastCamera camera(levelCamera(), noise);
    Rng rng(42);
    std::vector<float> depth;
    double sum = 0.0, sum2 = 0.0;
    int n = 0;
    for (int frame = 0; frame < 300; ++frame) {
      camera.render(w, {}, rng, depth);
      for (int v = 20; v < 30; ++v) {  // above the floor: every ray meets the wall
        for (int u = 30; u < 50; ++u) {
          const double z = depth[static_cast<std::size_t>(v * 80 + u)];
          ASSERT_GT(z, 0.0);
          sum += z;
          sum2 += z * z;
          ++n;
        }
      }
    }
    const double mean = sum / n;
    const double sd = std::sqrt(sum2 / n - mean * mean);
    const double expected = noise.axialSigma(dist);
    EXPECT_NEAR(mean, dist, 0.2 * expected) << "seed 42, distance " << dist;
    EXPECT_NEAR(sd / expected, 1.0, 0.10) << "seed 42, distance " << dist << ": sd " << sd << " vs " << expected;
  }
}

TEST(Camera, DropoutsAndSpecklesAtTheirRates) {
  NoiseConfig noise;
  noise.dropout_prob = 0.05;
  noise.speckle_prob = 0.01;
  const Scenario s = wallAt(2.0);
  World w(s);
  RaycastCamera camera(levelCamera(), noise);
  Rng rng(5);
  std::vector<float> depth;
  int invalid = 0, far = 0, n = 0;
  for (int frame = 0; frame < 100; ++frame) {
    camera.render(w, {}, rng, depth);
    for (int v = 0; v < 30; ++v) {
      for (int u = 0; u < 80; ++u, ++n) {
        const float z = depth[static_cast<std::size_t>(v * 80 + u)];
        invalid += z == 0.f;
        far += z != 0.f && std::abs(z - 2.0f) > 0.1f;
      }
    }
  }
  // Dropped pixels stay invalid unless they become speckles (rate 0.01).
  EXPECT_NEAR(static_cast<double>(invalid) / n, 0.05 * 0.99, 0.01);
  // Speckles are uniform in [0.8, 4]: 1 - 0.2/3.2 of them land more than 0.1 m off the wall.
  EXPECT_NEAR(static_cast<double>(far) / n, 0.01 * (1.0 - 0.2 / 3.2), 0.003);
}

TEST(Camera, NoiseIsSeededAndSwitchable) {
  const Scenario s = wallAt(2.0);
  const auto a = render(s, DepthCamera{}, {}, NoiseConfig{}, 9);
  const auto b = render(s, DepthCamera{}, {}, NoiseConfig{}, 9);
  const auto c = render(s, DepthCamera{}, {}, NoiseConfig{}, 10);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  const auto exact1 = render(s, DepthCamera{}, {}, noNoise(), 9);
  const auto exact2 = render(s, DepthCamera{}, {}, noNoise(), 10);
  EXPECT_EQ(exact1, exact2);
}

TEST(Camera, DepthPngRoundTripsMillimetres) {
  const auto d = render(wallAt(2.0), DepthCamera{});
  std::vector<std::uint16_t> mm;
  RaycastCamera::toMillimetres(d, mm);
  const std::string path = (drqn::test::tempDir() / "test_sim_depth.png").string();
  writeDepthPng(path, mm, 80, 60);
  const cv::Mat back = cv::imread(path, cv::IMREAD_UNCHANGED);
  ASSERT_EQ(back.type(), CV_16UC1);
  for (int i = 0; i < 80 * 60; ++i) EXPECT_EQ(back.at<std::uint16_t>(i / 80, i % 80), mm[static_cast<std::size_t>(i)]);
  EXPECT_THROW(writeDepthPng(path, mm, 81, 60), Error);
}

#include "fixtures.hpp"

#include <yaml-cpp/yaml.h>

namespace drqn::pointcloud::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(CameraMount, OpticalAxesMapToTheRobotFrame) {
  CameraMount level;
  level.pitch_rad = 0;
  const auto t = level.cameraToRobot();
  // optical z (forward) -> robot x; optical x (right) -> robot -y; optical y (down) -> robot -z
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitZ()).isApprox(Eigen::Vector3d::UnitX()));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitX()).isApprox(-Eigen::Vector3d::UnitY()));
  EXPECT_TRUE((t.linear() * Eigen::Vector3d::UnitY()).isApprox(-Eigen::Vector3d::UnitZ()));
  EXPECT_TRUE(t.translation().isApprox(Eigen::Vector3d(0, 0, 0.6)));
}

TEST(CameraMount, DefaultPitchLooksDown15Degrees) {
  const auto t = CameraMount{}.cameraToRobot();
  const Eigen::Vector3d p = t * Eigen::Vector3d(0, 0, 2.0);  // 2 m along the optical axis
  EXPECT_NEAR(p.x(), 2.0 * std::cos(15 * kPi / 180), 1e-12);
  EXPECT_NEAR(p.y(), 0.0, 1e-12);
  EXPECT_NEAR(p.z(), 0.6 - 2.0 * std::sin(15 * kPi / 180), 1e-12);
}

TEST(CameraMount, FromYamlInDegrees) {
  const auto m = CameraMount::fromYaml(YAML::Load("{z: 0.5, pitch: 10, yaw: 90}"));
  EXPECT_DOUBLE_EQ(m.z_m, 0.5);
  EXPECT_NEAR(m.pitch_rad, 10 * kPi / 180, 1e-15);
  EXPECT_NEAR(m.yaw_rad, kPi / 2, 1e-15);
  EXPECT_THROW(CameraMount::fromYaml(YAML::Load("{height: 0.5}")), Error);
}

TEST(CameraMount, FromValuesInDegrees) {
  const auto m = CameraMount::fromValues({0.1, -0.2, 0.5, 2, 5, 90});
  EXPECT_DOUBLE_EQ(m.x_m, 0.1);
  EXPECT_DOUBLE_EQ(m.y_m, -0.2);
  EXPECT_DOUBLE_EQ(m.z_m, 0.5);
  EXPECT_NEAR(m.roll_rad, 2 * kPi / 180, 1e-15);
  EXPECT_NEAR(m.pitch_rad, 5 * kPi / 180, 1e-15);
  EXPECT_NEAR(m.yaw_rad, kPi / 2, 1e-15);
  try {
    CameraMount::fromValues({0, 0, 0.6, 0, 15});
    FAIL() << "five values accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("got 5"), std::string::npos) << e.what();
  }
  try {
    CameraMount::fromValues({0, 0, 0.6, 0, std::nan(""), 0});
    FAIL() << "NaN pitch accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("pitch"), std::string::npos) << e.what();
  }
}

TEST(CameraMount, AMountNoRobotCouldCarryIsNamed) {
  auto errorOf = [](const std::string& yaml) {
    try {
      CameraMount::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(errorOf("{z: -0.1}"), "camera mount: z = -0.1 m (the camera must be above the floor) is outside (0, 3]");
  EXPECT_EQ(errorOf("{z: 0}"), "camera mount: z = 0 m (the camera must be above the floor) is outside (0, 3]");
  EXPECT_EQ(errorOf("{pitch: 1e6}"), "camera mount: pitch = 1e+06 deg is outside [-90, 90]");
  EXPECT_EQ(errorOf("{x: 5}"), "camera mount: x = 5 m is outside [-2, 2]");
  EXPECT_EQ(errorOf("{yaw: -180, pitch: -90, z: 3}"), "no error");
  EXPECT_THROW(CameraMount::fromValues({0, 0, -1, 0, 15, 0}), Error);
  DepthCamera c;
  c.mount.pitch_rad = 2.0;  // 115 degrees
  EXPECT_THROW(c.validate(), Error);
}

TEST(DepthCamera, IntrinsicsFromTheFieldOfView) {
  DepthCamera cam;  // 80 x 60, 57 x 43 degrees
  EXPECT_NEAR(cam.fx(), 40.0 / std::tan(28.5 * kPi / 180), 1e-9);
  EXPECT_NEAR(cam.fy(), 30.0 / std::tan(21.5 * kPi / 180), 1e-9);
  EXPECT_DOUBLE_EQ(cam.cx(), 39.5);
  EXPECT_DOUBLE_EQ(cam.cy(), 29.5);
  // The outer pixel edges lie on the field of view.
  EXPECT_NEAR(std::atan((0 - 0.5 - cam.cx()) / cam.fx()), -28.5 * kPi / 180, 1e-12);
}

TEST(DepthCamera, DepthImageToCloud) {
  DepthCamera cam;
  cam.width = 4;
  cam.height = 2;
  std::vector<std::uint16_t> depth = {2000, 0, 700, 4001, 800, 4000, 1500, 3000};
  Cloud c;
  depthToCloud(depth, cam, c);
  ASSERT_EQ(c.width, 4u);
  ASSERT_EQ(c.height, 2u);
  EXPECT_FLOAT_EQ(c(0, 0).z, 2.0f);
  EXPECT_NEAR(c(0, 0).x, (0 - 1.5) / cam.fx() * 2.0, 1e-6);
  EXPECT_NEAR(c(0, 0).y, (0 - 0.5) / cam.fy() * 2.0, 1e-6);
  EXPECT_TRUE(std::isnan(c(1, 0).z));  // 0 = invalid
  EXPECT_TRUE(std::isnan(c(2, 0).z));  // nearer than 0.8 m
  EXPECT_TRUE(std::isnan(c(3, 0).z));  // farther than 4.0 m
  EXPECT_FLOAT_EQ(c(0, 1).z, 0.8f);    // the range is inclusive
  EXPECT_FLOAT_EQ(c(1, 1).z, 4.0f);
  EXPECT_THROW(depthToCloud(std::vector<std::uint16_t>(7), cam, c), Error);
}

TEST(TransformCloud, NanStaysNanAndInPlaceWorks) {
  Cloud c;
  c.push_back(Point(0, 0, 1));
  c.push_back(Point(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  transformCloud(c, CameraMount{}.cameraToRobot(), c);
  EXPECT_NEAR(c[0].x, std::cos(15 * kPi / 180), 1e-6);
  EXPECT_TRUE(std::isnan(c[1].x));
}

}  // namespace
}  // namespace drqn::pointcloud::test

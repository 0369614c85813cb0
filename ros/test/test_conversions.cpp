// The node's message conversions, without a roscore: PointCloud2 layouts, quaternions, the
// costmap as OccupancyGrid (orientation checked against geometry and a real LocalCostmap) and
// as Image.
#include "drqn_ros/conversions.hpp"

#include "drqn/costmap/costmap.hpp"
#include "drqn/pointcloud/camera.hpp"

#include <gtest/gtest.h>
#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>

namespace drqn::rosnode {
namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;
constexpr double kPi = 3.14159265358979323846;
const float kNaN = std::numeric_limits<float>::quiet_NaN();

template <typename F>
std::string errorOf(F&& f) {
  try {
    f();
  } catch (const ConversionError& e) {
    return e.what();
  }
  return "";
}

std_msgs::Header header(const std::string& frame, double stamp) {
  std_msgs::Header h;
  h.frame_id = frame;
  h.stamp = ros::Time(stamp);
  return h;
}

// A 3 x 2 organized cloud with a NaN point.
Cloud organized() {
  Cloud c;
  c.width = 3;
  c.height = 2;
  c.points = {{0.f, 0.f, 1.f},   {0.5f, -0.25f, 2.f}, {kNaN, kNaN, kNaN},
              {1.f, 2.f, 3.5f},  {-1.f, 0.125f, 4.f}, {0.f, 0.f, 0.8f}};
  c.is_dense = false;
  return c;
}

void expectSameCloud(const Cloud& a, const Cloud& b) {
  ASSERT_EQ(a.width, b.width);
  ASSERT_EQ(a.height, b.height);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const float x = a[i].data[k], y = b[i].data[k];
      if (std::isnan(x)) {
        EXPECT_TRUE(std::isnan(y)) << "point " << i << " coordinate " << k;
      } else {
        EXPECT_EQ(x, y) << "point " << i << " coordinate " << k;
      }
    }
  }
}

TEST(CloudConversion, RoundTripKeepsOrganizationAndNaN) {
  const Cloud in = organized();
  sensor_msgs::PointCloud2 msg;
  cloudToMsg(in, header("camera_depth_optical_frame", 12.5), msg);
  EXPECT_EQ(msg.header.frame_id, "camera_depth_optical_frame");
  EXPECT_EQ(msg.width, 3u);
  EXPECT_EQ(msg.height, 2u);
  EXPECT_EQ(msg.point_step, 16u);
  EXPECT_EQ(msg.row_step, 48u);
  EXPECT_EQ(msg.data.size(), 96u);
  ASSERT_EQ(msg.fields.size(), 3u);
  EXPECT_EQ(msg.fields[2].name, "z");
  EXPECT_EQ(msg.fields[2].offset, 8u);
  EXPECT_FALSE(msg.is_dense);
  Cloud out;
  cloudFromMsg(msg, out);
  expectSameCloud(in, out);
  EXPECT_FALSE(out.is_dense);
}

TEST(CloudConversion, DenseCloudIsDense) {
  Cloud in;
  in.points = {{1.f, 2.f, 3.f}, {4.f, 5.f, 6.f}};
  in.width = 2;
  in.height = 1;
  in.is_dense = true;
  sensor_msgs::PointCloud2 msg;
  cloudToMsg(in, header("cam", 1.0), msg);
  Cloud out;
  cloudFromMsg(msg, out);
  expectSameCloud(in, out);
  EXPECT_TRUE(out.is_dense);
}

TEST(CloudConversion, EmptyCloud) {
  sensor_msgs::PointCloud2 msg;  // width = height = 0, no fields, as some drivers send
  Cloud out = organized();
  cloudFromMsg(msg, out);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(out.is_dense);
  cloudToMsg(Cloud{}, header("cam", 0.0), msg);
  cloudFromMsg(msg, out);
  EXPECT_TRUE(out.empty());
}

// A driver-like layout: fields in the order z, rgb, x, y at padded offsets, a 32-byte point, a
// padded row, big-endian doubles for x, y, z.
sensor_msgs::PointCloud2 oddLayout(bool big_endian, bool doubles) {
  sensor_msgs::PointCloud2 msg;
  msg.width = 2;
  msg.height = 2;
  msg.point_step = 40;
  msg.row_step = 2 * 40 + 8;
  msg.is_bigendian = big_endian;
  const std::uint8_t type = doubles ? sensor_msgs::PointField::FLOAT64
                                    : sensor_msgs::PointField::FLOAT32;
  auto field = [&](const char* name, std::uint32_t offset, std::uint8_t datatype) {
    sensor_msgs::PointField f;
    f.name = name;
    f.offset = offset;
    f.datatype = datatype;
    f.count = 1;
    msg.fields.push_back(f);
  };
  field("z", 0, type);
  field("rgb", 8, sensor_msgs::PointField::FLOAT32);
  field("x", 16, type);
  field("y", 24, type);
  msg.data.assign(msg.row_step * msg.height, 0xAB);
  const double values[4][3] = {{0.5, -1.25, 2.0}, {1.5, 0.75, 3.0}, {-0.5, 0.0, 0.9}, {0, 0, 0}};
  for (int i = 0; i < 4; ++i) {
    std::uint8_t* p = msg.data.data() + (i / 2) * msg.row_step + (i % 2) * msg.point_step;
    const std::uint32_t offsets[3] = {16, 24, 0};
    for (int k = 0; k < 3; ++k) {
      std::uint8_t bytes[8];
      std::size_t n;
      if (doubles) {
        std::memcpy(bytes, &values[i][k], 8);
        n = 8;
      } else {
        const float f = static_cast<float>(values[i][k]);
        std::memcpy(bytes, &f, 4);
        n = 4;
      }
      if (big_endian) std::reverse(bytes, bytes + n);
      std::memcpy(p + offsets[k], bytes, n);
    }
  }
  if (!doubles) {
    // Point 3 becomes NaN in x.
    float nan = kNaN;
    std::uint8_t bytes[4];
    std::memcpy(bytes, &nan, 4);
    if (big_endian) std::reverse(bytes, bytes + 4);
    std::memcpy(msg.data.data() + msg.row_step + msg.point_step + 16, bytes, 4);
  }
  return msg;
}

TEST(CloudConversion, ReadsPaddedReorderedFieldsInEitherByteOrder) {
  for (const bool big : {false, true}) {
    for (const bool doubles : {false, true}) {
      SCOPED_TRACE(std::string(big ? "big" : "little") + "-endian " + (doubles ? "FLOAT64" : "FLOAT32"));
      Cloud out;
      cloudFromMsg(oddLayout(big, doubles), out);
      ASSERT_EQ(out.width, 2u);
      ASSERT_EQ(out.height, 2u);
      EXPECT_EQ(out[0].x, 0.5f);
      EXPECT_EQ(out[0].y, -1.25f);
      EXPECT_EQ(out[0].z, 2.0f);
      EXPECT_EQ(out[1].x, 1.5f);
      EXPECT_EQ(out[1].z, 3.0f);
      EXPECT_EQ(out[2].x, -0.5f);
      EXPECT_EQ(out[2].z, 0.9f);
      if (doubles) {
        EXPECT_EQ(out[3].x, 0.0f);
        EXPECT_TRUE(out.is_dense);
      } else {
        EXPECT_TRUE(std::isnan(out[3].x));
        EXPECT_FALSE(out.is_dense);
      }
    }
  }
}

TEST(CloudConversion, BadMessagesNameTheProblem) {
  sensor_msgs::PointCloud2 msg;
  cloudToMsg(organized(), header("cam", 0.0), msg);

  auto no_z = msg;
  no_z.fields.pop_back();
  EXPECT_EQ(errorOf([&] { Cloud c; cloudFromMsg(no_z, c); }), "PointCloud2: no field 'z'");

  auto int_x = msg;
  int_x.fields[0].datatype = sensor_msgs::PointField::UINT16;
  EXPECT_EQ(errorOf([&] { Cloud c; cloudFromMsg(int_x, c); }),
            "PointCloud2: field 'x' has datatype 4, expected FLOAT32 (7) or FLOAT64 (8)");

  auto far_y = msg;
  far_y.fields[1].offset = 14;
  EXPECT_EQ(errorOf([&] { Cloud c; cloudFromMsg(far_y, c); }),
            "PointCloud2: field 'y' at offset 14 does not fit point_step 16");

  auto short_row = msg;
  short_row.row_step = 40;
  EXPECT_EQ(errorOf([&] { Cloud c; cloudFromMsg(short_row, c); }),
            "PointCloud2: row_step 40 is less than width 3 * point_step 16");

  auto truncated = msg;
  truncated.data.resize(95);
  EXPECT_EQ(errorOf([&] { Cloud c; cloudFromMsg(truncated, c); }),
            "PointCloud2: data has 95 bytes, height 2 * row_step 48 needs 96");
}

TEST(Quaternion, YawRoundTripAndNormalization) {
  for (const double yaw : {0.0, 0.3, -1.2, 2.9, -3.1, kPi / 2}) {
    EXPECT_NEAR(yawFromQuaternion(quaternionFromYaw(yaw)), yaw, 1e-12) << yaw;
  }
  geometry_msgs::Quaternion q = quaternionFromYaw(0.7);
  q.x *= 3; q.y *= 3; q.z *= 3; q.w *= 3;  // not normalized
  EXPECT_NEAR(yawFromQuaternion(q), 0.7, 1e-12);
  // Yaw of a rotation with roll and pitch: 90 degrees about z after 90 degrees about x.
  geometry_msgs::Quaternion zx;  // q = qz(90) * qx(90)
  zx.w = 0.5; zx.x = 0.5; zx.y = 0.5; zx.z = 0.5;
  EXPECT_NEAR(yawFromQuaternion(zx), kPi / 2, 1e-12);
}

TEST(Quaternion, InvalidQuaternionsThrow) {
  geometry_msgs::Quaternion zero;
  zero.w = 0.0;
  EXPECT_EQ(errorOf([&] { yawFromQuaternion(zero); }),
            "orientation quaternion (0, 0, 0, 0) has norm 0, not a rotation");
  geometry_msgs::Quaternion nan = quaternionFromYaw(0.0);
  nan.z = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(errorOf([&] { yawFromQuaternion(nan); }),
            "orientation quaternion (0, 0, nan, 1) is not finite");
}

TEST(Occupancy, CellValues) {
  EXPECT_EQ(occupancyValue(costmap::FREE), 0);
  EXPECT_EQ(occupancyValue(costmap::FOOTPRINT), 0);
  EXPECT_EQ(occupancyValue(costmap::UNKNOWN), -1);
  EXPECT_EQ(occupancyValue(costmap::OBSTACLE), 100);
  EXPECT_EQ(errorOf([] { occupancyValue(7); }),
            "costmap cell value 7 is none of FREE 0, FOOTPRINT 64, UNKNOWN 128, OBSTACLE 255");
}

// A 4 x 6 image (4 rows along x, 6 columns along y) with distinct marks: the exact grid.
TEST(Occupancy, SmallImageExactGrid) {
  // Row 0 is ahead, column 0 on the left. 'O' obstacle, '.' free, '?' unknown, 'f' footprint.
  const char* rows[4] = {"O.....",
                         "?.....",
                         "..ff..",
                         ".....O"};
  cv::Mat img(4, 6, CV_8UC1);
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 6; ++c) {
      const char ch = rows[r][c];
      img.at<std::uint8_t>(r, c) = ch == 'O' ? 255 : ch == '?' ? 128 : ch == 'f' ? 64 : 0;
    }
  }
  nav_msgs::OccupancyGrid grid;
  costmapToOccupancyGrid(img, 0.5, 0.0, 0.0, 0.0, header("base_link", 3.0), grid);
  EXPECT_EQ(grid.header.frame_id, "base_link");
  EXPECT_EQ(grid.info.map_load_time, ros::Time(3.0));
  EXPECT_EQ(grid.info.width, 4u);   // along the robot's x
  EXPECT_EQ(grid.info.height, 6u);  // along its y
  EXPECT_FLOAT_EQ(grid.info.resolution, 0.5f);
  EXPECT_DOUBLE_EQ(grid.info.origin.position.x, -1.0);
  EXPECT_DOUBLE_EQ(grid.info.origin.position.y, -1.5);
  EXPECT_DOUBLE_EQ(grid.info.origin.orientation.w, 1.0);
  // Grid rows j (along y, from the right side of the robot, y = -1.5) printed from j = 0, each
  // row i = 0..3 from behind (x = -1) to ahead: image (r, c) = (3 - i, 5 - j).
  const std::vector<std::int8_t> expected = {
      100, 0, 0, 0,   // j = 0: image column 5 (the rightmost), rows 3, 2, 1, 0
      0, 0, 0, 0,     // column 4
      0, 0, 0, 0,     // column 3 (footprint at row 2)
      0, 0, 0, 0,     // column 2 (footprint at row 2)
      0, 0, 0, 0,     // column 1
      0, 0, -1, 100,  // column 0 (the leftmost): row 1 unknown, row 0 obstacle
  };
  EXPECT_EQ(grid.data, expected);
}

// Every grid cell's centre, placed in the odometry frame through info.origin, falls into the
// image cell that DESIGN.md's orientation assigns to that point: the grid is geometry, not
// just an index permutation.
TEST(Occupancy, GridCellCentresMatchDesignOrientation) {
  const int n = 60;
  const double res = 0.1;
  cv::Mat img(n, n, CV_8UC1);
  const std::uint8_t values[4] = {0, 64, 128, 255};
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) img.at<std::uint8_t>(r, c) = values[(r * 7 + c * 3 + r * c) % 4];
  }
  const double rx = 1.7, ry = -0.4, ryaw = 2.3;
  nav_msgs::OccupancyGrid grid;
  costmapToOccupancyGrid(img, res, rx, ry, ryaw, header("odom", 0.0), grid);
  const double oyaw = yawFromQuaternion(grid.info.origin.orientation);
  EXPECT_NEAR(oyaw, ryaw, 1e-12);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      // Centre of grid cell (i, j) in the odometry frame.
      const double gx = (i + 0.5) * res, gy = (j + 0.5) * res;
      const double wx = grid.info.origin.position.x + std::cos(oyaw) * gx - std::sin(oyaw) * gy;
      const double wy = grid.info.origin.position.y + std::sin(oyaw) * gx + std::cos(oyaw) * gy;
      // The same point in the robot frame, then DESIGN.md's cell.
      const double dx = wx - rx, dy = wy - ry;
      const double x = std::cos(ryaw) * dx + std::sin(ryaw) * dy;
      const double y = -std::sin(ryaw) * dx + std::cos(ryaw) * dy;
      const int r = static_cast<int>(std::floor((3.0 - x) / res));
      const int c = static_cast<int>(std::floor((3.0 - y) / res));
      ASSERT_EQ(grid.data[j * n + i], occupancyValue(img.at<std::uint8_t>(r, c)))
          << "grid (" << i << ", " << j << ") -> image (" << r << ", " << c << ")";
    }
  }
}

// A real LocalCostmap with a wall 2.05 m ahead of a robot at (1, 2) heading 90 degrees: the grid
// marks the wall's cells at the wall's odometry-frame position, and the footprint as free.
TEST(Occupancy, LocalCostmapWallLandsAtItsOdometryPosition) {
  costmap::LocalCostmap map;
  pcl::PointCloud<pcl::PointXYZ> wall;  // robot frame: x = 2.05 m, y in [-0.5, 0.5], two heights
  for (int k = -10; k <= 10; ++k) {
    wall.push_back({2.05f, 0.05f * static_cast<float>(k), 0.3f});
    wall.push_back({2.05f, 0.05f * static_cast<float>(k), 0.6f});
  }
  const costmap::Pose2D pose{1.0, 2.0, kPi / 2};
  map.update(wall, pose, pointcloud::DepthCamera{});
  const cv::Mat img = map.image();
  nav_msgs::OccupancyGrid grid;
  costmapToOccupancyGrid(img, 0.1, pose.x_m, pose.y_m, pose.yaw_rad, header("odom", 0.0), grid);
  // The robot faces +y: the wall is at odometry y = 2 + 2.05, x in [0.5, 1.5].
  const double ox = grid.info.origin.position.x, oy = grid.info.origin.position.y;
  auto cellAt = [&](double wx, double wy) {
    // Grid axes: x along the robot's heading (+y of odom), y along its left (-x of odom).
    const double gx = (wy - oy), gy = -(wx - ox);
    const int i = static_cast<int>(std::floor(gx / 0.1)), j = static_cast<int>(std::floor(gy / 0.1));
    return grid.data[j * 60 + i];
  };
  EXPECT_NEAR(ox, 1.0 + 3.0, 1e-9);  // corner (-3, -3) of the robot frame: right of and behind it
  EXPECT_NEAR(oy, 2.0 - 3.0, 1e-9);
  int wall_cells = 0;
  for (double wx = 0.55; wx < 1.5; wx += 0.1) {
    EXPECT_EQ(cellAt(wx, 4.05), 100) << wx;
    ++wall_cells;
  }
  EXPECT_EQ(wall_cells, 10);
  EXPECT_EQ(cellAt(1.0, 2.0), 0);    // the footprint
  EXPECT_EQ(cellAt(1.0, 1.0), -1);   // behind the robot: never seen
  EXPECT_EQ(cellAt(1.0, 3.5), 0);    // seen through on the way to the wall
  // Counts agree with the image's.
  const auto count = [&](std::int8_t v) { return std::count(grid.data.begin(), grid.data.end(), v); };
  EXPECT_EQ(count(100), cv::countNonZero(img == 255));
  EXPECT_EQ(count(-1), cv::countNonZero(img == 128));
  EXPECT_EQ(count(0), cv::countNonZero(img == 0) + cv::countNonZero(img == 64));
}

TEST(Occupancy, BadImagesThrow) {
  nav_msgs::OccupancyGrid grid;
  const auto h = header("odom", 0.0);
  EXPECT_EQ(errorOf([&] { costmapToOccupancyGrid(cv::Mat(), 0.1, 0, 0, 0, h, grid); }),
            "OccupancyGrid: the costmap must be a non-empty CV_8UC1 image, got 0x0 of type 0");
  EXPECT_EQ(errorOf([&] { costmapToOccupancyGrid(cv::Mat(2, 2, CV_32FC1, 0.f), 0.1, 0, 0, 0, h, grid); }),
            "OccupancyGrid: the costmap must be a non-empty CV_8UC1 image, got 2x2 of type 5");
  EXPECT_EQ(errorOf([&] { costmapToOccupancyGrid(cv::Mat(2, 2, CV_8UC1, cv::Scalar(0)), 0.0, 0, 0, 0, h, grid); }),
            "OccupancyGrid: resolution 0 m must be positive and finite");
  cv::Mat odd(2, 3, CV_8UC1, cv::Scalar(0));
  odd.at<std::uint8_t>(1, 2) = 200;
  EXPECT_EQ(errorOf([&] { costmapToOccupancyGrid(odd, 0.1, 0, 0, 0, h, grid); }),
            "OccupancyGrid: costmap (row 1, column 2): costmap cell value 200 is none of FREE 0, "
            "FOOTPRINT 64, UNKNOWN 128, OBSTACLE 255");
}

TEST(CostmapImage, Mono8CopyOfTheCostmap) {
  cv::Mat img(3, 5, CV_8UC1);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 5; ++c) img.at<std::uint8_t>(r, c) = static_cast<std::uint8_t>(10 * r + c);
  }
  const cv::Mat roi = cv::Mat(7, 9, CV_8UC1, cv::Scalar(1))(cv::Rect(2, 1, 5, 3));  // strided
  img.copyTo(roi);
  for (const cv::Mat& m : {img, roi}) {
    sensor_msgs::Image out;
    costmapToImage(m, header("base_link", 2.0), out);
    EXPECT_EQ(out.header.frame_id, "base_link");
    EXPECT_EQ(out.encoding, "mono8");
    EXPECT_EQ(out.height, 3u);
    EXPECT_EQ(out.width, 5u);
    EXPECT_EQ(out.step, 5u);
    EXPECT_EQ(out.is_bigendian, 0);
    const std::vector<std::uint8_t> expected = {0, 1, 2, 3, 4, 10, 11, 12, 13, 14, 20, 21, 22, 23, 24};
    EXPECT_EQ(out.data, expected);
  }
  sensor_msgs::Image out;
  EXPECT_EQ(errorOf([&] { costmapToImage(cv::Mat(), header("x", 0), out); }),
            "Image: the costmap must be a non-empty CV_8UC1 image, got 0x0 of type 0");
}

}  // namespace
}  // namespace drqn::rosnode

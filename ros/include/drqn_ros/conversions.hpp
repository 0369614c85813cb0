/// @file conversions.hpp  Conversions between ROS 1 messages and drqn's types, used by
/// drqn_ros_node: PointCloud2 <-> PCL cloud, quaternion <-> yaw, the costmap image ->
/// nav_msgs/OccupancyGrid and sensor_msgs/Image. Pure functions: no roscore, no node handle.
#pragma once

#include <geometry_msgs/Quaternion.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/Header.h>

#include <opencv2/core/mat.hpp>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>

#include <cstdint>
#include <stdexcept>
#include <string>

namespace drqn::rosnode {

/// Thrown for a message that cannot be converted; the message names the field and value.
class ConversionError : public std::runtime_error {
 public:
  explicit ConversionError(const std::string& what) : std::runtime_error(what) {}
};

/// Reads the x, y, z fields of a PointCloud2 (FLOAT32 or FLOAT64, either byte order, any
/// point_step/row_step padding, other fields ignored) into `out`, keeping the organization:
/// out.width = msg.width, out.height = msg.height, point (u, v) at out[v * width + u]. NaN and
/// infinite points are kept as they are; out.is_dense is true only if every point is finite.
/// out.header is left untouched. Throws ConversionError for a missing or non-float x/y/z field,
/// a field or point outside point_step, row_step < width * point_step, or data shorter than
/// height * row_step.
void cloudFromMsg(const sensor_msgs::PointCloud2& msg, pcl::PointCloud<pcl::PointXYZ>& out);

/// Writes `cloud` as a little-endian PointCloud2 with FLOAT32 fields x, y, z at offsets 0, 4, 8,
/// point_step 16 (PCL's PointXYZ layout), row_step 16 * width, the cloud's width, height and
/// is_dense, and the given header.
void cloudToMsg(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std_msgs::Header& header,
                sensor_msgs::PointCloud2& msg);

/// Heading (rotation about z, radians in [-pi, pi]) of a quaternion, which is normalized first:
/// atan2(2(wz + xy), 1 - 2(y^2 + z^2)). Throws ConversionError for a non-finite component or a
/// norm below 1e-9.
double yawFromQuaternion(const geometry_msgs::Quaternion& q);

/// The quaternion of a pure rotation by `yaw_rad` about z: (0, 0, sin(yaw/2), cos(yaw/2)).
geometry_msgs::Quaternion quaternionFromYaw(double yaw_rad);

/// OccupancyGrid value of a costmap cell (DESIGN.md encoding): FREE (0) -> 0, FOOTPRINT (64)
/// -> 0 (the robot stands on free floor), UNKNOWN (128) -> -1, OBSTACLE (255) -> 100.
/// Throws ConversionError for any other value.
std::int8_t occupancyValue(std::uint8_t cell);

/// The egocentric costmap image as an OccupancyGrid in a frame where the robot stands at
/// (robot_x_m, robot_y_m) with heading robot_yaw_rad (the odometry frame with the pose the
/// costmap was built at, or the robot's own frame with a zero pose).
///
/// `costmap` is CV_8UC1, rows x cols, in DESIGN.md's orientation: cell (r, c) covers robot-frame
/// x in [rows*res/2 - res(r+1), rows*res/2 - res*r) and y in [cols*res/2 - res(c+1),
/// cols*res/2 - res*c) (row 0 ahead, column 0 to the left, the robot at the centre).
/// OccupancyGrid is row-major from its origin, the cell (i, j) nearest the origin first:
/// info.width = rows cells along the robot's x, info.height = cols cells along its y,
/// data[j * width + i] = occupancyValue(costmap(rows - 1 - i, cols - 1 - j)), and info.origin is
/// the pose of the grid's corner (x, y) = (-rows*res/2, -cols*res/2) of the robot frame, with
/// the robot's heading. Sets header and info.map_load_time to `header` (and its stamp).
/// Throws ConversionError for an empty or non-CV_8UC1 image, resolution_m <= 0 or not finite,
/// or a cell value outside the encoding (naming row, column and value).
void costmapToOccupancyGrid(const cv::Mat& costmap, double resolution_m, double robot_x_m,
                            double robot_y_m, double robot_yaw_rad, const std_msgs::Header& header,
                            nav_msgs::OccupancyGrid& grid);

/// The costmap image unchanged as a mono8 Image (DESIGN.md's encoding and orientation: row 0 is
/// ahead of the robot, column 0 to its left), step = cols, is_bigendian 0. Throws
/// ConversionError for an empty or non-CV_8UC1 image.
void costmapToImage(const cv::Mat& costmap, const std_msgs::Header& header,
                    sensor_msgs::Image& image);

}  // namespace drqn::rosnode

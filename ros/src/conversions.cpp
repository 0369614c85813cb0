#include "drqn_ros/conversions.hpp"

#include <sensor_msgs/PointField.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

namespace drqn::rosnode {
namespace {

constexpr bool kHostBigEndian = __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__;

struct FieldLayout {
  std::uint32_t offset = 0;
  std::uint32_t size = 0;  // 4 (FLOAT32) or 8 (FLOAT64)
};

FieldLayout findField(const sensor_msgs::PointCloud2& msg, const char* name) {
  const auto it = std::find_if(msg.fields.begin(), msg.fields.end(),
                               [&](const sensor_msgs::PointField& f) { return f.name == name; });
  if (it == msg.fields.end()) {
    throw ConversionError(std::string("PointCloud2: no field '") + name + "'");
  }
  FieldLayout layout;
  if (it->datatype == sensor_msgs::PointField::FLOAT32) {
    layout.size = 4;
  } else if (it->datatype == sensor_msgs::PointField::FLOAT64) {
    layout.size = 8;
  } else {
    throw ConversionError(std::string("PointCloud2: field '") + name + "' has datatype " +
                          std::to_string(static_cast<int>(it->datatype)) +
                          ", expected FLOAT32 (7) or FLOAT64 (8)");
  }
  if (it->count < 1) {
    throw ConversionError(std::string("PointCloud2: field '") + name + "' has count 0");
  }
  layout.offset = it->offset;
  if (static_cast<std::uint64_t>(layout.offset) + layout.size > msg.point_step) {
    throw ConversionError(std::string("PointCloud2: field '") + name + "' at offset " +
                          std::to_string(layout.offset) + " does not fit point_step " +
                          std::to_string(msg.point_step));
  }
  return layout;
}

float readField(const std::uint8_t* p, const FieldLayout& f, bool swap) {
  std::uint8_t bytes[8];
  std::memcpy(bytes, p + f.offset, f.size);
  if (swap) std::reverse(bytes, bytes + f.size);
  if (f.size == 4) {
    float v;
    std::memcpy(&v, bytes, 4);
    return v;
  }
  double v;
  std::memcpy(&v, bytes, 8);
  return static_cast<float>(v);
}

void checkCostmap(const cv::Mat& costmap, const char* what) {
  if (costmap.empty() || costmap.type() != CV_8UC1) {
    std::ostringstream os;
    os << what << ": the costmap must be a non-empty CV_8UC1 image, got " << costmap.rows << "x"
       << costmap.cols << " of type " << costmap.type();
    throw ConversionError(os.str());
  }
}

}  // namespace

void cloudFromMsg(const sensor_msgs::PointCloud2& msg, pcl::PointCloud<pcl::PointXYZ>& out) {
  const std::uint64_t width = msg.width, height = msg.height;
  const std::uint64_t n = width * height;
  out.clear();
  out.width = 0;
  out.height = 0;
  if (n == 0) {
    out.width = msg.width;
    out.height = msg.height;
    out.is_dense = true;
    return;
  }
  const FieldLayout fx = findField(msg, "x");
  const FieldLayout fy = findField(msg, "y");
  const FieldLayout fz = findField(msg, "z");
  if (static_cast<std::uint64_t>(msg.row_step) < width * msg.point_step) {
    throw ConversionError("PointCloud2: row_step " + std::to_string(msg.row_step) +
                          " is less than width " + std::to_string(width) + " * point_step " +
                          std::to_string(msg.point_step));
  }
  if (static_cast<std::uint64_t>(msg.data.size()) < height * msg.row_step) {
    throw ConversionError("PointCloud2: data has " + std::to_string(msg.data.size()) +
                          " bytes, height " + std::to_string(height) + " * row_step " +
                          std::to_string(msg.row_step) + " needs " +
                          std::to_string(height * msg.row_step));
  }
  const bool swap = (msg.is_bigendian != 0) != kHostBigEndian;
  out.resize(n);
  out.width = msg.width;
  out.height = msg.height;
  bool dense = true;
  for (std::uint64_t v = 0; v < height; ++v) {
    const std::uint8_t* row = msg.data.data() + v * msg.row_step;
    for (std::uint64_t u = 0; u < width; ++u) {
      const std::uint8_t* p = row + u * msg.point_step;
      pcl::PointXYZ& q = out[v * width + u];
      q.x = readField(p, fx, swap);
      q.y = readField(p, fy, swap);
      q.z = readField(p, fz, swap);
      dense = dense && std::isfinite(q.x) && std::isfinite(q.y) && std::isfinite(q.z);
    }
  }
  out.is_dense = dense;
}

void cloudToMsg(const pcl::PointCloud<pcl::PointXYZ>& cloud, const std_msgs::Header& header,
                sensor_msgs::PointCloud2& msg) {
  constexpr std::uint32_t kStep = 16;
  msg.header = header;
  msg.height = cloud.height;
  msg.width = cloud.width;
  msg.fields.resize(3);
  const char* names[3] = {"x", "y", "z"};
  for (std::size_t i = 0; i < 3; ++i) {
    msg.fields[i].name = names[i];
    msg.fields[i].offset = static_cast<std::uint32_t>(4 * i);
    msg.fields[i].datatype = sensor_msgs::PointField::FLOAT32;
    msg.fields[i].count = 1;
  }
  msg.is_bigendian = kHostBigEndian;
  msg.point_step = kStep;
  msg.row_step = kStep * cloud.width;
  msg.is_dense = cloud.is_dense;
  msg.data.assign(static_cast<std::size_t>(msg.row_step) * cloud.height, 0);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const float xyz[3] = {cloud[i].x, cloud[i].y, cloud[i].z};
    std::memcpy(msg.data.data() + i * kStep, xyz, sizeof(xyz));
  }
}

double yawFromQuaternion(const geometry_msgs::Quaternion& q) {
  if (!std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z) || !std::isfinite(q.w)) {
    std::ostringstream os;
    os << "orientation quaternion (" << q.x << ", " << q.y << ", " << q.z << ", " << q.w
       << ") is not finite";
    throw ConversionError(os.str());
  }
  const double norm = std::sqrt(q.x * q.x + q.y * q.y + q.z * q.z + q.w * q.w);
  if (norm < 1e-9) {
    std::ostringstream os;
    os << "orientation quaternion (" << q.x << ", " << q.y << ", " << q.z << ", " << q.w
       << ") has norm " << norm << ", not a rotation";
    throw ConversionError(os.str());
  }
  const double x = q.x / norm, y = q.y / norm, z = q.z / norm, w = q.w / norm;
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

geometry_msgs::Quaternion quaternionFromYaw(double yaw_rad) {
  geometry_msgs::Quaternion q;
  q.x = 0.0;
  q.y = 0.0;
  q.z = std::sin(0.5 * yaw_rad);
  q.w = std::cos(0.5 * yaw_rad);
  return q;
}

std::int8_t occupancyValue(std::uint8_t cell) {
  switch (cell) {
    case 0: return 0;      // FREE
    case 64: return 0;     // FOOTPRINT
    case 128: return -1;   // UNKNOWN
    case 255: return 100;  // OBSTACLE
    default:
      throw ConversionError("costmap cell value " + std::to_string(static_cast<int>(cell)) +
                            " is none of FREE 0, FOOTPRINT 64, UNKNOWN 128, OBSTACLE 255");
  }
}

void costmapToOccupancyGrid(const cv::Mat& costmap, double resolution_m, double robot_x_m,
                            double robot_y_m, double robot_yaw_rad, const std_msgs::Header& header,
                            nav_msgs::OccupancyGrid& grid) {
  checkCostmap(costmap, "OccupancyGrid");
  if (!(resolution_m > 0.0) || !std::isfinite(resolution_m)) {
    std::ostringstream os;
    os << "OccupancyGrid: resolution " << resolution_m << " m must be positive and finite";
    throw ConversionError(os.str());
  }
  const int rows = costmap.rows, cols = costmap.cols;
  grid.header = header;
  grid.info.map_load_time = header.stamp;
  grid.info.resolution = static_cast<float>(resolution_m);
  grid.info.width = static_cast<std::uint32_t>(rows);
  grid.info.height = static_cast<std::uint32_t>(cols);
  // The grid corner in the robot frame, then in the target frame.
  const double cx = -0.5 * rows * resolution_m, cy = -0.5 * cols * resolution_m;
  const double c = std::cos(robot_yaw_rad), s = std::sin(robot_yaw_rad);
  grid.info.origin.position.x = robot_x_m + c * cx - s * cy;
  grid.info.origin.position.y = robot_y_m + s * cx + c * cy;
  grid.info.origin.position.z = 0.0;
  grid.info.origin.orientation = quaternionFromYaw(robot_yaw_rad);
  grid.data.resize(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols));
  for (int j = 0; j < cols; ++j) {
    const int c_img = cols - 1 - j;
    for (int i = 0; i < rows; ++i) {
      const int r_img = rows - 1 - i;
      const std::uint8_t cell = costmap.at<std::uint8_t>(r_img, c_img);
      try {
        grid.data[static_cast<std::size_t>(j) * rows + i] = occupancyValue(cell);
      } catch (const ConversionError& e) {
        throw ConversionError("OccupancyGrid: costmap (row " + std::to_string(r_img) +
                              ", column " + std::to_string(c_img) + "): " + e.what());
      }
    }
  }
}

void costmapToImage(const cv::Mat& costmap, const std_msgs::Header& header,
                    sensor_msgs::Image& image) {
  checkCostmap(costmap, "Image");
  image.header = header;
  image.height = static_cast<std::uint32_t>(costmap.rows);
  image.width = static_cast<std::uint32_t>(costmap.cols);
  image.encoding = "mono8";
  image.is_bigendian = 0;
  image.step = static_cast<std::uint32_t>(costmap.cols);
  image.data.resize(static_cast<std::size_t>(costmap.rows) * costmap.cols);
  for (int r = 0; r < costmap.rows; ++r) {
    std::memcpy(image.data.data() + static_cast<std::size_t>(r) * costmap.cols,
                costmap.ptr<std::uint8_t>(r), static_cast<std::size_t>(costmap.cols));
  }
}

}  // namespace drqn::rosnode

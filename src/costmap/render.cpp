#include "drqn/costmap/render.hpp"

#include "drqn/core/files.hpp"
#include "drqn/costmap/costmap.hpp"

#include <Eigen/Geometry>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <string_view>
#include <vector>

namespace drqn::costmap {
namespace {

const cv::Vec3b kFreeColor(255, 255, 255);
const cv::Vec3b kUnknownColor(150, 150, 150);
const cv::Vec3b kObstacleColor(40, 40, 190);
const cv::Vec3b kFootprintColor(200, 120, 30);
const cv::Scalar kGridColor(205, 205, 205);
const cv::Scalar kFovColor(0, 160, 0);

cv::Vec3b colorOf(std::uint8_t v) {
  switch (v) {
    case FREE:
      return kFreeColor;
    case OBSTACLE:
      return kObstacleColor;
    case FOOTPRINT:
      return kFootprintColor;
    default:
      return kUnknownColor;
  }
}

// 255 where some height of the column above the pixel's ground point, 0 .. max_height, lies
// inside the camera's field of view within its valid depth range.
cv::Mat fieldOfViewMask(int size_px, double half_m, double m_per_px, double max_height_m,
                        const pointcloud::DepthCamera& camera) {
  const Eigen::Isometry3d robot_to_cam = camera.mount.cameraToRobot().inverse();
  const double tan_h = std::tan(0.5 * camera.hfov_rad);
  const double tan_v = std::tan(0.5 * camera.vfov_rad);
  const int heights = std::max(2, static_cast<int>(std::ceil(max_height_m / 0.05)) + 1);
  cv::Mat mask(size_px, size_px, CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < size_px; ++v) {
    const double x = half_m - (v + 0.5) * m_per_px;
    for (int u = 0; u < size_px; ++u) {
      const double y = half_m - (u + 0.5) * m_per_px;
      for (int k = 0; k < heights; ++k) {
        const double z = max_height_m * k / (heights - 1);
        const Eigen::Vector3d q = robot_to_cam * Eigen::Vector3d(x, y, z);
        if (q.z() >= camera.min_range_m && q.z() <= camera.max_range_m &&
            std::abs(q.x()) <= tan_h * q.z() && std::abs(q.y()) <= tan_v * q.z()) {
          mask.at<std::uint8_t>(v, u) = 255;
          break;
        }
      }
    }
  }
  return mask;
}

}  // namespace

cv::Mat renderColor(const LocalCostmap& map, const pointcloud::DepthCamera& camera, int scale) {
  if (scale < 2 || scale > 64)
    throw Error("render: scale " + std::to_string(scale) + " is outside [2, 64]");
  const int n = map.rows();
  const int size_px = n * scale;
  const double res = map.config().resolution_m;
  const double half = 0.5 * map.config().size_m;
  const bool legend = size_px >= 480;
  const int legend_px = legend ? 30 : 0;
  cv::Mat out(size_px + legend_px, size_px, CV_8UC3, cv::Scalar(255, 255, 255));
  const std::uint8_t* cells = map.data();
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      out(cv::Rect(c * scale, r * scale, scale, scale)).setTo(colorOf(cells[r * n + c]));
    }
  }
  // 1 m grid lines, through the robot's centre.
  const double px_per_m = scale / res;
  for (int k = -static_cast<int>(std::floor(half)); k <= static_cast<int>(std::floor(half)); ++k) {
    const int p = static_cast<int>(std::lround((half - k) * px_per_m));
    if (p <= 0 || p >= size_px) continue;
    cv::line(out, {0, p}, {size_px - 1, p}, kGridColor, 1);
    cv::line(out, {p, 0}, {p, size_px - 1}, kGridColor, 1);
  }
  // Field of view within the valid range.
  cv::Mat mask = fieldOfViewMask(size_px, half, res / scale, map.config().max_height_m, camera);
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
  cv::Mat map_area = out(cv::Rect(0, 0, size_px, size_px));
  cv::drawContours(map_area, contours, -1, kFovColor, std::max(1, scale / 4), cv::LINE_AA);
  // Heading: a short arrow forward from the robot's centre.
  const cv::Point centre(size_px / 2, size_px / 2);
  const int arrow = static_cast<int>(std::lround(0.35 * px_per_m));
  cv::arrowedLine(map_area, centre, {centre.x, centre.y - arrow}, cv::Scalar(255, 255, 255),
                  std::max(1, scale / 4), cv::LINE_AA, 0, 0.35);
  if (legend) {
    const char* names[] = {"free", "unknown", "obstacle", "robot", "view"};
    const cv::Scalar colors[] = {cv::Scalar(kFreeColor), cv::Scalar(kUnknownColor),
                                 cv::Scalar(kObstacleColor), cv::Scalar(kFootprintColor),
                                 kFovColor};
    const int font = cv::FONT_HERSHEY_SIMPLEX;
    const double font_scale = 0.42;
    const int y = size_px + 8;
    int x = 6;
    for (int i = 0; i < 5; ++i) {
      const cv::Rect box(x, y, 14, 14);
      if (i == 4) {
        cv::rectangle(out, box, colors[i], 2);
      } else {
        out(box).setTo(colors[i]);
        cv::rectangle(out, box, cv::Scalar(0, 0, 0), 1);
      }
      int base = 0;
      const cv::Size text = cv::getTextSize(names[i], font, font_scale, 1, &base);
      cv::putText(out, names[i], {x + 19, y + 12}, font, font_scale, cv::Scalar(0, 0, 0), 1,
                  cv::LINE_AA);
      x += 19 + text.width + 16;
    }
    const char* grid = "grid 1 m";
    int base = 0;
    const cv::Size text = cv::getTextSize(grid, font, font_scale, 1, &base);
    cv::putText(out, grid, {size_px - text.width - 6, y + 12}, font, font_scale,
                cv::Scalar(90, 90, 90), 1, cv::LINE_AA);
  }
  return out;
}

void writePng(const std::string& path, const cv::Mat& image) {
  if (image.empty()) throw Error("write png: empty image for '" + path + "'");
  std::vector<unsigned char> bytes;
  const std::vector<int> params = {cv::IMWRITE_PNG_COMPRESSION, 9};
  bool ok = false;
  try {
    ok = cv::imencode(".png", image, bytes, params);
  } catch (const cv::Exception& e) {
    throw Error("write png: cannot encode '" + path + "': " + e.what());
  }
  if (!ok) throw Error("write png: cannot encode '" + path + "'");
  try {
    core::writeFileAtomically(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
  } catch (const core::FileError& e) {
    throw Error(std::string("write png: ") + e.what());
  }
}

}  // namespace drqn::costmap

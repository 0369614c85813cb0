/// @file costmap_test_util.hpp  Helpers of the costmap tests: clouds from lists, ASCII
/// comparisons of image regions, cell bookkeeping.
#pragma once

#include "drqn/costmap.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

namespace drqn::costmap::test {

using P = std::array<float, 3>;

inline pointcloud::Cloud cloudOf(const std::vector<P>& pts) {
  pointcloud::Cloud c;
  for (const auto& p : pts) c.push_back(pointcloud::Point(p[0], p[1], p[2]));
  return c;
}

/// Points on a regular grid of `step` over x in [x0, x1), y in [y0, y1) at each z in zs,
/// at the centres of the steps (like voxel-grid centroids).
inline std::vector<P> slab(double x0, double x1, double y0, double y1,
                           const std::vector<double>& zs, double step = 0.05) {
  std::vector<P> out;
  const int nx = static_cast<int>(std::lround((x1 - x0) / step));
  const int ny = static_cast<int>(std::lround((y1 - y0) / step));
  for (int i = 0; i < nx; ++i)
    for (int j = 0; j < ny; ++j)
      for (double z : zs)
        out.push_back({static_cast<float>(x0 + (i + 0.5) * step),
                       static_cast<float>(y0 + (j + 0.5) * step), static_cast<float>(z)});
  return out;
}

inline void append(std::vector<P>& a, const std::vector<P>& b) { a.insert(a.end(), b.begin(), b.end()); }

/// '#' OBSTACLE, '.' FREE, '?' UNKNOWN, 'o' FOOTPRINT.
inline char glyph(std::uint8_t v) {
  switch (v) {
    case OBSTACLE:
      return '#';
    case FREE:
      return '.';
    case UNKNOWN:
      return '?';
    case FOOTPRINT:
      return 'o';
    default:
      return '!';
  }
}

/// The region of the image with top-left cell (r0, c0), as ASCII rows.
inline std::vector<std::string> region(const LocalCostmap& map, int r0, int c0, int rows,
                                       int cols) {
  std::vector<std::string> out;
  for (int r = r0; r < r0 + rows; ++r) {
    std::string line;
    for (int c = c0; c < c0 + cols; ++c) line += glyph(map.at(r, c));
    out.push_back(line);
  }
  return out;
}

inline std::string join(const std::vector<std::string>& rows) {
  std::string s = "\n";
  for (const auto& r : rows) s += r + "\n";
  return s;
}

/// Expects the region at (r0, c0) to read exactly `expected`.
inline void expectRegion(const LocalCostmap& map, int r0, int c0,
                         const std::vector<std::string>& expected) {
  const auto got = region(map, r0, c0, static_cast<int>(expected.size()),
                          static_cast<int>(expected.front().size()));
  EXPECT_EQ(join(got), join(expected)) << "region at row " << r0 << ", col " << c0;
}

inline int countOf(const LocalCostmap& map, std::uint8_t v) {
  int n = 0;
  for (int k = 0; k < map.rows() * map.cols(); ++k) n += map.data()[k] == v;
  return n;
}

/// A configuration that only marks (no clearing), to test the column projection alone.
inline CostmapConfig markOnly() {
  CostmapConfig c;
  c.raytrace_clearing = false;
  return c;
}

/// World point (odometry frame) -> robot frame at `pose`.
inline void worldToRobot(const Pose2D& pose, double wx, double wy, double& x, double& y) {
  const double dx = wx - pose.x_m, dy = wy - pose.y_m;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  x = c * dx + s * dy;
  y = -s * dx + c * dy;
}

inline void robotToWorld(const Pose2D& pose, double x, double y, double& wx, double& wy) {
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  wx = pose.x_m + c * x - s * y;
  wy = pose.y_m + s * x + c * y;
}

}  // namespace drqn::costmap::test

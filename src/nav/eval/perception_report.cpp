/// @file perception_report.cpp  The costmap against the simulator's ground truth.
#include "drqn/nav/eval/perception_report.hpp"

#include "drqn/costmap/types.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace drqn::nav {

void PerceptionReport::add(const PerceptionReport& o) {
  for (int s = 0; s < 2; ++s)
    for (int k = 0; k < 3; ++k) {
      cells[s][k] += o.cells[s][k];
      collisions[s][k] += o.collisions[s][k];
    }
}

long long PerceptionReport::totalCells() const {
  long long n = 0;
  for (const auto& row : cells)
    for (long long v : row) n += v;
  return n;
}

int PerceptionReport::totalCollisions() const {
  int n = 0;
  for (const auto& row : collisions)
    for (int v : row) n += v;
  return n;
}

PerceptionAuditor::PerceptionAuditor(const perception::SensingConfig& sensing, double near_m)
    : camera_(sensing.camera), body_(sensing.robot.body), resolution_m_(sensing.costmap.resolution_m), near_m_(near_m) {}

void PerceptionAuditor::reset() {
  views_.clear();
  report_ = {};
}

namespace {
// One key per cell (i, j): i in the high 32 bits, j in the low (two's complement, no overflow).
std::int64_t cellKey(std::int64_t i, std::int64_t j) {
  const std::uint64_t key = (static_cast<std::uint64_t>(i) << 32) ^ (static_cast<std::uint64_t>(j) & 0xffffffffu);
  return static_cast<std::int64_t>(key);
}
}  // namespace

void PerceptionAuditor::trueCells(const std::vector<sim::Primitive>& primitives, const core::Pose2D& sensed,
                                  double reach_m, const core::Pose2D& centre,
                                  std::unordered_map<std::int64_t, Cell>& out) const {
  const double res = resolution_m_, half = 0.5 * res;
  // World -> optical frame of the camera at `sensed`.
  const Eigen::Isometry3d robot_to_camera = camera_.mount.cameraToRobot().inverse();
  const double c = std::cos(sensed.yaw_rad), s = std::sin(sensed.yaw_rad);
  const double tan_h = std::tan(0.5 * camera_.hfov_rad), tan_v = std::tan(0.5 * camera_.vfov_rad);
  auto inView = [&](double x, double y, double z) {
    const double dx = x - sensed.x_m, dy = y - sensed.y_m;
    const Eigen::Vector3d p = robot_to_camera * Eigen::Vector3d(c * dx + s * dy, -s * dx + c * dy, z);
    return p.z() >= camera_.min_range_m && p.z() <= camera_.max_range_m && std::fabs(p.x()) <= p.z() * tan_h &&
           std::fabs(p.y()) <= p.z() * tan_v;
  };
  for (const auto& p : primitives) {
    if (p.z_min_m >= body_.height_m || p.z_max_m <= 0.0) continue;
    const auto b = p.footprintBounds();
    // Skip primitives wholly beyond the reach.
    const double nx = std::clamp(centre.x_m, b[0], b[2]), ny = std::clamp(centre.y_m, b[1], b[3]);
    if (std::hypot(nx - centre.x_m, ny - centre.y_m) > reach_m + res) continue;
    const double z_lo = std::max(p.z_min_m, 0.0), z_hi = std::min(p.z_max_m, body_.height_m);
    const auto i0 = static_cast<std::int64_t>(std::floor((b[0] - half) / res));
    const auto i1 = static_cast<std::int64_t>(std::floor((b[2] + half) / res));
    const auto j0 = static_cast<std::int64_t>(std::floor((b[1] - half) / res));
    const auto j1 = static_cast<std::int64_t>(std::floor((b[3] + half) / res));
    for (std::int64_t i = i0; i <= i1; ++i) {
      const double x = (static_cast<double>(i) + 0.5) * res;
      for (std::int64_t j = j0; j <= j1; ++j) {
        const double y = (static_cast<double>(j) + 0.5) * res;
        if (std::hypot(x - centre.x_m, y - centre.y_m) > reach_m) continue;
        if (p.footprintDistance(x, y) > half) continue;
        // The cell's column over the primitive's heights, every 0.1 m and both ends.
        bool view = false;
        for (double z = z_lo; !view; z = std::min(z + 0.1, z_hi)) {
          view = inView(x, y, z);
          if (z >= z_hi) break;
        }
        auto [it, fresh] = out.try_emplace(cellKey(i, j), Cell{x, y, view});
        if (!fresh) it->second.in_view |= view;
      }
    }
  }
}

int PerceptionAuditor::shownAt(double x, double y, const std::uint8_t* image, int rows, int cols,
                               const core::Pose2D& sensed) const {
  const double res = resolution_m_;
  const double c = std::cos(sensed.yaw_rad), s = std::sin(sensed.yaw_rad);
  const double dx = x - sensed.x_m, dy = y - sensed.y_m;
  const double xr = c * dx + s * dy, yr = -s * dx + c * dy;  // robot frame at the sensing
  const int r = static_cast<int>(std::floor((0.5 * rows * res - xr) / res));
  const int k = static_cast<int>(std::floor((0.5 * cols * res - yr) / res));
  if (r < 0 || r >= rows || k < 0 || k >= cols) return PerceptionReport::Unknown;
  const std::uint8_t v = image[static_cast<std::size_t>(r) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(k)];
  if (v == costmap::OBSTACLE) return PerceptionReport::Obstacle;
  if (v == costmap::UNKNOWN) return PerceptionReport::Unknown;
  return PerceptionReport::Free;
}

bool PerceptionAuditor::seen(std::int64_t key) const {
  const auto it = views_.find(key);
  return it != views_.end() && it->second >= PerceptionReport::kInViewFrames;
}

void PerceptionAuditor::observe(const std::vector<sim::Primitive>& primitives, const core::Pose2D& sensed,
                                const std::uint8_t* image, int rows, int cols) {
  auto& cells = cells_;
  cells.clear();
  trueCells(primitives, sensed, camera_.max_range_m + 1.0, sensed, cells);
  const double near = body_.radius_m + near_m_;
  for (const auto& [key, cell] : cells) {
    if (cell.in_view) ++views_[key];
    if (std::hypot(cell.x - sensed.x_m, cell.y - sensed.y_m) > near) continue;
    ++report_.cells[seen(key) ? 1 : 0][static_cast<std::size_t>(shownAt(cell.x, cell.y, image, rows, cols, sensed))];
  }
}

void PerceptionAuditor::collision(const std::vector<sim::Primitive>& primitives, const core::Pose2D& hit,
                                  const std::uint8_t* image, int rows, int cols, const core::Pose2D& sensed) {
  auto& cells = cells_;
  cells.clear();
  trueCells(primitives, sensed, body_.radius_m + 0.5 * std::sqrt(2.0) * resolution_m_, hit, cells);
  int shown = PerceptionReport::Free;
  bool any_seen = false;
  for (const auto& [key, cell] : cells) {
    shown = std::min(shown, shownAt(cell.x, cell.y, image, rows, cols, sensed));
    any_seen |= seen(key);
  }
  ++report_.collisions[any_seen ? 1 : 0][static_cast<std::size_t>(shown)];
}

std::string perceptionReportText(const std::string& scenario, const PerceptionReport& r) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "perception %-14s %-26s %12s %9s %9s %9s\n", scenario.substr(0, 14).c_str(),
                "true obstacle cells near", "cell-steps", "obstacle", "unknown", "free");
  os << line;
  const char* names[2] = {"in view < 3 frames", "in view >= 3 frames"};
  for (int s = 0; s < 2; ++s) {
    const auto& c = r.cells[static_cast<std::size_t>(s)];
    const long long n = c[0] + c[1] + c[2];
    auto pct = [n](long long v) { return n ? 100.0 * static_cast<double>(v) / static_cast<double>(n) : 0.0; };
    std::snprintf(line, sizeof line, "perception %-14s %-26s %12lld %8.1f%% %8.1f%% %8.1f%%\n", "", names[s], n,
                  pct(c[0]), pct(c[1]), pct(c[2]));
    os << line;
  }
  for (int s = 0; s < 2; ++s) {
    const auto& c = r.collisions[static_cast<std::size_t>(s)];
    std::snprintf(line, sizeof line, "perception %-14s collisions, %-14s %12d %9d %9d %9d\n", "", s ? "in view >= 3" : "in view < 3",
                  c[0] + c[1] + c[2], c[0], c[1], c[2]);
    os << line;
  }
  return os.str();
}

}  // namespace drqn::nav

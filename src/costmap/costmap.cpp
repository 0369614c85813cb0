#include "drqn/costmap/costmap.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <vector>

namespace drqn::costmap {
namespace {

// Memory grid states (the image's values, so that composing is a lookup).
constexpr std::uint8_t kUnknown = UNKNOWN;
constexpr std::uint8_t kFree = FREE;
constexpr std::uint8_t kObstacle = OBSTACLE;

// Composition priority inside one image cell: OBSTACLE > FREE > UNKNOWN.
inline int rank(std::uint8_t v) { return v == kObstacle ? 2 : (v == kFree ? 1 : 0); }

// Distance the robot may move from the memory grid's centre before the grid scrolls, m.
constexpr double kScrollMargin_m = 0.5;

std::string poseText(const Pose2D& p) {
  std::ostringstream os;
  os << "(" << p.x_m << ", " << p.y_m << ", " << p.yaw_rad << ")";
  return os.str();
}

// Calls f(ix, iy, u0, u1) for every cell of a unit grid crossed by the segment from (x0, y0)
// to (x1, y1) (grid units), in order, with the segment parameters u0 <= u1 in [0, 1] of the
// part inside that cell (Amanatides & Woo).
template <typename F>
void traverse(double x0, double y0, double x1, double y1, F&& f) {
  long ix = static_cast<long>(std::floor(x0));
  long iy = static_cast<long>(std::floor(y0));
  const long ix_end = static_cast<long>(std::floor(x1));
  const long iy_end = static_cast<long>(std::floor(y1));
  const double dx = x1 - x0;
  const double dy = y1 - y0;
  constexpr double inf = std::numeric_limits<double>::infinity();
  const long step_x = dx > 0 ? 1 : -1;
  const long step_y = dy > 0 ? 1 : -1;
  const double delta_x = dx != 0 ? 1.0 / std::abs(dx) : inf;
  const double delta_y = dy != 0 ? 1.0 / std::abs(dy) : inf;
  double next_x = dx > 0 ? (ix + 1 - x0) / dx : (dx < 0 ? (x0 - ix) / -dx : inf);
  double next_y = dy > 0 ? (iy + 1 - y0) / dy : (dy < 0 ? (y0 - iy) / -dy : inf);
  const long steps = std::abs(ix_end - ix) + std::abs(iy_end - iy);
  double u = 0.0;
  for (long k = 0;; ++k) {
    const double u_next = k == steps ? 1.0 : std::min(1.0, std::min(next_x, next_y));
    f(ix, iy, u, std::max(u, u_next));
    if (k == steps) break;
    if (next_x < next_y) {
      ix += step_x;
      u = std::min(1.0, next_x);
      next_x += delta_x;
    } else {
      iy += step_y;
      u = std::min(1.0, next_y);
      next_y += delta_y;
    }
  }
}

}  // namespace

struct LocalCostmap::Impl {
  CostmapConfig cfg;
  int n = 0;            // image cells per side
  int half_cells = 0;   // n / 2
  double res = 0;       // image cell edge, m
  double fres = 0;      // memory cell edge, m
  double inv_res = 0;
  double inv_fres = 0;
  int m = 0;            // memory cells per side
  // Memory cell (i, j) (index i*m + j) covers anchor-frame x in [(ox+i) fres, (ox+i+1) fres),
  // y in [(oy+j) fres, (oy+j+1) fres).
  long ox = 0, oy = 0;
  std::vector<std::uint8_t> state;
  std::vector<float> band_lo, band_hi;  // heights of the points that marked an obstacle
  std::vector<double> marked_s;         // stamp of the last obstacle mark
  std::vector<std::uint8_t> image;
  std::vector<std::uint8_t> footprint;  // 1 where the footprint is drawn
  std::vector<std::uint8_t> scratch_u8;
  std::vector<float> scratch_f1, scratch_f2;
  std::vector<double> scratch_d;

  bool has_pose = false;
  Pose2D pose;     // odometry frame
  Pose2D anchor;   // odometry pose of the memory grid's frame
  double stamp = 0;
  // Robot pose in the anchor frame, for the current update.
  double px = 0, py = 0, cos_t = 1, sin_t = 0;

  explicit Impl(const CostmapConfig& config) : cfg(config) {
    cfg.validate();
    n = cfg.cells();
    half_cells = n / 2;
    res = cfg.resolution_m;
    fres = res / cfg.memory_subdivision;
    inv_res = 1.0 / res;
    inv_fres = 1.0 / fres;
    const double reach = 0.5 * cfg.size_m * std::sqrt(2.0) + kScrollMargin_m;
    m = 2 * static_cast<int>(std::ceil(reach / fres)) + 4;
    const std::size_t mm = static_cast<std::size_t>(m) * m;
    state.assign(mm, kUnknown);
    band_lo.assign(mm, 0.f);
    band_hi.assign(mm, 0.f);
    marked_s.assign(mm, 0.0);
    image.assign(static_cast<std::size_t>(n) * n, kUnknown);
    footprint.assign(static_cast<std::size_t>(n) * n, 0);
    const double r2 = cfg.robot_radius_m * cfg.robot_radius_m;
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const double x = (half_cells - r - 0.5) * res;
        const double y = (half_cells - c - 0.5) * res;
        if (x * x + y * y <= r2 * (1 + 1e-12)) footprint[static_cast<std::size_t>(r) * n + c] = 1;
      }
    }
    resetAll();
  }

  void resetAll() {
    std::fill(state.begin(), state.end(), kUnknown);
    has_pose = false;
    pose = Pose2D{};
    anchor = Pose2D{};
    stamp = 0;
    px = py = 0;
    cos_t = 1;
    sin_t = 0;
    ox = oy = -(m / 2);
    compose();
  }

  // Scrolls the memory grid by whole cells so that the robot is near its centre.
  void scrollTo(long new_ox, long new_oy) {
    if (new_ox == ox && new_oy == oy) return;
    const std::size_t mm = static_cast<std::size_t>(m) * m;
    scratch_u8.assign(mm, kUnknown);
    scratch_f1.assign(mm, 0.f);
    scratch_f2.assign(mm, 0.f);
    scratch_d.assign(mm, 0.0);
    const long di = new_ox - ox;
    const long dj = new_oy - oy;
    for (long i = 0; i < m; ++i) {
      const long si = i + di;
      if (si < 0 || si >= m) continue;
      for (long j = 0; j < m; ++j) {
        const long sj = j + dj;
        if (sj < 0 || sj >= m) continue;
        const std::size_t s = static_cast<std::size_t>(si) * m + sj;
        const std::size_t d = static_cast<std::size_t>(i) * m + j;
        scratch_u8[d] = state[s];
        scratch_f1[d] = band_lo[s];
        scratch_f2[d] = band_hi[s];
        scratch_d[d] = marked_s[s];
      }
    }
    state.swap(scratch_u8);
    band_lo.swap(scratch_f1);
    band_hi.swap(scratch_f2);
    marked_s.swap(scratch_d);
    ox = new_ox;
    oy = new_oy;
  }

  void roll(const Pose2D& p) {
    if (!has_pose) {
      anchor = p;
      ox = oy = -(m / 2);
    }
    const double ca = std::cos(anchor.yaw_rad), sa = std::sin(anchor.yaw_rad);
    const double dx = p.x_m - anchor.x_m, dy = p.y_m - anchor.y_m;
    px = ca * dx + sa * dy;
    py = -sa * dx + ca * dy;
    const double theta = p.yaw_rad - anchor.yaw_rad;
    cos_t = std::cos(theta);
    sin_t = std::sin(theta);
    const double cx = (ox + 0.5 * m) * fres, cy = (oy + 0.5 * m) * fres;
    if (std::abs(px - cx) > kScrollMargin_m || std::abs(py - cy) > kScrollMargin_m) {
      scrollTo(static_cast<long>(std::floor(px * inv_fres)) - m / 2,
               static_cast<long>(std::floor(py * inv_fres)) - m / 2);
    }
    pose = p;
    has_pose = true;
  }

  // Robot frame -> anchor frame, 2D.
  void toAnchor(double x, double y, double& ax, double& ay) const {
    ax = px + cos_t * x - sin_t * y;
    ay = py + sin_t * x + cos_t * y;
  }

  bool insideWindow(double x, double y) const {
    const double i = std::floor(x * inv_res), j = std::floor(y * inv_res);
    return i >= -half_cells && i < half_cells && j >= -half_cells && j < half_cells;
  }

  // Memory index of a robot-frame point, or -1 outside the memory grid.
  long memIndex(double x, double y) const {
    double ax, ay;
    toAnchor(x, y, ax, ay);
    const long i = static_cast<long>(std::floor(ax * inv_fres)) - ox;
    const long j = static_cast<long>(std::floor(ay * inv_fres)) - oy;
    if (i < 0 || i >= m || j < 0 || j >= m) return -1;
    return i * m + j;
  }

  // Clearing by one cell crossed by a ray at heights [z0, z1].
  void clearCell(std::size_t k, float z0, float z1) {
    const float height_margin = static_cast<float>(cfg.clearing_height_margin_m);
    std::uint8_t& s = state[k];
    if (s != kObstacle) {
      s = kFree;
    } else {
      // The obstacle's heights, shrunk by the margin at both ends (a thin band to its middle).
      const float mid = 0.5f * (band_lo[k] + band_hi[k]);
      const float lo = std::min(band_lo[k] + height_margin, mid);
      const float hi = std::max(band_hi[k] - height_margin, mid);
      if (z1 >= lo && z0 <= hi) s = kFree;  // the ray passed where the obstacle was
    }
  }

  void raytrace(const pointcloud::Cloud& cloud, const pointcloud::DepthCamera& camera) {
    const Eigen::Isometry3d cam_to_robot = camera.mount.cameraToRobot();
    const Eigen::Isometry3d robot_to_cam = cam_to_robot.inverse();
    const Eigen::Vector3d o = cam_to_robot.translation();
    const Eigen::Matrix3d rot = robot_to_cam.linear();
    const Eigen::Vector3d tr = robot_to_cam.translation();
    const double tan_h = std::tan(0.5 * camera.hfov_rad) * (1 + 1e-9);
    const double tan_v = std::tan(0.5 * camera.vfov_rad) * (1 + 1e-9);
    const float floor_h = static_cast<float>(cfg.floor_height_m);
    double oax, oay;
    toAnchor(o.x(), o.y(), oax, oay);
    for (const auto& pt : cloud.points) {
      if (!std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
      const Eigen::Vector3d p(pt.x, pt.y, pt.z);
      const Eigen::Vector3d q = rot * p + tr;
      const double depth = q.z();
      if (!(depth > 0) || std::abs(q.x()) > tan_h * depth || std::abs(q.y()) > tan_v * depth)
        continue;  // not a ray of this camera
      const double t0 = camera.min_range_m / depth;
      double t1 = std::min(1.0, camera.max_range_m / depth);
      const bool floor_point = pt.z < floor_h;
      long end_cell = -1;
      if (!floor_point) {
        const double len = std::hypot(p.x() - o.x(), p.y() - o.y());
        if (len <= cfg.clearing_margin_m) continue;
        t1 = std::min(t1, 1.0 - cfg.clearing_margin_m / len);
        end_cell = memIndex(p.x(), p.y());
      }
      if (!(t1 > t0)) continue;
      const Eigen::Vector3d a = o + t0 * (p - o);
      const Eigen::Vector3d b = o + t1 * (p - o);
      double aax, aay, bax, bay;
      toAnchor(a.x(), a.y(), aax, aay);
      toAnchor(b.x(), b.y(), bax, bay);
      const double gx0 = aax * inv_fres - ox, gy0 = aay * inv_fres - oy;
      const double gx1 = bax * inv_fres - ox, gy1 = bay * inv_fres - oy;
      const double za = a.z(), zb = b.z();
      traverse(gx0, gy0, gx1, gy1, [&](long i, long j, double u0, double u1) {
        if (i < 0 || i >= m || j < 0 || j >= m) return;
        const long k = i * m + j;
        if (k == end_cell) return;
        const double z0 = za + u0 * (zb - za), z1 = za + u1 * (zb - za);
        clearCell(static_cast<std::size_t>(k), static_cast<float>(std::min(z0, z1)),
                  static_cast<float>(std::max(z0, z1)));
      });
    }
  }

  void mark(const pointcloud::Cloud& cloud) {
    const float floor_h = static_cast<float>(cfg.floor_height_m);
    // Obstacle heights: [floor, max], or only the 2D slice.
    const float low = cfg.slice_2d ? static_cast<float>(cfg.slice_min_height_m) : floor_h;
    const float max_h = static_cast<float>(cfg.slice_2d ? cfg.slice_max_height_m : cfg.max_height_m);
    // Floor first, so that obstacles in the same column win.
    for (const auto& pt : cloud.points) {
      if (!std::isfinite(pt.x) || !std::isfinite(pt.y) || !(pt.z < floor_h)) continue;
      if (!insideWindow(pt.x, pt.y)) continue;
      const long k = memIndex(pt.x, pt.y);
      if (k >= 0 && state[k] == kUnknown) state[k] = kFree;
    }
    for (const auto& pt : cloud.points) {
      if (!std::isfinite(pt.x) || !std::isfinite(pt.y) || !std::isfinite(pt.z)) continue;
      if (pt.z < low || pt.z > max_h) continue;
      if (!insideWindow(pt.x, pt.y)) continue;
      const long k = memIndex(pt.x, pt.y);
      if (k < 0) continue;
      if (state[k] == kObstacle) {
        band_lo[k] = std::min(band_lo[k], pt.z);
        band_hi[k] = std::max(band_hi[k], pt.z);
      } else {
        state[k] = kObstacle;
        band_lo[k] = band_hi[k] = pt.z;
      }
      marked_s[k] = stamp;
    }
  }

  // Resamples the memory into the image (forgetting memory outside the window and decaying
  // old obstacles on the way), then draws the footprint.
  void compose() {
    std::fill(image.begin(), image.end(), kUnknown);
    const bool decay = cfg.decay && has_pose;
    for (long i = 0; i < m; ++i) {
      const double ax = (ox + i + 0.5) * fres - px;
      for (long j = 0; j < m; ++j) {
        const std::size_t k = static_cast<std::size_t>(i) * m + j;
        std::uint8_t& s = state[k];
        if (s == kUnknown) continue;
        const double ay = (oy + j + 0.5) * fres - py;
        // Anchor frame -> robot frame.
        const double x = cos_t * ax + sin_t * ay;
        const double y = -sin_t * ax + cos_t * ay;
        const double fi = std::floor(x * inv_res), fj = std::floor(y * inv_res);
        if (fi < -half_cells || fi >= half_cells || fj < -half_cells || fj >= half_cells) {
          s = kUnknown;  // left the window: forgotten
          continue;
        }
        if (decay && s == kObstacle && stamp - marked_s[k] > cfg.decay_time_s) {
          s = kUnknown;
          continue;
        }
        const int r = half_cells - 1 - static_cast<int>(fi);
        const int c = half_cells - 1 - static_cast<int>(fj);
        std::uint8_t& v = image[static_cast<std::size_t>(r) * n + c];
        if (rank(s) > rank(v)) v = s;
      }
    }
    for (std::size_t k = 0; k < image.size(); ++k) {
      if (footprint[k] && image[k] != kObstacle) image[k] = FOOTPRINT;
    }
  }
};

// ---- CostmapConfig ------------------------------------------------------------------------

int CostmapConfig::cells() const {
  return static_cast<int>(std::lround(size_m / resolution_m));
}

void CostmapConfig::validate() const {
  auto fail = [](const std::string& field, double v, const char* why) {
    std::ostringstream os;
    os << "costmap config: " << field << " = " << v << " " << why;
    throw Error(os.str());
  };
  if (!std::isfinite(resolution_m) || resolution_m <= 0)
    fail("resolution_m", resolution_m, "must be finite and > 0");
  if (!std::isfinite(size_m) || size_m <= 0) fail("size_m", size_m, "must be finite and > 0");
  const double ratio = size_m / resolution_m;
  const long nc = std::lround(ratio);
  if (std::abs(ratio - static_cast<double>(nc)) > 1e-6 || nc < 2 || nc % 2 != 0 || nc > 4096)
    fail("size_m", size_m, "must be an even multiple (2 to 4096 cells) of resolution_m");
  if (!std::isfinite(floor_height_m)) fail("floor_height_m", floor_height_m, "must be finite");
  if (!std::isfinite(max_height_m) || max_height_m <= floor_height_m)
    fail("max_height_m", max_height_m, "must be finite and > floor_height_m");
  // The slice's bounds are finite even while it is off (as the YAML reader always refused).
  if (!std::isfinite(slice_min_height_m)) fail("slice_min_height_m", slice_min_height_m, "must be finite");
  if (!std::isfinite(slice_max_height_m)) fail("slice_max_height_m", slice_max_height_m, "must be finite");
  if (slice_2d) {
    if (!std::isfinite(slice_min_height_m) || slice_min_height_m < floor_height_m)
      fail("slice_min_height_m", slice_min_height_m, "must be finite and >= floor_height_m");
    if (!std::isfinite(slice_max_height_m) || slice_max_height_m <= slice_min_height_m ||
        slice_max_height_m > max_height_m)
      fail("slice_max_height_m", slice_max_height_m,
           "must be finite, > slice_min_height_m and <= max_height_m");
  }
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0 || robot_radius_m > 0.5 * size_m)
    fail("robot_radius_m", robot_radius_m, "must be in [0, size_m/2]");
  if (memory_subdivision < 1 || memory_subdivision > 8)
    fail("memory_subdivision", memory_subdivision, "must be in [1, 8]");
  if (!std::isfinite(clearing_margin_m) || clearing_margin_m < 0)
    fail("clearing_margin_m", clearing_margin_m, "must be finite and >= 0");
  if (!std::isfinite(clearing_height_margin_m) || clearing_height_margin_m < 0)
    fail("clearing_height_margin_m", clearing_height_margin_m, "must be finite and >= 0");
  if (!std::isfinite(decay_time_s) || decay_time_s <= 0)
    fail("decay_time_s", decay_time_s, "must be finite and > 0");
}

// ---- LocalCostmap -------------------------------------------------------------------------

LocalCostmap::LocalCostmap(const CostmapConfig& config) : impl_(std::make_unique<Impl>(config)) {}
LocalCostmap::~LocalCostmap() = default;
LocalCostmap::LocalCostmap(const LocalCostmap& other)
    : impl_(std::make_unique<Impl>(*other.impl_)) {}
LocalCostmap& LocalCostmap::operator=(const LocalCostmap& other) {
  if (this != &other) impl_ = std::make_unique<Impl>(*other.impl_);
  return *this;
}
LocalCostmap::LocalCostmap(LocalCostmap&& other) noexcept = default;
LocalCostmap& LocalCostmap::operator=(LocalCostmap&& other) noexcept = default;

const CostmapConfig& LocalCostmap::config() const { return impl_->cfg; }

void LocalCostmap::reset() { impl_->resetAll(); }

void LocalCostmap::update(const pointcloud::Cloud& cloud, const Pose2D& odom_pose,
                          const pointcloud::DepthCamera& camera, double stamp_s) {
  Impl& s = *impl_;
  if (!std::isfinite(odom_pose.x_m) || !std::isfinite(odom_pose.y_m) ||
      !std::isfinite(odom_pose.yaw_rad))
    throw Error("costmap update: pose " + poseText(odom_pose) + " is not finite");
  if (!std::isfinite(stamp_s)) throw Error("costmap update: stamp is not finite");
  if (s.has_pose && stamp_s < s.stamp) {
    std::ostringstream os;
    os << "costmap update: stamp " << stamp_s << " s is earlier than the previous " << s.stamp
       << " s (call reset() to restart time)";
    throw Error(os.str());
  }
  try {
    camera.validate();
  } catch (const std::runtime_error& e) {
    throw Error(std::string("costmap update: ") + e.what());
  }
  s.stamp = stamp_s;
  s.roll(odom_pose);
  if (s.cfg.raytrace_clearing) s.raytrace(cloud, camera);
  s.mark(cloud);
  s.compose();
}

int LocalCostmap::rows() const { return impl_->n; }
int LocalCostmap::cols() const { return impl_->n; }
const std::uint8_t* LocalCostmap::data() const { return impl_->image.data(); }

std::uint8_t LocalCostmap::at(int row, int col) const {
  const int n = impl_->n;
  if (row < 0 || row >= n || col < 0 || col >= n) {
    throw Error("costmap: cell (" + std::to_string(row) + ", " + std::to_string(col) +
                ") is outside the " + std::to_string(n) + "x" + std::to_string(n) + " image");
  }
  return impl_->image[static_cast<std::size_t>(row) * n + col];
}

cv::Mat LocalCostmap::image() const {
  cv::Mat out(impl_->n, impl_->n, CV_8UC1);
  std::memcpy(out.data, impl_->image.data(), impl_->image.size());
  return out;
}

void LocalCostmap::toTensor(float* out) const {
  const auto& img = impl_->image;
  for (std::size_t k = 0; k < img.size(); ++k) out[k] = static_cast<float>(img[k]) / 255.0f;
}

bool LocalCostmap::hasPose() const { return impl_->has_pose; }
Pose2D LocalCostmap::pose() const { return impl_->pose; }

LocalCostmap::Memory LocalCostmap::memory() const {
  const Impl& s = *impl_;
  return Memory{s.state.data(), s.m, s.fres, s.ox, s.oy, s.anchor};
}

bool LocalCostmap::cellOf(double x_m, double y_m, int& row, int& col) const {
  const Impl& s = *impl_;
  if (!std::isfinite(x_m) || !std::isfinite(y_m) || !s.insideWindow(x_m, y_m)) return false;
  row = s.half_cells - 1 - static_cast<int>(std::floor(x_m * s.inv_res));
  col = s.half_cells - 1 - static_cast<int>(std::floor(y_m * s.inv_res));
  return true;
}

}  // namespace drqn::costmap

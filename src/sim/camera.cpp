/// @file camera.cpp  Raycast Kinect with per-primitive screen-rectangle culling and the
/// Kinect noise model.
#include "drqn/sim/camera.hpp"

#include "geometry_detail.hpp"
#include "drqn/core/files.hpp"

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace drqn::sim {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

void requireFinite(double v, const char* field) {
  if (!std::isfinite(v)) throw Error(std::string("noise.") + field + ": not finite");
}
void requireProb(double v, const char* field) {
  if (!(v >= 0.0 && v <= 1.0)) {
    throw Error(std::string("noise.") + field + ": " + std::to_string(v) + " outside [0, 1]");
  }
}
}  // namespace

double NoiseConfig::axialSigma(double z_m) const {
  const double dz = z_m - axial_z0_m;
  return axial_a_m + axial_b_per_m * dz * dz;
}

double NoiseConfig::quantStep(double z_m) const {
  if (!quantize) return 0.0;
  return z_m * z_m / (baseline_m * focal_px) / subpixel;
}

void NoiseConfig::validate() const {
  requireFinite(axial_a_m, "axial_a");
  requireFinite(axial_b_per_m, "axial_b");
  requireFinite(axial_z0_m, "axial_z0");
  if (axial_a_m < 0.0 || axial_b_per_m < 0.0) throw Error("noise.axial_a/axial_b: negative");
  if (!(lateral_px >= 0.0 && std::isfinite(lateral_px))) {
    throw Error("noise.lateral_px: " + std::to_string(lateral_px) + " must be >= 0");
  }
  if (!(baseline_m > 0.0) || !(focal_px > 0.0) || !(subpixel > 0.0)) {
    throw Error("noise.baseline/focal_px/subpixel: must be > 0");
  }
  requireProb(dropout_prob, "dropout_prob");
  requireProb(grazing_cos, "grazing_cos");
  requireProb(speckle_prob, "speckle_prob");
}

NoiseConfig NoiseConfig::fromYaml(const YAML::Node& node) {
  NoiseConfig c;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) throw Error("noise: expected a map");
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    try {
      if (key == "enabled") c.enabled = v.as<bool>();
      else if (key == "axial_a") c.axial_a_m = v.as<double>();
      else if (key == "axial_b") c.axial_b_per_m = v.as<double>();
      else if (key == "axial_z0") c.axial_z0_m = v.as<double>();
      else if (key == "lateral_px") c.lateral_px = v.as<double>();
      else if (key == "quantize") c.quantize = v.as<bool>();
      else if (key == "baseline") c.baseline_m = v.as<double>();
      else if (key == "focal_px") c.focal_px = v.as<double>();
      else if (key == "subpixel") c.subpixel = v.as<double>();
      else if (key == "dropout_prob") c.dropout_prob = v.as<double>();
      else if (key == "grazing_cos") c.grazing_cos = v.as<double>();
      else if (key == "speckle_prob") c.speckle_prob = v.as<double>();
      else throw Error("noise: unknown key '" + key + "' (line " + std::to_string(kv.first.Mark().line + 1) + ")");
    } catch (const YAML::Exception& e) {
      throw Error("noise." + key + ": bad value (line " + std::to_string(v.Mark().line + 1) + ")");
    }
  }
  c.validate();
  return c;
}

RaycastCamera::RaycastCamera(const pointcloud::DepthCamera& camera, const NoiseConfig& noise)
    : camera_(camera), noise_(noise) {
  try {
    camera_.validate();
  } catch (const std::exception& e) {
    throw Error(std::string("camera: ") + e.what());
  }
  noise_.validate();
  const double fx = camera_.fx(), fy = camera_.fy(), cx = camera_.cx(), cy = camera_.cy();
  const auto n = static_cast<std::size_t>(camera_.width) * static_cast<std::size_t>(camera_.height);
  rays_cam_.resize(n);
  for (int v = 0; v < camera_.height; ++v) {
    for (int u = 0; u < camera_.width; ++u) {
      rays_cam_[static_cast<std::size_t>(v * camera_.width + u)] =
          Eigen::Vector3d((u - cx) / fx, (v - cy) / fy, 1.0);
    }
  }
  best_t_.resize(n);
  best_cos_.resize(n);
  rays_world_.resize(n);
}

Eigen::Isometry3d RaycastCamera::cameraToWorld(const Pose2D& robot) const {
  Eigen::Isometry3d world_robot = Eigen::Isometry3d::Identity();
  world_robot.translation() = Eigen::Vector3d(robot.x_m, robot.y_m, 0.0);
  world_robot.linear() = Eigen::AngleAxisd(robot.yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return world_robot * camera_.mount.cameraToRobot();
}

void RaycastCamera::render(const World& world, const Pose2D& robot, Rng& rng,
                           std::vector<float>& depth_m) {
  const int W = camera_.width, H = camera_.height;
  const std::size_t n = rays_cam_.size();
  const Eigen::Isometry3d T = cameraToWorld(robot);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d o = T.translation();
  const bool noisy = noise_.enabled;
  const double jitter = noisy ? noise_.lateral_px / (noise_.focal_px) : 0.0;  // normalised units
  const double t_max = camera_.max_range_m * (noisy ? 1.1 : 1.0) + 1e-9;

  // Ray directions (z = 1 in the optical frame, so t is the z-depth) and the ground plane.
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector3d d = rays_cam_[i];
    if (jitter > 0.0) {
      d.x() += jitter * rng.normal();
      d.y() += jitter * rng.normal();
    }
    const Eigen::Vector3d dw = R * d;
    rays_world_[i] = dw;
    double t = kInf;
    float cs = 0.f;
    if (dw.z() < 0.0 && o.z() > 0.0) {
      const double tg = -o.z() / dw.z();
      if (tg < t_max) {
        t = tg;
        cs = static_cast<float>(-dw.z() / dw.norm());
      }
    }
    best_t_[i] = t;
    best_cos_[i] = cs;
  }

  // Primitives, each over the pixel rectangle its bounding box projects to.
  const double fx = camera_.fx(), fy = camera_.fy(), cx = camera_.cx(), cy = camera_.cy();
  const Eigen::Matrix3d Rt = R.transpose();
  const int margin = 1 + static_cast<int>(std::ceil(5.0 * jitter * fx));
  const double oo[3] = {o.x(), o.y(), o.z()};
  for (const Primitive& p : world.primitives()) {
    const auto b = p.footprintBounds();
    double zmin = kInf, zmax = -kInf, umin = kInf, umax = -kInf, vmin = kInf, vmax = -kInf;
    // Corners of the oriented box (tight) or of the cylinder's bounding square.
    double cxs[4], cys[4];
    if (p.shape == Primitive::Shape::Box) {
      const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
      const double lx[4] = {p.half_x_m, -p.half_x_m, -p.half_x_m, p.half_x_m};
      const double ly[4] = {p.half_y_m, p.half_y_m, -p.half_y_m, -p.half_y_m};
      for (int k = 0; k < 4; ++k) {
        cxs[k] = p.x_m + c * lx[k] - s * ly[k];
        cys[k] = p.y_m + s * lx[k] + c * ly[k];
      }
    } else {
      cxs[0] = b[0]; cys[0] = b[1];
      cxs[1] = b[2]; cys[1] = b[1];
      cxs[2] = b[2]; cys[2] = b[3];
      cxs[3] = b[0]; cys[3] = b[3];
    }
    // Project the part of the bounding box in front of the camera: the corners with z > eps
    // and the points where the box's edges cross the plane z = eps.
    constexpr double kNear = 1e-3;
    Eigen::Vector3d pc[8];
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d pw(cxs[k & 3], cys[k & 3], (k < 4) ? p.z_min_m : p.z_max_m);
      pc[k] = Rt * (pw - o);
      zmin = std::min(zmin, pc[k].z());
      zmax = std::max(zmax, pc[k].z());
    }
    auto extend = [&](const Eigen::Vector3d& q) {
      const double u = fx * q.x() / q.z() + cx, v = fy * q.y() / q.z() + cy;
      umin = std::min(umin, u);
      umax = std::max(umax, u);
      vmin = std::min(vmin, v);
      vmax = std::max(vmax, v);
    };
    for (int k = 0; k < 8; ++k) {
      if (pc[k].z() > kNear) extend(pc[k]);
    }
    if (zmin <= kNear && zmax > kNear) {
      // Edges: bottom ring, top ring, verticals (corner k and k+4).
      static const int edges[12][2] = {{0, 1}, {1, 2}, {2, 3}, {3, 0}, {4, 5}, {5, 6},
                                       {6, 7}, {7, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
      for (const auto& e : edges) {
        const Eigen::Vector3d& a0 = pc[e[0]];
        const Eigen::Vector3d& a1 = pc[e[1]];
        if ((a0.z() > kNear) == (a1.z() > kNear)) continue;
        const double f = (kNear - a0.z()) / (a1.z() - a0.z());
        Eigen::Vector3d q = a0 + f * (a1 - a0);
        q.z() = kNear;
        extend(q);
      }
    }
    if (zmax <= 0.0 || zmin > t_max) continue;
    if (umax < -margin || umin > W - 1 + margin || vmax < -margin || vmin > H - 1 + margin) continue;
    const int u0 = static_cast<int>(std::max(0.0, std::floor(umin) - margin));
    const int u1 = static_cast<int>(std::min(W - 1.0, std::ceil(umax) + margin));
    const int v0 = static_cast<int>(std::max(0.0, std::floor(vmin) - margin));
    const int v1 = static_cast<int>(std::min(H - 1.0, std::ceil(vmax) + margin));
    const bool is_box = p.shape == Primitive::Shape::Box;
    const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
    for (int v = v0; v <= v1; ++v) {
      for (int u = u0; u <= u1; ++u) {
        const auto i = static_cast<std::size_t>(v * W + u);
        const Eigen::Vector3d& dw = rays_world_[i];
        const double dd[3] = {dw.x(), dw.y(), dw.z()};
        const double limit = std::min(best_t_[i], t_max);
        double t = 0.0, nn[3] = {0.0, 0.0, 0.0};
        const bool hit = is_box ? detail::intersectBox(p, c, s, oo, dd, limit, t, nn)
                                : detail::intersectCylinder(p, oo, dd, limit, t, nn);
        if (hit) {
          best_t_[i] = t;
          best_cos_[i] = static_cast<float>(
              std::abs(nn[0] * dd[0] + nn[1] * dd[1] + nn[2] * dd[2]) / dw.norm());
        }
      }
    }
  }

  // Measurement model.
  depth_m.assign(n, 0.f);
  const double zlo = camera_.min_range_m, zhi = camera_.max_range_m;
  const double bf = noise_.baseline_m * noise_.focal_px;
  for (std::size_t i = 0; i < n; ++i) {
    double z = best_t_[i];
    bool valid = std::isfinite(z);
    if (noisy) {
      if (valid && (rng.bernoulli(noise_.dropout_prob) || best_cos_[i] < noise_.grazing_cos)) {
        valid = false;
      }
      if (valid) {
        const double sigma = noise_.axialSigma(z);
        const double q = noise_.quantStep(z);
        const double g = std::sqrt(std::max(0.0, sigma * sigma - q * q / 12.0));
        z += g * rng.normal();
        if (noise_.quantize && z > 0.0) {
          const double disparity = std::round(bf / z * noise_.subpixel) / noise_.subpixel;
          z = disparity > 0.0 ? bf / disparity : kInf;
        }
      }
      valid = valid && z >= zlo && z <= zhi;
      if (rng.bernoulli(noise_.speckle_prob)) {
        z = rng.uniform(zlo, zhi);
        valid = true;
      }
    } else {
      valid = valid && z >= zlo && z <= zhi;
    }
    depth_m[i] = valid ? static_cast<float>(z) : 0.f;
  }
}

void RaycastCamera::renderBullet(const World& world, const Pose2D& robot,
                                 std::vector<float>& depth_m) const {
  const Eigen::Isometry3d T = cameraToWorld(robot);
  const Eigen::Vector3d o = T.translation();
  const double t_max = camera_.max_range_m * 1.5;
  depth_m.assign(rays_cam_.size(), 0.f);
  for (std::size_t i = 0; i < rays_cam_.size(); ++i) {
    const Eigen::Vector3d d = T.linear() * rays_cam_[i];
    const double f = world.rayTestBullet(o, o + t_max * d);
    if (f < 0.0) continue;
    const double z = f * t_max;
    if (z >= camera_.min_range_m && z <= camera_.max_range_m) depth_m[i] = static_cast<float>(z);
  }
}

void RaycastCamera::toMillimetres(const std::vector<float>& depth_m, std::vector<std::uint16_t>& mm) {
  mm.resize(depth_m.size());
  for (std::size_t i = 0; i < depth_m.size(); ++i) {
    const float z = depth_m[i];
    mm[i] = (z > 0.f) ? static_cast<std::uint16_t>(std::min(65535.f, std::round(z * 1000.f))) : 0;
  }
}

void writeDepthPng(const std::string& path, const std::vector<std::uint16_t>& depth_mm, int width,
                   int height) {
  if (width <= 0 || height <= 0 ||
      depth_mm.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw Error(path + ": depth image has " + std::to_string(depth_mm.size()) +
                " values, expected " + std::to_string(width) + "x" + std::to_string(height));
  }
  const cv::Mat img(height, width, CV_16UC1, const_cast<std::uint16_t*>(depth_mm.data()));
  std::vector<unsigned char> buf;
  if (!cv::imencode(".png", img, buf)) throw Error(path + ": PNG encoding failed");
  core::writeFileAtomically<Error>(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace drqn::sim

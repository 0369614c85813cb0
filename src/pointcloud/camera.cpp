#include "drqn/pointcloud/camera.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <sstream>
#include <string>

namespace drqn::pointcloud {
namespace {

constexpr double kDegToRad = 3.14159265358979323846 / 180.0;

double finiteValue(const YAML::Node& node, const std::string& key, const char* what) {
  double v = 0.0;
  try {
    v = node[key].as<double>();
  } catch (const YAML::Exception&) {
    throw Error(std::string(what) + ": key '" + key + "' is not a number (line " +
                std::to_string(node[key].Mark().line + 1) + ")");
  }
  if (!std::isfinite(v)) throw Error(std::string(what) + ": key '" + key + "' is not finite");
  return v;
}

void rejectUnknownKeys(const YAML::Node& node, const std::set<std::string>& known,
                       const char* what) {
  if (!node.IsMap()) throw Error(std::string(what) + ": expected a map");
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) {
      throw Error(std::string(what) + ": unknown key '" + key + "' (line " +
                  std::to_string(kv.first.Mark().line + 1) + ")");
    }
  }
}

}  // namespace

Eigen::Isometry3d CameraMount::cameraToRobot() const {
  // Optical frame (z forward, x right, y down) to a level, forward-looking body frame.
  Eigen::Matrix3d optical_to_body;
  optical_to_body << 0, 0, 1,  //
      -1, 0, 0,                //
      0, -1, 0;
  const Eigen::Matrix3d mount = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                                 Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                                 Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                                    .toRotationMatrix();
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = mount * optical_to_body;
  t.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  return t;
}

CameraMount CameraMount::fromYaml(const YAML::Node& node) { return fromYaml(node, CameraMount{}); }

CameraMount CameraMount::fromYaml(const YAML::Node& node, const CameraMount& start) {
  rejectUnknownKeys(node, {"x", "y", "z", "roll", "pitch", "yaw"}, "camera mount");
  CameraMount m = start;
  if (node["x"]) m.x_m = finiteValue(node, "x", "camera mount");
  if (node["y"]) m.y_m = finiteValue(node, "y", "camera mount");
  if (node["z"]) m.z_m = finiteValue(node, "z", "camera mount");
  if (node["roll"]) m.roll_rad = finiteValue(node, "roll", "camera mount") * kDegToRad;
  if (node["pitch"]) m.pitch_rad = finiteValue(node, "pitch", "camera mount") * kDegToRad;
  if (node["yaw"]) m.yaw_rad = finiteValue(node, "yaw", "camera mount") * kDegToRad;
  m.validate();
  return m;
}

CameraMount CameraMount::fromValues(const std::vector<double>& values) {
  if (values.size() != 6)
    throw Error("camera mount: expected 6 values x,y,z,roll,pitch,yaw, got " + std::to_string(values.size()));
  static const char* const names[] = {"x", "y", "z", "roll", "pitch", "yaw"};
  for (std::size_t k = 0; k < 6; ++k) {
    if (!std::isfinite(values[k])) throw Error(std::string("camera mount: ") + names[k] + " is not finite");
  }
  CameraMount m;
  m.x_m = values[0], m.y_m = values[1], m.z_m = values[2];
  m.roll_rad = values[3] * kDegToRad, m.pitch_rad = values[4] * kDegToRad, m.yaw_rad = values[5] * kDegToRad;
  m.validate();
  return m;
}

void CameraMount::validate() const {
  auto check = [](const char* field, double v, double lo, double hi, const char* unit, bool open_lo) {
    if (!std::isfinite(v) || v > hi || v < lo || (open_lo && v == lo)) {
      std::ostringstream os;
      os << "camera mount: " << field << " = " << v << " " << unit << " is outside " << (open_lo ? "(" : "[") << lo
         << ", " << hi << "]";
      throw Error(os.str());
    }
  };
  const double deg = 1.0 / kDegToRad;
  check("z", z_m, 0.0, 3.0, "m (the camera must be above the floor)", true);
  check("x", x_m, -2.0, 2.0, "m", false);
  check("y", y_m, -2.0, 2.0, "m", false);
  check("pitch", pitch_rad * deg, -90.0, 90.0, "deg", false);
  check("roll", roll_rad * deg, -180.0, 180.0, "deg", false);
  check("yaw", yaw_rad * deg, -180.0, 180.0, "deg", false);
}

double DepthCamera::fx() const { return 0.5 * width / std::tan(0.5 * hfov_rad); }
double DepthCamera::fy() const { return 0.5 * height / std::tan(0.5 * vfov_rad); }
double DepthCamera::cx() const { return 0.5 * (width - 1); }
double DepthCamera::cy() const { return 0.5 * (height - 1); }

void DepthCamera::validate() const {
  auto fail = [](const std::string& field, double v) {
    std::ostringstream os;
    os << "depth camera: " << field << " = " << v << " is out of range";
    throw Error(os.str());
  };
  if (width < 1 || width > 8192) fail("width", width);
  if (height < 1 || height > 8192) fail("height", height);
  if (!(hfov_rad > 0 && hfov_rad < 3.1)) fail("hfov (rad)", hfov_rad);
  if (!(vfov_rad > 0 && vfov_rad < 3.1)) fail("vfov (rad)", vfov_rad);
  if (!(min_range_m >= 0)) fail("min_range", min_range_m);
  if (!(max_range_m > min_range_m) || !std::isfinite(max_range_m)) fail("max_range", max_range_m);
  mount.validate();
}

DepthCamera DepthCamera::fromYaml(const YAML::Node& node) { return fromYaml(node, DepthCamera{}); }

DepthCamera DepthCamera::fromYaml(const YAML::Node& node, const DepthCamera& start) {
  rejectUnknownKeys(node, {"width", "height", "hfov_deg", "vfov_deg", "min_range", "max_range", "mount"},
                    "depth camera");
  DepthCamera c = start;
  if (node["width"]) c.width = static_cast<int>(finiteValue(node, "width", "depth camera"));
  if (node["height"]) c.height = static_cast<int>(finiteValue(node, "height", "depth camera"));
  if (node["hfov_deg"]) c.hfov_rad = finiteValue(node, "hfov_deg", "depth camera") * kDegToRad;
  if (node["vfov_deg"]) c.vfov_rad = finiteValue(node, "vfov_deg", "depth camera") * kDegToRad;
  if (node["min_range"]) c.min_range_m = finiteValue(node, "min_range", "depth camera");
  if (node["max_range"]) c.max_range_m = finiteValue(node, "max_range", "depth camera");
  if (node["mount"]) c.mount = CameraMount::fromYaml(node["mount"], c.mount);
  c.validate();
  return c;
}

void depthToCloud(const std::vector<std::uint16_t>& depth_mm, const DepthCamera& camera,
                  Cloud& out) {
  const std::size_t n = static_cast<std::size_t>(camera.width) * camera.height;
  if (depth_mm.size() != n) {
    throw Error("depthToCloud: image has " + std::to_string(depth_mm.size()) +
                " pixels, the camera " + std::to_string(camera.width) + "x" +
                std::to_string(camera.height));
  }
  out.resize(camera.width, camera.height);  // organized: width x height
  out.is_dense = false;
  const double fx = camera.fx(), fy = camera.fy(), cx = camera.cx(), cy = camera.cy();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < camera.height; ++v) {
    for (int u = 0; u < camera.width; ++u) {
      const std::size_t i = static_cast<std::size_t>(v) * camera.width + u;
      const double z = depth_mm[i] * 1e-3;
      Point& p = out[i];
      if (depth_mm[i] == 0 || z < camera.min_range_m || z > camera.max_range_m) {
        p.x = p.y = p.z = nan;
        continue;
      }
      p.x = static_cast<float>((u - cx) / fx * z);
      p.y = static_cast<float>((v - cy) / fy * z);
      p.z = static_cast<float>(z);
    }
  }
}

void transformCloud(const Cloud& in, const Eigen::Isometry3d& transform, Cloud& out) {
  const Eigen::Matrix3f r = transform.linear().cast<float>();
  const Eigen::Vector3f t = transform.translation().cast<float>();
  if (&out != &in) {
    out.resize(in.size());
    out.width = in.width;
    out.height = in.height;
    out.is_dense = in.is_dense;
    out.header = in.header;
  }
  for (std::size_t i = 0; i < in.size(); ++i) {
    const Point& p = in[i];
    const Eigen::Vector3f q = r * Eigen::Vector3f(p.x, p.y, p.z) + t;  // NaN stays NaN
    out[i].x = q.x();
    out[i].y = q.y();
    out[i].z = q.z();
  }
}

}  // namespace drqn::pointcloud

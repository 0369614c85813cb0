/// @file navigator_config.cpp  drqn::NavigatorConfig: its YAML keys, validation and the
/// configuration that sees what a simulated environment sees.
#include "drqn/nav/deploy/navigator.hpp"

#include "drqn/core/keys.hpp"
#include "drqn/core/math.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/perception.hpp"
#include "drqn/perception/robot.hpp"
#include "navigator_detail.hpp"
#include "drqn/core/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <set>
#include <sstream>

namespace drqn {

namespace {

using core::kPi;
constexpr double kDegToRad = kPi / 180.0;  // as pointcloud::CameraMount::fromYaml reads degrees

// The shortest decimal text that reads back as exactly v.
std::string num(double v) {
  char buf[64];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
using nav::detail::num6;

// `name:` and the keys below it, as a YAML block.
std::string section(const char* name, const YAML::Node& keys) {
  YAML::Node root;
  root[name] = keys;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string lineOf(const YAML::Node& n) { return " (line " + std::to_string(n.Mark().line + 1) + ")"; }

void checkKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed) {
  if (!node.IsMap()) throw NavigatorError("navigator config: " + where + ": expected a map" + lineOf(node));
  for (const auto& kv : node) {
    const std::string k = kv.first.Scalar();
    if (!allowed.count(k)) {
      throw NavigatorError("navigator config: unknown key '" + (where.empty() ? k : where + "." + k) + "'" +
                           lineOf(kv.first));
    }
  }
}

template <typename T>
T read(const YAML::Node& node, const std::string& field) {
  try {
    if (!node.IsScalar()) throw YAML::Exception(node.Mark(), "not a scalar");
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw NavigatorError("navigator config: " + field + ": bad value '" +
                         (node.IsScalar() ? node.Scalar() : std::string("(not a scalar)")) + "'" + lineOf(node));
  }
}

double readFinite(const YAML::Node& node, const std::string& field) {
  const double v = read<double>(node, field);
  if (!std::isfinite(v)) throw NavigatorError("navigator config: " + field + ": not finite" + lineOf(node));
  return v;
}

int readInt(const YAML::Node& node, const std::string& field) {
  const double v = readFinite(node, field);
  if (v != std::floor(v) || std::abs(v) > 1e9) {
    throw NavigatorError("navigator config: " + field + ": '" + node.Scalar() + "' is not an integer" + lineOf(node));
  }
  return static_cast<int>(v);
}

// Degrees that CameraMount::fromYaml turns back into exactly `rad` when such a value exists
// (of those, the one with the shortest text).
double degreesFor(double rad) {
  const double d0 = rad / kDegToRad;
  double best = d0;
  std::size_t best_len = 100;
  double up = d0, down = d0;
  for (int i = 0; i < 8; ++i) {
    for (double d : {up, down}) {
      if (d * kDegToRad == rad && num(d).size() < best_len) best = d, best_len = num(d).size();
    }
    up = std::nextafter(up, std::numeric_limits<double>::infinity());
    down = std::nextafter(down, -std::numeric_limits<double>::infinity());
  }
  return best;
}

// Runs `f`; an exception from it is rethrown as NavigatorError("navigator config: <part><what><suffix>").
template <class F>
void checkPart(const char* part, F&& f, const std::string& suffix = "") {
  try {
    f();
  } catch (const std::exception& e) {
    throw NavigatorError(std::string("navigator config: ") + part + e.what() + suffix);
  }
}

void positive(double v, const std::string& field) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw NavigatorError("navigator config: " + field + " = " + num6(v) + " must be finite and > 0");
  }
}

}  // namespace

// ---- configuration ---------------------------------------------------------------------------

CameraIntrinsics CameraIntrinsics::fromFov(int width, int height, double hfov_rad, double vfov_rad) {
  pointcloud::DepthCamera c;
  c.width = width;
  c.height = height;
  c.hfov_rad = hfov_rad;
  c.vfov_rad = vfov_rad;
  return {width, height, c.fx(), c.fy(), c.cx(), c.cy()};
}

CameraIntrinsics CameraIntrinsics::kinectV1(int width, int height) {
  return fromFov(width, height, 57.0 * kDegToRad, 43.0 * kDegToRad);
}

pointcloud::DepthCamera NavigatorConfig::camera() const {
  const CameraIntrinsics& k = intrinsics;
  pointcloud::DepthCamera c;
  c.width = k.width;
  c.height = k.height;
  // The frustum through the image's edges seen from the principal point's worse side.
  const double half_w = std::max(k.cx + 0.5, k.width - 0.5 - k.cx);
  const double half_h = std::max(k.cy + 0.5, k.height - 0.5 - k.cy);
  c.hfov_rad = 2.0 * std::atan(half_w / k.fx);
  c.vfov_rad = 2.0 * std::atan(half_h / k.fy);
  c.min_range_m = min_range_m;
  c.max_range_m = max_range_m;
  c.mount = mount;
  return c;
}

void NavigatorConfig::validate() const {
  const CameraIntrinsics& k = intrinsics;
  if (k.width < 1 || k.width > 8192) throw NavigatorError("navigator config: camera.width = " + std::to_string(k.width) + " must be in [1, 8192]");
  if (k.height < 1 || k.height > 8192) throw NavigatorError("navigator config: camera.height = " + std::to_string(k.height) + " must be in [1, 8192]");
  positive(k.fx, "camera.fx");
  positive(k.fy, "camera.fy");
  if (!(std::isfinite(k.cx) && k.cx >= 0.0 && k.cx <= k.width - 1.0)) {
    throw NavigatorError("navigator config: camera.cx = " + num6(k.cx) + " must lie in the image [0, " +
                         std::to_string(k.width - 1) + "]");
  }
  if (!(std::isfinite(k.cy) && k.cy >= 0.0 && k.cy <= k.height - 1.0)) {
    throw NavigatorError("navigator config: camera.cy = " + num6(k.cy) + " must lie in the image [0, " +
                         std::to_string(k.height - 1) + "]");
  }
  if (!(std::isfinite(min_range_m) && min_range_m >= 0.0)) throw NavigatorError("navigator config: camera.min_range = " + num6(min_range_m) + " must be >= 0");
  if (!(std::isfinite(max_range_m) && max_range_m > min_range_m)) {
    throw NavigatorError("navigator config: camera.max_range = " + num6(max_range_m) + " must be finite and > min_range " + num6(min_range_m));
  }
  positive(robot_radius_m, "robot.radius");
  positive(robot_height_m, "robot.height");
  checkPart("camera: ", [&] {
    camera().validate();
    mount.cameraToRobot();
  });
  checkPart("pipeline: ", [&] { pipeline.validate(); });
  checkPart("costmap: ", [&] { costmap.validate(); });
  checkPart("", [&] { controller.validate(); });
  if (controller.recovery.on_veto)
    throw NavigatorError("navigator config: controller.recovery.shield: the Navigator's fallback drives on stalls only");
  for (double v : {mount.x_m, mount.y_m, mount.z_m, mount.roll_rad, mount.pitch_rad, mount.yaw_rad}) {
    if (!std::isfinite(v)) throw NavigatorError("navigator config: camera.mount: a value is not finite");
  }
  if (std::abs(costmap.robot_radius_m - robot_radius_m) > 1e-9) {
    throw NavigatorError("navigator config: costmap.robot_radius " + num6(costmap.robot_radius_m) +
                         " differs from robot.radius " + num6(robot_radius_m));
  }
  if (std::abs(static_cast<double>(pipeline.max_height_m) - robot_height_m) > 1e-6) {
    throw NavigatorError("navigator config: pipeline.max_height " + num6(pipeline.max_height_m) +
                         " differs from robot.height " + num6(robot_height_m));
  }
  if (frame_stack < 1) throw NavigatorError("navigator config: frame_stack = " + std::to_string(frame_stack) + " must be >= 1");
  positive(period_s, "period");
  positive(goal_tolerance_m, "goal_tolerance");
  positive(turn_in_place_rad, "turn_in_place_deg");
  positive(stale_odometry_s, "limits.stale_odometry");
  positive(stale_cloud_s, "limits.stale_cloud");
  positive(max_frame_gap_s, "limits.max_frame_gap");
  positive(max_pose_jump_m, "limits.max_pose_jump");
  positive(max_yaw_jump_rad, "limits.max_yaw_jump_deg");
}

NavigatorConfig NavigatorConfig::fromYaml(const YAML::Node& n) {
  NavigatorConfig c;
  if (!n || n.IsNull()) {
    c.validate();
    return c;
  }
  checkKeys(n, "", {"camera", "robot", "pipeline", "costmap", "frame_stack", "period", "goal_tolerance",
                    "turn_in_place_deg", "velocity_source", "limits", "controller", "waypoints", "planner", "recovery",
                    "tracker", "scan"});
  if (const YAML::Node cam = n["camera"]) {
    checkKeys(cam, "camera", {"width", "height", "fx", "fy", "cx", "cy", "hfov_deg", "vfov_deg", "min_range",
                              "max_range", "mount"});
    const int w = cam["width"] ? readInt(cam["width"], "camera.width") : c.intrinsics.width;
    const int h = cam["height"] ? readInt(cam["height"], "camera.height") : c.intrinsics.height;
    if (w < 1 || w > 8192) throw NavigatorError("navigator config: camera.width = " + std::to_string(w) + " must be in [1, 8192]" + lineOf(cam["width"]));
    if (h < 1 || h > 8192) throw NavigatorError("navigator config: camera.height = " + std::to_string(h) + " must be in [1, 8192]" + lineOf(cam["height"]));
    const bool pinhole = cam["fx"] || cam["fy"] || cam["cx"] || cam["cy"];
    const bool fov = cam["hfov_deg"] || cam["vfov_deg"];
    if (pinhole && fov) {
      throw NavigatorError("navigator config: camera: give fx, fy (cx, cy) or hfov_deg, vfov_deg, not both" + lineOf(cam));
    }
    if (pinhole) {
      if (!cam["fx"] || !cam["fy"]) throw NavigatorError("navigator config: camera: fx and fy go together" + lineOf(cam));
      c.intrinsics.width = w;
      c.intrinsics.height = h;
      c.intrinsics.fx = readFinite(cam["fx"], "camera.fx");
      c.intrinsics.fy = readFinite(cam["fy"], "camera.fy");
      c.intrinsics.cx = cam["cx"] ? readFinite(cam["cx"], "camera.cx") : 0.5 * (w - 1);
      c.intrinsics.cy = cam["cy"] ? readFinite(cam["cy"], "camera.cy") : 0.5 * (h - 1);
    } else {
      const double hfov = cam["hfov_deg"] ? readFinite(cam["hfov_deg"], "camera.hfov_deg") : 57.0;
      const double vfov = cam["vfov_deg"] ? readFinite(cam["vfov_deg"], "camera.vfov_deg") : 43.0;
      if (!(hfov > 0 && hfov < 178)) throw NavigatorError("navigator config: camera.hfov_deg = " + num6(hfov) + " must be in (0, 178)");
      if (!(vfov > 0 && vfov < 178)) throw NavigatorError("navigator config: camera.vfov_deg = " + num6(vfov) + " must be in (0, 178)");
      c.intrinsics = CameraIntrinsics::fromFov(w, h, hfov * kDegToRad, vfov * kDegToRad);
    }
    if (cam["min_range"]) c.min_range_m = readFinite(cam["min_range"], "camera.min_range");
    if (cam["max_range"]) c.max_range_m = readFinite(cam["max_range"], "camera.max_range");
    if (const YAML::Node m = cam["mount"])
      checkPart("camera.mount: ", [&] { c.mount = pointcloud::CameraMount::fromYaml(m); }, lineOf(m));
  }
  if (const YAML::Node p = n["pipeline"])
    checkPart("pipeline: ", [&] { c.pipeline = pointcloud::PipelineConfig::fromYaml(p); }, lineOf(p));
  if (const YAML::Node m = n["costmap"])
    checkPart("costmap: ", [&] { c.costmap = costmap::CostmapConfig::fromYaml(m); }, lineOf(m));
  // The robot's size sets the footprint and the height cut unless those are given; given
  // both, they must agree (validate()).
  c.robot_radius_m = c.costmap.robot_radius_m;
  c.robot_height_m = c.pipeline.max_height_m;
  if (const YAML::Node r = n["robot"]) {
    checkKeys(r, "robot", {"radius", "height"});
    if (r["radius"]) {
      c.robot_radius_m = readFinite(r["radius"], "robot.radius");
      if (!(n["costmap"] && n["costmap"]["robot_radius"])) c.costmap.robot_radius_m = c.robot_radius_m;
    }
    if (r["height"]) {
      c.robot_height_m = readFinite(r["height"], "robot.height");
      if (!(n["pipeline"] && n["pipeline"]["max_height"])) c.pipeline.max_height_m = static_cast<float>(c.robot_height_m);
    }
  }
  if (n["frame_stack"]) c.frame_stack = readInt(n["frame_stack"], "frame_stack");
  if (n["period"]) c.period_s = readFinite(n["period"], "period");
  if (n["goal_tolerance"]) c.goal_tolerance_m = readFinite(n["goal_tolerance"], "goal_tolerance");
  if (n["turn_in_place_deg"]) c.turn_in_place_rad = readFinite(n["turn_in_place_deg"], "turn_in_place_deg") * M_PI / 180.0;
  if (n["velocity_source"]) {
    const std::string s = read<std::string>(n["velocity_source"], "velocity_source");
    if (s == "odometry") {
      c.velocity_source = VelocitySource::Odometry;
    } else if (s == "command") {
      c.velocity_source = VelocitySource::Command;
    } else {
      throw NavigatorError("navigator config: velocity_source: '" + s + "' is not odometry or command" +
                           lineOf(n["velocity_source"]));
    }
  }
  for (const char* old : {"waypoints", "planner", "recovery", "tracker", "scan"}) {
    if (n[old])
      throw NavigatorError(std::string("navigator config: '") + old + "'" + lineOf(n[old]) +
                           " is part of the controller now: controller: {planner: ..., tracker: ..., recovery: ..., "
                           "scan: ...} or a preset (controller: hybrid; docs/controller.md)");
  }
  if (const YAML::Node ctl = n["controller"]) {
    try {
      if (ctl.IsScalar()) {
        const std::string name = ctl.Scalar();
        c.controller_from_model = name == "model";
        if (!c.controller_from_model) c.controller = nav::ControllerConfig::load(name);
      } else {
        c.controller_from_model = false;
        c.controller = nav::ControllerConfig{};
        c.controller.merge(ctl, "controller");
      }
    } catch (const nav::Error& e) {
      throw NavigatorError(std::string("navigator config: ") + e.what() + lineOf(ctl));
    }
  }
  if (const YAML::Node l = n["limits"]) {
    checkKeys(l, "limits", {"stale_odometry", "stale_cloud", "max_frame_gap", "max_pose_jump", "max_yaw_jump_deg"});
    if (l["stale_odometry"]) c.stale_odometry_s = readFinite(l["stale_odometry"], "limits.stale_odometry");
    if (l["stale_cloud"]) c.stale_cloud_s = readFinite(l["stale_cloud"], "limits.stale_cloud");
    if (l["max_frame_gap"]) c.max_frame_gap_s = readFinite(l["max_frame_gap"], "limits.max_frame_gap");
    if (l["max_pose_jump"]) c.max_pose_jump_m = readFinite(l["max_pose_jump"], "limits.max_pose_jump");
    if (l["max_yaw_jump_deg"]) c.max_yaw_jump_rad = readFinite(l["max_yaw_jump_deg"], "limits.max_yaw_jump_deg") * kDegToRad;
  }
  c.validate();
  return c;
}

NavigatorConfig NavigatorConfig::load(const std::string& path) {
  YAML::Node node;
  try {
    node = core::loadYamlFile(path);
  } catch (const YAML::BadFile&) {
    throw NavigatorError(path + ": cannot read the file");
  } catch (const YAML::Exception& e) {
    throw NavigatorError(path + ": " + e.what());
  }
  try {
    return fromYaml(node);
  } catch (const NavigatorError& e) {
    throw NavigatorError(path + ": " + e.what());
  }
}

NavigatorConfig NavigatorConfig::fromSensing(const perception::SensingConfig& env, double goal_tolerance_m) {
  NavigatorConfig c;
  const pointcloud::DepthCamera& cam = env.camera;
  c.intrinsics = CameraIntrinsics::fromFov(cam.width, cam.height, cam.hfov_rad, cam.vfov_rad);
  c.min_range_m = cam.min_range_m;
  c.max_range_m = cam.max_range_m;
  c.mount = cam.mount;
  c.robot_radius_m = env.robot.body.radius_m;
  c.robot_height_m = env.robot.body.height_m;
  c.pipeline = env.pipeline;
  c.costmap = env.costmap;
  c.frame_stack = env.frame_stack;
  c.period_s = env.robot.period_s;
  c.goal_tolerance_m = goal_tolerance_m;
  c.validate();
  return c;
}

std::string NavigatorConfig::toYaml() const {
  std::ostringstream y;
  const CameraIntrinsics& k = intrinsics;
  y << "camera:\n"
    << "  width: " << k.width << "\n  height: " << k.height << "\n"
    << "  fx: " << num(k.fx) << "\n  fy: " << num(k.fy) << "\n  cx: " << num(k.cx) << "\n  cy: " << num(k.cy) << "\n"
    << "  min_range: " << num(min_range_m) << "\n  max_range: " << num(max_range_m) << "\n"
    << "  mount: {x: " << num(mount.x_m) << ", y: " << num(mount.y_m) << ", z: " << num(mount.z_m)
    << ", roll: " << num(degreesFor(mount.roll_rad)) << ", pitch: " << num(degreesFor(mount.pitch_rad))
    << ", yaw: " << num(degreesFor(mount.yaw_rad)) << "}\n"
    << "robot: {radius: " << num(robot_radius_m) << ", height: " << num(robot_height_m) << "}\n"
    << "pipeline:\n"
    << "  leaf: " << num(pipeline.leaf_m) << "\n  sor_k: " << pipeline.sor_k << "\n  sor_std: " << num(pipeline.sor_std)
    << "\n  max_height: " << num(pipeline.max_height_m) << "\n  reference_pcl: " << (pipeline.reference_pcl ? "true" : "false")
    << "\n  threads: " << pipeline.threads << "\n  rescue_neighbors: " << pipeline.rescue_neighbors
    << "\n  rescue_radius: " << num(pipeline.rescue_radius_m) << "\n"
    << section("costmap", core::keys::write(costmap))
    << "frame_stack: " << frame_stack << "\n"
    << "period: " << num(period_s) << "\n"
    << "goal_tolerance: " << num(goal_tolerance_m) << "\n"
    << "turn_in_place_deg: " << num(turn_in_place_rad * 180.0 / M_PI) << "\n"
    << "velocity_source: " << (velocity_source == VelocitySource::Odometry ? "odometry" : "command") << "\n"
    << (controller_from_model ? std::string("controller: model\n") : controller.toYaml())
    << "limits:\n"
    << "  stale_odometry: " << num(stale_odometry_s) << "\n  stale_cloud: " << num(stale_cloud_s)
    << "\n  max_frame_gap: " << num(max_frame_gap_s) << "\n  max_pose_jump: " << num(max_pose_jump_m)
    << "\n  max_yaw_jump_deg: " << num(max_yaw_jump_rad / kDegToRad) << "\n";
  return y.str();
}

const char* toString(NavStatus status) {
  switch (status) {
    case NavStatus::Ok: return "ok";
    case NavStatus::GoalReached: return "goal_reached";
    case NavStatus::StaleOdometry: return "stale_odometry";
    case NavStatus::StaleCloud: return "stale_cloud";
    case NavStatus::TimeWentBackwards: return "time_went_backwards";
    case NavStatus::PoseJump: return "pose_jump";
    case NavStatus::InvalidInput: return "invalid_input";
  }
  return "unknown";
}


}  // namespace drqn

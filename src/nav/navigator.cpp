/// @file navigator.cpp  drqn::Navigator: the deployment API over sim::Perception and nav::ModelPolicy.
#include "drqn/nav/navigator.hpp"

#include "drqn/nav/dwa.hpp"
#include "drqn/nav/policy.hpp"
#include "drqn/sim/env.hpp"
#include "drqn/sim/robot.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <set>
#include <sstream>

namespace drqn {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegToRad = kPi / 180.0;  // as pointcloud::CameraMount::fromYaml reads degrees

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

// The shortest decimal text that reads back as exactly v.
std::string num(double v) {
  char buf[64];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}
std::string num6(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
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

void positive(double v, const std::string& field) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw NavigatorError("navigator config: " + field + " = " + num6(v) + " must be finite and > 0");
  }
}

double maxLinearSpeed() { return sim::kLinearVelocities.back(); }
double maxAngularSpeed() {
  double w = 0.0;
  for (double a : sim::kAngularVelocities) w = std::max(w, std::abs(a));
  return w;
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
  try {
    camera().validate();
    mount.cameraToRobot();
  } catch (const std::exception& e) {
    throw NavigatorError(std::string("navigator config: camera: ") + e.what());
  }
  try {
    pipeline.validate();
  } catch (const std::exception& e) {
    throw NavigatorError(std::string("navigator config: pipeline: ") + e.what());
  }
  try {
    costmap.validate();
  } catch (const std::exception& e) {
    throw NavigatorError(std::string("navigator config: costmap: ") + e.what());
  }
  try {
    controller.validate();
  } catch (const std::exception& e) {
    throw NavigatorError(std::string("navigator config: ") + e.what());
  }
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
    if (cam["mount"]) {
      try {
        c.mount = pointcloud::CameraMount::fromYaml(cam["mount"]);
      } catch (const std::exception& e) {
        throw NavigatorError(std::string("navigator config: camera.mount: ") + e.what() + lineOf(cam["mount"]));
      }
    }
  }
  if (n["pipeline"]) {
    try {
      c.pipeline = pointcloud::PipelineConfig::fromYaml(n["pipeline"]);
    } catch (const std::exception& e) {
      throw NavigatorError(std::string("navigator config: pipeline: ") + e.what() + lineOf(n["pipeline"]));
    }
  }
  if (n["costmap"]) {
    try {
      c.costmap = costmap::CostmapConfig::fromYaml(n["costmap"]);
    } catch (const std::exception& e) {
      throw NavigatorError(std::string("navigator config: costmap: ") + e.what() + lineOf(n["costmap"]));
    }
  }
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
    node = YAML::LoadFile(path);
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

NavigatorConfig NavigatorConfig::fromEnv(const sim::EnvConfig& env) {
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
  c.goal_tolerance_m = env.reward.goal_tolerance_m;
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
    << "costmap:\n"
    << "  size: " << num(costmap.size_m) << "\n  resolution: " << num(costmap.resolution_m)
    << "\n  floor_height: " << num(costmap.floor_height_m) << "\n  max_height: " << num(costmap.max_height_m)
    << "\n  slice_2d: " << (costmap.slice_2d ? "true" : "false") << "\n  slice_min_height: " << num(costmap.slice_min_height_m)
    << "\n  slice_max_height: " << num(costmap.slice_max_height_m)
    << "\n  robot_radius: " << num(costmap.robot_radius_m) << "\n  memory_subdivision: " << costmap.memory_subdivision
    << "\n  raytrace_clearing: " << (costmap.raytrace_clearing ? "true" : "false")
    << "\n  clearing_margin: " << num(costmap.clearing_margin_m)
    << "\n  clearing_height_margin: " << num(costmap.clearing_height_margin_m) << "\n  decay: " << (costmap.decay ? "true" : "false")
    << "\n  decay_time: " << num(costmap.decay_time_s) << "\n"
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

// ---- the navigator ---------------------------------------------------------------------------

struct Navigator::Impl {
  NavigatorConfig cfg;
  nav::ModelPolicy policy;
  nav::ControllerConfig controller;  // the config's, or the model's
  sim::Perception perception;
  bool has_last = false;
  double last_stamp = 0.0, last_odom_stamp = 0.0;
  sim::Pose2D last_pose;
  Command last_command;
  bool aligning = true;  // since the last reset: the goal has not yet come within turn_in_place_rad
  // A model trained steered by waypoints is steered the same way, on a map around the goal.
  std::optional<nav::WaypointSteering> steering;
  double steering_goal_x = 0.0, steering_goal_y = 0.0;
  // Recovery: the straight-to-goal controller while the goal distance stalls.
  std::optional<nav::StallMonitor> stall;
  std::unique_ptr<nav::Policy> fallback;
  // The start scan after each reset (off unless configured).
  nav::StartScan scan;

  Impl(nav::ModelPolicy p, const NavigatorConfig& c)
      : cfg(c),
        policy(std::move(p)),
        controller(c.controller_from_model ? policy.info().controller : c.controller),
        perception(c.camera(), c.pipeline, c.costmap, c.frame_stack),
        scan(controller.scan, c.period_s) {
    try {
      if (controller.planner.enabled) {
        nav::WaypointConfig w = controller.planner;
        w.period_s = c.period_s;
        steering.emplace(w, c.costmap);
        steering->setTracker(controller.tracker);
      }
      if (controller.recovery.enabled) {
        stall.emplace(controller.recovery);
        fallback = nav::makeRecoveryController(controller.recovery, c.costmap);
      }
      if (controller.shield.enabled) {
        policy.setShield(nav::ActionShield(controller.shield, c.costmap, c.robot_radius_m));
      } else {
        policy.setShield(std::nullopt);
      }
    } catch (const nav::Error& e) {
      throw NavigatorError(std::string("navigator: controller: ") + e.what());
    }
  }

  void clear() {
    perception.reset();
    policy.reset();
    if (steering) steering->reset();
    if (stall) {
      stall->reset();
      fallback->reset();
    }
    scan.reset();
    has_last = false;
    last_command = {};
    aligning = true;
  }
};

namespace {
nav::ModelPolicy loadPolicy(const std::string& path, const NavigatorConfig& config) {
  config.validate();
  try {
    nav::ModelPolicy p = nav::ModelPolicy::load(path);
    sim::EnvConfig probe;
    probe.costmap = config.costmap;
    p.checkCompatible(probe);
    return p;
  } catch (const nav::Error& e) {
    throw NavigatorError(path + ": " + e.what() + " (navigator config: costmap " +
                         num6(config.costmap.size_m) + " m at " + num6(config.costmap.resolution_m) + " m)");
  } catch (const std::exception& e) {
    throw NavigatorError(std::string("model: ") + e.what());
  }
}
}  // namespace

Navigator::Navigator(const std::string& model_path, const NavigatorConfig& config)
    : impl_(std::make_unique<Impl>(loadPolicy(model_path, config), config)) {}

Navigator::~Navigator() = default;
Navigator::Navigator(Navigator&&) noexcept = default;
Navigator& Navigator::operator=(Navigator&&) noexcept = default;

const NavigatorConfig& Navigator::config() const { return impl_->cfg; }
const costmap::LocalCostmap& Navigator::costmap() const { return impl_->perception.costmap(); }
const pcl::PointCloud<pcl::PointXYZ>& Navigator::filteredCloud() const { return impl_->perception.filteredCloud(); }

std::string Navigator::modelDescription() const { return impl_->policy.qPolicy().network().config().toText(); }

void Navigator::reset() { impl_->clear(); }

NavResult Navigator::update(const pcl::PointCloud<pcl::PointXYZ>& cloud, const Odometry& odom, const Goal& goal,
                            double stamp) {
  const auto t0 = Clock::now();
  Impl& m = *impl_;
  const NavigatorConfig& cfg = m.cfg;
  NavResult r;
  NavDiagnostics& d = r.diag;
  d.points_in = cloud.size();
  auto stop = [&](NavStatus status, std::string message) {
    d.status = status;
    d.message = std::move(message);
    d.action = -1;
    d.q_values.clear();
    r.command = {};
    m.last_command = {};
    d.ms_total = msSince(t0);
    return r;
  };
  try {
    if (!std::isfinite(stamp)) return stop(NavStatus::InvalidInput, "stamp is not finite: frame ignored");
    const struct {
      const char* name;
      double value;
    } fields[] = {{"odometry x", odom.x},         {"odometry y", odom.y}, {"odometry yaw", odom.yaw},
                  {"odometry v", odom.v},         {"odometry omega", odom.omega},
                  {"odometry stamp", odom.stamp}, {"goal x", goal.x},     {"goal y", goal.y}};
    for (const auto& f : fields) {
      if (!std::isfinite(f.value)) return stop(NavStatus::InvalidInput, std::string(f.name) + " is not finite: frame ignored");
    }
    const sim::Pose2D pose{odom.x, odom.y, odom.yaw};
    const auto state = sim::observationState(pose, goal.x, goal.y, sim::Velocity{odom.v, odom.omega});
    d.goal_distance_m = std::hypot(goal.x - odom.x, goal.y - odom.y);
    d.goal_bearing_rad = state[1];

    if (m.has_last && !(stamp > m.last_stamp)) {
      return stop(NavStatus::TimeWentBackwards, "stamp " + num6(stamp) + " s is not after the previous frame's " +
                                                    num6(m.last_stamp) + " s: frame ignored");
    }
    if (m.has_last && odom.stamp < m.last_odom_stamp) {
      return stop(NavStatus::TimeWentBackwards, "odometry stamp " + num6(odom.stamp) + " s is before the previous " +
                                                    num6(m.last_odom_stamp) + " s: frame ignored");
    }
    if (stamp - odom.stamp > cfg.stale_odometry_s) {
      return stop(NavStatus::StaleOdometry, "odometry is " + num6(stamp - odom.stamp) + " s older than the cloud (limit " +
                                                num6(cfg.stale_odometry_s) + " s): stopped, frame ignored");
    }
    if (odom.stamp - stamp > cfg.stale_cloud_s) {
      return stop(NavStatus::StaleCloud, "cloud is " + num6(odom.stamp - stamp) + " s older than the odometry (limit " +
                                             num6(cfg.stale_cloud_s) + " s): stopped, frame ignored");
    }
    if (m.has_last) {
      const double dt = std::max(0.0, odom.stamp - m.last_odom_stamp);
      const double moved = std::hypot(odom.x - m.last_pose.x_m, odom.y - m.last_pose.y_m);
      const double turned = std::abs(sim::wrapAngle(odom.yaw - m.last_pose.yaw_rad));
      const double max_moved = maxLinearSpeed() * dt + cfg.max_pose_jump_m;
      const double max_turned = maxAngularSpeed() * dt + cfg.max_yaw_jump_rad;
      if (moved > max_moved || turned > max_turned) {
        const std::string what = moved > max_moved
                                     ? "moved " + num6(moved) + " m in " + num6(dt) + " s (limit " + num6(max_moved) + " m)"
                                     : "turned " + num6(turned) + " rad in " + num6(dt) + " s (limit " + num6(max_turned) + " rad)";
        m.clear();
        return stop(NavStatus::PoseJump, "odometry " + what + ": stopped, costmap and history cleared, frame ignored");
      }
    }

    // The frame is accepted.
    std::string note;
    if (m.has_last) {
      const double gap = stamp - m.last_stamp;
      d.dropped_frames = static_cast<int>(std::lround(std::clamp(gap / cfg.period_s, 1.0, 1e9))) - 1;
      if (gap > cfg.max_frame_gap_s) {
        m.perception.restartHistory();
        m.policy.reset();
        d.history_restarted = true;
        note = "frame gap " + num6(gap) + " s > " + num6(cfg.max_frame_gap_s) + " s: frame history and LSTM state restarted";
      }
    }
    m.perception.update(cloud, pose, stamp);
    m.has_last = true;
    m.last_stamp = stamp;
    m.last_odom_stamp = odom.stamp;
    m.last_pose = pose;
    d.points_kept = m.perception.filteredCloud().size();
    d.ms_filter = m.perception.lastTiming().filter_ms;
    d.ms_costmap = m.perception.lastTiming().costmap_ms;
    d.costmap = m.perception.costmap().image();

    if (d.goal_distance_m < cfg.goal_tolerance_m) {
      return stop(NavStatus::GoalReached, "goal reached: " + num6(d.goal_distance_m) + " m < " +
                                              num6(cfg.goal_tolerance_m) + " m");
    }
    const sim::Velocity vel = cfg.velocity_source == NavigatorConfig::VelocitySource::Odometry
                                  ? sim::Velocity{odom.v, odom.omega}
                                  : sim::Velocity{m.last_command.v, m.last_command.omega};
    sim::Observation obs = m.perception.observation(pose, goal.x, goal.y, vel);
    const auto tp = Clock::now();
    // The start scan, as nav::ScanPolicy: the policy, the planner and the recovery start after it.
    int a = m.scan.step(obs.state[1]);
    if (a >= 0) {
      d.scanning = true;
      note += std::string(note.empty() ? "" : "; ") + "start scan: turning in place (" +
              std::to_string(m.scan.doneSteps()) + " of " + std::to_string(m.scan.steps()) + " steps)";
      d.ms_policy = msSince(tp);
    } else {
      if (m.steering) {
        if (goal.x != m.steering_goal_x || goal.y != m.steering_goal_y) m.steering->reset();  // a new goal
        m.steering_goal_x = goal.x, m.steering_goal_y = goal.y;
        m.steering->sense(m.perception.costmap());
        m.steering->steer(obs, odom.yaw);
      }
      a = m.policy.act(obs);  // runs also while turning in place: its frame history stays whole
      const int fallback_action = m.fallback ? m.fallback->act(obs) : -1;  // sees every frame, as the model
      d.ms_policy = msSince(tp);
      if (m.aligning && std::abs(d.goal_bearing_rad) > cfg.turn_in_place_rad) {
        a = d.goal_bearing_rad > 0 ? 6 : 0;  // (0, +0.9) or (0, -0.9): toward the goal
        note += std::string(note.empty() ? "" : "; ") + "goal " + num6(d.goal_bearing_rad * 180.0 / M_PI) +
                " deg off the heading: turning in place";
        if (m.stall) m.stall->reset();  // turning in place is no stall: the window starts after it
      } else {
        m.aligning = false;
        if (m.stall && m.stall->step(obs.state[0])) {
          a = fallback_action;
          d.recovering = true;
          note += std::string(note.empty() ? "" : "; ") + "no progress toward the goal: the recovery controller drives";
        } else if (m.steering && m.steering->trackerAction() >= 0) {
          a = m.steering->trackerAction();
          d.tracking = true;
          note += std::string(note.empty() ? "" : "; ") + "a narrow passage ahead: the path tracker drives";
        }
      }
      const auto& q = m.policy.qPolicy().qValues();
      d.q_values.resize(static_cast<std::size_t>(q.rows()));
      for (Eigen::Index i = 0; i < q.rows(); ++i) d.q_values[static_cast<std::size_t>(i)] = q(i, 0);
    }
    d.action = a;
    const sim::Velocity cmd = sim::actionVelocity(a);
    r.command = {cmd.v_mps, cmd.w_radps};
    m.last_command = r.command;
    d.status = NavStatus::Ok;
    d.message = note;
    d.ms_total = msSince(t0);
    return r;
  } catch (const std::exception& e) {
    return stop(NavStatus::InvalidInput, std::string("update failed: ") + e.what());
  }
}

void depthImageToCloud(const cv::Mat& depth_mm, const NavigatorConfig& config, pcl::PointCloud<pcl::PointXYZ>& out) {
  const CameraIntrinsics& k = config.intrinsics;
  if (depth_mm.empty() || depth_mm.type() != CV_16UC1) {
    throw NavigatorError("depth image: expected a 16-bit single-channel image (millimetres), got " +
                         std::string(depth_mm.empty() ? "an empty image" : "OpenCV type " + std::to_string(depth_mm.type())));
  }
  if (depth_mm.cols != k.width || depth_mm.rows != k.height) {
    throw NavigatorError("depth image: " + std::to_string(depth_mm.cols) + "x" + std::to_string(depth_mm.rows) +
                         " pixels, the camera " + std::to_string(k.width) + "x" + std::to_string(k.height));
  }
  out.resize(static_cast<std::uint32_t>(k.width), static_cast<std::uint32_t>(k.height));  // organized
  out.is_dense = false;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int v = 0; v < k.height; ++v) {
    const std::uint16_t* row = depth_mm.ptr<std::uint16_t>(v);
    for (int u = 0; u < k.width; ++u) {
      pcl::PointXYZ& p = out[static_cast<std::size_t>(v) * k.width + u];
      const double z = row[u] * 1e-3;
      if (row[u] == 0 || z < config.min_range_m || z > config.max_range_m) {
        p.x = p.y = p.z = nan;
        continue;
      }
      p.x = static_cast<float>((u - k.cx) / k.fx * z);
      p.y = static_cast<float>((v - k.cy) / k.fy * z);
      p.z = static_cast<float>(z);
    }
  }
}

}  // namespace drqn

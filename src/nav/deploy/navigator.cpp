/// @file navigator.cpp  drqn::Navigator: the deployment API over perception::Perception and nav::ModelPolicy.
#include "drqn/nav/deploy/navigator.hpp"

#include "drqn/core/math.hpp"
#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/perception.hpp"
#include "drqn/perception/robot.hpp"
#include "navigator_detail.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

namespace drqn {

namespace {

using nav::detail::num6;
using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double maxLinearSpeed() { return perception::kLinearVelocities.back(); }
double maxAngularSpeed() {
  double w = 0.0;
  for (double a : perception::kAngularVelocities) w = std::max(w, std::abs(a));
  return w;
}

}  // namespace

// ---- the navigator ---------------------------------------------------------------------------

// Before the robot first moves after a reset, it turns in place toward a goal more than
// `limit_rad` off its heading. The stack inside still acts on every frame (its frame history
// stays whole); a turn is no stall. Inside the start scan: it starts after the scan.
class TurnToGoalPolicy : public nav::Policy {
 public:
  TurnToGoalPolicy(std::unique_ptr<nav::Policy> inner, double limit_rad) : inner_(std::move(inner)), limit_(limit_rad) {}
  TurnToGoalPolicy(const TurnToGoalPolicy& o)
      : inner_(o.inner_->clone()), limit_(o.limit_), aligning_(o.aligning_), turning_(o.turning_) {}
  void reset() override {
    aligning_ = true;
    turning_ = false;
    inner_->reset();
  }
  int act(const perception::Observation& observation) override {
    const int a = inner_->act(observation);
    const double bearing = observation.state[1];
    turning_ = aligning_ && std::abs(bearing) > limit_;
    if (!turning_) {
      aligning_ = false;
      return a;
    }
    inner_->restartProgress();
    return bearing > 0 ? 6 : 0;  // (0, +0.9) or (0, -0.9): toward the goal
  }
  void sense(const costmap::LocalCostmap& map) override { inner_->sense(map); }
  std::unique_ptr<nav::Policy> clone() const override { return std::make_unique<TurnToGoalPolicy>(*this); }
  std::string name() const override { return inner_->name() + "+turn"; }
  nav::Driver driver() const override { return turning_ ? nav::Driver::Policy : inner_->driver(); }
  void restartProgress() override { inner_->restartProgress(); }
  /// Whether the last act() turned toward the goal.
  bool turning() const { return turning_; }

 private:
  std::unique_ptr<nav::Policy> inner_;
  double limit_;
  bool aligning_ = true, turning_ = false;
};

struct Navigator::Impl {
  NavigatorConfig cfg;
  nav::ControllerConfig controller;  // the config's, or the model's
  perception::Perception perception;
  // The model inside the controller's stack (nav::buildStack), with the turn toward the goal.
  std::unique_ptr<nav::Policy> stack;
  nav::StackParts parts;
  TurnToGoalPolicy* turn = nullptr;
  bool has_last = false;
  double last_stamp = 0.0, last_odom_stamp = 0.0;
  double blind_since = -1.0;  // stamp of the first of the current run of frames without a finite point; -1: none
  core::Pose2D last_pose;
  Command last_command;
  double steering_goal_x = 0.0, steering_goal_y = 0.0;

  Impl(nav::ModelPolicy p, const NavigatorConfig& c)
      : cfg(c),
        controller(c.controller_from_model ? p.info().controller : c.controller),
        perception(c.camera(), c.pipeline, c.costmap, c.frame_stack) {
    perception::SensingConfig sensing;  // what the stack reads: the costmap, the robot's radius and period
    sensing.robot.body.radius_m = c.robot_radius_m;
    sensing.robot.body.height_m = c.robot_height_m;
    sensing.robot.period_s = c.period_s;
    sensing.costmap = c.costmap;
    try {
      stack = nav::buildStack(std::make_unique<nav::ModelPolicy>(std::move(p)), controller, sensing, nav::DwaConfig{},
                              &parts, [&](std::unique_ptr<nav::Policy> inner) {
                                auto t = std::make_unique<TurnToGoalPolicy>(std::move(inner), c.turn_in_place_rad);
                                turn = t.get();
                                return std::unique_ptr<nav::Policy>(std::move(t));
                              });
    } catch (const nav::Error& e) {
      throw NavigatorError(std::string("navigator: controller: ") + e.what());
    }
  }

  const nav::ModelPolicy& model() const { return *parts.model; }

  void clear() {
    perception.reset();
    stack->reset();
    has_last = false;
    blind_since = -1.0;
    last_command = {};
  }
};

namespace {
nav::ModelPolicy loadPolicy(const std::string& path, const NavigatorConfig& config) {
  config.validate();
  try {
    nav::ModelPolicy p = nav::ModelPolicy::load(path);
    perception::SensingConfig probe;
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

std::string Navigator::modelDescription() const { return impl_->model().qPolicy().network().config().toText(); }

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
    const core::Pose2D pose{odom.x, odom.y, odom.yaw};
    const auto state = perception::observationState(pose, goal.x, goal.y, perception::Velocity{odom.v, odom.omega});
    d.goal_distance_m = std::hypot(goal.x - odom.x, goal.y - odom.y);
    d.goal_bearing_rad = state[1];

    if (m.has_last && !(stamp > m.last_stamp)) {
      if (m.last_stamp - stamp > cfg.max_frame_gap_s) {
        // Not a late frame: the clock was set back (a restarted driver, a replayed bag). The
        // Navigator starts over on the new clock, as after reset(); this frame is ignored.
        const double back = m.last_stamp - stamp;
        m.clear();
        return stop(NavStatus::TimeWentBackwards, "stamp " + num6(stamp) + " s is " + num6(back) +
                                                      " s before the previous frame's: the clock was set back; "
                                                      "started over on it, frame ignored");
      }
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
      const double turned = std::abs(core::wrapAngle(odom.yaw - m.last_pose.yaw_rad));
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
        m.parts.model->reset();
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

    // No point through the filters (a camera nearer than its minimum range to a wall, or
    // failing): the policy drives on the costmap's memory; the note says for how long.
    if (d.points_kept > 0) {
      m.blind_since = -1.0;
    } else {
      if (m.blind_since < 0.0) m.blind_since = stamp;
      note += std::string(note.empty() ? "" : "; ") + "no valid depth point for " + num6(stamp - m.blind_since) +
              " s: driving on the costmap memory";
    }

    if (d.goal_distance_m < cfg.goal_tolerance_m) {
      return stop(NavStatus::GoalReached, "goal reached: " + num6(d.goal_distance_m) + " m < " +
                                              num6(cfg.goal_tolerance_m) + " m");
    }
    const perception::Velocity vel = cfg.velocity_source == NavigatorConfig::VelocitySource::Odometry
                                  ? perception::Velocity{odom.v, odom.omega}
                                  : perception::Velocity{m.last_command.v, m.last_command.omega};
    perception::Observation obs = m.perception.observation(pose, goal.x, goal.y, vel);
    const auto tp = Clock::now();
    if (m.parts.planner) {
      if (goal.x != m.steering_goal_x || goal.y != m.steering_goal_y) m.parts.planner->restartPlan();  // a new goal
      m.steering_goal_x = goal.x, m.steering_goal_y = goal.y;
      m.parts.planner->setHeading(odom.yaw);
    }
    m.stack->sense(m.perception.costmap());
    const int a = m.stack->act(obs);
    d.ms_policy = msSince(tp);
    const nav::Driver who = m.stack->driver();
    auto addNote = [&](const std::string& n) { note += std::string(note.empty() ? "" : "; ") + n; };
    if (who == nav::Driver::Scan) {
      // The start scan (nav::ScanPolicy): the policy, the planner and the recovery start after it.
      d.scanning = true;
      addNote("start scan: turning in place (" + std::to_string(m.parts.scan->scan().doneSteps()) + " of " +
              std::to_string(m.parts.scan->scan().steps()) + " steps)");
    } else {
      if (m.turn->turning()) {
        addNote("goal " + num6(d.goal_bearing_rad * 180.0 / M_PI) + " deg off the heading: turning in place");
      } else if (who == nav::Driver::Fallback) {
        d.recovering = true;
        addNote("no progress toward the goal: the recovery controller drives");
      } else if (who == nav::Driver::Tracker) {
        d.tracking = true;
        addNote("a narrow passage ahead: the path tracker drives");
      }
      const auto& q = m.model().qPolicy().qValues();
      d.q_values.resize(static_cast<std::size_t>(q.rows()));
      for (Eigen::Index i = 0; i < q.rows(); ++i) d.q_values[static_cast<std::size_t>(i)] = q(i, 0);
    }
    d.action = a;
    const perception::Velocity cmd = perception::actionVelocity(a);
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

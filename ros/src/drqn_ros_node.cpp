// drqn_ros_node: drqn::Navigator on ROS 1 topics. One Navigator update per control period,
// driven by the depth camera's clouds, each paired with the odometry closest to its stamp;
// publishes the command on cmd_vel, the costmap as OccupancyGrid and Image, and a status line.
// Topics, parameters and the launch file: ros/README.md.
#include "drqn/nav/deploy/navigator.hpp"
#include "drqn_ros/conversions.hpp"
#include "drqn_ros/sync.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>

#include <cmath>
#include <exception>
#include <iomanip>
#include <memory>
#include <optional>
#include <sstream>
#include <string>

namespace drqn::rosnode {
namespace {

/// The node's parameters (private namespace), with their defaults.
struct NodeParams {
  std::string model;                   ///< ~model: model file (required)
  std::string config;                  ///< ~config: Navigator YAML; empty = the defaults
  std::string controller;              ///< ~controller: none | hybrid | model | FILE.yaml; empty = the config's
  std::string cloud_topic = "camera/depth/points";
  std::string odom_topic = "odom";
  std::string goal_topic = "move_base_simple/goal";
  std::string cmd_vel_topic = "cmd_vel";
  std::string costmap_topic = "~costmap";
  std::string costmap_image_topic = "~costmap_image";
  std::string status_topic = "~status";
  double update_period = -1.0;         ///< s; <= 0: the config's control period
  double period_tolerance = 0.02;      ///< s a cloud may come early and still pass
  double odom_wait = 0.1;              ///< wall s a cloud waits for odometry at/after its stamp
  double stale_after = 0.5;            ///< wall s without a cloud after which a moving robot is stopped; 0: off
  bool costmap_in_odom_frame = true;   ///< OccupancyGrid in the odometry frame (else the base frame)
  std::string base_frame = "base_link";  ///< when the odometry has no child_frame_id

  static NodeParams read(const ros::NodeHandle& pnh) {
    NodeParams p;
    pnh.param("model", p.model, p.model);
    pnh.param("config", p.config, p.config);
    pnh.param("controller", p.controller, p.controller);
    pnh.param("cloud_topic", p.cloud_topic, p.cloud_topic);
    pnh.param("odom_topic", p.odom_topic, p.odom_topic);
    pnh.param("goal_topic", p.goal_topic, p.goal_topic);
    pnh.param("cmd_vel_topic", p.cmd_vel_topic, p.cmd_vel_topic);
    pnh.param("costmap_topic", p.costmap_topic, p.costmap_topic);
    pnh.param("costmap_image_topic", p.costmap_image_topic, p.costmap_image_topic);
    pnh.param("status_topic", p.status_topic, p.status_topic);
    pnh.param("update_period", p.update_period, p.update_period);
    pnh.param("period_tolerance", p.period_tolerance, p.period_tolerance);
    pnh.param("odom_wait", p.odom_wait, p.odom_wait);
    pnh.param("stale_after", p.stale_after, p.stale_after);
    pnh.param("costmap_in_odom_frame", p.costmap_in_odom_frame, p.costmap_in_odom_frame);
    pnh.param("base_frame", p.base_frame, p.base_frame);
    if (p.model.empty()) throw std::runtime_error("parameter ~model (the model file) is not set");
    if (!std::isfinite(p.update_period)) throw std::runtime_error("parameter ~update_period is not finite");
    if (!(p.period_tolerance >= 0.0) || !std::isfinite(p.period_tolerance)) {
      throw std::runtime_error("parameter ~period_tolerance must be >= 0, got " +
                               std::to_string(p.period_tolerance));
    }
    if (!(p.odom_wait >= 0.0) || !std::isfinite(p.odom_wait)) {
      throw std::runtime_error("parameter ~odom_wait must be >= 0, got " + std::to_string(p.odom_wait));
    }
    if (!(p.stale_after >= 0.0) || !std::isfinite(p.stale_after)) {
      throw std::runtime_error("parameter ~stale_after must be >= 0, got " + std::to_string(p.stale_after));
    }
    return p;
  }
};

/// The Navigator's YAML (or the defaults) with ~controller, when set, in place of its controller.
NavigatorConfig loadConfig(const std::string& path, const std::string& controller) {
  NavigatorConfig c = path.empty() ? NavigatorConfig{} : NavigatorConfig::load(path);
  if (controller.empty()) return c;
  c.controller_from_model = controller == "model";
  try {
    if (!c.controller_from_model) c.controller = nav::ControllerConfig::load(controller);
  } catch (const std::exception& e) {
    throw std::runtime_error("parameter ~controller: " + std::string(e.what()));
  }
  c.validate();
  return c;
}

/// A double that reads back exactly (17 significant digits).
std::string num(double v) {
  std::ostringstream os;
  os << std::setprecision(17) << v;
  return os.str();
}

/// A stamp in seconds with nanoseconds.
std::string seconds(double t) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(9) << t;
  return os.str();
}

std::string quoted(const std::string& s) {
  std::ostringstream os;
  os << std::quoted(s);
  return os.str();
}

class NavigatorNode {
 public:
  NavigatorNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params)
      : params_(params),
        navigator_(params.model, loadConfig(params.config, params.controller)),
        gate_(params.update_period > 0.0 ? params.update_period : navigator_.config().period_s,
              params.period_tolerance),
        odometry_(std::max(2.0, 4.0 * navigator_.config().stale_odometry_s)) {
    cmd_pub_ = nh.advertise<geometry_msgs::Twist>(params_.cmd_vel_topic, 10);
    grid_pub_ = resolve(nh, pnh, params_.costmap_topic).advertise<nav_msgs::OccupancyGrid>(
        topicName(params_.costmap_topic), 2);
    image_pub_ = resolve(nh, pnh, params_.costmap_image_topic).advertise<sensor_msgs::Image>(
        topicName(params_.costmap_image_topic), 2);
    status_pub_ = resolve(nh, pnh, params_.status_topic).advertise<std_msgs::String>(
        topicName(params_.status_topic), 20, /*latch=*/true);
    // Clouds: a queue of 2 so that a slow update never works through a backlog of old frames.
    cloud_sub_ = nh.subscribe(params_.cloud_topic, 2, &NavigatorNode::onCloud, this,
                              ros::TransportHints().tcpNoDelay());
    odom_sub_ = nh.subscribe(params_.odom_topic, 50, &NavigatorNode::onOdometry, this,
                             ros::TransportHints().tcpNoDelay());
    goal_sub_ = nh.subscribe(params_.goal_topic, 5, &NavigatorNode::onGoal, this);
    wait_timer_ = nh.createWallTimer(ros::WallDuration(std::max(params_.odom_wait, 1e-3)),
                                     &NavigatorNode::onOdometryWaitOver, this,
                                     /*oneshot=*/true, /*autostart=*/false);
    if (params_.stale_after > 0.0) {
      stale_timer_ = nh.createWallTimer(ros::WallDuration(0.25 * params_.stale_after), &NavigatorNode::onStaleCheck, this);
    }
    const NavigatorConfig& c = navigator_.config();
    ROS_INFO_STREAM("drqn_ros_node: model " << params_.model << ", config "
                    << (params_.config.empty() ? std::string("(defaults)") : params_.config)
                    << (params_.controller.empty() ? std::string() : ", controller " + params_.controller)
                    << "; camera " << c.intrinsics.width << "x" << c.intrinsics.height
                    << ", update period " << gate_.period() << " s; clouds on "
                    << cloud_sub_.getTopic() << ", odometry on " << odom_sub_.getTopic()
                    << ", goal on " << goal_sub_.getTopic() << ", commands on "
                    << cmd_pub_.getTopic());
    status("started", "period=" + std::to_string(gate_.period()));
  }

 private:
  // "~name" topics live in the private namespace; others relative to the node's namespace.
  static ros::NodeHandle& resolve(ros::NodeHandle& nh, ros::NodeHandle& pnh, const std::string& t) {
    return !t.empty() && t[0] == '~' ? pnh : nh;
  }
  static std::string topicName(const std::string& t) {
    return !t.empty() && t[0] == '~' ? t.substr(1) : t;
  }

  void status(const std::string& what, const std::string& fields) {
    std_msgs::String msg;
    msg.data = fields.empty() ? what : what + " " + fields;
    status_pub_.publish(msg);
  }

  void publishStop(const ros::Time& stamp, const std::string& why, const std::string& fields) {
    moving_ = false;
    cmd_pub_.publish(twistFromCommand(Command{}));
    std::ostringstream os;
    os << "stamp=" << seconds(stamp.toSec()) << " v=0 omega=0";
    if (!fields.empty()) os << " " << fields;
    status(why, os.str());
  }

  void onGoal(const geometry_msgs::PoseStampedConstPtr& msg) {
    const Goal g = goalFromMsg(*msg);
    if (!std::isfinite(g.x) || !std::isfinite(g.y)) {
      ROS_ERROR_STREAM("drqn_ros_node: goal (" << g.x << ", " << g.y << ") is not finite; ignored");
      status("goal_rejected", "message=" + quoted("not finite"));
      return;
    }
    const bool same = goal_ && goal_->x == g.x && goal_->y == g.y && goal_frame_ == msg->header.frame_id;
    goal_ = g;
    goal_frame_ = msg->header.frame_id;
    if (!same) {
      // A new goal starts a new episode for the policy: fresh costmap, history and LSTM state.
      navigator_.reset();
      gate_.reset();
      last_stamp_.reset();
    }
    ROS_INFO_STREAM("drqn_ros_node: goal (" << g.x << ", " << g.y << ") in frame '" << goal_frame_
                    << "'" << (same ? " (unchanged)" : ""));
    std::ostringstream os;
    os << "x=" << num(g.x) << " y=" << num(g.y) << " frame=" << quoted(goal_frame_)
       << " new=" << (same ? 0 : 1);
    status("goal_received", os.str());
  }

  void onOdometry(const nav_msgs::OdometryConstPtr& msg) {
    Odometry o;
    try {
      o = odometryFromMsg(*msg);
    } catch (const ConversionError& e) {
      ROS_ERROR_STREAM_THROTTLE(1.0, "drqn_ros_node: odometry ignored: " << e.what());
      return;
    }
    odom_frame_ = msg->header.frame_id;
    base_frame_ = msg->child_frame_id.empty() ? params_.base_frame : msg->child_frame_id;
    odometry_.push(o);
    if (pending_ && o.stamp >= pending_stamp_.toSec()) process();
  }

  void onCloud(const sensor_msgs::PointCloud2ConstPtr& msg) {
    if (!goal_) {
      const ros::WallTime now = ros::WallTime::now();
      if (last_waiting_status_.isZero() || (now - last_waiting_status_).toSec() >= 1.0) {
        status("waiting_for_goal", "");
        last_waiting_status_ = now;
      }
      return;
    }
    last_cloud_wall_ = ros::WallTime::now();
    const ros::Time stamp = msg->header.stamp.isZero() ? ros::Time::now() : msg->header.stamp;
    if (!gate_.accept(stamp.toSec())) return;
    // A cloud still waiting for its odometry goes now, with the odometry there is.
    if (pending_) process();
    pending_ = msg;
    pending_stamp_ = stamp;
    if (!odometry_.empty() && odometry_.newestStamp() >= stamp.toSec()) {
      process();
    } else if (params_.odom_wait <= 0.0) {
      process();
    } else {
      wait_timer_.setPeriod(ros::WallDuration(params_.odom_wait));
      wait_timer_.start();
    }
  }

  void onOdometryWaitOver(const ros::WallTimerEvent&) {
    if (pending_) process();
  }

  // No cloud for ~stale_after wall seconds while the last command moves the robot: the camera
  // (or its driver) stopped; stop the robot once, until a cloud comes again.
  void onStaleCheck(const ros::WallTimerEvent&) {
    if (!moving_ || last_cloud_wall_.isZero()) return;
    const double quiet = (ros::WallTime::now() - last_cloud_wall_).toSec();
    if (quiet < params_.stale_after) return;
    ROS_WARN_STREAM("drqn_ros_node: no cloud on " << cloud_sub_.getTopic() << " for " << quiet << " s: stop");
    moving_ = false;
    publishStop(ros::Time::now(), "no_cloud",
                "message=" + quoted("no cloud for " + std::to_string(quiet) + " s (~stale_after " +
                                    std::to_string(params_.stale_after) + " s)"));
  }

  void process() {
    wait_timer_.stop();
    const sensor_msgs::PointCloud2ConstPtr msg = std::move(pending_);
    pending_.reset();
    const ros::Time stamp = pending_stamp_;
    if (odometry_.empty()) {
      ROS_WARN_STREAM_THROTTLE(1.0, "drqn_ros_node: no odometry on " << odom_sub_.getTopic() << ": stop");
      publishStop(stamp, "no_odometry", "");
      return;
    }
    if (!goal_frame_.empty() && !odom_frame_.empty() && goal_frame_ != odom_frame_) {
      ROS_ERROR_STREAM_THROTTLE(1.0, "drqn_ros_node: goal in frame '" << goal_frame_
                                << "' but odometry in '" << odom_frame_ << "': stop");
      publishStop(stamp, "goal_frame_mismatch",
                  "message=" + quoted("goal frame " + goal_frame_ + ", odometry frame " + odom_frame_));
      return;
    }
    try {
      cloudFromMsg(*msg, cloud_);
    } catch (const ConversionError& e) {
      ROS_ERROR_STREAM_THROTTLE(1.0, "drqn_ros_node: cloud rejected: " << e.what());
      publishStop(stamp, "bad_cloud", "message=" + quoted(e.what()));
      return;
    }
    const Odometry odom = odometry_.closest(stamp.toSec());
    const NavResult result = navigator_.update(cloud_, odom, *goal_, stamp.toSec());
    const NavDiagnostics& d = result.diag;
    if (d.status == NavStatus::TimeWentBackwards && last_stamp_ &&
        *last_stamp_ - stamp.toSec() > navigator_.config().max_frame_gap_s) {
      // The clock restarted (a replayed bag, a restarted simulator): start over on this clock.
      ROS_WARN_STREAM("drqn_ros_node: time jumped back from " << *last_stamp_ << " to "
                      << stamp.toSec() << " s: Navigator reset");
      navigator_.reset();
      gate_.reset();
      odometry_.clear();
      last_stamp_.reset();
    } else if (d.status != NavStatus::TimeWentBackwards) {
      last_stamp_ = stamp.toSec();
    }
    cmd_pub_.publish(twistFromCommand(result.command));
    moving_ = result.command.v != 0.0 || result.command.omega != 0.0;
    if (d.status != NavStatus::Ok && d.status != NavStatus::GoalReached) {
      ROS_WARN_STREAM_THROTTLE(1.0, "drqn_ros_node: " << toString(d.status) << ": " << d.message);
    }
    if (!d.costmap.empty()) publishCostmap(d.costmap, odom, stamp);

    std::ostringstream os;
    os << "stamp=" << seconds(stamp.toSec()) << " v=" << num(result.command.v)
       << " omega=" << num(result.command.omega) << " action=" << d.action
       << " odom_stamp=" << seconds(odom.stamp) << " points_in=" << d.points_in
       << " points_kept=" << d.points_kept << " goal_distance=" << num(d.goal_distance_m)
       << " goal_bearing=" << num(d.goal_bearing_rad) << " dropped_frames=" << d.dropped_frames
       << " ms_total=" << num(d.ms_total) << " message=" << quoted(d.message);
    status(toString(d.status), os.str());
  }

  void publishCostmap(const cv::Mat& costmap, const Odometry& odom, const ros::Time& stamp) {
    try {
      if (grid_pub_.getNumSubscribers() > 0) {
        std_msgs::Header h;
        h.stamp = stamp;
        nav_msgs::OccupancyGrid grid;
        const double res = navigator_.config().costmap.resolution_m;
        if (params_.costmap_in_odom_frame) {
          h.frame_id = odom_frame_;
          costmapToOccupancyGrid(costmap, res, odom.x, odom.y, odom.yaw, h, grid);
        } else {
          h.frame_id = base_frame_;
          costmapToOccupancyGrid(costmap, res, 0.0, 0.0, 0.0, h, grid);
        }
        grid_pub_.publish(grid);
      }
      if (image_pub_.getNumSubscribers() > 0) {
        std_msgs::Header h;
        h.stamp = stamp;
        h.frame_id = base_frame_;
        sensor_msgs::Image image;
        costmapToImage(costmap, h, image);
        image_pub_.publish(image);
      }
    } catch (const ConversionError& e) {
      ROS_ERROR_STREAM_THROTTLE(1.0, "drqn_ros_node: costmap not published: " << e.what());
    }
  }

  NodeParams params_;
  Navigator navigator_;
  UpdateGate gate_;
  OdometryBuffer odometry_;
  std::optional<Goal> goal_;
  std::string goal_frame_;
  std::string odom_frame_;
  std::string base_frame_ = "base_link";
  sensor_msgs::PointCloud2ConstPtr pending_;  ///< a cloud waiting for its odometry
  ros::Time pending_stamp_;                   ///< its stamp (the receipt time for a zero stamp)
  ros::WallTime last_waiting_status_;
  std::optional<double> last_stamp_;
  pcl::PointCloud<pcl::PointXYZ> cloud_;
  ros::Publisher cmd_pub_, grid_pub_, image_pub_, status_pub_;
  ros::Subscriber cloud_sub_, odom_sub_, goal_sub_;
  ros::WallTimer wait_timer_;
  ros::WallTimer stale_timer_;
  ros::WallTime last_cloud_wall_;  // when the last cloud arrived (any, gated or not)
  bool moving_ = false;            // the last command published moves the robot
};

}  // namespace
}  // namespace drqn::rosnode

int main(int argc, char** argv) {
  ros::init(argc, argv, "drqn_navigator");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  std::unique_ptr<drqn::rosnode::NavigatorNode> node;
  try {
    const auto params = drqn::rosnode::NodeParams::read(pnh);
    node = std::make_unique<drqn::rosnode::NavigatorNode>(nh, pnh, params);
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("drqn_ros_node: " << e.what());
    return 1;
  }
  ros::spin();
  return 0;
}

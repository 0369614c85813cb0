/// @file sync.hpp  How drqn_ros_node pairs clouds with odometry and paces the Navigator: the
/// odometry-message conversions, a short odometry history searched by stamp, and the gate that
/// lets one cloud per control period through. Pure logic: no roscore, no node handle.
#pragma once

#include "drqn/nav/deploy/navigator.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <nav_msgs/Odometry.h>

#include <deque>
#include <string>

namespace drqn::rosnode {

/// nav_msgs/Odometry -> drqn::Odometry: pose.pose.position x, y, yaw of pose.pose.orientation
/// (yawFromQuaternion), twist.twist.linear.x as v and twist.twist.angular.z as omega (the twist
/// is in the child frame, the robot's, by the message's definition), stamp = header.stamp in s.
/// Throws ConversionError for an invalid orientation.
Odometry odometryFromMsg(const nav_msgs::Odometry& msg);

/// drqn::Odometry -> nav_msgs/Odometry in `frame_id` (the odometry frame) with child_frame_id
/// (the robot's base frame); z, roll, pitch, covariances and the other twist components zero.
nav_msgs::Odometry odometryToMsg(const Odometry& odom, const std::string& frame_id,
                                 const std::string& child_frame_id);

/// The goal's position (the orientation is not used: the paper's goal is a point).
Goal goalFromMsg(const geometry_msgs::PoseStamped& msg);

/// linear.x = v, angular.z = omega, everything else 0.
geometry_msgs::Twist twistFromCommand(const Command& command);

/// The recent odometry, ordered by stamp, for pairing with clouds.
class OdometryBuffer {
 public:
  /// Keeps the messages of the last `horizon_s` seconds (by stamp, relative to the newest).
  explicit OdometryBuffer(double horizon_s = 2.0) : horizon_s_(horizon_s) {}

  /// Inserts in stamp order (an equal stamp replaces the stored one). A stamp more than
  /// horizon_s older than the newest means the clock restarted (a replayed bag, a restarted
  /// simulator): the history is cleared first.
  void push(const Odometry& odom);
  void clear() { buffer_.clear(); }
  bool empty() const { return buffer_.empty(); }
  std::size_t size() const { return buffer_.size(); }
  /// Stamp of the newest message; call only when not empty.
  double newestStamp() const { return buffer_.back().stamp; }
  /// The message whose stamp is closest to `stamp` (the later one on a tie); call only when
  /// not empty.
  const Odometry& closest(double stamp) const;

 private:
  double horizon_s_;
  std::deque<Odometry> buffer_;
};

/// Paces the Navigator at its control period: a cloud passes when it is the first, when its
/// stamp is at least `period_s - tolerance_s` after the last one that passed, or when its stamp
/// is earlier than that one (so that the Navigator can report the time going backwards).
class UpdateGate {
 public:
  UpdateGate(double period_s, double tolerance_s) : period_s_(period_s), tolerance_s_(tolerance_s) {}
  /// True if a cloud of this stamp should be processed; it then becomes the last one.
  bool accept(double stamp);
  /// Forgets the last stamp (the next cloud passes).
  void reset() { has_last_ = false; }
  double period() const { return period_s_; }

 private:
  double period_s_;
  double tolerance_s_;
  bool has_last_ = false;
  double last_ = 0.0;
};

}  // namespace drqn::rosnode

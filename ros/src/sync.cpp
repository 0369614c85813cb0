#include "drqn_ros/sync.hpp"

#include "drqn_ros/conversions.hpp"

#include <algorithm>
#include <cmath>

namespace drqn::rosnode {

Odometry odometryFromMsg(const nav_msgs::Odometry& msg) {
  Odometry o;
  o.x = msg.pose.pose.position.x;
  o.y = msg.pose.pose.position.y;
  o.yaw = yawFromQuaternion(msg.pose.pose.orientation);
  o.v = msg.twist.twist.linear.x;
  o.omega = msg.twist.twist.angular.z;
  o.stamp = msg.header.stamp.toSec();
  return o;
}

nav_msgs::Odometry odometryToMsg(const Odometry& odom, const std::string& frame_id,
                                 const std::string& child_frame_id) {
  nav_msgs::Odometry msg;
  msg.header.frame_id = frame_id;
  msg.header.stamp = ros::Time(odom.stamp);
  msg.child_frame_id = child_frame_id;
  msg.pose.pose.position.x = odom.x;
  msg.pose.pose.position.y = odom.y;
  msg.pose.pose.orientation = quaternionFromYaw(odom.yaw);
  msg.twist.twist.linear.x = odom.v;
  msg.twist.twist.angular.z = odom.omega;
  return msg;
}

Goal goalFromMsg(const geometry_msgs::PoseStamped& msg) {
  Goal g;
  g.x = msg.pose.position.x;
  g.y = msg.pose.position.y;
  return g;
}

geometry_msgs::Twist twistFromCommand(const Command& command) {
  geometry_msgs::Twist t;
  t.linear.x = command.v;
  t.angular.z = command.omega;
  return t;
}

void OdometryBuffer::push(const Odometry& odom) {
  if (!buffer_.empty() && odom.stamp < buffer_.back().stamp - horizon_s_) buffer_.clear();
  const auto pos = std::lower_bound(buffer_.begin(), buffer_.end(), odom.stamp,
                                    [](const Odometry& o, double t) { return o.stamp < t; });
  if (pos != buffer_.end() && pos->stamp == odom.stamp) {
    *pos = odom;
  } else {
    buffer_.insert(pos, odom);
  }
  const double oldest_kept = buffer_.back().stamp - horizon_s_;
  while (buffer_.size() > 1 && buffer_.front().stamp < oldest_kept) buffer_.pop_front();
}

const Odometry& OdometryBuffer::closest(double stamp) const {
  const auto after = std::lower_bound(buffer_.begin(), buffer_.end(), stamp,
                                      [](const Odometry& o, double t) { return o.stamp < t; });
  if (after == buffer_.begin()) return *after;
  if (after == buffer_.end()) return buffer_.back();
  const auto before = after - 1;
  return (stamp - before->stamp) < (after->stamp - stamp) ? *before : *after;
}

bool UpdateGate::accept(double stamp) {
  if (!has_last_ || stamp < last_ || stamp >= last_ + period_s_ - tolerance_s_) {
    has_last_ = true;
    last_ = stamp;
    return true;
  }
  return false;
}

}  // namespace drqn::rosnode

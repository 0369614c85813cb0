/// @file pose.hpp  The planar pose every module shares.
#pragma once

namespace drqn::core {

/// Planar pose: position in metres, heading in radians (counter-clockwise from the frame's x
/// axis). The robot's in the world (sim) or odometry (costmap, the Navigator) frame.
struct Pose2D {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

}  // namespace drqn::core

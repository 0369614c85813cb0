/// @file perception.cpp  The sensing chain shared by the simulator's Env and drqn::Navigator.
#include "drqn/perception/perception.hpp"

#include <chrono>
#include <cmath>
#include <cstring>

namespace drqn::perception {

using core::Pose2D;

namespace {
double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}
}  // namespace

std::array<float, 4> observationState(const Pose2D& pose, double goal_x_m, double goal_y_m,
                                      const Velocity& velocity) {
  const double dx = goal_x_m - pose.x_m, dy = goal_y_m - pose.y_m;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  const double gx = c * dx + s * dy, gy = -s * dx + c * dy;
  return {static_cast<float>(std::hypot(dx, dy)), static_cast<float>(std::atan2(gy, gx)),
          static_cast<float>(velocity.v_mps), static_cast<float>(velocity.w_radps)};
}

Perception::Perception(const pointcloud::DepthCamera& camera, const pointcloud::PipelineConfig& pipeline,
                       const costmap::CostmapConfig& costmap, int frame_stack)
    : camera_((camera.validate(), camera)), pipeline_((pipeline.validate(), pipeline)), costmap_(costmap) {
  if (frame_stack < 1) throw Error("perception: frame_stack must be >= 1 (value " + std::to_string(frame_stack) + ")");
  frames_.assign(static_cast<std::size_t>(frame_stack), {});
}

void Perception::reset() {
  costmap_.reset();
  restartHistory();
}

void Perception::restartHistory() {
  for (auto& f : frames_) f.clear();
  frame_head_ = -1;
}

void Perception::update(const pointcloud::Cloud& cloud_camera, const Pose2D& pose, double stamp_s) {
  const auto t0 = std::chrono::steady_clock::now();
  pointcloud::transformCloud(cloud_camera, camera_.mount.cameraToRobot(), cloud_robot_);
  pipeline_.run(cloud_robot_, filtered_);
  const auto t1 = std::chrono::steady_clock::now();
  timing_.filter_ms = msSince(t0);
  costmap_.update(filtered_, costmap::Pose2D{pose.x_m, pose.y_m, pose.yaw_rad}, camera_, stamp_s);
  const std::size_t n = static_cast<std::size_t>(costmap_.rows()) * static_cast<std::size_t>(costmap_.cols());
  const std::uint8_t* img = costmap_.data();
  const int k = frameStack();
  if (frame_head_ < 0) {
    for (auto& f : frames_) f.assign(img, img + n);  // reset padding: the first frame repeated
    frame_head_ = 0;
  } else {
    frame_head_ = (frame_head_ + 1) % k;
    frames_[static_cast<std::size_t>(frame_head_)].assign(img, img + n);
  }
  timing_.costmap_ms = msSince(t1);
}

Observation Perception::observation(const Pose2D& pose, double goal_x_m, double goal_y_m,
                                    const Velocity& velocity) const {
  Observation obs;
  obs.state = observationState(pose, goal_x_m, goal_y_m, velocity);
  if (frame_head_ < 0) return obs;
  const std::size_t n = frames_[0].size();
  const int k = frameStack();
  obs.maps.resize(n * frames_.size());
  for (int i = 0; i < k; ++i) {
    const auto& f = frames_[static_cast<std::size_t>((frame_head_ + 1 + i) % k)];  // oldest first
    std::memcpy(obs.maps.data() + static_cast<std::size_t>(i) * n, f.data(), n);
  }
  return obs;
}

}  // namespace drqn::perception

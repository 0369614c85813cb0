/// @file render.hpp  Pictures of scenarios for people: the top view (obstacles coloured by
/// height, start, goal, trajectory arrows, camera frustums) and side-by-side debug frames.
#pragma once

#include "drqn/pointcloud/camera.hpp"
#include "drqn/sim/scenario.hpp"
#include "drqn/sim/types.hpp"

#include <opencv2/core.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace drqn::sim {

/// What the top view shows besides the scenario.
struct TopViewOptions {
  double px_per_m = 60.0;            ///< scale, pixels per metre (10..400)
  std::vector<Pose2D> trajectory;    ///< robot poses, one per step (the first is the start)
  std::vector<int> frustum_steps;    ///< indices into trajectory where the camera frustum is drawn
  /// One flag per step (size trajectory.size() - 1, or empty): step k, from pose k to pose k+1,
  /// is drawn orange instead of purple where its flag is nonzero (e.g. a recovery controller drove).
  std::vector<std::uint8_t> highlight_steps;
  pointcloud::DepthCamera camera;    ///< field of view and range of the drawn frustums
  double time_s = 0.0;               ///< time at which moving obstacles are drawn
  std::string title;                 ///< empty: the scenario's name, family and distance
  bool legend = true;                ///< height colour bar
};

/// Top view, CV_8UC3 BGR, x to the right and y up: the floor light, the walls dark grey,
/// every primitive filled with a colour for its top height (yellow = low steps, green = 0.4 m
/// seats, teal = 0.8 m table tops, dark blue = 1.5 m and higher) and outlined, so legs and feet under table tops stay
/// visible; a 1 m grid; the start as a green dot with a heading tick, the goal as a red dot
/// inside its 0.3 m arrival circle; the trajectory as purple arrows (orange for highlighted
/// steps); camera frustums
/// (horizontal field of view between the valid ranges) as translucent blue wedges.
/// Throws Error on a bad scale, a frustum index outside the trajectory or highlight flags that
/// are not one per step.
cv::Mat renderTopView(const Scenario& scenario, const TopViewOptions& options = {});

/// Places two images side by side on a white background (vertically centred), e.g. the top
/// view and a costmap rendering. Both must be CV_8UC3.
cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right);

/// Writes a PNG atomically (temporary file beside it, then rename). Throws Error naming the
/// path on failure.
void writeImagePng(const std::string& path, const cv::Mat& image);

}  // namespace drqn::sim

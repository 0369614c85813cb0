/// @file render.hpp  Human-readable renderings of the costmap, and atomic PNG output.
#pragma once

#include "drqn/pointcloud/camera.hpp"

#include <opencv2/core.hpp>

#include <string>

namespace drqn::costmap {

class LocalCostmap;

/// Colour rendering (CV_8UC3, BGR) of the map for people, each cell scale x scale pixels,
/// forward up and the robot's left on the left (the image's own orientation): FREE white,
/// UNKNOWN grey, OBSTACLE dark red, FOOTPRINT blue; 1 m grid lines, the camera's field of
/// view within its valid range outlined in green, a white heading arrow, and a 30 px legend
/// strip at the bottom when the image is at least 480 px wide.
/// `scale` in [2, 64]; throws Error otherwise.
cv::Mat renderColor(const LocalCostmap& map, const pointcloud::DepthCamera& camera,
                    int scale = 8);

/// Writes an image as PNG. The file appears only when complete (written to a temporary name
/// beside it, then renamed). Throws Error naming the path on failure.
void writePng(const std::string& path, const cv::Mat& image);

}  // namespace drqn::costmap

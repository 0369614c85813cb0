/// @file recording.hpp  Recorded sensor sequences for drqn::Navigator replays: a folder of
/// camera-frame clouds (PCD) or 16-bit depth images (PNG), a poses/velocities CSV with
/// timestamps, the goal, and optionally the actions a policy took (what `drqn-sim record`
/// writes and `drqn-run` reads; format in docs/deployment.md).
#pragma once

#include "drqn/nav/deploy/navigator.hpp"

#include <optional>
#include <string>
#include <vector>

namespace drqn {

/// One row of poses.csv: a frame file and the odometry that goes with it.
struct RecordedFrame {
  int index = 0;        ///< `frame` column, or the row number from 0
  double stamp = 0.0;   ///< when the frame was taken, s
  std::string file;     ///< frame file, relative to the recording folder
  Odometry odom;        ///< odom.stamp from `odom_stamp_s`, or `stamp_s` when absent
};

/// A recording folder, read.
struct Recording {
  std::string dir;
  std::vector<RecordedFrame> frames;
  /// Recorded actions by frame index (−1 where none): from actions.csv when present.
  std::vector<int> actions;
  std::optional<Goal> goal;          ///< from recording.yaml
  double period_s = 0.2;             ///< from recording.yaml (the control period)
  std::string navigator_config;      ///< path of the Navigator YAML (recording.yaml `navigator`), empty if none
  std::string scenario_file;         ///< path of a scenario YAML (simulated recordings), empty if none
  std::string outcome;               ///< recording.yaml `outcome` (simulated recordings), empty if none
};

/// Parses poses.csv text: a header naming the columns (any order) stamp_s, x_m, y_m, yaw_rad,
/// file (required) and frame, odom_stamp_s, v_mps, w_radps (optional, velocities default to 0),
/// then one row per frame. Throws NavigatorError naming `name`, the line and the column for an
/// unknown or missing column, a wrong field count, or a field that is not a finite number
/// (`frame` must be a non-negative integer, `file` non-empty).
std::vector<RecordedFrame> parsePosesCsv(const std::string& text, const std::string& name);

/// Parses actions.csv text: columns frame, action (required) and stamp_s, v_mps, w_radps
/// (ignored). Returns the actions by frame index, −1 for frames without one. Throws
/// NavigatorError naming `name` and the line for a bad row, an action outside [0, 27] or a
/// frame listed twice.
std::vector<int> parseActionsCsv(const std::string& text, const std::string& name);

/// Reads DIR/poses.csv, DIR/recording.yaml (optional: keys format, frames, goal {x, y},
/// period, frame_count, steps, outcome, policy, scenario, navigator, noise_seed) and
/// DIR/actions.csv (optional). Throws NavigatorError naming the file.
Recording loadRecording(const std::string& dir);

/// Reads one frame's cloud in the camera's optical frame: a .pcd file (any PCD encoding) as
/// it is, a .png 16-bit depth image through depthImageToCloud with `config`'s intrinsics.
/// Throws NavigatorError naming the file.
void loadFrameCloud(const Recording& recording, const RecordedFrame& frame, const NavigatorConfig& config,
                    pcl::PointCloud<pcl::PointXYZ>& out);

}  // namespace drqn

/// @file frame_stack.hpp  FrameStack: the last N costmap images (3 for the network input).
#pragma once

#include <opencv2/core.hpp>

#include <deque>

namespace drqn::costmap {

class LocalCostmap;

/// History of the last depth() costmap images, oldest first. Before depth() frames have been
/// pushed, the missing older frames repeat the oldest pushed one (the usual reset padding of
/// frame-stacking agents).
class FrameStack {
 public:
  /// `depth` >= 1 frames (3 by default); throws Error otherwise.
  explicit FrameStack(int depth = 3);

  /// Drops every frame.
  void clear();
  /// Pushes a copy of the map's current image.
  void push(const LocalCostmap& map);
  /// Pushes a copy of a CV_8UC1 image; all frames must have the same size (throws Error).
  void push(const cv::Mat& image);

  int depth() const { return depth_; }
  /// Frames pushed so far, at most depth().
  int size() const { return static_cast<int>(frames_.size()); }
  bool empty() const { return frames_.empty(); }
  /// Frame i of the padded stack, 0 = oldest, depth()-1 = newest; throws Error if empty or
  /// i is out of range.
  const cv::Mat& frame(int i) const;
  /// Writes depth()*rows*cols floats: frame-major (oldest first), each frame row-major,
  /// value/255. Throws Error if empty. `out` must hold depth()*rows*cols floats.
  void toTensor(float* out) const;

 private:
  int depth_;
  std::deque<cv::Mat> frames_;
};

}  // namespace drqn::costmap

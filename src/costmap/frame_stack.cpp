#include "drqn/costmap/frame_stack.hpp"

#include "drqn/costmap/costmap.hpp"

#include <string>

namespace drqn::costmap {

FrameStack::FrameStack(int depth) : depth_(depth) {
  if (depth < 1) throw Error("frame stack: depth " + std::to_string(depth) + " must be >= 1");
}

void FrameStack::clear() { frames_.clear(); }

void FrameStack::push(const LocalCostmap& map) { push(map.image()); }

void FrameStack::push(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC1)
    throw Error("frame stack: expected a non-empty CV_8UC1 image");
  if (!frames_.empty() && image.size() != frames_.back().size()) {
    throw Error("frame stack: image of " + std::to_string(image.rows) + "x" +
                std::to_string(image.cols) + " does not match the stack's " +
                std::to_string(frames_.back().rows) + "x" + std::to_string(frames_.back().cols));
  }
  frames_.push_back(image.clone());
  while (static_cast<int>(frames_.size()) > depth_) frames_.pop_front();
}

const cv::Mat& FrameStack::frame(int i) const {
  if (frames_.empty()) throw Error("frame stack: no frame pushed yet");
  if (i < 0 || i >= depth_)
    throw Error("frame stack: frame " + std::to_string(i) + " outside [0, " +
                std::to_string(depth_) + ")");
  const int missing = depth_ - static_cast<int>(frames_.size());
  return frames_[static_cast<std::size_t>(i < missing ? 0 : i - missing)];
}

void FrameStack::toTensor(float* out) const {
  if (frames_.empty()) throw Error("frame stack: no frame pushed yet");
  for (int f = 0; f < depth_; ++f) {
    const cv::Mat& img = frame(f);
    for (int r = 0; r < img.rows; ++r) {
      const std::uint8_t* row = img.ptr<std::uint8_t>(r);
      for (int c = 0; c < img.cols; ++c) *out++ = static_cast<float>(row[c]) / 255.0f;
    }
  }
}

}  // namespace drqn::costmap

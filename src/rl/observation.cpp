/// @file Frame validation and history.
#include "drqn/rl/observation.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

namespace drqn::rl {

void checkFrame(const Frame& f, int height, int width, int state_dim) {
  const std::size_t want = static_cast<std::size_t>(height) * width;
  if (!f.map) throw ObservationError("observation: map pointer is null");
  if (f.map_size != want)
    throw ObservationError("observation: map has " + std::to_string(f.map_size) + " bytes, expected " +
                           std::to_string(want) + " (" + std::to_string(height) + "x" + std::to_string(width) + ")");
  if (f.state_size != static_cast<std::size_t>(state_dim))
    throw ObservationError("observation: state has " + std::to_string(f.state_size) + " values, expected " +
                           std::to_string(state_dim));
  if (state_dim > 0 && !f.state) throw ObservationError("observation: state pointer is null");
  for (int i = 0; i < state_dim; ++i)
    if (!std::isfinite(f.state[i]))
      throw ObservationError("observation: state[" + std::to_string(i) + "] is not finite (" +
                             std::to_string(f.state[i]) + ")");
}

FrameHistory::FrameHistory(int frames, int height, int width, int state_dim)
    : n_(frames), h_(height), w_(width), sd_(state_dim) {
  if (frames < 1 || height < 1 || width < 1 || state_dim < 0)
    throw ConfigError("FrameHistory: invalid sizes");
  maps_.assign(static_cast<std::size_t>(frames) * height * width, 0);
  states_.assign(static_cast<std::size_t>(frames) * std::max(state_dim, 0), 0.0f);
}

void FrameHistory::write(int slot, const Frame& f) {
  const std::size_t hw = static_cast<std::size_t>(h_) * w_;
  std::memcpy(maps_.data() + slot * hw, f.map, hw);
  if (sd_ > 0) std::memcpy(states_.data() + static_cast<std::size_t>(slot) * sd_, f.state, sizeof(float) * sd_);
}

void FrameHistory::reset(const Frame& first) {
  checkFrame(first, h_, w_, sd_);
  for (int i = 0; i < n_; ++i) write(i, first);
  head_ = 0;
}

void FrameHistory::push(const Frame& f) {
  checkFrame(f, h_, w_, sd_);
  write(head_, f);  // overwrite the oldest; it becomes the newest
  head_ = (head_ + 1) % n_;
}

const std::uint8_t* FrameHistory::map(int i) const {
  return maps_.data() + static_cast<std::size_t>((head_ + i) % n_) * h_ * w_;
}

const float* FrameHistory::state(int i) const {
  return states_.data() + static_cast<std::size_t>((head_ + i) % n_) * sd_;
}

}  // namespace drqn::rl

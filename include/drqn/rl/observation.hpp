/// @file Per-step observations as the environment hands them over, and the frame history that
/// turns them into network inputs.
#pragma once

#include "drqn/rl/network.hpp"
#include "drqn/rl/tensor.hpp"

#include <cstdint>
#include <vector>

namespace drqn::rl {

/// One step's observation, borrowed (the pointers must stay valid for the call only).
/// map: the newest costmap image, H·W uint8, row-major (row 0 = 3 m ahead, column 0 = 3 m to
/// the left), values 0 free / 64 footprint / 128 unknown / 255 obstacle (any 0–255 accepted);
/// state: [goal distance m, goal bearing rad, v m/s, ω rad/s] (state_dim floats).
/// An environment that hands out the last K maps passes the last (newest) of them here.
struct Frame {
  const std::uint8_t* map = nullptr;
  std::size_t map_size = 0;  ///< number of bytes at `map`, must be H·W
  const float* state = nullptr;
  std::size_t state_size = 0;  ///< number of floats at `state`, must be state_dim
};

/// Throws ObservationError when the frame does not have H·W map bytes and state_dim finite
/// state values (message names the offending size or value).
void checkFrame(const Frame& f, int height, int width, int state_dim);

/// The last N frames of the current episode (N = NetworkConfig::historyFrames()). At the start
/// of an episode every slot holds the first frame (the same padding replay windows use), so a
/// window never reaches into another episode. Fixed storage: push() does not allocate.
class FrameHistory {
 public:
  FrameHistory(int frames, int height, int width, int state_dim);
  /// Starts an episode: all N slots become `first`. Throws ObservationError for a bad frame.
  void reset(const Frame& first);
  /// Appends the newest frame, dropping the oldest. Throws ObservationError for a bad frame.
  void push(const Frame& f);
  int frames() const { return n_; }
  /// Map of slot i, 0 = oldest, N−1 = newest.
  const std::uint8_t* map(int i) const;
  /// State of slot i, 0 = oldest, N−1 = newest.
  const float* state(int i) const;

 private:
  int n_, h_, w_, sd_;
  int head_ = 0;  // slot of the oldest frame
  std::vector<std::uint8_t> maps_;
  std::vector<float> states_;
  void write(int slot, const Frame& f);
};

/// Fills sample b of a network input (ws.maps, ws.states sized for T steps and `batch`) from
/// T + C − 1 consecutive frames: frame(j) gives map/state of frame j, 0 = oldest. Step s uses
/// maps of frames s … s+C−1 as channels (oldest first) and the state of frame s+C−1.
template <typename S, typename MapFn, typename StateFn>
void fillSample(const NetworkConfig& cfg, int steps, int batch, int b, MapFn&& map_of, StateFn&& state_of,
                Workspace<S>& ws) {
  const int C = cfg.frames_per_step;
  const std::uint8_t* frames[16];
  for (int s = 0; s < steps; ++s) {
    const Eigen::Index col = static_cast<Eigen::Index>(s) * batch + b;
    for (int k = 0; k < C; ++k) frames[k] = map_of(s + k);
    encodeMaps<S>(frames, C, cfg.map_height, cfg.map_width, ws.maps, col);
    const float* st = state_of(s + C - 1);
    for (int d = 0; d < cfg.state_dim; ++d) ws.states(d, col) = static_cast<S>(st[d]);
  }
}

}  // namespace drqn::rl

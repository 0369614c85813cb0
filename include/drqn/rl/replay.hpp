/// @file Episode replay for recurrent agents: compact uint8 frames, windows of consecutive steps
/// that never cross an episode boundary, optional stored LSTM state for R2D2-style burn-in.
#pragma once

#include "drqn/rl/observation.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/rl/tensor.hpp"

#include <cstdint>
#include <vector>

namespace drqn::rl {

struct ReplayConfig {
  std::size_t capacity = 200000;  ///< frames (≈ steps) kept; the oldest are overwritten
  /// Recency: a share recent_share of the draws comes from the newest `recent` frames, the rest
  /// from all stored ones, so that a large replay keeps old states without their crowding the
  /// batch. recent_share 0: every draw uniform over the stored frames.
  std::size_t recent = 0;
  double recent_share = 0.0;
  int map_height = 60;
  int map_width = 60;
  int state_dim = 4;
  int history = 3;     ///< frames one sample needs, NetworkConfig::historyFrames()
  int burn_in = 0;     ///< extra frames before the window (R2D2 burn-in)
  int lstm_hidden = 0; ///< > 0: store the LSTM state (h, c) before each frame (R2D2 stored state)
  /// > 0: store this many per-action margins (bytes, 255 = the full margin) with each transition,
  /// the teacher's cost of each action beside its label (all 255 when none is given)
  int teacher_margins = 0;
  std::uint64_t seed = 0;
};

/// A sampled transition: frame g (global index) → g + steps with the first action, the
/// discounted sum of the `steps` rewards and the flag (steps = 1: the one-step transition).
struct TransitionRef {
  std::uint64_t index = 0;
  int action = 0;
  float reward = 0;
  bool terminal = false;  ///< episode ended in a terminal state (no bootstrap); timeouts are not
  int steps = 1;          ///< frames from g to the bootstrap frame (≤ n; fewer at an episode's end)
  int teacher = -1;       ///< the teacher's action at frame g (DQfD label), −1 when unlabelled
};

/// Ring buffer of frames. Each frame holds its map (uint8), state, the transition taken from it
/// (action, reward, terminal, and the teacher's action when a teacher labelled it) once the next
/// frame arrives, and the global index of its episode's
/// first frame. A window for transition g uses frames g−history+1 … g (and g−history+2 … g+1 for
/// the next state), indices below the episode's first frame clamped to it (the first frame
/// repeated, as FrameHistory does at the start of an episode), so a window never crosses an
/// episode boundary. Transitions whose frames were partly evicted are never sampled.
class SequenceReplay {
 public:
  /// Allocates the whole capacity up front (memoryBytes() is then exact).
  explicit SequenceReplay(const ReplayConfig& config);
  const ReplayConfig& config() const { return config_; }

  /// Starts an episode with its first frame; h/c: LSTM state before it (lstm_hidden floats
  /// each) when the config stores states, else null. Throws ObservationError for a bad frame.
  void beginEpisode(const Frame& first, const float* h = nullptr, const float* c = nullptr);
  /// Records the transition from the latest frame (action, reward, terminal) and the frame it
  /// led to; teacher: the teacher's action at the latest frame (a demonstration label, −1 for
  /// none, else 0 … 127). Throws Error when no episode was begun or the last one ended
  /// terminal, or for a teacher action out of range.
  /// margins: teacher_margins bytes for the transition (copied), or null for all 255.
  void append(int action, float reward, bool terminal, const Frame& next, const float* h = nullptr,
              const float* c = nullptr, int teacher = -1, const std::uint8_t* margins = nullptr);

  /// Frames currently stored.
  std::size_t size() const { return size_; }
  /// Total frames ever stored (the next frame's global index).
  std::uint64_t totalFrames() const { return next_; }
  /// True when transition g can be sampled (recorded, all its window frames still stored).
  bool valid(std::uint64_t g) const;
  /// Bytes held by the buffers (maps, states, transitions with teacher labels, stored LSTM states).
  std::size_t memoryBytes() const;

  /// Draws `batch` valid transitions uniformly with replacement (with recent_share, each from
  /// the newest `recent` frames with that probability, else from all), with the replay's own seeded
  /// generator (deterministic per seed and call sequence), each with the teacher's action at
  /// its first frame (TransitionRef::teacher). Throws Error when none is valid.
  /// n_step > 1: each becomes the n-step transition g → g + n (rewards summed with
  /// discount `gamma`), cut short at a terminal transition or at the last recorded frame of
  /// its episode (a timeout's last frame, or the running episode's newest).
  void sample(std::size_t batch, std::vector<TransitionRef>& out, int n_step = 1, double gamma = 1.0);

  /// Global index of frame j (0 = oldest) of the window of `frames` frames ending at frame g,
  /// clamped to g's episode start.
  std::uint64_t windowFrame(std::uint64_t g, int frames, int j) const;
  std::uint64_t episodeStart(std::uint64_t g) const;
  const std::uint8_t* map(std::uint64_t g) const;
  const float* state(std::uint64_t g) const;
  /// Stored LSTM state before frame g (lstm_hidden floats), or null when states are not stored.
  const float* storedH(std::uint64_t g) const;
  const float* storedC(std::uint64_t g) const;

  /// Teacher's action recorded with transition g (−1: none).
  int teacher(std::uint64_t g) const { return teachers_[slot(g)]; }
  /// The teacher's per-action margins recorded with transition g (teacher_margins bytes), or
  /// null when the config stores none.
  const std::uint8_t* teacherMargins(std::uint64_t g) const {
    return config_.teacher_margins > 0 ? margins_.data() + slot(g) * static_cast<std::size_t>(config_.teacher_margins)
                                       : nullptr;
  }

  /// Appends the stored frames and counters (for checkpoints) as tensors named "replay.*"; the
  /// large ones view this replay's buffers (TensorRecord::view): write them before it changes.
  void save(std::vector<TensorRecord>& out) const;
  /// Restores save(); throws FormatError when the tensors do not fit this config. A checkpoint
  /// written before teacher labels existed (no "replay.teachers") loads with every label −1, one
  /// without "replay.margins" with every margin 255.
  void load(const Container& c);

 private:
  std::size_t slot(std::uint64_t g) const { return static_cast<std::size_t>(g % config_.capacity); }
  void push(const Frame& f, const float* h, const float* c, std::uint64_t episode_start);
  ReplayConfig config_;
  std::size_t hw_;
  std::vector<std::uint8_t> maps_;
  std::vector<float> states_, rnn_;
  std::vector<std::int32_t> actions_;
  std::vector<std::int8_t> teachers_;  // teacher's action per transition, −1: none
  std::vector<std::uint8_t> margins_;  // teacher_margins bytes per transition
  std::vector<float> rewards_;
  std::vector<std::uint8_t> flags_;  // bit 0: transition recorded, bit 1: terminal
  std::vector<std::uint64_t> starts_;
  std::uint64_t next_ = 0;
  std::size_t size_ = 0;
  bool open_ = false;  // an episode is running and may be appended to
  std::uint64_t current_start_ = 0;
  Rng rng_;
};

}  // namespace drqn::rl

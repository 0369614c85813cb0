/// @file PPO actor-critic agent (the 3-frame PPO baseline): categorical policy over the actions,
/// GAE(λ) advantages, clipped surrogate, value loss, entropy bonus, minibatch epochs.
#pragma once

#include "drqn/rl/network.hpp"
#include "drqn/rl/optim.hpp"
#include "drqn/rl/policy.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace drqn::rl {

struct PpoConfig {
  NetworkConfig network = ppoConfig(3);
  OptimizerConfig optimizer{OptimizerKind::Adam, 3e-4};
  double gamma = 0.97;
  double lambda = 0.95;        ///< GAE λ
  double clip = 0.2;           ///< ε of the clipped ratio
  double value_coef = 0.5;
  double entropy_coef = 0.01;
  int horizon = 2048;          ///< steps per rollout
  int epochs = 4;
  int minibatch = 256;
  double grad_clip = 0.5;      ///< 0 disables
  bool normalize_advantages = true;
  std::uint64_t seed = 0;
  void validate() const;
};

struct PpoStats {
  double policy_loss = 0, value_loss = 0, entropy = 0, approx_kl = 0, clip_fraction = 0;
};

/// PPO objective on a minibatch of B samples and its gradient:
///   L = mean_b[ −min(r_b·Â_b, clip(r_b, 1−ε, 1+ε)·Â_b) + c_v·(V_b − R_b)² − c_e·H(π_b) ],
/// r_b = π(a_b)/π_old(a_b). logits (A, B), value (1, B); actions, old_logp, adv, returns (B).
/// Writes dlogits (A, B), dvalue (1, B); adds diagnostics to `stats` (summed, not averaged).
template <typename S>
S ppoLoss(const Matrix<S>& logits, const Matrix<S>& value, const std::vector<int>& actions,
          const Vector<S>& old_logp, const Vector<S>& adv, const Vector<S>& returns, double clip,
          double value_coef, double entropy_coef, Matrix<S>& dlogits, Matrix<S>& dvalue, PpoStats* stats = nullptr);

/// Loop: beginEpisode(f0); a = act(); …; observe(a, r, terminal, f1); when rolloutFull(): update().
/// A caller that steps several environments acts itself (an ActionSelector per environment on
/// network()) and hands the steps over with record() instead.
class PpoAgent {
 public:
  /// One step of the rollout.
  struct Step {
    int action;
    float logp, value, reward;  ///< log π_old(action), V(s), reward
    bool terminal, episode_end;
    /// Value of the next observation when the episode (or the recorded segment) ended without a
    /// terminal state: a timeout, or the end of a rollout inside an episode.
    float bootstrap;
  };

  explicit PpoAgent(const PpoConfig& config);
  const PpoConfig& config() const { return config_; }
  void beginEpisode(const Frame& first);
  /// Samples an action from the policy (explore = false: the most probable action, nothing
  /// recorded). Throws Error when the rollout is full (call update()).
  int act(bool explore = true);
  /// Records reward and terminal flag of the last sampled action and pushes the next frame.
  void observe(int action, float reward, bool terminal, const Frame& next);
  bool rolloutFull() const { return static_cast<int>(steps_.size()) >= config_.horizon; }
  int rolloutSize() const { return static_cast<int>(steps_.size()); }
  /// Appends a step acted by the caller. maps: historyFrames() H·W images, oldest first (the
  /// policy's input at that step); state: the state_dim floats of the newest frame. The steps of
  /// one environment go in consecutively, in time order, and the last step of each such segment
  /// has episode_end set: terminal (success, collision), or bootstrap = V(next observation).
  /// Throws Error while an episode of act() is running, when the rollout is full, or for an
  /// action out of range or a non-finite value.
  void record(const std::uint8_t* maps, const float* state, const Step& step);
  /// Number of update() calls.
  std::int64_t updates() const { return updates_; }
  /// GAE on the rollout, then `epochs` passes of shuffled minibatches; clears the rollout.
  PpoStats update();
  const Network<float>& network() const { return net_; }
  /// Policy probabilities (A, 1) of the last act().
  const Vector<float>& lastProbabilities() const { return probs_; }
  void saveModel(const std::string& path) const;
  /// Writes the network, the optimizer state, the generator and the update count (a checkpoint
  /// file, docs/model-format.md). Only between rollouts: throws Error when steps are recorded.
  void saveCheckpoint(const std::string& path) const;
  /// Restores saveCheckpoint() into an agent built with the same config; throws FormatError
  /// naming the file when it does not fit (other architecture, not a PPO checkpoint).
  void loadCheckpoint(const std::string& path);

 private:
  void finishEpisodeBootstrap();
  PpoConfig config_;
  Network<float> net_;
  Optimizer opt_;
  ActionSelector sel_;
  Rng rng_;
  std::vector<Step> steps_;
  std::vector<std::uint8_t> maps_;  // per step: historyFrames() maps (the policy's input)
  std::vector<float> states_;       // per step: state of the newest frame
  Vector<float> probs_;
  bool running_ = false, awaiting_observe_ = false;
  std::int64_t updates_ = 0;
  Workspace<float> ws_;
};

}  // namespace drqn::rl

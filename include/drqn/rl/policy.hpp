/// @file Batch-1 action selection: a frame history, a preallocated workspace, greedy / ε-greedy
/// choice. After the first call of an episode nothing is allocated per step.
#pragma once

#include "drqn/rl/network.hpp"
#include "drqn/rl/observation.hpp"

namespace drqn::rl {

/// Evaluates a network on the current frame history at batch 1.
/// Window mode (the paper): every step sees the last T frames with a zero initial LSTM state;
/// for an LSTM network this is computed incrementally (Network::windowStep), the same values
/// for a third of the weight traffic.
/// Carry mode (R2D2 acting, LSTM networks only): every step sees only the newest frame and the
/// LSTM state carried over from the previous step of the episode.
class ActionSelector {
 public:
  ActionSelector(const NetworkConfig& config, bool carry_state);
  /// Starts an episode with its first frame (carried state zeroed). Throws ObservationError.
  void reset(const Frame& first);
  /// Appends the next frame. In carry mode, advances the carried state to the one after the
  /// previous frame (evaluated by evaluate(); evaluated now if it was not). Throws ObservationError.
  void push(const Frame& next, const Network<float>& net);
  /// Network output for the newest frame: (A, 1) Q-values or logits; value() holds the critic's /
  /// dueling value. Does not allocate once warm.
  const Matrix<float>& evaluate(const Network<float>& net);
  /// The critic (actor-critic) or dueling value of the last evaluate().
  float value() const {
    const Matrix<float>& v = incremental_ ? wst_.ws.value : ws_.value;
    return v.size() ? v(0, 0) : 0.0f;
  }
  /// Output of the last evaluate() (A, 1).
  const Matrix<float>& output() const { return incremental_ ? wst_.ws.out : ws_.out; }
  /// argmax of evaluate() (lowest index on ties).
  int greedy(const Network<float>& net);
  /// Carry mode: LSTM state before the newest frame (lstm_hidden, 1); zeros in window mode.
  const Matrix<float>& stateH() const { return h_; }
  const Matrix<float>& stateC() const { return c_; }
  /// Carry mode: restores the LSTM state before the newest frame (stateH()/stateC() saved by a
  /// checkpoint after a push()); the next evaluate() starts from it. Throws ShapeError for
  /// another size, ConfigError in window mode.
  void setCarriedState(const Matrix<float>& h, const Matrix<float>& c);
  bool carryState() const { return carry_; }
  /// Forget cached per-frame LSTM states (call after the network's weights changed); the
  /// next evaluate() recomputes them from the history.
  void invalidate() { primed_ = false; }
  const FrameHistory& history() const { return hist_; }

 private:
  NetworkConfig cfg_;
  bool carry_;
  FrameHistory hist_;
  Workspace<float> ws_;
  Matrix<float> h_, c_, h_next_, c_next_;
  bool evaluated_ = false;
  // window mode with an LSTM: incremental evaluation (Network::windowStep)
  bool incremental_ = false, primed_ = false;
  WindowState<float> wst_;
  void prime(const Network<float>& net);
  void fillStep(int first_frame);
};

/// A trained network that picks greedy actions (what drqn-eval runs): the argmax of the
/// Q-values, or for an actor-critic (PPO) the argmax of the policy logits, its most probable
/// action. Owns its network.
class QPolicy {
 public:
  /// carry_state: see ActionSelector (use what the network was trained with).
  explicit QPolicy(Network<float> net, bool carry_state = false);
  /// Call at the start of an episode; the next act() fills the history with its frame.
  void reset() { started_ = false; }
  /// Pushes the frame and returns the greedy action index a = 7·i_v + i_ω. Throws
  /// ObservationError for a wrong-size frame.
  int act(const Frame& f);
  /// Q-values (A, 1) of the last act() (policy logits for an actor-critic).
  const Matrix<float>& qValues() const { return q_; }
  const Network<float>& network() const { return net_; }

 private:
  Network<float> net_;
  ActionSelector sel_;
  Matrix<float> q_;
  bool started_ = false;
};

}  // namespace drqn::rl

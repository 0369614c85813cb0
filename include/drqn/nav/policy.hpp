/// @file policy.hpp  Driving policies over the simulator's observations: a trained Q-network,
/// the straight-to-goal heuristic (how hard is a scenario?) and scripted action lists.
#pragma once

#include "drqn/rl/network.hpp"
#include "drqn/rl/policy.hpp"
#include "drqn/sim/env.hpp"

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace drqn::nav {

/// Thrown for bad input: a model that does not fit the environment, a bad action list.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// One action a = 7·i_v + i_ω per observation. Stateful within an episode (reset() starts one);
/// clone() gives an independent copy for another thread.
class Policy {
 public:
  virtual ~Policy() = default;
  virtual void reset() = 0;
  virtual int act(const sim::Observation& observation) = 0;
  virtual std::unique_ptr<Policy> clone() const = 0;
  virtual std::string name() const = 0;
};

/// Turns toward the goal and drives: ω is the goal bearing per second rounded to the nearest
/// action value (at most ±0.9 rad/s); v = 0.6 m/s within 20° of the goal direction, 0.2 m/s
/// within 45°, else 0 (turn in place). Blind to obstacles: a measure of scenario difficulty.
class GreedyGoalPolicy : public Policy {
 public:
  void reset() override {}
  int act(const sim::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override { return std::make_unique<GreedyGoalPolicy>(*this); }
  std::string name() const override { return "greedy"; }
};

/// Plays a fixed list of actions, then repeats the last one.
class ScriptedPolicy : public Policy {
 public:
  /// Throws Error for an empty list or an action outside [0, 27].
  explicit ScriptedPolicy(std::vector<int> actions);
  void reset() override { next_ = 0; }
  int act(const sim::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override { return std::make_unique<ScriptedPolicy>(*this); }
  std::string name() const override { return "scripted"; }

 private:
  std::vector<int> actions_;
  std::size_t next_ = 0;
};

/// Greedy actions of a trained Q-network (DRQN, 3-frame or 1-frame DQN) on the newest costmap
/// of each observation and the goal/velocity state; the network keeps its own frame history.
class ModelPolicy : public Policy {
 public:
  /// carry_state: the R2D2 acting mode, for networks trained with stored states.
  explicit ModelPolicy(rl::Network<float> network, bool carry_state = false);
  /// Reads a model file (docs/model-format.md); throws rl's FormatError naming the file.
  static ModelPolicy load(const std::string& path);

  /// Throws Error unless the network reads maps of the environment's costmap size, a 4-value
  /// state and 28 actions.
  void checkCompatible(const sim::EnvConfig& env) const;

  void reset() override { policy_.reset(); }
  int act(const sim::Observation& observation) override;
  std::unique_ptr<Policy> clone() const override;
  std::string name() const override { return "model"; }
  const rl::QPolicy& qPolicy() const { return policy_; }

 private:
  rl::QPolicy policy_;
  bool carry_state_;
};

/// The rl view of the newest map of an observation (borrowed pointers into it).
rl::Frame newestFrame(const sim::Observation& observation, int map_rows, int map_cols);

}  // namespace drqn::nav

#include "drqn/nav/policy.hpp"

#include "drqn/rl/serialize.hpp"
#include "drqn/sim/robot.hpp"

#include <algorithm>
#include <cmath>

namespace drqn::nav {

int GreedyGoalPolicy::act(const sim::Observation& observation) {
  constexpr double kPi = 3.14159265358979323846;
  const double bearing = observation.state[1];
  int iw = 0;
  double best = 1e9;
  for (std::size_t i = 0; i < sim::kAngularVelocities.size(); ++i) {
    const double err = std::fabs(sim::kAngularVelocities[i] - std::clamp(bearing, -0.9, 0.9));
    if (err < best) best = err, iw = static_cast<int>(i);
  }
  const double off = std::fabs(bearing);
  const int iv = off < 20.0 * kPi / 180.0 ? 3 : off < 45.0 * kPi / 180.0 ? 1 : 0;
  return 7 * iv + iw;
}

ScriptedPolicy::ScriptedPolicy(std::vector<int> actions) : actions_(std::move(actions)) {
  if (actions_.empty()) throw Error("scripted policy: the action list is empty");
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    if (actions_[i] < 0 || actions_[i] >= sim::kNumActions) {
      throw Error("scripted policy: action " + std::to_string(i) + " is " +
                  std::to_string(actions_[i]) + ", not in [0, 27]");
    }
  }
}

int ScriptedPolicy::act(const sim::Observation&) {
  const int a = actions_[std::min(next_, actions_.size() - 1)];
  ++next_;
  return a;
}

rl::Frame newestFrame(const sim::Observation& observation, int map_rows, int map_cols) {
  const std::size_t hw = static_cast<std::size_t>(map_rows) * map_cols;
  if (hw == 0 || observation.maps.size() < hw || observation.maps.size() % hw != 0) {
    throw Error("observation: " + std::to_string(observation.maps.size()) +
                " map bytes is not a stack of " + std::to_string(map_rows) + "x" +
                std::to_string(map_cols) + " images");
  }
  rl::Frame f;
  f.map = observation.maps.data() + (observation.maps.size() - hw);
  f.map_size = hw;
  f.state = observation.state.data();
  f.state_size = observation.state.size();
  return f;
}

ModelPolicy::ModelPolicy(rl::Network<float> network, bool carry_state)
    : policy_(std::move(network), carry_state), carry_state_(carry_state) {}

ModelPolicy ModelPolicy::load(const std::string& path) {
  return ModelPolicy(rl::loadModel(path), false);
}

void ModelPolicy::checkCompatible(const sim::EnvConfig& env) const {
  const auto& c = policy_.network().config();
  const costmap::LocalCostmap probe(env.costmap);
  if (c.map_height != probe.rows() || c.map_width != probe.cols()) {
    throw Error("model reads " + std::to_string(c.map_height) + "x" + std::to_string(c.map_width) +
                " maps, the environment's costmap is " + std::to_string(probe.rows()) + "x" +
                std::to_string(probe.cols()));
  }
  if (c.state_dim != 4) {
    throw Error("model expects a state of " + std::to_string(c.state_dim) +
                " values, the environment gives 4 (goal distance, bearing, v, w)");
  }
  if (c.num_actions != sim::kNumActions) {
    throw Error("model has " + std::to_string(c.num_actions) + " actions, the robot 28");
  }
  if (c.kind != rl::NetworkKind::QNetwork) {
    throw Error("model is not a Q-network; drqn-eval runs Q-networks (DRQN, DQN)");
  }
}

int ModelPolicy::act(const sim::Observation& observation) {
  const auto& c = policy_.network().config();
  return policy_.act(newestFrame(observation, c.map_height, c.map_width));
}

std::unique_ptr<Policy> ModelPolicy::clone() const {
  rl::Network<float> copy(policy_.network().config(), 0);
  copy.copyParametersFrom(policy_.network());
  return std::make_unique<ModelPolicy>(std::move(copy), carry_state_);
}

}  // namespace drqn::nav

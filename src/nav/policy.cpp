#include "drqn/nav/policy.hpp"

#include "drqn/rl/serialize.hpp"
#include "drqn/sim/robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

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

ModelInfo modelInfoFromMetadata(const std::string& metadata) {
  ModelInfo info;
  info.sensing_known = true;
  const auto kv = rl::parseKeyValues(metadata);
  auto get = [&](const char* key) -> const std::string* {
    const auto it = kv.find(key);
    return it == kv.end() ? nullptr : &it->second;
  };
  auto number = [&](const char* key) {
    const std::string* v = get(key);
    if (!v) throw Error(std::string("model metadata: ") + key + " is missing");
    char* end = nullptr;
    const double x = std::strtod(v->c_str(), &end);
    if (end == v->c_str() || *end != '\0' || !std::isfinite(x)) {
      throw Error(std::string("model metadata: ") + key + " = '" + *v + "' is not a number");
    }
    return x;
  };
  if (const auto* a = get("agent")) info.agent = *a;
  if (const auto* st = get("stored_state")) info.stored_state = *st == "1";
  if (const auto* slice = get("costmap.slice_2d")) {
    info.slice_2d = *slice == "1";
    if (info.slice_2d) {
      info.slice_min_height_m = number("costmap.slice_min_height");
      info.slice_max_height_m = number("costmap.slice_max_height");
    }
  }
  return info;
}

std::string sensingMetadata(const costmap::CostmapConfig& costmap) {
  if (!costmap.slice_2d) return "costmap.slice_2d=0\n";
  char buf[160];
  std::snprintf(buf, sizeof buf, "costmap.slice_2d=1\ncostmap.slice_min_height=%.17g\ncostmap.slice_max_height=%.17g\n",
                costmap.slice_min_height_m, costmap.slice_max_height_m);
  return buf;
}

ModelPolicy::ModelPolicy(rl::Network<float> network, bool carry_state)
    : policy_(std::move(network), carry_state) {
  info_.agent = policy_.network().config().kind == rl::NetworkKind::ActorCritic ? "ppo" : "dqn";
  info_.stored_state = carry_state;
}

ModelPolicy::ModelPolicy(rl::Network<float> network, const ModelInfo& info)
    : policy_(std::move(network), info.stored_state), info_(info) {}

ModelPolicy ModelPolicy::load(const std::string& path) {
  rl::Network<float> net = rl::loadModel(path);
  const rl::Container c = rl::readContainer(path, rl::FileKind::Model);
  ModelInfo info;
  try {
    info = modelInfoFromMetadata(c.metadata);
  } catch (const std::exception& e) {
    throw Error(path + ": " + e.what());
  }
  if (info.stored_state && net.config().lstm_hidden == 0) {
    throw Error(path + ": metadata says stored_state=1 but the network has no LSTM");
  }
  return ModelPolicy(std::move(net), info);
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
  if (!info_.sensing_known) return;
  const auto& m = env.costmap;
  auto band = [](double lo, double hi) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%g-%g m", lo, hi);
    return std::string(buf);
  };
  if (info_.slice_2d && !m.slice_2d) {
    throw Error("model was trained on the 2D-slice costmap (costmap.slice_2d, " +
                band(info_.slice_min_height_m, info_.slice_max_height_m) +
                "); the environment marks every height. Evaluate it with the same env.costmap "
                "settings (drqn-eval applies them when --config is not given)");
  }
  if (!info_.slice_2d && m.slice_2d) {
    throw Error("model was trained on the full 3D costmap; the environment marks only the 2D slice (" +
                band(m.slice_min_height_m, m.slice_max_height_m) + ", costmap.slice_2d)");
  }
  if (info_.slice_2d && (std::fabs(info_.slice_min_height_m - m.slice_min_height_m) > 1e-9 ||
                         std::fabs(info_.slice_max_height_m - m.slice_max_height_m) > 1e-9)) {
    throw Error("model was trained on the 2D slice " + band(info_.slice_min_height_m, info_.slice_max_height_m) +
                ", the environment's slice is " + band(m.slice_min_height_m, m.slice_max_height_m));
  }
}

void ModelPolicy::applySensing(sim::EnvConfig& env) const {
  if (!info_.sensing_known) return;
  env.costmap.slice_2d = info_.slice_2d;
  if (info_.slice_2d) {
    env.costmap.slice_min_height_m = info_.slice_min_height_m;
    env.costmap.slice_max_height_m = info_.slice_max_height_m;
  }
}

int ModelPolicy::act(const sim::Observation& observation) {
  const auto& c = policy_.network().config();
  return policy_.act(newestFrame(observation, c.map_height, c.map_width));
}

std::unique_ptr<Policy> ModelPolicy::clone() const {
  rl::Network<float> copy(policy_.network().config(), 0);
  copy.copyParametersFrom(policy_.network());
  return std::make_unique<ModelPolicy>(std::move(copy), info_);
}

}  // namespace drqn::nav

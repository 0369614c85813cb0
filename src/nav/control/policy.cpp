#include "drqn/nav/control/policy.hpp"
#include "drqn/core/math.hpp"

#include "drqn/core/keys.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/perception/robot.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>

namespace drqn::nav {

const char* toString(Driver driver) {
  switch (driver) {
    case Driver::Policy: return "policy";
    case Driver::Fallback: return "fallback";
    case Driver::Tracker: return "tracker";
    case Driver::Scan: return "scan";
  }
  return "policy";
}

int GreedyGoalPolicy::act(const perception::Observation& observation) { return actionToward(observation.state[1]); }

int GreedyGoalPolicy::actionToward(double bearing) {
  using core::kPi;
  int iw = 0;
  double best = 1e9;
  for (std::size_t i = 0; i < perception::kAngularVelocities.size(); ++i) {
    const double err = std::fabs(perception::kAngularVelocities[i] - std::clamp(bearing, -0.9, 0.9));
    if (err < best) best = err, iw = static_cast<int>(i);
  }
  const double off = std::fabs(bearing);
  const int iv = off < 20.0 * kPi / 180.0 ? 3 : off < 45.0 * kPi / 180.0 ? 1 : 0;
  return 7 * iv + iw;
}

ScriptedPolicy::ScriptedPolicy(std::vector<int> actions) : actions_(std::move(actions)) {
  if (actions_.empty()) throw Error("scripted policy: the action list is empty");
  for (std::size_t i = 0; i < actions_.size(); ++i) {
    if (actions_[i] < 0 || actions_[i] >= perception::kNumActions) {
      throw Error("scripted policy: action " + std::to_string(i) + " is " +
                  std::to_string(actions_[i]) + ", not in [0, 27]");
    }
  }
}

int ScriptedPolicy::act(const perception::Observation&) {
  const int a = actions_[std::min(next_, actions_.size() - 1)];
  ++next_;
  return a;
}

rl::Frame newestFrame(const perception::Observation& observation, int map_rows, int map_cols) {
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
  // Reads the listed keys in order (the first missing or bad one throws).
  auto readNumbers = [&](std::initializer_list<std::pair<const char*, double*>> keys) {
    for (const auto& [key, field] : keys) *field = number(key);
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
  if (get("pipeline.sor_k")) {
    const double k = number("pipeline.sor_k");
    if (k < 1 || k > 1e6 || k != std::floor(k)) throw Error("model metadata: pipeline.sor_k = '" + *get("pipeline.sor_k") + "' is not a neighbour count");
    info.sor_k = static_cast<int>(k);
  }
  if (get("pipeline.sor_std")) info.sor_std = number("pipeline.sor_std");
  if (get("pipeline.rescue_neighbors")) {
    const double n = number("pipeline.rescue_neighbors");
    if (n < 0 || n > 1e6 || n != std::floor(n)) {
      throw Error("model metadata: pipeline.rescue_neighbors = '" + *get("pipeline.rescue_neighbors") + "' is not a neighbour count");
    }
    info.rescue_known = true;
    info.rescue_neighbors = static_cast<int>(n);
    info.rescue_radius_m = number("pipeline.rescue_radius");
    if (!(info.rescue_radius_m > 0)) throw Error("model metadata: pipeline.rescue_radius must be positive");
  }
  if (const auto* sh = get("shield")) {
    info.shield.enabled = *sh == "1";
    if (info.shield.enabled) {
      readNumbers({{"shield.horizon", &info.shield.horizon_s}, {"shield.margin", &info.shield.margin_m}});
      info.shield.validate();
    }
  }
  if (const auto* wp = get("waypoints")) {
    WaypointConfig& w = info.waypoints;
    w.enabled = *wp == "1";
    if (w.enabled) {
      w.memory = number("waypoints.memory") != 0;
      readNumbers({{"waypoints.inflation", &w.inflation_m},
                   {"waypoints.clearance", &w.clearance_m},
                   {"waypoints.clearance_cost", &w.clearance_cost},
                   {"waypoints.unknown_cost", &w.unknown_cost},
                   {"waypoints.blocked_cost", &w.blocked_cost},
                   {"waypoints.lookahead", &w.lookahead_m},
                   {"waypoints.world_size", &w.world_size_m}});
      w.validate();
    }
  }
  if (const auto* tr = get("tracker")) {
    TrackerConfig& t = info.tracker;
    t.enabled = *tr == "1";
    if (t.enabled) {
      readNumbers({{"tracker.clearance", &t.clearance_m},
                   {"tracker.horizon", &t.horizon_m},
                   {"tracker.lookahead", &t.lookahead_m},
                   {"tracker.turn", &t.turn_deg},
                   {"tracker.speed", &t.speed_mps}});
      t.validate();
    }
  }
  info.controller.planner = info.waypoints;
  info.controller.tracker = info.tracker;
  info.controller.tracker.enabled = info.tracker.enabled && info.waypoints.enabled;
  info.controller.shield = info.shield;
  if (metadata.find("controller.") != std::string::npos) {
    YAML::Node node(YAML::NodeType::Map);
    bool any = false;
    for (const auto& [key, value] : kv) {
      if (key.rfind("controller.", 0) != 0) continue;
      core::keys::assign(node, key.substr(11), value);
      any = true;
    }
    if (any) info.controller.merge(node, "model metadata");
  }
  return info;
}

std::string sensingYaml(const ModelInfo& info) {
  if (!info.sensing_known) return "{}";
  std::string out = "costmap: {slice_2d: " + std::string(info.slice_2d ? "true" : "false");
  if (info.slice_2d)
    out += ", slice_min_height: " + core::keys::formatNumber(info.slice_min_height_m) +
           ", slice_max_height: " + core::keys::formatNumber(info.slice_max_height_m);
  out += "}\npipeline: {sor_k: " + std::to_string(info.sor_k) + ", sor_std: " + core::keys::formatNumber(info.sor_std);
  if (info.rescue_known)
    out += ", rescue_neighbors: " + std::to_string(info.rescue_neighbors) +
           ", rescue_radius: " + core::keys::formatNumber(info.rescue_radius_m);
  return out + "}\n";
}

std::string sensingMetadata(const costmap::CostmapConfig& costmap, const pointcloud::PipelineConfig& pipeline) {
  char buf[320];
  std::string out;
  if (!costmap.slice_2d) {
    out = "costmap.slice_2d=0\n";
  } else {
    std::snprintf(buf, sizeof buf, "costmap.slice_2d=1\ncostmap.slice_min_height=%.17g\ncostmap.slice_max_height=%.17g\n",
                  costmap.slice_min_height_m, costmap.slice_max_height_m);
    out = buf;
  }
  std::snprintf(buf, sizeof buf, "pipeline.sor_k=%d\npipeline.sor_std=%.17g\n", pipeline.sor_k, pipeline.sor_std);
  out += buf;
  {
    std::snprintf(buf, sizeof buf, "pipeline.rescue_neighbors=%d\npipeline.rescue_radius=%.17g\n", pipeline.rescue_neighbors,
                  static_cast<double>(pipeline.rescue_radius_m));
    out += buf;
  }
  return out;
}

std::string shieldMetadata(const ShieldConfig& shield) {
  if (!shield.enabled) return "";
  char buf[160];
  std::snprintf(buf, sizeof buf, "shield=1\nshield.horizon=%.17g\nshield.margin=%.17g\n", shield.horizon_s,
                shield.margin_m);
  return buf;
}

ModelPolicy::ModelPolicy(rl::Network<float> network, bool carry_state)
    : policy_(std::move(network), carry_state) {
  info_.agent = policy_.network().config().kind == rl::NetworkKind::ActorCritic ? "ppo" : "dqn";
  info_.stored_state = carry_state;
}

ModelPolicy::ModelPolicy(rl::Network<float> network, const ModelInfo& info)
    : policy_(std::move(network), info.stored_state), info_(info) {
  if (info_.shield.enabled) {
    // The trained shield on the default 0.1 m grid of the network's map size and sim's robot.
    costmap::CostmapConfig grid;
    grid.size_m = policy_.network().config().map_height * grid.resolution_m;
    shield_.emplace(info_.shield, grid, perception::RobotBody{}.radius_m);
  }
}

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

void ModelPolicy::checkCompatible(const perception::SensingConfig& env) const {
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
  if (c.num_actions != perception::kNumActions) {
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

void ModelPolicy::applySensing(perception::SensingConfig& env) const {
  if (!info_.sensing_known) return;
  env.costmap.slice_2d = info_.slice_2d;
  if (info_.slice_2d) {
    env.costmap.slice_min_height_m = info_.slice_min_height_m;
    env.costmap.slice_max_height_m = info_.slice_max_height_m;
  }
  env.pipeline.sor_k = info_.sor_k;
  env.pipeline.sor_std = info_.sor_std;
  if (info_.rescue_known) {
    env.pipeline.rescue_neighbors = info_.rescue_neighbors;
    env.pipeline.rescue_radius_m = static_cast<float>(info_.rescue_radius_m);
  }
}

int ModelPolicy::act(const perception::Observation& observation) {
  const auto& c = policy_.network().config();
  const rl::Frame f = newestFrame(observation, c.map_height, c.map_width);
  const int greedy = policy_.act(f);
  if (!shield_) return greedy;
  const std::uint32_t unsafe = shield_->unsafe(f.map);
  if (!(unsafe & (1u << greedy))) return greedy;
  return ActionShield::best(policy_.qValues().data(), unsafe);
}

std::unique_ptr<Policy> ModelPolicy::clone() const {
  rl::Network<float> copy(policy_.network().config(), 0);
  copy.copyParametersFrom(policy_.network());
  auto out = std::make_unique<ModelPolicy>(std::move(copy), info_);
  out->setShield(shield_);
  return out;
}

}  // namespace drqn::nav

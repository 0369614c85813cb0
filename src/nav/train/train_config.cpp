#include "drqn/nav/train/train_config.hpp"

#include "drqn/nav/control/policy.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace drqn::nav {
namespace {

std::string where(const YAML::Node& n) { return " (line " + std::to_string(n.Mark().line + 1) + ")"; }

void checkKeys(const YAML::Node& node, const std::string& section, const std::set<std::string>& known) {
  if (!node) return;
  if (!node.IsMap()) throw Error(section + ": expected a map" + where(node));
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) {
      throw Error((section.empty() ? "" : section + ".") + key + ": unknown key" + where(kv.first));
    }
  }
}

template <typename T>
void read(const YAML::Node& node, const std::string& section, const char* key, T& out) {
  if (!node || !node[key]) return;
  try {
    out = node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw Error(section + "." + key + ": wrong type '" + node[key].as<std::string>("?") + "'" +
                where(node[key]));
  }
}

[[noreturn]] void bad(const std::string& key, const std::string& why) { throw Error(key + ": " + why); }

}  // namespace

rl::NetworkConfig networkPreset(const std::string& name) {
  if (name == "drqn") return rl::drqnConfig();
  if (name == "dqn3") return rl::dqnConfig(3);
  if (name == "dqn1") return rl::dqnConfig(1);
  if (name == "ppo3") return rl::ppoConfig(3);
  if (name == "ppo1") return rl::ppoConfig(1);
  throw Error("network: unknown preset '" + name + "' (drqn, dqn3, dqn1, ppo3, ppo1)");
}

bool TrainConfig::mixesFamilies(int level) const {
  if (!(train.office_share + train.coffee_share > 0)) return false;
  if (!train.mix_after_curriculum || !curriculum.enabled) return true;
  return level >= env.scenario.random.finalLevel();
}

rl::PpoConfig TrainConfig::ppoAgent() const {
  rl::PpoConfig p = ppo.agent;
  p.horizon = ppo.rollout_steps * train.num_envs;
  p.seed = seed;
  return p;
}

void TrainConfig::validate() const {
  if (algorithm != "dqn" && algorithm != "ppo") bad("algorithm", "'" + algorithm + "' is neither dqn nor ppo");
  const bool actor_critic = networkConfig().kind == rl::NetworkKind::ActorCritic;
  if (isPpo() && !actor_critic) bad("network", "'" + network + "' is a Q-network; algorithm ppo needs ppo3 or ppo1");
  if (!isPpo() && agent.network.kind == rl::NetworkKind::ActorCritic) {
    bad("network", "'" + network + "' is an actor-critic; it needs algorithm: ppo");
  }
  if (isPpo()) {
    const auto& p = ppo.agent;
    if (!(p.optimizer.learning_rate > 0)) bad("ppo.learning_rate", "must be > 0");
    if (!(p.gamma >= 0 && p.gamma < 1)) bad("ppo.gamma", "must be in [0, 1)");
    if (!(p.lambda >= 0 && p.lambda <= 1)) bad("ppo.gae_lambda", "must be in [0, 1]");
    if (!(p.clip > 0 && p.clip < 1)) bad("ppo.clip", "must be in (0, 1)");
    if (!(p.value_coef >= 0)) bad("ppo.value_coef", "must be >= 0");
    if (!(p.entropy_coef >= 0)) bad("ppo.entropy_coef", "must be >= 0");
    if (!(p.grad_clip >= 0)) bad("ppo.grad_clip", "must be >= 0");
    if (ppo.rollout_steps < 1) bad("ppo.rollout_steps", "must be >= 1");
    if (p.epochs < 1) bad("ppo.epochs", "must be >= 1");
    if (p.minibatch < 1 || static_cast<std::int64_t>(p.minibatch) >
                               static_cast<std::int64_t>(ppo.rollout_steps) * train.num_envs) {
      bad("ppo.minibatch", "must be in [1, rollout_steps x train.num_envs]");
    }
    if (p.network.lstm_hidden != 0) bad("architecture.lstm_hidden", "must be 0 for PPO (no recurrent PPO)");
  }
  const auto& a = agent;
  if (!(a.optimizer.learning_rate > 0)) bad("agent.learning_rate", "must be > 0");
  if (!(a.gamma >= 0 && a.gamma < 1)) bad("agent.gamma", "must be in [0, 1)");
  if (a.batch_size < 1) bad("agent.batch_size", "must be >= 1");
  if (a.replay_capacity < static_cast<std::size_t>(a.batch_size)) {
    bad("agent.replay_capacity", "must be at least agent.batch_size");
  }
  if (a.target_period < 1 && !(a.tau > 0)) bad("agent.target_period", "must be >= 1 (or set tau)");
  if (!(a.tau >= 0 && a.tau <= 1)) bad("agent.tau", "must be in [0, 1]");
  if (!(a.epsilon_start >= 0 && a.epsilon_start <= 1)) bad("agent.epsilon_start", "must be in [0, 1]");
  if (!(a.epsilon_end >= 0 && a.epsilon_end <= 1)) bad("agent.epsilon_end", "must be in [0, 1]");
  if (a.epsilon_decay_steps < 1) bad("agent.epsilon_decay_steps", "must be >= 1");
  if (!(a.grad_clip >= 0)) bad("agent.grad_clip", "must be >= 0");
  if (a.burn_in < 0) bad("agent.burn_in", "must be >= 0");
  if (a.n_step < 1) bad("agent.n_step", "must be >= 1");
  if (!(a.margin >= 0 && std::isfinite(a.margin))) bad("agent.margin", "must be finite and >= 0");
  if (!(a.margin_weight >= 0 && std::isfinite(a.margin_weight))) bad("agent.margin_weight", "must be finite and >= 0");
  if (a.margin_weight_final && !(*a.margin_weight_final >= 0 && std::isfinite(*a.margin_weight_final)))
    bad("agent.margin_weight_final", "must be finite and >= 0");
  if (a.margin_decay_updates < 0) bad("agent.margin_decay_updates", "must be >= 0 (0: constant margin_weight)");
  const auto& t = train;
  if (t.total_env_steps < 1) bad("train.total_env_steps", "must be >= 1");
  if (t.num_envs < 1) bad("train.num_envs", "must be >= 1");
  if (t.threads < 1) bad("train.threads", "must be >= 1");
  if (!(t.updates_per_step >= 0)) bad("train.updates_per_step", "must be >= 0");
  if (t.learning_starts < 0) bad("train.learning_starts", "must be >= 0");
  if (t.eval_every < 0) bad("train.eval_every", "must be >= 0");
  if (t.eval_episodes < 1) bad("train.eval_episodes", "must be >= 1");
  if (t.eval_level < -1 || t.eval_level > env.scenario.random.finalLevel()) {
    bad("train.eval_level", "must be -1 (final) or a level of env.scenario.random");
  }
  if (t.checkpoint_every < 0) bad("train.checkpoint_every", "must be >= 0");
  if (!(t.reward_scale > 0)) bad("train.reward_scale", "must be > 0");
  if (!(t.max_wall_s >= 0)) bad("train.max_wall_s", "must be >= 0");
  if (!(t.office_share >= 0 && t.office_share <= 1)) bad("train.office_share", "must be in [0, 1]");
  if (!(t.coffee_share >= 0 && t.coffee_share <= 1)) bad("train.coffee_share", "must be in [0, 1]");
  if (t.office_share + t.coffee_share > 0) {
    if (env.scenario.family != sim::Family::Random || env.scenario.fixed) {
      bad(t.office_share > 0 ? "train.office_share" : "train.coffee_share",
          "mixes other families into the random family's episodes; env.scenario is not the random family");
    }
    if (!(t.office_share + t.coffee_share < 1)) {
      bad("train.coffee_share", "train.office_share + train.coffee_share must be below 1 (the random family's share)");
    }
  }
  if (!t.init_model.empty() && isPpo()) bad("train.init_model", "fine-tuning needs algorithm dqn");
  if (t.teacher != "none") {
    if (isPpo()) bad("train.teacher", "a teacher needs algorithm dqn");
    if (waypoints.enabled) bad("train.teacher", "the student drives alone: waypoints must be off");
    try {
      ControllerConfig::load(t.teacher);
    } catch (const std::exception& e) {
      bad("train.teacher", e.what());
    }
  }
  if (t.teacher_steps < 0) bad("train.teacher_steps", "must be >= 0");
  if (t.teacher_steps > 0 && t.teacher == "none") bad("train.teacher_steps", "needs train.teacher");
  if (t.mix_after_curriculum && !(t.office_share + t.coffee_share > 0)) {
    bad("train.mix_after_curriculum", "needs train.office_share or train.coffee_share above 0");
  }
  for (std::size_t i = 0; i < t.eval_families.size(); ++i) {
    for (std::size_t j = 0; j < i; ++j) {
      if (t.eval_families[i] == t.eval_families[j]) {
        bad("train.eval_families", std::string("lists '") + sim::toString(t.eval_families[i]) + "' twice");
      }
    }
  }
  if (!t.eval_families.empty() && env.scenario.fixed) {
    bad("train.eval_families", "env.scenario is a fixed layout; the held-out evaluations use it alone");
  }
  const auto& c = curriculum;
  if (c.window < 1) bad("curriculum.window", "must be >= 1");
  if (!(c.threshold > 0 && c.threshold <= 1)) bad("curriculum.threshold", "must be in (0, 1]");
  if (c.start_level < 0 || c.start_level > env.scenario.random.finalLevel()) {
    bad("curriculum.start_level", "must be a level of env.scenario.random (0.." +
                                      std::to_string(env.scenario.random.finalLevel()) + ")");
  }
  try {
    if (isPpo()) {
      ppoAgent().validate();
    } else {
      agent.network.validate();
      agent.validate();
    }
    env.validate();
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
}

TrainConfig TrainConfig::fromYaml(const YAML::Node& root, const std::string& base_dir) {
  TrainConfig c;
  checkKeys(root, "", {"seed", "algorithm", "network", "architecture", "agent", "ppo", "train", "curriculum", "shield", "waypoints", "tracker", "env"});
  read(root, "", "seed", c.seed);
  read(root, "", "algorithm", c.algorithm);
  if (c.algorithm != "dqn" && c.algorithm != "ppo") bad("algorithm", "'" + c.algorithm + "' is neither dqn nor ppo");
  if (c.algorithm == "ppo" && root["agent"]) {
    bad("agent", "DQN settings; with algorithm: ppo the agent's settings are the ppo section");
  }
  if (c.algorithm == "dqn" && root["ppo"]) bad("ppo", "PPO settings; set algorithm: ppo to use them");
  if (c.algorithm == "ppo" && !root["network"]) c.network = "ppo3";
  read(root, "", "network", c.network);
  c.agent.network = networkPreset(c.network);
  // Optional changes to the preset's layer sizes (e.g. a small network for quick tests).
  const YAML::Node arch = root["architecture"];
  checkKeys(arch, "architecture", {"convs", "lstm_hidden", "fc", "dueling", "unroll", "frames_per_step"});
  if (arch) {
    auto& n = c.agent.network;
    if (arch["convs"]) {
      n.convs.clear();
      for (const auto& conv : arch["convs"]) {
        if (!conv.IsSequence() || conv.size() != 3) {
          throw Error("architecture.convs: each entry is [filters, kernel, stride]" + where(conv));
        }
        try {
          n.convs.push_back({conv[0].as<int>(), conv[1].as<int>(), conv[2].as<int>()});
        } catch (const YAML::Exception&) {
          throw Error("architecture.convs: each entry is three integers [filters, kernel, stride]" + where(conv));
        }
      }
    }
    read(arch, "architecture", "lstm_hidden", n.lstm_hidden);
    read(arch, "architecture", "fc", n.fc);
    read(arch, "architecture", "dueling", n.dueling);
    read(arch, "architecture", "unroll", n.unroll);
    read(arch, "architecture", "frames_per_step", n.frames_per_step);
    c.architecture_node = YAML::Clone(arch);
  }

  const YAML::Node a = root["agent"];
  checkKeys(a, "agent", {"optimizer", "learning_rate", "gamma", "batch_size", "replay_capacity",
                         "target_period", "tau", "epsilon_start", "epsilon_end", "epsilon_decay_steps",
                         "double_q", "loss", "huber_delta", "grad_clip", "stored_state", "burn_in", "n_step",
                         "margin", "margin_weight", "margin_weight_final", "margin_decay_updates"});
  std::string optimizer = "adam", loss = "huber";
  read(a, "agent", "optimizer", optimizer);
  if (optimizer == "adam") {
    c.agent.optimizer.kind = rl::OptimizerKind::Adam;
  } else if (optimizer == "rmsprop") {
    c.agent.optimizer.kind = rl::OptimizerKind::RmsProp;
  } else {
    bad("agent.optimizer", "'" + optimizer + "' is neither adam nor rmsprop");
  }
  read(a, "agent", "learning_rate", c.agent.optimizer.learning_rate);
  read(a, "agent", "gamma", c.agent.gamma);
  read(a, "agent", "batch_size", c.agent.batch_size);
  read(a, "agent", "replay_capacity", c.agent.replay_capacity);
  read(a, "agent", "target_period", c.agent.target_period);
  read(a, "agent", "tau", c.agent.tau);
  read(a, "agent", "epsilon_start", c.agent.epsilon_start);
  read(a, "agent", "epsilon_end", c.agent.epsilon_end);
  read(a, "agent", "epsilon_decay_steps", c.agent.epsilon_decay_steps);
  read(a, "agent", "double_q", c.agent.double_q);
  read(a, "agent", "loss", loss);
  if (loss == "huber") {
    c.agent.loss = rl::LossKind::Huber;
  } else if (loss == "mse") {
    c.agent.loss = rl::LossKind::Mse;
  } else {
    bad("agent.loss", "'" + loss + "' is neither huber nor mse");
  }
  read(a, "agent", "huber_delta", c.agent.huber_delta);
  read(a, "agent", "grad_clip", c.agent.grad_clip);
  read(a, "agent", "stored_state", c.agent.stored_state);
  read(a, "agent", "burn_in", c.agent.burn_in);
  read(a, "agent", "n_step", c.agent.n_step);
  read(a, "agent", "margin", c.agent.margin);
  read(a, "agent", "margin_weight", c.agent.margin_weight);
  if (a && a["margin_weight_final"]) {
    double final_weight = 0;
    read(a, "agent", "margin_weight_final", final_weight);
    c.agent.margin_weight_final = final_weight;
  }
  read(a, "agent", "margin_decay_updates", c.agent.margin_decay_updates);

  const YAML::Node p = root["ppo"];
  checkKeys(p, "ppo", {"optimizer", "learning_rate", "gamma", "gae_lambda", "clip", "value_coef", "entropy_coef",
                       "rollout_steps", "epochs", "minibatch", "grad_clip", "normalize_advantages"});
  {
    auto& pa = c.ppo.agent;
    std::string ppo_optimizer = "adam";
    read(p, "ppo", "optimizer", ppo_optimizer);
    if (ppo_optimizer == "adam") {
      pa.optimizer.kind = rl::OptimizerKind::Adam;
    } else if (ppo_optimizer == "rmsprop") {
      pa.optimizer.kind = rl::OptimizerKind::RmsProp;
    } else {
      bad("ppo.optimizer", "'" + ppo_optimizer + "' is neither adam nor rmsprop");
    }
    read(p, "ppo", "learning_rate", pa.optimizer.learning_rate);
    read(p, "ppo", "gamma", pa.gamma);
    read(p, "ppo", "gae_lambda", pa.lambda);
    read(p, "ppo", "clip", pa.clip);
    read(p, "ppo", "value_coef", pa.value_coef);
    read(p, "ppo", "entropy_coef", pa.entropy_coef);
    read(p, "ppo", "rollout_steps", c.ppo.rollout_steps);
    read(p, "ppo", "epochs", pa.epochs);
    read(p, "ppo", "minibatch", pa.minibatch);
    read(p, "ppo", "grad_clip", pa.grad_clip);
    read(p, "ppo", "normalize_advantages", pa.normalize_advantages);
  }

  const YAML::Node t = root["train"];
  if (c.algorithm == "ppo" && t) {
    for (const char* key : {"updates_per_step", "learning_starts"}) {
      if (t[key]) bad(std::string("train.") + key, "a DQN setting; PPO updates after every ppo.rollout_steps");
    }
  }
  checkKeys(t, "train", {"total_env_steps", "num_envs", "threads", "updates_per_step", "learning_starts",
                         "eval_every", "eval_episodes", "eval_level", "eval_seed", "checkpoint_every", "reward_scale",
                         "max_wall_s", "office_share", "coffee_share", "mix_after_curriculum", "eval_families",
                         "init_model", "init_model_refilter", "teacher", "teacher_steps"});
  read(t, "train", "total_env_steps", c.train.total_env_steps);
  read(t, "train", "num_envs", c.train.num_envs);
  read(t, "train", "threads", c.train.threads);
  read(t, "train", "updates_per_step", c.train.updates_per_step);
  read(t, "train", "learning_starts", c.train.learning_starts);
  read(t, "train", "eval_every", c.train.eval_every);
  read(t, "train", "eval_episodes", c.train.eval_episodes);
  read(t, "train", "eval_level", c.train.eval_level);
  read(t, "train", "eval_seed", c.train.eval_seed);
  read(t, "train", "checkpoint_every", c.train.checkpoint_every);
  read(t, "train", "reward_scale", c.train.reward_scale);
  read(t, "train", "max_wall_s", c.train.max_wall_s);
  read(t, "train", "office_share", c.train.office_share);
  read(t, "train", "coffee_share", c.train.coffee_share);
  read(t, "train", "mix_after_curriculum", c.train.mix_after_curriculum);
  read(t, "train", "init_model", c.train.init_model);
  read(t, "train", "init_model_refilter", c.train.init_model_refilter);
  read(t, "train", "teacher", c.train.teacher);
  read(t, "train", "teacher_steps", c.train.teacher_steps);
  if (!c.train.init_model.empty() && c.train.init_model[0] != '/') {  // relative to the file's folder
    c.train.init_model = std::filesystem::absolute(std::filesystem::path(base_dir) / c.train.init_model)
                             .lexically_normal()
                             .string();
  }
  if (t && t["eval_families"]) {
    const YAML::Node f = t["eval_families"];
    if (!f.IsSequence()) bad("train.eval_families", "expected a list of families (random, office, coffee)" + where(f));
    for (const auto& item : f) {
      try {
        c.train.eval_families.push_back(sim::parseFamily(item.as<std::string>()));
      } catch (const std::exception& e) {
        bad("train.eval_families", e.what() + where(item));
      }
    }
  }

  const YAML::Node cu = root["curriculum"];
  checkKeys(cu, "curriculum", {"enabled", "start_level", "window", "threshold"});
  read(cu, "curriculum", "enabled", c.curriculum.enabled);
  read(cu, "curriculum", "start_level", c.curriculum.start_level);
  read(cu, "curriculum", "window", c.curriculum.window);
  read(cu, "curriculum", "threshold", c.curriculum.threshold);

  try {
    c.shield = ShieldConfig::fromYaml(root["shield"]);
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
  if (c.shield.enabled && c.algorithm == "ppo") throw Error("shield.enabled: the shield needs algorithm dqn (Q-values)");
  try {
    c.waypoints = WaypointConfig::fromYaml(root["waypoints"]);
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
  try {
    c.tracker = TrackerConfig::fromYaml(root["tracker"]);
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
  if (c.waypoints.fine)
    throw Error("waypoints.fine: training steers on the observations' own maps; fine is for drqn-eval and the navigator");
  if (c.tracker.enabled && !c.waypoints.enabled)
    throw Error("tracker.enabled: the passage tracker follows the waypoint planner's path; set waypoints.enabled");
  if (c.tracker.enabled && c.algorithm == "ppo")
    throw Error("tracker.enabled: the tracker's actions are off-policy; it needs algorithm dqn");
  c.env_node = root["env"] ? YAML::Clone(root["env"]) : YAML::Node(YAML::NodeType::Map);
  try {
    c.env = sim::EnvConfig::fromYaml(root["env"] ? root["env"] : c.env_node, base_dir);  // with its lines
  } catch (const std::exception& e) {
    throw Error(std::string("env: ") + e.what());
  }
  c.agent.seed = c.seed;
  if (c.algorithm == "ppo") {
    c.ppo.agent.network = c.agent.network;  // the preset with the architecture's changes
    c.agent.network = rl::drqnConfig();     // unused
  }
  c.validate();
  return c;
}


YAML::Node TrainConfig::toYaml() const {
  YAML::Node root;
  root["seed"] = seed;
  root["algorithm"] = algorithm;
  root["network"] = network;
  if (architecture_node.IsMap()) root["architecture"] = architecture_node;  // (a default Node is Null, not absent)
  if (isPpo()) {
    const auto& pa = ppo.agent;
    YAML::Node p;
    p["optimizer"] = pa.optimizer.kind == rl::OptimizerKind::Adam ? "adam" : "rmsprop";
    p["learning_rate"] = pa.optimizer.learning_rate;
    p["gamma"] = pa.gamma;
    p["gae_lambda"] = pa.lambda;
    p["clip"] = pa.clip;
    p["value_coef"] = pa.value_coef;
    p["entropy_coef"] = pa.entropy_coef;
    p["rollout_steps"] = ppo.rollout_steps;
    p["epochs"] = pa.epochs;
    p["minibatch"] = pa.minibatch;
    p["grad_clip"] = pa.grad_clip;
    p["normalize_advantages"] = pa.normalize_advantages;
    root["ppo"] = p;
  }
  YAML::Node a;
  a["optimizer"] = agent.optimizer.kind == rl::OptimizerKind::Adam ? "adam" : "rmsprop";
  a["learning_rate"] = agent.optimizer.learning_rate;
  a["gamma"] = agent.gamma;
  a["batch_size"] = agent.batch_size;
  a["replay_capacity"] = agent.replay_capacity;
  a["target_period"] = agent.target_period;
  a["tau"] = agent.tau;
  a["epsilon_start"] = agent.epsilon_start;
  a["epsilon_end"] = agent.epsilon_end;
  a["epsilon_decay_steps"] = agent.epsilon_decay_steps;
  a["double_q"] = agent.double_q;
  a["loss"] = agent.loss == rl::LossKind::Huber ? "huber" : "mse";
  a["huber_delta"] = agent.huber_delta;
  a["grad_clip"] = agent.grad_clip;
  a["stored_state"] = agent.stored_state;
  a["burn_in"] = agent.burn_in;
  a["n_step"] = agent.n_step;
  a["margin"] = agent.margin;
  a["margin_weight"] = agent.margin_weight;
  if (agent.margin_weight_final) a["margin_weight_final"] = *agent.margin_weight_final;
  a["margin_decay_updates"] = agent.margin_decay_updates;
  if (!isPpo()) root["agent"] = a;
  YAML::Node t;
  t["total_env_steps"] = train.total_env_steps;
  t["num_envs"] = train.num_envs;
  t["threads"] = train.threads;
  if (!isPpo()) {
    t["updates_per_step"] = train.updates_per_step;
    t["learning_starts"] = train.learning_starts;
  }
  t["eval_every"] = train.eval_every;
  t["eval_episodes"] = train.eval_episodes;
  t["eval_level"] = train.eval_level;
  t["eval_seed"] = train.eval_seed;
  t["checkpoint_every"] = train.checkpoint_every;
  t["reward_scale"] = train.reward_scale;
  t["max_wall_s"] = train.max_wall_s;
  t["office_share"] = train.office_share;
  t["coffee_share"] = train.coffee_share;
  t["mix_after_curriculum"] = train.mix_after_curriculum;
  if (!train.init_model.empty()) t["init_model"] = train.init_model;
  if (train.init_model_refilter) t["init_model_refilter"] = true;
  if (train.teacher != "none") {
    t["teacher"] = train.teacher;
    t["teacher_steps"] = train.teacher_steps;
  }
  if (!train.eval_families.empty()) {
    YAML::Node f(YAML::NodeType::Sequence);
    for (auto family : train.eval_families) f.push_back(sim::toString(family));
    t["eval_families"] = f;
  }
  root["train"] = t;
  YAML::Node cu;
  cu["enabled"] = curriculum.enabled;
  cu["start_level"] = curriculum.start_level;
  cu["window"] = curriculum.window;
  cu["threshold"] = curriculum.threshold;
  root["curriculum"] = cu;
  YAML::Node sh;
  sh["enabled"] = shield.enabled;
  sh["horizon"] = shield.horizon_s;
  sh["margin"] = shield.margin_m;
  root["shield"] = sh;
  YAML::Node wp;
  wp["enabled"] = waypoints.enabled;
  wp["memory"] = waypoints.memory;
  wp["inflation"] = waypoints.inflation_m;
  wp["clearance"] = waypoints.clearance_m;
  wp["clearance_cost"] = waypoints.clearance_cost;
  wp["unknown_cost"] = waypoints.unknown_cost;
  wp["blocked_cost"] = waypoints.blocked_cost;
  wp["lookahead"] = waypoints.lookahead_m;
  wp["world_size"] = waypoints.world_size_m;
  root["waypoints"] = wp;
  YAML::Node tr;
  tr["enabled"] = tracker.enabled;
  tr["clearance"] = tracker.clearance_m;
  tr["horizon"] = tracker.horizon_m;
  tr["lookahead"] = tracker.lookahead_m;
  tr["turn"] = tracker.turn_deg;
  tr["speed"] = tracker.speed_mps;
  root["tracker"] = tr;
  root["env"] = env_node;
  return root;
}

}  // namespace drqn::nav

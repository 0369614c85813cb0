#include "drqn/nav/train_config.hpp"

#include "drqn/nav/policy.hpp"

#include <filesystem>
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
  throw Error("network: unknown preset '" + name + "' (drqn, dqn3, dqn1)");
}

void TrainConfig::validate() const {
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
  const auto& c = curriculum;
  if (c.window < 1) bad("curriculum.window", "must be >= 1");
  if (!(c.threshold > 0 && c.threshold <= 1)) bad("curriculum.threshold", "must be in (0, 1]");
  if (c.start_level < 0 || c.start_level > env.scenario.random.finalLevel()) {
    bad("curriculum.start_level", "must be a level of env.scenario.random (0.." +
                                      std::to_string(env.scenario.random.finalLevel()) + ")");
  }
  try {
    agent.network.validate();
    agent.validate();
    env.validate();
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
}

TrainConfig TrainConfig::fromYaml(const YAML::Node& root, const std::string& base_dir) {
  TrainConfig c;
  checkKeys(root, "", {"seed", "network", "architecture", "agent", "train", "curriculum", "env"});
  read(root, "", "seed", c.seed);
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
        n.convs.push_back({conv[0].as<int>(), conv[1].as<int>(), conv[2].as<int>()});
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
                         "double_q", "loss", "huber_delta", "grad_clip", "stored_state", "burn_in", "n_step"});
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

  const YAML::Node t = root["train"];
  checkKeys(t, "train", {"total_env_steps", "num_envs", "threads", "updates_per_step", "learning_starts",
                         "eval_every", "eval_episodes", "eval_level", "eval_seed", "checkpoint_every", "reward_scale",
                         "max_wall_s"});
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

  const YAML::Node cu = root["curriculum"];
  checkKeys(cu, "curriculum", {"enabled", "start_level", "window", "threshold"});
  read(cu, "curriculum", "enabled", c.curriculum.enabled);
  read(cu, "curriculum", "start_level", c.curriculum.start_level);
  read(cu, "curriculum", "window", c.curriculum.window);
  read(cu, "curriculum", "threshold", c.curriculum.threshold);

  c.env_node = root["env"] ? YAML::Clone(root["env"]) : YAML::Node(YAML::NodeType::Map);
  try {
    c.env = sim::EnvConfig::fromYaml(c.env_node, base_dir);
  } catch (const std::exception& e) {
    throw Error(std::string("env: ") + e.what());
  }
  c.agent.seed = c.seed;
  c.validate();
  return c;
}

TrainConfig TrainConfig::load(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": " + e.what());
  }
  try {
    return fromYaml(root, std::filesystem::path(path).parent_path().string());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

YAML::Node TrainConfig::toYaml() const {
  YAML::Node root;
  root["seed"] = seed;
  root["network"] = network;
  if (architecture_node) root["architecture"] = architecture_node;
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
  root["agent"] = a;
  YAML::Node t;
  t["total_env_steps"] = train.total_env_steps;
  t["num_envs"] = train.num_envs;
  t["threads"] = train.threads;
  t["updates_per_step"] = train.updates_per_step;
  t["learning_starts"] = train.learning_starts;
  t["eval_every"] = train.eval_every;
  t["eval_episodes"] = train.eval_episodes;
  t["eval_level"] = train.eval_level;
  t["eval_seed"] = train.eval_seed;
  t["checkpoint_every"] = train.checkpoint_every;
  t["reward_scale"] = train.reward_scale;
  t["max_wall_s"] = train.max_wall_s;
  root["train"] = t;
  YAML::Node cu;
  cu["enabled"] = curriculum.enabled;
  cu["start_level"] = curriculum.start_level;
  cu["window"] = curriculum.window;
  cu["threshold"] = curriculum.threshold;
  root["curriculum"] = cu;
  root["env"] = env_node;
  return root;
}

}  // namespace drqn::nav

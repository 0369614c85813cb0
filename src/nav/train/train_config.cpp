#include "drqn/nav/train/train_config.hpp"

#include "drqn/core/keys.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/robot.hpp"
#include "train_config_keys.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <type_traits>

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

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

using detail::ArchitectureKeys;
using detail::AgentKeys;
using detail::PpoKeys;
using detail::LoopKeys;
using detail::CurriculumKeys;

// Reads the keys of `node` onto the fields; absent keys keep their values.
struct SectionReader {
  const YAML::Node& node;
  std::string section;
  template <class T>
  void operator()(const char* key, T& field) {
    if constexpr (IsOptional<T>::value) {
      if (!node || !node[key]) return;
      typename T::value_type v{};
      read(node, section, key, v);
      field = v;
    } else {
      read(node, section, key, field);
    }
  }
  template <class E>
  void choice(const char* key, E& field, core::keys::Choices<E> choices) {
    if (!node || !node[key]) return;
    std::string text, names;
    read(node, section, key, text);
    for (const auto& [name, value] : choices) {
      if (text == name) {
        field = value;
        return;
      }
      names += (names.empty() ? "neither " : " nor ") + std::string(name);
    }
    bad(section + "." + key, "'" + text + "' is " + names);
  }
};

// Writes `key: value` into a map (an unset optional is left out).
struct SectionWriter {
  YAML::Node& out;
  template <class T>
  void operator()(const char* key, const T& field) {
    if constexpr (IsOptional<T>::value) {
      if (field) out[key] = *field;
    } else {
      out[key] = field;
    }
  }
  template <class E>
  void choice(const char* key, const E& field, core::keys::Choices<E> choices) {
    for (const auto& [name, value] : choices)
      if (field == value) out[key] = name;
  }
};

// Collects the keys of a table.
struct KeyLister {
  std::set<std::string> keys;
  template <class T>
  void operator()(const char* key, const T&) {
    keys.insert(key);
  }
  template <class E>
  void choice(const char* key, const E&, core::keys::Choices<E>) {
    keys.insert(key);
  }
};

// The keys of table T, and `extra` keys of the section.
template <class T>
std::set<std::string> keysOf(std::initializer_list<const char*> extra = {}) {
  typename T::Config c{};
  KeyLister l;
  T::visit(c, l);
  l.keys.insert(extra.begin(), extra.end());
  return l.keys;
}

// Reads section `name` of `root` through table T onto `config`, after checking its keys.
template <class T>
void readSection(const YAML::Node& root, const char* name, typename T::Config& config,
                 std::initializer_list<const char*> extra = {}) {
  const YAML::Node node = root[name];
  checkKeys(node, name, keysOf<T>(extra));
  SectionReader r{node, name};
  T::visit(config, r);
}

// Writes `config` through table T as a map.
template <class T>
YAML::Node writeSection(const typename T::Config& config) {
  YAML::Node out;
  SectionWriter w{out};
  T::visit(const_cast<typename T::Config&>(config), w);  // the writer only reads
  return out;
}

// C::fromYaml of section `name` (its own key table), any error as Error.
template <class C>
C readPart(const YAML::Node& root, const char* name) {
  try {
    return C::fromYaml(root[name]);
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
}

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

rl::DqnConfig TrainConfig::dqnAgent() const {
  rl::DqnConfig a = agent;
  a.teacher_margins = train.teacher == "oracle" && oracle.margin_scale_m > 0;
  if (a.mirror > 0 && a.mirror_actions.empty() && a.network.num_actions == perception::kNumActions)
    for (int i = 0; i < perception::kNumActions; ++i) {
      const perception::Velocity v = perception::actionVelocity(i);
      a.mirror_actions.push_back(perception::actionIndex(v.v_mps, -v.w_radps));
    }
  return a;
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
  if (a.learning_rate_final && !(*a.learning_rate_final > 0 && std::isfinite(*a.learning_rate_final)))
    bad("agent.learning_rate_final", "must be finite and > 0");
  if (a.learning_rate_decay_updates < 0)
    bad("agent.learning_rate_decay_updates", "must be >= 0 (0: constant agent.learning_rate)");
  if (!(a.gamma >= 0 && a.gamma < 1)) bad("agent.gamma", "must be in [0, 1)");
  if (a.batch_size < 1) bad("agent.batch_size", "must be >= 1");
  if (a.replay_capacity < static_cast<std::size_t>(a.batch_size)) {
    bad("agent.replay_capacity", "must be at least agent.batch_size");
  }
  if (!(a.replay_recent_share >= 0 && a.replay_recent_share <= 1)) bad("agent.replay_recent_share", "must be in [0, 1]");
  if (a.replay_recent_share > 0 && (a.replay_recent < 1 || a.replay_recent >= a.replay_capacity))
    bad("agent.replay_recent", "must be in [1, agent.replay_capacity) with agent.replay_recent_share > 0");
  if (a.target_period < 1 && !(a.tau > 0)) bad("agent.target_period", "must be >= 1 (or set tau)");
  if (!(a.tau >= 0 && a.tau <= 1)) bad("agent.tau", "must be in [0, 1]");
  if (!(a.average_tau >= 0 && a.average_tau <= 1)) bad("agent.average_tau", "must be in [0, 1]");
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
  if (!(a.mirror >= 0 && a.mirror <= 1)) bad("agent.mirror", "must be in [0, 1]");
  if (a.mirror > 0 && a.stored_state) bad("agent.mirror", "cannot be used with agent.stored_state");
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
    if (t.teacher != "oracle") {
      try {
        ControllerConfig::load(t.teacher);
      } catch (const std::exception& e) {
        bad("train.teacher", e.what());
      }
    }
  }
  if (t.teacher_steps < 0) bad("train.teacher_steps", "must be >= 0");
  if (!(t.teacher_floor >= 0 && t.teacher_floor <= 1)) bad("train.teacher_floor", "must be in [0, 1]");
  if (t.teacher_floor > 0 && t.teacher == "none") bad("train.teacher_floor", "needs train.teacher");
  if (oracle.margin_scale_m > 0 && t.teacher != "oracle") bad("oracle.margin_scale", "needs train.teacher: oracle");
  if (t.timeout_replay_steps < 0) bad("train.timeout_replay_steps", "must be >= 0");
  if (t.timeout_replay_steps > 0 && isPpo()) bad("train.timeout_replay_steps", "dqn only (ppo keeps no replay)");
  if (t.sync_every < 1) bad("train.sync_every", "must be >= 1");
  if (!(t.actor_timeout_s > 0)) bad("train.actor_timeout_s", "must be > 0");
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
      dqnAgent().validate();
    }
    env.validate();
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
}

TrainConfig TrainConfig::fromYaml(const YAML::Node& root, const std::string& base_dir) {
  TrainConfig c;
  checkKeys(root, "", {"seed", "algorithm", "network", "architecture", "agent", "ppo", "train", "curriculum", "shield", "waypoints", "tracker", "oracle", "env"});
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
  checkKeys(arch, "architecture", keysOf<ArchitectureKeys>({"convs"}));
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
    SectionReader r{arch, "architecture"};
    ArchitectureKeys::visit(n, r);
    c.architecture_node = YAML::Clone(arch);
  }

  readSection<AgentKeys>(root, "agent", c.agent);
  readSection<PpoKeys>(root, "ppo", c.ppo);

  const YAML::Node t = root["train"];
  if (c.algorithm == "ppo" && t) {
    for (const char* key : {"updates_per_step", "learning_starts"}) {
      if (t[key]) bad(std::string("train.") + key, "a DQN setting; PPO updates after every ppo.rollout_steps");
    }
  }
  readSection<LoopKeys>(root, "train", c.train, {"eval_families"});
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

  readSection<CurriculumKeys>(root, "curriculum", c.curriculum);

  c.shield = readPart<ShieldConfig>(root, "shield");
  if (c.shield.enabled && c.algorithm == "ppo") throw Error("shield.enabled: the shield needs algorithm dqn (Q-values)");
  c.waypoints = readPart<WaypointConfig>(root, "waypoints");
  c.tracker = readPart<TrackerConfig>(root, "tracker");
  c.oracle = readPart<OracleConfig>(root, "oracle");
  if (root["oracle"] && c.train.teacher != "oracle") throw Error("oracle: the oracle's settings need train.teacher: oracle");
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
    root["ppo"] = writeSection<PpoKeys>(ppo);
  } else {
    root["agent"] = writeSection<AgentKeys>(agent);
  }
  YAML::Node t = writeSection<LoopKeys>(train);
  // Keys of the other algorithm or left at "off" are not written.
  if (isPpo()) {
    t.remove("updates_per_step");
    t.remove("learning_starts");
  }
  if (train.init_model.empty()) t.remove("init_model");
  if (train.timeout_replay_steps == 0) t.remove("timeout_replay_steps");
  if (!train.init_model_refilter) t.remove("init_model_refilter");
  if (train.teacher == "none") {
    t.remove("teacher");
    t.remove("teacher_steps");
    t.remove("teacher_floor");
  }
  if (!train.eval_families.empty()) {
    YAML::Node f(YAML::NodeType::Sequence);
    for (auto family : train.eval_families) f.push_back(sim::toString(family));
    t["eval_families"] = f;
  }
  root["train"] = t;
  root["curriculum"] = writeSection<CurriculumKeys>(curriculum);
  root["shield"] = core::keys::write(shield);
  root["waypoints"] = core::keys::write(waypoints);
  root["tracker"] = core::keys::write(tracker);
  if (train.teacher == "oracle") root["oracle"] = core::keys::write(oracle);
  root["env"] = env_node;
  return root;
}

}  // namespace drqn::nav

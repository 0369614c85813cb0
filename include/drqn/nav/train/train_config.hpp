/// @file train_config.hpp  The training configuration (one YAML file): environment, agent,
/// training loop and curriculum. Every hyper-parameter lives here; nothing is hard-coded.
#pragma once

#include "drqn/nav/control/shield.hpp"
#include "drqn/nav/control/waypoint.hpp"
#include "drqn/nav/train/oracle.hpp"

#include "drqn/rl/dqn_agent.hpp"
#include "drqn/rl/ppo_agent.hpp"
#include "drqn/sim/env.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <string>
#include <vector>

namespace drqn::nav {

/// The training loop. Steps count environment steps over all environments.
struct LoopConfig {
  std::int64_t total_env_steps = 1000000;
  int num_envs = 8;                  ///< environments stepped together
  int threads = 2;                   ///< worker threads for stepping and for the learner's GEMM
  double updates_per_step = 0.02;    ///< replay ratio: gradient updates per environment step
  std::int64_t learning_starts = 5000;   ///< environment steps before the first update
  std::int64_t eval_every = 25000;   ///< environment steps between held-out evaluations (0: never)
  int eval_episodes = 50;            ///< held-out episodes per evaluation
  int eval_level = -1;               ///< random family's level of the evaluations; -1: the final one
  std::uint64_t eval_seed = 1000000; ///< first held-out seed (training seeds never reach it)
  std::int64_t checkpoint_every = 25000;  ///< environment steps between checkpoints (0: never)
  double reward_scale = 1.0;         ///< rewards are multiplied by this before they are stored
  double max_wall_s = 0.0;           ///< stop (with a checkpoint) after this wall time; 0: no limit
  /// Shares of the training episodes drawn from the office-like and coffee-like generators
  /// (random family only; the rest are random-family episodes at the curriculum's level, which
  /// alone count for the curriculum). Their seeds come from the training stream, never 0…199.
  double office_share = 0.0;
  double coffee_share = 0.0;
  /// The shares apply only once the curriculum has reached the random family's final level
  /// (from the start when the curriculum is off), so that they do not slow the curriculum.
  bool mix_after_curriculum = false;
  /// Families of the held-out evaluations, eval_episodes each, pooled into one row of
  /// eval.csv (the best model is judged on all of them); empty: env.scenario's family alone.
  std::vector<sim::Family> eval_families;
  /// A model file (docs/model-format.md) whose weights start the online and target networks
  /// (fine-tuning; dqn only; a relative path is taken from the configuration file's folder,
  /// like env.scenario.file, and resolved to an absolute one); empty:
  /// the networks start from the seed. A resumed run continues from its checkpoint instead.
  std::string init_model;
  /// Fine-tuning onto another outlier filter: init_model may have been trained with other
  /// env.pipeline sor_k / sor_std than this run's (the costmap kind must still match).
  bool init_model_refilter = false;
  /// A teacher that labels every training step with its action (DAgger, DQfD; dqn only):
  /// `none`, or a controller preset or file (`hybrid`: docs/controller.md) with the
  /// straight-to-goal policy inside, so that it needs no network. Its label goes into the
  /// replay beside the step (agent.margin_weight turns the large-margin loss on).
  std::string teacher = "none";
  /// The teacher drives a step with probability max(teacher_floor, 1 − env_steps / teacher_steps)
  /// (falling to teacher_floor over the first teacher_steps environment steps; the student
  /// drives the rest, ε-greedy); 0: the teacher only labels (and drives teacher_floor of the steps).
  std::int64_t teacher_steps = 0;
  /// The share of the steps the teacher keeps driving once its share has fallen to it (the
  /// DAgger mixture's floor, β ≥ teacher_floor); with teacher_steps 0, its share from the start.
  /// 0: the student drives alone after teacher_steps. In [0, 1].
  double teacher_floor = 0.0;
  /// A timeout episode puts only its last timeout_replay_steps steps into the replay (dqn only),
  /// so that the steps of an episode stuck until the time limit do not outnumber the others'; 0:
  /// every step.
  std::int64_t timeout_replay_steps = 0;
  /// Under MPI (docs/scale-out.md): the learner sends its weights to the actors every
  /// sync_every updates, and stops the run (with a checkpoint) when an actor has sent
  /// nothing for actor_timeout_s seconds.
  std::int64_t sync_every = 50;
  double actor_timeout_s = 120.0;
};

/// Curriculum over the random family's levels: level up when the success rate over the last
/// `window` training episodes of the current level reaches `threshold`. Disabled, training
/// stays at env.scenario.level.
struct CurriculumConfig {
  bool enabled = true;
  int start_level = 0;
  int window = 100;
  double threshold = 0.8;
};

/// PPO settings (algorithm: ppo): rl::PpoConfig's, the rollout counted per environment.
struct PpoTrainConfig {
  /// network, optimizer, gamma, lambda, clip, value/entropy coefficients, epochs, minibatch,
  /// grad_clip, normalize_advantages; its horizon and seed are set by TrainConfig::ppoAgent().
  rl::PpoConfig agent;
  int rollout_steps = 256;  ///< steps of every environment between two updates
};

struct TrainConfig {
  std::uint64_t seed = 0;
  /// dqn: double (dueling) DQN / DRQN from the sequence replay (the `agent` section);
  /// ppo: PPO on rollouts of all environments (the `ppo` section).
  std::string algorithm = "dqn";
  std::string network = "drqn";  ///< preset: drqn | dqn3 | dqn1 (dqn), ppo3 | ppo1 (ppo)
  rl::DqnConfig agent;
  PpoTrainConfig ppo;
  LoopConfig train;
  CurriculumConfig curriculum;
  /// The action shield (docs/shield.md): the behaviour policy, the held-out evaluations and the
  /// saved model act through it (dqn only).
  ShieldConfig shield;
  /// Steering by the waypoint planner (docs/waypoints.md): every observation the agent acts on
  /// and learns from, in training and in the held-out evaluations, carries the waypoint's
  /// bearing; the saved model records it, and drqn-eval then steers it the same way.
  WaypointConfig waypoints;
  /// The passage tracker (docs/waypoints.md, "Narrow passages"; needs waypoints, dqn): where the
  /// path ahead is narrow, the tracker's action is taken instead of the greedy one (exploring
  /// steps stay random) and learned from; the saved model records it.
  TrackerConfig tracker;
  /// The oracle teacher's parameters (`oracle {...}`; only with train.teacher: oracle).
  OracleConfig oracle;
  sim::EnvConfig env;

  bool isPpo() const { return algorithm == "ppo"; }
  /// The network trained: agent.network (dqn) or ppo.agent.network (ppo).
  const rl::NetworkConfig& networkConfig() const { return isPpo() ? ppo.agent.network : agent.network; }
  /// The PpoAgent's configuration: ppo.agent with horizon = rollout_steps · num_envs and the seed.
  rl::PpoConfig ppoAgent() const;
  /// The DqnAgent's configuration: agent with, when agent.mirror > 0, the robot's mirror table
  /// (action (v, ω) ↔ (v, −ω)) as mirror_actions.
  rl::DqnConfig dqnAgent() const;
  /// Throws Error naming the first bad key or value.
  void validate() const;
  /// Whether training episodes are drawn from the other families at curriculum level `level`
  /// (train.office_share / coffee_share, gated by train.mix_after_curriculum).
  bool mixesFamilies(int level) const;
  /// Parses the file layout of data/configs/*.yaml: seed, algorithm, network, architecture,
  /// agent {...} (dqn) or ppo {...} (ppo), train {...}, curriculum {...}, shield {...},
  /// waypoints {...}, tracker {...}, oracle {...}, env {...}
  /// (sim::EnvConfig keys). Unknown keys, wrong types, values out of range and settings of the
  /// other algorithm throw Error naming the key ("agent.learning_rate: ...").
  static TrainConfig fromYaml(const YAML::Node& root, const std::string& base_dir = ".");
  /// Reads a file; `inherit: other.yaml` (relative to the file) merges that file's map under
  /// this one's keys (maps key by key, other values replaced), chains allowed. Errors name the
  /// file and line that hold the key; a cycle is an error naming the files.
  static TrainConfig load(const std::string& path);
  /// The resolved configuration: every agent, train and curriculum value, and the env section
  /// as given (its absent keys take DESIGN.md's defaults).
  YAML::Node toYaml() const;

  YAML::Node env_node;           ///< the env section as read (for toYaml)
  YAML::Node architecture_node;  ///< the architecture section as read, if any
};

/// Network presets by name: "drqn" (the paper's), "dqn3" (3 maps as channels), "dqn1", and the
/// actor-critics "ppo3" (3 maps as channels, the paper's improved PPO) and "ppo1".
rl::NetworkConfig networkPreset(const std::string& name);

}  // namespace drqn::nav

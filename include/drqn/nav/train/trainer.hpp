/// @file trainer.hpp  The training loop of drqn-train: N environments stepped on worker
/// threads with ε-greedy actions of the online network, whole episodes stored in the
/// agent's sequence replay, gradient updates at a fixed replay ratio, the curriculum over the
/// random family's levels, held-out evaluations, checkpoints that resume exactly. With
/// algorithm: ppo the same loop samples actions from the policy, collects ppo.rollout_steps
/// steps of every environment and runs a PPO update on them.
#pragma once

#include "drqn/nav/eval/evaluate.hpp"
#include "drqn/nav/train/train_config.hpp"

#include "drqn/rl/curriculum.hpp"

#include <atomic>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace drqn::nav {
namespace distributed {
class Comm;
}
namespace detail {
struct FinishedEpisode;
}

/// The scenario family of a training episode: a uniform draw from its seed against
/// train.office_share and train.coffee_share (Office below the first, Coffee below their sum,
/// Random above). Deterministic in the seed.
sim::Family trainingFamily(std::uint64_t episode_seed, double office_share, double coffee_share);

/// One finished training episode (a row of log.csv).
struct EpisodeLog {
  std::int64_t env_steps = 0;  ///< environment steps when it ended
  std::int64_t episode = 0;
  int level = 0;
  double episode_return = 0.0;  ///< unscaled reward
  bool success = false, collision = false, timeout = false;
  int length = 0;
  double epsilon = 0.0;     ///< exploration rate (DQN); NaN for PPO, which samples its policy
  /// Over the updates since the previous logged episode (NaN: none). DQN: TD loss and mean
  /// Q(s, a); PPO: the clipped objective (policy + value_coef·value − entropy_coef·entropy
  /// terms) and the mean critic value V(s) of the rollout.
  double mean_loss = 0.0;
  double mean_q = 0.0;
  int rank = 0;  ///< the MPI rank of the actor that played it (0: one process)
  double wall_s = 0.0;
};

/// One held-out evaluation (a row of eval.csv).
struct EvalLog {
  std::int64_t env_steps = 0;
  std::int64_t updates = 0;
  int level = 0;  ///< training level at the time
  Metrics metrics;
  double wall_s = 0.0;
};

/// What the trainer reports while it runs (progress bar, logs).
struct Progress {
  std::int64_t env_steps = 0, total_env_steps = 0, episodes = 0, updates = 0;
  int level = 0;
  double recent_success = 0.0;  ///< over the curriculum window at this level
  double epsilon = 0.0, loss = 0.0, steps_per_s = 0.0, wall_s = 0.0;
  double best_eval_success = -1.0;
  /// Share of the teacher's labels that the online network's greedy action matched in recent
  /// updates (a moving average over about 100 updates); NaN without labels.
  double teacher_fit = std::numeric_limits<double>::quiet_NaN();
};

class Trainer {
 public:
  /// Prepares `out_dir`: a fresh run refuses a directory that already holds a run
  /// (checkpoint.bin or log.csv) unless `resume`; resume restores the last checkpoint
  /// (checkpoint.bin, trainer_state.yaml and, for PPO and stored-state runs, slots.bin with
  /// the partial rollouts and the carried LSTM states). Throws Error on a bad directory or a
  /// checkpoint of another configuration or algorithm.
  ///
  /// With `comm` naming more than one process (an MPI run, docs/scale-out.md), rank 0 is the
  /// learner (replay, updates, evaluations, checkpoints, logs: everything above) and the other
  /// ranks are actors that touch no file: each steps train.num_envs environments with the
  /// weights the learner sends every train.sync_every updates and sends it each finished
  /// episode. A DQN run only (PPO and stored-state acting are refused).
  Trainer(const TrainConfig& config, const std::string& out_dir, bool resume, distributed::Comm* comm = nullptr);
  ~Trainer();

  /// Runs until total_env_steps, max_wall_s or `stop` (checked every vector step; a
  /// checkpoint is written before returning in every case). `report` is called about
  /// every `report_every_s` seconds and at the end. Under MPI every rank calls it: the
  /// learner returns when the run ends, an actor when the learner tells it to stop. An actor
  /// silent for train.actor_timeout_s makes the learner write a checkpoint and throw Error
  /// naming its rank.
  void run(const std::atomic<bool>& stop, const std::function<void(const Progress&)>& report,
           double report_every_s = 0.5);

  const std::vector<EpisodeLog>& episodes() const { return episodes_; }
  const std::vector<EvalLog>& evaluations() const { return evals_; }
  /// The DQN agent; throws Error for a PPO run.
  const rl::DqnAgent& agent() const;
  /// The network that acts: the DQN agent's policy() (its online network, or their weight average
  /// with agent.average_tau > 0) or the PPO policy.
  const rl::Network<float>& network() const;
  /// Writes network() as a model file with the metadata drqn-eval reads (agent, counters,
  /// stored_state, the costmap's 2D slice), as model.bin is written.
  void saveModel(const std::string& path) const;
  Progress progress() const;

 private:
  struct EnvSlot;
  double epsilon() const;  ///< the linear exploration schedule at the current step count
  void startEpisode(EnvSlot& slot, int level);
  void stepSlots(std::size_t begin, std::size_t end, std::size_t stride);
  void finishEpisode(const detail::FinishedEpisode& episode);
  void dqnUpdate();  ///< one DQN update, its loss logged, one update of debt paid
  /// The held-out evaluation and the checkpoint whose step counts have come; true if any ran.
  bool evaluateAndCheckpointWhenDue();
  /// The end of run(): the final evaluation (at the budget), the checkpoint, the last report.
  void finishRun(std::int64_t steps_at_start, const std::function<void(const Progress&)>& report);
  Progress progressSince(std::int64_t steps_at_start) const;  ///< with the step rate since then
  // MPI (trainer_mpi.cpp): the learner's and the actors' loops and their messages.
  void runLearner(const std::atomic<bool>& stop, const std::function<void(const Progress&)>& report,
                  double report_every_s);
  void runActor(const std::atomic<bool>& stop);
  std::vector<std::uint8_t> weightsMessage(int actor) const;
  void applyWeights(const std::vector<std::uint8_t>& bytes, bool start);
  /// The seed of an actor's episodes and exploration: the configuration's seed for rank 0.
  std::uint64_t slotSeed() const;
  void ppoUpdate();
  void evaluate();
  void writeCheckpoint();
  void restoreCheckpoint();
  void initFromModel(const std::string& path);
  void writeSlotState(const std::string& path) const;
  void readSlotState(const std::string& path);
  void appendLogs();
  void writeCurve() const;
  std::int64_t updates() const;
  WaypointConfig waypointConfig() const;  ///< config_.waypoints with the robot's control period
  /// The share of steps the teacher drives now (train.teacher_steps, train.teacher_floor).
  double teacherShare() const;
  /// The teacher's action for the slot's observation, recorded with the step; -1 without one.
  int teacherLabel(EnvSlot& slot);

  TrainConfig config_;
  std::string out_dir_;
  distributed::Comm* comm_ = nullptr;  ///< the MPI run, when there is one of more than one process
  int rank_ = 0;
  /// An actor's copy of the learner's online network (actors keep no agent and no replay).
  std::unique_ptr<rl::Network<float>> acting_;
  /// The learner's count of the episodes each actor slot has sent ("rank.slot" → next index):
  /// a resumed run's actors start their slots there.
  std::map<std::string, std::uint64_t> actor_episodes_;
  std::unique_ptr<rl::DqnAgent> agent_;
  std::unique_ptr<rl::PpoAgent> ppo_;
  std::optional<ActionShield> shield_;  ///< config_.shield, when enabled
  std::vector<std::unique_ptr<EnvSlot>> slots_;
  std::int64_t env_steps_ = 0;
  double update_debt_ = 0.0;
  /// The random family's level of new episodes; with curriculum.enabled it records the
  /// random-family episodes that finished at its level.
  std::optional<rl::Curriculum> curriculum_;
  std::vector<EpisodeLog> episodes_;
  std::vector<EvalLog> evals_;
  std::size_t episodes_logged_ = 0, evals_logged_ = 0;
  double best_eval_ = -std::numeric_limits<double>::infinity();  ///< the first evaluation always saves model.bin
  double loss_sum_ = 0.0, q_sum_ = 0.0;
  int loss_count_ = 0;
  double last_loss_ = 0.0;
  double teacher_fit_ = std::numeric_limits<double>::quiet_NaN();  // Progress::teacher_fit (not checkpointed)
  double wall_offset_s_ = 0.0;  ///< wall time of earlier runs of this directory
  double start_wall_ = 0.0;
  std::int64_t next_eval_ = 0, next_checkpoint_ = 0;
};

}  // namespace drqn::nav

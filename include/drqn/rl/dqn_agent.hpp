/// @file Double (dueling) DQN / DRQN agent: online and target networks, ε-greedy acting,
/// sequence replay, double-Q targets, checkpoints that resume exactly.
#pragma once

#include "drqn/rl/network.hpp"
#include "drqn/rl/optim.hpp"
#include "drqn/rl/policy.hpp"
#include "drqn/rl/replay.hpp"

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace drqn::rl {

enum class LossKind { Huber, Mse };

/// Agent hyper-parameters; defaults are Table 1 of the paper where it gives them.
struct DqnConfig {
  NetworkConfig network = drqnConfig();
  OptimizerConfig optimizer;     ///< Adam, lr 1e-3
  double gamma = 0.97;
  /// Steps of the bootstrapped return: y = Σ_{k<n} γ^k r_{t+k} + γ^n max Q(s_{t+n}); 1 is the
  /// paper's one-step target.
  int n_step = 1;
  int batch_size = 1024;
  std::size_t replay_capacity = 200000;
  /// A share replay_recent_share of each batch is drawn from the newest replay_recent frames,
  /// the rest from the whole replay (ReplayConfig::recent); 0: uniform over the replay.
  std::size_t replay_recent = 0;
  double replay_recent_share = 0.0;
  int target_period = 500;       ///< updates between target copies (the authors' code), when tau == 0
  double tau = 0.0;              ///< > 0: Polyak update target ← (1−τ)·target + τ·online after every update
  /// > 0: an exponential moving average of the online weights, average ← (1−τ)·average +
  /// τ·online after every update (τ = average_tau), is the agent's policy: it acts, and it is
  /// what policy() and saveModel() give (Polyak–Ruppert averaging). 0: the online network is.
  double average_tau = 0.0;
  double epsilon_start = 1.0;
  double epsilon_end = 0.1;
  std::int64_t epsilon_decay_steps = 100000;  ///< env steps of the linear 1 → 0.1 schedule
  bool double_q = true;          ///< a* from the online network, its value from the target
  LossKind loss = LossKind::Huber;
  double huber_delta = 1.0;
  double grad_clip = 10.0;       ///< global gradient-norm clip; 0 disables
  /// R2D2 option (LSTM networks only): act with the LSTM state carried through the episode,
  /// store it in the replay, and start every training window from the stored state after
  /// `burn_in` steps run without gradient. false: the paper's zero-state windows.
  bool stored_state = false;
  int burn_in = 0;
  /// DQfD's large-margin loss (Hester et al. 2018) on the steps a teacher labelled:
  /// J_E = max_a [Q(s, a) + l(a_E, a)] − Q(s, a_E), l = `margin` for a ≠ a_E and 0 for a_E,
  /// added to the TD loss with weight marginWeight(updates) (largeMarginLoss()). The weight
  /// fades linearly from margin_weight to margin_weight_final over margin_decay_updates
  /// updates (0: constant margin_weight). margin_weight 0: off (the update is the plain TD one).
  double margin = 0.8;
  double margin_weight = 0.0;
  std::optional<double> margin_weight_final;  ///< unset: margin_weight
  std::int64_t margin_decay_updates = 0;
  /// The optimizer's learning rate goes linearly from optimizer.learning_rate to
  /// learning_rate_final over learning_rate_decay_updates updates, then stays there (0: constant).
  std::optional<double> learning_rate_final;  ///< unset: optimizer.learning_rate
  std::int64_t learning_rate_decay_updates = 0;
  /// Weight of the n-step TD loss. 0: the update is the large-margin loss alone, on the labelled
  /// samples (behaviour cloning of the teacher, DAgger when the student drives), and the windows
  /// at the bootstrap frames are not run; it then needs margin_weight > 0.
  double td_weight = 1.0;
  /// Probability that a sampled window's velocity inputs (state entries 2 and 3, v and ω, at
  /// every step of the window) are replaced by those of another sample of the minibatch, drawn
  /// at random, for the update's loss. Under ideal kinematics the velocities are the previous
  /// action, which a teacher's labels correlate with; shuffled, they stop standing in for the
  /// map and the goal (the past-motion dropout of ChauffeurNet, Bansal et al. 2018). 0: off.
  /// Needs state_dim >= 4.
  double velocity_shuffle = 0.0;
  /// Probability that a sampled window is mirrored left ↔ right for the update: every map's
  /// columns reversed, the goal bearing and ω (state entries 1 and 3) negated, and the taken and
  /// the teacher's actions replaced by their mirror images (mirror_actions), at the sampled and
  /// at the bootstrap frames alike. A mirrored episode is one of the mirrored world, so the
  /// update sees twice the layouts and the greedy policy learns to be symmetric. 0: off. Needs
  /// state_dim >= 4, mirror_actions, and no stored_state (stored LSTM states are unmirrored).
  double mirror = 0.0;
  /// Labels come with the teacher's margin for every action (observe()'s `margins`, bytes, 255 =
  /// `margin`): in the large-margin loss an action a ≠ a_E must trail the label by
  /// margin · m_a / 255, so that an action the teacher rates nearly as good is barely pushed down
  /// and one it rates bad (a collision) by the whole margin. false: every a ≠ a_E by `margin`.
  bool teacher_margins = false;
  /// mirror_actions[a]: the action that is a's mirror image (an involution over num_actions
  /// actions); empty when mirror is 0.
  std::vector<int> mirror_actions;
  std::uint64_t seed = 0;
  /// Throws ConfigError naming the first bad value.
  void validate() const;
  /// Weight of the large-margin loss in the update that follows `updates` updates.
  double marginWeight(std::int64_t updates) const;
  /// Learning rate of the update that follows `updates` updates.
  double learningRate(std::int64_t updates) const;
};

/// Diagnostics of one update.
struct UpdateStats {
  double loss = 0;
  double grad_norm = 0;  ///< before clipping
  double mean_q = 0;     ///< mean Q(s, a) of the sampled actions
  double margin_loss = 0;  ///< large-margin loss J_E averaged over the batch (0 when its weight is 0)
  int labelled = 0;        ///< samples of the batch with a teacher label (counted when the weight is > 0)
  int agreed = 0;          ///< of those, the ones whose greedy action (before the step) is the teacher's
};

/// DQfD large-margin loss over the labelled columns of q (A, B), averaged over all B columns:
///   L = (1/B) Σ_{b: teacher_b ≥ 0} [max_a (q(a, b) + margin·[a ≠ teacher_b]) − q(teacher_b, b)]
/// (teacher_b = −1: no label, no loss). Writes dL/dq into dq (A, B): +1/B at the maximising
/// action, −1/B at the teacher's (nothing when the teacher's action is the maximiser, i.e. it
/// leads every other action by at least the margin). Ties go to the lowest action index.
/// `labelled` (optional) receives the number of labelled columns, `agreed` (optional) the number
/// of those whose greedy action (argmax q, ties to the lowest index) is the teacher's. Throws ShapeError when
/// teacher.size() != B and Error for a label outside [−1, A).
/// margins (optional, A × B): per-action margins that replace `margin` (margin·[a ≠ teacher_b]
/// becomes margins(a, b)·[a ≠ teacher_b]); ShapeError when not A × B.
template <typename S>
S largeMarginLoss(const Matrix<S>& q, const std::vector<int>& teacher, S margin, Matrix<S>& dq,
                  int* labelled = nullptr, int* agreed = nullptr, const Matrix<S>* margins = nullptr);

/// The learning agent. Typical loop (the driver's):
///   agent.beginEpisode(f0);
///   while (!done) { a = agent.act(); … env.step(a) …; agent.observe(a, r, terminal, f1); }
///   for (k …) agent.update();            // when agent.canUpdate()
class DqnAgent {
 public:
  explicit DqnAgent(const DqnConfig& config);
  const DqnConfig& config() const { return config_; }

  /// Starts an episode with its first frame. Throws ObservationError for a wrong-size frame.
  void beginEpisode(const Frame& first);
  /// ε-greedy action on the current history (explore = false: greedy, counts no step).
  /// Each exploring call counts one environment step for the ε schedule.
  int act(bool explore = true);
  /// Records the transition (last frame, action, reward, terminal flag, next frame) in the
  /// replay and pushes the next frame into the history. terminal: success or collision (no
  /// bootstrap); a timeout is not terminal — start the next episode with beginEpisode().
  /// teacher: the teacher's action at the last frame (a label for the large-margin loss), −1
  /// for none; throws Error outside [−1, num_actions). margins: with teacher_margins, the
  /// teacher's num_actions margin bytes for this step (null: all 255); ignored otherwise.
  void observe(int action, float reward, bool terminal, const Frame& next, int teacher = -1,
               const std::uint8_t* margins = nullptr);
  /// True once the replay holds at least batch_size frames.
  bool canUpdate() const;
  /// One gradient step on a sampled minibatch. Throws Error if the replay is empty.
  UpdateStats update();

  /// Current exploration rate.
  double epsilon() const;
  std::int64_t envSteps() const { return env_steps_; }
  std::int64_t updates() const { return updates_; }
  std::int64_t episodes() const { return episodes_; }
  const Network<float>& online() const { return online_; }
  const Network<float>& target() const { return target_; }
  /// The network that acts and is saved: the weight average with average_tau > 0, else online().
  const Network<float>& policy() const { return average_ ? *average_ : online_; }
  Network<float>& online() { return online_; }
  const SequenceReplay& replay() const { return replay_; }
  /// Q-values (A, 1) of the last act().
  const Matrix<float>& lastQ() const { return sel_.output(); }

  /// Double-DQN targets y_i = r_i + γ(1 − terminal_i)·q_target(i, argmax_a q_online(i, a))
  /// (or max_a q_target without double_q). q_*: (A, B).
  static void targets(const Matrix<float>& q_online_next, const Matrix<float>& q_target_next,
                      const std::vector<TransitionRef>& batch, double gamma, bool double_q, Vector<float>& y);

  /// Starts the online, target (and average) networks from `net`'s parameters (fine-tuning); throws
  /// ConfigError when its architecture is not this agent's.
  void initParameters(const Network<float>& net);
  /// Writes policy() as a model file.
  void saveModel(const std::string& path) const;
  /// Writes networks, optimizer state, counters, generator states and (optionally) the replay.
  void saveCheckpoint(const std::string& path, bool include_replay = true) const;
  /// Restores saveCheckpoint(). The agent must have been built with the same config; throws
  /// FormatError when the file does not match it. Without the replay in the file, the replay
  /// restarts empty.
  void loadCheckpoint(const std::string& path);

 private:
  /// next: windows ending at each sample's bootstrap frame (index + steps), else at index.
  void fillWindows(Workspace<float>& ws, bool next, int first_step, int steps);
  void burnIn(const Network<float>& net, bool next, Matrix<float>& h, Matrix<float>& c);
  /// velocity_shuffle on the first `steps` steps of ws's windows (draws from rng_).
  void shuffleVelocities(Workspace<float>& ws, int steps);
  /// Whether sample b of the current update is mirrored.
  bool flipped(int b) const { return !mirrored_.empty() && mirrored_[static_cast<std::size_t>(b)]; }
  /// The taken action of sample b as the update sees it (its mirror image when mirrored).
  int action(int b) const;
  DqnConfig config_;
  Network<float> online_, target_;
  std::optional<Network<float>> average_;  // with average_tau > 0
  Optimizer opt_;
  SequenceReplay replay_;
  ActionSelector sel_;
  Rng rng_;
  std::int64_t env_steps_ = 0, updates_ = 0, episodes_ = 0;
  std::vector<TransitionRef> batch_;
  std::vector<int> teacher_;
  std::vector<char> mirrored_;  // per sample of the current update
  Workspace<float> ws_cur_, ws_next_, ws_tgt_, ws_burn_;
  Matrix<float> h0_, c0_, h0n_, c0n_, h0t_, c0t_, dq_, dq_margin_, velocities_, margins_;
  Vector<float> y_, pred_, grad_;
};

}  // namespace drqn::rl

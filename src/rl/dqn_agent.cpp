/// @file Double DQN / DRQN agent.
#include "drqn/rl/dqn_agent.hpp"

#include "checkpoint_detail.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace drqn::rl {

void DqnConfig::validate() const {
  network.validate();
  if (network.kind != NetworkKind::QNetwork) throw ConfigError("DqnConfig: network must be a Q-network");
  if (!(gamma >= 0 && gamma <= 1)) throw ConfigError("DqnConfig: gamma must be in [0, 1], got " + std::to_string(gamma));
  if (batch_size < 1) throw ConfigError("DqnConfig: batch_size must be >= 1");
  if (n_step < 1) throw ConfigError("DqnConfig: n_step must be >= 1, got " + std::to_string(n_step));
  if (target_period < 1) throw ConfigError("DqnConfig: target_period must be >= 1");
  if (!(tau >= 0 && tau <= 1)) throw ConfigError("DqnConfig: tau must be in [0, 1]");
  if (!(average_tau >= 0 && average_tau <= 1))
    throw ConfigError("DqnConfig: average_tau must be in [0, 1], got " + std::to_string(average_tau));
  if (!(epsilon_start >= 0 && epsilon_start <= 1 && epsilon_end >= 0 && epsilon_end <= 1))
    throw ConfigError("DqnConfig: epsilon values must be in [0, 1]");
  if (epsilon_decay_steps < 1) throw ConfigError("DqnConfig: epsilon_decay_steps must be >= 1");
  if (!(huber_delta > 0)) throw ConfigError("DqnConfig: huber_delta must be > 0");
  if (grad_clip < 0) throw ConfigError("DqnConfig: grad_clip must be >= 0");
  if (burn_in < 0) throw ConfigError("DqnConfig: burn_in must be >= 0");
  if ((stored_state || burn_in > 0) && network.lstm_hidden == 0)
    throw ConfigError("DqnConfig: stored_state / burn_in need an LSTM network");
  if (burn_in > 0 && !stored_state) throw ConfigError("DqnConfig: burn_in needs stored_state");
  if (!(margin >= 0 && std::isfinite(margin)))
    throw ConfigError("DqnConfig: margin must be finite and >= 0, got " + std::to_string(margin));
  if (!(margin_weight >= 0 && std::isfinite(margin_weight)))
    throw ConfigError("DqnConfig: margin_weight must be finite and >= 0, got " + std::to_string(margin_weight));
  if (margin_weight_final && !(*margin_weight_final >= 0 && std::isfinite(*margin_weight_final)))
    throw ConfigError("DqnConfig: margin_weight_final must be finite and >= 0, got " +
                      std::to_string(*margin_weight_final));
  if (!(td_weight >= 0 && std::isfinite(td_weight)))
    throw ConfigError("DqnConfig: td_weight must be finite and >= 0, got " + std::to_string(td_weight));
  if (td_weight == 0 && !(margin_weight > 0))
    throw ConfigError("DqnConfig: td_weight 0 needs margin_weight > 0 (the update would have no loss)");
  if (!(replay_recent_share >= 0 && replay_recent_share <= 1))
    throw ConfigError("DqnConfig: replay_recent_share must be in [0, 1], got " + std::to_string(replay_recent_share));
  if (replay_recent_share > 0 && (replay_recent < 1 || replay_recent >= replay_capacity))
    throw ConfigError("DqnConfig: replay_recent must be in [1, replay_capacity) with replay_recent_share > 0, got " +
                      std::to_string(replay_recent));
  if (!(velocity_shuffle >= 0 && velocity_shuffle <= 1))
    throw ConfigError("DqnConfig: velocity_shuffle must be in [0, 1], got " + std::to_string(velocity_shuffle));
  if (velocity_shuffle > 0 && network.state_dim < 4)
    throw ConfigError("DqnConfig: velocity_shuffle needs the velocities at state entries 2 and 3, but state_dim is " +
                      std::to_string(network.state_dim));
  if (!(mirror >= 0 && mirror <= 1))
    throw ConfigError("DqnConfig: mirror must be in [0, 1], got " + std::to_string(mirror));
  if (mirror > 0) {
    if (network.state_dim < 4)
      throw ConfigError("DqnConfig: mirror needs the bearing and ω at state entries 1 and 3, but state_dim is " +
                        std::to_string(network.state_dim));
    if (stored_state) throw ConfigError("DqnConfig: mirror cannot be used with stored_state");
    if (static_cast<int>(mirror_actions.size()) != network.num_actions)
      throw ConfigError("DqnConfig: mirror needs mirror_actions for " + std::to_string(network.num_actions) +
                        " actions, got " + std::to_string(mirror_actions.size()));
    for (int a = 0; a < network.num_actions; ++a) {
      const int m = mirror_actions[static_cast<std::size_t>(a)];
      if (m < 0 || m >= network.num_actions || mirror_actions[static_cast<std::size_t>(m)] != a)
        throw ConfigError("DqnConfig: mirror_actions is not an involution at action " + std::to_string(a));
    }
  }
  if (learning_rate_final && !(*learning_rate_final > 0 && std::isfinite(*learning_rate_final)))
    throw ConfigError("DqnConfig: learning_rate_final must be finite and > 0, got " +
                      std::to_string(*learning_rate_final));
  if (learning_rate_decay_updates < 0)
    throw ConfigError("DqnConfig: learning_rate_decay_updates must be >= 0, got " +
                      std::to_string(learning_rate_decay_updates));
  if (margin_decay_updates < 0)
    throw ConfigError("DqnConfig: margin_decay_updates must be >= 0, got " + std::to_string(margin_decay_updates));
}

namespace {
// start → end linearly over `span` updates, then end (span <= 0: start).
double linearSchedule(double start, double end, std::int64_t span, std::int64_t updates) {
  if (span <= 0 || end == start) return start;
  const double f =
      std::min(1.0, static_cast<double>(std::max<std::int64_t>(updates, 0)) / static_cast<double>(span));
  return f >= 1.0 ? end : start + (end - start) * f;
}
}  // namespace

double DqnConfig::marginWeight(std::int64_t updates) const {
  return linearSchedule(margin_weight, margin_weight_final.value_or(margin_weight), margin_decay_updates, updates);
}

double DqnConfig::learningRate(std::int64_t updates) const {
  return linearSchedule(optimizer.learning_rate, learning_rate_final.value_or(optimizer.learning_rate),
                        learning_rate_decay_updates, updates);
}

template <typename S>
S largeMarginLoss(const Matrix<S>& q, const std::vector<int>& teacher, S margin, Matrix<S>& dq, int* labelled,
                  int* agreed, const Matrix<S>* margins) {
  const Eigen::Index A = q.rows(), B = q.cols();
  if (static_cast<Eigen::Index>(teacher.size()) != B)
    throw ShapeError("largeMarginLoss: " + std::to_string(teacher.size()) + " labels for " + std::to_string(B) +
                     " columns");
  if (margins && (margins->rows() != A || margins->cols() != B))
    throw ShapeError("largeMarginLoss: margins are " + std::to_string(margins->rows()) + "x" +
                     std::to_string(margins->cols()) + ", the Q-values " + std::to_string(A) + "x" + std::to_string(B));
  auto l = [&](Eigen::Index a, Eigen::Index b) { return margins ? (*margins)(a, b) : margin; };
  dq.setZero(A, B);
  if (labelled) *labelled = 0;
  if (agreed) *agreed = 0;
  if (B == 0) return S(0);
  S sum = 0;
  const S inv = S(1) / static_cast<S>(B);
  for (Eigen::Index b = 0; b < B; ++b) {
    const int e = teacher[static_cast<std::size_t>(b)];
    if (e == -1) continue;
    if (e < -1 || e >= A)
      throw Error("largeMarginLoss: teacher action " + std::to_string(e) + " outside [-1, " + std::to_string(A) + ")");
    Eigen::Index best = 0, greedy = 0;
    S best_v = q(0, b) + (e == 0 ? S(0) : l(0, b));
    for (Eigen::Index a = 1; a < A; ++a) {
      const S v = q(a, b) + (a == e ? S(0) : l(a, b));
      if (v > best_v) {
        best_v = v;
        best = a;
      }
      if (q(a, b) > q(greedy, b)) greedy = a;
    }
    if (agreed && greedy == e) ++*agreed;
    sum += best_v - q(e, b);
    if (best != e) {
      dq(best, b) += inv;
      dq(e, b) -= inv;
    }
    if (labelled) ++*labelled;
  }
  return sum * inv;
}

template float largeMarginLoss<float>(const Matrix<float>&, const std::vector<int>&, float, Matrix<float>&, int*, int*,
                                      const Matrix<float>*);
template double largeMarginLoss<double>(const Matrix<double>&, const std::vector<int>&, double, Matrix<double>&, int*,
                                         int*, const Matrix<double>*);

namespace {
ReplayConfig replayConfigOf(const DqnConfig& c) {
  c.validate();
  ReplayConfig r;
  r.capacity = c.replay_capacity;
  r.recent = c.replay_recent;
  r.recent_share = c.replay_recent_share;
  r.map_height = c.network.map_height;
  r.map_width = c.network.map_width;
  r.state_dim = c.network.state_dim;
  r.history = c.network.historyFrames();
  r.burn_in = c.burn_in;
  r.lstm_hidden = c.stored_state ? c.network.lstm_hidden : 0;
  r.teacher_margins = c.teacher_margins ? c.network.num_actions : 0;
  r.seed = c.seed ^ 0x5EEDF00DULL;
  return r;
}
}  // namespace

DqnAgent::DqnAgent(const DqnConfig& config)
    : config_(config),
      online_(config.network, config.seed),
      target_(online_),
      opt_(config.optimizer),
      replay_(replayConfigOf(config)),
      sel_(config.network, config.stored_state),
      rng_(config.seed ^ 0xAC7105EEDULL) {
  if (config_.average_tau > 0) average_.emplace(online_);
}

double DqnAgent::epsilon() const {
  const double f = std::min(1.0, static_cast<double>(env_steps_) / static_cast<double>(config_.epsilon_decay_steps));
  return config_.epsilon_start + (config_.epsilon_end - config_.epsilon_start) * f;
}

void DqnAgent::beginEpisode(const Frame& first) {
  sel_.reset(first);
  replay_.beginEpisode(first, config_.stored_state ? sel_.stateH().data() : nullptr,
                       config_.stored_state ? sel_.stateC().data() : nullptr);
  ++episodes_;
}

int DqnAgent::act(bool explore) {
  if (explore) {
    const double eps = epsilon();
    ++env_steps_;
    if (rng_.uniform() < eps) return static_cast<int>(rng_.uniformInt(static_cast<std::uint64_t>(config_.network.num_actions)));
  }
  return sel_.greedy(policy());
}

void DqnAgent::observe(int action, float reward, bool terminal, const Frame& next, int teacher,
                       const std::uint8_t* margins) {
  if (action < 0 || action >= config_.network.num_actions)
    throw Error("DqnAgent::observe: action " + std::to_string(action) + " out of range [0, " +
                std::to_string(config_.network.num_actions) + ")");
  if (teacher < -1 || teacher >= config_.network.num_actions)
    throw Error("DqnAgent::observe: teacher action " + std::to_string(teacher) + " out of range [-1, " +
                std::to_string(config_.network.num_actions) + ")");
  if (!std::isfinite(reward)) throw Error("DqnAgent::observe: reward is not finite");
  sel_.push(next, policy());
  replay_.append(action, reward, terminal, next, config_.stored_state ? sel_.stateH().data() : nullptr,
                 config_.stored_state ? sel_.stateC().data() : nullptr, teacher,
                 config_.teacher_margins ? margins : nullptr);
}

bool DqnAgent::canUpdate() const { return replay_.size() >= static_cast<std::size_t>(config_.batch_size); }

void DqnAgent::fillWindows(Workspace<float>& ws, bool next, int first_step, int steps) {
  const NetworkConfig& n = config_.network;
  const int B = static_cast<int>(batch_.size());
  const int total = n.historyFrames() + (config_.stored_state ? config_.burn_in : 0);
  ws.resizeInput(n.frames_per_step * n.map_height * n.map_width, n.state_dim, steps, B);
#pragma omp parallel for num_threads(threads()) schedule(static) if (B >= 64)
  for (int b = 0; b < B; ++b) {
    const TransitionRef& t = batch_[static_cast<std::size_t>(b)];
    const std::uint64_t g = t.index + (next ? static_cast<std::uint64_t>(t.steps) : 0);
    fillSample<float>(
        n, steps, B, b, [&](int j) { return replay_.map(replay_.windowFrame(g, total, first_step + j)); },
        [&](int j) { return replay_.state(replay_.windowFrame(g, total, first_step + j)); }, ws);
    if (flipped(b)) {
      const int C = n.frames_per_step, W = n.map_width;
      for (int s = 0; s < steps; ++s) {
        const Eigen::Index col = static_cast<Eigen::Index>(s) * B + b;
        float* m = ws.maps.col(col).data();
        for (int r = 0; r < n.map_height; ++r)
          for (int x = 0; x < W / 2; ++x)
            std::swap_ranges(m + (static_cast<std::ptrdiff_t>(r) * W + x) * C,
                             m + (static_cast<std::ptrdiff_t>(r) * W + x + 1) * C,
                             m + (static_cast<std::ptrdiff_t>(r) * W + W - 1 - x) * C);
        ws.states(1, col) = -ws.states(1, col);
        ws.states(3, col) = -ws.states(3, col);
      }
    }
  }
}

int DqnAgent::action(int b) const {
  const int a = batch_[static_cast<std::size_t>(b)].action;
  return flipped(b) ? config_.mirror_actions[static_cast<std::size_t>(a)] : a;
}

void DqnAgent::shuffleVelocities(Workspace<float>& ws, int steps) {
  const int B = static_cast<int>(batch_.size());
  velocities_ = ws.states.middleRows(2, 2);
  for (int b = 0; b < B; ++b) {
    if (!(rng_.uniform() < config_.velocity_shuffle)) continue;
    const auto other = static_cast<Eigen::Index>(rng_.uniformInt(static_cast<std::uint64_t>(B)));
    for (int s = 0; s < steps; ++s)
      ws.states.block(2, static_cast<Eigen::Index>(s) * B + b, 2, 1) =
          velocities_.col(static_cast<Eigen::Index>(s) * B + other);
  }
}

void DqnAgent::burnIn(const Network<float>& net, bool next, Matrix<float>& h, Matrix<float>& c) {
  const int B = static_cast<int>(batch_.size());
  const int H = config_.network.lstm_hidden;
  const int total = config_.network.historyFrames() + config_.burn_in;
  h.resize(H, B);
  c.resize(H, B);
  for (int b = 0; b < B; ++b) {
    const TransitionRef& t = batch_[static_cast<std::size_t>(b)];
    const std::uint64_t g = t.index + (next ? static_cast<std::uint64_t>(t.steps) : 0);
    const std::uint64_t f0 = replay_.windowFrame(g, total, 0);
    h.col(b) = Eigen::Map<const Vector<float>>(replay_.storedH(f0), H);
    c.col(b) = Eigen::Map<const Vector<float>>(replay_.storedC(f0), H);
  }
  if (config_.burn_in > 0) {
    fillWindows(ws_burn_, next, 0, config_.burn_in);
    net.forward(ws_burn_, B, &h, &c);
    net.finalState(ws_burn_, h, c);
  }
}

void DqnAgent::targets(const Matrix<float>& q_online_next, const Matrix<float>& q_target_next,
                       const std::vector<TransitionRef>& batch, double gamma, bool double_q, Vector<float>& y) {
  const Eigen::Index B = static_cast<Eigen::Index>(batch.size());
  y.resize(B);
  for (Eigen::Index b = 0; b < B; ++b) {
    const TransitionRef& t = batch[static_cast<std::size_t>(b)];
    double next = 0;
    if (!t.terminal) {
      if (double_q) {
        Eigen::Index a = 0;
        q_online_next.col(b).maxCoeff(&a);
        next = q_target_next(a, b);
      } else {
        next = q_target_next.col(b).maxCoeff();
      }
    }
    y(b) = static_cast<float>(t.reward + std::pow(gamma, t.steps) * next);
  }
}

UpdateStats DqnAgent::update() {
  const int B = config_.batch_size, T = config_.network.unroll;
  replay_.sample(static_cast<std::size_t>(B), batch_, config_.n_step, config_.gamma);
  const bool stored = config_.stored_state;
  const int first = stored ? config_.burn_in : 0;
  mirrored_.clear();
  if (config_.mirror > 0) {
    mirrored_.resize(static_cast<std::size_t>(B));
    for (auto& m : mirrored_) m = rng_.uniform() < config_.mirror;
  }

  // online network on the windows ending at the sampled frames (with gradient)
  if (stored) burnIn(online_, false, h0_, c0_);
  fillWindows(ws_cur_, false, first, T);
  if (config_.velocity_shuffle > 0) shuffleVelocities(ws_cur_, T);
  online_.forward(ws_cur_, B, stored ? &h0_ : nullptr, stored ? &c0_ : nullptr);

  pred_.resize(B);
  for (int b = 0; b < B; ++b) pred_(b) = ws_cur_.out(action(b), b);
  UpdateStats st;
  st.mean_q = pred_.cast<double>().mean();
  dq_.setZero(config_.network.num_actions, B);
  if (config_.td_weight > 0) {
    // online (argmax) and target (value) networks on the windows ending at the bootstrap frames
    fillWindows(ws_next_, true, first, T);
    if (stored) {
      burnIn(target_, true, h0t_, c0t_);
      target_.forward(ws_next_.maps, ws_next_.states, B, ws_tgt_, &h0t_, &c0t_);
      if (config_.double_q) {
        burnIn(online_, true, h0n_, c0n_);
        online_.forward(ws_next_, B, &h0n_, &c0n_);
      }
    } else {
      target_.forward(ws_next_.maps, ws_next_.states, B, ws_tgt_);
      if (config_.double_q) online_.forward(ws_next_, B);
    }
    targets(config_.double_q ? ws_next_.out : ws_tgt_.out, ws_tgt_.out, batch_, config_.gamma, config_.double_q, y_);
    st.loss = config_.loss == LossKind::Huber
                  ? huberLoss<float>(pred_, y_, static_cast<float>(config_.huber_delta), grad_)
                  : mseLoss<float>(pred_, y_, grad_);
    if (config_.td_weight != 1.0) {
      st.loss *= config_.td_weight;
      grad_ *= static_cast<float>(config_.td_weight);
    }
    for (int b = 0; b < B; ++b) dq_(action(b), b) = grad_(b);
  }
  // DQfD large-margin term on the labelled samples, at the window's last step like the TD loss
  const double margin_weight = config_.marginWeight(updates_);
  if (margin_weight > 0) {
    teacher_.resize(static_cast<std::size_t>(B));
    for (int b = 0; b < B; ++b) {
      const int e = batch_[static_cast<std::size_t>(b)].teacher;
      teacher_[static_cast<std::size_t>(b)] =
          e >= 0 && flipped(b) ? config_.mirror_actions[static_cast<std::size_t>(e)] : e;
    }
    if (config_.teacher_margins) {
      // the margins at each sample's frame, mirrored with it (mirror_actions is an involution)
      const int A = config_.network.num_actions;
      margins_.resize(A, B);
      float level[256];  // byte → margin, 255 exactly `margin`
      for (int k = 0; k < 256; ++k) level[k] = static_cast<float>(config_.margin * k / 255.0);
      level[255] = static_cast<float>(config_.margin);
      for (int b = 0; b < B; ++b) {
        const std::uint8_t* m = replay_.teacherMargins(batch_[static_cast<std::size_t>(b)].index);
        const bool flip = flipped(b);
        for (int a = 0; a < A; ++a)
          margins_(a, b) = level[m[flip ? config_.mirror_actions[static_cast<std::size_t>(a)] : a]];
      }
    }
    st.margin_loss = largeMarginLoss<float>(ws_cur_.out, teacher_, static_cast<float>(config_.margin), dq_margin_,
                                            &st.labelled, &st.agreed, config_.teacher_margins ? &margins_ : nullptr);
    if (st.labelled > 0) {
      st.loss += margin_weight * st.margin_loss;
      dq_ += static_cast<float>(margin_weight) * dq_margin_;
    }
  }
  online_.zeroGrad();
  online_.backward(ws_cur_, dq_);
  const auto params = online_.parameters();
  st.grad_norm = config_.grad_clip > 0 ? clipGradNorm(params, config_.grad_clip) : gradNorm(params);
  if (config_.learning_rate_decay_updates > 0) opt_.setLearningRate(config_.learningRate(updates_));
  opt_.step(params);
  ++updates_;
  sel_.invalidate();  // cached per-frame LSTM states were computed with the old weights
  if (config_.tau > 0)
    target_.blendFrom(online_, static_cast<float>(config_.tau));
  else if (updates_ % config_.target_period == 0)
    target_.copyParametersFrom(online_);
  if (average_) average_->blendFrom(online_, static_cast<float>(config_.average_tau));
  return st;
}

void DqnAgent::initParameters(const Network<float>& net) {
  online_.copyParametersFrom(net);
  target_.copyParametersFrom(net);
  if (average_) average_->copyParametersFrom(net);
}

void DqnAgent::saveModel(const std::string& path) const {
  std::ostringstream meta;
  meta << "agent=dqn\nupdates=" << updates_ << "\nenv_steps=" << env_steps_ << "\nstored_state=" << (config_.stored_state ? 1 : 0) << "\n";
  rl::saveModel(policy(), path, meta.str());
}

void DqnAgent::saveCheckpoint(const std::string& path, bool include_replay) const {
  Container c;
  c.kind = FileKind::Checkpoint;
  c.architecture = online_.config().toText();
  std::ostringstream meta;
  meta << "agent=dqn\nenv_steps=" << env_steps_ << "\nupdates=" << updates_ << "\nepisodes=" << episodes_
       << "\noptimizer_steps=" << opt_.steps() << "\nrng=" << detail::rngText(rng_)
       << "\nreplay=" << (include_replay ? 1 : 0) << "\nreplay_capacity=" << config_.replay_capacity
       << "\nstored_state=" << (config_.stored_state ? 1 : 0) << "\nburn_in=" << config_.burn_in << "\n";
  c.metadata = meta.str();
  appendParameters(online_, "online.", c.tensors);
  appendParameters(target_, "target.", c.tensors);
  if (average_) appendParameters(*average_, "average.", c.tensors);
  detail::appendOptimizerState(opt_, const_cast<Network<float>&>(online_).parameters(), c.tensors);
  if (include_replay) replay_.save(c.tensors);
  writeContainer(path, c);
}

void DqnAgent::loadCheckpoint(const std::string& path) {
  const Container c = readContainer(path, FileKind::Checkpoint);
  if (c.architecture != online_.config().toText())
    throw FormatError(path + ": checkpoint architecture differs from the agent's network");
  const auto kv = parseKeyValues(c.metadata);
  try {
    if (requireKey(kv, "agent") != "dqn") throw FormatError("not a DQN checkpoint");
    if (std::stoi(requireKey(kv, "stored_state")) != (config_.stored_state ? 1 : 0) ||
        std::stoi(requireKey(kv, "burn_in")) != config_.burn_in)
      throw FormatError("checkpoint recurrent mode differs from the agent's config");
    loadParameters(c, "online.", online_);
    loadParameters(c, "target.", target_);
    if (average_) loadParameters(c, "average.", *average_);
    detail::loadOptimizerState(c, opt_, online_.parameters(), std::stoll(requireKey(kv, "optimizer_steps")));
    env_steps_ = std::stoll(requireKey(kv, "env_steps"));
    updates_ = std::stoll(requireKey(kv, "updates"));
    episodes_ = std::stoll(requireKey(kv, "episodes"));
    rng_.setState(detail::parseRngText(requireKey(kv, "rng")));
    if (requireKey(kv, "replay") == "1") {
      replay_.load(c);
    } else {
      replay_ = SequenceReplay(replay_.config());
    }
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  } catch (const std::logic_error& e) {  // std::stoi / stoll / at
    throw FormatError(path + ": bad checkpoint metadata (" + e.what() + ")");
  }
}

}  // namespace drqn::rl

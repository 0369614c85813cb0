/// @file PPO actor-critic.
#include "drqn/rl/ppo_agent.hpp"

#include "drqn/rl/serialize.hpp"

#include "checkpoint_detail.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>
#include <sstream>

namespace drqn::rl {

void PpoConfig::validate() const {
  network.validate();
  if (network.kind != NetworkKind::ActorCritic) throw ConfigError("PpoConfig: network must be an actor-critic");
  if (network.lstm_hidden != 0) throw ConfigError("PpoConfig: recurrent PPO is not supported (lstm_hidden must be 0)");
  if (!(gamma >= 0 && gamma <= 1 && lambda >= 0 && lambda <= 1)) throw ConfigError("PpoConfig: gamma/lambda must be in [0, 1]");
  if (!(clip > 0)) throw ConfigError("PpoConfig: clip must be > 0");
  if (horizon < 1 || epochs < 1 || minibatch < 1) throw ConfigError("PpoConfig: horizon, epochs, minibatch must be >= 1");
  if (value_coef < 0 || entropy_coef < 0 || grad_clip < 0) throw ConfigError("PpoConfig: negative coefficient");
}

namespace {
const PpoConfig& checked(const PpoConfig& c) {
  c.validate();
  return c;
}
void softmax(const Eigen::Ref<const Matrix<float>>& logits, Eigen::Index col, Vector<float>& p) {
  p = logits.col(col);
  p.array() -= p.maxCoeff();
  p = p.array().exp();
  p /= p.sum();
}
}  // namespace

PpoAgent::PpoAgent(const PpoConfig& config)
    : config_(checked(config)), net_(config.network, config.seed), opt_(config.optimizer),
      sel_(config.network, false), rng_(config.seed ^ 0x9905EEDULL) {}

void PpoAgent::finishEpisodeBootstrap() {
  // the previous episode ended without a terminal state: bootstrap from its last frame
  if (running_ && !steps_.empty() && !steps_.back().episode_end) {
    sel_.evaluate(net_);
    steps_.back().episode_end = true;
    steps_.back().bootstrap = sel_.value();
  }
}

void PpoAgent::beginEpisode(const Frame& first) {
  finishEpisodeBootstrap();
  sel_.reset(first);
  running_ = true;
  awaiting_observe_ = false;
}

int PpoAgent::act(bool explore) {
  if (!running_) throw Error("PpoAgent::act: call beginEpisode first");
  const Matrix<float>& logits = sel_.evaluate(net_);
  softmax(logits, 0, probs_);
  const int A = static_cast<int>(probs_.size());
  if (!explore) {
    Eigen::Index a;
    probs_.maxCoeff(&a);
    return static_cast<int>(a);
  }
  if (rolloutFull()) throw Error("PpoAgent::act: rollout full, call update()");
  double u = rng_.uniform(), acc = 0;
  int a = A - 1;
  for (int i = 0; i < A; ++i) {
    acc += probs_(i);
    if (u < acc) {
      a = i;
      break;
    }
  }
  const FrameHistory& h = sel_.history();
  const std::size_t hw = static_cast<std::size_t>(config_.network.map_height) * config_.network.map_width;
  for (int j = 0; j < h.frames(); ++j) maps_.insert(maps_.end(), h.map(j), h.map(j) + hw);
  const float* st = h.state(h.frames() - 1);
  states_.insert(states_.end(), st, st + config_.network.state_dim);
  steps_.push_back({a, std::log(std::max(probs_(a), 1e-30f)), sel_.value(), 0.0f, false, false, 0.0f});
  awaiting_observe_ = true;
  return a;
}

void PpoAgent::observe(int action, float reward, bool terminal, const Frame& next) {
  if (!awaiting_observe_) {
    sel_.push(next, net_);  // greedy (unrecorded) step
    if (terminal) running_ = false;
    return;
  }
  if (action != steps_.back().action) throw Error("PpoAgent::observe: action differs from the one act() sampled");
  if (!std::isfinite(reward)) throw Error("PpoAgent::observe: reward is not finite");
  steps_.back().reward = reward;
  steps_.back().terminal = terminal;
  if (terminal) {
    steps_.back().episode_end = true;
    running_ = false;
  }
  sel_.push(next, net_);
  awaiting_observe_ = false;
}

void PpoAgent::record(const std::uint8_t* maps, const float* state, const Step& step) {
  if (running_) throw Error("PpoAgent::record: an episode of act() is running");
  if (rolloutFull()) throw Error("PpoAgent::record: rollout full, call update()");
  if (step.action < 0 || step.action >= config_.network.num_actions) {
    throw Error("PpoAgent::record: action " + std::to_string(step.action) + " out of range");
  }
  if (!std::isfinite(step.logp) || !std::isfinite(step.value) || !std::isfinite(step.reward) ||
      !std::isfinite(step.bootstrap)) {
    throw Error("PpoAgent::record: a value of the step is not finite");
  }
  const NetworkConfig& n = config_.network;
  const std::size_t bytes = static_cast<std::size_t>(n.historyFrames()) * n.map_height * n.map_width;
  maps_.insert(maps_.end(), maps, maps + bytes);
  states_.insert(states_.end(), state, state + n.state_dim);
  steps_.push_back(step);
}

PpoStats PpoAgent::update() {
  const int N = static_cast<int>(steps_.size());
  if (N == 0) throw Error("PpoAgent::update: empty rollout");
  if (!running_ && !steps_.back().episode_end) {
    throw Error("PpoAgent::update: the last recorded step must end its segment (episode_end, bootstrap)");
  }
  // value after the last step, for a rollout cut inside an episode
  float last_value = 0;
  if (!steps_.back().episode_end) {
    sel_.evaluate(net_);
    last_value = sel_.value();
  }
  Vector<float> adv(N), ret(N);
  double gae = 0;
  for (int t = N - 1; t >= 0; --t) {
    const Step& s = steps_[static_cast<std::size_t>(t)];
    double next_v;
    if (s.terminal) next_v = 0;
    else if (s.episode_end) next_v = s.bootstrap;
    else next_v = t + 1 < N ? steps_[static_cast<std::size_t>(t + 1)].value : last_value;
    if (s.episode_end) gae = 0;
    const double delta = s.reward + config_.gamma * next_v - s.value;
    gae = delta + config_.gamma * config_.lambda * gae;
    adv(t) = static_cast<float>(gae);
    ret(t) = static_cast<float>(gae + s.value);
  }
  if (config_.normalize_advantages && N > 1) {
    const float mean = adv.mean();
    const float sd = std::sqrt((adv.array() - mean).square().mean()) + 1e-8f;
    adv = (adv.array() - mean) / sd;
  }

  const NetworkConfig& n = config_.network;
  const int H = n.historyFrames();
  const std::size_t hw = static_cast<std::size_t>(n.map_height) * n.map_width;
  std::vector<int> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), 0);
  PpoStats st;
  int batches = 0;
  Matrix<float> dlogits, dvalue;
  std::vector<int> acts;
  Vector<float> old_lp, a_hat, rets;
  for (int e = 0; e < config_.epochs; ++e) {
    for (int i = N - 1; i > 0; --i) std::swap(order[static_cast<std::size_t>(i)], order[rng_.uniformInt(static_cast<std::uint64_t>(i) + 1)]);
    for (int b0 = 0; b0 < N; b0 += config_.minibatch) {
      const int B = std::min(config_.minibatch, N - b0);
      ws_.resizeInput(n.frames_per_step * static_cast<int>(hw), n.state_dim, 1, B);
      for (int b = 0; b < B; ++b) {
        const std::size_t idx = static_cast<std::size_t>(order[static_cast<std::size_t>(b0 + b)]);
        const std::uint8_t* base = maps_.data() + idx * H * hw;
        fillSample<float>(
            n, 1, B, b, [&](int j) { return base + static_cast<std::size_t>(j) * hw; },
            [&](int) { return states_.data() + idx * static_cast<std::size_t>(n.state_dim); }, ws_);
      }
      net_.forward(ws_, B);
      acts.resize(static_cast<std::size_t>(B));
      old_lp.resize(B);
      a_hat.resize(B);
      rets.resize(B);
      for (int b = 0; b < B; ++b) {
        const std::size_t idx = static_cast<std::size_t>(order[static_cast<std::size_t>(b0 + b)]);
        acts[static_cast<std::size_t>(b)] = steps_[idx].action;
        old_lp(b) = steps_[idx].logp;
        a_hat(b) = adv(static_cast<Eigen::Index>(idx));
        rets(b) = ret(static_cast<Eigen::Index>(idx));
      }
      PpoStats mb;
      ppoLoss<float>(ws_.out, ws_.value, acts, old_lp, a_hat, rets, config_.clip, config_.value_coef,
                     config_.entropy_coef, dlogits, dvalue, &mb);
      net_.zeroGrad();
      net_.backward(ws_, dlogits, &dvalue);
      auto params = net_.parameters();
      if (config_.grad_clip > 0) clipGradNorm(params, config_.grad_clip);
      opt_.step(params);
      st.policy_loss += mb.policy_loss / B;
      st.value_loss += mb.value_loss / B;
      st.entropy += mb.entropy / B;
      st.approx_kl += mb.approx_kl / B;
      st.clip_fraction += mb.clip_fraction / B;
      ++batches;
    }
  }
  st.policy_loss /= batches;
  st.value_loss /= batches;
  st.entropy /= batches;
  st.approx_kl /= batches;
  st.clip_fraction /= batches;
  steps_.clear();
  maps_.clear();
  states_.clear();
  awaiting_observe_ = false;
  ++updates_;
  return st;
}

template <typename S>
S ppoLoss(const Matrix<S>& logits, const Matrix<S>& value, const std::vector<int>& actions,
          const Vector<S>& old_logp, const Vector<S>& adv, const Vector<S>& returns, double clip,
          double value_coef, double entropy_coef, Matrix<S>& dlogits, Matrix<S>& dvalue, PpoStats* stats) {
  const Eigen::Index A = logits.rows(), B = logits.cols();
  if (value.cols() != B || static_cast<Eigen::Index>(actions.size()) != B || old_logp.size() != B ||
      adv.size() != B || returns.size() != B)
    throw ShapeError("ppoLoss: inconsistent batch sizes");
  dlogits.resize(A, B);
  dvalue.resize(1, B);
  S total = 0;
  Vector<S> p(A), logp_all(A);
  for (Eigen::Index b = 0; b < B; ++b) {
    const int a = actions[static_cast<std::size_t>(b)];
    if (a < 0 || a >= A) throw ShapeError("ppoLoss: action out of range");
    const S mx = logits.col(b).maxCoeff();
    p = (logits.col(b).array() - mx).exp();
    const S z = p.sum();
    p /= z;
    logp_all = logits.col(b).array() - mx - std::log(z);
    const S ratio = std::exp(logp_all(a) - old_logp(b));
    const S unclipped = ratio * adv(b);
    const S clipped_ratio = std::clamp(ratio, static_cast<S>(1 - clip), static_cast<S>(1 + clip));
    const bool use_unclipped = unclipped <= clipped_ratio * adv(b);
    const S h = -(p.array() * logp_all.array()).sum();
    const S verr = value(0, b) - returns(b);
    total += -std::min(unclipped, clipped_ratio * adv(b)) + static_cast<S>(value_coef) * verr * verr -
             static_cast<S>(entropy_coef) * h;
    // d/dlogits of −min(r·Â, clip(r)·Â): −Â·r·(onehot − p) when the unclipped term is active
    auto d = dlogits.col(b);
    d.setZero();
    if (use_unclipped) {
      d = (adv(b) * ratio) * p;
      d(a) -= adv(b) * ratio;
    }
    // d/dlogits of −c·H = c·p ⊙ (log p + H)
    d.array() += static_cast<S>(entropy_coef) * p.array() * (logp_all.array() + h);
    d /= static_cast<S>(B);
    dvalue(0, b) = static_cast<S>(2 * value_coef) * verr / static_cast<S>(B);
    if (stats) {
      stats->policy_loss += static_cast<double>(-std::min(unclipped, clipped_ratio * adv(b)));
      stats->value_loss += static_cast<double>(verr * verr);
      stats->entropy += static_cast<double>(h);
      stats->approx_kl += static_cast<double>(old_logp(b) - logp_all(a));
      stats->clip_fraction += use_unclipped ? 0.0 : 1.0;
    }
  }
  return total / static_cast<S>(B);
}

template float ppoLoss<float>(const Matrix<float>&, const Matrix<float>&, const std::vector<int>&,
                              const Vector<float>&, const Vector<float>&, const Vector<float>&, double, double,
                              double, Matrix<float>&, Matrix<float>&, PpoStats*);
template double ppoLoss<double>(const Matrix<double>&, const Matrix<double>&, const std::vector<int>&,
                                const Vector<double>&, const Vector<double>&, const Vector<double>&, double, double,
                                double, Matrix<double>&, Matrix<double>&, PpoStats*);

void PpoAgent::saveModel(const std::string& path) const { rl::saveModel(net_, path, "agent=ppo\n"); }

void PpoAgent::saveCheckpoint(const std::string& path) const {
  if (!steps_.empty()) throw Error("PpoAgent::saveCheckpoint: the rollout holds steps; call it between rollouts");
  Container c;
  c.kind = FileKind::Checkpoint;
  c.architecture = net_.config().toText();
  std::ostringstream meta;
  meta << "agent=ppo\nupdates=" << updates_ << "\noptimizer_steps=" << opt_.steps() << "\nrng=" << detail::rngText(rng_)
       << "\n";
  c.metadata = meta.str();
  appendParameters(net_, "net.", c.tensors);
  detail::appendOptimizerState(opt_, const_cast<Network<float>&>(net_).parameters(), c.tensors);
  writeContainer(path, c);
}

void PpoAgent::loadCheckpoint(const std::string& path) {
  const Container c = readContainer(path, FileKind::Checkpoint);
  if (c.architecture != net_.config().toText())
    throw FormatError(path + ": checkpoint architecture differs from the agent's network");
  try {
    const auto kv = parseKeyValues(c.metadata);
    if (requireKey(kv, "agent") != "ppo") throw FormatError("not a PPO checkpoint");
    loadParameters(c, "net.", net_);
    detail::loadOptimizerState(c, opt_, net_.parameters(), std::stoll(requireKey(kv, "optimizer_steps")));
    updates_ = std::stoll(requireKey(kv, "updates"));
    rng_.setState(detail::parseRngText(requireKey(kv, "rng")));
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  } catch (const std::logic_error& e) {  // std::stoll / at
    throw FormatError(path + ": bad checkpoint metadata (" + e.what() + ")");
  }
  steps_.clear();
  maps_.clear();
  states_.clear();
  running_ = awaiting_observe_ = false;
}

}  // namespace drqn::rl

/// @file PPO actor-critic.
#include "drqn/rl/ppo_agent.hpp"

#include "drqn/rl/serialize.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numeric>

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

PpoStats PpoAgent::update() {
  const int N = static_cast<int>(steps_.size());
  if (N == 0) throw Error("PpoAgent::update: empty rollout");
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
  const int A = n.num_actions;
  std::vector<int> order(static_cast<std::size_t>(N));
  std::iota(order.begin(), order.end(), 0);
  PpoStats st;
  int batches = 0;
  Matrix<float> dlogits, dvalue;
  Vector<float> p;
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
      dlogits.resize(A, B);
      dvalue.resize(1, B);
      double pl = 0, vl = 0, ent = 0, kl = 0, clipped = 0;
      for (int b = 0; b < B; ++b) {
        const std::size_t idx = static_cast<std::size_t>(order[static_cast<std::size_t>(b0 + b)]);
        const Step& s = steps_[idx];
        softmax(ws_.out, b, p);
        const float logp = std::log(std::max(p(s.action), 1e-30f));
        const float ratio = std::exp(logp - s.logp);
        const float a_hat = adv(static_cast<Eigen::Index>(idx));
        const float unclipped = ratio * a_hat;
        const float clip_r = std::clamp(ratio, static_cast<float>(1 - config_.clip), static_cast<float>(1 + config_.clip));
        const bool use_unclipped = unclipped <= clip_r * a_hat;
        pl += -std::min(unclipped, clip_r * a_hat);
        clipped += use_unclipped ? 0 : 1;
        kl += s.logp - logp;
        const Vector<float> logp_all = (p.array().max(1e-30f)).log();
        const float h = -(p.array() * logp_all.array()).sum();
        ent += h;
        // d/dlogits of −min(r·Â, clip(r)·Â): −Â·r·(onehot − p) when the unclipped term is active
        auto d = dlogits.col(b);
        d.setZero();
        if (use_unclipped) {
          d = (a_hat * ratio) * p;
          d(s.action) -= a_hat * ratio;
        }
        // d/dlogits of −c·H = c·p ⊙ (log p + H)
        d.array() += static_cast<float>(config_.entropy_coef) * p.array() * (logp_all.array() + h);
        d /= static_cast<float>(B);
        const float verr = ws_.value(0, b) - ret(static_cast<Eigen::Index>(idx));
        vl += verr * verr;
        dvalue(0, b) = static_cast<float>(2 * config_.value_coef) * verr / static_cast<float>(B);
      }
      net_.zeroGrad();
      net_.backward(ws_, dlogits, &dvalue);
      auto params = net_.parameters();
      if (config_.grad_clip > 0) clipGradNorm(params, config_.grad_clip);
      opt_.step(params);
      st.policy_loss += pl / B;
      st.value_loss += vl / B;
      st.entropy += ent / B;
      st.approx_kl += kl / B;
      st.clip_fraction += clipped / B;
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
  return st;
}

void PpoAgent::saveModel(const std::string& path) const { rl::saveModel(net_, path, "agent=ppo\n"); }

}  // namespace drqn::rl

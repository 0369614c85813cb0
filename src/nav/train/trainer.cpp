/// @file trainer.cpp  The training loop: environments stepped together, episodes into the
/// replay, updates, the curriculum.
#include "drqn/nav/train/trainer.hpp"

#include "trainer_detail.hpp"

#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/distributed/comm.hpp"
#include "drqn/nav/eval/plot.hpp"
#include "drqn/nav/train/oracle.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/sim/vector_env.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

namespace drqn::nav {
namespace fs = std::filesystem;
using namespace detail;  // the shared file helpers (trainer_detail.hpp)

sim::Family trainingFamily(std::uint64_t episode_seed, double office_share, double coffee_share) {
  const double u = static_cast<double>(sim::mixSeed(episode_seed ^ 0x46414D494C59ull) >> 11) * 0x1.0p-53;
  if (u < office_share) return sim::Family::Office;
  if (u < office_share + coffee_share) return sim::Family::Coffee;
  return sim::Family::Random;
}

Trainer::Trainer(const TrainConfig& config, const std::string& out_dir, bool resume, distributed::Comm* comm)
    : config_(config),
      out_dir_(out_dir),
      comm_(comm && comm->distributed() ? comm : nullptr),
      rank_(comm_ ? comm_->rank() : 0) {
  config_.validate();
  if (comm_ && config_.isPpo()) {
    throw Error("algorithm: ppo trains in one process (run drqn-train without mpirun, or with -np 1)");
  }
  if (comm_ && config_.agent.stored_state) {
    throw Error("agent.stored_state: stored-state acting trains in one process (run drqn-train without mpirun)");
  }
  const bool actor = rank_ > 0;  // an actor touches no file
  const fs::path dir(out_dir_);
  if (!actor) {
    std::error_code ec;
    const bool has_run = fs::exists(dir / "checkpoint.bin") || fs::exists(dir / "log.csv");
    if (resume && !fs::exists(dir / "checkpoint.bin")) {
      throw Error(out_dir_ + ": nothing to resume (no checkpoint.bin)");
    }
    if (!resume && has_run) {
      throw Error(out_dir_ + ": holds a training run already; use --resume or another --out");
    }
    fs::create_directories(dir, ec);
    if (ec) throw Error(out_dir_ + ": cannot create the directory (" + ec.message() + ")");
  }

  if (actor) {
    acting_ = std::make_unique<rl::Network<float>>(config_.networkConfig(), config_.seed);
  } else if (config_.isPpo()) {
    ppo_ = std::make_unique<rl::PpoAgent>(config_.ppoAgent());
  } else {
    agent_ = std::make_unique<rl::DqnAgent>(config_.dqnAgent());
    if (config_.shield.enabled) shield_.emplace(config_.shield, config_.env.costmap, config_.env.robot.body.radius_m);
  }
  {
    const auto& cu = config_.curriculum;
    rl::CurriculumConfig levels;
    levels.window = cu.window;
    levels.threshold = cu.threshold;
    levels.start_level = cu.enabled ? cu.start_level : config_.env.scenario.level;
    const int n = std::max(config_.env.scenario.random.finalLevel(), levels.start_level) + 1;
    for (int i = 0; i < n; ++i) levels.levels.push_back({"level" + std::to_string(i), {}});
    curriculum_.emplace(levels);
  }
  const bool carry = !config_.isPpo() && config_.agent.stored_state;  // R2D2 acting
  for (int i = 0; i < config_.train.num_envs; ++i) {
    slots_.push_back(std::make_unique<EnvSlot>(i, config_.env, config_.networkConfig(), carry, slotSeed()));
    if (config_.waypoints.enabled) {
      slots_.back()->steering.emplace(waypointConfig(), config_.env.costmap);
      slots_.back()->steering->setTracker(config_.tracker);
    }
    if (config_.train.teacher == "oracle") {
      auto oracle = std::make_unique<OraclePolicy>(config_.oracle);
      oracle->attach(&slots_.back()->env);
      slots_.back()->oracle = oracle.get();
      slots_.back()->teacher = std::move(oracle);
    } else if (config_.train.teacher != "none") {
      slots_.back()->teacher = buildStack(std::make_unique<GreedyGoalPolicy>(),
                                          ControllerConfig::load(config_.train.teacher), config_.env, DwaConfig{});
    }
  }
  next_eval_ = config_.train.eval_every;
  next_checkpoint_ = config_.train.checkpoint_every;
  if (actor) return;  // its weights, counters and episode indices come in the learner's start message
  if (resume) {
    restoreCheckpoint();
  } else {
    if (!config_.train.init_model.empty()) initFromModel(config_.train.init_model);
    std::ofstream(dir / "config.yaml") << "# Resolved configuration of this run (drqn-train).\n"
                                        << YAML::Dump(config_.toYaml()) << "\n";
    for (auto& s : slots_) startEpisode(*s, curriculum_->level());
  }
}

Trainer::~Trainer() = default;

void Trainer::initFromModel(const std::string& path) {
  const std::string key = "train.init_model: " + path;
  ModelPolicy model = [&] {
    try {
      return ModelPolicy::load(path);
    } catch (const std::exception& e) {
      throw Error(key + ": " + e.what());
    }
  }();
  const ModelInfo& info = model.info();
  if (info.agent != "dqn" || info.stored_state != config_.agent.stored_state) {
    throw Error(key + ": a " + info.agent + (info.stored_state ? " (stored-state)" : "") +
                " model; this run trains a " + (config_.agent.stored_state ? "stored-state " : "") + "dqn");
  }
  try {
    model.checkCompatible(config_.env);
  } catch (const std::exception& e) {
    throw Error(key + ": " + e.what());
  }
  if (!config_.train.init_model_refilter &&
      (info.sor_k != config_.env.pipeline.sor_k || info.sor_std != config_.env.pipeline.sor_std ||
       info.rescue_neighbors != config_.env.pipeline.rescue_neighbors)) {
    std::ostringstream os;
    os << key << ": trained with the outlier filter at k = " << info.sor_k << ", sigma " << info.sor_std
       << ", rescue " << info.rescue_neighbors << "; this run's env.pipeline has k = " << config_.env.pipeline.sor_k
       << ", sigma " << config_.env.pipeline.sor_std << ", rescue " << config_.env.pipeline.rescue_neighbors
       << " (train.init_model_refilter: true fine-tunes onto it)";
    throw Error(os.str());
  }
  try {
    agent_->initParameters(model.qPolicy().network());
  } catch (const std::exception&) {
    throw Error(key + ": its architecture is not the configuration's (network, architecture)");
  }
}

const rl::DqnAgent& Trainer::agent() const {
  if (!agent_) throw Error("Trainer::agent: a PPO run has no DQN agent (use network())");
  return *agent_;
}

const rl::Network<float>& Trainer::network() const {
  return acting_ ? *acting_ : agent_ ? agent_->policy() : ppo_->network();
}

std::int64_t Trainer::updates() const { return agent_ ? agent_->updates() : ppo_ ? ppo_->updates() : 0; }

std::uint64_t Trainer::slotSeed() const {
  return rank_ == 0 ? config_.seed
                    : sim::mixSeed(config_.seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(rank_));
}

void Trainer::saveModel(const std::string& path) const {
  std::ostringstream meta;
  meta << "agent=" << (ppo_ ? "ppo" : "dqn") << "\nupdates=" << updates() << "\nenv_steps=" << env_steps_
       << "\nstored_state=" << (!ppo_ && config_.agent.stored_state ? 1 : 0) << "\n"
       << (config_.train.init_model.empty() ? "" : "init_model=" + config_.train.init_model + "\n")
       << sensingMetadata(config_.env.costmap, config_.env.pipeline) << shieldMetadata(config_.shield)
       << waypointMetadata(config_.waypoints) << trackerMetadata(config_.tracker);
  rl::saveModel(network(), path, meta.str());
}

double Trainer::epsilon() const {
  if (ppo_) return std::numeric_limits<double>::quiet_NaN();  // PPO explores by sampling its policy
  const auto& a = config_.agent;
  const double f = std::min(1.0, static_cast<double>(env_steps_) / static_cast<double>(a.epsilon_decay_steps));
  return a.epsilon_start + (a.epsilon_end - a.epsilon_start) * f;
}

double Trainer::teacherShare() const {
  const std::int64_t n = config_.train.teacher_steps;
  const double floor = config_.train.teacher_floor;
  return n > 0 ? std::max(floor, 1.0 - static_cast<double>(env_steps_) / static_cast<double>(n)) : floor;
}

int Trainer::teacherLabel(EnvSlot& s) {
  if (!s.teacher) return -1;
  s.teacher->sense(s.env.costmap());
  const int a = s.teacher->act(s.obs);
  s.teachers.push_back(a);
  if (s.oracle && config_.oracle.margin_scale_m > 0) {
    s.margins.resize(s.margins.size() + perception::kNumActions);
    s.oracle->labelMargins(a, s.margins.data() + s.margins.size() - perception::kNumActions);
  }
  return a;
}

WaypointConfig Trainer::waypointConfig() const {
  WaypointConfig c = config_.waypoints;
  c.period_s = config_.env.robot.period_s;
  return c;
}

void Trainer::startEpisode(EnvSlot& s, int level) {
  s.level = level;
  s.env.setLevel(level);
  const std::uint64_t seed = sim::VectorEnv::episodeSeed(slotSeed(), s.index, s.episode);
  const sim::Family f = config_.mixesFamilies(level)
                            ? trainingFamily(seed, config_.train.office_share, config_.train.coffee_share)
                            : sim::Family::Random;
  s.mixed = f != sim::Family::Random;
  if (s.mixed) {
    s.obs = s.env.reset(sim::generate(f, seed, 0, config_.env.scenario.random), seed);
  } else {
    s.obs = s.env.reset(seed);
  }
  if (s.steering) {
    s.steering->reset();
    s.steering->steer(s.obs);
  }
  if (s.teacher) s.teacher->reset();
  s.maps.clear(), s.states.clear(), s.actions.clear(), s.teachers.clear(), s.margins.clear(), s.rewards.clear();
  s.ret = 0.0;
  const auto& net = config_.networkConfig();
  s.pushFrame(s.obs, net.map_height, net.map_width);
  s.selector.reset(newestFrame(s.obs, net.map_height, net.map_width));
}

void Trainer::stepSlots(std::size_t begin, std::size_t end, std::size_t stride) {
  const auto& net = config_.networkConfig();
  const rl::Network<float>& model = network();
  const double eps = ppo_ ? 0.0 : epsilon();
  const std::size_t hw = static_cast<std::size_t>(net.map_height) * net.map_width;
  for (std::size_t i = begin; i < end; i += stride) {
    EnvSlot& s = *slots_[i];
    int action = 0;
    if (ppo_) {
      // Sample the policy; record the input, log π(a) (log-softmax in float, as ppoLoss) and V(s).
      const rl::Matrix<float>& logits = s.selector.evaluate(model);
      const float value = s.selector.value();
      const Eigen::Index A = logits.rows();
      const float mx = logits.col(0).maxCoeff();
      float z = 0.0f;
      for (Eigen::Index a = 0; a < A; ++a) z += std::exp(logits(a, 0) - mx);
      const double u = s.rng.uniform();
      double acc = 0.0;
      action = static_cast<int>(A) - 1;
      for (Eigen::Index a = 0; a < A; ++a) {
        acc += static_cast<double>(std::exp(logits(a, 0) - mx) / z);
        if (u < acc) {
          action = static_cast<int>(a);
          break;
        }
      }
      const float logp = logits(action, 0) - mx - std::log(z);
      const rl::FrameHistory& h = s.selector.history();
      for (int j = 0; j < h.frames(); ++j) s.seg_maps.insert(s.seg_maps.end(), h.map(j), h.map(j) + hw);
      const float* st = h.state(h.frames() - 1);
      s.seg_states.insert(s.seg_states.end(), st, st + net.state_dim);
      s.seg_steps.push_back({action, logp, value, 0.0f, false, false, 0.0f});
    } else {
      const int label = teacherLabel(s);
      const bool explore = s.rng.uniform() < eps;
      const auto random_action = static_cast<int>(s.rng.uniformInt(sim::kNumActions));
      action = explore ? random_action : s.selector.greedy(model);
      // DAgger: the teacher drives a share of the steps that falls to train.teacher_floor over
      // train.teacher_steps.
      if (label >= 0 && (config_.train.teacher_steps > 0 || config_.train.teacher_floor > 0) &&
          s.rng.uniform() < teacherShare())
        action = label;
      // The passage tracker takes the narrow stretches (the network still evaluates every step,
      // so its recurrent state stays whole); exploring steps stay random.
      if (!explore && s.steering && s.steering->trackerAction() >= 0) action = s.steering->trackerAction();
      if (shield_) {
        // Through the shield: a vetoed choice becomes the best safe action (explore: a
        // random safe one, drawn from the same uniform variate).
        const std::uint32_t unsafe = shield_->unsafe(newestFrame(s.obs, net.map_height, net.map_width).map);
        if (unsafe & (1u << action)) {
          if (explore) {
            int safe[sim::kNumActions], count = 0;
            for (int a = 0; a < sim::kNumActions; ++a)
              if (!(unsafe & (1u << a))) safe[count++] = a;
            action = count ? safe[random_action % count] : action;
          } else {
            action = ActionShield::best(s.selector.output().data(), unsafe);
          }
        }
      }
    }
    sim::StepResult r = s.env.step(action);
    if (s.steering) s.steering->steer(r.observation);
    s.actions.push_back(action);
    s.rewards.push_back(static_cast<float>(r.reward));
    s.ret += r.reward;
    s.pushFrame(r.observation, net.map_height, net.map_width);
    if (ppo_) {
      rl::PpoAgent::Step& st = s.seg_steps.back();
      st.reward = static_cast<float>(r.reward * config_.train.reward_scale);
      if (r.terminated) st.terminal = st.episode_end = true;
      if (r.truncated && !r.terminated) {  // timeout: bootstrap from the final observation
        s.selector.push(newestFrame(r.observation, net.map_height, net.map_width), model);
        s.selector.evaluate(model);
        st.episode_end = true;
        st.bootstrap = s.selector.value();
      }
    }
    if (r.terminated || r.truncated) {
      s.finished = true;
      FinishedEpisode& d = s.done;
      d.rank = rank_;
      d.slot = s.index;
      d.episode = s.episode;
      d.success = r.info.success;
      d.collision = r.info.collision;
      d.timeout = !r.info.success && !r.info.collision;
      d.maps.swap(s.maps), d.states.swap(s.states);
      d.actions.swap(s.actions), d.rewards.swap(s.rewards);
      d.teachers.swap(s.teachers);
      d.margins.swap(s.margins);
      d.ret = s.ret;
      d.level = s.level;
      d.mixed = s.mixed;
      ++s.episode;
      startEpisode(s, curriculum_->level());
    } else {
      s.obs = std::move(r.observation);
      s.selector.push(newestFrame(s.obs, net.map_height, net.map_width), model);
    }
  }
}

void Trainer::finishEpisode(const FinishedEpisode& d) {
  const auto& net = config_.networkConfig();
  const std::size_t hw = static_cast<std::size_t>(net.map_height) * net.map_width;
  const std::size_t steps = d.actions.size();
  if (agent_) {  // DQN: the episode into the sequence replay (PPO recorded it step by step)
    // A timeout episode: its last train.timeout_replay_steps steps only.
    const auto cap = static_cast<std::size_t>(config_.train.timeout_replay_steps);
    const std::size_t first = d.timeout && cap > 0 && steps > cap ? steps - cap : 0;
    agent_->beginEpisode(d.frame(first, hw));
    for (std::size_t t = first; t < steps; ++t) {
      const bool last = t + 1 == steps;
      agent_->observe(d.actions[t], static_cast<float>(d.rewards[t] * config_.train.reward_scale),
                      last && !d.timeout, d.frame(t + 1, hw), d.labelled() ? d.teachers[t] : -1,
                      d.margins.empty() ? nullptr : d.margins.data() + t * perception::kNumActions);
    }
  }
  EpisodeLog log;
  log.env_steps = env_steps_;
  log.episode = static_cast<std::int64_t>(episodes_.size());
  log.level = d.level;
  log.episode_return = d.ret;
  log.success = d.success, log.collision = d.collision, log.timeout = d.timeout;
  log.length = static_cast<int>(steps);
  log.epsilon = epsilon();
  log.mean_loss = loss_count_ ? loss_sum_ / loss_count_ : std::numeric_limits<double>::quiet_NaN();
  log.mean_q = loss_count_ ? q_sum_ / loss_count_ : std::numeric_limits<double>::quiet_NaN();
  loss_sum_ = q_sum_ = 0.0;
  loss_count_ = 0;
  log.rank = d.rank;
  log.wall_s = wall_offset_s_ + (nowSeconds() - start_wall_);
  episodes_.push_back(log);

  // The curriculum counts the random-family episodes of its level below the final one.
  if (config_.curriculum.enabled && d.level == curriculum_->level() && !d.mixed &&
      curriculum_->level() < config_.env.scenario.random.finalLevel()) {
    curriculum_->record(d.success);
  }
}

void Trainer::ppoUpdate() {
  const auto& net = config_.networkConfig();
  const std::size_t per_step = static_cast<std::size_t>(net.historyFrames()) * net.map_height * net.map_width;
  double value_sum = 0.0;
  std::size_t count = 0;
  for (auto& slot : slots_) {
    EnvSlot& s = *slot;
    if (s.seg_steps.empty()) continue;
    rl::PpoAgent::Step& last = s.seg_steps.back();
    if (!last.episode_end) {  // the rollout ends inside an episode: bootstrap from V(now)
      s.selector.evaluate(ppo_->network());
      last.episode_end = true;
      last.bootstrap = s.selector.value();
    }
    for (std::size_t t = 0; t < s.seg_steps.size(); ++t) {
      ppo_->record(s.seg_maps.data() + t * per_step, s.seg_states.data() + t * static_cast<std::size_t>(net.state_dim),
                   s.seg_steps[t]);
      value_sum += s.seg_steps[t].value;
      ++count;
    }
    s.seg_maps.clear(), s.seg_states.clear(), s.seg_steps.clear();
  }
  rl::setThreads(config_.train.threads);
  const rl::PpoStats st = ppo_->update();
  const auto& p = config_.ppo.agent;
  const double loss = st.policy_loss + p.value_coef * st.value_loss - p.entropy_coef * st.entropy;
  loss_sum_ += loss;
  q_sum_ += count ? value_sum / static_cast<double>(count) : 0.0;
  ++loss_count_;
  last_loss_ = loss;
}


}  // namespace drqn::nav

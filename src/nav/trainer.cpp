#include "drqn/nav/trainer.hpp"

#include "drqn/nav/plot.hpp"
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

namespace {

double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Exact text form of a double (hex float), for the trainer state file.
std::string hexDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}
double parseDouble(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

void writeTextAtomically(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream f(tmp, std::ios::binary);
    f << text;
    if (!f) throw Error(path.string() + ": cannot write");
  }
  fs::rename(tmp, path);
}

const char* kLogHeader =
    "env_steps,episode,level,return,success,collision,timeout,length,epsilon,mean_loss,mean_q,wall_s\n";
const char* kEvalHeader =
    "env_steps,updates,level,episodes,success_rate,collision_rate,timeout_rate,expected_return,"
    "reach_time,aavc,wall_s\n";

std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
  std::vector<std::vector<std::string>> rows;
  std::ifstream f(path);
  std::string line;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    if (line.empty()) continue;
    std::vector<std::string> cells;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) cells.push_back(cell);
    rows.push_back(std::move(cells));
  }
  return rows;
}

}  // namespace

sim::Family trainingFamily(std::uint64_t episode_seed, double office_share, double coffee_share) {
  const double u = static_cast<double>(sim::mixSeed(episode_seed ^ 0x46414D494C59ull) >> 11) * 0x1.0p-53;
  if (u < office_share) return sim::Family::Office;
  if (u < office_share + coffee_share) return sim::Family::Coffee;
  return sim::Family::Random;
}

struct Trainer::EnvSlot {
  EnvSlot(int i, const sim::EnvConfig& env_config, const rl::NetworkConfig& net, bool carry, std::uint64_t seed)
      : index(i), env(env_config), selector(net, carry), rng(seed * 0x9E3779B97F4A7C15ull + 977 * (i + 1)) {}
  int index;
  sim::Env env;
  rl::ActionSelector selector;
  rl::Rng rng;
  std::uint64_t episode = 0;  // index of the current episode of this environment
  int level = 0;
  bool mixed = false;  // the running episode comes from the office-like or coffee-like generator
  sim::Observation obs;
  std::optional<WaypointSteering> steering;  // config.waypoints, when enabled
  // The running episode: the newest map and the state of every observation, and the steps.
  std::vector<std::uint8_t> maps;
  std::vector<float> states;
  std::vector<int> actions;
  std::vector<float> rewards;
  double ret = 0.0;
  // Set by a worker when the episode ended in this vector step; consumed by the main thread.
  bool finished = false;
  bool success = false, collision = false, timeout = false;
  std::vector<std::uint8_t> done_maps;
  std::vector<float> done_states;
  std::vector<int> done_actions;
  std::vector<float> done_rewards;
  double done_ret = 0.0;
  int done_level = 0;
  bool done_mixed = false;
  // PPO: this environment's steps since the last update (policy inputs of historyFrames() maps,
  // newest states, the steps).
  std::vector<std::uint8_t> seg_maps;
  std::vector<float> seg_states;
  std::vector<rl::PpoAgent::Step> seg_steps;

  void pushFrame(const sim::Observation& o, int rows, int cols) {
    const rl::Frame f = newestFrame(o, rows, cols);
    maps.insert(maps.end(), f.map, f.map + f.map_size);
    states.insert(states.end(), o.state.begin(), o.state.end());
  }
  rl::Frame frame(std::size_t t, std::size_t hw) const {
    rl::Frame f;
    f.map = done_maps.data() + t * hw;
    f.map_size = hw;
    f.state = done_states.data() + 4 * t;
    f.state_size = 4;
    return f;
  }
};

Trainer::Trainer(const TrainConfig& config, const std::string& out_dir, bool resume)
    : config_(config), out_dir_(out_dir) {
  config_.validate();
  std::error_code ec;
  const fs::path dir(out_dir_);
  const bool has_run = fs::exists(dir / "checkpoint.bin") || fs::exists(dir / "log.csv");
  if (resume && !fs::exists(dir / "checkpoint.bin")) {
    throw Error(out_dir_ + ": nothing to resume (no checkpoint.bin)");
  }
  if (!resume && has_run) {
    throw Error(out_dir_ + ": holds a training run already; use --resume or another --out");
  }
  fs::create_directories(dir, ec);
  if (ec) throw Error(out_dir_ + ": cannot create the directory (" + ec.message() + ")");

  if (config_.isPpo()) {
    ppo_ = std::make_unique<rl::PpoAgent>(config_.ppoAgent());
  } else {
    agent_ = std::make_unique<rl::DqnAgent>(config_.agent);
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
    slots_.push_back(std::make_unique<EnvSlot>(i, config_.env, config_.networkConfig(), carry, config_.seed));
    if (config_.waypoints.enabled) {
      slots_.back()->steering.emplace(waypointConfig(), config_.env.costmap);
      slots_.back()->steering->setTracker(config_.tracker);
    }
  }
  next_eval_ = config_.train.eval_every;
  next_checkpoint_ = config_.train.checkpoint_every;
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

const rl::Network<float>& Trainer::network() const { return agent_ ? agent_->online() : ppo_->network(); }

std::int64_t Trainer::updates() const { return agent_ ? agent_->updates() : ppo_->updates(); }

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

WaypointConfig Trainer::waypointConfig() const {
  WaypointConfig c = config_.waypoints;
  c.period_s = config_.env.robot.period_s;
  return c;
}

void Trainer::startEpisode(EnvSlot& s, int level) {
  s.level = level;
  s.env.setLevel(level);
  const std::uint64_t seed = sim::VectorEnv::episodeSeed(config_.seed, s.index, s.episode);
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
  s.maps.clear(), s.states.clear(), s.actions.clear(), s.rewards.clear();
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
      const bool explore = s.rng.uniform() < eps;
      const auto random_action = static_cast<int>(s.rng.uniformInt(sim::kNumActions));
      action = explore ? random_action : s.selector.greedy(model);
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
      s.success = r.info.success;
      s.collision = r.info.collision;
      s.timeout = !r.info.success && !r.info.collision;
      s.done_maps.swap(s.maps), s.done_states.swap(s.states);
      s.done_actions.swap(s.actions), s.done_rewards.swap(s.rewards);
      s.done_ret = s.ret;
      s.done_level = s.level;
      s.done_mixed = s.mixed;
      ++s.episode;
      startEpisode(s, curriculum_->level());
    } else {
      s.obs = std::move(r.observation);
      s.selector.push(newestFrame(s.obs, net.map_height, net.map_width), model);
    }
  }
}

void Trainer::finishEpisode(EnvSlot& s) {
  const auto& net = config_.networkConfig();
  const std::size_t hw = static_cast<std::size_t>(net.map_height) * net.map_width;
  const std::size_t steps = s.done_actions.size();
  if (agent_) {  // DQN: the whole episode into the sequence replay (PPO recorded it step by step)
    agent_->beginEpisode(s.frame(0, hw));
    for (std::size_t t = 0; t < steps; ++t) {
      const bool last = t + 1 == steps;
      agent_->observe(s.done_actions[t], static_cast<float>(s.done_rewards[t] * config_.train.reward_scale),
                      last && !s.timeout, s.frame(t + 1, hw));
    }
  }
  EpisodeLog log;
  log.env_steps = env_steps_;
  log.episode = static_cast<std::int64_t>(episodes_.size());
  log.level = s.done_level;
  log.episode_return = s.done_ret;
  log.success = s.success, log.collision = s.collision, log.timeout = s.timeout;
  log.length = static_cast<int>(steps);
  log.epsilon = epsilon();
  log.mean_loss = loss_count_ ? loss_sum_ / loss_count_ : std::numeric_limits<double>::quiet_NaN();
  log.mean_q = loss_count_ ? q_sum_ / loss_count_ : std::numeric_limits<double>::quiet_NaN();
  loss_sum_ = q_sum_ = 0.0;
  loss_count_ = 0;
  log.wall_s = wall_offset_s_ + (nowSeconds() - start_wall_);
  episodes_.push_back(log);
  s.finished = false;

  // The curriculum counts the random-family episodes of its level below the final one.
  if (config_.curriculum.enabled && s.done_level == curriculum_->level() && !s.done_mixed &&
      curriculum_->level() < config_.env.scenario.random.finalLevel()) {
    curriculum_->record(s.success);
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

void Trainer::evaluate() {
  std::vector<sim::EnvConfig> envs;
  const std::vector<sim::Family> families =
      config_.train.eval_families.empty() ? std::vector<sim::Family>{config_.env.scenario.family}
                                          : config_.train.eval_families;
  for (const sim::Family family : families) {
    sim::EnvConfig env = config_.env;
    env.scenario.family = family;
    if (env.scenario.family == sim::Family::Random && !env.scenario.fixed) {
      env.scenario.level = config_.train.eval_level >= 0 ? config_.train.eval_level
                                                         : env.scenario.random.finalLevel();
    }
    envs.push_back(env);
  }
  rl::Network<float> copy(config_.networkConfig(), 0);
  copy.copyParametersFrom(network());
  ModelInfo info;  // sensing not recorded: the evaluation uses this run's own environment
  info.agent = ppo_ ? "ppo" : "dqn";
  info.stored_state = !ppo_ && config_.agent.stored_state;
  ModelPolicy policy(std::move(copy), info);
  if (shield_) policy.setShield(*shield_);
  std::unique_ptr<Policy> steered;
  if (config_.waypoints.enabled) {
    auto waypoint = std::make_unique<WaypointPolicy>(std::make_unique<ModelPolicy>(std::move(policy)),
                                                     waypointConfig(), config_.env.costmap);
    waypoint->setTracker(config_.tracker);
    steered = std::move(waypoint);
  }
  const Policy& acting = steered ? *steered : static_cast<const Policy&>(policy);
  EvalOptions opt;
  opt.episodes = config_.train.eval_episodes;
  opt.first_seed = config_.train.eval_seed;
  opt.threads = config_.train.threads;
  rl::setThreads(1);
  std::vector<EpisodeResult> results;
  for (const auto& env : envs) {
    auto r = runEpisodes(env, acting, opt);
    results.insert(results.end(), std::make_move_iterator(r.begin()), std::make_move_iterator(r.end()));
  }
  EvalLog e;
  e.env_steps = env_steps_;
  e.updates = updates();
  e.level = curriculum_->level();
  e.metrics = summarize("heldout", results);
  e.wall_s = wall_offset_s_ + (nowSeconds() - start_wall_);
  evals_.push_back(e);
  // Best by held-out success rate, then by expected return.
  const double score = e.metrics.success_rate * 1e6 + e.metrics.expected_return;
  if (score > best_eval_) {
    best_eval_ = score;
    saveModel((fs::path(out_dir_) / "model.bin").string());
  }
}

void Trainer::run(const std::atomic<bool>& stop, const std::function<void(const Progress&)>& report,
                  double report_every_s) {
  start_wall_ = nowSeconds();
  double last_report = -1e9;
  const int threads = config_.train.threads;
  const std::size_t n = slots_.size();
  std::int64_t steps_at_start = env_steps_;
  while (env_steps_ < config_.train.total_env_steps && !stop.load()) {
    if (config_.train.max_wall_s > 0 && nowSeconds() - start_wall_ > config_.train.max_wall_s) break;
    // Rollout: every environment one step, on `threads` workers of the rl module's thread pool
    // (the pool the learner's kernels use: separate threads would compete with its spinning
    // workers for the cores), each network evaluation on its worker alone.
    const std::size_t workers = std::min<std::size_t>(static_cast<std::size_t>(threads), n);
    rl::setThreads(threads);
    rl::parallelWorkers(static_cast<int>(workers),
                        [&](int w) { stepSlots(static_cast<std::size_t>(w), n, workers); });
    env_steps_ += static_cast<std::int64_t>(n);
    for (auto& s : slots_) {
      if (s->finished) finishEpisode(*s);
    }
    // Learner: PPO after every rollout; DQN updates at the configured replay ratio, on all threads.
    if (ppo_) {
      if (static_cast<int>(slots_.front()->seg_steps.size()) >= config_.ppo.rollout_steps) ppoUpdate();
    } else if (env_steps_ >= config_.train.learning_starts && agent_->canUpdate()) {
      update_debt_ += static_cast<double>(n) * config_.train.updates_per_step;
      rl::setThreads(threads);
      while (update_debt_ >= 1.0) {
        const rl::UpdateStats st = agent_->update();
        loss_sum_ += st.loss, q_sum_ += st.mean_q, ++loss_count_;
        last_loss_ = st.loss;
        update_debt_ -= 1.0;
      }
    }
    if (config_.train.eval_every > 0 && env_steps_ >= next_eval_) {
      evaluate();
      next_eval_ += config_.train.eval_every;
    }
    if (config_.train.checkpoint_every > 0 && env_steps_ >= next_checkpoint_) {
      writeCheckpoint();
      next_checkpoint_ += config_.train.checkpoint_every;
    }
    const double now = nowSeconds();
    if (report && now - last_report >= report_every_s) {
      Progress p = progress();
      p.steps_per_s = static_cast<double>(env_steps_ - steps_at_start) / std::max(1e-9, now - start_wall_);
      report(p);
      last_report = now;
    }
  }
  if (evals_.empty() || evals_.back().env_steps != env_steps_) {
    if (env_steps_ >= config_.train.total_env_steps) evaluate();  // the final model is judged too
  }
  writeCheckpoint();
  if (report) {
    Progress p = progress();
    p.steps_per_s = static_cast<double>(env_steps_ - steps_at_start) / std::max(1e-9, nowSeconds() - start_wall_);
    report(p);
  }
}

Progress Trainer::progress() const {
  Progress p;
  p.env_steps = env_steps_;
  p.total_env_steps = config_.train.total_env_steps;
  p.episodes = static_cast<std::int64_t>(episodes_.size());
  p.updates = updates();
  p.level = curriculum_->level();
  int sum = 0, count = 0;  // every logged episode of this level, mixed families too
  for (auto it = episodes_.rbegin(); it != episodes_.rend() && count < config_.curriculum.window; ++it) {
    if (it->level != p.level) break;
    sum += it->success, ++count;
  }
  p.recent_success = count ? static_cast<double>(sum) / count : 0.0;
  p.epsilon = epsilon();
  p.loss = last_loss_;
  p.wall_s = wall_offset_s_ + (nowSeconds() - start_wall_);
  p.best_eval_success = evals_.empty() ? -1.0 : 0.0;
  for (const auto& e : evals_) p.best_eval_success = std::max(p.best_eval_success, e.metrics.success_rate);
  return p;
}

void Trainer::appendLogs() {
  const fs::path dir(out_dir_);
  std::ostringstream log;
  log << kLogHeader;
  char line[512];
  for (const auto& e : episodes_) {
    std::snprintf(line, sizeof line, "%lld,%lld,%d,%.6g,%d,%d,%d,%d,%.6g,%.6g,%.6g,%.3f\n",
                  static_cast<long long>(e.env_steps), static_cast<long long>(e.episode), e.level,
                  e.episode_return, e.success, e.collision, e.timeout, e.length, e.epsilon, e.mean_loss,
                  e.mean_q, e.wall_s);
    log << line;
  }
  writeTextAtomically(dir / "log.csv", log.str());
  std::ostringstream ev;
  ev << kEvalHeader;
  for (const auto& e : evals_) {
    const auto& m = e.metrics;
    std::snprintf(line, sizeof line, "%lld,%lld,%d,%d,%.6g,%.6g,%.6g,%.6g,%.6g,%.6g,%.3f\n",
                  static_cast<long long>(e.env_steps), static_cast<long long>(e.updates), e.level,
                  m.episodes, m.success_rate, m.collision_rate, m.timeout_rate, m.expected_return,
                  m.reach_time, m.aavc, e.wall_s);
    ev << line;
  }
  writeTextAtomically(dir / "eval.csv", ev.str());
}

void Trainer::writeCurve() const {
  CurveSeries s = seriesFromLogs(ppo_ ? "ppo" : config_.network, episodes_, evals_);
  writeCurvePng((fs::path(out_dir_) / "curve.png").string(), {s}, config_.curriculum.window);
}

void Trainer::writeCheckpoint() {
  const fs::path dir(out_dir_);
  appendLogs();
  if (!episodes_.empty()) writeCurve();
  if (agent_) {
    agent_->saveCheckpoint((dir / "checkpoint.bin.tmp").string(), /*include_replay=*/true);
  } else {
    ppo_->saveCheckpoint((dir / "checkpoint.bin.tmp").string());
  }
  const bool slot_state = ppo_ || config_.agent.stored_state;
  if (slot_state) writeSlotState((dir / "slots.bin").string());
  YAML::Node st;
  st["env_steps"] = env_steps_;
  st["update_debt"] = hexDouble(update_debt_);
  st["level"] = curriculum_->level();
  std::string w;
  for (bool v : curriculum_->window()) w += v ? '1' : '0';
  st["window"] = w;
  st["best_eval"] = hexDouble(best_eval_);
  st["next_eval"] = next_eval_;
  st["next_checkpoint"] = next_checkpoint_;
  st["loss_sum"] = hexDouble(loss_sum_);
  st["q_sum"] = hexDouble(q_sum_);
  st["loss_count"] = loss_count_;
  st["last_loss"] = hexDouble(last_loss_);
  st["wall_s"] = hexDouble(wall_offset_s_ + (nowSeconds() - start_wall_));
  for (const auto& s : slots_) {
    YAML::Node e;
    e["episode"] = s->episode;
    e["level"] = s->level;
    e["actions"] = s->actions;
    const auto rs = s->rng.state();
    for (auto v : rs) e["rng"].push_back(std::to_string(v));
    st["envs"].push_back(e);
  }
  writeTextAtomically(dir / "trainer_state.yaml", YAML::Dump(st) + "\n");
  fs::rename(dir / "checkpoint.bin.tmp", dir / "checkpoint.bin");
}

namespace {

template <typename T>
rl::TensorRecord rawTensor(const std::string& name, rl::DType dtype, std::vector<std::uint64_t> shape,
                           const T* data, std::size_t count) {
  rl::TensorRecord t;
  t.name = name;
  t.dtype = dtype;
  t.shape = std::move(shape);
  t.data.resize(count * sizeof(T));
  if (count) std::memcpy(t.data.data(), data, count * sizeof(T));  // little-endian host (x86-64)
  return t;
}

template <typename T>
void readRaw(const rl::Container& c, const std::string& name, rl::DType dtype, std::size_t count, T* out) {
  const rl::TensorRecord* t = c.find(name);
  if (!t || t->dtype != dtype || t->data.size() != count * sizeof(T)) {
    throw Error("slots.bin: tensor " + name + " is missing or has another size");
  }
  if (count) std::memcpy(out, t->data.data(), count * sizeof(T));
}

}  // namespace

// slots.bin: per environment the LSTM state carried by stored-state acting and PPO's steps since
// the last update (inputs, states, actions, log-probabilities, values, rewards, flags).
void Trainer::writeSlotState(const std::string& path) const {
  const auto& net = config_.networkConfig();
  const std::size_t per_step = static_cast<std::size_t>(net.historyFrames()) * net.map_height * net.map_width;
  const std::size_t sd = static_cast<std::size_t>(net.state_dim);
  rl::Container c;
  c.kind = rl::FileKind::Checkpoint;
  c.architecture = net.toText();
  std::ostringstream meta;
  meta << "content=trainer_slots\nslots=" << slots_.size() << "\n";
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    const EnvSlot& s = *slots_[i];
    const std::string k = "slot" + std::to_string(i) + ".";
    if (s.selector.carryState()) {
      const auto H = static_cast<std::uint64_t>(net.lstm_hidden);
      c.tensors.push_back(rawTensor(k + "h", rl::DType::Float32, {H}, s.selector.stateH().data(), H));
      c.tensors.push_back(rawTensor(k + "c", rl::DType::Float32, {H}, s.selector.stateC().data(), H));
    }
    const std::size_t n = s.seg_steps.size();
    meta << k << "steps=" << n << "\n";
    if (n == 0) continue;
    std::vector<std::int32_t> actions(n);
    std::vector<float> values(4 * n);
    std::vector<std::uint8_t> flags(2 * n);
    for (std::size_t t = 0; t < n; ++t) {
      const auto& st = s.seg_steps[t];
      actions[t] = st.action;
      values[4 * t] = st.logp, values[4 * t + 1] = st.value, values[4 * t + 2] = st.reward, values[4 * t + 3] = st.bootstrap;
      flags[2 * t] = st.terminal, flags[2 * t + 1] = st.episode_end;
    }
    const auto N = static_cast<std::uint64_t>(n);
    c.tensors.push_back(rawTensor(k + "maps", rl::DType::UInt8, {N, per_step}, s.seg_maps.data(), n * per_step));
    c.tensors.push_back(rawTensor(k + "states", rl::DType::Float32, {N, sd}, s.seg_states.data(), n * sd));
    c.tensors.push_back(rawTensor(k + "actions", rl::DType::Int32, {N}, actions.data(), n));
    c.tensors.push_back(rawTensor(k + "values", rl::DType::Float32, {N, 4}, values.data(), 4 * n));
    c.tensors.push_back(rawTensor(k + "flags", rl::DType::UInt8, {N, 2}, flags.data(), 2 * n));
  }
  c.metadata = meta.str();
  rl::writeContainer(path, c);
}

void Trainer::readSlotState(const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": missing (needed to resume a PPO or stored-state run)");
  const auto& net = config_.networkConfig();
  const std::size_t per_step = static_cast<std::size_t>(net.historyFrames()) * net.map_height * net.map_width;
  const std::size_t sd = static_cast<std::size_t>(net.state_dim);
  try {
    const rl::Container c = rl::readContainer(path, rl::FileKind::Checkpoint);
    const auto kv = rl::parseKeyValues(c.metadata);
    if (rl::requireKey(kv, "content") != "trainer_slots" || c.architecture != net.toText() ||
        std::stoul(rl::requireKey(kv, "slots")) != slots_.size()) {
      throw Error("written for another configuration");
    }
    for (std::size_t i = 0; i < slots_.size(); ++i) {
      EnvSlot& s = *slots_[i];
      const std::string k = "slot" + std::to_string(i) + ".";
      if (s.selector.carryState()) {
        rl::Matrix<float> h(net.lstm_hidden, 1), cc(net.lstm_hidden, 1);
        readRaw(c, k + "h", rl::DType::Float32, static_cast<std::size_t>(net.lstm_hidden), h.data());
        readRaw(c, k + "c", rl::DType::Float32, static_cast<std::size_t>(net.lstm_hidden), cc.data());
        s.selector.setCarriedState(h, cc);
      }
      const std::size_t n = std::stoul(rl::requireKey(kv, k + "steps"));
      s.seg_maps.assign(n * per_step, 0);
      s.seg_states.assign(n * sd, 0.0f);
      s.seg_steps.assign(n, rl::PpoAgent::Step{0, 0.0f, 0.0f, 0.0f, false, false, 0.0f});
      if (n == 0) continue;
      std::vector<std::int32_t> actions(n);
      std::vector<float> values(4 * n);
      std::vector<std::uint8_t> flags(2 * n);
      readRaw(c, k + "maps", rl::DType::UInt8, n * per_step, s.seg_maps.data());
      readRaw(c, k + "states", rl::DType::Float32, n * sd, s.seg_states.data());
      readRaw(c, k + "actions", rl::DType::Int32, n, actions.data());
      readRaw(c, k + "values", rl::DType::Float32, 4 * n, values.data());
      readRaw(c, k + "flags", rl::DType::UInt8, 2 * n, flags.data());
      for (std::size_t t = 0; t < n; ++t) {
        s.seg_steps[t] = {actions[t], values[4 * t], values[4 * t + 1], values[4 * t + 2],
                          flags[2 * t] != 0, flags[2 * t + 1] != 0, values[4 * t + 3]};
      }
    }
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  } catch (const std::exception& e) {  // rl::FormatError, std::stoul
    throw Error(path + ": " + e.what());
  }
}

void Trainer::restoreCheckpoint() {
  const fs::path dir(out_dir_);
  if (!fs::exists(dir / "trainer_state.yaml")) throw Error(out_dir_ + ": trainer_state.yaml is missing");
  try {
    if (agent_) {
      agent_->loadCheckpoint((dir / "checkpoint.bin").string());
    } else {
      ppo_->loadCheckpoint((dir / "checkpoint.bin").string());
    }
  } catch (const std::exception& e) {
    throw Error(out_dir_ + "/checkpoint.bin: " + e.what() + " (was it written with this configuration?)");
  }
  const YAML::Node st = YAML::LoadFile((dir / "trainer_state.yaml").string());
  env_steps_ = st["env_steps"].as<std::int64_t>();
  update_debt_ = parseDouble(st["update_debt"].as<std::string>());
  std::deque<bool> window;
  for (char ch : st["window"].as<std::string>("")) window.push_back(ch == '1');
  curriculum_->restore(st["level"].as<int>(), std::move(window));
  best_eval_ = parseDouble(st["best_eval"].as<std::string>());
  next_eval_ = st["next_eval"].as<std::int64_t>();
  next_checkpoint_ = st["next_checkpoint"].as<std::int64_t>();
  loss_sum_ = parseDouble(st["loss_sum"].as<std::string>());
  q_sum_ = parseDouble(st["q_sum"].as<std::string>());
  loss_count_ = st["loss_count"].as<int>();
  last_loss_ = parseDouble(st["last_loss"].as<std::string>());
  wall_offset_s_ = parseDouble(st["wall_s"].as<std::string>());
  const YAML::Node envs = st["envs"];
  if (!envs || envs.size() != slots_.size()) {
    throw Error(out_dir_ + "/trainer_state.yaml: holds " + std::to_string(envs ? envs.size() : 0) +
                " environments, the configuration " + std::to_string(slots_.size()));
  }
  // Each environment is rebuilt by replaying its running episode's actions from its seed.
  const auto& net = config_.networkConfig();
  const rl::Network<float>& model = network();
  for (std::size_t i = 0; i < slots_.size(); ++i) {
    EnvSlot& s = *slots_[i];
    s.episode = envs[i]["episode"].as<std::uint64_t>();
    startEpisode(s, envs[i]["level"].as<int>());
    for (int a : envs[i]["actions"].as<std::vector<int>>()) {
      sim::StepResult r = s.env.step(a);
      if (s.steering) s.steering->steer(r.observation);
      s.actions.push_back(a);
      s.rewards.push_back(static_cast<float>(r.reward));
      s.ret += r.reward;
      s.pushFrame(r.observation, net.map_height, net.map_width);
      s.obs = std::move(r.observation);
      s.selector.push(newestFrame(s.obs, net.map_height, net.map_width), model);
    }
    std::array<std::uint64_t, 4> rs{};
    for (int k = 0; k < 4; ++k) rs[k] = std::stoull(envs[i]["rng"][k].as<std::string>());
    s.rng.setState(rs);
  }
  // PPO's partial rollouts and the carried LSTM states of stored-state acting.
  if (ppo_ || config_.agent.stored_state) readSlotState((dir / "slots.bin").string());
  // Logs written at the checkpoint.
  for (const auto& r : readCsv(dir / "log.csv")) {
    if (r.size() < 12) continue;
    EpisodeLog e;
    e.env_steps = std::stoll(r[0]), e.episode = std::stoll(r[1]), e.level = std::stoi(r[2]);
    e.episode_return = parseDouble(r[3]);
    e.success = r[4] == "1", e.collision = r[5] == "1", e.timeout = r[6] == "1";
    e.length = std::stoi(r[7]), e.epsilon = parseDouble(r[8]);
    e.mean_loss = parseDouble(r[9]), e.mean_q = parseDouble(r[10]), e.wall_s = parseDouble(r[11]);
    episodes_.push_back(e);
  }
  for (const auto& r : readCsv(dir / "eval.csv")) {
    if (r.size() < 11) continue;
    EvalLog e;
    e.env_steps = std::stoll(r[0]), e.updates = std::stoll(r[1]), e.level = std::stoi(r[2]);
    e.metrics.scenario = "heldout";
    e.metrics.episodes = std::stoi(r[3]);
    e.metrics.success_rate = parseDouble(r[4]), e.metrics.collision_rate = parseDouble(r[5]);
    e.metrics.timeout_rate = parseDouble(r[6]), e.metrics.expected_return = parseDouble(r[7]);
    e.metrics.reach_time = parseDouble(r[8]), e.metrics.aavc = parseDouble(r[9]);
    e.wall_s = parseDouble(r[10]);
    evals_.push_back(e);
  }
}

}  // namespace drqn::nav

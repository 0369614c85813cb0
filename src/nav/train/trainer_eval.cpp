/// @file trainer_eval.cpp  The Trainer's held-out evaluations, progress, logs and curve.
#include "drqn/nav/train/trainer.hpp"

#include "drqn/nav/control/controller.hpp"
#include "drqn/nav/control/dwa.hpp"

#include "trainer_detail.hpp"
#include "drqn/nav/eval/plot.hpp"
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
  // The run's own stack (shield, planner, tracker) around the network, by the one function
  // that builds every stack.
  ControllerConfig controller;
  controller.shield = config_.shield;
  controller.planner = config_.waypoints;
  controller.tracker = config_.tracker;
  controller.tracker.enabled = config_.tracker.enabled && config_.waypoints.enabled;
  const std::unique_ptr<Policy> stack =
      buildStack(std::make_unique<ModelPolicy>(std::move(copy), info), controller, config_.env, DwaConfig{});
  const Policy& acting = *stack;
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
  if (comm_) {  // an MPI run of more than one process (trainer_mpi.cpp)
    if (rank_ == 0) {
      runLearner(stop, report, report_every_s);
    } else {
      runActor(stop);
    }
    return;
  }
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
      if (s->finished) finishEpisode(s->done), s->finished = false;
    }
    // Learner: PPO after every rollout; DQN updates at the configured replay ratio, on all threads.
    if (ppo_) {
      if (static_cast<int>(slots_.front()->seg_steps.size()) >= config_.ppo.rollout_steps) ppoUpdate();
    } else if (env_steps_ >= config_.train.learning_starts && agent_->canUpdate()) {
      update_debt_ += static_cast<double>(n) * config_.train.updates_per_step;
      rl::setThreads(threads);
      while (update_debt_ >= 1.0) dqnUpdate();
    }
    evaluateAndCheckpointWhenDue();
    const double now = nowSeconds();
    if (report && now - last_report >= report_every_s) {
      report(progressSince(steps_at_start));
      last_report = now;
    }
  }
  finishRun(steps_at_start, report);
}

void Trainer::dqnUpdate() {
  const rl::UpdateStats st = agent_->update();
  loss_sum_ += st.loss, q_sum_ += st.mean_q, ++loss_count_;
  last_loss_ = st.loss;
  if (st.labelled > 0) {
    const double fit = static_cast<double>(st.agreed) / st.labelled;
    teacher_fit_ = std::isnan(teacher_fit_) ? fit : teacher_fit_ + 0.01 * (fit - teacher_fit_);
  }
  update_debt_ -= 1.0;
}

bool Trainer::evaluateAndCheckpointWhenDue() {
  bool any = false;
  if (config_.train.eval_every > 0 && env_steps_ >= next_eval_) {
    evaluate();
    next_eval_ += config_.train.eval_every;
    any = true;
  }
  if (config_.train.checkpoint_every > 0 && env_steps_ >= next_checkpoint_) {
    writeCheckpoint();
    next_checkpoint_ += config_.train.checkpoint_every;
    any = true;
  }
  return any;
}

void Trainer::finishRun(std::int64_t steps_at_start, const std::function<void(const Progress&)>& report) {
  if (evals_.empty() || evals_.back().env_steps != env_steps_) {
    if (env_steps_ >= config_.train.total_env_steps) evaluate();  // the final model is judged too
  }
  writeCheckpoint();
  if (report) report(progressSince(steps_at_start));
}

Progress Trainer::progressSince(std::int64_t steps_at_start) const {
  Progress p = progress();
  p.steps_per_s = static_cast<double>(env_steps_ - steps_at_start) / std::max(1e-9, nowSeconds() - start_wall_);
  return p;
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
  p.teacher_fit = teacher_fit_;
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
    std::snprintf(line, sizeof line, "%lld,%lld,%d,%.6g,%d,%d,%d,%d,%.6g,%.6g,%.6g,%d,%.3f\n",
                  static_cast<long long>(e.env_steps), static_cast<long long>(e.episode), e.level,
                  e.episode_return, e.success, e.collision, e.timeout, e.length, e.epsilon, e.mean_loss,
                  e.mean_q, e.rank, e.wall_s);
    log << line;
  }
  core::writeFileAtomically<Error>((dir / "log.csv").string(), log.str());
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
  core::writeFileAtomically<Error>((dir / "eval.csv").string(), ev.str());
}

void Trainer::writeCurve() const {
  CurveSeries s = seriesFromLogs(ppo_ ? "ppo" : config_.network, episodes_, evals_);
  writeCurvePng((fs::path(out_dir_) / "curve.png").string(), {s}, config_.curriculum.window);
}


}  // namespace drqn::nav

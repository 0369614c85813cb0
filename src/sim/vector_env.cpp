/// @file vector_env.cpp  Thread pool and batched stepping.
#include "drqn/sim/vector_env.hpp"

#include <atomic>
#include <condition_variable>
#include <cstring>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>

namespace drqn::sim {

/// Fixed pool: run(n, fn) calls fn(i) for i in [0, n) on the workers (the caller is one),
/// each taking the next index when it is free, and waits for all. Exceptions are rethrown in the caller (the first
/// by index).
class VectorEnv::Pool {
 public:
  explicit Pool(int threads) : threads_(threads) {
    for (int t = 1; t < threads_; ++t) workers_.emplace_back([this, t] { loop(t); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      ++generation_;
    }
    cv_.notify_all();
    for (auto& w : workers_) w.join();
  }
  int threads() const { return threads_; }

  void run(int n, const std::function<void(int)>& fn) {
    errors_.assign(static_cast<std::size_t>(n), nullptr);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      fn_ = &fn;
      n_ = n;
      next_.store(0, std::memory_order_relaxed);
      pending_ = threads_ - 1;
      ++generation_;
    }
    cv_.notify_all();
    work(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_cv_.wait(lock, [this] { return pending_ == 0; });
    fn_ = nullptr;
    for (auto& e : errors_) {
      if (e) std::rethrow_exception(e);
    }
  }

 private:
  void work(int) {
    for (int i = next_.fetch_add(1, std::memory_order_relaxed); i < n_; i = next_.fetch_add(1, std::memory_order_relaxed)) {
      try {
        (*fn_)(i);
      } catch (...) {
        errors_[static_cast<std::size_t>(i)] = std::current_exception();
      }
    }
  }
  void loop(int t) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait(lock, [&] { return generation_ != seen; });
        seen = generation_;
        if (stop_) return;
      }
      work(t);
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (--pending_ == 0) done_cv_.notify_one();
      }
    }
  }

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable cv_, done_cv_;
  std::uint64_t generation_ = 0;
  int pending_ = 0;
  bool stop_ = false;
  const std::function<void(int)>* fn_ = nullptr;
  int n_ = 0;
  std::atomic<int> next_{0};
  std::vector<std::exception_ptr> errors_;
};

std::uint64_t VectorEnv::episodeSeed(std::uint64_t base_seed, int env_index, std::uint64_t episode) {
  return mixSeed(mixSeed(base_seed) ^ mixSeed((static_cast<std::uint64_t>(env_index) << 40) ^ episode));
}

VectorEnv::VectorEnv(const VectorEnvConfig& config) {
  if (config.num_envs < 1) throw Error("vector env: num_envs must be >= 1 (value " + std::to_string(config.num_envs) + ")");
  if (config.threads < 1) throw Error("vector env: threads must be >= 1 (value " + std::to_string(config.threads) + ")");
  config.env.validate();
  envs_.reserve(static_cast<std::size_t>(config.num_envs));
  for (int i = 0; i < config.num_envs; ++i) envs_.emplace_back(config.env);
  episode_.assign(static_cast<std::size_t>(config.num_envs), 0);
  pool_ = std::make_unique<Pool>(std::min(config.threads, config.num_envs));
}

VectorEnv::~VectorEnv() = default;

int VectorEnv::threads() const { return pool_->threads(); }

void VectorEnv::setLevel(int level) {
  for (Env& e : envs_) e.setLevel(level);
}

namespace {
void putRow(BatchObservation& b, int i, const Observation& o) {
  std::memcpy(b.maps.data() + static_cast<std::size_t>(i) * b.map_size, o.maps.data(), b.map_size);
  std::memcpy(b.states.data() + static_cast<std::size_t>(i) * 4, o.state.data(), 4 * sizeof(float));
}
void shape(BatchObservation& b, int n, std::size_t map_size) {
  b.num_envs = n;
  b.map_size = map_size;
  b.maps.resize(static_cast<std::size_t>(n) * map_size);
  b.states.resize(static_cast<std::size_t>(n) * 4);
}
}  // namespace

BatchObservation VectorEnv::reset(std::uint64_t base_seed) {
  base_seed_ = base_seed;
  const int n = numEnvs();
  std::vector<Observation> obs(static_cast<std::size_t>(n));
  pool_->run(n, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    episode_[k] = 1;
    obs[k] = envs_[k].reset(episodeSeed(base_seed, i, 0));
  });
  started_ = true;
  BatchObservation b;
  shape(b, n, obs[0].maps.size());
  for (int i = 0; i < n; ++i) putRow(b, i, obs[static_cast<std::size_t>(i)]);
  return b;
}

BatchStep VectorEnv::step(const std::vector<int>& actions) {
  if (!started_) throw Error("vector env: step() before reset()");
  const int n = numEnvs();
  if (static_cast<int>(actions.size()) != n) {
    throw Error("vector env: " + std::to_string(actions.size()) + " actions for " + std::to_string(n) + " environments");
  }
  for (int a : actions) actionVelocity(a);  // throws on a bad action before anything moves
  BatchStep out;
  out.rewards.resize(static_cast<std::size_t>(n));
  out.terminated.resize(static_cast<std::size_t>(n));
  out.truncated.resize(static_cast<std::size_t>(n));
  out.infos.resize(static_cast<std::size_t>(n));
  out.final_observations.resize(static_cast<std::size_t>(n));
  std::vector<Observation> obs(static_cast<std::size_t>(n));
  pool_->run(n, [&](int i) {
    const auto k = static_cast<std::size_t>(i);
    StepResult r = envs_[k].step(actions[k]);
    out.rewards[k] = r.reward;
    out.terminated[k] = r.terminated ? 1 : 0;
    out.truncated[k] = r.truncated ? 1 : 0;
    out.infos[k] = r.info;
    if (r.terminated || r.truncated) {
      out.final_observations[k] = std::move(r.observation);
      obs[k] = envs_[k].reset(episodeSeed(base_seed_, i, episode_[k]));
      ++episode_[k];
    } else {
      obs[k] = std::move(r.observation);
    }
  });
  shape(out.observation, n, obs[0].maps.size());
  for (int i = 0; i < n; ++i) putRow(out.observation, i, obs[static_cast<std::size_t>(i)]);
  return out;
}

}  // namespace drqn::sim

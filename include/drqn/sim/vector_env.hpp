/// @file vector_env.hpp  N environments stepped in a thread pool with batched observations
/// and auto-reset; results are identical for any number of threads.
#pragma once

#include "drqn/sim/env.hpp"

#include <cstdint>
#include <memory>
#include <vector>

namespace drqn::sim {

/// A batch of observations, one row per environment.
struct BatchObservation {
  int num_envs = 0;
  std::size_t map_size = 0;          ///< frame_stack * rows * cols bytes per environment
  std::vector<std::uint8_t> maps;    ///< num_envs x map_size, environment-major
  std::vector<float> states;         ///< num_envs x 4 (goal distance, bearing, v, w)
};

/// Result of VectorEnv::step(). Environments whose episode ended in this step were reset
/// at once (auto-reset): their row of `observation` is the first observation of the new
/// episode, and final_observations[i] holds the last observation of the ended one.
struct BatchStep {
  BatchObservation observation;
  std::vector<double> rewards;                 ///< num_envs
  std::vector<std::uint8_t> terminated;        ///< num_envs, 0/1
  std::vector<std::uint8_t> truncated;         ///< num_envs, 0/1
  std::vector<StepInfo> infos;                 ///< num_envs
  std::vector<Observation> final_observations; ///< num_envs; empty maps unless the episode ended
};

/// Vector environment configuration.
struct VectorEnvConfig {
  int num_envs = 4;
  int threads = 1;  ///< worker threads including the caller (>= 1)
  EnvConfig env;
};

/// N independent Env objects. Episode k of environment i uses the seed
/// episodeSeed(base_seed, i, k), so that the stream of scenarios, noise and results does
/// not depend on the thread count or on scheduling.
class VectorEnv {
 public:
  /// Throws Error on num_envs < 1, threads < 1 or a bad environment configuration.
  explicit VectorEnv(const VectorEnvConfig& config);
  ~VectorEnv();
  VectorEnv(const VectorEnv&) = delete;
  VectorEnv& operator=(const VectorEnv&) = delete;

  int numEnvs() const { return static_cast<int>(envs_.size()); }
  int threads() const;
  /// Resets every environment (episode 0 of each) from a base seed.
  BatchObservation reset(std::uint64_t base_seed);
  /// Steps every environment with actions[i] (num_envs values in [0, 27]); auto-resets the
  /// ones whose episode ends. Throws Error on a wrong count or action, or before reset().
  BatchStep step(const std::vector<int>& actions);
  /// Curriculum level for the episodes that start from now on (all environments).
  void setLevel(int level);
  Env& env(int i) { return envs_.at(static_cast<std::size_t>(i)); }
  const Env& env(int i) const { return envs_.at(static_cast<std::size_t>(i)); }
  /// Episodes started so far by environment i (1 after reset()).
  std::uint64_t episodes(int i) const { return episode_.at(static_cast<std::size_t>(i)); }

  /// The seed of episode k of environment i.
  static std::uint64_t episodeSeed(std::uint64_t base_seed, int env_index, std::uint64_t episode);

 private:
  class Pool;
  std::vector<Env> envs_;
  std::vector<std::uint64_t> episode_;
  std::uint64_t base_seed_ = 0;
  bool started_ = false;
  std::unique_ptr<Pool> pool_;
};

}  // namespace drqn::sim

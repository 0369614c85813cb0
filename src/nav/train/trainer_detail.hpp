/// @file trainer_detail.hpp  The Trainer's environment slot and the file helpers its source
/// files share (internal header).
#pragma once

#include "drqn/core/files.hpp"
#include "drqn/nav/train/trainer.hpp"
#include "drqn/rl/policy.hpp"
#include "drqn/sim/env.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace drqn::nav {
namespace detail {
namespace fs = std::filesystem;

inline double nowSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Exact text form of a double (hex float), for the trainer state file.
inline std::string hexDouble(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%a", v);
  return buf;
}
inline double parseDouble(const std::string& s) { return std::strtod(s.c_str(), nullptr); }

inline const char* const kLogHeader =
    "env_steps,episode,level,return,success,collision,timeout,length,epsilon,mean_loss,mean_q,rank,wall_s\n";
inline const char* const kEvalHeader =
    "env_steps,updates,level,episodes,success_rate,collision_rate,timeout_rate,expected_return,"
    "reach_time,aavc,wall_s\n";

inline std::vector<std::vector<std::string>> readCsv(const fs::path& path) {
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

}  // namespace detail

namespace detail {
/// A finished training episode as the replay takes it: the newest map and the state of each
/// of its steps + 1 observations, and its steps. Under MPI an actor sends it to the learner.
struct FinishedEpisode {
  int rank = 0;               ///< the process that played it (0: the learner's own slots)
  int slot = 0;               ///< its environment slot on that process
  std::uint64_t episode = 0;  ///< the slot's episode index
  int level = 0;
  bool mixed = false;  ///< from the office-like or coffee-like generator
  bool success = false, collision = false, timeout = false;
  double ret = 0.0;
  std::vector<std::uint8_t> maps;
  std::vector<float> states;
  std::vector<int> actions;
  std::vector<int> teachers;  ///< the teacher's action for each step; empty without a teacher
  std::vector<std::uint8_t> margins;  ///< 28 margin bytes per step (oracle.margin_scale); else empty
  std::vector<float> rewards;

  bool labelled() const { return !teachers.empty(); }
  rl::Frame frame(std::size_t t, std::size_t hw) const {
    rl::Frame f;
    f.map = maps.data() + t * hw;
    f.map_size = hw;
    f.state = states.data() + 4 * t;
    f.state_size = 4;
    return f;
  }
};
}  // namespace detail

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
  std::unique_ptr<Policy> teacher;           // config.train.teacher's stack, when set
  OraclePolicy* oracle = nullptr;            // the teacher, when it is the oracle
  // The running episode: the newest map and the state of every observation, and the steps.
  std::vector<std::uint8_t> maps;
  std::vector<float> states;
  std::vector<int> actions;
  std::vector<int> teachers;  // the teacher's action for each step (with a teacher)
  std::vector<std::uint8_t> margins;  // its label's margins, 28 per step (oracle.margin_scale)
  std::vector<float> rewards;
  double ret = 0.0;
  // Set by a worker when the episode ended in this vector step; consumed by the main thread.
  bool finished = false;
  detail::FinishedEpisode done;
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
};

}  // namespace drqn::nav

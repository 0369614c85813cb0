/// @file evaluate.hpp  Evaluation of a policy over seeded episodes and the paper's metrics:
/// success rate, expected return, reach time and average angular velocity change.
#pragma once

#include "drqn/nav/eval/collision.hpp"
#include "drqn/nav/eval/perception_report.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/nav/train/oracle.hpp"
#include "drqn/sim/env.hpp"
#include "drqn/sim/scenario.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace drqn::nav {

/// How often the evaluated policy chose the action the oracle (nav::OraclePolicy, a planner on
/// the ground truth) would have chosen at the same state, by the robot's clearance then.
struct OracleAgreement {
  static constexpr int kBins = 3;
  /// m: under 0.15, 0.15–0.3, 0.3 and over (the oracle grid's clearance, exact up to oracle.soft + a cell)
  static constexpr double kEdges[kBins - 1] = {0.15, 0.3};
  std::array<std::int64_t, kBins> steps{};   ///< steps per clearance bin
  std::array<std::int64_t, kBins> agreed{};  ///< of those, the ones whose action was the oracle's
  /// the ones whose action had the oracle's speed and a turn rate at most one step from its
  /// (the agreed ones included)
  std::array<std::int64_t, kBins> near{};
  /// the ones whose action, held for oracle.horizon, would have come closer to a true obstacle
  /// than the oracle lets its own choices come (OraclePolicy::isClear false)
  std::array<std::int64_t, kBins> unclear{};
  /// Whether two actions have the same speed and turn rates at most one table step apart.
  static bool nearlyEqual(int a, int b);
  /// The bin of a clearance (m).
  static int bin(double clearance_m);
  void add(const OracleAgreement& other);
};

/// One line per scenario: the share of steps agreeing (and nearly agreeing), overall and per
/// clearance bin.
std::string oracleAgreementText(const std::string& scenario, const OracleAgreement& agreement);

/// One evaluated episode.
struct EpisodeResult {
  std::uint64_t seed = 0;
  bool success = false;
  bool collision = false;
  bool timeout = false;
  int steps = 0;
  double episode_return = 0.0;
  double time_s = 0.0;           ///< steps x control period
  double sum_abs_dw = 0.0;       ///< sum over steps of |ω_t − ω_{t−1}| (ω before the first step: 0)
  sim::Scenario scenario;        ///< the layout the episode ran in
  std::vector<sim::Pose2D> trajectory;  ///< start pose, then the pose after each step
  std::vector<int> actions;
  /// Who chose each step's action (Policy::driver).
  std::vector<Driver> drivers;
  int fallbackSteps() const;  ///< steps a fallback or the tracker drove
  int trackerSteps() const;   ///< steps the passage tracker drove
  int scanSteps() const;      ///< steps of the start scan
  std::optional<CollisionCause> cause;  ///< set for a collision
  /// The costmap against the ground truth (EvalOptions::perception_report; zero otherwise).
  PerceptionReport perception;
  /// The policy against the oracle at every step (EvalOptions::oracle_agreement; zero otherwise).
  OracleAgreement agreement;
};

/// Metrics of one scenario family or file (DESIGN.md). Rates are fractions in [0, 1].
struct Metrics {
  std::string scenario;
  int episodes = 0;
  double success_rate = 0.0;
  double collision_rate = 0.0;
  double timeout_rate = 0.0;
  double expected_return = 0.0;  ///< mean episode return
  double reach_time = 0.0;       ///< mean time (s) of the successful episodes; NaN if none
  double aavc = 0.0;             ///< mean |ω_t − ω_{t−1}| over all steps of all episodes, rad/s
  long long steps = 0;           ///< steps over all episodes
};

/// Summarises episode results.
Metrics summarize(const std::string& scenario, const std::vector<EpisodeResult>& episodes);

struct EvalOptions {
  int episodes = 200;
  std::uint64_t first_seed = 0;  ///< episode i uses seed first_seed + i (the same for every method)
  int threads = 2;
  /// Audit each step's costmap against the simulator's ground truth (EpisodeResult::perception).
  bool perception_report = false;
  /// Ask an oracle with these parameters for its action at every step, beside the policy
  /// (EpisodeResult::agreement); it does not drive.
  std::optional<OracleConfig> oracle_agreement;
  /// Runs only the episodes i with i % shards == shard (one rank's share of a sharded
  /// evaluation); the others stay default-constructed in the result.
  int shard = 0;
  int shards = 1;
  /// Called after each finished episode with (finished, total), from the calling thread's
  /// point of view serialised; may be empty.
  std::function<void(int, int)> progress;
};

/// Runs the episodes with greedy actions of `policy` (cloned per thread). The environment's
/// scenario source decides the layouts: a generated family at its level (seeded by the
/// episode seed) or a fixed scenario (the seed then drives the sensor noise). Results are in
/// episode order and do not depend on the thread count.
std::vector<EpisodeResult> runEpisodes(const sim::EnvConfig& env, const Policy& policy,
                                       const EvalOptions& options);

/// The JSON document drqn-eval writes: an array with one object per scenario holding the keys
/// scenario, episodes, success_rate, collision_rate, timeout_rate, expected_return,
/// reach_time (null when no episode succeeded), aavc, steps.
std::string metricsJson(const std::vector<Metrics>& metrics);

/// A fixed-width table, one row per scenario.
std::string metricsTable(const std::vector<Metrics>& metrics);

}  // namespace drqn::nav

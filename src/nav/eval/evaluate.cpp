#include "drqn/nav/eval/evaluate.hpp"

#include "drqn/nav/train/oracle.hpp"

#include <atomic>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>

namespace drqn::nav {

int EpisodeResult::fallbackSteps() const {
  int n = 0;
  for (Driver d : drivers) n += d == Driver::Fallback || d == Driver::Tracker;
  return n;
}

int EpisodeResult::scanSteps() const {
  int n = 0;
  for (Driver d : drivers) n += d == Driver::Scan;
  return n;
}

int EpisodeResult::trackerSteps() const {
  int n = 0;
  for (Driver d : drivers) n += d == Driver::Tracker;
  return n;
}

int OracleAgreement::bin(double clearance_m) {
  int b = 0;
  while (b < kBins - 1 && clearance_m >= kEdges[b]) ++b;
  return b;
}

bool OracleAgreement::nearlyEqual(int a, int b) {
  const int turns = static_cast<int>(perception::kAngularVelocities.size());
  return a / turns == b / turns && std::abs(a % turns - b % turns) <= 1;
}

void OracleAgreement::add(const OracleAgreement& other) {
  for (int b = 0; b < kBins; ++b)
    steps[b] += other.steps[b], agreed[b] += other.agreed[b], near[b] += other.near[b], unclear[b] += other.unclear[b];
}

std::string oracleAgreementText(const std::string& scenario, const OracleAgreement& g) {
  // "k % (near j %) of n"
  auto share = [](std::int64_t k, std::int64_t j, std::int64_t n) {
    char buf[64];
    if (n == 0) return std::string("-");
    const double d = static_cast<double>(n);
    std::snprintf(buf, sizeof buf, "%.1f %% (near %.1f %%) of %lld", 100.0 * static_cast<double>(k) / d,
                  100.0 * static_cast<double>(j) / d, static_cast<long long>(n));
    return std::string(buf);
  };
  auto unclear = [](std::int64_t u, std::int64_t n) {
    char buf[48];
    std::snprintf(buf, sizeof buf, "%.1f %%", n == 0 ? 0.0 : 100.0 * static_cast<double>(u) / static_cast<double>(n));
    return std::string(buf);
  };
  std::int64_t n = 0, k = 0, j = 0, u = 0;
  for (int b = 0; b < OracleAgreement::kBins; ++b) n += g.steps[b], k += g.agreed[b], j += g.near[b], u += g.unclear[b];
  return scenario + ": " + share(k, j, n) + " steps; clearance under 0.15 m " +
         share(g.agreed[0], g.near[0], g.steps[0]) + ", 0.15-0.3 m " + share(g.agreed[1], g.near[1], g.steps[1]) +
         ", 0.3 m and over " + share(g.agreed[2], g.near[2], g.steps[2]) + "; actions not clear " + unclear(u, n) +
         " (under 0.15 m " + unclear(g.unclear[0], g.steps[0]) + ")";
}

Metrics summarize(const std::string& scenario, const std::vector<EpisodeResult>& episodes) {
  Metrics m;
  m.scenario = scenario;
  m.episodes = static_cast<int>(episodes.size());
  if (episodes.empty()) {
    m.reach_time = std::numeric_limits<double>::quiet_NaN();
    return m;
  }
  int success = 0, collision = 0, timeout = 0;
  double ret = 0, reach = 0, dw = 0;
  for (const auto& e : episodes) {
    success += e.success, collision += e.collision, timeout += e.timeout;
    ret += e.episode_return;
    if (e.success) reach += e.time_s;
    dw += e.sum_abs_dw;
    m.steps += e.steps;
  }
  const double n = static_cast<double>(episodes.size());
  m.success_rate = success / n;
  m.collision_rate = collision / n;
  m.timeout_rate = timeout / n;
  m.expected_return = ret / n;
  m.reach_time = success ? reach / success : std::numeric_limits<double>::quiet_NaN();
  m.aavc = m.steps ? dw / static_cast<double>(m.steps) : 0.0;
  return m;
}

namespace {

EpisodeResult runOne(sim::Env& env, Policy& policy, std::uint64_t seed, PerceptionAuditor* auditor,
                     OraclePolicy* oracle_beside) {
  EpisodeResult r;
  r.seed = seed;
  sim::Observation obs = env.reset(seed);
  r.scenario = env.scenario();
  r.trajectory.push_back(env.pose());
  if (auto* oracle = dynamic_cast<OraclePolicy*>(&policy)) oracle->attach(&env);
  policy.reset();
  if (auditor) auditor->reset();
  if (oracle_beside) {
    oracle_beside->attach(&env);
    oracle_beside->reset();
  }
  const int rows = env.costmap().rows(), cols = env.costmap().cols();
  const std::size_t cells = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  double last_w = 0.0;
  for (;;) {
    if (auditor && obs.maps.size() >= cells)
      auditor->observe(env.world().primitives(), env.pose(), obs.maps.data() + obs.maps.size() - cells, rows, cols);
    policy.sense(env.costmap());
    const int a = policy.act(obs);
    if (oracle_beside) {
      const int bin = OracleAgreement::bin(oracle_beside->clearanceAt(env.pose().x_m, env.pose().y_m));
      ++r.agreement.steps[static_cast<std::size_t>(bin)];
      const int o = oracle_beside->act(obs);
      r.agreement.agreed[static_cast<std::size_t>(bin)] += o == a;
      r.agreement.near[static_cast<std::size_t>(bin)] += OracleAgreement::nearlyEqual(o, a);
      r.agreement.unclear[static_cast<std::size_t>(bin)] += !oracle_beside->isClear(a);
    }
    sim::StepResult s = env.step(a);
    r.actions.push_back(a);
    r.drivers.push_back(policy.driver());
    r.trajectory.push_back(s.info.pose);
    r.episode_return += s.reward;
    r.sum_abs_dw += std::fabs(s.info.velocity.w_radps - last_w);
    last_w = s.info.velocity.w_radps;
    r.steps = s.info.step;
    if (s.terminated || s.truncated) {
      r.success = s.info.success;
      r.collision = s.info.collision;
      r.timeout = !s.info.success && !s.info.collision;
      if (r.collision && obs.maps.size() >= cells) {
        // The newest costmap of the observation the policy acted on, sensed at the pose before
        // the step (the trajectory's second-to-last entry).
        r.cause = diagnoseCollision(r.scenario, env.world().primitives(), env.config().robot.body,
                                    s.info.pose, obs.maps.data() + obs.maps.size() - cells, rows,
                                    cols, env.config().costmap.resolution_m,
                                    r.trajectory[r.trajectory.size() - 2]);
        if (auditor)
          auditor->collision(env.world().primitives(), s.info.pose, obs.maps.data() + obs.maps.size() - cells, rows,
                             cols, r.trajectory[r.trajectory.size() - 2]);
      }
      break;
    }
    obs = std::move(s.observation);
  }
  r.time_s = r.steps * env.config().robot.period_s;
  if (auditor) r.perception = auditor->report();
  return r;
}

}  // namespace

std::vector<EpisodeResult> runEpisodes(const sim::EnvConfig& env_config, const Policy& policy,
                                       const EvalOptions& options) {
  if (options.episodes < 0) throw Error("evaluation: episodes must be >= 0");
  if (auto* model = dynamic_cast<const ModelPolicy*>(&policy)) model->checkCompatible(env_config);
  if (options.shards < 1 || options.shard < 0 || options.shard >= options.shards) {
    throw Error("evaluation: shard " + std::to_string(options.shard) + " of " + std::to_string(options.shards));
  }
  std::vector<EpisodeResult> results(static_cast<std::size_t>(options.episodes));
  // This shard's episodes: shard, shard + shards, ...
  const int mine = options.episodes > options.shard ? (options.episodes - options.shard - 1) / options.shards + 1 : 0;
  const int threads = std::max(1, std::min(options.threads, std::max(1, mine)));
  std::atomic<int> next{0};
  std::mutex mutex;
  int finished = 0;
  std::exception_ptr failure;
  auto worker = [&]() {
    try {
      sim::Env env(env_config);
      std::unique_ptr<Policy> own = policy.clone();
      std::optional<PerceptionAuditor> auditor;
      if (options.perception_report) auditor.emplace(env_config);
      std::optional<OraclePolicy> oracle;
      if (options.oracle_agreement) oracle.emplace(*options.oracle_agreement);
      for (int k = next++; k < mine; k = next++) {
        const int i = options.shard + k * options.shards;
        results[static_cast<std::size_t>(i)] = runOne(env, *own, options.first_seed + static_cast<std::uint64_t>(i),
                                                      auditor ? &*auditor : nullptr, oracle ? &*oracle : nullptr);
        std::lock_guard<std::mutex> lock(mutex);
        ++finished;
        if (options.progress) options.progress(finished, mine);
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!failure) failure = std::current_exception();
      next = mine;
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  return results;
}

namespace {
std::string number(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) continue;
    out += c;
  }
  return out + "\"";
}
}  // namespace

std::string metricsJson(const std::vector<Metrics>& metrics) {
  std::ostringstream os;
  os << "[\n";
  for (std::size_t i = 0; i < metrics.size(); ++i) {
    const auto& m = metrics[i];
    os << "  {\"scenario\": " << quoted(m.scenario) << ", \"episodes\": " << m.episodes
       << ", \"success_rate\": " << number(m.success_rate)
       << ", \"collision_rate\": " << number(m.collision_rate)
       << ", \"timeout_rate\": " << number(m.timeout_rate)
       << ", \"expected_return\": " << number(m.expected_return)
       << ", \"reach_time\": " << number(m.reach_time) << ", \"aavc\": " << number(m.aavc)
       << ", \"steps\": " << m.steps << "}" << (i + 1 < metrics.size() ? "," : "") << "\n";
  }
  os << "]\n";
  return os.str();
}

std::string metricsTable(const std::vector<Metrics>& metrics) {
  std::ostringstream os;
  char line[256];
  std::snprintf(line, sizeof line, "%-22s %8s %7s %7s %7s %9s %7s %6s\n", "scenario", "episodes",
                "SR", "coll.", "timeout", "ER", "RT (s)", "AAVC");
  os << line;
  for (const auto& m : metrics) {
    std::snprintf(line, sizeof line, "%-22s %8d %6.1f%% %6.1f%% %6.1f%% %9.1f %7s %6.3f\n",
                  m.scenario.substr(0, 22).c_str(), m.episodes, 100 * m.success_rate,
                  100 * m.collision_rate, 100 * m.timeout_rate, m.expected_return,
                  std::isfinite(m.reach_time) ? number(m.reach_time).c_str() : "-", m.aavc);
    os << line;
  }
  return os.str();
}

}  // namespace drqn::nav

/// @file bench_sim.cpp  Simulator throughput: the analytic culled raycast beside Bullet's
/// rayTest loop (same scene, same rays), and the full environment step (raycast + noise +
/// point-cloud pipeline + costmap + reward) on 1 and 2 threads.
#include "drqn/sim.hpp"

#include <benchmark/benchmark.h>

using namespace drqn::sim;

namespace {

// The evaluation level of the random family (12 obstacles, many of them furniture made of
// several primitives), looking across the arena.
const Scenario& scene() {
  static const Scenario s = generateRandom(7, RandomScenarioConfig{}.finalLevel());
  return s;
}

drqn::pointcloud::DepthCamera camera(int w, int h) {
  drqn::pointcloud::DepthCamera c;
  c.width = w;
  c.height = h;
  return c;
}

void BM_RaycastFrame(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  World world(scene());
  RaycastCamera cam(camera(w, h), NoiseConfig{});
  Rng rng(1);
  std::vector<float> depth;
  const Pose2D pose = scene().startPose();
  for (auto _ : state) {
    cam.render(world, pose, rng, depth);
    benchmark::DoNotOptimize(depth.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(w) * h * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["primitives"] = static_cast<double>(world.primitives().size());
}
BENCHMARK(BM_RaycastFrame)->Args({80, 60})->Args({640, 480})->Unit(benchmark::kMicrosecond);

void BM_RaycastFrameBullet(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  World world(scene());
  RaycastCamera cam(camera(w, h), NoiseConfig{});
  std::vector<float> depth;
  const Pose2D pose = scene().startPose();
  for (auto _ : state) {
    cam.renderBullet(world, pose, depth);
    benchmark::DoNotOptimize(depth.data());
  }
  state.counters["rays/s"] = benchmark::Counter(static_cast<double>(w) * h * state.iterations(), benchmark::Counter::kIsRate);
  state.counters["frames/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RaycastFrameBullet)->Args({80, 60})->Args({640, 480})->Unit(benchmark::kMicrosecond);

// Full environment steps with random actions and auto-reset, at the evaluation level;
// Args {threads, environments} of a VectorEnv. steps/s counts environment steps.
void BM_EnvStep(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  VectorEnvConfig cfg;
  cfg.threads = threads;
  cfg.num_envs = static_cast<int>(state.range(1));
  cfg.env.scenario.level = RandomScenarioConfig{}.finalLevel();
  VectorEnv env(cfg);
  env.reset(1);
  Rng rng(2);
  std::vector<int> actions(static_cast<std::size_t>(cfg.num_envs));
  for (auto _ : state) {
    for (int& a : actions) a = rng.uniformInt(0, 27);
    BatchStep s = env.step(actions);
    benchmark::DoNotOptimize(s.rewards.data());
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(cfg.num_envs) * state.iterations(), benchmark::Counter::kIsRate);
}
// {threads, environments}: 8 environments as in data/configs/cpu.yaml.
BENCHMARK(BM_EnvStep)->Args({1, 8})->Args({2, 8})->Args({2, 4})->UseRealTime()->Unit(benchmark::kMillisecond)->MinTime(3.0);

// The stages of one step, for the record: sensing only (raycast + pipeline + costmap) is
// most of it.
void BM_EnvStepSingle(benchmark::State& state) {
  EnvConfig cfg;
  cfg.scenario.level = RandomScenarioConfig{}.finalLevel();
  Env env(cfg);
  env.reset(1);
  Rng rng(2);
  std::uint64_t seed = 2;
  for (auto _ : state) {
    const StepResult r = env.step(rng.uniformInt(0, 27));
    if (r.terminated || r.truncated) {
      state.PauseTiming();
      env.reset(seed++);
      state.ResumeTiming();
    }
  }
  state.counters["steps/s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_EnvStepSingle)->Unit(benchmark::kMicrosecond)->MinTime(2.0);

}  // namespace

BENCHMARK_MAIN();

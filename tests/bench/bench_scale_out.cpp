// The MPI learner's costs (docs/scale-out.md): taking one actor's episode into the replay
// (the message's arrays read, every step stored) against a plain memcpy of the same bytes,
// one update of the shipped network at the shipped batch (data/configs/cpu.yaml), and the
// weights message. From these: the actor steps per second one learner can take at a replay ratio.
#include "drqn/nav/distributed/comm.hpp"
#include "drqn/rl.hpp"

#include <benchmark/benchmark.h>

#include <cstring>
#include <memory>
#include <vector>

using namespace drqn;
using namespace drqn::rl;

namespace {

DqnConfig cpuConfig() {
  DqnConfig cfg;
  cfg.network.convs = {{16, 8, 4}, {32, 4, 2}, {32, 3, 1}};
  cfg.network.lstm_hidden = 256;
  cfg.network.fc = {256, 256};
  cfg.batch_size = 64;
  cfg.n_step = 3;
  cfg.replay_capacity = 200000;
  cfg.seed = 1;
  return cfg;
}

// An episode message of `steps` steps laid out as the actors send it (trainer_mpi.cpp).
std::vector<std::uint8_t> episodeMessage(int steps, std::uint64_t seed) {
  Rng rng(seed);
  const std::size_t n = static_cast<std::size_t>(steps), hw = 3600;
  std::vector<std::uint8_t> maps((n + 1) * hw);
  const std::uint8_t values[4] = {0, 64, 128, 255};
  for (auto& v : maps) v = values[rng.uniformInt(4)];
  std::vector<float> states(4 * (n + 1)), rewards(n);
  for (auto& v : states) v = static_cast<float>(rng.uniform());
  for (auto& v : rewards) v = static_cast<float>(rng.uniform() - 0.5);
  std::vector<std::int32_t> actions(n), teachers(n);
  for (std::size_t t = 0; t < n; ++t) actions[t] = teachers[t] = static_cast<std::int32_t>(rng.uniformInt(28));
  nav::distributed::Writer w;
  w.put<std::int32_t>(0), w.put<std::uint64_t>(0), w.put<std::int32_t>(4), w.put<std::uint8_t>(0), w.put(0.0);
  w.putArray(maps.data(), maps.size());
  w.putArray(states.data(), states.size());
  w.putArray(actions.data(), n);
  w.putArray(teachers.data(), n);
  w.putArray(rewards.data(), n);
  return std::move(w.bytes);
}

constexpr int kSteps = 100;

// The learner's ingest of one 100-step episode: read the message, store every step with its
// teacher label in the sequence replay (200 000 steps, as cpu.yaml).
void BM_EpisodeIntoReplay(benchmark::State& state) {
  const std::vector<std::uint8_t> msg = episodeMessage(kSteps, 1);
  DqnAgent agent(cpuConfig());
  for (auto _ : state) {
    nav::distributed::Reader r(msg);
    r.get<std::int32_t>(), r.get<std::uint64_t>(), r.get<std::int32_t>(), r.get<std::uint8_t>(), r.get<double>();
    const auto maps = r.getArray<std::uint8_t>();
    const auto states = r.getArray<float>();
    const auto actions = r.getArray<std::int32_t>();
    const auto teachers = r.getArray<std::int32_t>();
    const auto rewards = r.getArray<float>();
    agent.beginEpisode(Frame{maps.data(), 3600, states.data(), 4});
    for (int t = 0; t < kSteps; ++t) {
      const auto k = static_cast<std::size_t>(t + 1);
      agent.observe(actions[t], rewards[t], t == kSteps - 1, Frame{maps.data() + k * 3600, 3600, states.data() + 4 * k, 4},
                    teachers[t]);
    }
  }
  state.counters["steps/s"] = benchmark::Counter(kSteps, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["message_bytes"] = static_cast<double>(msg.size());
}
BENCHMARK(BM_EpisodeIntoReplay)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

// Peer: a plain copy of the same message's bytes.
void BM_EpisodeMemcpy(benchmark::State& state) {
  const std::vector<std::uint8_t> msg = episodeMessage(kSteps, 1);
  std::vector<std::uint8_t> copy(msg.size());
  for (auto _ : state) {
    std::memcpy(copy.data(), msg.data(), msg.size());
    benchmark::DoNotOptimize(copy.data());
    benchmark::ClobberMemory();
  }
  state.counters["steps/s"] = benchmark::Counter(kSteps, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_EpisodeMemcpy)->Unit(benchmark::kMillisecond)->UseRealTime();

// One update of the shipped network on state.range(0) threads at batch state.range(1) (64 as
// shipped; larger batches use the cores better, so fewer of them keep the samples per step).
void BM_LearnerUpdate(benchmark::State& state) {
  DqnConfig cfg = cpuConfig();
  cfg.replay_capacity = 20000;
  cfg.batch_size = static_cast<int>(state.range(1));
  const int saved = threads();
  setThreads(static_cast<int>(state.range(0)));
  DqnAgent agent(cfg);
  const std::vector<std::uint8_t> msg = episodeMessage(200, 2);
  for (int e = 0; e < 60; ++e) {  // 12 000 steps of random frames
    nav::distributed::Reader r(msg);
    r.get<std::int32_t>(), r.get<std::uint64_t>(), r.get<std::int32_t>(), r.get<std::uint8_t>(), r.get<double>();
    const auto maps = r.getArray<std::uint8_t>();
    const auto states = r.getArray<float>();
    const auto actions = r.getArray<std::int32_t>();
    agent.beginEpisode(Frame{maps.data(), 3600, states.data(), 4});
    for (std::size_t t = 0; t < actions.size(); ++t) {
      agent.observe(actions[t], 0.1f, t + 1 == actions.size(), Frame{maps.data() + (t + 1) * 3600, 3600, states.data() + 4 * (t + 1), 4});
    }
  }
  agent.update();
  for (auto _ : state) benchmark::DoNotOptimize(agent.update().loss);
  state.counters["samples/s"] = benchmark::Counter(cfg.batch_size, benchmark::Counter::kIsIterationInvariantRate);
  setThreads(saved);
}
BENCHMARK(BM_LearnerUpdate)
    ->Args({1, 64})->Args({2, 64})->Args({2, 256})->Args({2, 1024})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The weights message the learner sends every train.sync_every updates: every parameter.
void BM_WeightsMessage(benchmark::State& state) {
  const Network<float> net(cpuConfig().network, 1);
  std::size_t bytes = 0;
  for (auto _ : state) {
    nav::distributed::Writer w;
    w.put<std::int64_t>(0), w.put<std::int64_t>(0), w.put<std::int32_t>(0), w.put<std::uint64_t>(0);
    for (const auto* p : net.parameters()) w.putArray(p->value.data(), static_cast<std::size_t>(p->value.size()));
    bytes = w.bytes.size();
    benchmark::DoNotOptimize(w.bytes.data());
  }
  state.counters["message_bytes"] = static_cast<double>(bytes);
  state.counters["parameters"] = static_cast<double>(net.parameterCount());
}
BENCHMARK(BM_WeightsMessage)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

// rl benchmarks: the machine's sgemm limit, one full double-DRQN update of the paper's network,
// and batch-1 action selection. GFLOP/s counters come from the layer shapes.
#include "drqn/rl.hpp"

#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

using namespace drqn::rl;

namespace {

// Random costmap-like frames (values 0/64/128/255) and states, for `episodes` of `len` steps;
// `labelled`: every step also carries a random teacher action.
void fillReplay(DqnAgent& agent, int episodes, int len, std::uint64_t seed, bool labelled = false) {
  Rng rng(seed);
  const NetworkConfig& n = agent.config().network;
  std::vector<std::uint8_t> map(static_cast<std::size_t>(n.map_height) * n.map_width);
  std::vector<float> st(4);
  const std::uint8_t values[4] = {0, 64, 128, 255};
  auto frame = [&] {
    for (auto& v : map) v = values[rng.uniformInt(4)];
    for (auto& v : st) v = static_cast<float>(rng.uniform());
    return Frame{map.data(), map.size(), st.data(), st.size()};
  };
  for (int e = 0; e < episodes; ++e) {
    agent.beginEpisode(frame());
    for (int t = 0; t < len; ++t) {
      const int a = static_cast<int>(rng.uniformInt(28));
      const int teacher = labelled ? static_cast<int>(rng.uniformInt(28)) : -1;
      agent.observe(a, static_cast<float>(rng.uniform() - 0.5), t == len - 1, frame(), teacher);
    }
  }
}

void BM_Sgemm2048(benchmark::State& state) {
  const Eigen::Index n = 2048;
  Matrix<float> a = Matrix<float>::Random(n, n), b = Matrix<float>::Random(n, n), c;
  matmul(a, b, c);
  for (auto _ : state) {
    matmul(a, b, c);
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
  state.counters["GFLOP/s"] =
      benchmark::Counter(2.0 * n * n * n * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["threads"] = threads();
}
BENCHMARK(BM_Sgemm2048)->Unit(benchmark::kMillisecond)->UseRealTime();

// Updates of `cfg` on a replay of random frames (labelled when the margin loss is on); GFLOP/s
// from the layer shapes: three forwards and a backward, or one and one without the TD loss.
void runUpdates(benchmark::State& state, DqnConfig cfg) {
  cfg.replay_capacity = 20000;
  cfg.seed = 1;
  auto agent = std::make_unique<DqnAgent>(cfg);
  fillReplay(*agent, 60, 200, 2, cfg.margin_weight > 0);
  agent->update();  // warm: sizes every workspace
  for (auto _ : state) {
    const UpdateStats s = agent->update();
    benchmark::DoNotOptimize(s.loss);
  }
  const Network<float>& net = agent->online();
  const int forwards = cfg.td_weight > 0 ? 3 : 1;
  const double flops = forwards * net.forwardFlops(cfg.batch_size) + net.backwardFlops(cfg.batch_size);
  state.counters["samples/s"] = benchmark::Counter(cfg.batch_size, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["GFLOP"] = flops * 1e-9;
  state.counters["threads"] = threads();
}

void BM_TrainUpdate(benchmark::State& state) {
  DqnConfig cfg;  // the paper's DRQN, Adam, double-Q, dueling, unroll 3
  cfg.batch_size = static_cast<int>(state.range(0));
  runUpdates(state, cfg);
}
BENCHMARK(BM_TrainUpdate)->Arg(64)->Arg(1024)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// The network of data/configs/cpu.yaml: half width, 3-step returns.
DqnConfig cpuConfig(int batch) {
  DqnConfig cfg;
  cfg.network.convs = {{16, 8, 4}, {32, 4, 2}, {32, 3, 1}};
  cfg.network.lstm_hidden = 256;
  cfg.network.fc = {256, 256};
  cfg.batch_size = batch;
  cfg.n_step = 3;
  return cfg;
}

// One update of the shipped model's network (cpu.yaml, batch 64) on state.range(0) threads:
// the learner's cost per update in drqn-train.
void BM_TrainUpdateCpu(benchmark::State& state) {
  DqnConfig cfg = cpuConfig(64);
  const int saved = threads();
  setThreads(static_cast<int>(state.range(0)));
  runUpdates(state, cfg);
  setThreads(saved);
}
BENCHMARK(BM_TrainUpdateCpu)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

// One behaviour-cloning update of the same network (agent.td_weight 0, the large-margin loss
// alone: data/configs/drqn-oracle-clone.yaml) at batch state.range(0) on the default threads:
// the learner's cost per labelled sample, to choose the batch by.
void BM_CloneUpdateCpu(benchmark::State& state) {
  DqnConfig cfg = cpuConfig(static_cast<int>(state.range(0)));
  cfg.td_weight = 0;
  cfg.margin_weight = 4;
  runUpdates(state, cfg);
}
BENCHMARK(BM_CloneUpdateCpu)->Arg(64)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(2.0);

void BM_Act(benchmark::State& state) {
  NetworkConfig cfg = drqnConfig();
  QPolicy policy(Network<float>(cfg, 1));
  Rng rng(4);
  std::vector<std::uint8_t> map(3600);
  for (auto& v : map) v = static_cast<std::uint8_t>(rng.uniformInt(4) * 64);
  std::vector<float> st{2.0f, 0.3f, 0.2f, 0.0f};
  const Frame f{map.data(), map.size(), st.data(), st.size()};
  policy.reset();
  policy.act(f);
  for (auto _ : state) benchmark::DoNotOptimize(policy.act(f));
  state.counters["GFLOP/s"] = benchmark::Counter(policy.network().forwardFlops(1) * 1e-9,
                                                 benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_Act)->Unit(benchmark::kMicrosecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();

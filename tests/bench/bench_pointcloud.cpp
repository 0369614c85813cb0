// The point-cloud filters against PCL's, on the synthetic Kinect-like frame at 80x60 and at
// 640x480 (robot frame). Prints the PCL / drqn time ratios after the table.
#include "drqn/pointcloud.hpp"

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>

namespace {

using namespace drqn::pointcloud;

const Cloud& frame(int which) {
  static const Cloud frames[2] = {
      [] {
        Cloud c = loadPcd(DRQN_SOURCE_DIR "/data/samples/kinect_like_80x60.pcd");
        transformCloud(c, CameraMount{}.cameraToRobot(), c);
        return c;
      }(),
      [] {
        Cloud c = loadPcd(DRQN_SOURCE_DIR "/data/samples/kinect_like.pcd");
        transformCloud(c, CameraMount{}.cameraToRobot(), c);
        return c;
      }()};
  return frames[which];
}

const Cloud& voxelized(int which) {
  static Cloud v[2];
  if (v[which].empty()) VoxelGrid(0.05f).filter(frame(which), v[which]);
  return v[which];
}

void label(benchmark::State& state, const Cloud& in) {
  state.SetLabel(state.range(0) == 0 ? "80x60" : "640x480");
  state.counters["points"] = static_cast<double>(in.size());
  state.counters["points/s"] = benchmark::Counter(static_cast<double>(in.size()),
                                                  benchmark::Counter::kIsIterationInvariantRate);
}

void BM_VoxelPcl(benchmark::State& state) {
  const Cloud& in = frame(static_cast<int>(state.range(0)));
  Cloud out;
  for (auto _ : state) {
    reference::voxelGrid(in, 0.05f, out);
    benchmark::DoNotOptimize(out.data());
  }
  label(state, in);
}

void BM_VoxelDrqn(benchmark::State& state) {
  const Cloud& in = frame(static_cast<int>(state.range(0)));
  VoxelGrid voxel(0.05f);
  Cloud out;
  for (auto _ : state) {
    voxel.filter(in, out);
    benchmark::DoNotOptimize(out.data());
  }
  label(state, in);
}

void BM_SorPcl(benchmark::State& state) {
  const Cloud& in = voxelized(static_cast<int>(state.range(0)));
  Cloud out;
  for (auto _ : state) {
    reference::statisticalOutlierRemoval(in, 50, 1.0, out);
    benchmark::DoNotOptimize(out.data());
  }
  label(state, in);
}

void BM_SorDrqn(benchmark::State& state) {
  const Cloud& in = voxelized(static_cast<int>(state.range(0)));
  StatisticalOutlierRemoval sor(50, 1.0);
  Cloud out;
  for (auto _ : state) {
    sor.filter(in, out, static_cast<int>(state.range(1)));
    benchmark::DoNotOptimize(out.data());
  }
  label(state, in);
}

void BM_PipelinePcl(benchmark::State& state) {
  const Cloud& in = frame(static_cast<int>(state.range(0)));
  PipelineConfig cfg;
  cfg.reference_pcl = true;
  Pipeline pipeline(cfg);
  Cloud out;
  for (auto _ : state) {
    pipeline.run(in, out);
    benchmark::DoNotOptimize(out.data());
  }
  label(state, in);
}

void BM_PipelineDrqn(benchmark::State& state) {
  const Cloud& in = frame(static_cast<int>(state.range(0)));
  PipelineConfig cfg;
  cfg.threads = static_cast<int>(state.range(1));
  Pipeline pipeline(cfg);
  Cloud out;
  for (auto _ : state) {
    pipeline.run(in, out);
    benchmark::DoNotOptimize(out.data());
  }
  label(state, in);
}

// The radius rescue on every voxel (an all-zero mask): PCL's RadiusOutlierRemoval against
// the hashed-grid counter, radius 0.075 m, 2 neighbours.
void BM_RescuePcl(benchmark::State& state) {
  const Cloud& in = voxelized(static_cast<int>(state.range(0)));
  std::vector<char> keep;
  for (auto _ : state) {
    keep.assign(in.size(), 0);
    reference::radiusOutlierRemovalKeep(in, 0.075f, 2, keep);
    benchmark::DoNotOptimize(keep.data());
  }
  label(state, in);
}

void BM_RescueDrqn(benchmark::State& state) {
  const Cloud& in = voxelized(static_cast<int>(state.range(0)));
  std::vector<char> keep;
  RadiusCounter counter;
  for (auto _ : state) {
    keep.assign(in.size(), 0);
    radiusRescue(in, 0.075f, 2, counter, keep);
    benchmark::DoNotOptimize(keep.data());
  }
  label(state, in);
}

BENCHMARK(BM_VoxelPcl)->ArgName("frame")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_VoxelDrqn)->ArgName("frame")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SorPcl)->ArgName("frame")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_SorDrqn)->ArgNames({"frame", "threads"})->ArgsProduct({{0, 1}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RescuePcl)->ArgName("frame")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_RescueDrqn)->ArgName("frame")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelinePcl)->ArgName("frame")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_PipelineDrqn)->ArgNames({"frame", "threads"})->ArgsProduct({{0, 1}, {1, 2}})
    ->UseRealTime()->Unit(benchmark::kMillisecond);

// Console output plus a closing table of PCL / drqn wall-time ratios.
class RatioReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& r : runs) {
      if (r.run_type == Run::RT_Iteration || r.aggregate_name == "median") {
        times_[r.run_name.str()] = r.GetAdjustedRealTime();
      }
    }
    ConsoleReporter::ReportRuns(runs);
  }
  void Finalize() override {
    ConsoleReporter::Finalize();
    std::printf("\nratio = PCL time / drqn time (same binary, same input)\n");
    const char* frames[2] = {"80x60", "640x480"};
    for (const char* stage : {"Voxel", "Sor", "Rescue", "Pipeline"}) {
      for (int f = 0; f < 2; ++f) {
        const std::string pcl = "BM_" + std::string(stage) + "Pcl/frame:" + std::to_string(f);
        const std::string one = "BM_" + std::string(stage) + "Drqn/frame:" + std::to_string(f);
        const bool threaded = std::string(stage) == "Sor" || std::string(stage) == "Pipeline";
        const std::string t1 = threaded ? one + "/threads:1/real_time" : one;
        const std::string t2 = one + "/threads:2/real_time";
        if (!times_.count(pcl) || !times_.count(t1)) continue;
        std::printf("%-9s %-8s  1 thread: %6.1fx", stage, frames[f], times_[pcl] / times_[t1]);
        if (threaded && times_.count(t2)) std::printf("   2 threads: %6.1fx", times_[pcl] / times_[t2]);
        std::printf("\n");
      }
    }
  }

 private:
  std::map<std::string, double> times_;
};

}  // namespace

int main(int argc, char** argv) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  RatioReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}

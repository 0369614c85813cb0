// BM_CostmapUpdate: one full update (roll + clear + mark + compose/footprint) of the local
// costmap on a filtered frame, at the training resolution (80x60) and at full Kinect
// resolution (640x480); the peer in the same binary is a plain single-frame rasterisation
// (marking only, no memory rolling of consequence, no raytracing).
#include "drqn/costmap.hpp"
#include "drqn/pointcloud/io.hpp"
#include "drqn/pointcloud/pipeline.hpp"

#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <string>

namespace {

using drqn::costmap::CostmapConfig;
using drqn::costmap::LocalCostmap;
using drqn::costmap::Pose2D;
namespace pc = drqn::pointcloud;

// The committed synthetic Kinect-like frames, moved to the robot frame with the default
// mount and filtered by the paper's pipeline (cached: filtering is not what is measured).
const pc::Cloud& filteredFrame(int width) {
  static std::map<int, pc::Cloud> cache;
  auto it = cache.find(width);
  if (it != cache.end()) return it->second;
  const std::string name = width == 80 ? "kinect_like_80x60.pcd" : "kinect_like.pcd";
  const pc::Cloud optical = pc::loadPcd(std::string(DRQN_SOURCE_DIR) + "/data/samples/" + name);
  pc::Cloud robot, filtered;
  pc::transformCloud(optical, pc::CameraMount{}.cameraToRobot(), robot);
  pc::Pipeline pipeline;
  pipeline.run(robot, filtered);
  return cache.emplace(width, filtered).first->second;
}

void run(benchmark::State& state, const CostmapConfig& cfg) {
  const int width = static_cast<int>(state.range(0));
  const pc::Cloud& cloud = filteredFrame(width);
  pc::DepthCamera camera;
  camera.width = width;
  camera.height = width * 3 / 4;
  LocalCostmap map(cfg);
  int k = 0;
  for (auto _ : state) {
    // Drive at 0.4 m/s and turn at 0.3 rad/s, 0.2 s per step: every update rolls.
    const double t = 0.2 * k++;
    const Pose2D pose{0.4 * t * std::cos(0.3 * t), 0.4 * t * std::sin(0.3 * t), 0.3 * t};
    map.update(cloud, pose, camera, t);
    benchmark::DoNotOptimize(map.data());
  }
  state.counters["updates/s"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                   benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["points/s"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * cloud.size(), benchmark::Counter::kIsRate);
}

void BM_CostmapUpdate(benchmark::State& state) { run(state, CostmapConfig{}); }

void BM_CostmapMarkOnly(benchmark::State& state) {
  CostmapConfig cfg;
  cfg.raytrace_clearing = false;
  run(state, cfg);
}

}  // namespace

BENCHMARK(BM_CostmapUpdate)->Arg(80)->Arg(640)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CostmapMarkOnly)->Arg(80)->Arg(640)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();

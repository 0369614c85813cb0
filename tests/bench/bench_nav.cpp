// BM_NavigatorUpdate: one drqn::Navigator::update on a full Kinect frame (640x480 organized,
// NaNs included) with the shipped model: camera -> robot frame, voxel grid, outlier removal,
// height cut, rolling costmap with raytrace clearing, the DRQN's action. The robot drives at
// 0.4 m/s and turns at 0.3 rad/s, 0.2 s per update, so every update rolls the map; the goal
// stays 3 m ahead. The same at the training resolution (80x60) for comparison; counters give
// the stages' shares (filter, costmap, policy, milliseconds per update). Meant for one core:
// the policy runs on one thread (rl::setThreads(1)); pin the process with taskset.
#include "drqn/nav/deploy/navigator.hpp"

#include "drqn/pointcloud/io.hpp"
#include "drqn/rl/tensor.hpp"

#include <benchmark/benchmark.h>

#include <algorithm>

#include <cmath>
#include <string>

namespace {

const std::string kModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";

void BM_NavigatorUpdate(benchmark::State& state) {
  // Arg: the image width (640 or 80), or 2000000: the 640x480 frame repeated to 2M points,
  // the worst case the Navigator is specified for.
  const bool huge = state.range(0) == 2000000;
  const int width = huge ? 640 : static_cast<int>(state.range(0));
  const std::string name = width == 80 ? "kinect_like_80x60.pcd" : "kinect_like.pcd";
  auto cloud = drqn::pointcloud::loadPcd(std::string(DRQN_SOURCE_DIR) + "/data/samples/" + name);
  if (huge) {
    const auto frame = cloud;
    cloud.points.reserve(2000000);
    while (cloud.size() < 2000000) cloud.points.insert(cloud.points.end(), frame.points.begin(), frame.points.end());
    cloud.points.resize(2000000);
    cloud.width = 2000000;
    cloud.height = 1;
    cloud.is_dense = false;
  }
  drqn::rl::setThreads(1);
  drqn::NavigatorConfig cfg;
  cfg.intrinsics = drqn::CameraIntrinsics::kinectV1(width, width * 3 / 4);
  drqn::Navigator nav(kModel, cfg);
  double filter = 0, costmap = 0, policy = 0, kept = 0, worst = 0;
  int k = 0;
  for (auto _ : state) {
    const double t = 0.2 * k++;
    // The circle of radius v/ω = 4/3 m that the unicycle drives.
    const double yaw = 0.3 * t, x = 0.4 / 0.3 * std::sin(yaw), y = 0.4 / 0.3 * (1.0 - std::cos(yaw));
    const drqn::Odometry odom{x, y, yaw, 0.4, 0.3, t};
    const drqn::Goal goal{x + 3.0 * std::cos(yaw), y + 3.0 * std::sin(yaw)};
    const drqn::NavResult r = nav.update(cloud, odom, goal, t);
    if (r.diag.status != drqn::NavStatus::Ok) {
      state.SkipWithError(r.diag.message.c_str());
      break;
    }
    filter += r.diag.ms_filter, costmap += r.diag.ms_costmap, policy += r.diag.ms_policy;
    worst = std::max(worst, r.diag.ms_total);
    kept += static_cast<double>(r.diag.points_kept);
    benchmark::DoNotOptimize(r.command);
  }
  const double n = static_cast<double>(state.iterations());
  state.counters["updates/s"] = benchmark::Counter(n, benchmark::Counter::kIsRate);
  state.counters["points"] = static_cast<double>(cloud.size());
  state.counters["kept"] = kept / n;
  state.counters["filter_ms"] = filter / n;
  state.counters["costmap_ms"] = costmap / n;
  state.counters["policy_ms"] = policy / n;
  state.counters["max_ms"] = worst;  // the slowest update of the run
}

}  // namespace

BENCHMARK(BM_NavigatorUpdate)->Arg(640)->Arg(80)->Arg(2000000)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

BENCHMARK_MAIN();

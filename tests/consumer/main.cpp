// Filters a synthetic cloud through the installed drqn::pointcloud and checks the result.
#include <drqn/pointcloud.hpp>
#include <drqn/version.hpp>

#include <cstdio>

int main() {
  drqn::pointcloud::Cloud cloud;
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j) cloud.push_back({0.02f * i, 0.02f * j, 0.5f});
  cloud.push_back({0.4f, 0.4f, 1.2f});  // an isolated point: an outlier
  cloud.push_back({0.4f, 0.4f, 2.0f});  // above the robot: cut
  drqn::pointcloud::Pipeline pipeline;
  drqn::pointcloud::Cloud out;
  pipeline.run(cloud, out);
  std::printf("drqn %s: %zu points -> %zu\n", DRQN_VERSION_STRING, cloud.size(), out.size());
  // 16 x 16 voxels of 5 cm cover the square; the outlier removal may trim some of its rim.
  for (const auto& p : out) {
    if (p.z > 0.6f) return 1;
  }
  return out.size() > 150 && out.size() <= 256 ? 0 : 1;
}

// drqn-filter: the point-cloud pipeline (voxel grid -> outlier removal -> height cut) on a PCD.
#include "drqn/core/files.hpp"
#include "drqn/pointcloud.hpp"
#include "drqn/version.hpp"

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

namespace {

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace drqn::pointcloud;
  CLI::App app{
      "drqn-filter: voxel grid -> statistical outlier removal -> height cut, in the robot frame.\n"
      "Reads IN.pcd (robot frame, or the camera's optical frame with --camera-frame) and writes "
      "the filtered cloud to OUT.pcd (binary PCD)."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::string in_path, out_path;
  PipelineConfig cfg;
  bool timing = false, camera_frame = false, compressed = false;
  int repeat = 1;
  std::vector<double> mount_values;
  app.add_option("IN", in_path, "input PCD file")->required();
  app.add_option("OUT", out_path, "output PCD file")->required();
  app.add_option("--leaf", cfg.leaf_m, "voxel edge, m")->capture_default_str();
  app.add_option("--sor-k", cfg.sor_k, "neighbours of the outlier removal")->capture_default_str();
  app.add_option("--sor-std", cfg.sor_std, "sigma multiplier of the outlier threshold")
      ->capture_default_str();
  app.add_option("--max-height", cfg.max_height_m, "drop points higher than this, m")
      ->capture_default_str();
  app.add_option("--threads", cfg.threads, "threads for the outlier removal")->capture_default_str();
  app.add_flag("--reference-pcl", cfg.reference_pcl, "run PCL's own filters instead");
  app.add_option("--rescue-neighbors", cfg.rescue_neighbors,
                 "keep a voxel the outlier removal drops when this many others lie within --rescue-radius (0: off)")
      ->capture_default_str();
  app.add_option("--rescue-radius", cfg.rescue_radius_m, "radius of the rescue, m")->capture_default_str();
  app.add_flag("--timing", timing, "print 'timing: voxel=<ms> sor=<ms> height=<ms> total=<ms>'");
  app.add_option("--repeat", repeat, "runs to take the timing medians over")
      ->check(drqn::tools::atLeast(1))
      ->capture_default_str();
  app.add_flag("--camera-frame", camera_frame,
               "IN is in the camera's optical frame: transform it to the robot frame first");
  app.add_option("--mount", mount_values,
                 "camera mount x,y,z,roll,pitch,yaw (m, degrees) for --camera-frame; "
                 "default 0,0,0.6,0,15,0")
      ->delimiter(',')
      ->expected(6);
  app.add_flag("--compressed", compressed, "write binary_compressed PCD");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    drqn::core::refuseInputAsOutput({"OUT", out_path}, {{"IN", in_path}});
    drqn::core::checkWritable({"OUT", out_path});
    cfg.validate();
    Pipeline pipeline(cfg);
    Cloud cloud = loadPcd(in_path);
    if (camera_frame) {
      const CameraMount mount = mount_values.empty() ? CameraMount{} : CameraMount::fromValues(mount_values);
      transformCloud(cloud, mount.cameraToRobot(), cloud);
    }
    Cloud out;
    std::vector<double> voxel, sor, height, total;
    for (int r = 0; r < repeat; ++r) {
      pipeline.run(cloud, out);
      const auto& t = pipeline.lastTiming();
      voxel.push_back(t.voxel_ms), sor.push_back(t.sor_ms), height.push_back(t.height_ms);
      total.push_back(t.total_ms);
    }
    savePcd(out_path, out, compressed);
    std::size_t finite = 0;
    for (const auto& p : cloud) finite += std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z);
    std::fprintf(stderr, "%s: %zu points (%zu finite) -> %zu points%s\n", out_path.c_str(),
                 cloud.size(), finite, out.size(), cfg.reference_pcl ? " [PCL reference]" : "");
    if (timing) {
      std::printf("timing: voxel=%.3f sor=%.3f height=%.3f total=%.3f\n", median(voxel),
                  median(sor), median(height), median(total));
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-filter: %s\n", e.what());
    return 1;
  }
  return 0;
}

// drqn-make-sample: writes a synthetic Kinect-like depth frame as an organized PCD in the
// camera's optical frame: floor, walls, a table (top at 0.75 m on one central leg), a box,
// the Kinect v1 noise model, dropouts and speckle outliers. Deterministic for a seed.
#include "drqn/pointcloud.hpp"
#include "drqn/version.hpp"

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

namespace {

struct Box {
  Eigen::Vector3d lo, hi;
};

// Ray parameter of the first hit of origin + t*dir with an axis-aligned box, or +inf.
double hitBox(const Box& b, const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::fabs(d[a]) < 1e-12) {
      if (o[a] < b.lo[a] || o[a] > b.hi[a]) return std::numeric_limits<double>::infinity();
      continue;
    }
    double ta = (b.lo[a] - o[a]) / d[a], tb = (b.hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return std::numeric_limits<double>::infinity();
  }
  return t0 > 0 ? t0 : std::numeric_limits<double>::infinity();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace drqn::pointcloud;
  CLI::App app{"drqn-make-sample: a synthetic Kinect-like frame (organized PCD, optical frame)."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::string out_path;
  int width = 640, height = 480;
  unsigned seed = 0;
  double dropout = 0.02, speckle = 0.005;
  bool no_noise = false;
  app.add_option("OUT", out_path, "output PCD (binary_compressed)")->required();
  app.add_option("--width", width, "image width, pixels")->capture_default_str();
  app.add_option("--height", height, "image height, pixels")->capture_default_str();
  app.add_option("--seed", seed, "random seed")->check(drqn::tools::wholeNumber())->capture_default_str();
  app.add_option("--dropout", dropout, "fraction of pixels with no depth")->capture_default_str();
  app.add_option("--speckle", speckle, "fraction of pixels with a random depth")->capture_default_str();
  app.add_flag("--no-noise", no_noise, "exact depths: no noise, dropouts or speckles");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    DepthCamera cam;
    cam.width = width;
    cam.height = height;
    cam.validate();
    if (!(dropout >= 0 && dropout < 1) || !(speckle >= 0 && speckle < 1)) {
      throw Error("--dropout and --speckle must be fractions in [0, 1)");
    }
    const Eigen::Isometry3d cam_to_robot = cam.mount.cameraToRobot();
    const Eigen::Vector3d origin = cam_to_robot.translation();
    // The scene, robot frame (x forward, y left, z up), metres.
    const std::vector<Box> boxes = {
        {{1.6, -0.6, 0.71}, {2.4, 0.6, 0.75}},    // table top, 0.75 m high
        {{1.96, -0.04, 0.0}, {2.04, 0.04, 0.71}}, // its central leg
        {{1.0, 0.7, 0.0}, {1.4, 1.1, 0.45}},      // a box
        {{3.5, -5.0, 0.0}, {3.7, 5.0, 2.5}},      // back wall
        {{-1.0, 1.8, 0.0}, {3.7, 2.0, 2.5}},      // left wall
    };
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> gauss(0.0, 1.0);
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    Cloud cloud(width, height);
    cloud.is_dense = false;
    for (int v = 0; v < height; ++v) {
      for (int u = 0; u < width; ++u) {
        const Eigen::Vector3d dir_opt((u - cam.cx()) / cam.fx(), (v - cam.cy()) / cam.fy(), 1.0);
        const Eigen::Vector3d dir = cam_to_robot.linear() * dir_opt;  // t along dir = optical z
        double t = std::numeric_limits<double>::infinity();
        if (dir.z() < 0) t = -origin.z() / dir.z();  // floor
        for (const auto& b : boxes) t = std::min(t, hitBox(b, origin, dir));
        double z = t;
        // Draw every random number for every pixel so the stream does not depend on the scene.
        const double n_axial = gauss(rng), r_drop = uni(rng), r_speckle = uni(rng), r_depth = uni(rng);
        if (!no_noise) {
          if (r_speckle < speckle) z = cam.min_range_m + r_depth * (cam.max_range_m - cam.min_range_m);
          z += (0.0012 + 0.0019 * (z - 0.4) * (z - 0.4)) * n_axial;
          const double step = 2.85e-3 * z * z;  // disparity quantisation (1/8 px)
          z = std::round(z / step) * step;
        }
        Point& p = cloud(u, v);
        if (!std::isfinite(z) || z < cam.min_range_m || z > cam.max_range_m ||
            (!no_noise && r_drop < dropout)) {
          p.x = p.y = p.z = nan;
          continue;
        }
        p.x = static_cast<float>(dir_opt.x() * z);
        p.y = static_cast<float>(dir_opt.y() * z);
        p.z = static_cast<float>(z);
      }
    }
    savePcd(out_path, cloud, /*compressed=*/true);
    std::size_t valid = 0;
    for (const auto& p : cloud) valid += std::isfinite(p.z);
    std::fprintf(stderr, "%s: %dx%d frame, %zu valid points\n", out_path.c_str(), width, height, valid);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-make-sample: %s\n", e.what());
    return 1;
  }
  return 0;
}

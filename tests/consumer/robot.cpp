// A robot's program: drqn::Navigator from the installed drqn::deploy (perception, control and
// the network; no simulator, no Bullet) drives the shipped model toward a goal behind a wall.
// Usage: robot MODEL.bin
#include <drqn/nav/deploy/navigator.hpp>

#include <cmath>
#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: robot MODEL.bin\n"), 1;
  try {
    drqn::Navigator nav(argv[1], drqn::NavigatorConfig{});
    // A wall 2.5 m ahead in the camera's optical frame (z forward, x right, y down).
    pcl::PointCloud<pcl::PointXYZ> cloud;
    for (int i = -40; i <= 40; ++i)
      for (int j = -30; j <= 30; ++j) cloud.push_back({0.02f * i, 0.02f * j, 2.5f});
    int ok = 0;
    for (int k = 0; k < 5; ++k) {
      const double t = 0.2 * k;
      const drqn::NavResult r = nav.update(cloud, drqn::Odometry{0, 0, 0, 0, 0, t}, drqn::Goal{4.0, 1.0}, t);
      if (r.diag.status == drqn::NavStatus::Ok && std::isfinite(r.command.v) && std::isfinite(r.command.omega)) ++ok;
      std::printf("t = %.1f s: %s v = %.2f m/s, omega = %.2f rad/s\n", t, drqn::toString(r.diag.status), r.command.v,
                  r.command.omega);
    }
    return ok == 5 ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "robot: %s\n", e.what());
    return 1;
  }
}

// Drives a simulated robot to its goal with drqn::Navigator, exactly as on a real robot: the
// camera's cloud and the odometry go in, a velocity command comes out.
// Usage: navigate MODEL.bin   (exit 0 when the goal is reached)
#include <drqn/nav/deploy/navigator.hpp>
#include <drqn/sim/env.hpp>

#include <cstdio>

int main(int argc, char** argv) {
  if (argc != 2) return std::fprintf(stderr, "usage: navigate MODEL.bin\n"), 1;
  try {
    drqn::sim::EnvConfig sim;                                    // the paper's robot, Kinect, costmap
    sim.scenario.level = sim.scenario.random.finalLevel();       // random obstacles, 3D ones included
    drqn::sim::Env robot(sim);
    robot.reset(3);                                              // scenario seed 3
    drqn::Navigator nav(argv[1], drqn::NavigatorConfig::fromSensing(sim, sim.reward.goal_tolerance_m));
    const drqn::Goal goal{robot.scenario().goal_x_m, robot.scenario().goal_y_m};
    for (;;) {
      const auto pose = robot.pose();
      const auto vel = robot.velocity();
      const drqn::Odometry odom{pose.x_m, pose.y_m, pose.yaw_rad, vel.v_mps, vel.w_radps, robot.time()};
      const drqn::NavResult r = nav.update(robot.lastCameraCloud(), odom, goal, robot.time());
      if (r.diag.status != drqn::NavStatus::Ok || robot.episodeOver()) {
        std::printf("%s after %.1f s: %s\n", drqn::toString(r.diag.status), robot.time(), r.diag.message.c_str());
        return r.diag.status == drqn::NavStatus::GoalReached ? 0 : 2;
      }
      robot.step(drqn::sim::actionIndex(r.command.v, r.command.omega));  // the robot executes (v, w)
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "navigate: %s\n", e.what());
    return 1;
  }
}

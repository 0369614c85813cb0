// drqn-sim: the simulator from the command line: sensor images, clouds, costmaps, top views
// and scripted rollouts of a scenario.
//
//   drqn-sim depth|cloud|costmap|topview (--scenario FILE.yaml | --random SEED [--level L]
//            | --office SEED | --coffee SEED) --out FILE [--no-noise] [--seed N]
//            [--pose x,y,yaw_deg] [--config ENV.yaml] [--frame robot|camera] [--color]
//   drqn-sim scenario (...same source...) --out FILE.yaml
//   drqn-sim rollout  (...same source...) --actions 27,27,3,... --out DIR [--frames]
//
// depth: 16-bit PNG, millimetres, 0 = invalid. cloud: binary PCD (robot frame by default).
// costmap: the 60x60 uint8 network input after one reading at the pose (--color: a rendering
// for people). topview: the scenario with the camera frustum at the pose. rollout: DIR/steps.csv
// (one line per step: pose, velocity, reward terms, flags), DIR/topview.png (trajectory),
// DIR/final.png (top view beside the last costmap), with --frames DIR/frame_NNN.png per step.
// Outputs appear only when complete.
#include "drqn/costmap.hpp"
#include "drqn/pointcloud/io.hpp"
#include "drqn/sim.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using namespace drqn::sim;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Source {
  std::string scenario_file;
  long long random_seed = -1, office_seed = -1, coffee_seed = -1;
  int level = -1;
};

void addSource(CLI::App* app, Source& s) {
  auto* f = app->add_option("--scenario", s.scenario_file, "scenario YAML file");
  auto* r = app->add_option("--random", s.random_seed, "random scenario from this seed")->check(CLI::NonNegativeNumber);
  auto* o = app->add_option("--office", s.office_seed, "office-like scenario from this seed")->check(CLI::NonNegativeNumber);
  auto* c = app->add_option("--coffee", s.coffee_seed, "coffee-like scenario from this seed")->check(CLI::NonNegativeNumber);
  app->add_option("--level", s.level, "curriculum level of --random (default: the final level)")->check(CLI::NonNegativeNumber);
  f->excludes(r)->excludes(o)->excludes(c);
  r->excludes(o)->excludes(c);
  o->excludes(c);
}

Scenario loadSource(const Source& s, const RandomScenarioConfig& rc) {
  if (!s.scenario_file.empty()) return loadScenario(s.scenario_file);
  if (s.random_seed >= 0) return generateRandom(static_cast<std::uint64_t>(s.random_seed), s.level < 0 ? rc.finalLevel() : s.level, rc);
  if (s.office_seed >= 0) return generateOffice(static_cast<std::uint64_t>(s.office_seed));
  if (s.coffee_seed >= 0) return generateCoffee(static_cast<std::uint64_t>(s.coffee_seed));
  throw Error("no scenario: give --scenario FILE.yaml, --random SEED, --office SEED or --coffee SEED");
}

std::vector<double> numbers(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0.0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != item.size() || !std::isfinite(v)) throw Error(what + ": '" + item + "' is not a number");
    out.push_back(v);
  }
  return out;
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drqn-sim: raycast Kinect, costmaps, top views and rollouts of drqn scenarios"};
  app.require_subcommand(1);
  Source src;
  std::string out, config_file, pose_text, frame = "robot", actions_text;
  bool no_noise = false, color = false, frames = false;
  unsigned long long seed = 0;
  std::vector<CLI::App*> subs;
  for (const char* name : {"depth", "cloud", "costmap", "topview", "scenario", "rollout"}) {
    CLI::App* s = app.add_subcommand(name, std::string(name) == "rollout" ? "scripted rollout: CSV log and pictures"
                                           : std::string(name) == "scenario" ? "write the scenario as YAML"
                                                                             : std::string("write the ") + name + " at the start pose");
    addSource(s, src);
    s->add_option("--out", out, std::string(name) == "rollout" ? "output directory" : "output file")->required();
    s->add_flag("--no-noise", no_noise, "exact depth (noise model off)");
    s->add_option("--seed", seed, "sensor noise seed (default 0)");
    s->add_option("--config", config_file, "environment configuration YAML (camera, noise, costmap, reward, ...)");
    s->add_option("--pose", pose_text, "robot pose x,y,yaw_deg instead of the scenario's start");
    if (std::string(name) == "cloud") s->add_option("--frame", frame, "robot or camera")->check(CLI::IsMember({"robot", "camera"}));
    if (std::string(name) == "costmap") s->add_flag("--color", color, "a colour rendering for people instead of the raw image");
    if (std::string(name) == "rollout") {
      s->add_option("--actions", actions_text, "comma-separated action indices in [0, 27]")->required();
      s->add_flag("--frames", frames, "also write DIR/frame_NNN.png for every step");
    }
    subs.push_back(s);
  }
  CLI11_PARSE(app, argc, argv);
  try {
    EnvConfig cfg;
    if (!config_file.empty()) {
      YAML::Node node;
      try {
        node = YAML::LoadFile(config_file);
      } catch (const YAML::Exception& e) {
        throw Error(config_file + ": " + e.what());
      }
      cfg = EnvConfig::fromYaml(node, std::filesystem::path(config_file).parent_path().string());
    }
    if (no_noise) cfg.noise.enabled = false;
    Scenario scenario = loadSource(src, cfg.scenario.random);
    if (!pose_text.empty()) {
      const auto v = numbers(pose_text, "--pose");
      if (v.size() != 3) throw Error("--pose: expected x,y,yaw_deg, got '" + pose_text + "'");
      scenario.start_x_m = v[0];
      scenario.start_y_m = v[1];
      scenario.start_yaw_deg = v[2];
      validate(scenario, cfg.robot.body);
    }
    const std::string cmd = app.get_subcommands().front()->get_name();
    if (cmd == "scenario") {
      saveScenario(out, scenario);
    } else if (cmd == "topview") {
      TopViewOptions opt;
      opt.camera = cfg.camera;
      opt.trajectory = {scenario.startPose()};
      opt.frustum_steps = {0};
      writeImagePng(out, renderTopView(scenario, opt));
    } else if (cmd == "depth" || cmd == "cloud") {
      World world(scenario);
      RaycastCamera camera(cfg.camera, cfg.noise);
      Rng rng(mixSeed(seed));
      std::vector<float> depth;
      camera.render(world, scenario.startPose(), rng, depth);
      std::vector<std::uint16_t> mm;
      RaycastCamera::toMillimetres(depth, mm);
      if (cmd == "depth") {
        writeDepthPng(out, mm, cfg.camera.width, cfg.camera.height);
      } else {
        drqn::pointcloud::Cloud cam_cloud, robot_cloud;
        drqn::pointcloud::depthToCloud(mm, cfg.camera, cam_cloud);
        if (frame == "camera") {
          drqn::pointcloud::savePcd(out, cam_cloud);
        } else {
          drqn::pointcloud::transformCloud(cam_cloud, cfg.camera.mount.cameraToRobot(), robot_cloud);
          drqn::pointcloud::savePcd(out, robot_cloud);
        }
      }
    } else if (cmd == "costmap") {
      Env env(cfg);
      env.reset(scenario, seed);
      if (color) {
        drqn::costmap::writePng(out, drqn::costmap::renderColor(env.costmap(), cfg.camera, 8));
      } else {
        drqn::costmap::writePng(out, env.costmap().image());
      }
    } else if (cmd == "rollout") {
      std::vector<int> actions;
      for (double a : numbers(actions_text, "--actions")) {
        if (a != std::floor(a) || a < 0 || a > 27) throw Error("--actions: " + fmt("%g", a) + " is not an action in [0, 27]");
        actions.push_back(static_cast<int>(a));
      }
      std::filesystem::create_directories(out);
      Env env(cfg);
      env.reset(scenario, seed);
      TopViewOptions opt;
      opt.camera = cfg.camera;
      opt.trajectory = {env.pose()};
      std::ostringstream csv;
      csv << "step,x_m,y_m,yaw_rad,v_mps,w_radps,reward,r_goal,r_collision,r_safety,r_step,goal_distance_m,"
             "clearance_m,collision,success,timeout\n";
      const Pose2D p0 = env.pose();
      csv << "0," << fmt("%.6f", p0.x_m) << "," << fmt("%.6f", p0.y_m) << "," << fmt("%.6f", p0.yaw_rad)
          << ",0,0,0,0,0,0,0," << fmt("%.6f", scenario.startGoalDistance()) << ","
          << fmt("%.6f", env.world().clearance(p0, cfg.robot.body)) << ",0,0,0\n";
      auto frameImage = [&](const std::string& title) {
        TopViewOptions o = opt;
        o.frustum_steps = {static_cast<int>(o.trajectory.size()) - 1};
        o.time_s = env.time();
        o.title = title;
        return sideBySide(renderTopView(scenario, o), drqn::costmap::renderColor(env.costmap(), cfg.camera, 6));
      };
      std::string outcome = "not finished";
      if (frames) writeImagePng(out + "/frame_000.png", frameImage(scenario.name + "  step 0"));
      for (std::size_t k = 0; k < actions.size(); ++k) {
        const StepResult r = env.step(actions[k]);
        const StepInfo& i = r.info;
        opt.trajectory.push_back(i.pose);
        csv << i.step << "," << fmt("%.6f", i.pose.x_m) << "," << fmt("%.6f", i.pose.y_m) << ","
            << fmt("%.6f", i.pose.yaw_rad) << "," << fmt("%g", i.velocity.v_mps) << "," << fmt("%g", i.velocity.w_radps)
            << "," << fmt("%.6f", r.reward) << "," << fmt("%.6f", i.terms.goal) << "," << fmt("%g", i.terms.collision)
            << "," << fmt("%.6f", i.terms.safety) << "," << fmt("%g", i.terms.step) << ","
            << fmt("%.6f", i.goal_distance_m) << "," << fmt("%.6f", i.clearance_m) << "," << i.collision << ","
            << i.success << "," << i.timeout << "\n";
        if (frames) {
          char name[64];
          std::snprintf(name, sizeof name, "/frame_%03zu.png", k + 1);
          writeImagePng(out + name, frameImage(scenario.name + "  step " + std::to_string(k + 1)));
        }
        if (r.terminated || r.truncated) {
          outcome = i.collision ? "collision" : i.success ? "success" : "timeout";
          if (k + 1 < actions.size()) {
            std::fprintf(stderr, "drqn-sim: episode ended (%s) after %d steps; %zu actions not used\n",
                         outcome.c_str(), i.step, actions.size() - k - 1);
          }
          break;
        }
      }
      {
        std::ofstream f(out + "/steps.csv.tmp", std::ios::trunc);
        f << csv.str();
        f.flush();
        if (!f) throw Error(out + "/steps.csv: write failed");
      }
      std::filesystem::rename(out + "/steps.csv.tmp", out + "/steps.csv");
      for (std::size_t k = 0; k < opt.trajectory.size(); k += 5) opt.frustum_steps.push_back(static_cast<int>(k));
      opt.title = scenario.name + "  rollout: " + std::to_string(opt.trajectory.size() - 1) + " steps, " + outcome;
      writeImagePng(out + "/topview.png", renderTopView(scenario, opt));
      writeImagePng(out + "/final.png", frameImage(scenario.name + "  " + outcome));
      std::printf("%s: %zu steps, %s\n", out.c_str(), opt.trajectory.size() - 1, outcome.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}

// drqn-sim: the simulator from the command line: sensor images, clouds, costmaps, top views
// and scripted rollouts of a scenario.
//
//   drqn-sim depth|cloud|costmap|topview (--scenario FILE.yaml | --random SEED [--level L]
//            | --office SEED | --coffee SEED) --out FILE [--no-noise] [--seed N]
//            [--pose x,y,yaw_deg] [--config ENV.yaml] [--frame robot|camera] [--color]
//   drqn-sim scenario (...same source...) --out FILE.yaml
//   drqn-sim rollout  (...same source...) --actions 27,27,3,... --out DIR [--frames]
//   drqn-sim record   (...same source...) --out DIR (--model FILE | --greedy | --actions LIST)
//            [--format pcd|png] [--max-steps N]
//
// depth: 16-bit PNG, millimetres, 0 = invalid. cloud: binary PCD (robot frame by default).
// costmap: the 60x60 uint8 network input after one reading at the pose (--color: a rendering
// for people). topview: the scenario with the camera frustum at the pose. rollout: DIR/steps.csv
// (one line per step: pose, velocity, reward terms, flags), DIR/topview.png (trajectory),
// DIR/final.png (top view beside the last costmap), with --frames DIR/frame_NNN.png per step.
// record: one episode driven by a policy as a recording that drqn-run replays through
// drqn::Navigator (docs/deployment.md): DIR/recording.yaml (goal, period, outcome),
// DIR/navigator.yaml (the Navigator configuration that sees what the environment sees),
// DIR/scenario.yaml, DIR/frames/NNNNNN.pcd (camera-frame clouds) or .png (16-bit depth, mm),
// DIR/poses.csv (stamp, odometry pose and velocity of every frame), DIR/actions.csv (the
// policy's action at every frame but the last). DIR appears only when complete.
// Outputs appear only when complete; a rollout into a folder that holds an earlier one replaces
// its files (frames included). No output may be one of the inputs.
#include "drqn/core/files.hpp"
#include "drqn/costmap.hpp"
#include "drqn/pointcloud/io.hpp"
#include "drqn/sim.hpp"
#ifdef DRQN_SIM_WITH_NAV
#include "drqn/nav/deploy/navigator.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/core/yaml.hpp"
#endif

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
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
  auto* r = app->add_option("--random", s.random_seed, "random scenario from this seed")->check(drqn::tools::wholeNumber());
  auto* o = app->add_option("--office", s.office_seed, "office-like scenario from this seed")->check(drqn::tools::wholeNumber());
  auto* c = app->add_option("--coffee", s.coffee_seed, "coffee-like scenario from this seed")->check(drqn::tools::wholeNumber());
  app->add_option("--level", s.level, "curriculum level of --random (default: the final level)")->check(drqn::tools::wholeNumber());
  f->excludes(r)->excludes(o)->excludes(c);
  r->excludes(o)->excludes(c);
  o->excludes(c);
}

Scenario loadSource(const Source& s, const RandomScenarioConfig& rc) {
  if (!s.scenario_file.empty()) return loadScenario(s.scenario_file);
  if (s.random_seed >= 0 && s.level > rc.finalLevel())
    throw Error("--level " + std::to_string(s.level) + ": the random family's levels are 0 to " + std::to_string(rc.finalLevel()));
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

// The shortest decimal text that reads back as exactly v.
std::string exact(double v) {
  char buf[64];
  for (int digits = 15; digits <= 17; ++digits) {
    std::snprintf(buf, sizeof buf, "%.*g", digits, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

void writeText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  f.flush();
  if (!f) throw Error(path + ": write failed");
}

std::vector<int> parseActions(const std::string& text) {
  std::vector<int> actions;
  for (double a : numbers(text, "--actions")) {
    if (a != std::floor(a) || a < 0 || a > 27) throw Error("--actions: " + fmt("%g", a) + " is not an action in [0, 27]");
    actions.push_back(static_cast<int>(a));
  }
  return actions;
}

#ifdef DRQN_SIM_WITH_NAV
// Writes the recording into `tmp` (see record()); returns a one-line summary.
std::string recordInto(const EnvConfig& cfg, const Scenario& scenario, std::uint64_t seed,
                       const std::filesystem::path& tmp,
                       drqn::nav::Policy& policy, const std::string& policy_text, const std::string& format,
                       int max_steps) {
  Env env(cfg);
  policy.reset();
  Observation obs = env.reset(scenario, seed);
  // A model trained with waypoints is steered as drqn::Navigator steers it: by the odometry's yaw.
  std::optional<drqn::nav::WaypointSteering> steering;
  if (const auto* m = dynamic_cast<const drqn::nav::ModelPolicy*>(&policy); m && m->info().waypoints.enabled) {
    drqn::nav::WaypointConfig w = m->info().waypoints;
    w.period_s = cfg.robot.period_s;
    steering.emplace(w, cfg.costmap);
  }
  std::ostringstream poses, actions;
  poses << "frame,stamp_s,file,odom_stamp_s,x_m,y_m,yaw_rad,v_mps,w_radps\n";
  actions << "frame,stamp_s,action,v_mps,w_radps\n";
  std::vector<std::uint16_t> mm;
  std::string outcome = "max_steps";
  int frame = 0;
  for (;; ++frame) {
    char name[32];
    std::snprintf(name, sizeof name, "frames/%06d.%s", frame, format.c_str());
    if (format == "pcd") {
      drqn::pointcloud::savePcd((tmp / name).string(), env.lastCameraCloud(), true);
    } else {
      RaycastCamera::toMillimetres(env.lastDepth(), mm);
      writeDepthPng((tmp / name).string(), mm, cfg.camera.width, cfg.camera.height);
    }
    const Pose2D p = env.pose();
    const Velocity v = env.velocity();
    const std::string t = exact(env.time());
    poses << frame << "," << t << "," << name << "," << t << "," << exact(p.x_m) << "," << exact(p.y_m)
          << "," << exact(p.yaw_rad) << "," << exact(v.v_mps) << "," << exact(v.w_radps) << "\n";
    if (env.episodeOver()) break;
    if (frame >= max_steps) break;
    if (steering) {
      steering->sense(env.costmap());
      steering->steer(obs, p.yaw_rad);
    }
    const int a = policy.act(obs);
    const Velocity av = actionVelocity(a);
    actions << frame << "," << t << "," << a << "," << fmt("%g", av.v_mps) << "," << fmt("%g", av.w_radps) << "\n";
    const StepResult r = env.step(a);
    obs = r.observation;
    if (r.terminated || r.truncated) outcome = r.info.collision ? "collision" : r.info.success ? "success" : "timeout";
  }
  writeText((tmp / "poses.csv").string(), poses.str());
  writeText((tmp / "actions.csv").string(), actions.str());
  writeText((tmp / "navigator.yaml").string(),
            "# drqn::NavigatorConfig that sees what the recording environment saw\n" +
                drqn::NavigatorConfig::fromSensing(cfg, cfg.reward.goal_tolerance_m).toYaml());
  saveScenario((tmp / "scenario.yaml").string(), scenario);
  std::ostringstream meta;
  meta << "# drqn recording (docs/deployment.md)\n"
       << "format: 1\n"
       << "frames: " << format << "\n"
       << "goal: {x: " << exact(scenario.goal_x_m) << ", y: " << exact(scenario.goal_y_m) << "}\n"
       << "period: " << exact(cfg.robot.period_s) << "\n"
       << "frame_count: " << frame + 1 << "\n"
       << "steps: " << env.steps() << "\n"
       << "outcome: " << outcome << "\n"
       << "policy: \"" << policy_text << "\"\n"
       << "scenario: scenario.yaml\n"
       << "navigator: navigator.yaml\n"
       << "noise_seed: " << seed << "\n";
  writeText((tmp / "recording.yaml").string(), meta.str());
  return std::to_string(frame + 1) + " frames, " + std::to_string(env.steps()) + " steps, " + outcome;
}

// drqn-sim record: one episode as a folder that drqn-run replays (see the file comment).
void record(const EnvConfig& cfg, const Scenario& scenario, std::uint64_t seed, const std::string& out,
            const std::string& model, bool greedy, const std::string& actions_text, const std::string& format,
            int max_steps) {
  namespace fs = std::filesystem;
  std::unique_ptr<drqn::nav::Policy> policy;
  std::string policy_text;
  if (!model.empty()) {
    auto m = std::make_unique<drqn::nav::ModelPolicy>(drqn::nav::ModelPolicy::load(model));
    m->checkCompatible(cfg);
    policy = std::move(m);
    policy_text = "model " + model;
  } else if (greedy) {
    policy = std::make_unique<drqn::nav::GreedyGoalPolicy>();
    policy_text = "greedy";
  } else if (!actions_text.empty()) {
    policy = std::make_unique<drqn::nav::ScriptedPolicy>(parseActions(actions_text));
    policy_text = "actions " + actions_text;
  } else {
    throw Error("record: give the policy: --model FILE, --greedy or --actions LIST");
  }
  if (fs::exists(out)) throw Error(out + ": exists; record writes a new folder");
  drqn::core::PartialFolder tmp(out);
  fs::create_directories(tmp.path() / "frames");
  const std::string summary = recordInto(cfg, scenario, seed, tmp.path(), *policy, policy_text, format, max_steps);
  tmp.commit();
  std::printf("%s: %s\n", out.c_str(), summary.c_str());
}
#endif

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drqn-sim: raycast Kinect, costmaps, top views and rollouts of drqn scenarios"};
  app.require_subcommand(1);
  Source src;
  std::string out, config_file, pose_text, frame = "robot", actions_text, model_file, format = "pcd";
  bool no_noise = false, color = false, frames = false, greedy = false;
  int max_steps = 200;
  unsigned long long seed = 0;
  std::vector<CLI::App*> subs;
#ifdef DRQN_SIM_WITH_NAV
  const std::vector<std::string> commands = {"depth", "cloud", "costmap", "topview", "scenario", "rollout", "record"};
#else
  const std::vector<std::string> commands = {"depth", "cloud", "costmap", "topview", "scenario", "rollout"};
#endif
  for (const std::string& name : commands) {
    CLI::App* s = app.add_subcommand(name, name == "rollout" ? "scripted rollout: CSV log and pictures"
                                           : name == "record" ? "one episode of a policy as a recording for drqn-run"
                                           : name == "scenario" ? "write the scenario as YAML"
                                                                : std::string("write the ") + name + " at the start pose");
    addSource(s, src);
    s->add_option("--out", out, name == "rollout" || name == "record" ? "output directory" : "output file")->required();
    s->add_flag("--no-noise", no_noise, "exact depth (noise model off)");
    s->add_option("--seed", seed, "sensor noise seed (default 0)")->check(drqn::tools::wholeNumber());
    s->add_option("--config", config_file, "environment configuration YAML (camera, noise, costmap, reward, ...)");
    s->add_option("--pose", pose_text, "robot pose x,y,yaw_deg instead of the scenario's start");
    if (name == "cloud") s->add_option("--frame", frame, "robot or camera")->check(CLI::IsMember({"robot", "camera"}));
    if (name == "costmap") s->add_flag("--color", color, "a colour rendering for people instead of the raw image");
    if (name == "rollout") {
      s->add_option("--actions", actions_text, "comma-separated action indices in [0, 27]")->required();
      s->add_flag("--frames", frames, "also write DIR/frame_NNN.png for every step");
    }
    if (name == "record") {
      auto* m = s->add_option("--model", model_file, "the policy: a trained model file (docs/model-format.md)");
      auto* g = s->add_flag("--greedy", greedy, "the policy: straight to the goal, blind to obstacles");
      auto* a = s->add_option("--actions", actions_text, "the policy: comma-separated actions, the last one repeated");
      m->excludes(g)->excludes(a);
      g->excludes(a);
      s->add_option("--format", format, "frames as camera-frame clouds (pcd) or 16-bit depth images (png)")
          ->check(CLI::IsMember({"pcd", "png"}));
      s->add_option("--max-steps", max_steps, "steps at most (default 200, the episode limit)")->check(drqn::tools::atLeast(1));
    }
    subs.push_back(s);
  }
  CLI11_PARSE(app, argc, argv);
  try {
    EnvConfig cfg;
    if (!config_file.empty()) {
      YAML::Node node;
      try {
        node = drqn::core::loadYamlFile(config_file);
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
    const std::vector<drqn::core::NamedPath> inputs{
        {"--scenario", src.scenario_file}, {"--config", config_file}, {"--model", model_file}};
    if (cmd == "rollout") {
      for (const char* name : {"steps.csv", "topview.png", "final.png"})
        drqn::core::refuseInputAsOutput({"--out's " + std::string(name), out + "/" + name}, inputs);
    } else if (cmd != "record") {
      drqn::core::refuseInputAsOutput({"--out", out}, inputs);
      drqn::core::checkWritable({"--out", out});
    }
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
#ifdef DRQN_SIM_WITH_NAV
    } else if (cmd == "record") {
      record(cfg, scenario, seed, out, model_file, greedy, actions_text, format, max_steps);
#endif
    } else if (cmd == "rollout") {
      const std::vector<int> actions = parseActions(actions_text);
      if (std::filesystem::exists(out) && !std::filesystem::is_directory(out))
        throw Error("--out '" + out + "' is a file; rollout writes a folder");
      // Written under a temporary folder, moved into --out when complete.
      drqn::core::PartialFolder partial(out);
      const std::string dir = partial.path().string();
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
      if (frames) writeImagePng(dir + "/frame_000.png", frameImage(scenario.name + "  step 0"));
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
          writeImagePng(dir + name, frameImage(scenario.name + "  step " + std::to_string(k + 1)));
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
        std::ofstream f(dir + "/steps.csv", std::ios::trunc);
        f << csv.str();
        f.flush();
        if (!f) throw Error(out + "/steps.csv: write failed");
      }
      for (std::size_t k = 0; k < opt.trajectory.size(); k += 5) opt.frustum_steps.push_back(static_cast<int>(k));
      opt.title = scenario.name + "  rollout: " + std::to_string(opt.trajectory.size() - 1) + " steps, " + outcome;
      writeImagePng(dir + "/topview.png", renderTopView(scenario, opt));
      writeImagePng(dir + "/final.png", frameImage(scenario.name + "  " + outcome));
      // An earlier rollout's frames go with it: DIR holds one rollout.
      if (std::filesystem::is_directory(out)) {
        for (const auto& e : std::filesystem::directory_iterator(out)) {
          const std::string n = e.path().filename().string();
          if (n.size() == 13 && n.rfind("frame_", 0) == 0 && n.substr(9) == ".png") std::filesystem::remove(e.path());
        }
      }
      partial.commitInto();
      std::printf("%s: %zu steps, %s\n", out.c_str(), opt.trajectory.size() - 1, outcome.c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}

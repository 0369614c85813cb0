// drqn-eval: evaluates a trained model (or a built-in policy) on seeded episodes of the
// random, office-like and coffee-like scenarios or of a scenario file, with the paper's metrics.
#include "drqn/nav/dwa.hpp"
#include "drqn/nav/evaluate.hpp"
#include "drqn/nav/policy.hpp"
#include "drqn/nav/scan.hpp"
#include "drqn/nav/waypoint.hpp"
#include "drqn/sim/render.hpp"
#include "drqn/version.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace drqn;

void writeFileAtomically(const std::string& path, const std::string& text) {
  const fs::path target(path);
  const fs::path tmp = target.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream f(tmp);
    f << text;
    if (!f) throw nav::Error(path + ": cannot write");
  }
  std::error_code ec;
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw nav::Error(path + ": cannot write (" + ec.message() + ")");
  }
}

// The distance from the episode's last pose to its goal, metres, 3 decimals.
std::string goalDistance(const nav::EpisodeResult& r) {
  if (r.trajectory.empty()) return "";
  const auto& p = r.trajectory.back();
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", std::hypot(r.scenario.goal_x_m - p.x_m, r.scenario.goal_y_m - p.y_m));
  return buf;
}

struct Target {
  std::string label;
  sim::EnvConfig env;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drqn-eval: greedy evaluation over seeded episodes (seeds SEED ... SEED+N-1),\n"
               "printing SR (success rate), ER (expected return), RT (reach time of the\n"
               "successful episodes) and AAVC (average angular velocity change)."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::string model_path, policy_name = "model", config_path, json_path, traj_dir, dwa_config_path,
      failures_path;
  std::vector<std::string> scenarios;
  int episodes = 200, threads = 2, level = -1, max_successes = 5, rescue = 0;
  std::uint64_t seed = 0;
  bool no_noise = false, quiet = false, shield = false, no_shield = false, waypoints = false, no_waypoints = false;
  nav::ShieldConfig shield_config;
  nav::WaypointConfig waypoint_config;
  nav::RecoveryConfig recovery_config;
  std::string recovery_policy = "dwa";
  bool recovery_shield = false;
  app.add_option("--model", model_path, "model file (docs/model-format.md)");
  app.add_option("--policy", policy_name,
                 "model | greedy (straight to the goal, blind) | dwa (Dynamic Window Approach on the costmap)")
      ->check(CLI::IsMember({"model", "greedy", "dwa"}))
      ->capture_default_str();
  app.add_option("--dwa-config", dwa_config_path,
                 "DWA parameters (YAML map, or a 'dwa:' map in the file; docs/training.md); default: built-in");
  app.add_option("--scenario", scenarios, "random | office | coffee | all | FILE.yaml (repeatable)")
      ->required();
  app.add_option("--episodes", episodes, "episodes per scenario")->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the first episode")->capture_default_str();
  app.add_option("--level", level, "random family's curriculum level (default: the final one)");
  app.add_option("--config", config_path, "environment YAML (the 'env' map of a training config, "
                 "or a file holding one); default: DESIGN.md's values, with the model's costmap "
                 "sensing (2D slice) from its metadata");
  app.add_option("--threads", threads, "worker threads")->check(CLI::PositiveNumber)->capture_default_str();
  app.add_option("--rescue", rescue,
                 "outlier filter: keep a voxel it drops when N voxels lie within 0.075 m (docs/pointcloud.md, "
                 "the radius rescue; 0 off); default: the model's metadata, or --config's pipeline")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--json", json_path, "write the metrics as JSON here");
  app.add_option("--failures", failures_path,
                 "write one CSV row per failed episode: outcome, the obstacle hit, its part, what the "
                 "costmap showed there, who drove the last step, the distance left to the goal");
  app.add_option("--trajectories", traj_dir, "write top views of the first successes and every failure here");
  app.add_option("--max-successes", max_successes, "successful episodes drawn per scenario")
      ->capture_default_str();
  app.add_flag("--shield", shield, "act through the action shield: the best action whose next motion keeps clear "
               "of the costmap's obstacles (docs/shield.md)");
  app.add_flag("--no-shield", no_shield, "act without the shield even if the model was trained with one");
  app.add_option("--shield-horizon", shield_config.horizon_s, "shield: seconds each action is checked ahead")
      ->capture_default_str();
  app.add_option("--shield-margin", shield_config.margin_m, "shield: clearance added to the robot radius, m")
      ->capture_default_str();
  app.add_flag("--waypoints", waypoints, "steer the policy toward waypoints of a grid planner on its own costmap "
               "(docs/waypoints.md)");
  app.add_flag("--no-waypoints", no_waypoints, "steer toward the goal even if the model was trained with waypoints");
  app.add_option("--waypoint-lookahead", waypoint_config.lookahead_m, "waypoints: distance along the path, m")
      ->capture_default_str();
  app.add_option("--waypoint-unknown-cost", waypoint_config.unknown_cost,
                 "waypoints: extra cost per metre through UNKNOWN cells")
      ->capture_default_str();
  app.add_option("--waypoint-inflation", waypoint_config.inflation_m,
                 "waypoints: cells nearer than this to an obstacle are blocked, m")
      ->capture_default_str();
  app.add_option("--waypoint-clearance", waypoint_config.clearance_m,
                 "waypoints: width of the band beyond the inflation where a path pays the clearance cost, m")
      ->capture_default_str();
  app.add_option("--waypoint-clearance-cost", waypoint_config.clearance_cost,
                 "waypoints: extra cost per metre at the inflation's edge, falling to 0 across the band")
      ->capture_default_str();
  app.add_option("--waypoint-blocked-cost", waypoint_config.blocked_cost,
                 "waypoints: extra cost per metre through an obstacle cell or its inflation")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--waypoint-no-memory", [&](std::int64_t) { waypoint_config.memory = false; },
               "waypoints: plan on the newest costmap alone instead of the episode's map");
  app.add_flag("--waypoint-fine", waypoint_config.fine,
               "waypoints: keep the episode map at the costmap memory's resolution (0.05 m), copied one to one");
  app.add_option("--waypoint-start-shadow", waypoint_config.start_shadow_m,
                 "waypoints (with --waypoint-fine): plan the unseen cells out to M m from the start as obstacles along "
                 "bearings whose next 1.2 m were never seen (rays stopped nearer than the camera's minimum range M); 0 off")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--waypoint-unknown-edge", waypoint_config.unknown_edge_m,
                 "waypoints: plan the unseen cells within M m of an obstacle as obstacles (its unseen side); 0 off")
      ->check(CLI::NonNegativeNumber);
  nav::TrackerConfig tracker_config;
  bool no_tracker = false;
  app.add_flag("--tracker", tracker_config.enabled,
               "waypoints: a path tracker drives through narrow passages of the planner's path (docs/waypoints.md)");
  app.add_flag("--no-tracker", no_tracker, "no passage tracker even if the model was trained with one");
  app.add_option("--tracker-clearance", tracker_config.clearance_m,
                 "tracker: a path point this near an obstacle is narrow, m")
      ->capture_default_str();
  app.add_option("--tracker-horizon", tracker_config.horizon_m, "tracker: path length checked ahead, m")
      ->capture_default_str();
  app.add_option("--tracker-lookahead", tracker_config.lookahead_m, "tracker: path length to the tracked point, m")
      ->capture_default_str();
  app.add_option("--tracker-turn", tracker_config.turn_deg, "tracker: heading error above which it turns in place, degrees")
      ->capture_default_str();
  app.add_option("--tracker-speed", tracker_config.speed_mps, "tracker: forward speed, m/s (0.2, 0.4 or 0.6)")
      ->capture_default_str();
  app.add_flag("--recovery", recovery_config.enabled,
               "hand the wheel to a fallback controller while the goal distance stalls (docs/recovery.md)");
  app.add_option("--recovery-controller", recovery_policy, "recovery: the fallback controller (DWA with its defaults, or straight to the goal)")
      ->check(CLI::IsMember({"greedy", "dwa"}))
      ->capture_default_str();
  app.add_flag("--recovery-shield", recovery_shield,
               "recovery: the controller also drives when the action shield vetoes the policy's action "
               "(--shield-horizon, --shield-margin)");
  app.add_option("--recovery-window", recovery_config.window_steps,
                 "recovery: steps over which the goal distance must fall by --recovery-progress")
      ->capture_default_str();
  app.add_option("--recovery-progress", recovery_config.progress_m, "recovery: progress expected per window, m")
      ->capture_default_str();
  app.add_option("--recovery-steps", recovery_config.fallback_steps, "recovery: steps the fallback drives once stuck")
      ->capture_default_str();
  nav::ScanConfig scan_config;
  app.add_flag("--scan", scan_config.enabled,
               "turn in place once round at the start, then to the goal, before the policy drives (docs/scan.md)");
  app.add_option("--scan-turn", scan_config.turn_deg, "scan: rotation before the turn to the goal, degrees")
      ->capture_default_str();
  app.add_flag("--no-noise", no_noise, "switch the depth-camera noise off");
  double clearing_height_margin = 0.0;
  app.add_option("--clearing-height-margin", clearing_height_margin,
                 "costmap: a ray clears an obstacle cell only through its points' heights shrunk by this "
                 "much at both ends, m (docs/costmap.md); default 0 or --config's")
      ->check(CLI::NonNegativeNumber);
  std::vector<double> mount_values;
  app.add_option("--mount", mount_values,
                 "camera mount x,y,z,roll,pitch,yaw (m, degrees; pitch > 0 looks down); "
                 "default 0,0,0.6,0,15,0 or --config's")
      ->delimiter(',')
      ->expected(6);
  app.add_flag("--quiet", quiet, "no progress line");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }

  try {
    sim::EnvConfig base;
    if (!config_path.empty()) {
      if (!fs::exists(config_path)) throw nav::Error(config_path + ": no such file");
      YAML::Node root = YAML::LoadFile(config_path);
      const YAML::Node env_node = root["env"] ? root["env"] : root;
      base = sim::EnvConfig::fromYaml(env_node, fs::path(config_path).parent_path().string());
    }
    if (no_noise) base.noise.enabled = false;
    if (!mount_values.empty()) base.camera.mount = drqn::pointcloud::CameraMount::fromValues(mount_values);
    if (app.count("--clearing-height-margin") > 0) base.costmap.clearing_height_margin_m = clearing_height_margin;
    const bool rescue_given = app.count("--rescue") > 0;
    std::unique_ptr<nav::Policy> policy;
    if (shield && policy_name != "model") throw nav::Error("--shield applies to --policy model");
    if (!dwa_config_path.empty() && policy_name != "dwa" && !(recovery_config.enabled && recovery_policy == "dwa"))
      throw nav::Error("--dwa-config needs --policy dwa or --recovery (with its DWA controller)");
    const nav::DwaConfig dwa = dwa_config_path.empty() ? nav::DwaConfig{} : nav::DwaConfig::load(dwa_config_path);
    if (policy_name == "greedy") {
      if (!model_path.empty()) throw nav::Error("--model and --policy greedy exclude each other");
      policy = std::make_unique<nav::GreedyGoalPolicy>();
    } else if (policy_name == "dwa") {
      if (!model_path.empty()) throw nav::Error("--model and --policy dwa exclude each other");
      policy = std::make_unique<nav::DwaPolicy>(dwa, base.costmap);
    } else {
      if (model_path.empty()) throw nav::Error("give --model FILE (or --policy greedy)");
      auto model = std::make_unique<nav::ModelPolicy>(nav::ModelPolicy::load(model_path));
      // A model trained on the 2D-slice costmap is evaluated on it: from its metadata, unless an
      // environment is given (checkCompatible then refuses one that differs).
      if (config_path.empty()) model->applySensing(base);
      if (shield && no_shield) throw nav::Error("--shield and --no-shield exclude each other");
      if (!shield && !no_shield && model->info().shield.enabled) {
        shield = true;
        if (app.count("--shield-horizon") == 0) shield_config.horizon_s = model->info().shield.horizon_s;
        if (app.count("--shield-margin") == 0) shield_config.margin_m = model->info().shield.margin_m;
      }
      if (no_shield) model->setShield(std::nullopt);
      if (shield) {
        shield_config.enabled = true;
        model->setShield(nav::ActionShield(shield_config, base.costmap, base.robot.body.radius_m));
      }
      policy = std::move(model);
    }
    if (rescue_given) base.pipeline.rescue_neighbors = rescue;
    const auto* model_policy = dynamic_cast<const nav::ModelPolicy*>(policy.get());
    if (waypoints && no_waypoints) throw nav::Error("--waypoints and --no-waypoints exclude each other");
    if (model_policy && model_policy->info().waypoints.enabled && !no_waypoints) {
      // Trained steered by waypoints: the trained planner, unless options override its keys.
      const nav::WaypointConfig trained = model_policy->info().waypoints;
      if (app.count("--waypoint-lookahead") == 0) waypoint_config.lookahead_m = trained.lookahead_m;
      if (app.count("--waypoint-unknown-cost") == 0) waypoint_config.unknown_cost = trained.unknown_cost;
      if (app.count("--waypoint-inflation") == 0) waypoint_config.inflation_m = trained.inflation_m;
      if (app.count("--waypoint-no-memory") == 0) waypoint_config.memory = trained.memory;
      if (app.count("--waypoint-clearance") == 0) waypoint_config.clearance_m = trained.clearance_m;
      if (app.count("--waypoint-clearance-cost") == 0) waypoint_config.clearance_cost = trained.clearance_cost;
      if (app.count("--waypoint-blocked-cost") == 0) waypoint_config.blocked_cost = trained.blocked_cost;
      waypoint_config.world_size_m = trained.world_size_m;
      waypoints = true;
    }
    if (!recovery_config.enabled && (app.count("--recovery-controller") + app.count("--recovery-window") +
                                     app.count("--recovery-progress") + app.count("--recovery-steps") +
                                     app.count("--recovery-shield")) > 0)
      throw nav::Error("the --recovery-* options need --recovery");
    if (recovery_config.enabled) {
      recovery_config.controller =
          recovery_policy == "dwa" ? nav::RecoveryConfig::Controller::Dwa : nav::RecoveryConfig::Controller::Greedy;
      auto recovery = std::make_unique<nav::RecoveryPolicy>(
          std::move(policy), nav::makeRecoveryController(recovery_config, base.costmap, dwa), recovery_config);
      if (recovery_shield) {
        nav::ShieldConfig sc = shield_config;
        sc.enabled = true;
        recovery->setShield(nav::ActionShield(sc, base.costmap, base.robot.body.radius_m), base.costmap);
      }
      policy = std::move(recovery);
    }
    waypoint_config.enabled = waypoints;
    waypoint_config.period_s = base.robot.period_s;
    if (tracker_config.enabled && no_tracker) throw nav::Error("--tracker and --no-tracker exclude each other");
    if (model_policy && model_policy->info().tracker.enabled && waypoints && !no_tracker && !tracker_config.enabled) {
      // Trained with the passage tracker: the trained tracker, unless options override its keys.
      const nav::TrackerConfig trained = model_policy->info().tracker;
      if (app.count("--tracker-clearance") == 0) tracker_config.clearance_m = trained.clearance_m;
      if (app.count("--tracker-horizon") == 0) tracker_config.horizon_m = trained.horizon_m;
      if (app.count("--tracker-lookahead") == 0) tracker_config.lookahead_m = trained.lookahead_m;
      if (app.count("--tracker-turn") == 0) tracker_config.turn_deg = trained.turn_deg;
      if (app.count("--tracker-speed") == 0) tracker_config.speed_mps = trained.speed_mps;
      tracker_config.enabled = true;
    }
    const std::size_t tracker_options = app.count("--tracker-clearance") + app.count("--tracker-horizon") +
                                        app.count("--tracker-lookahead") + app.count("--tracker-turn") +
                                        app.count("--tracker-speed");
    if (!waypoints && (tracker_config.enabled || tracker_options > 0))
      throw nav::Error("--tracker and the --tracker-* options need --waypoints");
    if (!tracker_config.enabled && tracker_options > 0) throw nav::Error("the --tracker-* options need --tracker");
    if (waypoints) {
      auto steered = std::make_unique<nav::WaypointPolicy>(std::move(policy), waypoint_config, base.costmap);
      steered->setTracker(tracker_config);
      policy = std::move(steered);
    }
    if (!scan_config.enabled && app.count("--scan-turn") > 0) throw nav::Error("--scan-turn needs --scan");
    if (scan_config.enabled) policy = std::make_unique<nav::ScanPolicy>(std::move(policy), scan_config, base.robot.period_s);

    std::vector<Target> targets;
    for (const auto& s : scenarios) {
      std::vector<std::string> names = s == "all" ? std::vector<std::string>{"random", "office", "coffee"}
                                                  : std::vector<std::string>{s};
      for (const auto& name : names) {
        Target t{name, base};
        if (name == "random" || name == "office" || name == "coffee") {
          t.env.scenario.family = sim::parseFamily(name);
          t.env.scenario.fixed.reset();
          if (t.env.scenario.family == sim::Family::Random) {
            t.env.scenario.level = level >= 0 ? level : t.env.scenario.random.finalLevel();
          }
        } else {
          t.env.scenario.fixed = sim::loadScenario(name);
          t.label = fs::path(name).stem().string();
        }
        t.env.validate();
        if (model_policy) model_policy->checkCompatible(t.env);
        targets.push_back(std::move(t));
      }
    }
    if (!traj_dir.empty()) fs::create_directories(traj_dir);

    std::vector<nav::Metrics> all;
    std::vector<std::string> collision_lines, fallback_lines, scan_lines, speed_lines;
    std::string failures_csv = "scenario,seed,outcome,steps,obstacle,type,elevated,costmap,driver,fallback_steps,tracker_steps,goal_distance_m\n";
    const bool tty = !quiet && ::isatty(2);
    for (const auto& t : targets) {
      nav::EvalOptions opt;
      opt.episodes = episodes;
      opt.first_seed = seed;
      opt.threads = threads;
      if (!quiet) {
        opt.progress = [&](int done, int total) {
          if (tty) {
            std::fprintf(stderr, "\r%-10s %4d/%d episodes", t.label.c_str(), done, total);
            if (done == total) std::fprintf(stderr, "\n");
          } else if (done == total || done % 50 == 0) {
            std::fprintf(stderr, "%s: %d/%d episodes\n", t.label.c_str(), done, total);
          }
        };
      }
      const auto results = nav::runEpisodes(t.env, *policy, opt);
      all.push_back(nav::summarize(t.label, results));
      std::vector<nav::CollisionCause> causes;
      for (const auto& r : results) {
        if (r.success) continue;
        failures_csv += t.label + "," + std::to_string(r.seed) + "," + (r.collision ? "collision" : "timeout") +
                        "," + std::to_string(r.steps);
        if (r.cause) {
          causes.push_back(*r.cause);
          failures_csv += "," + std::to_string(r.cause->obstacle) + "," + r.cause->type + "," +
                          (r.cause->elevated ? "1" : "0") + "," + nav::toString(r.cause->map);
        } else {
          failures_csv += ",,,,";
        }
        const int last = r.fallback.empty() ? 0 : r.fallback.back();
        failures_csv += std::string(",") + (last == 3 ? "scan" : last == 2 ? "tracker" : last == 1 ? "fallback" : "policy") + "," +
                        std::to_string(r.fallbackSteps() - r.trackerSteps()) + "," + std::to_string(r.trackerSteps()) +
                        "," + goalDistance(r) + "\n";
      }
      if (recovery_config.enabled || tracker_config.enabled || scan_config.enabled) {
        // Steps and mean commanded forward speed by who drove (EpisodeResult::fallback's values:
        // policy, recovery fallback, tracker, scan); the shares of all steps follow from them.
        double speed[4] = {0, 0, 0, 0};
        long count[4] = {0, 0, 0, 0};
        for (const auto& r : results) {
          for (std::size_t k = 0; k < r.actions.size() && k < r.fallback.size(); ++k) {
            const int who = r.fallback[k] <= 3 ? r.fallback[k] : 0;
            speed[who] += sim::actionVelocity(r.actions[k]).v_mps;
            ++count[who];
          }
        }
        const long steps = count[0] + count[1] + count[2] + count[3];
        auto share = [&](long n) { return steps > 0 ? 100.0 * static_cast<double>(n) / static_cast<double>(steps) : 0.0; };
        char line[160];
        if (tracker_config.enabled) {
          std::snprintf(line, sizeof line, "%s %.1f / %.1f %%", t.label.c_str(), share(count[2]), share(count[1]));
          fallback_lines.push_back(line);
        } else if (recovery_config.enabled) {
          std::snprintf(line, sizeof line, "%s %.1f %%", t.label.c_str(), share(count[1]));
          fallback_lines.push_back(line);
        }
        if (scan_config.enabled) {
          std::snprintf(line, sizeof line, "%s %.1f %%", t.label.c_str(), share(count[3]));
          scan_lines.push_back(line);
        }
        std::string speeds = t.label + ":";
        const char* names[4] = {"policy", "fallback", "tracker", "scan"};
        for (int i = 0; i < 4; ++i) {
          if (count[i] == 0) continue;
          char part[64];
          std::snprintf(part, sizeof part, " %s %.2f m/s (%ld steps)", names[i],
                        speed[i] / static_cast<double>(count[i]), count[i]);
          speeds += part;
        }
        speed_lines.push_back(speeds);
      }
      if (!causes.empty())
        collision_lines.push_back(t.label + ": " + nav::collisionLine(nav::summarizeCollisions(causes)));
      if (!traj_dir.empty()) {
        int drawn = 0;
        for (const auto& r : results) {
          if (r.success && drawn >= max_successes) continue;
          drawn += r.success;
          sim::TopViewOptions view;
          view.trajectory = r.trajectory;
          if (r.fallbackSteps() > 0) {
            view.highlight_steps = r.fallback;
            for (auto& f : view.highlight_steps) f = f == 1 || f == 2;  // not the scan's turns
          }
          view.camera = t.env.camera;
          for (int k = 0; k < static_cast<int>(r.trajectory.size()); k += 10) view.frustum_steps.push_back(k);
          const char* outcome = r.success ? "success" : r.collision ? "collision" : "timeout";
          view.title = t.label + " seed " + std::to_string(r.seed) + ": " + outcome + ", " +
                       std::to_string(r.steps) + " steps, return " +
                       std::to_string(static_cast<int>(std::lround(r.episode_return))) +
                       (r.trackerSteps() > 0 ? ", tracker " + std::to_string(r.trackerSteps()) : "") +
                       (r.fallbackSteps() > r.trackerSteps()
                            ? ", fallback " + std::to_string(r.fallbackSteps() - r.trackerSteps())
                            : "");
          sim::writeImagePng((fs::path(traj_dir) / (t.label + "_seed" + std::to_string(r.seed) + "_" +
                                                    outcome + ".png")).string(),
                             sim::renderTopView(r.scenario, view));
        }
      }
    }
    const std::string policy_text = policy_name == "greedy" ? "greedy (straight to the goal)"
                                    : policy_name == "dwa"  ? "dwa (" + (dwa_config_path.empty() ? std::string("default parameters") : dwa_config_path) + ")"
                                                            : model_path;
    char shield_text[96] = "";
    if (shield && policy_name == "model")
      std::snprintf(shield_text, sizeof shield_text, " (shielded: horizon %g s, margin %g m)", shield_config.horizon_s,
                    shield_config.margin_m);
    std::string map_edits;  // the planned map's edits
    char edit[48];
    if (waypoint_config.start_shadow_m > 0) {
      std::snprintf(edit, sizeof edit, ", start shadow %g m", waypoint_config.start_shadow_m);
      map_edits += edit;
    }
    if (waypoint_config.unknown_edge_m > 0) {
      std::snprintf(edit, sizeof edit, ", unknown edge %g m", waypoint_config.unknown_edge_m);
      map_edits += edit;
    }
    char waypoint_text[320] = "";
    if (waypoints)
      std::snprintf(waypoint_text, sizeof waypoint_text,
                    " (waypoints: lookahead %g m, inflation %g m, clearance cost %g over %g m, unknown cost %g, "
                    "episode map at %g m%s)",
                    waypoint_config.lookahead_m, waypoint_config.inflation_m, waypoint_config.clearance_cost,
                    waypoint_config.clearance_m, waypoint_config.unknown_cost,
                    waypoint_config.fine ? base.costmap.resolution_m / base.costmap.memory_subdivision
                                         : base.costmap.resolution_m,
                    map_edits.c_str());
    char recovery_text[128] = "";
    if (recovery_config.enabled)
      std::snprintf(recovery_text, sizeof recovery_text, " (recovery: %s after %d steps without %g m of progress, %d steps)",
                    nav::toString(recovery_config.controller), recovery_config.window_steps, recovery_config.progress_m,
                    recovery_config.fallback_steps);
    char tracker_text[160] = "";
    if (tracker_config.enabled)
      std::snprintf(tracker_text, sizeof tracker_text,
                    " (passage tracker: path within %g m of an obstacle in the next %g m, lookahead %g m, %g m/s)",
                    tracker_config.clearance_m, tracker_config.horizon_m, tracker_config.lookahead_m,
                    tracker_config.speed_mps);
    char rescue_text[96] = "";
    if (base.pipeline.rescue_neighbors > 0)
      std::snprintf(rescue_text, sizeof rescue_text, " (outlier rescue: %d voxels within %g m)",
                    base.pipeline.rescue_neighbors, static_cast<double>(base.pipeline.rescue_radius_m));
    char scan_text[96] = "";
    if (scan_config.enabled)
      std::snprintf(scan_text, sizeof scan_text, " (start scan: %g deg, then to the goal)", scan_config.turn_deg);
    constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;
    char camera_text[160];
    std::snprintf(camera_text, sizeof camera_text, "camera: %dx%d, %g x %g deg, %g-%g m, %g m high, pitched %g deg down\n",
                  base.camera.width, base.camera.height, base.camera.hfov_rad * kRadToDeg,
                  base.camera.vfov_rad * kRadToDeg, base.camera.min_range_m, base.camera.max_range_m,
                  base.camera.mount.z_m, base.camera.mount.pitch_rad * kRadToDeg);
    char clearing_text[96] = "";
    if (base.costmap.clearing_height_margin_m > 0)
      std::snprintf(clearing_text, sizeof clearing_text, "costmap: clearing height margin %g m\n",
                    base.costmap.clearing_height_margin_m);
    std::cout << "policy: " << policy_text << shield_text << waypoint_text << tracker_text << recovery_text << rescue_text
              << scan_text
              << ", episodes per scenario: " << episodes << ", seeds " << seed << "…"
              << seed + static_cast<std::uint64_t>(episodes) - 1 << "\n"
              << camera_text << clearing_text
              << nav::metricsTable(all);
    if (!fallback_lines.empty()) {
      std::cout << "steps driven by " << (tracker_config.enabled ? "the passage tracker / " : "")
                << "the recovery fallback:";
      for (std::size_t i = 0; i < fallback_lines.size(); ++i) std::cout << (i ? ", " : " ") << fallback_lines[i];
      std::cout << "\n";
    }
    if (!scan_lines.empty()) {
      std::cout << "steps of the start scan:";
      for (std::size_t i = 0; i < scan_lines.size(); ++i) std::cout << (i ? ", " : " ") << scan_lines[i];
      std::cout << "\n";
    }
    if (!speed_lines.empty()) {
      std::cout << "mean forward speed by who drove:\n";
      for (const auto& l : speed_lines) std::cout << "  " << l << "\n";
    }
    if (!collision_lines.empty()) {
      std::cout << "where the robot hit (the costmap it acted on):\n";
      for (const auto& l : collision_lines) std::cout << "  " << l << "\n";
    }
    if (!failures_path.empty()) writeFileAtomically(failures_path, failures_csv);
    if (!json_path.empty()) writeFileAtomically(json_path, nav::metricsJson(all));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

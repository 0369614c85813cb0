// drqn-eval: evaluates a trained model (or a built-in policy) on seeded episodes of the
// random, office-like and coffee-like scenarios or of a scenario file, with the paper's metrics.
#include "drqn/nav/control/controller.hpp"
#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/train/oracle.hpp"
#include "drqn/nav/distributed/sharded_eval.hpp"
#include "drqn/nav/eval/evaluate.hpp"
#include "drqn/core/files.hpp"
#include "drqn/core/keys.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/nav/control/scan.hpp"
#include "drqn/nav/control/waypoint.hpp"
#include "drqn/sim/render.hpp"
#include "drqn/version.hpp"
#include "drqn/core/yaml.hpp"

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <unistd.h>

namespace {

namespace fs = std::filesystem;
using namespace drqn;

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
  // Under mpirun / srun the episodes are dealt over the ranks; rank 0 prints and writes
  // everything, identical to one process (docs/scale-out.md).
  drqn::nav::distributed::Comm comm(&argc, &argv);
  CLI::App app{"drqn-eval: greedy evaluation over seeded episodes (seeds SEED ... SEED+N-1),\n"
               "printing SR (success rate), ER (expected return), RT (reach time of the\n"
               "successful episodes) and AAVC (average angular velocity change)."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::string model_path, policy_name = "model", config_path, json_path, traj_dir, dwa_config_path,
      failures_path, controller_name = "model";
  std::vector<std::string> scenarios, assignments;
  int episodes = 200, threads = 2, level = -1, max_successes = 5;
  std::uint64_t seed = 0;
  bool quiet = false, strict = false, perception_report = false, oracle_agreement = false;
  app.add_option("--model", model_path, "model file (docs/model-format.md)");
  app.add_option("--policy", policy_name,
                 "model | greedy (straight to the goal, blind) | dwa (Dynamic Window Approach on the costmap) | oracle (a planner on the simulator's ground truth, the teacher train.teacher: oracle)")
      ->check(CLI::IsMember({"model", "greedy", "dwa", "oracle"}))
      ->capture_default_str();
  app.add_option("--controller", controller_name,
                 "what sits between the policy and the wheels (docs/controller.md): none (the policy alone), "
                 "hybrid (planner, tracker, recovery, start scan), FILE.yaml, or model (what the model's "
                 "metadata records; none for the built-in policies)")
      ->capture_default_str();
  app.add_option("--set", assignments,
                 "override one key: a controller key (planner.inflation=0.25), with env. an environment "
                 "key (env.camera.mount.pitch=10, env.pipeline.rescue_neighbors=0, env.noise.enabled=false), "
                 "with oracle. a key of --policy oracle or --oracle-agreement (oracle.unseen_margin=0.25); "
                 "repeatable")
      ->take_all();
  app.add_option("--dwa-config", dwa_config_path,
                 "DWA parameters (YAML map, or a 'dwa:' map in the file; docs/training.md) for --policy dwa and the "
                 "DWA recovery; default: built-in");
  app.add_option("--scenario", scenarios, "random | office | coffee | all | FILE.yaml (repeatable)")
      ->required();
  app.add_option("--episodes", episodes, "episodes per scenario")->check(drqn::tools::atLeast(1))
      ->capture_default_str();
  app.add_option("--seed", seed, "seed of the first episode")->check(drqn::tools::wholeNumber())->capture_default_str();
  app.add_option("--level", level, "random family's curriculum level (default: the final one)")
      ->check(drqn::tools::wholeNumber());
  app.add_option("--config", config_path, "environment YAML (the 'env' map of a training config, "
                 "or a file holding one); default: docs/design.md's values, with the sensing the "
                 "model's metadata records");
  app.add_option("--threads", threads, "worker threads")->check(drqn::tools::atLeast(1))->capture_default_str();
  app.add_option("--json", json_path, "write the metrics as JSON here");
  app.add_option("--failures", failures_path,
                 "write one CSV row per failed episode: outcome, the obstacle hit, its part, what the "
                 "costmap showed there, who drove the last step, the distance left to the goal");
  app.add_option("--trajectories", traj_dir, "write top views of the first successes and every failure here");
  app.add_option("--max-successes", max_successes, "successful episodes drawn per scenario")
      ->capture_default_str();
  app.add_flag("--quiet", quiet, "no progress line");
  app.add_flag("--perception-report", perception_report,
               "audit every step's costmap against the simulator's ground truth: the true obstacle cells near "
               "the robot shown as obstacle, unknown or free, by whether the camera had them in view for 3 "
               "frames, and the same for each collision (docs/results.md)");
  app.add_flag("--oracle-agreement", oracle_agreement,
               "ask the oracle (the ground-truth planner, with any oracle. keys of --set) for its action at every "
               "step beside the policy, which still drives, and report how often the two agree, by the robot's "
               "clearance");
  app.add_flag("--strict", strict, "refuse a scenario file whose goal no path reaches (default: a warning)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (comm.rank() != 0) return e.get_exit_code();  // rank 0 prints it
    return app.exit(e);
  }
  const bool rank0 = comm.rank() == 0;
  if (!rank0) quiet = true;

  try {
    // The user's files: no output may be one of them, and every output is checked before the
    // episodes run.
    {
      std::vector<core::NamedPath> inputs{{"--model", model_path}, {"--config", config_path},
                                          {"--dwa-config", dwa_config_path}};
      inputs.push_back({"--controller", controller_name});  // a file, when it names one
      for (const auto& s : scenarios) inputs.push_back({"--scenario", s});
      for (const auto& [flag, path] : {std::pair<const char*, const std::string&>{"--json", json_path},
                                       {"--failures", failures_path}}) {
        if (path.empty()) continue;
        core::refuseInputAsOutput({flag, path}, inputs);
        core::checkWritable({flag, path});
      }
      if (!json_path.empty() && !failures_path.empty() && core::isWithin(json_path, failures_path) &&
          core::isWithin(failures_path, json_path))
        throw nav::Error("--json and --failures name the same file '" + json_path + "'");
    }
    // The controller's and the environment's overrides.
    std::vector<std::string> controller_sets;
    YAML::Node env_sets(YAML::NodeType::Map), oracle_sets(YAML::NodeType::Map);
    for (const auto& a : assignments) {
      const bool env_key = a.rfind("env.", 0) == 0, oracle_key = a.rfind("oracle.", 0) == 0;
      if (env_key || oracle_key) {
        const std::string prefix = env_key ? "env." : "oracle.";
        const std::size_t eq = a.find('=');
        if (eq == std::string::npos) throw nav::Error("--set '" + a + "': expected " + prefix + "key=value");
        if (oracle_key && policy_name != "oracle" && !oracle_agreement)
          throw nav::Error("--set " + a + ": oracle keys need --policy oracle or --oracle-agreement");
        try {
          core::keys::assign(env_key ? env_sets : oracle_sets, a.substr(prefix.size(), eq - prefix.size()),
                             a.substr(eq + 1));
        } catch (const core::keys::KeyError& e) {
          throw nav::Error("--set " + a + ": " + e.what());
        }
      } else {
        controller_sets.push_back(a);
      }
    }

    std::unique_ptr<nav::Policy> policy;
    std::optional<nav::ModelInfo> info;
    if (!dwa_config_path.empty() && policy_name == "model" && controller_name == "none")
      throw nav::Error("--dwa-config needs --policy dwa or a controller with the DWA recovery");
    const nav::DwaConfig dwa = dwa_config_path.empty() ? nav::DwaConfig{} : nav::DwaConfig::load(dwa_config_path);
    if (policy_name == "greedy" || policy_name == "dwa" || policy_name == "oracle") {
      if (!model_path.empty()) throw nav::Error("--model and --policy " + policy_name + " exclude each other");
    } else {
      if (model_path.empty()) throw nav::Error("give --model FILE (or --policy greedy)");
      auto model = std::make_unique<nav::ModelPolicy>(nav::ModelPolicy::load(model_path));
      info = model->info();
      policy = std::move(model);
    }

    // The environment: --config's (or the model's sensing over the defaults), then --set env.*.
    YAML::Node env_node;
    std::string base_dir = ".";
    if (!config_path.empty()) {
      if (!fs::exists(config_path)) throw nav::Error(config_path + ": no such file");
      if (fs::is_directory(config_path)) throw nav::Error(config_path + ": is a directory, not an environment file");
      YAML::Node root;
      try {
        root = core::loadYamlFile(config_path);
      } catch (const YAML::Exception& e) {
        throw nav::Error(config_path + ": " + e.what());
      }
      env_node = root["env"] ? root["env"] : root;
      base_dir = fs::path(config_path).parent_path().string();
      if (base_dir.empty()) base_dir = ".";
    } else if (info) {
      // A model is evaluated with the sensing it records (the 2D slice, the outlier filter).
      env_node = YAML::Load(nav::sensingYaml(*info));
    }
    sim::EnvConfig base;
    try {
      base = sim::EnvConfig::fromYaml(core::keys::merge(env_node, env_sets), base_dir);
    } catch (const std::exception& e) {
      throw nav::Error((config_path.empty() ? std::string("environment") : config_path) + ": " + e.what());
    }

    // The controller: a preset, a file or the model's, then --set.
    nav::ControllerConfig controller;
    if (controller_name == "model") {
      if (info) controller = info->controller;
    } else {
      controller = nav::ControllerConfig::load(controller_name);
    }
    for (const auto& a : controller_sets) controller.set(a);
    if (controller.shield.enabled && policy_name != "model") throw nav::Error("controller shield.enabled needs --policy model");
    if (!policy) {
      if (policy_name == "greedy") policy = std::make_unique<nav::GreedyGoalPolicy>();
      else if (policy_name == "oracle") policy = std::make_unique<nav::OraclePolicy>(nav::OracleConfig::fromYaml(oracle_sets));
      else policy = std::make_unique<nav::DwaPolicy>(dwa, base.costmap);
    }
    if (policy_name == "oracle" && controller.any())
      throw nav::Error("--policy oracle drives alone: give --controller none");
    policy = nav::buildStack(std::move(policy), controller, base, dwa);
    const nav::ModelPolicy* model_policy = nullptr;
    {
      // The model inside the stack (for the compatibility check).
      const nav::Policy* p = policy.get();
      while (p && !model_policy) {
        model_policy = dynamic_cast<const nav::ModelPolicy*>(p);
        if (const auto* s = dynamic_cast<const nav::ScanPolicy*>(p)) p = &s->inner();
        else if (const auto* w = dynamic_cast<const nav::WaypointPolicy*>(p)) p = &w->inner();
        else if (const auto* r = dynamic_cast<const nav::RecoveryPolicy*>(p)) p = &r->primary();
        else break;
      }
    }
    const nav::WaypointConfig& waypoint_config = controller.planner;
    const nav::TrackerConfig& tracker_config = controller.tracker;
    const nav::RecoveryConfig& recovery_config = controller.recovery;
    const nav::ScanConfig& scan_config = controller.scan;
    const nav::ShieldConfig& shield_config = controller.shield;
    const bool waypoints = waypoint_config.enabled;
    const bool shield = shield_config.enabled;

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
            if (level > t.env.scenario.random.finalLevel())
              throw nav::Error("--level " + std::to_string(level) + ": the random family's levels are 0 to " +
                               std::to_string(t.env.scenario.random.finalLevel()));
            t.env.scenario.level = level >= 0 ? level : t.env.scenario.random.finalLevel();
          }
        } else {
          t.env.scenario.fixed = sim::loadScenario(name);
          t.label = fs::path(name).stem().string();
          // A goal that no path reaches makes every episode a timeout: said before they run.
          if (!sim::isSolvable(*t.env.scenario.fixed, t.env.robot.body, 0.05, 0.05, t.env.reward.goal_tolerance_m)) {
            const std::string what = name + ": no collision-free path from the start to the goal for the robot's body";
            if (strict) throw nav::Error(what + " (--strict)");
            if (rank0) std::fprintf(stderr, "drqn-eval: warning: %s; its episodes can only time out or collide\n", what.c_str());
          }
        }
        t.env.validate();
        if (model_policy) model_policy->checkCompatible(t.env);
        targets.push_back(std::move(t));
      }
    }
    if (!traj_dir.empty() && rank0) fs::create_directories(traj_dir);

    std::vector<nav::Metrics> all;
    std::vector<std::string> collision_lines, fallback_lines, scan_lines, speed_lines, perception_lines,
        agreement_lines;
    std::string failures_csv = "scenario,seed,outcome,steps,obstacle,type,elevated,costmap,driver,fallback_steps,tracker_steps,goal_distance_m\n";
    const bool tty = !quiet && ::isatty(2);
    for (const auto& t : targets) {
      nav::EvalOptions opt;
      opt.episodes = episodes;
      opt.first_seed = seed;
      opt.threads = threads;
      opt.perception_report = perception_report;
      if (oracle_agreement) opt.oracle_agreement = nav::OracleConfig::fromYaml(oracle_sets);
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
      const auto results = nav::distributed::runEpisodesSharded(comm, t.env, *policy, opt);
      if (!rank0) continue;  // its episodes went to rank 0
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
        const nav::Driver last = r.drivers.empty() ? nav::Driver::Policy : r.drivers.back();
        failures_csv += std::string(",") + nav::toString(last) + "," +
                        std::to_string(r.fallbackSteps() - r.trackerSteps()) + "," + std::to_string(r.trackerSteps()) +
                        "," + goalDistance(r) + "\n";
      }
      if (recovery_config.enabled || tracker_config.enabled || scan_config.enabled) {
        // Steps and mean commanded forward speed by who drove (nav::Driver: policy, recovery
        // fallback, tracker, scan); the shares of all steps follow from them.
        double speed[4] = {0, 0, 0, 0};
        long count[4] = {0, 0, 0, 0};
        for (const auto& r : results) {
          for (std::size_t k = 0; k < r.actions.size() && k < r.drivers.size(); ++k) {
            const int who = static_cast<int>(r.drivers[k]);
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
      if (perception_report) {
        nav::PerceptionReport report;
        for (const auto& r : results) report.add(r.perception);
        perception_lines.push_back(nav::perceptionReportText(t.label, report));
      }
      if (oracle_agreement) {
        nav::OracleAgreement agreement;
        for (const auto& r : results) agreement.add(r.agreement);
        agreement_lines.push_back(nav::oracleAgreementText(t.label, agreement));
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
            for (nav::Driver d : r.drivers)  // not the scan's turns
              view.highlight_steps.push_back(d == nav::Driver::Fallback || d == nav::Driver::Tracker);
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
    if (!rank0) return 0;
    const std::string policy_text = policy_name == "greedy" ? "greedy (straight to the goal)"
                                    : policy_name == "oracle" ? "oracle (the ground-truth planner)"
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
              << "controller: " << (controller_name == "model" ? (controller.any() ? "the model's (its metadata)" : "none (the model's)") : controller_name)
              << (assignments.empty() ? "" : ", with --set") << "\n"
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
    if (!perception_lines.empty()) {
      std::cout << "the costmap against the ground truth (cell-steps within 0.5 m of the robot; collisions by the "
                   "strongest state under the robot):\n";
      for (const auto& l : perception_lines) std::cout << l;
    }
    if (!agreement_lines.empty()) {
      std::cout << "the policy's action against the oracle's at the same state (by the robot's clearance):\n";
      for (const auto& l : agreement_lines) std::cout << "  " << l << "\n";
    }
    if (!failures_path.empty()) core::writeFileAtomically<nav::Error>(failures_path, failures_csv);
    if (!json_path.empty()) core::writeFileAtomically<nav::Error>(json_path, nav::metricsJson(all));
  } catch (const std::exception& e) {
    if (comm.distributed()) {  // the other ranks would wait for this one for ever
      std::fprintf(stderr, "drqn-eval (%s): %s\n", comm.name().c_str(), e.what());
      std::fflush(stderr);
      comm.abort(1);
    }
    std::fprintf(stderr, "drqn-eval: %s\n", e.what());
    return 1;
  }
  return 0;
}

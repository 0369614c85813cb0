/// @file env.cpp  The Gymnasium-like environment.
#include "drqn/sim/env.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstring>
#include <set>

namespace drqn::sim {

namespace {
void checkKeys(const YAML::Node& node, const std::string& where, const std::set<std::string>& allowed) {
  if (!node.IsMap()) throw Error(where + ": expected a map (line " + std::to_string(node.Mark().line + 1) + ")");
  for (const auto& kv : node) {
    const std::string k = kv.first.Scalar();
    if (!allowed.count(k)) {
      throw Error(where + ": unknown key '" + k + "' (line " + std::to_string(kv.first.Mark().line + 1) + ")");
    }
  }
}
template <typename T>
T read(const YAML::Node& node, const std::string& field) {
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw Error(field + ": bad value '" + (node.IsScalar() ? node.Scalar() : std::string("?")) + "' (line " +
                std::to_string(node.Mark().line + 1) + ")");
  }
}
void finitePositive(double v, const std::string& field) {
  if (!(std::isfinite(v) && v > 0.0)) throw Error(field + ": must be finite and > 0 (value " + std::to_string(v) + ")");
}
void finiteValue(double v, const std::string& field) {
  if (!std::isfinite(v)) throw Error(field + ": not finite");
}
}  // namespace

void RewardConfig::validate() const {
  finiteValue(goal_reward, "reward.goal");
  finitePositive(goal_tolerance_m, "reward.goal_tolerance");
  finiteValue(progress_gain, "reward.progress_gain");
  finiteValue(collision_reward, "reward.collision");
  finiteValue(safety_gain, "reward.safety_gain");
  if (!(safety_active_below_m > 0.0)) throw Error("reward.safety_below: must be > 0 (inf = always)");
  finiteValue(step_reward, "reward.step");
}

RewardConfig RewardConfig::fromYaml(const YAML::Node& n) {
  RewardConfig r;
  if (!n || n.IsNull()) return r;
  checkKeys(n, "reward", {"goal", "goal_tolerance", "progress_gain", "collision", "safety_gain", "safety_below", "step"});
  if (n["goal"]) r.goal_reward = read<double>(n["goal"], "reward.goal");
  if (n["goal_tolerance"]) r.goal_tolerance_m = read<double>(n["goal_tolerance"], "reward.goal_tolerance");
  if (n["progress_gain"]) r.progress_gain = read<double>(n["progress_gain"], "reward.progress_gain");
  if (n["collision"]) r.collision_reward = read<double>(n["collision"], "reward.collision");
  if (n["safety_gain"]) r.safety_gain = read<double>(n["safety_gain"], "reward.safety_gain");
  if (n["safety_below"]) r.safety_active_below_m = read<double>(n["safety_below"], "reward.safety_below");
  if (n["step"]) r.step_reward = read<double>(n["step"], "reward.step");
  r.validate();
  return r;
}

void EnvConfig::validate() const {
  finitePositive(robot.body.radius_m, "robot.radius");
  finitePositive(robot.body.height_m, "robot.height");
  finitePositive(robot.period_s, "robot.period");
  try {
    camera.validate();
    pipeline.validate();
    costmap.validate();
  } catch (const std::exception& e) {
    throw Error(std::string("env config: ") + e.what());
  }
  noise.validate();
  reward.validate();
  if (max_steps < 1) throw Error("max_steps: must be >= 1 (value " + std::to_string(max_steps) + ")");
  if (frame_stack < 1) throw Error("frame_stack: must be >= 1 (value " + std::to_string(frame_stack) + ")");
  if (collision_substeps < 1) throw Error("collision_substeps: must be >= 1");
  if (pipeline.threads != 1) throw Error("pipeline.threads: must be 1 inside an environment (parallelism is per env)");
  if (std::abs(costmap.robot_radius_m - robot.body.radius_m) > 1e-9) {
    throw Error("costmap.robot_radius " + std::to_string(costmap.robot_radius_m) + " differs from robot.radius " +
                std::to_string(robot.body.radius_m));
  }
  if (std::abs(static_cast<double>(pipeline.max_height_m) - robot.body.height_m) > 1e-6) {
    throw Error("pipeline.max_height " + std::to_string(pipeline.max_height_m) + " differs from robot.height " +
                std::to_string(robot.body.height_m));
  }
  if (scenario.level < 0) throw Error("scenario.level: negative");
}

EnvConfig EnvConfig::fromYaml(const YAML::Node& n, const std::string& base_dir) {
  EnvConfig c;
  if (!n || n.IsNull()) return c;
  checkKeys(n, "env", {"robot", "camera", "noise", "pipeline", "costmap", "reward", "max_steps", "frame_stack",
                       "collision_substeps", "scenario"});
  if (const YAML::Node r = n["robot"]) {
    checkKeys(r, "robot", {"radius", "height", "period"});
    if (r["radius"]) c.robot.body.radius_m = read<double>(r["radius"], "robot.radius");
    if (r["height"]) c.robot.body.height_m = read<double>(r["height"], "robot.height");
    if (r["period"]) c.robot.period_s = read<double>(r["period"], "robot.period");
  }
  try {
    if (n["camera"]) c.camera = pointcloud::DepthCamera::fromYaml(n["camera"], c.camera);
    if (n["pipeline"]) c.pipeline = pointcloud::PipelineConfig::fromYaml(n["pipeline"], c.pipeline);
    if (n["costmap"]) c.costmap = costmap::CostmapConfig::fromYaml(n["costmap"]);
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(std::string("env config: ") + e.what());
  }
  if (n["noise"]) c.noise = NoiseConfig::fromYaml(n["noise"]);
  if (n["reward"]) c.reward = RewardConfig::fromYaml(n["reward"]);
  if (n["max_steps"]) c.max_steps = read<int>(n["max_steps"], "max_steps");
  if (n["frame_stack"]) c.frame_stack = read<int>(n["frame_stack"], "frame_stack");
  if (n["collision_substeps"]) c.collision_substeps = read<int>(n["collision_substeps"], "collision_substeps");
  if (const YAML::Node s = n["scenario"]) {
    checkKeys(s, "scenario", {"family", "level", "file", "random"});
    if (s["family"]) c.scenario.family = parseFamily(read<std::string>(s["family"], "scenario.family"));
    if (s["level"]) c.scenario.level = read<int>(s["level"], "scenario.level");
    if (s["random"]) c.scenario.random = RandomScenarioConfig::fromYaml(s["random"]);
    if (s["file"]) {
      std::string path = read<std::string>(s["file"], "scenario.file");
      if (!path.empty() && path[0] != '/') path = base_dir + "/" + path;
      c.scenario.fixed = loadScenario(path);
    }
  }
  c.validate();
  return c;
}

Env::Env(const EnvConfig& config)
    : config_((config.validate(), config)),
      camera_(config.camera, config.noise),
      perception_(config.camera, config.pipeline, config.costmap, config.frame_stack) {}

Env::~Env() = default;
Env::Env(Env&&) noexcept = default;
Env& Env::operator=(Env&&) noexcept = default;

void Env::setLevel(int level) {
  if (level < 0) throw Error("setLevel: negative level " + std::to_string(level));
  config_.scenario.level = level;
}

const Scenario& Env::scenario() const {
  if (!scenario_) throw Error("env: reset() was never called");
  return *scenario_;
}
const World& Env::world() const {
  if (!world_) throw Error("env: reset() was never called");
  return *world_;
}
const costmap::LocalCostmap& Env::costmap() const { return perception_.costmap(); }

Observation Env::reset(std::uint64_t seed) {
  if (config_.scenario.fixed) return reset(*config_.scenario.fixed, seed);
  return reset(generate(config_.scenario.family, seed, config_.scenario.level, config_.scenario.random), seed);
}

Observation Env::reset(const Scenario& scenario, std::uint64_t seed) {
  validate(scenario, config_.robot.body);
  scenario_ = scenario;
  world_ = std::make_unique<World>(scenario);
  noise_rng_.reseed(mixSeed(seed ^ 0x4E4F495345ull));
  pose_ = scenario.startPose();
  velocity_ = {};
  steps_ = 0;
  time_s_ = 0.0;
  world_->setTime(0.0);
  prev_goal_distance_ = std::hypot(scenario.goal_x_m - pose_.x_m, scenario.goal_y_m - pose_.y_m);
  prev_clearance_ = world_->clearance(pose_, config_.robot.body);
  perception_.reset();
  done_ = false;
  sense();
  return observation();
}

void Env::sense() {
  camera_.render(*world_, pose_, noise_rng_, depth_m_);
  RaycastCamera::toMillimetres(depth_m_, depth_mm_);
  pointcloud::depthToCloud(depth_mm_, config_.camera, cloud_cam_);
  perception_.update(cloud_cam_, pose_, time_s_);
}

Observation Env::observation() const {
  if (!scenario_ || !perception_.hasFrames()) return {};
  return perception_.observation(pose_, scenario_->goal_x_m, scenario_->goal_y_m, velocity_);
}

StepResult Env::step(int action) {
  if (!world_) throw Error("env: step() before reset()");
  if (done_) throw Error("env: step() after the episode ended; call reset()");
  const Velocity vel = actionVelocity(action);
  const RobotBody& body = config_.robot.body;
  const double dt = config_.robot.period_s;
  const Pose2D start = pose_;
  bool collision = false;
  const int S = config_.collision_substeps;
  for (int k = 1; k <= S; ++k) {
    const double tk = dt * k / S;
    pose_ = integrateUnicycle(start, vel, tk);
    world_->setTime(time_s_ + tk);
    if (world_->collides(pose_, body)) {
      collision = true;
      break;
    }
  }
  time_s_ += dt;
  if (!collision) world_->setTime(time_s_);
  velocity_ = vel;
  ++steps_;

  StepResult r;
  StepInfo& info = r.info;
  const RewardConfig& rc = config_.reward;
  info.step = steps_;
  info.pose = pose_;
  info.velocity = vel;
  info.collision = collision;
  info.goal_distance_m = std::hypot(scenario_->goal_x_m - pose_.x_m, scenario_->goal_y_m - pose_.y_m);
  info.clearance_m = world_->clearance(pose_, body);
  info.success = !collision && info.goal_distance_m < rc.goal_tolerance_m;
  info.terms.goal = info.success ? rc.goal_reward : rc.progress_gain * (prev_goal_distance_ - info.goal_distance_m);
  info.terms.collision = collision ? rc.collision_reward : 0.0;
  info.terms.safety = info.clearance_m < rc.safety_active_below_m
                          ? -rc.safety_gain * (prev_clearance_ - info.clearance_m)
                          : 0.0;
  info.terms.step = rc.step_reward;
  r.reward = info.terms.total();
  r.terminated = collision || info.success;
  r.truncated = !r.terminated && steps_ >= config_.max_steps;
  info.timeout = r.truncated;
  done_ = r.terminated || r.truncated;
  prev_goal_distance_ = info.goal_distance_m;
  prev_clearance_ = info.clearance_m;
  sense();
  r.observation = observation();
  return r;
}

}  // namespace drqn::sim

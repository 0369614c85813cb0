#include "drqn/nav/control/dwa.hpp"
#include "drqn/core/math.hpp"

#include "drqn/perception/robot.hpp"
#include "drqn/core/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>

namespace drqn::nav {
namespace {

using core::kPi;
constexpr double kMaxSpeed = 0.6;  // the largest linear velocity of the action table

[[noreturn]] void bad(const std::string& field, double value, const std::string& why) {
  throw Error("dwa." + field + ": " + why + " (value " + std::to_string(value) + ")");
}

// Distance from a point to the axis-aligned square of side `side` centred at (cx, cy).
inline double squareDistance(double px, double py, double cx, double cy, double half_side) {
  const double dx = std::max(std::fabs(px - cx) - half_side, 0.0);
  const double dy = std::max(std::fabs(py - cy) - half_side, 0.0);
  return std::sqrt(dx * dx + dy * dy);
}

}  // namespace

void DwaConfig::validate() const {
  auto positive = [](double v, const char* field) {
    if (!(std::isfinite(v) && v > 0)) bad(field, v, "must be finite and > 0");
  };
  auto nonNegative = [](double v, const char* field) {
    if (!(std::isfinite(v) && v >= 0)) bad(field, v, "must be finite and >= 0");
  };
  positive(horizon_s, "horizon");
  positive(sim_step_s, "sim_step");
  if (sim_step_s > horizon_s) bad("sim_step", sim_step_s, "must not exceed the horizon");
  if (horizon_s / sim_step_s > 10000) bad("sim_step", sim_step_s, "gives more than 10000 samples per rollout");
  nonNegative(robot_radius_m, "robot_radius");
  nonNegative(safety_margin_m, "safety_margin");
  positive(free_path_cap_m, "free_path_cap");
  nonNegative(heading_weight, "heading_weight");
  nonNegative(clearance_weight, "clearance_weight");
  nonNegative(velocity_weight, "velocity_weight");
  if (heading_weight + clearance_weight + velocity_weight <= 0) {
    bad("heading_weight", heading_weight, "the three weights must not all be 0");
  }
  positive(linear_accel, "linear_accel");
  positive(angular_accel, "angular_accel");
  positive(period_s, "period");
  positive(goal_tolerance_m, "goal_tolerance");
  nonNegative(unknown_free_radius_m, "unknown_free_radius");
}

DwaConfig DwaConfig::fromYaml(const YAML::Node& node) {
  DwaConfig c;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) throw Error("dwa: expected a map (line " + std::to_string(node.Mark().line + 1) + ")");
  const std::set<std::string> numbers = {"horizon",          "sim_step",         "robot_radius", "safety_margin",
                                         "free_path_cap",    "heading_weight",   "clearance_weight",
                                         "velocity_weight",  "linear_accel",     "angular_accel", "unknown_free_radius",
                                         "period",           "goal_tolerance"};
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    const std::string where = " (line " + std::to_string(v.Mark().line + 1) + ")";
    if (key == "recovery_rotation") {
      try {
        c.recovery_rotation = v.as<bool>();
      } catch (const YAML::Exception&) {
        throw Error("dwa." + key + ": not a boolean '" + v.as<std::string>("?") + "'" + where);
      }
      continue;
    }
    if (key == "unknown") {
      const std::string u = v.as<std::string>("?");
      if (u == "free") c.unknown = DwaConfig::Unknown::Free;
      else if (u == "clearance") c.unknown = DwaConfig::Unknown::Clearance;
      else if (u == "obstacle") c.unknown = DwaConfig::Unknown::Obstacle;
      else throw Error("dwa.unknown: '" + u + "' is not free, clearance or obstacle" + where);
      continue;
    }
    if (!numbers.count(key)) throw Error("dwa." + key + ": unknown key" + where);
    double x = 0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      throw Error("dwa." + key + ": not a number '" + v.as<std::string>("?") + "'" + where);
    }
    if (key == "horizon") c.horizon_s = x;
    else if (key == "sim_step") c.sim_step_s = x;
    else if (key == "robot_radius") c.robot_radius_m = x;
    else if (key == "safety_margin") c.safety_margin_m = x;
    else if (key == "free_path_cap") c.free_path_cap_m = x;
    else if (key == "heading_weight") c.heading_weight = x;
    else if (key == "clearance_weight") c.clearance_weight = x;
    else if (key == "velocity_weight") c.velocity_weight = x;
    else if (key == "linear_accel") c.linear_accel = x;
    else if (key == "angular_accel") c.angular_accel = x;
    else if (key == "period") c.period_s = x;
    else if (key == "unknown_free_radius") c.unknown_free_radius_m = x;
    else c.goal_tolerance_m = x;
  }
  c.validate();
  return c;
}

DwaConfig DwaConfig::load(const std::string& path) {
  if (!std::filesystem::exists(path)) throw Error(path + ": no such file");
  try {
    const YAML::Node root = core::loadYamlFile(path);
    return fromYaml(root && root.IsMap() && root["dwa"] ? root["dwa"] : root);
  } catch (const YAML::Exception& e) {
    throw Error(path + ": " + e.what());
  } catch (const Error& e) {
    throw Error(path + ": " + e.what());
  }
}

DwaPolicy::DwaPolicy(const DwaConfig& config, const costmap::CostmapConfig& map) : config_(config) {
  config_.validate();
  try {
    map.validate();
  } catch (const std::exception& e) {
    throw Error(std::string("dwa: ") + e.what());
  }
  cells_ = map.cells();
  resolution_m_ = map.resolution_m;
  candidates_.resize(perception::kNumActions);
}

void DwaPolicy::reset() { recovery_dir_ = 0; }

int DwaPolicy::act(const perception::Observation& observation) {
  const std::size_t hw = static_cast<std::size_t>(cells_) * static_cast<std::size_t>(cells_);
  if (observation.maps.size() < hw || observation.maps.size() % hw != 0) {
    throw Error("dwa: observation holds " + std::to_string(observation.maps.size()) +
                " map bytes, not a stack of " + std::to_string(cells_) + "x" + std::to_string(cells_) +
                " costmaps");
  }
  return plan(observation.maps.data() + (observation.maps.size() - hw), observation.state);
}

int DwaPolicy::plan(const std::uint8_t* map, const std::array<float, 4>& state) {
  for (int i = 0; i < 4; ++i) {
    if (!std::isfinite(state[static_cast<std::size_t>(i)])) {
      throw Error("dwa: state value " + std::to_string(i) + " is not finite");
    }
  }
  const DwaConfig& c = config_;
  const double res = resolution_m_, h = 0.5 * res, half = 0.5 * cells_ * res;
  const double goal_x = state[0] * std::cos(state[1]), goal_y = state[0] * std::sin(state[1]);
  const double v_now = state[2], w_now = state[3];

  // Cell centres (robot frame): the cells that block (obstacles, and UNKNOWN in `obstacle`
  // mode) and the UNKNOWN ones that only shorten the free path (`clearance` mode).
  obstacles_.clear();
  unknown_.clear();
  const double free_r2 = c.unknown_free_radius_m * c.unknown_free_radius_m;
  for (int r = 0; r < cells_; ++r) {
    const double x = half - res * (r + 0.5);
    for (int col = 0; col < cells_; ++col) {
      const std::uint8_t v = map[static_cast<std::size_t>(r) * cells_ + col];
      const double y = half - res * (col + 0.5);
      if (v == costmap::OBSTACLE) {
        obstacles_.push_back({x, y});
      } else if (v == costmap::UNKNOWN && c.unknown != DwaConfig::Unknown::Free) {
        const bool blocks = c.unknown == DwaConfig::Unknown::Obstacle && x * x + y * y >= free_r2;
        (blocks ? obstacles_ : unknown_).push_back({x, y});
      }
    }
  }
  auto nearestOf = [h](const std::vector<std::array<double, 2>>& cells, double px, double py) {
    double d = std::numeric_limits<double>::infinity();
    for (const auto& cell : cells) d = std::min(d, squareDistance(px, py, cell[0], cell[1], h));
    return d;
  };
  const double d0 = nearestOf(obstacles_, 0.0, 0.0), d0_unknown = nearestOf(unknown_, 0.0, 0.0);
  const double threshold = c.robot_radius_m + c.safety_margin_m;
  const int samples = std::max(1, static_cast<int>(std::ceil(c.horizon_s / c.sim_step_s - 1e-9)));
  const double dt = c.horizon_s / samples;
  constexpr double kPathStep = 0.02;  // m, sampling of the free-path search along the curve

  for (int a = 0; a < perception::kNumActions; ++a) {
    const perception::Velocity vel = perception::actionVelocity(a);
    DwaCandidate& cand = candidates_[static_cast<std::size_t>(a)];
    cand = DwaCandidate{};
    cand.action = a;
    cand.v_mps = vel.v_mps;
    cand.w_radps = vel.w_radps;
    // (the state arrives as float: 0.6f is 0.6 + 2.4e-8)
    cand.in_window = std::fabs(vel.v_mps - v_now) <= c.linear_accel * c.period_s + 1e-6 &&
                     std::fabs(vel.w_radps - w_now) <= c.angular_accel * c.period_s + 1e-6;
    cand.velocity = vel.v_mps / kMaxSpeed;
    core::Pose2D end;
    bool collided = false;
    if (vel.v_mps <= 0) {  // turning in place: the footprint does not move
      cand.min_distance_m = d0;
      end = perception::integrateUnicycle({}, vel, c.horizon_s);
    } else {
      // Samples nearer than `limit` collide. Already nearer than the threshold (memory cells just
      // beside the robot), a command may not come nearer than now; never nearer than the radius
      // plus half the distance between two samples, so that no point between samples touches.
      const double spacing = std::max(vel.v_mps * dt, kPathStep);
      auto limitFor = [&](double now) {
        return std::max(std::min(threshold, now), c.robot_radius_m + 0.5 * spacing + 1e-9);
      };
      const double limit = limitFor(d0), limit_unknown = limitFor(d0_unknown);
      // The cells within reach of the curve: a band of half-width limit + the cell's half
      // diagonal around the straight line or the circle the command drives along.
      const bool straight = std::fabs(vel.w_radps) < 1e-12;
      const double radius = straight ? 0.0 : vel.v_mps / std::fabs(vel.w_radps);
      const double cy = straight ? 0.0 : std::copysign(radius, vel.w_radps);
      auto gather = [&](const std::vector<std::array<double, 2>>& cells, double lim,
                        std::vector<std::array<double, 2>>& out) {
        const double band = lim + h * std::sqrt(2.0) + 1e-9;
        out.clear();
        for (const auto& cell : cells) {
          const bool keep = straight ? std::fabs(cell[1]) < band && cell[0] > -band
                                     : std::fabs(std::hypot(cell[0], cell[1] - cy) - radius) < band;
          if (keep) out.push_back(cell);
        }
      };
      gather(obstacles_, limit, near_);
      gather(unknown_, limit_unknown, near_unknown_);
      // The rollout over the horizon: admissibility, heading, goal.
      cand.min_distance_m = std::numeric_limits<double>::infinity();
      for (int k = 1; k <= samples; ++k) {
        const core::Pose2D p = perception::integrateUnicycle({}, vel, k * dt);
        const double d = nearestOf(near_, p.x_m, p.y_m);
        cand.min_distance_m = std::min(cand.min_distance_m, d);
        if (d < limit) {
          collided = true;
          break;
        }
        end = p;
        if (std::hypot(goal_x - p.x_m, goal_y - p.y_m) < c.goal_tolerance_m) cand.reaches_goal = true;
      }
      // Fox's dist: free arc length along the curve (one full circle at most), capped.
      const double length = straight ? c.free_path_cap_m : std::min(c.free_path_cap_m, 2.0 * kPi * radius);
      const int steps = static_cast<int>(std::ceil(length / kPathStep));
      cand.free_path_m = c.free_path_cap_m;
      for (int k = 1; k <= steps; ++k) {
        const core::Pose2D p = perception::integrateUnicycle({}, vel, std::min(length, k * kPathStep) / vel.v_mps);
        if (nearestOf(near_, p.x_m, p.y_m) < limit || nearestOf(near_unknown_, p.x_m, p.y_m) < limit_unknown) {
          cand.free_path_m = (k - 1) * kPathStep;
          break;
        }
      }
    }
    cand.admissible = cand.in_window && !collided;
    cand.clearance = std::min(cand.free_path_m, c.free_path_cap_m) / c.free_path_cap_m;
    if (cand.reaches_goal) {
      cand.heading = 1.0;
    } else {
      const double to_goal = std::atan2(goal_y - end.y_m, goal_x - end.x_m);
      cand.heading = 1.0 - std::fabs(core::wrapAngle(to_goal - end.yaw_rad)) / kPi;
    }
    cand.score = c.heading_weight * cand.heading + c.clearance_weight * cand.clearance +
                 c.velocity_weight * cand.velocity;
  }

  auto best = [&](auto&& eligible) {
    int pick = -1;
    for (int a = 0; a < perception::kNumActions; ++a) {
      const DwaCandidate& cand = candidates_[static_cast<std::size_t>(a)];
      if (!eligible(cand)) continue;
      if (pick < 0 || cand.score > candidates_[static_cast<std::size_t>(pick)].score) pick = a;
    }
    return pick;
  };
  const int forward = best([](const DwaCandidate& k) { return k.admissible && k.v_mps > 0; });
  if (forward >= 0) {
    // While the robot can move on it does: turning in place is the recovery behaviour only
    // (choosing it here lets the heading term undo each recovery turn, an endless wobble).
    recovery_dir_ = 0;
    return forward;
  }
  if (c.recovery_rotation) {
    if (recovery_dir_ == 0) {
      // Toward the goal when it is clearly to one side, else toward the nearest opening: the
      // smaller in-place rotation after which driving straight on at full speed for the
      // horizon would be collision-free.
      constexpr double kSide = 20.0 * kPi / 180.0;
      if (std::fabs(state[1]) > kSide) {
        recovery_dir_ = state[1] > 0 ? 1 : -1;
      } else {
        // (1e-9: mirror-image maps must give mirror-image answers despite rounding)
        const double length = kMaxSpeed * c.horizon_s, limit = std::min(threshold, d0) - 1e-9;
        auto clearAt = [&](double theta) {
          const double ux = std::cos(theta), uy = std::sin(theta);
          for (double s_m = kPathStep; s_m <= length + 1e-9; s_m += kPathStep) {
            if (nearestOf(obstacles_, s_m * ux, s_m * uy) < limit) return false;
          }
          return true;
        };
        recovery_dir_ = state[1] >= 0 ? 1 : -1;
        for (int k = 1; k <= 36; ++k) {  // 5° steps up to 180°
          const double theta = k * kPi / 36.0;
          const bool left = clearAt(theta), right = clearAt(-theta);
          if (left != right) {
            recovery_dir_ = left ? 1 : -1;
            break;
          }
          if (left) break;  // both open at the same angle: the goal's side
        }
      }
    }
    // Turn in place as fast as the window allows in the recovery direction.
    int pick = -1;
    for (int a = 0; a < 7; ++a) {  // v = 0
      const DwaCandidate& k = candidates_[static_cast<std::size_t>(a)];
      if (!k.in_window) continue;
      if (pick < 0 || recovery_dir_ * k.w_radps > recovery_dir_ * candidates_[static_cast<std::size_t>(pick)].w_radps) {
        pick = a;
      }
    }
    if (pick >= 0) return pick;
  }
  const int any = best([](const DwaCandidate& k) { return k.admissible; });
  if (any >= 0) return any;
  // Nothing admissible in the window (tight acceleration limits at speed): the slowest command
  // of the window that stays farthest from the obstacles.
  int pick = -1;
  for (int a = 0; a < perception::kNumActions; ++a) {
    const DwaCandidate& k = candidates_[static_cast<std::size_t>(a)];
    if (!k.in_window) continue;
    if (pick < 0) {
      pick = a;
      continue;
    }
    const DwaCandidate& p = candidates_[static_cast<std::size_t>(pick)];
    if (k.v_mps < p.v_mps || (k.v_mps == p.v_mps && k.min_distance_m > p.min_distance_m)) pick = a;
  }
  return pick >= 0 ? pick : 3;  // (0, 0) if the window is empty
}

}  // namespace drqn::nav

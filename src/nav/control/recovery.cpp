#include "drqn/nav/control/recovery.hpp"

#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/control/policy.hpp"

#include "drqn/core/keys.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace drqn::nav {

void RecoveryConfig::validate() const {
  auto fail = [](const char* field, double v, const char* why) {
    std::ostringstream os;
    os << "recovery config: " << field << " = " << v << " " << why;
    throw Error(os.str());
  };
  if (window_steps < 1 || window_steps > 10000) fail("window", window_steps, "must be in [1, 10000] steps");
  if (!std::isfinite(progress_m) || progress_m <= 0 || progress_m > 100) fail("progress", progress_m, "must be in (0, 100] m");
  if (fallback_steps < 1 || fallback_steps > 10000) fail("steps", fallback_steps, "must be in [1, 10000] steps");
}

RecoveryConfig RecoveryConfig::fromYaml(const YAML::Node& node) { return core::keys::readAs<Error, RecoveryConfig>(node, "recovery"); }

const char* toString(RecoveryConfig::Controller controller) {
  return controller == RecoveryConfig::Controller::Dwa ? "dwa" : "greedy";
}

std::unique_ptr<Policy> makeRecoveryController(const RecoveryConfig& config, const costmap::CostmapConfig& map,
                                               const DwaConfig& dwa) {
  if (config.controller == RecoveryConfig::Controller::Dwa) return std::make_unique<DwaPolicy>(dwa, map);
  return std::make_unique<GreedyGoalPolicy>();
}

StallMonitor::StallMonitor(const RecoveryConfig& config) : config_(config) { config_.validate(); }

void StallMonitor::reset() {
  distances_.clear();
  fallback_left_ = 0;
  recovering_ = false;
  recoveries_ = 0;
}

bool StallMonitor::step(double goal_distance_m) {
  if (fallback_left_ > 0) {
    --fallback_left_;
    return recovering_ = true;
  }
  distances_.push_back(goal_distance_m);
  const std::size_t n = static_cast<std::size_t>(config_.window_steps) + 1;  // the window's two ends
  if (distances_.size() > n) distances_.pop_front();
  if (distances_.size() == n && distances_.front() - distances_.back() < config_.progress_m) {
    distances_.clear();
    fallback_left_ = config_.fallback_steps - 1;
    ++recoveries_;
    return recovering_ = true;
  }
  return recovering_ = false;
}

RecoveryPolicy::RecoveryPolicy(std::unique_ptr<Policy> primary, std::unique_ptr<Policy> fallback,
                               const RecoveryConfig& config)
    : primary_(std::move(primary)), fallback_(std::move(fallback)), monitor_(config) {
  if (!primary_ || !fallback_) throw Error("recovery policy: no primary or no fallback policy");
}

RecoveryPolicy::RecoveryPolicy(const RecoveryPolicy& other)
    : primary_(other.primary_->clone()),
      fallback_(other.fallback_->clone()),
      monitor_(other.monitor_),
      shield_(other.shield_),
      map_cells_(other.map_cells_),
      vetoes_(other.vetoes_) {}

void RecoveryPolicy::setShield(std::optional<ActionShield> shield, const costmap::CostmapConfig& map) {
  map.validate();
  shield_ = std::move(shield);
  map_cells_ = map.cells();
}

void RecoveryPolicy::reset() {
  primary_->reset();
  fallback_->reset();
  monitor_.reset();
  vetoes_ = 0;
}

int RecoveryPolicy::act(const perception::Observation& observation) {
  const int main_action = primary_->act(observation);
  const int fallback_action = fallback_->act(observation);
  if (monitor_.step(observation.state[0])) return fallback_action;
  if (shield_ && (shield_->unsafe(newestFrame(observation, map_cells_, map_cells_).map) & (1u << main_action))) {
    ++vetoes_;
    return fallback_action;
  }
  return main_action;
}

}  // namespace drqn::nav

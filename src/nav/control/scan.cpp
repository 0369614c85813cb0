#include "drqn/nav/control/scan.hpp"
#include "drqn/core/math.hpp"

#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/robot.hpp"

#include "drqn/core/keys.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <sstream>

namespace drqn::nav {

namespace {
using core::kPi;
constexpr double kScanRate = 0.9;  // rad/s, the action table's fastest turn
}  // namespace

void ScanConfig::validate() const {
  if (!std::isfinite(turn_deg) || turn_deg < 0 || turn_deg > 720) {
    std::ostringstream os;
    os << "scan config: turn = " << turn_deg << " must be in [0, 720] degrees";
    throw Error(os.str());
  }
}

ScanConfig ScanConfig::fromYaml(const YAML::Node& node) { return core::keys::readAs<Error, ScanConfig>(node, "scan"); }

StartScan::StartScan(const ScanConfig& config, double period_s) : config_(config), period_s_(period_s) {
  config_.validate();
  if (!std::isfinite(period_s) || period_s <= 0) throw Error("scan: period must be > 0 s");
}

void StartScan::reset() {
  started_ = scanning_ = false;
  steps_ = done_ = 0;
}

int StartScan::step(double goal_bearing_rad) {
  if (!started_) {
    started_ = true;
    if (config_.enabled) {
      const double b = std::isfinite(goal_bearing_rad) ? goal_bearing_rad : 0.0;
      action_ = perception::actionIndex(0.0, b >= 0 ? kScanRate : -kScanRate);
      steps_ = static_cast<int>(std::lround((config_.turn_deg * kPi / 180.0 + std::fabs(b)) / (kScanRate * period_s_)));
    }
  }
  scanning_ = done_ < steps_;
  if (!scanning_) return -1;
  ++done_;
  return action_;
}

ScanPolicy::ScanPolicy(std::unique_ptr<Policy> inner, const ScanConfig& config, double period_s)
    : inner_(std::move(inner)), scan_(config, period_s) {
  if (!inner_) throw Error("scan policy: no inner policy");
}

ScanPolicy::ScanPolicy(const ScanPolicy& other) : inner_(other.inner_->clone()), scan_(other.scan_) {}

void ScanPolicy::reset() {
  scan_.reset();
  inner_->reset();
}

int ScanPolicy::act(const perception::Observation& observation) {
  const int a = scan_.step(observation.state[1]);
  return a >= 0 ? a : inner_->act(observation);
}

}  // namespace drqn::nav

#include "drqn/nav/control/shield.hpp"

#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/robot.hpp"

#include "drqn/core/keys.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace drqn::nav {
namespace {

// Distance from (x, y) to the axis-aligned square of half side h centred on (cx, cy).
double squareDistance(double x, double y, double cx, double cy, double h) {
  const double dx = std::max(0.0, std::abs(x - cx) - h);
  const double dy = std::max(0.0, std::abs(y - cy) - h);
  return std::hypot(dx, dy);
}

}  // namespace

void ShieldConfig::validate() const {
  auto fail = [](const char* field, double v, const char* why) {
    std::ostringstream os;
    os << "shield config: " << field << " = " << v << " " << why;
    throw Error(os.str());
  };
  if (!std::isfinite(horizon_s) || horizon_s <= 0 || horizon_s > 10) fail("horizon", horizon_s, "must be in (0, 10] s");
  if (!std::isfinite(margin_m) || margin_m < 0 || margin_m > 1) fail("margin", margin_m, "must be in [0, 1] m");
}

ShieldConfig ShieldConfig::fromYaml(const YAML::Node& node) { return core::keys::readAs<Error, ShieldConfig>(node, "shield"); }

ActionShield::ActionShield(const ShieldConfig& config, const costmap::CostmapConfig& costmap, double robot_radius_m)
    : config_(config) {
  config_.validate();
  costmap.validate();
  if (!std::isfinite(robot_radius_m) || robot_radius_m < 0) {
    throw Error("shield: robot radius " + std::to_string(robot_radius_m) + " must be finite and >= 0");
  }
  const int n = costmap.cells();
  const double res = costmap.resolution_m;
  const double half = 0.5 * res;
  const double R = robot_radius_m + config_.margin_m;
  const int hc = n / 2;
  for (int a = 0; a < perception::kNumActions; ++a) {
    const perception::Velocity vel = perception::actionVelocity(a);
    const double length = vel.v_mps * config_.horizon_s;
    if (length <= 0) continue;  // turning in place comes nearer to nothing
    const int samples = static_cast<int>(std::ceil(length / 0.01)) + 1;
    std::vector<std::pair<double, double>> path;
    path.reserve(static_cast<std::size_t>(samples));
    for (int k = 1; k < samples; ++k) {
      const double t = config_.horizon_s * k / (samples - 1);
      const core::Pose2D p = perception::integrateUnicycle(core::Pose2D{}, vel, t);
      path.emplace_back(p.x_m, p.y_m);
    }
    const double reach = R + length + res;
    for (int r = 0; r < n; ++r) {
      const double cx = (hc - r - 0.5) * res;
      if (std::abs(cx) > reach) continue;
      for (int c = 0; c < n; ++c) {
        const double cy = (hc - c - 0.5) * res;
        if (std::abs(cy) > reach) continue;
        const double d0 = squareDistance(0, 0, cx, cy, half);
        double dmin = std::numeric_limits<double>::infinity();
        for (const auto& [x, y] : path) dmin = std::min(dmin, squareDistance(x, y, cx, cy, half));
        if (dmin < R && dmin < d0 - 1e-9) cells_[static_cast<std::size_t>(a)].push_back(static_cast<std::uint32_t>(r * n + c));
      }
    }
  }
}

std::uint32_t ActionShield::unsafe(const std::uint8_t* map) const {
  std::uint32_t mask = 0;
  for (std::size_t a = 0; a < cells_.size(); ++a) {
    for (std::uint32_t k : cells_[a]) {
      if (map[k] == costmap::OBSTACLE) {
        mask |= 1u << a;
        break;
      }
    }
  }
  return mask;
}

int ActionShield::best(const float* values, std::uint32_t unsafe_mask) {
  int arg = -1;
  for (int a = 0; a < perception::kNumActions; ++a) {
    if (unsafe_mask & (1u << a)) continue;
    if (arg < 0 || values[a] > values[arg]) arg = a;
  }
  if (arg >= 0) return arg;
  arg = 0;  // every action vetoed (not possible with sim's table): plain argmax
  for (int a = 1; a < perception::kNumActions; ++a) {
    if (values[a] > values[arg]) arg = a;
  }
  return arg;
}

}  // namespace drqn::nav

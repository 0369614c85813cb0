/// @file oracle.cpp  OraclePolicy: a Dijkstra field on the ground-truth grid, followed by the
/// action whose held path stays clear and ends lowest.
#include "drqn/nav/train/oracle.hpp"

#include "drqn/core/keys.hpp"
#include "drqn/core/math.hpp"
#include "drqn/costmap/costmap.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

namespace drqn::nav {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
}

void OracleConfig::validate() const {
  auto positive = [](double v, const char* key) {
    if (!std::isfinite(v) || v <= 0) throw Error(std::string("oracle: ") + key + " must be > 0");
  };
  auto nonnegative = [](double v, const char* key) {
    if (!std::isfinite(v) || v < 0) throw Error(std::string("oracle: ") + key + " must be >= 0");
  };
  positive(cell_m, "cell");
  nonnegative(margin_m, "margin");
  positive(soft_m, "soft");
  nonnegative(clearance_weight, "clearance_weight");
  positive(horizon_s, "horizon");
  nonnegative(heading_weight, "heading_weight");
  nonnegative(unseen_margin_m, "unseen_margin");
  nonnegative(commit_m, "commit");
  nonnegative(margin_scale_m, "margin_scale");
}

OracleConfig OracleConfig::fromYaml(const YAML::Node& node) {
  return core::keys::readAs<Error, OracleConfig>(node, "oracle");
}

OraclePolicy::OraclePolicy(const OracleConfig& config) : config_(config) { config_.validate(); }

std::unique_ptr<Policy> OraclePolicy::clone() const {
  auto copy = std::make_unique<OraclePolicy>(config_);
  copy->env_ = env_;
  return copy;
}

void OraclePolicy::reset() {
  if (!env_) throw Error("oracle: no environment attached");
  const sim::Scenario& s = env_->scenario();
  const perception::RobotBody& body = env_->config().robot.body;
  const double cell = config_.cell_m;
  x0_ = -0.5 * s.arena.size_x_m;
  y0_ = -0.5 * s.arena.size_y_m;
  nx_ = std::max(1, static_cast<int>(std::ceil(s.arena.size_x_m / cell)));
  ny_ = std::max(1, static_cast<int>(std::ceil(s.arena.size_y_m / cell)));
  const std::size_t n = static_cast<std::size_t>(nx_) * static_cast<std::size_t>(ny_);

  // Clearance of the robot's boundary at each cell centre, beyond soft_m only as far as needed.
  const float far = static_cast<float>(config_.soft_m + cell);
  clearance_.assign(n, far);
  for (const sim::Primitive& p : env_->world().primitives()) addClearance(clearance_, p);

  // Edge cells: inside a footprint (within half a cell of it) with a neighbour outside.
  const float inside = static_cast<float>(0.5 * cell - body.radius_m);
  edge_.assign(n, 0);
  for (int j = 0; j < ny_; ++j) {
    for (int i = 0; i < nx_; ++i) {
      if (clearance_[static_cast<std::size_t>(j) * nx_ + i] > inside) continue;
      for (int m = 0; m < 4 && !edge_[static_cast<std::size_t>(j) * nx_ + i]; ++m) {
        const int ii = i + (m == 0) - (m == 1), jj = j + (m == 2) - (m == 3);
        if (ii >= 0 && jj >= 0 && ii < nx_ && jj < ny_ && clearance_[static_cast<std::size_t>(jj) * nx_ + ii] > inside)
          edge_[static_cast<std::size_t>(j) * nx_ + i] = 1;
      }
    }
  }
  unseen_.clear();
  last_label_w_ = 0.0;

  if (config_.route == OracleRoute::Seen) {
    const auto& parts = env_->world().primitives();
    shown_.assign(parts.size(), 0);
    route_clearance_.assign(n, far);
    const perception::RobotBody& robot = env_->config().robot.body;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      // walls are known from the start; parts the robot cannot touch never matter
      if (parts[k].z_min_m >= robot.height_m || parts[k].z_max_m <= 0.0) shown_[k] = 1;
      if (parts[k].obstacle >= 0) continue;
      shown_[k] = 1;
      addClearance(route_clearance_, parts[k]);
    }
    learnShown();
    buildField(route_clearance_);
  } else {
    buildField(clearance_);
  }
}

void OraclePolicy::addClearance(std::vector<float>& grid, const sim::Primitive& p) const {
  const perception::RobotBody& body = env_->config().robot.body;
  const double cell = config_.cell_m;
  if (p.z_min_m >= body.height_m || p.z_max_m <= 0.0) return;
  const double far = config_.soft_m + cell;
  const auto b = p.footprintBounds();
  const double reach = body.radius_m + far;
  const int i0 = std::max(0, static_cast<int>(std::floor((b[0] - reach - x0_) / cell)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::ceil((b[2] + reach - x0_) / cell)));
  const int j0 = std::max(0, static_cast<int>(std::floor((b[1] - reach - y0_) / cell)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::ceil((b[3] + reach - y0_) / cell)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      float& c = grid[static_cast<std::size_t>(j) * nx_ + i];
      c = std::min(c, static_cast<float>(p.footprintDistance(x0_ + (i + 0.5) * cell, y0_ + (j + 0.5) * cell) -
                                         body.radius_m));
    }
  }
}

bool OraclePolicy::learnShown() {
  const costmap::LocalCostmap& map = env_->costmap();
  if (!map.hasPose() || std::find(shown_.begin(), shown_.end(), 0) == shown_.end()) return false;
  const auto& parts = env_->world().primitives();
  const core::Pose2D at = map.pose();  // the costmap is egocentric at the pose it was sensed from
  const double c = std::cos(at.yaw_rad), s = std::sin(at.yaw_rad);
  const double res = env_->config().costmap.resolution_m;
  const int rows = map.rows(), cols = map.cols();
  const std::uint8_t* cells = map.data();
  // A part is shown when an OBSTACLE cell's centre lies within a cell of its footprint.
  bool any = false;
  for (int row = 0; row < rows; ++row) {
    for (int col = 0; col < cols; ++col) {
      if (cells[static_cast<std::size_t>(row) * cols + col] != costmap::OBSTACLE) continue;
      // The cell's centre in the robot frame (docs/design.md, "Orientation"), then the world's.
      const double fx = res * (0.5 * rows - row - 0.5), fy = res * (0.5 * cols - col - 0.5);
      const double x = at.x_m + c * fx - s * fy, y = at.y_m + s * fx + c * fy;
      for (std::size_t k = 0; k < parts.size(); ++k) {
        const sim::Primitive& p = parts[k];
        if (shown_[k]) continue;
        if (p.footprintDistance(x, y) > res) continue;
        shown_[k] = 1;
        addClearance(route_clearance_, p);
        any = true;
      }
    }
  }
  return any;
}

void OraclePolicy::buildField(const std::vector<float>& clearance) {
  const sim::Scenario& s = env_->scenario();
  const double cell = config_.cell_m;
  const std::size_t n = clearance.size();
  auto cx = [&](int i) { return x0_ + (i + 0.5) * cell; };
  auto cy = [&](int j) { return y0_ + (j + 0.5) * cell; };
  // Dijkstra from the cells around the goal; a cell costs (1 + penalty) per metre, the penalty
  // growing quadratically as its clearance falls below soft_m.
  std::vector<float> penalty(n, 0.f);
  for (std::size_t k = 0; k < n; ++k) {
    const double short_by = std::max(0.0, config_.soft_m - clearance[k]) / config_.soft_m;
    penalty[k] = static_cast<float>(config_.clearance_weight * short_by * short_by);
  }
  field_.assign(n, kInf);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> open;
  const double gx = s.goal_x_m, gy = s.goal_y_m;
  const int gi = std::clamp(static_cast<int>(std::floor((gx - x0_) / cell)), 0, nx_ - 1);
  const int gj = std::clamp(static_cast<int>(std::floor((gy - y0_) / cell)), 0, ny_ - 1);
  for (int j = std::max(0, gj - 1); j <= std::min(ny_ - 1, gj + 1); ++j) {
    for (int i = std::max(0, gi - 1); i <= std::min(nx_ - 1, gi + 1); ++i) {
      const int k = j * nx_ + i;
      field_[static_cast<std::size_t>(k)] = std::hypot(cx(i) - gx, cy(j) - gy);
      open.push({field_[static_cast<std::size_t>(k)], k});
    }
  }
  static const int kDi[8] = {1, -1, 0, 0, 1, 1, -1, -1};
  static const int kDj[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double diag = cell * std::sqrt(2.0);
  while (!open.empty()) {
    const auto [d, k] = open.top();
    open.pop();
    if (d > field_[static_cast<std::size_t>(k)]) continue;
    const int i = k % nx_, j = k / nx_;
    for (int m = 0; m < 8; ++m) {
      const int ii = i + kDi[m], jj = j + kDj[m];
      if (ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_) continue;
      const int q = jj * nx_ + ii;
      if (clearance[static_cast<std::size_t>(q)] < config_.margin_m) continue;
      const double step = (m < 4 ? cell : diag) *
                          (1.0 + 0.5 * (penalty[static_cast<std::size_t>(k)] + penalty[static_cast<std::size_t>(q)]));
      if (d + step < field_[static_cast<std::size_t>(q)]) {
        field_[static_cast<std::size_t>(q)] = d + step;
        open.push({d + step, q});
      }
    }
  }
  double top = 0.0;
  for (double v : field_)
    if (std::isfinite(v)) top = std::max(top, v);
  block_value_ = top + 10.0;
}

double OraclePolicy::clearanceAt(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - x0_) / config_.cell_m));
  const int j = static_cast<int>(std::floor((y - y0_) / config_.cell_m));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_) return -1.0;
  return clearance_[static_cast<std::size_t>(j) * nx_ + i];
}

double OraclePolicy::fieldAt(double x, double y) const {
  const double u = (x - x0_) / config_.cell_m - 0.5, v = (y - y0_) / config_.cell_m - 0.5;
  const int i = static_cast<int>(std::floor(u)), j = static_cast<int>(std::floor(v));
  const double fu = u - i, fv = v - j;
  auto at = [&](int ii, int jj) {
    ii = std::clamp(ii, 0, nx_ - 1);
    jj = std::clamp(jj, 0, ny_ - 1);
    const double f = field_[static_cast<std::size_t>(jj) * nx_ + ii];
    return std::isfinite(f) ? f : block_value_;
  };
  if (x < x0_ || y < y0_ || x > x0_ + nx_ * config_.cell_m || y > y0_ + ny_ * config_.cell_m) return block_value_;
  return (1 - fu) * (1 - fv) * at(i, j) + fu * (1 - fv) * at(i + 1, j) + (1 - fu) * fv * at(i, j + 1) +
         fu * fv * at(i + 1, j + 1);
}

double OraclePolicy::costToGo(double x, double y) const {
  const int i = static_cast<int>(std::floor((x - x0_) / config_.cell_m));
  const int j = static_cast<int>(std::floor((y - y0_) / config_.cell_m));
  if (i < 0 || j < 0 || i >= nx_ || j >= ny_ || !std::isfinite(field_[static_cast<std::size_t>(j) * nx_ + i]))
    return kInf;
  return fieldAt(x, y);
}

double OraclePolicy::descentBearing(double x, double y) const {
  const sim::Scenario& s = env_->scenario();
  constexpr double kRadius = 0.25;
  if (std::hypot(s.goal_x_m - x, s.goal_y_m - y) <= kRadius) return std::atan2(s.goal_y_m - y, s.goal_x_m - x);
  double best = kInf, bearing = std::atan2(s.goal_y_m - y, s.goal_x_m - x);
  for (int k = 0; k < 16; ++k) {
    const double a = 2.0 * core::kPi * k / 16.0;
    const double f = fieldAt(x + kRadius * std::cos(a), y + kRadius * std::sin(a));
    if (f < best) {
      best = f;
      bearing = a;
    }
  }
  return bearing;
}

std::array<double, 2> OraclePolicy::lookaheadPoint(double x, double y, double length_m) const {
  const sim::Scenario& s = env_->scenario();
  const double cell = config_.cell_m;
  auto fieldOf = [&](int i, int j) { return field_[static_cast<std::size_t>(j) * nx_ + i]; };
  int i = std::clamp(static_cast<int>(std::floor((x - x0_) / cell)), 0, nx_ - 1);
  int j = std::clamp(static_cast<int>(std::floor((y - y0_) / cell)), 0, ny_ - 1);
  if (!std::isfinite(fieldOf(i, j))) {  // on a blocked cell: start from the lowest cell nearby
    double best = kInf;
    int bi = i, bj = j;
    for (int dj = -3; dj <= 3; ++dj) {
      for (int di = -3; di <= 3; ++di) {
        const int ii = i + di, jj = j + dj;
        if (ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_ || !(fieldOf(ii, jj) < best)) continue;
        best = fieldOf(ii, jj), bi = ii, bj = jj;
      }
    }
    if (!std::isfinite(best)) return {s.goal_x_m, s.goal_y_m};
    i = bi, j = bj;
  }
  // Steepest descent, cell to lowest neighbour, for length_m of path.
  double walked = 0.0;
  while (walked < length_m) {
    if (fieldOf(i, j) <= 2.0 * cell) return {s.goal_x_m, s.goal_y_m};
    double best = fieldOf(i, j);
    int bi = -1, bj = -1;
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int ii = i + di, jj = j + dj;
        if ((di == 0 && dj == 0) || ii < 0 || jj < 0 || ii >= nx_ || jj >= ny_ || !(fieldOf(ii, jj) < best)) continue;
        best = fieldOf(ii, jj), bi = ii, bj = jj;
      }
    }
    if (bi < 0) break;
    walked += cell * ((bi != i && bj != j) ? std::sqrt(2.0) : 1.0);
    i = bi, j = bj;
  }
  return {x0_ + (i + 0.5) * cell, y0_ + (j + 0.5) * cell};
}

void OraclePolicy::collectUnseen(const core::Pose2D& pose) {
  unseen_.clear();
  const double radius = env_->config().robot.body.radius_m;
  const double reach = radius + config_.unseen_margin_m + perception::kLinearVelocities.back() * config_.horizon_s +
                       config_.cell_m;
  const costmap::LocalCostmap& map = env_->costmap();
  const core::Pose2D at = map.pose();  // the costmap is egocentric at the pose it was sensed from
  const double c = std::cos(at.yaw_rad), s = std::sin(at.yaw_rad);
  const double cell = config_.cell_m;
  const int i0 = std::max(0, static_cast<int>(std::floor((pose.x_m - reach - x0_) / cell)));
  const int i1 = std::min(nx_ - 1, static_cast<int>(std::floor((pose.x_m + reach - x0_) / cell)));
  const int j0 = std::max(0, static_cast<int>(std::floor((pose.y_m - reach - y0_) / cell)));
  const int j1 = std::min(ny_ - 1, static_cast<int>(std::floor((pose.y_m + reach - y0_) / cell)));
  for (int j = j0; j <= j1; ++j) {
    for (int i = i0; i <= i1; ++i) {
      if (!edge_[static_cast<std::size_t>(j) * nx_ + i]) continue;
      const double x = x0_ + (i + 0.5) * cell, y = y0_ + (j + 0.5) * cell;
      if (std::hypot(x - pose.x_m, y - pose.y_m) > reach) continue;
      const double dx = x - at.x_m, dy = y - at.y_m;
      int row = 0, col = 0;
      const bool inside = map.hasPose() && map.cellOf(c * dx + s * dy, -s * dx + c * dy, row, col);
      if (!inside || map.at(row, col) != costmap::OBSTACLE) unseen_.push_back({x, y});
    }
  }
}

double OraclePolicy::unseenClearance(double x, double y) const {
  double nearest = kInf;
  for (const auto& p : unseen_) nearest = std::min(nearest, std::hypot(p[0] - x, p[1] - y));
  return nearest - env_->config().robot.body.radius_m;
}

double OraclePolicy::pathClearance(const core::Pose2D& pose, int action, core::Pose2D* end, double* unseen) const {
  constexpr double kDt = 0.05;
  const int samples = std::max(1, static_cast<int>(std::ceil(config_.horizon_s / kDt)));
  const perception::Velocity vel = perception::actionVelocity(action);
  double lowest = kInf, lowest_unseen = kInf;
  core::Pose2D at = pose;
  for (int k = 1; k <= samples; ++k) {
    at = perception::integrateUnicycle(pose, vel, config_.horizon_s * k / samples);
    lowest = std::min(lowest, clearanceAt(at.x_m, at.y_m));
    if (!unseen_.empty()) lowest_unseen = std::min(lowest_unseen, unseenClearance(at.x_m, at.y_m));
  }
  if (end) *end = at;
  if (unseen) *unseen = lowest_unseen;
  return lowest;
}

double OraclePolicy::need(const core::Pose2D& pose) const {
  return std::min(config_.margin_m, clearanceAt(pose.x_m, pose.y_m) - 1e-3);
}

bool OraclePolicy::isClear(int action) const {
  if (!env_) throw Error("oracle: no environment attached");
  const core::Pose2D pose = env_->pose();
  return pathClearance(pose, action, nullptr) >= need(pose);
}

int OraclePolicy::act(const perception::Observation& observation) {
  if (!env_) throw Error("oracle: no environment attached");
  if (field_.empty()) reset();
  if (config_.route == OracleRoute::Seen && learnShown()) buildField(route_clearance_);
  const core::Pose2D pose = env_->pose();
  const double need = this->need(pose);
  // The wider berth from unshown obstacles, relaxed to what the robot has now (so that some
  // motion that does not come nearer stays allowed).
  double need_unseen = -kInf;
  if (config_.unseen_margin_m > 0) {
    collectUnseen(pose);
    need_unseen = std::min(config_.unseen_margin_m, unseenClearance(pose.x_m, pose.y_m) - 1e-3);
  }
  last_need_ = need, last_need_unseen_ = need_unseen;
  const int label = commit(pose, choose(pose, need, need_unseen), need, need_unseen,
                           config_.commit_on == OracleCommit::Label ? last_label_w_ : observation.state[3]);
  last_label_w_ = perception::actionVelocity(label).w_radps;
  return label;
}

int OraclePolicy::commit(const core::Pose2D& pose, int choice, double need, double need_unseen, double w_now) const {
  // Commit: the turn kept (w_now) is one way and the choice turns the other; the best clear
  // action that keeps the turn's sense is taken when it scores within commit_m.
  const double w_choice = perception::actionVelocity(choice).w_radps;
  if (config_.commit_m <= 0 || std::fabs(w_now) < 1e-3 || w_choice * w_now >= 0) return choice;
  const double choice_score = score(pose, choice, need, need_unseen);
  int keep = -1;
  double keep_score = kInf;
  for (int a = 0; a < perception::kNumActions; ++a) {
    if (perception::actionVelocity(a).w_radps * w_now <= 0) continue;
    const double sc = score(pose, a, need, need_unseen);
    if (sc < keep_score) keep_score = sc, keep = a;
  }
  return keep >= 0 && keep_score <= choice_score + config_.commit_m ? keep : choice;
}

void OraclePolicy::labelMargins(int label, std::uint8_t* out) const {
  if (!(config_.margin_scale_m > 0)) throw Error("oracle: labelMargins needs margin_scale > 0");
  if (!env_ || last_need_ == kNoAct) throw Error("oracle: labelMargins before act()");
  if (label < 0 || label >= perception::kNumActions)
    throw Error("oracle: label " + std::to_string(label) + " outside [0, 28)");
  const core::Pose2D pose = env_->pose();
  std::array<double, perception::kNumActions> sc{};
  double best = kInf;
  for (int a = 0; a < perception::kNumActions; ++a) {
    sc[static_cast<std::size_t>(a)] = score(pose, a, last_need_, last_need_unseen_);
    best = std::min(best, sc[static_cast<std::size_t>(a)]);
  }
  const double base = std::isfinite(sc[static_cast<std::size_t>(label)]) ? sc[static_cast<std::size_t>(label)] : best;
  for (int a = 0; a < perception::kNumActions; ++a) {
    const double s = sc[static_cast<std::size_t>(a)];
    double m = 1.0;
    if (a == label)
      m = 0.0;
    else if (std::isfinite(s) && std::isfinite(base))
      m = std::clamp((s - base) / config_.margin_scale_m, 0.0, 1.0);
    out[a] = static_cast<std::uint8_t>(std::lround(255.0 * m));
  }
}

double OraclePolicy::score(const core::Pose2D& pose, int action, double need, double need_unseen) const {
  core::Pose2D end;
  double unseen = kInf;
  const double lowest = pathClearance(pose, action, &end, &unseen);
  return std::min(lowest - need, unseen - need_unseen) < 0 ? kInf : endScore(end);
}

double OraclePolicy::endScore(const core::Pose2D& end) const {
  const double error = std::fabs(core::wrapAngle(descentBearing(end.x_m, end.y_m) - end.yaw_rad));
  return fieldAt(end.x_m, end.y_m) + config_.heading_weight * error;
}

int OraclePolicy::choose(const core::Pose2D& pose, double need, double need_unseen) const {
  double unseen = kInf;  // the held path's clearance from unshown edges (inf when there are none)
  // Pursuit of the point lookahead_m down the field by the straight-to-goal rule; where its path
  // is not clear, of a point a half and a quarter as far (closer to the path round a corner).
  for (const double share : {1.0, 0.5, 0.25}) {
    const auto target = lookaheadPoint(pose.x_m, pose.y_m, share * config_.lookahead_m);
    const int pursuit = GreedyGoalPolicy::actionToward(
        core::wrapAngle(std::atan2(target[1] - pose.y_m, target[0] - pose.x_m) - pose.yaw_rad));
    if (pathClearance(pose, pursuit, nullptr, &unseen) >= need && unseen >= need_unseen) return pursuit;
  }
  // Its path is not clear: the clear action that ends lowest on the field, facing its descent.
  int best = -1, safest = 0;
  double best_score = kInf, safest_clear = -kInf;
  for (int a = 0; a < perception::kNumActions; ++a) {
    core::Pose2D end;
    const double lowest = pathClearance(pose, a, &end, &unseen);
    const double slack = std::min(lowest - need, unseen - need_unseen);
    if (slack > safest_clear) {
      safest_clear = slack;
      safest = a;
    }
    if (slack < 0) continue;
    const double score = endScore(end);
    if (score < best_score) {
      best_score = score;
      best = a;
    }
  }
  return best >= 0 ? best : safest;
}

}  // namespace drqn::nav

/// @file perception_report.hpp  What the costmap showed of the obstacles near the robot,
/// against the simulator's ground truth (`drqn-eval --perception-report`): the share of true
/// obstacle cells it showed as free or unknown, split by whether the camera had had them in
/// view, and the same for the cells of each collision. A collision on cells that had been in
/// view for several frames and were shown free is a perception bug, not a policy bug.
#pragma once

#include "drqn/core/pose.hpp"
#include "drqn/pointcloud/camera.hpp"
#include "drqn/sim/env.hpp"
#include "drqn/sim/world.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

namespace drqn::nav {

/// Counts of one or more episodes. Index [seen][shown]: seen 1 when the cell had been inside
/// the camera's view (its range and frustum, occlusion aside) in at least kInViewFrames
/// frames so far, else 0; shown 0 = OBSTACLE, 1 = UNKNOWN, 2 = FREE (free or the footprint).
struct PerceptionReport {
  static constexpr int kInViewFrames = 3;
  enum Shown { Obstacle = 0, Unknown = 1, Free = 2 };
  /// Cell-steps: each step, every true obstacle cell within `near_m` of the robot's boundary,
  /// by what the costmap the policy acted on showed there.
  std::array<std::array<long long, 3>, 2> cells{};
  /// Collisions, by the strongest state the costmap showed on the true obstacle cells under
  /// the robot's disk (OBSTACLE over UNKNOWN over FREE) and whether any of them had been in
  /// view for kInViewFrames frames.
  std::array<std::array<int, 3>, 2> collisions{};

  void add(const PerceptionReport& other);
  long long totalCells() const;
  int totalCollisions() const;
};

/// Follows one episode: which true obstacle cells (cells of the costmap's resolution on a
/// grid fixed in the world) the camera had in view, and what the costmap showed of them.
/// A cell is a true obstacle cell when a primitive that overlaps the robot's height interval
/// comes within half a cell of its centre.
class PerceptionAuditor {
 public:
  /// `sensing`: the camera, costmap resolution and the robot body; `near_m`: how far beyond
  /// the robot's boundary a cell counts as near its path.
  explicit PerceptionAuditor(const perception::SensingConfig& sensing, double near_m = 0.5);

  /// Starts an episode: forgets every cell's view count.
  void reset();
  /// One control step: the camera sensed at `sensed` with the world's `primitives`, and the
  /// policy acts on `image` (rows x cols, docs/design.md encoding, egocentric at `sensed`).
  void observe(const std::vector<sim::Primitive>& primitives, const core::Pose2D& sensed,
               const std::uint8_t* image, int rows, int cols);
  /// The collision at `hit` after acting on `image` (sensed at `sensed`).
  void collision(const std::vector<sim::Primitive>& primitives, const core::Pose2D& hit,
                 const std::uint8_t* image, int rows, int cols, const core::Pose2D& sensed);

  const PerceptionReport& report() const { return report_; }

 private:
  struct Cell {
    double x, y;
    bool in_view;
  };
  void trueCells(const std::vector<sim::Primitive>& primitives, const core::Pose2D& sensed, double reach_m,
                 const core::Pose2D& centre, std::unordered_map<std::int64_t, Cell>& out) const;
  int shownAt(double x, double y, const std::uint8_t* image, int rows, int cols, const core::Pose2D& sensed) const;
  bool seen(std::int64_t key) const;

  pointcloud::DepthCamera camera_;
  perception::RobotBody body_;
  double resolution_m_;
  double near_m_;
  std::unordered_map<std::int64_t, int> views_;  // frames each cell has been in view
  std::unordered_map<std::int64_t, Cell> cells_;  // scratch: the true cells of one call
  PerceptionReport report_;
};

/// The report as text: per seen class, the cell-steps and the shares shown as obstacle,
/// unknown and free, then the collisions by class.
std::string perceptionReportText(const std::string& scenario, const PerceptionReport& report);

}  // namespace drqn::nav

/// @file types.hpp  Cell values, the robot pose, the configuration and the error type of the
/// costmap module.
#pragma once

#include "drqn/core/pose.hpp"

#include <cstdint>
#include <stdexcept>
#include <string>

namespace YAML {
class Node;
}

namespace drqn::costmap {

/// Thrown for bad input or bad configuration; the message names the offending value or file.
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& what) : std::runtime_error(what) {}
};

/// Cell values of the exported image (DESIGN.md, "Costmap"); the network input is value/255.
enum CellValue : std::uint8_t {
  FREE = 0,        ///< seen free (floor, or seen through)
  FOOTPRINT = 64,  ///< the robot's footprint, where not OBSTACLE
  UNKNOWN = 128,   ///< never seen, or forgotten
  OBSTACLE = 255,  ///< a point between floor_height_m and max_height_m in the column
};

/// Robot pose in the odometry (world) frame (core::Pose2D).
using Pose2D = core::Pose2D;

/// Parameters of LocalCostmap. Defaults are DESIGN.md's: 6 m x 6 m at 0.1 m (60 x 60 cells).
struct CostmapConfig {
  double size_m = 6.0;            ///< side of the square window, m; size/resolution even
  double resolution_m = 0.1;      ///< cell edge of the exported image, m (> 0)
  double floor_height_m = 0.05;   ///< points below this are floor (FREE at their column)
  double max_height_m = 1.35;     ///< points above this (robot height) are ignored
  /// 2D-laser emulation (the "2D-input" comparison): when true, only points with z in
  /// [slice_min_height_m, slice_max_height_m] mark OBSTACLE, a thin horizontal slice at the
  /// camera's height (what a planar laser there would see). Floor points, the height cut and
  /// raytrace clearing are unchanged. floor_height_m <= slice_min < slice_max <= max_height_m.
  bool slice_2d = false;
  double slice_min_height_m = 0.55;
  double slice_max_height_m = 0.65;
  double robot_radius_m = 0.25;   ///< footprint: cells whose centre is within this radius
  /// The memory behind the image is a world-aligned grid of resolution_m/memory_subdivision
  /// (2 by default: 0.05 m); >= 2 guarantees that a rotated window never skips a memory cell.
  int memory_subdivision = 2;
  bool raytrace_clearing = true;  ///< clear the cells each valid ray passed through
  /// A ray that ends on an obstacle point stops clearing this far (horizontally) before it,
  /// so that grazing rays do not eat the obstacle's own cells, m (>= 0).
  double clearing_margin_m = 0.05;
  /// A ray clears an OBSTACLE cell only where it passes through the heights of the cell's
  /// points shrunk by this much at both ends (a band thinner than twice this: its middle
  /// height), m (>= 0; 0: any overlap clears). Rays grazing just over a step or just under a
  /// table top, within the depth noise of its points, then keep it.
  double clearing_height_margin_m = 0.0;
  bool decay = false;             ///< forget obstacle cells not re-marked for decay_time_s
  double decay_time_s = 10.0;     ///< age (stamp difference) after which an obstacle decays

  /// Number of cells along one side (size_m / resolution_m).
  int cells() const;
  /// Throws Error naming the first field out of its domain.
  void validate() const;
  /// Reads the keys of visitKeys (metres, seconds); absent keys keep their defaults; an
  /// unknown key or a bad value throws Error naming it and its line. Validates.
  static CostmapConfig fromYaml(const YAML::Node& node);
  /// The key table (core/keys.hpp).
  template <class V>
  static void visitKeys(CostmapConfig& c, V& v) {
    v("size", c.size_m, "m", "side of the square window (an even number of cells)");
    v("resolution", c.resolution_m, "m", "cell edge of the exported image");
    v("floor_height", c.floor_height_m, "m", "points below this are floor");
    v("max_height", c.max_height_m, "m", "points above this are ignored");
    v("slice_2d", c.slice_2d, "", "2D-laser emulation: only the slice's points mark obstacles");
    v("slice_min_height", c.slice_min_height_m, "m", "bottom of the slice");
    v("slice_max_height", c.slice_max_height_m, "m", "top of the slice");
    v("robot_radius", c.robot_radius_m, "m", "footprint radius");
    v("memory_subdivision", c.memory_subdivision, "", "memory cells per image cell edge");
    v("raytrace_clearing", c.raytrace_clearing, "", "clear the cells each valid ray passed through");
    v("clearing_margin", c.clearing_margin_m, "m", "a ray stops clearing this far before its obstacle point");
    v("clearing_height_margin", c.clearing_height_margin_m, "m", "heights a ray must clear an obstacle cell's points by");
    v("decay", c.decay, "", "forget obstacle cells not re-marked for decay_time");
    v("decay_time", c.decay_time_s, "s", "age after which an obstacle decays");
  }
};

}  // namespace drqn::costmap

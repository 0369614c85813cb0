/// @file pipeline.hpp  The filter chain of the paper: voxel grid -> statistical outlier
/// removal -> height cut, in the robot frame.
#pragma once

#include "drqn/pointcloud/outlier_removal.hpp"
#include "drqn/pointcloud/radius_count.hpp"
#include "drqn/pointcloud/types.hpp"
#include "drqn/pointcloud/voxel_grid.hpp"

namespace YAML {
class Node;
}

namespace drqn::pointcloud {

/// Filter parameters. Defaults are the paper's.
struct PipelineConfig {
  float leaf_m = 0.05f;        ///< voxel edge, m (> 0)
  int sor_k = 50;              ///< neighbours for outlier removal (>= 1)
  double sor_std = 1.0;        ///< sigma multiplier of the outlier threshold
  float max_height_m = 1.35f;  ///< points higher than this (robot height) are dropped
  bool reference_pcl = false;  ///< run PCL's own filters instead of the project's
  int threads = 1;             ///< threads for the outlier removal's neighbour search
  /// 0: off. Else a voxel the outlier removal drops is kept when at least this many other
  /// voxels lie nearer than rescue_radius_m (pcl::RadiusOutlierRemoval's rule): thin rows of
  /// voxels, a table top's edge seen side-on, survive; isolated speckles do not.
  int rescue_neighbors = 0;
  float rescue_radius_m = 0.075f;  ///< (> 0) 1.5 voxel edges: the next voxel of a row

  /// Throws Error naming the first field out of its domain.
  void validate() const;
  /// Reads keys leaf, sor_k, sor_std, max_height, reference_pcl, threads, rescue_neighbors,
  /// rescue_radius; absent keys keep
  /// their defaults; an unknown key throws Error naming it.
  static PipelineConfig fromYaml(const YAML::Node& node);
  /// The same, absent keys keeping the values of `start`.
  static PipelineConfig fromYaml(const YAML::Node& node, const PipelineConfig& start);
};

/// Wall time of each stage of the last run(), milliseconds.
struct PipelineTiming {
  double voxel_ms = 0.0;
  double sor_ms = 0.0;
  double height_ms = 0.0;
  double total_ms = 0.0;
};

/// Drops points higher than max_height_m and non-finite points; keeps the order.
void heightCut(const Cloud& in, float max_height_m, Cloud& out);

/// The chain on one frame. Non-finite points are dropped first; empty, all-NaN and very
/// large clouds are valid input. Buffers are reused across frames.
class Pipeline {
 public:
  explicit Pipeline(const PipelineConfig& config = {});

  const PipelineConfig& config() const { return config_; }
  /// Filters a cloud given in the robot frame into `out` (unorganized). `out` must not alias
  /// `in`.
  void run(const Cloud& in, Cloud& out);
  const PipelineTiming& lastTiming() const { return timing_; }

 private:
  PipelineConfig config_;
  VoxelGrid voxel_;
  StatisticalOutlierRemoval sor_;
  RadiusCounter counter_;
  std::vector<char> keep_;
  Cloud voxelized_, inliers_;
  PipelineTiming timing_;
};

}  // namespace drqn::pointcloud

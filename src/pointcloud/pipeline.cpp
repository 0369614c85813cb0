#include "drqn/pointcloud/pipeline.hpp"

#include "drqn/pointcloud/reference.hpp"

#include <yaml-cpp/yaml.h>

#include <chrono>
#include <cmath>
#include <set>
#include <sstream>

namespace drqn::pointcloud {
namespace {

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

template <typename T>
T readKey(const YAML::Node& node, const std::string& key) {
  try {
    return node[key].as<T>();
  } catch (const YAML::Exception&) {
    throw Error("pipeline config: key '" + key + "' has the wrong type (line " +
                std::to_string(node[key].Mark().line + 1) + ")");
  }
}

}  // namespace

void PipelineConfig::validate() const {
  std::ostringstream os;
  if (!(std::isfinite(leaf_m) && leaf_m > 0.f)) {
    os << "pipeline config: leaf must be positive, got " << leaf_m;
  } else if (sor_k < 1) {
    os << "pipeline config: sor_k must be >= 1, got " << sor_k;
  } else if (!std::isfinite(sor_std)) {
    os << "pipeline config: sor_std must be finite, got " << sor_std;
  } else if (!std::isfinite(max_height_m)) {
    os << "pipeline config: max_height must be finite, got " << max_height_m;
  } else if (threads < 1) {
    os << "pipeline config: threads must be >= 1, got " << threads;
  } else if (rescue_neighbors < 0) {
    os << "pipeline config: rescue_neighbors must be >= 0, got " << rescue_neighbors;
  } else if (!(std::isfinite(rescue_radius_m) && rescue_radius_m > 0.f)) {
    os << "pipeline config: rescue_radius must be positive, got " << rescue_radius_m;
  } else {
    return;
  }
  throw Error(os.str());
}

PipelineConfig PipelineConfig::fromYaml(const YAML::Node& node) { return fromYaml(node, PipelineConfig{}); }

PipelineConfig PipelineConfig::fromYaml(const YAML::Node& node, const PipelineConfig& start) {
  PipelineConfig c = start;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) throw Error("pipeline config: expected a map");
  static const std::set<std::string> known = {"leaf", "sor_k", "sor_std", "max_height",
                                              "reference_pcl", "threads", "rescue_neighbors",
                                              "rescue_radius"};
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    if (!known.count(key)) {
      throw Error("pipeline config: unknown key '" + key + "' (line " +
                  std::to_string(kv.first.Mark().line + 1) + ")");
    }
  }
  if (node["leaf"]) c.leaf_m = readKey<float>(node, "leaf");
  if (node["sor_k"]) c.sor_k = readKey<int>(node, "sor_k");
  if (node["sor_std"]) c.sor_std = readKey<double>(node, "sor_std");
  if (node["max_height"]) c.max_height_m = readKey<float>(node, "max_height");
  if (node["reference_pcl"]) c.reference_pcl = readKey<bool>(node, "reference_pcl");
  if (node["threads"]) c.threads = readKey<int>(node, "threads");
  if (node["rescue_neighbors"]) c.rescue_neighbors = readKey<int>(node, "rescue_neighbors");
  if (node["rescue_radius"]) c.rescue_radius_m = readKey<float>(node, "rescue_radius");
  c.validate();
  return c;
}

void heightCut(const Cloud& in, float max_height_m, Cloud& out) {
  if (&in == &out) throw Error("height cut: output must not alias input");
  out.clear();
  out.header = in.header;
  out.reserve(in.size());
  for (const auto& p : in) {
    if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z) && p.z <= max_height_m) {
      out.push_back(p);
    }
  }
  out.width = static_cast<std::uint32_t>(out.size());
  out.height = 1;
  out.is_dense = true;
}

Pipeline::Pipeline(const PipelineConfig& config)
    : config_((config.validate(), config)),
      voxel_(config.leaf_m),
      sor_(config.sor_k, config.sor_std) {}

void Pipeline::run(const Cloud& in, Cloud& out) {
  if (&in == &out) throw Error("pipeline: output must not alias input");
  const auto t0 = Clock::now();
  if (config_.reference_pcl) {
    // PCL's filters skip non-finite points themselves (VoxelGrid checks is_dense); a cloud
    // whose voxel indices overflow is refused as on the default path.
    voxel_.check(in);
    reference::voxelGrid(in, config_.leaf_m, voxelized_);
  } else {
    voxel_.filter(in, voxelized_);
  }
  timing_.voxel_ms = msSince(t0);
  const auto t1 = Clock::now();
  if (config_.rescue_neighbors > 0) {
    bool rebuild = true;
    if (config_.reference_pcl) {
      reference::statisticalOutlierRemovalKeep(voxelized_, config_.sor_k, config_.sor_std, keep_);
      reference::radiusOutlierRemovalKeep(voxelized_, config_.rescue_radius_m, config_.rescue_neighbors, keep_);
    } else {
      sor_.filter(voxelized_, inliers_, config_.threads);
      const auto& mean = sor_.meanDistances();
      if (mean.size() != voxelized_.size()) throw Error("pipeline: the voxel grid returned non-finite points");
      keep_.resize(mean.size());
      for (std::size_t i = 0; i < mean.size(); ++i) keep_[i] = !(mean[i] > sor_.threshold());
      // Nothing rescued: the SOR's output already is the answer.
      rebuild = radiusRescue(voxelized_, config_.rescue_radius_m, config_.rescue_neighbors, counter_, keep_) > 0;
    }
    if (rebuild) {
      inliers_.clear();
      inliers_.header = voxelized_.header;
      for (std::size_t i = 0; i < voxelized_.size(); ++i) {
        if (keep_[i]) inliers_.push_back(voxelized_[i]);
      }
      inliers_.width = static_cast<std::uint32_t>(inliers_.size());
      inliers_.height = 1;
      inliers_.is_dense = true;
    }
  } else if (config_.reference_pcl) {
    reference::statisticalOutlierRemoval(voxelized_, config_.sor_k, config_.sor_std, inliers_);
  } else {
    sor_.filter(voxelized_, inliers_, config_.threads);
  }
  timing_.sor_ms = msSince(t1);
  const auto t2 = Clock::now();
  heightCut(inliers_, config_.max_height_m, out);
  timing_.height_ms = msSince(t2);
  timing_.total_ms = msSince(t0);
}

}  // namespace drqn::pointcloud

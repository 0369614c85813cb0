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
  } else {
    return;
  }
  throw Error(os.str());
}

PipelineConfig PipelineConfig::fromYaml(const YAML::Node& node) {
  PipelineConfig c;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) throw Error("pipeline config: expected a map");
  static const std::set<std::string> known = {"leaf", "sor_k", "sor_std", "max_height",
                                              "reference_pcl", "threads"};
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
    // PCL's filters skip non-finite points themselves (VoxelGrid checks is_dense).
    reference::voxelGrid(in, config_.leaf_m, voxelized_);
  } else {
    voxel_.filter(in, voxelized_);
  }
  timing_.voxel_ms = msSince(t0);
  const auto t1 = Clock::now();
  if (config_.reference_pcl) {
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

/// @file config.cpp  CostmapConfig's YAML reader, through its key table.
#include "drqn/core/keys.hpp"
#include "drqn/costmap/types.hpp"

namespace drqn::costmap {

CostmapConfig CostmapConfig::fromYaml(const YAML::Node& node) {
  return core::keys::readAs<Error, CostmapConfig>(node, "costmap");
}

}  // namespace drqn::costmap

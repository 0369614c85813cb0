#include "drqn/costmap/types.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <set>
#include <string>

namespace drqn::costmap {
namespace {

std::string where(const YAML::Node& node) {
  return " (line " + std::to_string(node.Mark().line + 1) + ")";
}

template <typename T>
T scalar(const YAML::Node& value, const std::string& key, const char* type) {
  try {
    return value.as<T>();
  } catch (const YAML::Exception&) {
    throw Error("costmap config: key '" + key + "' is not " + type + where(value));
  }
}

double number(const YAML::Node& value, const std::string& key) {
  const double v = scalar<double>(value, key, "a number");
  if (!std::isfinite(v)) throw Error("costmap config: key '" + key + "' is not finite");
  return v;
}

}  // namespace

CostmapConfig CostmapConfig::fromYaml(const YAML::Node& node) {
  CostmapConfig c;
  if (!node || node.IsNull()) return c;
  if (!node.IsMap()) throw Error("costmap config: expected a map" + where(node));
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    const YAML::Node& v = kv.second;
    if (key == "size") {
      c.size_m = number(v, key);
    } else if (key == "resolution") {
      c.resolution_m = number(v, key);
    } else if (key == "floor_height") {
      c.floor_height_m = number(v, key);
    } else if (key == "max_height") {
      c.max_height_m = number(v, key);
    } else if (key == "slice_2d") {
      c.slice_2d = scalar<bool>(v, key, "a boolean");
    } else if (key == "slice_min_height") {
      c.slice_min_height_m = number(v, key);
    } else if (key == "slice_max_height") {
      c.slice_max_height_m = number(v, key);
    } else if (key == "robot_radius") {
      c.robot_radius_m = number(v, key);
    } else if (key == "memory_subdivision") {
      c.memory_subdivision = scalar<int>(v, key, "an integer");
    } else if (key == "raytrace_clearing") {
      c.raytrace_clearing = scalar<bool>(v, key, "a boolean");
    } else if (key == "clearing_margin") {
      c.clearing_margin_m = number(v, key);
    } else if (key == "clearing_height_margin") {
      c.clearing_height_margin_m = number(v, key);
    } else if (key == "decay") {
      c.decay = scalar<bool>(v, key, "a boolean");
    } else if (key == "decay_time") {
      c.decay_time_s = number(v, key);
    } else {
      throw Error("costmap config: unknown key '" + key + "'" + where(kv.first));
    }
  }
  c.validate();
  return c;
}

}  // namespace drqn::costmap

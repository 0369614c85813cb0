// The error a training configuration's YAML gives, for tests of the key checks.
#pragma once

#include "drqn/nav/train/train_config.hpp"

#include <yaml-cpp/yaml.h>

#include <string>

namespace drqn::test {

/// What TrainConfig::fromYaml throws for `yaml`, or "no error".
inline std::string configMessage(const std::string& yaml) {
  try {
    nav::TrainConfig::fromYaml(YAML::Load(yaml));
  } catch (const nav::Error& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace drqn::test

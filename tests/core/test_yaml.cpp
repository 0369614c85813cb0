#include "drqn/core/yaml.hpp"

#include <gtest/gtest.h>

namespace {

std::string errorOf(const std::string& text) {
  try {
    drqn::core::parseYaml(text);
  } catch (const YAML::Exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Yaml, ADuplicatedKeyIsRefusedAtItsSecondLine) {
  EXPECT_EQ(errorOf("a: 1\nb: 2\na: 3\n"), "yaml-cpp: error at line 3, column 1: duplicate key 'a' (first on line 1)");
  EXPECT_EQ(errorOf("m:\n  x: 1\n  y: {z: 1, z: 2}\n"),
            "yaml-cpp: error at line 3, column 13: duplicate key 'z' (first on line 3)");
  EXPECT_EQ(errorOf("- {a: 1}\n- {b: 1, b: 1}\n"), "yaml-cpp: error at line 2, column 10: duplicate key 'b' (first on line 2)");
}

TEST(Yaml, TheSameKeyInDifferentMapsIsFine) {
  EXPECT_EQ(errorOf("a: {x: 1}\nb: {x: 2}\nc: [{x: 1}, {x: 2}]\n"), "");
  EXPECT_EQ(drqn::core::parseYaml("a: 1\nb: 2\n")["b"].as<int>(), 2);
}

TEST(Yaml, AFolderIsRefusedByName) {
  try {
    drqn::core::loadYamlFile(testing::TempDir());
    ADD_FAILURE() << "a folder was read";
  } catch (const YAML::Exception& e) {
    EXPECT_STREQ(e.what(), "is a folder, not a YAML file");
  }
}

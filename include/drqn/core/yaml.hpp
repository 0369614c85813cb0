/// @file yaml.hpp  The project's YAML reading: yaml-cpp's, plus a refusal of a key written twice
/// in one map (yaml-cpp keeps both, and a lookup silently takes the first).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <string>

namespace drqn::core {

/// Throws YAML::ParserException at the second occurrence of a key repeated in any map of
/// `node`: "duplicate key 'seed' (first on line 2)", with the line and column of the repeat.
inline void refuseDuplicateKeys(const YAML::Node& node) {
  if (node.IsMap()) {
    std::map<std::string, int> first_line;
    for (const auto& kv : node) {
      if (kv.first.IsScalar()) {
        const auto [it, fresh] = first_line.emplace(kv.first.Scalar(), kv.first.Mark().line + 1);
        if (!fresh) {
          throw YAML::ParserException(kv.first.Mark(), "duplicate key '" + kv.first.Scalar() + "' (first on line " +
                                                           std::to_string(it->second) + ")");
        }
      }
      refuseDuplicateKeys(kv.second);
    }
  } else if (node.IsSequence()) {
    for (const auto& item : node) refuseDuplicateKeys(item);
  }
}

/// YAML::Load with duplicate keys refused.
inline YAML::Node parseYaml(const std::string& text) {
  YAML::Node root = YAML::Load(text);
  refuseDuplicateKeys(root);
  return root;
}

/// YAML::LoadFile with duplicate keys refused; a folder is refused by name (yaml-cpp would
/// report an stream error).
inline YAML::Node loadYamlFile(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) throw YAML::Exception(YAML::Mark::null_mark(), "is a folder, not a YAML file");
  YAML::Node root = YAML::LoadFile(path);
  refuseDuplicateKeys(root);
  return root;
}

}  // namespace drqn::core

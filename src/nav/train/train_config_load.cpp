/// @file train_config_load.cpp  TrainConfig::load: a configuration file and the files it
/// inherits (`inherit:`), merged, with errors naming the file that holds the key.
#include "drqn/nav/train/train_config.hpp"

#include "drqn/nav/control/policy.hpp"
#include "drqn/core/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

namespace drqn::nav {

namespace {

namespace fs = std::filesystem;

// One file of an inherit chain. Its text is read below first_line blank lines, so that the
// line of any node in the merged tree tells the file it came from.
struct Source {
  std::string path;
  int first_line = 0;  // 0-based line of the file's first line in the merged tree
  int lines = 0;
};

// `over`'s keys over `under`'s: maps merge key by key, anything else is replaced. The merged
// map keeps `under`'s key order, then `over`'s new keys; keys and values keep their nodes.
YAML::Node mergeUnder(const YAML::Node& under, YAML::Node over) {
  if (!over.IsMap() || !under.IsMap()) return over;
  std::vector<std::pair<YAML::Node, YAML::Node>> pairs, own;
  for (const auto& kv : over) own.emplace_back(kv.first, kv.second);
  std::set<std::string> taken;
  for (const auto& kv : under) {
    const std::string key = kv.first.Scalar();
    const auto it = std::find_if(own.begin(), own.end(), [&](const auto& p) { return p.first.Scalar() == key; });
    if (it == own.end()) {
      pairs.emplace_back(kv.first, kv.second);
    } else {
      pairs.emplace_back(it->first, mergeUnder(kv.second, it->second));
      taken.insert(key);
    }
  }
  for (const auto& p : own) {
    if (!taken.count(p.first.Scalar())) pairs.push_back(p);
  }
  for (const auto& p : own) over.remove(p.first);  // refilled in the merged order, same map node
  for (const auto& p : pairs) over.force_insert(p.first, p.second);
  return over;
}

// A relative path at `key` of map `n`, in a file of another folder than the including one,
// made absolute from its own file's folder.
void resolveFrom(YAML::Node n, const char* key, const fs::path& dir) {
  if (!n.IsMap() || !n[key] || !n[key].IsScalar()) return;
  const std::string value = n[key].Scalar();
  if (value.empty() || value[0] == '/') return;
  n[key] = fs::absolute(dir / value).lexically_normal().string();
}

// The folder of `file`, absolute (a bare file name's folder is the working directory).
fs::path absoluteFolder(const std::string& file) {
  const fs::path dir = fs::path(file).parent_path();
  return (dir.empty() ? fs::current_path() : fs::absolute(dir)).lexically_normal();
}

// An error message of the merged tree: every "line N" made the line of its own file, and the
// message prefixed with the file of its first line (the including file when it has none).
std::string attribute(const std::string& message, const std::vector<Source>& chain) {
  static const std::regex line_re("\\bline (\\d+)");
  const Source* named = nullptr;
  std::string out;
  auto last = message.cbegin();
  for (std::sregex_iterator it(message.begin(), message.end(), line_re), end; it != end; ++it) {
    const int line = std::stoi((*it)[1].str()) - 1;
    const Source* src = nullptr;
    for (const auto& s : chain) {
      if (line >= s.first_line && line < s.first_line + s.lines) src = &s;
    }
    out.append(last, (*it)[0].first);
    last = (*it)[0].second;
    if (!src) {
      out += it->str();
      continue;
    }
    if (!named) named = src;
    out += "line " + std::to_string(line - src->first_line + 1);
    if (src != named) out += " of " + src->path;
  }
  out.append(last, message.cend());
  if (!named || named == &chain.front()) return chain.front().path + ": " + out;
  return named->path + ": " + out + " (inherited by " + chain.front().path + ")";
}

}  // namespace

TrainConfig TrainConfig::load(const std::string& path) {
  if (!fs::exists(path)) throw Error(path + ": no such file");
  std::vector<Source> chain;
  std::vector<YAML::Node> roots;
  std::vector<std::string> seen;  // canonical paths, for cycles
  std::string file = path;
  int first_line = 0;
  for (;;) {
    const std::string canonical = fs::weakly_canonical(file).string();
    if (std::find(seen.begin(), seen.end(), canonical) != seen.end()) {
      std::string cycle;
      for (const auto& s : chain) cycle += s.path + " -> ";
      throw Error(chain.back().path + ": inherit: a cycle (" + cycle + file + ")");
    }
    seen.push_back(canonical);
    if (fs::is_directory(file)) throw Error(file + ": is a folder, not a training configuration");
    std::ifstream in(file, std::ios::binary);
    std::stringstream text;
    text << in.rdbuf();
    if (!in) throw Error(file + ": cannot read");
    const std::string body = text.str();
    Source src{file, first_line, static_cast<int>(std::count(body.begin(), body.end(), '\n')) + 1};
    chain.push_back(src);
    YAML::Node root;
    try {
      root = core::parseYaml(std::string(static_cast<std::size_t>(first_line), '\n') + body);
    } catch (const YAML::Exception& e) {
      throw Error(attribute(e.what(), {src}));
    }
    first_line += src.lines;
    const fs::path dir = fs::path(file).parent_path();
    if (chain.size() > 1 && absoluteFolder(file) != absoluteFolder(path)) {
      if (root.IsMap()) {
        resolveFrom(root["train"], "init_model", dir);
        if (root["env"].IsMap()) resolveFrom(root["env"]["scenario"], "file", dir);
      }
    }
    std::string parent;
    if (root.IsMap() && root["inherit"]) {
      const YAML::Node inherit = root["inherit"];
      if (!inherit.IsScalar() || inherit.Scalar().empty()) {
        throw Error(attribute("inherit: expected a file name (line " + std::to_string(inherit.Mark().line + 1) + ")", chain));
      }
      parent = (dir / inherit.Scalar()).string();
      if (!fs::exists(parent)) {
        throw Error(attribute("inherit: " + parent + ": no such file (line " + std::to_string(inherit.Mark().line + 1) + ")",
                              chain));
      }
      root.remove("inherit");
    }
    roots.push_back(root);
    if (parent.empty()) break;
    file = parent;
  }
  YAML::Node merged = roots.back();
  for (std::size_t i = roots.size() - 1; i-- > 0;) merged = mergeUnder(merged, roots[i]);
  try {
    return fromYaml(merged, fs::path(path).parent_path().string());
  } catch (const Error& e) {
    throw Error(attribute(e.what(), chain));
  } catch (const YAML::Exception& e) {  // a value of the wrong type that a reader did not name
    throw Error(attribute(e.what(), chain));
  }
}

}  // namespace drqn::nav

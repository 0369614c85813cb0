/// @file scenario_yaml.cpp  Scenario YAML reading (errors with file, line and field) and
/// writing (exact round trip). Schema: docs/scenario-format.md.
#include "drqn/sim/scenario.hpp"

#include "drqn/core/files.hpp"
#include "drqn/core/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

namespace drqn::sim {

namespace {

constexpr const char* kFormat = "drqn-scenario/1";

class Parser {
 public:
  explicit Parser(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const YAML::Node& node, const std::string& field, const std::string& why) const {
    const int line = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
    throw Error(source_ + ":" + std::to_string(line) + ": field '" + field + "': " + why);
  }
  [[noreturn]] void failAt(int line, const std::string& field, const std::string& why) const {
    throw Error(source_ + ":" + std::to_string(line) + ": field '" + field + "': " + why);
  }

  void mark(const std::string& field, const YAML::Node& node) {
    lines_[field] = node.Mark().line >= 0 ? node.Mark().line + 1 : 0;
  }
  int lineOf(const std::string& field) const {
    auto it = lines_.find(field);
    if (it != lines_.end()) return it->second;
    const auto dot = field.rfind('.');
    if (dot != std::string::npos) return lineOf(field.substr(0, dot));
    const auto br = field.rfind('[');
    if (br != std::string::npos) return lineOf(field.substr(0, br));
    return 1;
  }

  double number(const YAML::Node& node, const std::string& field) {
    mark(field, node);
    if (!node.IsScalar()) fail(node, field, "expected a number");
    double v = 0.0;
    try {
      v = node.as<double>();
    } catch (const YAML::Exception&) {
      fail(node, field, "expected a number, got '" + node.Scalar() + "'");
    }
    if (!std::isfinite(v)) fail(node, field, "not finite ('" + node.Scalar() + "')");
    return v;
  }
  std::array<double, 2> pair(const YAML::Node& node, const std::string& field) {
    mark(field, node);
    if (!node.IsSequence() || node.size() != 2) fail(node, field, "expected [x, y]");
    return {number(node[0], field), number(node[1], field)};
  }
  std::string text(const YAML::Node& node, const std::string& field) {
    mark(field, node);
    if (!node.IsScalar()) fail(node, field, "expected a string");
    return node.Scalar();
  }
  void keys(const YAML::Node& map, const std::string& field, const std::set<std::string>& allowed) {
    if (!map.IsMap()) fail(map, field, "expected a map");
    for (const auto& kv : map) {
      const std::string k = kv.first.Scalar();
      if (!allowed.count(k)) {
        std::string list;
        for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
        fail(kv.first, field.empty() ? k : field + "." + k, "unknown key (expected one of: " + list + ")");
      }
    }
  }
  const YAML::Node require(const YAML::Node& map, const std::string& key, const std::string& field) {
    const YAML::Node n = map[key];
    if (!n) fail(map, field, "missing");
    return n;
  }

  Scenario parse(const YAML::Node& root) {
    Scenario s;
    if (!root || root.IsNull()) failAt(1, "(document)", "empty scenario file");
    keys(root, "", {"format", "name", "family", "seed", "level", "arena", "start", "goal", "obstacles"});
    if (root["format"]) {
      const std::string f = text(root["format"], "format");
      if (f != kFormat) fail(root["format"], "format", "unsupported '" + f + "' (expected " + kFormat + ")");
    }
    if (root["name"]) s.name = text(root["name"], "name");
    if (root["family"]) {
      s.family = text(root["family"], "family");
      if (s.family != "random" && s.family != "office" && s.family != "coffee" && s.family != "custom")
        fail(root["family"], "family", "unknown family '" + s.family + "' (random, office, coffee, custom)");
    }
    if (root["seed"]) {
      try {
        s.seed = root["seed"].as<std::uint64_t>();
      } catch (const YAML::Exception&) {
        fail(root["seed"], "seed", "expected a non-negative integer");
      }
    }
    if (root["level"]) {
      try {
        s.level = root["level"].as<int>();
      } catch (const YAML::Exception&) {
        fail(root["level"], "level", "expected an integer");
      }
      if (s.level < 0) fail(root["level"], "level", "negative (value " + std::to_string(s.level) + ")");
    }
    if (const YAML::Node a = root["arena"]) {
      mark("arena", a);
      keys(a, "arena", {"size", "wall_height", "wall_thickness"});
      if (a["size"]) {
        const auto sz = pair(a["size"], "arena.size");
        s.arena.size_x_m = sz[0];
        s.arena.size_y_m = sz[1];
      }
      if (a["wall_height"]) s.arena.wall_height_m = number(a["wall_height"], "arena.wall_height");
      if (a["wall_thickness"]) s.arena.wall_thickness_m = number(a["wall_thickness"], "arena.wall_thickness");
    }
    const YAML::Node st = require(root, "start", "start");
    mark("start", st);
    keys(st, "start", {"x", "y", "yaw_deg"});
    s.start_x_m = number(require(st, "x", "start.x"), "start.x");
    s.start_y_m = number(require(st, "y", "start.y"), "start.y");
    if (st["yaw_deg"]) s.start_yaw_deg = number(st["yaw_deg"], "start.yaw_deg");
    const YAML::Node g = require(root, "goal", "goal");
    mark("goal", g);
    keys(g, "goal", {"x", "y"});
    s.goal_x_m = number(require(g, "x", "goal.x"), "goal.x");
    s.goal_y_m = number(require(g, "y", "goal.y"), "goal.y");
    if (const YAML::Node obs = root["obstacles"]) {
      mark("obstacles", obs);
      if (!obs.IsSequence()) fail(obs, "obstacles", "expected a list");
      for (std::size_t i = 0; i < obs.size(); ++i) s.obstacles.push_back(obstacle(obs[i], i));
    }
    try {
      validate(s);
    } catch (const Error& e) {
      // validate() says "field 'F': why"; add the file and the line of F.
      const std::string msg = e.what();
      const auto a = msg.find('\''), b = msg.find('\'', a + 1);
      const std::string field = (a != std::string::npos && b != std::string::npos) ? msg.substr(a + 1, b - a - 1) : "";
      throw Error(source_ + ":" + std::to_string(lineOf(field)) + ": " + msg);
    }
    return s;
  }

  ObstacleSpec obstacle(const YAML::Node& n, std::size_t i) {
    const std::string f = "obstacles[" + std::to_string(i) + "]";
    mark(f, n);
    if (!n.IsMap()) fail(n, f, "expected a map");
    ObstacleSpec o;
    const std::string type = text(require(n, "type", f + ".type"), f + ".type");
    std::set<std::string> allowed = {"type", "center", "yaw_deg", "height", "motion"};
    bool footprint = true;
    double default_height = -1.0;
    if (type == "box") { o.type = ObstacleType::Box; allowed.insert("z"); }
    else if (type == "cylinder") { o.type = ObstacleType::Cylinder; footprint = false; allowed.insert("z"); }
    else if (type == "step") o.type = ObstacleType::Step;
    else if (type == "desk") { o.type = ObstacleType::Desk; default_height = 0.75; }
    else if (type == "round_table") { o.type = ObstacleType::RoundTable; footprint = false; default_height = 0.75; }
    else if (type == "round_chair") { o.type = ObstacleType::RoundChair; footprint = false; default_height = 0.45; }
    else if (type == "shelf") { o.type = ObstacleType::Shelf; default_height = 1.0; }
    else fail(n["type"], f + ".type",
              "unknown type '" + type + "' (box, cylinder, step, desk, round_table, round_chair, shelf)");
    allowed.insert(footprint ? "size" : "radius");
    keys(n, f, allowed);
    const auto c = pair(require(n, "center", f + ".center"), f + ".center");
    o.x_m = c[0];
    o.y_m = c[1];
    if (footprint) {
      const auto sz = pair(require(n, "size", f + ".size"), f + ".size");
      o.size_x_m = sz[0];
      o.size_y_m = sz[1];
    } else {
      o.radius_m = number(require(n, "radius", f + ".radius"), f + ".radius");
    }
    if (n["height"]) o.height_m = number(n["height"], f + ".height");
    else if (default_height > 0.0) o.height_m = default_height;
    else fail(n, f + ".height", "missing");
    if (n["yaw_deg"]) o.yaw_deg = number(n["yaw_deg"], f + ".yaw_deg");
    if (n["z"]) o.z_m = number(n["z"], f + ".z");
    if (const YAML::Node m = n["motion"]) {
      const std::string mf = f + ".motion";
      mark(mf, m);
      keys(m, mf, {"waypoints", "speed"});
      o.motion.speed_mps = number(require(m, "speed", mf + ".speed"), mf + ".speed");
      const YAML::Node w = require(m, "waypoints", mf + ".waypoints");
      mark(mf + ".waypoints", w);
      if (!w.IsSequence() || w.size() == 0) fail(w, mf + ".waypoints", "expected a non-empty list of [x, y]");
      for (std::size_t k = 0; k < w.size(); ++k) o.motion.waypoints.push_back(pair(w[k], mf + ".waypoints"));
    }
    return o;
  }

 private:
  std::string source_;
  std::map<std::string, int> lines_;
};

std::string fmt(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  if (std::strtod(buf, nullptr) != v) std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string quoted(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    if (ch == '"' || ch == '\\') out += '\\';
    if (ch == '\n') {
      out += "\\n";
      continue;
    }
    out += ch;
  }
  return out + "\"";
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& source_name) {
  YAML::Node root;
  try {
    root = core::parseYaml(yaml_text);
  } catch (const YAML::Exception& e) {
    const bool duplicate = e.msg.rfind("duplicate key", 0) == 0;
    throw Error(source_name + ":" + std::to_string(e.mark.line + 1) + (duplicate ? ": " : ": YAML syntax error: ") + e.msg);
  }
  Parser p(source_name);
  return p.parse(root);
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open scenario file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parseScenario(ss.str(), path);
}

std::string toYaml(const Scenario& s) {
  std::ostringstream os;
  os << "# drqn scenario; schema: docs/scenario-format.md (units: m, degrees)\n";
  os << "format: " << kFormat << "\n";
  os << "name: " << quoted(s.name) << "\n";
  os << "family: " << s.family << "\n";
  os << "seed: " << s.seed << "\n";
  os << "level: " << s.level << "\n";
  os << "arena: {size: [" << fmt(s.arena.size_x_m) << ", " << fmt(s.arena.size_y_m)
     << "], wall_height: " << fmt(s.arena.wall_height_m)
     << ", wall_thickness: " << fmt(s.arena.wall_thickness_m) << "}\n";
  os << "start: {x: " << fmt(s.start_x_m) << ", y: " << fmt(s.start_y_m)
     << ", yaw_deg: " << fmt(s.start_yaw_deg) << "}\n";
  os << "goal: {x: " << fmt(s.goal_x_m) << ", y: " << fmt(s.goal_y_m) << "}\n";
  if (s.obstacles.empty()) {
    os << "obstacles: []\n";
    return os.str();
  }
  os << "obstacles:\n";
  for (const ObstacleSpec& o : s.obstacles) {
    os << "  - {type: " << toString(o.type) << ", center: [" << fmt(o.x_m) << ", " << fmt(o.y_m) << "]";
    switch (o.type) {
      case ObstacleType::Cylinder:
      case ObstacleType::RoundTable:
      case ObstacleType::RoundChair:
        os << ", radius: " << fmt(o.radius_m);
        break;
      default:
        os << ", size: [" << fmt(o.size_x_m) << ", " << fmt(o.size_y_m) << "]";
    }
    os << ", height: " << fmt(o.height_m);
    if (o.yaw_deg != 0.0) os << ", yaw_deg: " << fmt(o.yaw_deg);
    if (o.z_m != 0.0) os << ", z: " << fmt(o.z_m);
    if (o.motion.active() || !o.motion.waypoints.empty()) {
      os << ", motion: {speed: " << fmt(o.motion.speed_mps) << ", waypoints: [";
      for (std::size_t k = 0; k < o.motion.waypoints.size(); ++k) {
        os << (k ? ", " : "") << "[" << fmt(o.motion.waypoints[k][0]) << ", " << fmt(o.motion.waypoints[k][1]) << "]";
      }
      os << "]}";
    }
    os << "}\n";
  }
  return os.str();
}

void saveScenario(const std::string& path, const Scenario& s) { core::writeFileAtomically<Error>(path, toYaml(s)); }

}  // namespace drqn::sim

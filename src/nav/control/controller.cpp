#include "drqn/nav/control/controller.hpp"

#include "drqn/nav/control/dwa.hpp"
#include "drqn/core/keys.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/perception/perception.hpp"
#include "drqn/core/yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <sstream>

namespace drqn::nav {

namespace detail {
const std::vector<std::pair<std::string, std::string>>& controllerPresets();  // presets.cpp (generated)
}

namespace {

// Calls f(section name, section config) for every section, in the schema's order.
template <class C, class F>
void forEachSection(C& c, F&& f) {
  f("planner", c.planner);
  f("tracker", c.tracker);
  f("recovery", c.recovery);
  f("scan", c.scan);
  f("shield", c.shield);
}

}  // namespace

void ControllerConfig::validate() const {
  planner.validate();
  tracker.validate();
  recovery.validate();
  scan.validate();
  shield.validate();
  if (tracker.enabled && !planner.enabled) throw Error("controller: tracker.enabled needs planner.enabled");
}

void ControllerConfig::merge(const YAML::Node& node, const std::string& where) {
  if (!node || node.IsNull()) return;
  const YAML::Node root = node.IsMap() && node["controller"] ? node["controller"] : node;
  if (node.IsMap() && node["controller"] && node.size() != 1) {
    for (const auto& kv : node)
      if (kv.first.Scalar() != "controller")
        throw Error(where + ": unknown key '" + kv.first.Scalar() + "'" + core::keys::lineOf(kv.first) +
                    " beside 'controller'");
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw Error(where + ": controller: expected a map" + core::keys::lineOf(root));
  ControllerConfig next = *this;
  try {
    for (const auto& kv : root) {
      const std::string section = kv.first.Scalar();
      bool known = false;
      forEachSection(next, [&](const char* name, auto& part) {
        if (section != name) return;
        known = true;
        core::keys::read(kv.second, std::string("controller.") + name, part);
      });
      if (!known)
        throw core::keys::KeyError("controller: unknown section '" + section + "'" + core::keys::lineOf(kv.first) +
                             "; known sections: planner, tracker, recovery, scan, shield");
    }
    next.validate();
  } catch (const core::keys::KeyError& e) {
    throw Error(where + ": " + e.what());
  } catch (const Error& e) {
    throw Error(where + ": " + e.what());
  }
  *this = next;
}

void ControllerConfig::set(const std::string& assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw Error("--set '" + assignment + "': expected section.key=value (e.g. planner.inflation=0.25)");
  std::string path = assignment.substr(0, eq);
  if (path.rfind("controller.", 0) == 0) path = path.substr(11);
  if (path.find('.') == std::string::npos)
    throw Error("--set '" + assignment + "': '" + path + "' is a section, give section.key (e.g. " + path +
                ".enabled=true)");
  YAML::Node node(YAML::NodeType::Map);
  try {
    core::keys::assign(node, path, assignment.substr(eq + 1));
  } catch (const core::keys::KeyError& e) {
    throw Error("--set: " + std::string(e.what()));
  }
  merge(node, "--set " + assignment);
}

std::string ControllerConfig::toYaml() const {
  YAML::Node sections(YAML::NodeType::Map);
  forEachSection(*this, [&](const char* name, const auto& part) { sections[name] = core::keys::write(part); });
  YAML::Node root;
  root["controller"] = sections;
  YAML::Emitter out;
  out << root;
  return std::string(out.c_str()) + "\n";
}

std::string ControllerConfig::toMetadata() const {
  std::string out;
  forEachSection(*this, [&](const char* name, const auto& part) {
    for (const auto& row : core::keys::table(part)) out += std::string("controller.") + name + "." + row.key + "=" + row.value + "\n";
  });
  return out;
}

std::vector<std::array<std::string, 4>> ControllerConfig::keyTable() {
  std::vector<std::array<std::string, 4>> rows;
  const ControllerConfig defaults;
  forEachSection(defaults, [&](const char* name, const auto& part) {
    for (const auto& row : core::keys::table(part)) rows.push_back({std::string(name) + "." + row.key, row.value, row.unit, row.doc});
  });
  return rows;
}

std::vector<std::string> ControllerConfig::presets() {
  std::vector<std::string> names;
  for (const auto& p : detail::controllerPresets()) names.push_back(p.first);
  return names;
}

std::string ControllerConfig::presetText(const std::string& name) {
  for (const auto& p : detail::controllerPresets())
    if (p.first == name) return p.second;
  std::string names;
  for (const auto& p : detail::controllerPresets()) names += (names.empty() ? "" : ", ") + p.first;
  throw Error("controller preset '" + name + "' does not exist (presets: " + names + ", or a FILE.yaml)");
}

ControllerConfig ControllerConfig::load(const std::string& preset_or_file) {
  namespace fs = std::filesystem;
  ControllerConfig c;
  const bool is_file = preset_or_file.find('/') != std::string::npos ||
                       fs::path(preset_or_file).extension() == ".yaml" ||
                       fs::path(preset_or_file).extension() == ".yml";
  if (!is_file) {
    c.merge(YAML::Load(presetText(preset_or_file)), "controller preset '" + preset_or_file + "'");
    return c;
  }
  std::error_code ec;
  if (!fs::exists(preset_or_file, ec)) throw Error(preset_or_file + ": no such file");
  if (fs::is_directory(preset_or_file, ec)) throw Error(preset_or_file + ": is a directory, not a controller file");
  YAML::Node node;
  try {
    node = core::loadYamlFile(preset_or_file);
  } catch (const YAML::Exception& e) {
    throw Error(preset_or_file + ": " + e.what());
  }
  c.merge(node, preset_or_file);
  return c;
}

ControllerConfig ControllerConfig::fromMetadata(const std::string& metadata) {
  return modelInfoFromMetadata(metadata).controller;
}

std::unique_ptr<Policy> buildStack(std::unique_ptr<Policy> inner, const ControllerConfig& config,
                                   const perception::SensingConfig& env, const DwaConfig& dwa, StackParts* parts,
                                   const StackLayer& inside_scan) {
  if (!inner) throw Error("controller: no policy to build the stack around");
  config.validate();
  StackParts built;
  built.model = dynamic_cast<ModelPolicy*>(inner.get());
  const double radius = env.robot.body.radius_m;
  if (config.shield.enabled) {
    auto* model = dynamic_cast<ModelPolicy*>(inner.get());
    if (!model) throw Error("controller: shield.enabled needs the model policy (--policy model)");
    model->setShield(ActionShield(config.shield, env.costmap, radius));
  } else if (auto* model = dynamic_cast<ModelPolicy*>(inner.get())) {
    model->setShield(std::nullopt);
  }
  std::unique_ptr<Policy> policy = std::move(inner);
  if (config.recovery.enabled) {
    auto recovery = std::make_unique<RecoveryPolicy>(
        std::move(policy), makeRecoveryController(config.recovery, env.costmap, dwa), config.recovery);
    built.recovery = recovery.get();
    if (config.recovery.on_veto) {
      ShieldConfig veto = config.shield;
      veto.enabled = true;
      recovery->setShield(ActionShield(veto, env.costmap, radius), env.costmap);
    }
    policy = std::move(recovery);
  }
  if (config.planner.enabled) {
    WaypointConfig planner = config.planner;
    planner.period_s = env.robot.period_s;
    auto steered = std::make_unique<WaypointPolicy>(std::move(policy), planner, env.costmap);
    steered->setTracker(config.tracker);
    built.planner = steered.get();
    policy = std::move(steered);
  }
  if (inside_scan) {
    policy = inside_scan(std::move(policy));
    if (!policy) throw Error("controller: the caller's layer returned no policy");
  }
  if (config.scan.enabled) {
    auto scan = std::make_unique<ScanPolicy>(std::move(policy), config.scan, env.robot.period_s);
    built.scan = scan.get();
    policy = std::move(scan);
  }
  if (parts) *parts = built;
  return policy;
}

}  // namespace drqn::nav

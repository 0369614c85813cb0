// drqn-costmap: filtered clouds in the robot frame -> the local costmap as a PNG (the uint8
// image of DESIGN.md, or with --color a rendering for people).
//
//   drqn-costmap IN.pcd OUT.png [--pose x,y,yaw] [--frames LIST --poses CSV] [--color]
//                [--scale 8] [--config FILE.yaml]
//
// With --frames the sequence is IN.pcd followed by the files of LIST (comma-separated, or
// @FILE with one path per line), and --poses gives one "x,y,yaw[,stamp]" line per frame of
// the whole sequence; OUT.png is the map after the last frame. Every input is read before
// anything is written; OUT.png appears only when complete.
#include "drqn/core/files.hpp"
#include "drqn/costmap.hpp"
#include "drqn/pointcloud/io.hpp"
#include "drqn/version.hpp"
#include "drqn/core/yaml.hpp"

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

using drqn::costmap::Error;
using drqn::costmap::Pose2D;

std::vector<double> numbers(const std::string& text, const std::string& what) {
  std::vector<double> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    while (used < item.size() && std::isspace(static_cast<unsigned char>(item[used]))) ++used;
    if (used == 0 || used != item.size() || !std::isfinite(v))
      throw Error(what + ": '" + item + "' is not a finite number");
    out.push_back(v);
  }
  return out;
}

Pose2D poseOf(const std::string& text, const std::string& what) {
  const auto v = numbers(text, what);
  if (v.size() != 3) throw Error(what + ": expected x,y,yaw, got '" + text + "'");
  return {v[0], v[1], v[2]};
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

std::vector<std::string> frameList(const std::string& list) {
  std::vector<std::string> out;
  if (!list.empty() && list[0] == '@') {
    std::ifstream f(list.substr(1));
    if (!f) throw Error("--frames: cannot read the list file '" + list.substr(1) + "'");
    std::string line;
    while (std::getline(f, line)) {
      line = trim(line);
      if (!line.empty() && line[0] != '#') out.push_back(line);
    }
  } else {
    std::stringstream ss(list);
    std::string item;
    while (std::getline(ss, item, ','))
      if (!trim(item).empty()) out.push_back(trim(item));
  }
  if (out.empty()) throw Error("--frames: the list '" + list + "' names no file");
  return out;
}

struct Stamped {
  Pose2D pose;
  double stamp_s;
};

// One "x,y,yaw[,stamp]" per line; blank lines, '#' comments and a first header line whose
// first field is not a number are skipped. Stamps default to 0.2 s per frame.
std::vector<Stamped> readPoses(const std::string& path) {
  std::ifstream f(path);
  if (!f) throw Error("--poses: cannot read '" + path + "'");
  std::vector<Stamped> out;
  std::string line;
  int line_no = 0;
  while (std::getline(f, line)) {
    ++line_no;
    line = trim(line);
    if (line.empty() || line[0] == '#') continue;
    if (out.empty() && line_no == 1 && !std::isdigit(static_cast<unsigned char>(line[0])) &&
        line[0] != '-' && line[0] != '+' && line[0] != '.')
      continue;  // header
    const auto v = numbers(line, path + ":" + std::to_string(line_no));
    if (v.size() != 3 && v.size() != 4)
      throw Error(path + ":" + std::to_string(line_no) + ": expected x,y,yaw[,stamp]");
    out.push_back({{v[0], v[1], v[2]}, v.size() == 4 ? v[3] : 0.2 * out.size()});
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "drqn-costmap: filtered point clouds in the robot frame (x forward, y left, z up) -> the "
      "local costmap PNG (60x60 uint8: FREE 0, FOOTPRINT 64, UNKNOWN 128, OBSTACLE 255; row 0 "
      "3 m ahead, column 0 3 m left)."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::string in_path, out_path, pose_text, frames_text, poses_path, config_path;
  bool color = false;
  int scale = 8;
  app.add_option("IN", in_path, "input PCD (filtered, robot frame); the first frame")->required();
  app.add_option("OUT", out_path, "output PNG")->required();
  auto* pose_opt = app.add_option("--pose", pose_text, "robot pose x,y,yaw (m, m, rad) of IN");
  auto* frames_opt = app.add_option(
      "--frames", frames_text, "further PCD files after IN: comma-separated, or @FILE (one a line)");
  auto* poses_opt = app.add_option("--poses", poses_path,
                                   "CSV with one x,y,yaw[,stamp] line per frame (IN first)");
  frames_opt->needs(poses_opt);
  poses_opt->needs(frames_opt);
  pose_opt->excludes(poses_opt);
  app.add_flag("--color", color, "write the colour rendering for people instead of the image");
  app.add_option("--scale", scale, "pixels per cell of --color (2..64)")->capture_default_str();
  app.add_option("--config", config_path,
                 "YAML file with optional maps 'costmap' (CostmapConfig keys) and 'camera' "
                 "(DepthCamera keys)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    drqn::costmap::CostmapConfig cfg;
    drqn::pointcloud::DepthCamera camera;
    if (!config_path.empty()) {
      YAML::Node root;
      try {
        root = drqn::core::loadYamlFile(config_path);
      } catch (const YAML::Exception& e) {
        throw Error("--config: cannot read '" + config_path + "': " + e.msg);
      }
      if (root["costmap"]) cfg = drqn::costmap::CostmapConfig::fromYaml(root["costmap"]);
      if (root["camera"]) camera = drqn::pointcloud::DepthCamera::fromYaml(root["camera"]);
    }
    if (color && (scale < 2 || scale > 64))
      throw Error("--scale " + std::to_string(scale) + " is outside [2, 64]");

    std::vector<std::string> paths{in_path};
    std::vector<Stamped> poses{{Pose2D{}, 0.0}};
    if (!pose_text.empty()) poses[0].pose = poseOf(pose_text, "--pose");
    if (!frames_text.empty()) {
      for (const auto& p : frameList(frames_text)) paths.push_back(p);
      poses = readPoses(poses_path);
      if (poses.size() != paths.size()) {
        throw Error("--poses: " + std::to_string(poses.size()) + " poses in '" + poses_path +
                    "' for " + std::to_string(paths.size()) + " frames");
      }
    }
    {
      std::vector<drqn::core::NamedPath> inputs{{"--poses", poses_path}, {"--config", config_path}};
      for (std::size_t k = 0; k < paths.size(); ++k) inputs.push_back({k == 0 ? "IN" : "--frames", paths[k]});
      if (!frames_text.empty() && frames_text[0] == '@') inputs.push_back({"--frames", frames_text.substr(1)});
      drqn::core::refuseInputAsOutput({"OUT", out_path}, inputs);
      drqn::core::checkWritable({"OUT", out_path});
    }
    // Read everything first: a bad input must leave no output behind.
    std::vector<drqn::pointcloud::Cloud> clouds;
    clouds.reserve(paths.size());
    for (const auto& p : paths) clouds.push_back(drqn::pointcloud::loadPcd(p));

    drqn::costmap::LocalCostmap map(cfg);
    for (std::size_t k = 0; k < clouds.size(); ++k)
      map.update(clouds[k], poses[k].pose, camera, poses[k].stamp_s);
    drqn::costmap::writePng(out_path, color ? drqn::costmap::renderColor(map, camera, scale)
                                            : map.image());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-costmap: error: %s\n", e.what());
    return 1;
  }
  return 0;
}

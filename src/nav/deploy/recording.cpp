/// @file recording.cpp  Reading recorded sensor sequences (poses.csv, actions.csv, recording.yaml).
#include "drqn/nav/deploy/recording.hpp"

#include "drqn/pointcloud/io.hpp"
#include "drqn/core/yaml.hpp"

#include <opencv2/imgcodecs.hpp>
#include <yaml-cpp/yaml.h>

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>

namespace drqn {

namespace {

namespace fs = std::filesystem;

std::string readFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw NavigatorError(path + ": cannot read the file");
  std::string text((std::istreambuf_iterator<char>(f)), {});
  if (f.bad()) throw NavigatorError(path + ": read failed");
  return text;
}

std::vector<std::string> splitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(std::move(line));
    start = end + 1;
  }
  while (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  for (;;) {
    const std::size_t comma = line.find(',', start);
    std::string f = line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const auto b = f.find_first_not_of(" \t");
    const auto e = f.find_last_not_of(" \t");
    fields.push_back(b == std::string::npos ? std::string() : f.substr(b, e - b + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string where(const std::string& name, std::size_t line, const std::string& column) {
  return name + ":" + std::to_string(line) + (column.empty() ? "" : " (column " + column + ")");
}

double number(const std::string& field, const std::string& name, std::size_t line, const std::string& column) {
  if (field.empty()) throw NavigatorError(where(name, line, column) + ": empty field");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(field.c_str(), &end);
  if (end != field.c_str() + field.size() || !std::isfinite(v)) {
    throw NavigatorError(where(name, line, column) + ": '" + field + "' is not a finite number");
  }
  return v;
}

int integer(const std::string& field, const std::string& name, std::size_t line, const std::string& column, int lo,
            int hi) {
  const double v = number(field, name, line, column);
  if (v != std::floor(v) || v < lo || v > hi) {
    throw NavigatorError(where(name, line, column) + ": '" + field + "' is not an integer in [" + std::to_string(lo) +
                         ", " + std::to_string(hi) + "]");
  }
  return static_cast<int>(v);
}

// Column name -> position, checked against the allowed and required names.
std::map<std::string, std::size_t> header(const std::string& line, const std::string& name,
                                          const std::set<std::string>& allowed,
                                          const std::vector<std::string>& required) {
  std::map<std::string, std::size_t> cols;
  const auto fields = splitFields(line);
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (!allowed.count(fields[i])) throw NavigatorError(where(name, 1, "") + ": unknown column '" + fields[i] + "'");
    if (!cols.emplace(fields[i], i).second) throw NavigatorError(where(name, 1, "") + ": column '" + fields[i] + "' twice");
  }
  for (const auto& r : required) {
    if (!cols.count(r)) throw NavigatorError(where(name, 1, "") + ": missing column '" + r + "'");
  }
  return cols;
}

constexpr int kMaxFrames = 100000000;

}  // namespace

std::vector<RecordedFrame> parsePosesCsv(const std::string& text, const std::string& name) {
  const auto lines = splitLines(text);
  if (lines.empty()) throw NavigatorError(name + ": empty file (expected a header line)");
  const auto cols = header(lines[0], name,
                           {"frame", "stamp_s", "file", "odom_stamp_s", "x_m", "y_m", "yaw_rad", "v_mps", "w_radps"},
                           {"stamp_s", "file", "x_m", "y_m", "yaw_rad"});
  auto opt = [&](const char* c) { return cols.count(c) ? static_cast<long>(cols.at(c)) : -1L; };
  const long c_frame = opt("frame"), c_odom = opt("odom_stamp_s"), c_v = opt("v_mps"), c_w = opt("w_radps");
  std::vector<RecordedFrame> frames;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto f = splitFields(lines[i]);
    if (f.size() != cols.size()) {
      throw NavigatorError(where(name, ln, "") + ": " + std::to_string(f.size()) + " fields, the header has " +
                           std::to_string(cols.size()));
    }
    RecordedFrame r;
    r.index = c_frame >= 0 ? integer(f[static_cast<std::size_t>(c_frame)], name, ln, "frame", 0, kMaxFrames)
                           : static_cast<int>(frames.size());
    r.stamp = number(f[cols.at("stamp_s")], name, ln, "stamp_s");
    r.file = f[cols.at("file")];
    if (r.file.empty()) throw NavigatorError(where(name, ln, "file") + ": empty file name");
    r.odom.stamp = c_odom >= 0 ? number(f[static_cast<std::size_t>(c_odom)], name, ln, "odom_stamp_s") : r.stamp;
    r.odom.x = number(f[cols.at("x_m")], name, ln, "x_m");
    r.odom.y = number(f[cols.at("y_m")], name, ln, "y_m");
    r.odom.yaw = number(f[cols.at("yaw_rad")], name, ln, "yaw_rad");
    r.odom.v = c_v >= 0 ? number(f[static_cast<std::size_t>(c_v)], name, ln, "v_mps") : 0.0;
    r.odom.omega = c_w >= 0 ? number(f[static_cast<std::size_t>(c_w)], name, ln, "w_radps") : 0.0;
    frames.push_back(std::move(r));
  }
  if (frames.empty()) throw NavigatorError(name + ": no frames after the header");
  return frames;
}

std::vector<int> parseActionsCsv(const std::string& text, const std::string& name) {
  const auto lines = splitLines(text);
  if (lines.empty()) throw NavigatorError(name + ": empty file (expected a header line)");
  const auto cols = header(lines[0], name, {"frame", "stamp_s", "action", "v_mps", "w_radps"}, {"frame", "action"});
  std::vector<int> actions;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const std::size_t ln = i + 1;
    const auto f = splitFields(lines[i]);
    if (f.size() != cols.size()) {
      throw NavigatorError(where(name, ln, "") + ": " + std::to_string(f.size()) + " fields, the header has " +
                           std::to_string(cols.size()));
    }
    const int frame = integer(f[cols.at("frame")], name, ln, "frame", 0, kMaxFrames);
    const int action = integer(f[cols.at("action")], name, ln, "action", 0, 27);
    if (cols.count("stamp_s")) number(f[cols.at("stamp_s")], name, ln, "stamp_s");
    if (static_cast<std::size_t>(frame) >= actions.size()) {
      if (static_cast<std::size_t>(frame) > actions.size() + 1000000) {
        throw NavigatorError(where(name, ln, "frame") + ": frame " + std::to_string(frame) + " far beyond the previous rows");
      }
      actions.resize(static_cast<std::size_t>(frame) + 1, -1);
    }
    if (actions[static_cast<std::size_t>(frame)] != -1) {
      throw NavigatorError(where(name, ln, "frame") + ": frame " + std::to_string(frame) + " listed twice");
    }
    actions[static_cast<std::size_t>(frame)] = action;
  }
  return actions;
}

Recording loadRecording(const std::string& dir) {
  Recording rec;
  rec.dir = dir;
  if (!fs::is_directory(dir)) throw NavigatorError(dir + ": not a folder");
  const std::string poses = (fs::path(dir) / "poses.csv").string();
  if (!fs::exists(poses)) throw NavigatorError(poses + ": missing (the recording's poses and stamps)");
  rec.frames = parsePosesCsv(readFile(poses), poses);
  const std::string actions = (fs::path(dir) / "actions.csv").string();
  if (fs::exists(actions)) rec.actions = parseActionsCsv(readFile(actions), actions);
  const std::string meta = (fs::path(dir) / "recording.yaml").string();
  if (fs::exists(meta)) {
    try {
      const YAML::Node n = core::loadYamlFile(meta);
      if (!n.IsMap()) throw NavigatorError("expected a map");
      const std::set<std::string> known = {"format", "frames", "goal", "period", "frame_count", "steps",
                                           "outcome", "policy", "scenario", "navigator", "noise_seed"};
      for (const auto& kv : n) {
        if (!known.count(kv.first.Scalar())) {
          throw NavigatorError("unknown key '" + kv.first.Scalar() + "' (line " + std::to_string(kv.first.Mark().line + 1) + ")");
        }
      }
      if (n["format"] && n["format"].as<int>() != 1) {
        throw NavigatorError("format " + n["format"].Scalar() + " is not 1 (this reader's)");
      }
      if (const YAML::Node g = n["goal"]) {
        if (!g.IsMap() || !g["x"] || !g["y"] || g.size() != 2) throw NavigatorError("goal: expected {x: .., y: ..}");
        const Goal goal{g["x"].as<double>(), g["y"].as<double>()};
        if (!std::isfinite(goal.x) || !std::isfinite(goal.y)) throw NavigatorError("goal: not finite");
        rec.goal = goal;
      }
      if (n["period"]) {
        rec.period_s = n["period"].as<double>();
        if (!(std::isfinite(rec.period_s) && rec.period_s > 0)) throw NavigatorError("period: must be > 0");
      }
      auto path = [&](const char* key) {
        if (!n[key]) return std::string();
        const std::string p = n[key].as<std::string>();
        return p.empty() || p[0] == '/' ? p : (fs::path(dir) / p).string();
      };
      rec.navigator_config = path("navigator");
      rec.scenario_file = path("scenario");
      if (n["outcome"]) rec.outcome = n["outcome"].as<std::string>();
    } catch (const NavigatorError& e) {
      throw NavigatorError(meta + ": " + e.what());
    } catch (const YAML::Exception& e) {
      throw NavigatorError(meta + ": " + e.what());
    }
  }
  return rec;
}

void loadFrameCloud(const Recording& recording, const RecordedFrame& frame, const NavigatorConfig& config,
                    pcl::PointCloud<pcl::PointXYZ>& out) {
  const fs::path file = fs::path(frame.file).is_absolute() ? fs::path(frame.file) : fs::path(recording.dir) / frame.file;
  const std::string ext = file.extension().string();
  if (ext == ".pcd") {
    try {
      out = pointcloud::loadPcd(file.string());
    } catch (const std::exception& e) {
      throw NavigatorError(e.what());
    }
  } else if (ext == ".png") {
    if (!fs::exists(file)) throw NavigatorError(file.string() + ": missing");
    const cv::Mat depth = cv::imread(file.string(), cv::IMREAD_UNCHANGED);
    if (depth.empty()) throw NavigatorError(file.string() + ": not a readable image");
    try {
      depthImageToCloud(depth, config, out);
    } catch (const NavigatorError& e) {
      throw NavigatorError(file.string() + ": " + e.what());
    }
  } else {
    throw NavigatorError(file.string() + ": frames must be .pcd clouds or .png depth images");
  }
}

}  // namespace drqn

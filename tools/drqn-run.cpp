// drqn-run: replays a recorded sensor sequence through drqn::Navigator, as on the robot.
//
//   drqn-run --model FILE --recording DIR --out OUT [--config NAVIGATOR.yaml] [--goal x,y]
//            [--no-video] [--fps 5] [--strict] [--overwrite]
//
// DIR: a recording (docs/deployment.md): poses.csv (stamp, file, odometry pose and velocity of
// every frame), frames as camera-frame PCD clouds or 16-bit depth PNGs, recording.yaml with
// the goal (or --goal), navigator.yaml (or --config; else the defaults: a Kinect v1 at 640x480).
// `drqn-sim record` writes such folders. OUT: commands.csv (one row per frame: status, action,
// command, diagnostics), costmaps/NNNNNN.png (the 60x60 network input of every accepted frame),
// run.avi (MJPG: top view beside the costmap). With actions.csv in DIR the recorded actions are
// compared with the Navigator's; --strict exits 2 when one differs. OUT appears only when
// complete.
#include "drqn/core/files.hpp"
#include "drqn/costmap.hpp"
#include "drqn/nav/deploy/navigator.hpp"
#include "drqn/nav/deploy/recording.hpp"
#include "drqn/sim/render.hpp"
#include "drqn/sim/scenario.hpp"

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using drqn::NavigatorError;

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

std::string csvQuote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c == '\n' ? ' ' : c);
  return q + "\"";
}

drqn::Goal parseGoal(const std::string& text) {
  std::stringstream ss(text);
  std::vector<double> v;
  std::string item;
  while (std::getline(ss, item, ',')) {
    char* end = nullptr;
    const double d = std::strtod(item.c_str(), &end);
    if (item.empty() || end != item.c_str() + item.size() || !std::isfinite(d)) {
      throw NavigatorError("--goal: '" + item + "' is not a number");
    }
    v.push_back(d);
  }
  if (v.size() != 2) throw NavigatorError("--goal: expected x,y (odometry frame, m), got '" + text + "'");
  return {v[0], v[1]};
}

// Top view of a recording without a scenario: 1 m grid, the path so far, the goal with its
// tolerance circle, the robot with its heading, the current filtered points (obstacle heights
// dark red, floor light grey). x to the right, y up; the window covers the whole recording.
class PlainTopView {
 public:
  PlainTopView(const std::vector<drqn::RecordedFrame>& frames, const drqn::Goal& goal, double tolerance)
      : goal_(goal), tol_(tolerance) {
    double x0 = goal.x, x1 = goal.x, y0 = goal.y, y1 = goal.y;
    for (const auto& f : frames) {
      x0 = std::min(x0, f.odom.x), x1 = std::max(x1, f.odom.x);
      y0 = std::min(y0, f.odom.y), y1 = std::max(y1, f.odom.y);
    }
    x0_ = x0 - 3.5, y0_ = y0 - 3.5;
    const double w = x1 - x0 + 7.0, h = y1 - y0 + 7.0;
    if (!(w < 1e5 && h < 1e5)) throw NavigatorError("the poses and the goal span more than 100 km: not one recording");
    px_ = std::min(60.0, 480.0 / std::max(w, h));
    size_ = cv::Size(static_cast<int>(std::ceil(w * px_)), static_cast<int>(std::ceil(h * px_)));
  }

  cv::Mat render(const std::vector<drqn::Odometry>& path, const pcl::PointCloud<pcl::PointXYZ>& filtered,
                 double floor_height, const std::string& title) const {
    cv::Mat img(size_, CV_8UC3, cv::Scalar(250, 250, 250));
    for (double gx = std::ceil(x0_); gx < x0_ + size_.width / px_; gx += 1.0) {
      cv::line(img, pt(gx, y0_), pt(gx, y0_ + size_.height / px_), cv::Scalar(225, 225, 225), 1);
    }
    for (double gy = std::ceil(y0_); gy < y0_ + size_.height / px_; gy += 1.0) {
      cv::line(img, pt(x0_, gy), pt(x0_ + size_.width / px_, gy), cv::Scalar(225, 225, 225), 1);
    }
    if (!path.empty()) {
      const drqn::Odometry& o = path.back();
      const double c = std::cos(o.yaw), s = std::sin(o.yaw);
      for (const auto& p : filtered.points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z)) continue;
        const cv::Scalar colour = p.z < floor_height ? cv::Scalar(200, 200, 200) : cv::Scalar(30, 30, 160);
        cv::circle(img, pt(o.x + c * p.x - s * p.y, o.y + s * p.x + c * p.y), 1, colour, cv::FILLED);
      }
    }
    cv::circle(img, pt(goal_.x, goal_.y), std::max(2, static_cast<int>(tol_ * px_)), cv::Scalar(60, 60, 220), 1, cv::LINE_AA);
    cv::circle(img, pt(goal_.x, goal_.y), 3, cv::Scalar(60, 60, 220), cv::FILLED);
    for (std::size_t i = 1; i < path.size(); ++i) {
      cv::line(img, pt(path[i - 1].x, path[i - 1].y), pt(path[i].x, path[i].y), cv::Scalar(160, 60, 140), 2, cv::LINE_AA);
    }
    if (!path.empty()) {
      const drqn::Odometry& o = path.back();
      cv::circle(img, pt(o.x, o.y), std::max(2, static_cast<int>(0.25 * px_)), cv::Scalar(200, 120, 40), 2, cv::LINE_AA);
      cv::line(img, pt(o.x, o.y), pt(o.x + 0.4 * std::cos(o.yaw), o.y + 0.4 * std::sin(o.yaw)), cv::Scalar(200, 120, 40), 2,
               cv::LINE_AA);
    }
    cv::putText(img, title, cv::Point(6, 16), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(40, 40, 40), 1, cv::LINE_AA);
    return img;
  }

 private:
  cv::Point pt(double x, double y) const {
    return {static_cast<int>(std::lround((x - x0_) * px_)), size_.height - 1 - static_cast<int>(std::lround((y - y0_) * px_))};
  }
  drqn::Goal goal_;
  double tol_;
  double x0_ = 0, y0_ = 0, px_ = 60;
  cv::Size size_;
};

void writeText(const fs::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::trunc);
  f << text;
  f.flush();
  if (!f) throw NavigatorError(path.string() + ": write failed");
}

struct Options {
  std::string model, recording, out, config, goal;
  bool no_video = false, strict = false, overwrite = false;
  double fps = 5.0;
};

int run(const Options& opt) {
  const drqn::Recording rec = drqn::loadRecording(opt.recording);
  std::string config_source = "defaults (Kinect v1, 640x480)";
  drqn::NavigatorConfig cfg;
  if (!opt.config.empty()) {
    cfg = drqn::NavigatorConfig::load(opt.config);
    config_source = opt.config;
  } else if (!rec.navigator_config.empty()) {
    cfg = drqn::NavigatorConfig::load(rec.navigator_config);
    config_source = rec.navigator_config;
  } else if (fs::exists(fs::path(opt.recording) / "navigator.yaml")) {
    config_source = (fs::path(opt.recording) / "navigator.yaml").string();
    cfg = drqn::NavigatorConfig::load(config_source);
  }
  std::optional<drqn::Goal> goal = rec.goal;
  if (!opt.goal.empty()) goal = parseGoal(opt.goal);
  if (!goal) throw NavigatorError("no goal: give --goal x,y or goal: {x, y} in " + opt.recording + "/recording.yaml");
  // The output folder is written anew (and with --overwrite replaced): it may not be, hold or lie
  // inside anything the run reads.
  try {
    drqn::core::refuseFolderHoldingInputs({"--out", opt.out}, {{"--model", opt.model},
                                                               {"--recording", opt.recording},
                                                               {"--config", opt.config},
                                                               {"the recording's navigator.yaml", rec.navigator_config},
                                                               {"the recording's scenario", rec.scenario_file}});
  } catch (const drqn::core::FileError& e) {
    throw NavigatorError(e.what());
  }
  if (fs::exists(opt.out) && !opt.overwrite) throw NavigatorError(opt.out + ": exists (--overwrite replaces it)");
  std::optional<drqn::sim::Scenario> scenario;
  if (!rec.scenario_file.empty()) {
    try {
      scenario = drqn::sim::loadScenario(rec.scenario_file);
    } catch (const std::exception& e) {
      throw NavigatorError(e.what());
    }
  }

  drqn::Navigator nav(opt.model, cfg);
  // Written under a temporary sibling, renamed to --out when complete; removed on any failure.
  drqn::core::PartialFolder partial(opt.out);
  const fs::path tmp = partial.path();
  fs::create_directories(tmp / "costmaps");
  const PlainTopView plain(rec.frames, *goal, cfg.goal_tolerance_m);
  cv::VideoWriter video;
  std::ostringstream csv;
  csv << "frame,stamp_s,status,action,v_mps,w_radps,goal_distance_m,goal_bearing_rad,points_in,points_kept,"
         "dropped_frames,ms_filter,ms_costmap,ms_policy,ms_total,recorded_action,message\n";
  std::map<drqn::NavStatus, int> statuses;
  int compared = 0, equal = 0, first_diff = -1;
  double ms_sum = 0.0, ms_max = 0.0;
  int ms_n = 0;
  std::vector<drqn::Odometry> path;
  std::vector<drqn::sim::Pose2D> trajectory;
  pcl::PointCloud<pcl::PointXYZ> cloud;
  const drqn::pointcloud::DepthCamera camera = cfg.camera();
  for (const drqn::RecordedFrame& f : rec.frames) {
    drqn::loadFrameCloud(rec, f, cfg, cloud);
    const drqn::NavResult r = nav.update(cloud, f.odom, *goal, f.stamp);
    const drqn::NavDiagnostics& d = r.diag;
    ++statuses[d.status];
    const int recorded = f.index < static_cast<int>(rec.actions.size()) ? rec.actions[static_cast<std::size_t>(f.index)] : -1;
    if (recorded >= 0) {
      ++compared;
      if (recorded == d.action) {
        ++equal;
      } else if (first_diff < 0) {
        first_diff = f.index;
      }
    }
    if (d.status == drqn::NavStatus::Ok) {
      ms_sum += d.ms_total, ms_max = std::max(ms_max, d.ms_total), ++ms_n;
    }
    csv << f.index << "," << fmt("%.9g", f.stamp) << "," << drqn::toString(d.status) << "," << d.action << ","
        << fmt("%g", r.command.v) << "," << fmt("%g", r.command.omega) << "," << fmt("%.4f", d.goal_distance_m) << ","
        << fmt("%.4f", d.goal_bearing_rad) << "," << d.points_in << "," << d.points_kept << "," << d.dropped_frames << ","
        << fmt("%.3f", d.ms_filter) << "," << fmt("%.3f", d.ms_costmap) << "," << fmt("%.3f", d.ms_policy) << ","
        << fmt("%.3f", d.ms_total) << "," << recorded << "," << csvQuote(d.message) << "\n";
    if (!d.costmap.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "%06d.png", f.index);
      drqn::costmap::writePng((tmp / "costmaps" / name).string(), d.costmap);
    }
    if (opt.no_video) continue;
    path.push_back(f.odom);
    trajectory.push_back({f.odom.x, f.odom.y, f.odom.yaw});
    const std::string title = "frame " + std::to_string(f.index) + "  t " + fmt("%.1f", f.stamp) + " s  " +
                              drqn::toString(d.status) + (d.action >= 0 ? "  a " + std::to_string(d.action) : "") +
                              "  v " + fmt("%.1f", r.command.v) + "  w " + fmt("%.1f", r.command.omega);
    cv::Mat top;
    if (scenario) {
      drqn::sim::TopViewOptions tv;
      tv.camera = camera;
      tv.trajectory = trajectory;
      tv.frustum_steps = {static_cast<int>(trajectory.size()) - 1};
      tv.time_s = f.stamp;
      tv.title = title;
      top = drqn::sim::renderTopView(*scenario, tv);
    } else {
      top = plain.render(path, nav.filteredCloud(), cfg.costmap.floor_height_m, title);
    }
    const cv::Mat frame = drqn::sim::sideBySide(top, drqn::costmap::renderColor(nav.costmap(), camera, 6));
    if (!video.isOpened()) {
      video.open((tmp / "run.avi").string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), opt.fps, frame.size());
      if (!video.isOpened()) throw NavigatorError((tmp / "run.avi").string() + ": OpenCV cannot write an MJPG video");
    }
    video.write(frame);
  }
  video.release();
  writeText(tmp / "commands.csv", csv.str());
  if (opt.overwrite) fs::remove_all(opt.out);
  partial.commit();

  std::printf("%s: %zu frames through the Navigator (config: %s)\n", opt.out.c_str(), rec.frames.size(),
              config_source.c_str());
  std::string counts;
  for (const auto& [status, n] : statuses) counts += std::string(counts.empty() ? "" : ", ") + drqn::toString(status) + " " + std::to_string(n);
  std::printf("status: %s\n", counts.c_str());
  if (ms_n > 0) std::printf("update: mean %.2f ms, max %.2f ms (wall time)\n", ms_sum / ms_n, ms_max);
  if (compared > 0) {
    std::printf("recorded actions: %d of %d reproduced", equal, compared);
    if (first_diff >= 0) std::printf(" (first difference at frame %d)", first_diff);
    std::printf("\n");
    if (opt.strict && equal != compared) return 2;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"drqn-run: replay a recorded sequence (clouds or depth images, poses, goal) through drqn::Navigator"};
  Options opt;
  app.add_option("--model", opt.model, "trained model file (docs/model-format.md)")->required();
  app.add_option("--recording", opt.recording, "recording folder (poses.csv, frames, recording.yaml)")->required();
  app.add_option("--out", opt.out, "output folder: commands.csv, costmaps/, run.avi")->required();
  app.add_option("--config", opt.config, "Navigator YAML (default: the recording's navigator.yaml)");
  app.add_option("--goal", opt.goal, "goal x,y in the odometry frame, m (default: the recording's)");
  app.add_flag("--no-video", opt.no_video, "do not write run.avi");
  app.add_option("--fps", opt.fps, "video frame rate (default 5: the 0.2 s control period)")->check(drqn::tools::between(0.5, 120.0));
  app.add_flag("--strict", opt.strict, "exit 2 when a recorded action is not reproduced");
  app.add_flag("--overwrite", opt.overwrite, "replace an existing output folder");
  CLI11_PARSE(app, argc, argv);
  try {
    return run(opt);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-run: %s\n", e.what());
    return 1;
  }
}

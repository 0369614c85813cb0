/// @file render.cpp  Top views and side-by-side frames with OpenCV.
#include "drqn/sim/render.hpp"
#include "drqn/core/math.hpp"

#include "drqn/core/files.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace drqn::sim {

namespace {
using core::kPi;
constexpr double kMaxColourHeight = 1.5;

// Height to colour: yellow (0) -> green -> teal -> dark blue (1.5 m and above). BGR.
cv::Scalar heightColour(double h) {
  // Stops at 0, 0.4, 0.8 and 1.5 m: steps yellow, chairs green, tables and desks teal.
  static const double at[4] = {0.0, 0.4, 0.8, kMaxColourHeight};
  static const double stops[4][3] = {{40, 215, 250}, {70, 195, 90}, {160, 150, 20}, {120, 40, 20}};
  const double hc = std::clamp(h, 0.0, kMaxColourHeight);
  int k = 0;
  while (k < 2 && hc > at[k + 1]) ++k;
  const double u = (hc - at[k]) / (at[k + 1] - at[k]);
  return cv::Scalar(stops[k][0] + u * (stops[k + 1][0] - stops[k][0]),
                    stops[k][1] + u * (stops[k + 1][1] - stops[k][1]),
                    stops[k][2] + u * (stops[k + 1][2] - stops[k][2]));
}

struct Frame {
  double x0, y1, s;
  cv::Point px(double x, double y) const {
    return {static_cast<int>(std::lround((x - x0) * s)), static_cast<int>(std::lround((y1 - y) * s))};
  }
};

std::vector<cv::Point> outline(const Primitive& p, const Frame& f) {
  std::vector<cv::Point> pts;
  if (p.shape == Primitive::Shape::Cylinder) {
    const int n = 48;
    for (int k = 0; k < n; ++k) {
      const double a = 2.0 * kPi * k / n;
      pts.push_back(f.px(p.x_m + p.half_x_m * std::cos(a), p.y_m + p.half_x_m * std::sin(a)));
    }
  } else {
    const double c = std::cos(p.yaw_rad), s = std::sin(p.yaw_rad);
    const double lx[4] = {p.half_x_m, -p.half_x_m, -p.half_x_m, p.half_x_m};
    const double ly[4] = {p.half_y_m, p.half_y_m, -p.half_y_m, -p.half_y_m};
    for (int k = 0; k < 4; ++k) pts.push_back(f.px(p.x_m + c * lx[k] - s * ly[k], p.y_m + s * lx[k] + c * ly[k]));
  }
  return pts;
}
}  // namespace

cv::Mat renderTopView(const Scenario& scenario, const TopViewOptions& opt) {
  if (!(opt.px_per_m >= 10.0 && opt.px_per_m <= 400.0)) {
    throw Error("topview: px_per_m " + std::to_string(opt.px_per_m) + " outside [10, 400]");
  }
  for (int k : opt.frustum_steps) {
    if (k < 0 || k >= static_cast<int>(opt.trajectory.size())) {
      throw Error("topview: frustum step " + std::to_string(k) + " outside the trajectory (" +
                  std::to_string(opt.trajectory.size()) + " poses)");
    }
  }
  if (!opt.highlight_steps.empty() && opt.highlight_steps.size() + 1 != opt.trajectory.size()) {
    throw Error("topview: " + std::to_string(opt.highlight_steps.size()) + " highlight flags for " +
                std::to_string(opt.trajectory.size()) + " poses (one per step: poses - 1)");
  }
  World world(scenario);
  world.setTime(opt.time_s);
  const double t = scenario.arena.wall_thickness_m;
  const double X = 0.5 * scenario.arena.size_x_m + t + 0.1, Y = 0.5 * scenario.arena.size_y_m + t + 0.1;
  const double s = opt.px_per_m;
  const int title_h = 28, legend_h = opt.legend ? 44 : 0;
  const int W = static_cast<int>(std::ceil(2.0 * X * s)), H = static_cast<int>(std::ceil(2.0 * Y * s));
  cv::Mat img(H + title_h + legend_h, W, CV_8UC3, cv::Scalar(255, 255, 255));
  cv::Mat map = img(cv::Rect(0, title_h, W, H));
  map.setTo(cv::Scalar(246, 246, 246));
  const Frame f{-X, Y, s};
  for (int gx = static_cast<int>(std::ceil(-X)); gx <= static_cast<int>(std::floor(X)); ++gx) {
    cv::line(map, f.px(gx, -Y), f.px(gx, Y), cv::Scalar(225, 225, 225), 1);
  }
  for (int gy = static_cast<int>(std::ceil(-Y)); gy <= static_cast<int>(std::floor(Y)); ++gy) {
    cv::line(map, f.px(-X, gy), f.px(X, gy), cv::Scalar(225, 225, 225), 1);
  }

  // Frustums under the obstacles' outlines, translucent.
  if (!opt.frustum_steps.empty()) {
    cv::Mat overlay = map.clone();
    const double half = 0.5 * opt.camera.hfov_rad;
    for (int k : opt.frustum_steps) {
      const Pose2D& p = opt.trajectory[static_cast<std::size_t>(k)];
      const double c = std::cos(p.yaw_rad), sn = std::sin(p.yaw_rad);
      const double cx = p.x_m + c * opt.camera.mount.x_m - sn * opt.camera.mount.y_m;
      const double cy = p.y_m + sn * opt.camera.mount.x_m + c * opt.camera.mount.y_m;
      const double yaw = p.yaw_rad + opt.camera.mount.yaw_rad;
      std::vector<cv::Point> wedge;
      const int n = 24;
      for (int i = 0; i <= n; ++i) {
        const double a = yaw - half + 2.0 * half * i / n;
        wedge.push_back(f.px(cx + opt.camera.max_range_m * std::cos(a), cy + opt.camera.max_range_m * std::sin(a)));
      }
      for (int i = n; i >= 0; --i) {
        const double a = yaw - half + 2.0 * half * i / n;
        wedge.push_back(f.px(cx + opt.camera.min_range_m * std::cos(a), cy + opt.camera.min_range_m * std::sin(a)));
      }
      cv::fillPoly(overlay, std::vector<std::vector<cv::Point>>{wedge}, cv::Scalar(250, 200, 140), cv::LINE_AA);
      cv::polylines(map, std::vector<std::vector<cv::Point>>{wedge}, true, cv::Scalar(200, 120, 40), 1, cv::LINE_AA);
    }
    cv::addWeighted(overlay, 0.45, map, 0.55, 0.0, map);
  }

  // Obstacles: fill by top height in ascending order, then every outline on top.
  std::vector<Primitive> prims = world.primitives();
  std::stable_sort(prims.begin(), prims.end(),
                   [](const Primitive& a, const Primitive& b) { return a.z_max_m < b.z_max_m; });
  for (const Primitive& p : prims) {
    const cv::Scalar colour = p.obstacle < 0 ? cv::Scalar(90, 90, 90) : heightColour(p.z_max_m);
    cv::fillPoly(map, std::vector<std::vector<cv::Point>>{outline(p, f)}, colour, cv::LINE_AA);
  }
  for (const Primitive& p : prims) {
    if (p.obstacle < 0) continue;
    cv::polylines(map, std::vector<std::vector<cv::Point>>{outline(p, f)}, true, cv::Scalar(50, 50, 50), 1, cv::LINE_AA);
  }
  // Motion paths of moving obstacles, dashed grey.
  for (const ObstacleSpec& o : scenario.obstacles) {
    if (!o.motion.active()) continue;
    std::vector<std::array<double, 2>> loop = {{o.x_m, o.y_m}};
    loop.insert(loop.end(), o.motion.waypoints.begin(), o.motion.waypoints.end());
    for (std::size_t k = 0; k < loop.size(); ++k) {
      const auto& a = loop[k];
      const auto& b = loop[(k + 1) % loop.size()];
      cv::line(map, f.px(a[0], a[1]), f.px(b[0], b[1]), cv::Scalar(120, 120, 120), 1, cv::LINE_AA);
    }
  }

  const int rpx = std::max(3, static_cast<int>(std::lround(0.25 * s)));
  // Goal: red dot inside the arrival circle.
  cv::circle(map, f.px(scenario.goal_x_m, scenario.goal_y_m), static_cast<int>(std::lround(0.3 * s)),
             cv::Scalar(40, 40, 220), 1, cv::LINE_AA);
  cv::circle(map, f.px(scenario.goal_x_m, scenario.goal_y_m), std::max(3, rpx / 2), cv::Scalar(40, 40, 220), cv::FILLED, cv::LINE_AA);
  // Trajectory: purple arrows from pose to pose (every k-th so arrows stay readable).
  const auto& tr = opt.trajectory;
  if (tr.size() >= 2) {
    const cv::Scalar purple(200, 40, 150), orange(20, 140, 250);
    const auto& hl = opt.highlight_steps;
    // Colour of pose k's arrow and of the segment into it: the step that reached it.
    auto colour = [&](std::size_t k) { return k >= 1 && !hl.empty() && hl[k - 1] ? orange : purple; };
    std::vector<cv::Point> line;
    for (const Pose2D& p : tr) line.push_back(f.px(p.x_m, p.y_m));
    for (std::size_t k = 1; k < line.size(); ++k) {
      const bool h = !hl.empty() && hl[k - 1];
      cv::line(map, line[k - 1], line[k], colour(k), h ? 3 : 1, cv::LINE_AA);
    }
    const double arrow_len = 0.22;
    std::size_t every = 1;
    double path = 0.0;
    for (std::size_t k = 1; k < tr.size(); ++k) path += std::hypot(tr[k].x_m - tr[k - 1].x_m, tr[k].y_m - tr[k - 1].y_m);
    const std::size_t wanted = std::max<std::size_t>(2, static_cast<std::size_t>(path / 0.3));
    if (tr.size() > wanted) every = tr.size() / wanted;
    for (std::size_t k = 0; k < tr.size(); k += every) {
      const Pose2D& p = tr[k];
      cv::arrowedLine(map, f.px(p.x_m, p.y_m),
                      f.px(p.x_m + arrow_len * std::cos(p.yaw_rad), p.y_m + arrow_len * std::sin(p.yaw_rad)),
                      colour(k), 2, cv::LINE_AA, 0, 0.4);
    }
    cv::circle(map, line.back(), rpx, purple, 1, cv::LINE_AA);
  }
  // Start: green dot with a heading tick.
  const Pose2D st = scenario.startPose();
  cv::circle(map, f.px(st.x_m, st.y_m), std::max(3, rpx / 2), cv::Scalar(60, 170, 40), cv::FILLED, cv::LINE_AA);
  cv::line(map, f.px(st.x_m, st.y_m), f.px(st.x_m + 0.35 * std::cos(st.yaw_rad), st.y_m + 0.35 * std::sin(st.yaw_rad)),
           cv::Scalar(60, 170, 40), 2, cv::LINE_AA);

  // Title and legend.
  std::string title = opt.title;
  if (title.empty()) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%s  (%s, %zu obstacles, start-goal %.2f m)", scenario.name.c_str(),
                  scenario.family.c_str(), scenario.obstacles.size(), scenario.startGoalDistance());
    title = buf;
  }
  cv::putText(img, title, cv::Point(6, 19), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
  if (opt.legend) {
    const int y0 = title_h + H + 8, x0 = 8;
    const int bar_w = std::min(W / 2, 240);
    for (int i = 0; i < bar_w; ++i) {
      cv::line(img, cv::Point(x0 + i, y0), cv::Point(x0 + i, y0 + 12), heightColour(kMaxColourHeight * i / (bar_w - 1)), 1);
    }
    for (int k = 0; k <= 3; ++k) {
      const int x = x0 + (bar_w - 1) * k / 3;
      char buf[16];
      std::snprintf(buf, sizeof buf, k == 3 ? "%.1f+" : "%.1f", 0.5 * k);
      cv::putText(img, buf, cv::Point(x - 6, y0 + 28), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
    }
    cv::putText(img, "top height (m)", cv::Point(x0 + bar_w + 10, y0 + 11), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
    const int lx = x0 + bar_w + 10;
    if (lx + 250 < W) {
      cv::circle(img, cv::Point(lx + 5, y0 + 24), 4, cv::Scalar(60, 170, 40), cv::FILLED, cv::LINE_AA);
      cv::putText(img, "start", cv::Point(lx + 12, y0 + 28), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
      cv::circle(img, cv::Point(lx + 60, y0 + 24), 4, cv::Scalar(40, 40, 220), cv::FILLED, cv::LINE_AA);
      cv::putText(img, "goal", cv::Point(lx + 67, y0 + 28), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
      cv::arrowedLine(img, cv::Point(lx + 108, y0 + 24), cv::Point(lx + 124, y0 + 24), cv::Scalar(200, 40, 150), 2, cv::LINE_AA, 0, 0.4);
      cv::putText(img, "path", cv::Point(lx + 128, y0 + 28), cv::FONT_HERSHEY_SIMPLEX, 0.38, cv::Scalar(30, 30, 30), 1, cv::LINE_AA);
    }
  }
  return img;
}

cv::Mat sideBySide(const cv::Mat& left, const cv::Mat& right) {
  if (left.type() != CV_8UC3 || right.type() != CV_8UC3) throw Error("sideBySide: images must be CV_8UC3");
  const int gap = 10;
  const int H = std::max(left.rows, right.rows);
  cv::Mat out(H, left.cols + gap + right.cols, CV_8UC3, cv::Scalar(255, 255, 255));
  left.copyTo(out(cv::Rect(0, (H - left.rows) / 2, left.cols, left.rows)));
  right.copyTo(out(cv::Rect(left.cols + gap, (H - right.rows) / 2, right.cols, right.rows)));
  return out;
}

void writeImagePng(const std::string& path, const cv::Mat& image) {
  std::vector<unsigned char> buf;
  if (image.empty() || !cv::imencode(".png", image, buf)) throw Error(path + ": PNG encoding failed");
  core::writeFileAtomically<Error>(path, std::string_view(reinterpret_cast<const char*>(buf.data()), buf.size()));
}

}  // namespace drqn::sim

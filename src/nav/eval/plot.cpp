#include "drqn/nav/eval/plot.hpp"

#include "drqn/nav/train/trainer.hpp"
#include "drqn/sim/render.hpp"

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace drqn::nav {

CurveSeries seriesFromLogs(const std::string& label, const std::vector<EpisodeLog>& episodes,
                           const std::vector<EvalLog>& evals) {
  CurveSeries s;
  s.label = label;
  for (const auto& e : episodes) {
    s.steps.push_back(static_cast<double>(e.env_steps));
    s.returns.push_back(e.episode_return);
    s.successes.push_back(e.success ? 1.0 : 0.0);
    s.levels.push_back(e.level);
  }
  for (const auto& e : evals) {
    s.eval_steps.push_back(static_cast<double>(e.env_steps));
    s.eval_success.push_back(e.metrics.success_rate);
  }
  return s;
}

CurveSeries readRun(const std::string& dir, const std::string& label) {
  namespace fs = std::filesystem;
  CurveSeries s;
  s.label = label;
  const fs::path log = fs::path(dir) / "log.csv";
  std::ifstream f(log);
  if (!f) throw Error(log.string() + ": no such file");
  std::string line;
  std::getline(f, line);
  if (line.rfind("env_steps,episode,level,return,success", 0) != 0) {
    throw Error(log.string() + ": not a drqn-train log (header '" + line.substr(0, 40) + "')");
  }
  int n = 1;
  while (std::getline(f, line)) {
    ++n;
    if (line.empty()) continue;
    std::vector<std::string> c;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) c.push_back(cell);
    if (c.size() < 5) throw Error(log.string() + ":" + std::to_string(n) + ": too few columns");
    s.steps.push_back(std::strtod(c[0].c_str(), nullptr));
    s.levels.push_back(std::atoi(c[2].c_str()));
    s.returns.push_back(std::strtod(c[3].c_str(), nullptr));
    s.successes.push_back(c[4] == "1" ? 1.0 : 0.0);
  }
  std::ifstream ev(fs::path(dir) / "eval.csv");
  if (ev) {
    std::getline(ev, line);
    while (std::getline(ev, line)) {
      std::vector<std::string> c;
      std::stringstream ss(line);
      std::string cell;
      while (std::getline(ss, cell, ',')) c.push_back(cell);
      if (c.size() < 5) continue;
      s.eval_steps.push_back(std::strtod(c[0].c_str(), nullptr));
      s.eval_success.push_back(std::strtod(c[4].c_str(), nullptr));
    }
  }
  return s;
}

namespace {

std::vector<double> movingAverage(const std::vector<double>& v, int window) {
  std::vector<double> out(v.size());
  double sum = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    sum += v[i];
    if (i >= static_cast<std::size_t>(window)) sum -= v[i - window];
    out[i] = sum / static_cast<double>(std::min<std::size_t>(i + 1, window));
  }
  return out;
}

const cv::Scalar kColors[] = {{180, 60, 30}, {40, 120, 230}, {60, 160, 60}, {150, 60, 170}, {30, 30, 200}, {120, 120, 0}};

struct Panel {
  cv::Rect area;
  double x0, x1, y0, y1;
  cv::Point map(double x, double y) const {
    const double fx = (x - x0) / std::max(1e-12, x1 - x0), fy = (y - y0) / std::max(1e-12, y1 - y0);
    return {area.x + static_cast<int>(std::lround(fx * area.width)),
            area.y + area.height - static_cast<int>(std::lround(fy * area.height))};
  }
};

std::string shortNumber(double v) {
  char buf[32];
  if (std::fabs(v) >= 1e6) std::snprintf(buf, sizeof buf, "%.1fM", v / 1e6);
  else if (std::fabs(v) >= 1e3) std::snprintf(buf, sizeof buf, "%.4gk", v / 1e3);
  else std::snprintf(buf, sizeof buf, "%.3g", v);
  return buf;
}

void drawAxes(cv::Mat& img, const Panel& p, const std::string& title, int ticks_y) {
  cv::rectangle(img, p.area, {90, 90, 90}, 1);
  cv::putText(img, title, {p.area.x, p.area.y - 8}, cv::FONT_HERSHEY_SIMPLEX, 0.55, {20, 20, 20}, 1, cv::LINE_AA);
  for (int i = 0; i <= 5; ++i) {
    const double x = p.x0 + (p.x1 - p.x0) * i / 5.0;
    const cv::Point a = p.map(x, p.y0);
    cv::line(img, a, {a.x, p.area.y}, {225, 225, 225}, 1);
    cv::putText(img, shortNumber(x), {a.x - 15, a.y + 18}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {60, 60, 60}, 1, cv::LINE_AA);
  }
  for (int i = 0; i <= ticks_y; ++i) {
    const double y = p.y0 + (p.y1 - p.y0) * i / ticks_y;
    const cv::Point a = p.map(p.x0, y);
    cv::line(img, a, {p.area.x + p.area.width, a.y}, {225, 225, 225}, 1);
    cv::putText(img, shortNumber(y), {a.x - 55, a.y + 5}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {60, 60, 60}, 1, cv::LINE_AA);
  }
}

void polyline(cv::Mat& img, const Panel& p, const std::vector<double>& x, const std::vector<double>& y,
              const cv::Scalar& color, int thickness) {
  std::vector<cv::Point> pts;
  const std::size_t stride = std::max<std::size_t>(1, x.size() / 2000);
  for (std::size_t i = 0; i < x.size(); i += stride) pts.push_back(p.map(x[i], y[i]));
  if (pts.size() >= 2) cv::polylines(img, pts, false, color, thickness, cv::LINE_AA);
}

constexpr double kLegendScale = 0.5;
constexpr int kSwatch = 25, kSwatchGap = 5, kEntryGap = 20, kRowHeight = 20;

}  // namespace

std::vector<cv::Rect> legendBoxes(const std::vector<std::string>& labels, int left, int top, int width) {
  std::vector<cv::Rect> boxes;
  int x = left, y = top;
  for (const auto& label : labels) {
    int baseline = 0;
    const cv::Size text = cv::getTextSize(label, cv::FONT_HERSHEY_SIMPLEX, kLegendScale, 1, &baseline);
    const int w = kSwatch + kSwatchGap + text.width;
    if (x > left && x + w > left + width) x = left, y += kRowHeight;
    boxes.emplace_back(x, y, w, kRowHeight - 4);
    x += w + kEntryGap;
  }
  return boxes;
}

cv::Mat plotCurves(const std::vector<CurveSeries>& runs, int window, int width, int height) {
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  double xmax = 1, rmin = 0, rmax = 1;
  std::vector<std::vector<double>> smooth_r, smooth_s;
  for (const auto& r : runs) {
    if (!r.steps.empty()) xmax = std::max(xmax, r.steps.back());
    smooth_r.push_back(movingAverage(r.returns, window));
    smooth_s.push_back(movingAverage(r.successes, window));
    for (double v : smooth_r.back()) rmin = std::min(rmin, v), rmax = std::max(rmax, v);
  }
  const int left = 80, right = 20, top = 40, gap = 70, bottom = 60;
  const int ph = (height - top - gap - bottom) / 2;
  const double pad = 0.05 * (rmax - rmin + 1);
  Panel ret{{left, top, width - left - right, ph}, 0, xmax, rmin - pad, rmax + pad};
  Panel suc{{left, top + ph + gap, width - left - right, ph}, 0, xmax, 0.0, 1.0};
  drawAxes(img, ret, "episode return (moving average over " + std::to_string(window) + " episodes)", 4);
  drawAxes(img, suc, "success rate: training episodes (line), held-out evaluation (dots)", 5);
  cv::putText(img, "environment steps", {width / 2 - 70, height - 12}, cv::FONT_HERSHEY_SIMPLEX, 0.5,
              {40, 40, 40}, 1, cv::LINE_AA);
  if (!runs.empty()) {
    const auto& r0 = runs.front();
    // Episodes begun before a level-up may end after it: mark the first episode of each new level.
    int highest = r0.levels.empty() ? 0 : r0.levels.front();
    for (std::size_t i = 1; i < r0.levels.size(); ++i) {
      if (r0.levels[i] <= highest) continue;
      highest = r0.levels[i];
      for (const Panel* p : {&ret, &suc}) {
        const cv::Point a = p->map(r0.steps[i], p->y0), b = p->map(r0.steps[i], p->y1);
        for (int y = b.y; y < a.y; y += 8) cv::line(img, {a.x, y}, {a.x, std::min(a.y, y + 4)}, {0, 140, 255}, 1);
      }
      cv::putText(img, "L" + std::to_string(r0.levels[i]), ret.map(r0.steps[i], ret.y1) + cv::Point(3, 14),
                  cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 110, 230}, 1, cv::LINE_AA);
    }
  }
  std::vector<std::string> labels;
  for (const auto& r : runs) labels.push_back(r.label);
  const std::vector<cv::Rect> legend = legendBoxes(labels, left + 10, top + 8, width - left - right - 20);
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const cv::Scalar color = kColors[k % 6];
    polyline(img, ret, runs[k].steps, smooth_r[k], color, 2);
    polyline(img, suc, runs[k].steps, smooth_s[k], color, 2);
  }
  // The legend over the lines, each entry on white.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    cv::rectangle(img, legend[k] + cv::Size(6, 2) - cv::Point(3, 1), {255, 255, 255}, cv::FILLED);
    const cv::Point mid(legend[k].x, legend[k].y + legend[k].height / 2);
    cv::line(img, mid, mid + cv::Point(kSwatch, 0), kColors[k % 6], 3);
    cv::putText(img, runs[k].label, mid + cv::Point(kSwatch + kSwatchGap, 5), cv::FONT_HERSHEY_SIMPLEX, kLegendScale,
                {20, 20, 20}, 1, cv::LINE_AA);
  }
  // The evaluations over every line, ringed so that a dot on a line of its own colour shows.
  for (std::size_t k = 0; k < runs.size(); ++k) {
    for (std::size_t i = 0; i < runs[k].eval_steps.size(); ++i) {
      const cv::Point c = suc.map(runs[k].eval_steps[i], runs[k].eval_success[i]);
      cv::circle(img, c, 5, {20, 20, 20}, cv::FILLED, cv::LINE_AA);
      cv::circle(img, c, 4, kColors[k % 6], cv::FILLED, cv::LINE_AA);
    }
  }
  return img;
}

void writeCurvePng(const std::string& path, const std::vector<CurveSeries>& runs, int window) {
  sim::writeImagePng(path, plotCurves(runs, window));
}

}  // namespace drqn::nav

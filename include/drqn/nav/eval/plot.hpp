/// @file plot.hpp  Learning curves (the paper's Fig. 4): episode return and success rate
/// against environment steps, smoothed, with the curriculum's level changes and the held-out
/// evaluations marked. Used by drqn-train (curve.png) and drqn-plot.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace drqn::nav {

struct EpisodeLog;
struct EvalLog;

/// One run's curves.
struct CurveSeries {
  std::string label;
  std::vector<double> steps, returns, successes;  ///< per training episode
  std::vector<int> levels;                        ///< per training episode
  std::vector<double> eval_steps, eval_success;   ///< held-out evaluations
};

CurveSeries seriesFromLogs(const std::string& label, const std::vector<EpisodeLog>& episodes,
                           const std::vector<EvalLog>& evals);
/// Reads DIR/log.csv (and DIR/eval.csv when present), as drqn-train writes them. Throws Error
/// naming the file when it is missing or malformed.
CurveSeries readRun(const std::string& dir, const std::string& label);

/// Where plotCurves() puts each run's legend entry (a colour swatch and its label): left to right
/// from (left, top), each as wide as its label's text, a new row when the next entry would pass
/// left + width.
std::vector<cv::Rect> legendBoxes(const std::vector<std::string>& labels, int left, int top, int width);

/// Two panels (return, success rate) of width x height pixels, BGR. Moving averages over
/// `window` episodes; level changes of the first series as dashed lines; the held-out
/// evaluations as ringed dots over every run's lines.
cv::Mat plotCurves(const std::vector<CurveSeries>& runs, int window = 100, int width = 1000,
                   int height = 700);
/// plotCurves() written as PNG (atomically).
void writeCurvePng(const std::string& path, const std::vector<CurveSeries>& runs, int window = 100);

}  // namespace drqn::nav

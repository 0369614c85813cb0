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

/// Two panels (return, success rate) of width x height pixels, BGR. Moving averages over
/// `window` episodes; level changes of the first series as dashed lines.
cv::Mat plotCurves(const std::vector<CurveSeries>& runs, int window = 100, int width = 1000,
                   int height = 700);
/// plotCurves() written as PNG (atomically).
void writeCurvePng(const std::string& path, const std::vector<CurveSeries>& runs, int window = 100);

}  // namespace drqn::nav

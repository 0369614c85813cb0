// drqn-plot: learning curves of one or several drqn-train runs on one PNG (the paper's Fig. 4).
#include "drqn/core/files.hpp"
#include "drqn/nav/eval/plot.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/version.hpp"

#include "common/cli_checks.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>

int main(int argc, char** argv) {
  CLI::App app{"drqn-plot: episode return and success rate against environment steps for one or\n"
               "several training runs (directories holding log.csv), on one PNG."};
  app.set_version_flag("--version", DRQN_VERSION_STRING);
  std::vector<std::string> runs, labels;
  std::string out;
  int window = 100;
  app.add_option("RUN", runs, "training output directories")->required();
  app.add_option("--out", out, "output PNG")->required();
  app.add_option("--labels", labels, "one label per run (default: directory names)")->delimiter(',');
  app.add_option("--window", window, "moving-average window, episodes")->check(drqn::tools::atLeast(1))
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    if (!labels.empty() && labels.size() != runs.size()) {
      throw drqn::nav::Error("--labels has " + std::to_string(labels.size()) + " names for " +
                             std::to_string(runs.size()) + " runs");
    }
    std::vector<drqn::core::NamedPath> inputs;
    for (const auto& r : runs) {
      inputs.push_back({"RUN's log.csv", (std::filesystem::path(r) / "log.csv").string()});
      inputs.push_back({"RUN's eval.csv", (std::filesystem::path(r) / "eval.csv").string()});
    }
    drqn::core::refuseInputAsOutput({"--out", out}, inputs);
    drqn::core::checkWritable({"--out", out});
    std::vector<drqn::nav::CurveSeries> series;
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const std::string label =
          labels.empty() ? std::filesystem::path(runs[i]).filename().string() : labels[i];
      series.push_back(drqn::nav::readRun(runs[i], label));
    }
    drqn::nav::writeCurvePng(out, series, window);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "drqn-plot: %s\n", e.what());
    return 1;
  }
  return 0;
}

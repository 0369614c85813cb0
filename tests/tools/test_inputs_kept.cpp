// No tool overwrites its own input: an output path that names an input (directly, through
// "./", a symlink or a hard link), an output folder holding or inside an input, and an output
// that cannot be written are refused before any work, with the input unchanged.
#include "run.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace {

namespace fs = std::filesystem;
using drqn::test::run;
using drqn::test::slurp;

const std::string kSim = DRQN_SIM_EXE;
const std::string kCostmap = DRQN_COSTMAP_EXE;
const std::string kEval = DRQN_EVAL_EXE;
const std::string kPlot = DRQN_PLOT_EXE;
const std::string kTrain = DRQN_TRAIN_EXE;
const std::string kRun = DRQN_RUN_EXE;
const std::string kModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";
const std::string kTiny = std::string(DRQN_SOURCE_DIR) + "/data/configs/tiny.yaml";

fs::path freshDir(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / ("inputs_kept_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// Runs `command`, expecting a refusal that mentions `part`, with `input` byte for byte unchanged.
void expectRefused(const std::string& command, const fs::path& input, const std::string& part) {
  const std::string before = slurp(input);
  ASSERT_FALSE(before.empty()) << input;
  const auto r = run(command);
  EXPECT_EQ(r.exit_code, 1) << command << "\n" << r.output;
  EXPECT_TRUE(has(r.output, part)) << command << "\n" << r.output;
  EXPECT_EQ(slurp(input), before) << input << " changed by " << command;
}

}  // namespace

TEST(InputsKept, CostmapAndSimRefuseAnOutputThatIsTheirInput) {
  const fs::path d = freshDir("costmap_sim");
  const std::string pcd = (d / "x.pcd").string(), yaml = (d / "x.yaml").string();
  ASSERT_EQ(run(kSim + " cloud --random 1 --out " + pcd).exit_code, 0);
  ASSERT_EQ(run(kSim + " scenario --random 1 --out " + yaml).exit_code, 0);
  fs::create_symlink(pcd, d / "link.png");
  fs::create_hard_link(yaml, d / "hard.yaml");
  expectRefused(kCostmap + " " + pcd + " " + pcd, pcd, "refusing to overwrite an input");
  expectRefused(kCostmap + " " + pcd + " " + (d / "." / "link.png").string(), pcd, "is IN '" + pcd + "'");
  expectRefused(kSim + " depth --scenario " + yaml + " --out " + yaml, yaml, "--out '" + yaml + "' is --scenario");
  expectRefused(kSim + " topview --scenario " + yaml + " --out " + (d / "hard.yaml").string(), yaml, "--scenario");
  fs::create_directories(d / "r2");
  fs::copy_file(yaml, d / "r2" / "steps.csv");
  expectRefused(kSim + " rollout --scenario " + (d / "r2" / "steps.csv").string() + " --actions 1 --out " +
                    (d / "r2").string(),
                d / "r2" / "steps.csv", "--out's steps.csv");
  // A rollout written where an earlier one with frames was: one rollout's files, no temporary.
  const fs::path roll = d / "roll";
  ASSERT_EQ(run(kSim + " rollout --random 1 --actions 24,24,24 --frames --out " + roll.string()).exit_code, 0);
  ASSERT_TRUE(fs::exists(roll / "frame_003.png"));
  ASSERT_EQ(run(kSim + " rollout --random 1 --actions 24 --out " + roll.string()).exit_code, 0);
  EXPECT_FALSE(fs::exists(roll / "frame_000.png"));
  EXPECT_EQ(std::distance(fs::directory_iterator(roll), fs::directory_iterator()), 3);  // steps.csv, 2 PNGs
  std::size_t in_d = 0;
  for (const auto& e : fs::directory_iterator(d)) in_d += e.path().filename().string()[0] == '.';
  EXPECT_EQ(in_d, 0u) << "a temporary folder was left in " << d;
}

TEST(InputsKept, EvalChecksItsOutputsBeforeTheEpisodes) {
  const fs::path d = freshDir("eval");
  const std::string model = (d / "m.bin").string(), yaml = (d / "s.yaml").string();
  fs::copy_file(kModel, model);
  ASSERT_EQ(run(kSim + " scenario --random 1 --out " + yaml).exit_code, 0);
  const std::string base = kEval + " --model " + model + " --scenario " + yaml + " --quiet";
  expectRefused(base + " --episodes 1 --json " + model, model, "--json '" + model + "' is --model");
  expectRefused(base + " --episodes 1 --failures " + yaml, yaml, "--failures '" + yaml + "' is --scenario");
  const auto r = run(base + " --episodes 200 --json /proc/drqn-eval.json");
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(has(r.output, "--json '/proc/drqn-eval.json': cannot create a file there")) << r.output;
  EXPECT_FALSE(has(r.output, "SR")) << "episodes ran before the output was checked:\n" << r.output;
  const auto f = run(base + " --episodes 1 --json " + d.string());
  EXPECT_TRUE(has(f.output, "is a folder, not a file")) << f.output;
}

TEST(InputsKept, PlotAndTrainRefuseToOverwriteTheRunsFiles) {
  const fs::path d = freshDir("plot_train");
  fs::create_directories(d / "run");
  std::ofstream(d / "run" / "log.csv") << "env_steps,episode\n1,1\n";
  expectRefused(kPlot + " " + (d / "run").string() + " --out " + (d / "run" / "log.csv").string(), d / "run" / "log.csv",
                "--out '" + (d / "run" / "log.csv").string() + "' is RUN's log.csv");
  fs::copy_file(kTiny, d / "run" / "model.bin");
  expectRefused(kTrain + " --config " + (d / "run" / "model.bin").string() + " --out " + (d / "run").string() + " --quiet",
                d / "run" / "model.bin", "is --config");
  // A run that cannot start leaves no folder.
  const auto r = run(kTrain + " --config " + kTiny + " --init " + (d / "run" / "log.csv").string() + " --out " +
                     (d / "new").string() + " --quiet");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_FALSE(fs::exists(d / "new")) << r.output;
}

TEST(InputsKept, RunNeverReplacesAFolderHoldingItsRecording) {
  const fs::path d = freshDir("run");
  const std::string rec = (d / "rec").string();
  ASSERT_EQ(run(kSim + " record --random 3 --greedy --max-steps 4 --out " + rec).exit_code, 0);
  const std::string base = kRun + " --model " + kModel + " --recording " + rec + " --no-video --overwrite --out ";
  expectRefused(base + rec, d / "rec" / "poses.csv", "holds or is inside --recording");
  expectRefused(base + rec + "/frames", d / "rec" / "frames" / "000000.pcd", "holds or is inside --recording");
  expectRefused(base + d.string(), d / "rec" / "actions.csv", "holds or is inside --recording");
  const auto ok = run(base + (d / "out").string());
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_TRUE(fs::exists(d / "out" / "commands.csv"));
}

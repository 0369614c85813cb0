// The drivers' refusals of a bad number name the option and state the bound in words; a negative
// seed or an out-of-range level is refused, not wrapped or accepted.
#include "run.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <fstream>

namespace {

using drqn::test::run;

const std::string kSim = DRQN_SIM_EXE;
const std::string kEval = DRQN_EVAL_EXE;
const std::string kTrain = DRQN_TRAIN_EXE;
const std::string kModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";
const std::string kTiny = std::string(DRQN_SOURCE_DIR) + "/data/configs/tiny.yaml";

// The command fails, its output holds `line`, and no number of 20 digits or more appears.
void expectRefusal(const std::string& command, const std::string& line) {
  const auto r = run(command);
  EXPECT_NE(r.exit_code, 0) << command;
  EXPECT_NE(r.output.find(line), std::string::npos) << command << "\n" << r.output;
  EXPECT_EQ(r.output.find("00000000000000000000"), std::string::npos) << r.output;
}

}  // namespace

TEST(CliErrors, BoundsAreStatedInWords) {
  const std::string eval = kEval + " --model " + kModel + " --scenario random";
  expectRefusal(eval + " --seed -1", "--seed: must be a whole number 0 or more, got '-1'");
  expectRefusal(eval + " --episodes 0", "--episodes: must be at least 1, got 0");
  expectRefusal(eval + " --episodes 1 --level 99", "--level 99: the random family's levels are 0 to 4");
  expectRefusal(kSim + " depth --random 1 --level 99 --out x.png", "--level 99: the random family's levels are 0 to 4");
  expectRefusal(kSim + " depth --random -2 --out x.png", "--random: must be a whole number 0 or more, got '-2'");
  expectRefusal(kTrain + " --config " + kTiny + " --out x --max-wall-s -3", "--max-wall-s: must be at least 0, got -3");
  expectRefusal(kTrain + " --config " + kTiny + " --out x --seed -1", "--seed: must be a whole number 0 or more");
}

TEST(CliErrors, AnUnreachableGoalIsAWarningAndUnderStrictARefusal) {
  const std::string walled = (drqn::test::tempDir() / "walled.yaml").string();
  std::ofstream(walled) << "format: drqn-scenario/1\narena: {size: [6, 6]}\nstart: {x: -2, y: 0}\ngoal: {x: 2, y: 0}\n"
                           "obstacles:\n  - {type: box, center: [0, 0], size: [0.2, 6], height: 1}\n";
  const std::string eval = kEval + " --model " + kModel + " --scenario " + walled + " --episodes 1 --quiet";
  const auto warned = run(eval);
  EXPECT_EQ(warned.exit_code, 0) << warned.output;
  EXPECT_NE(warned.output.find("drqn-eval: warning: " + walled + ": no collision-free path from the start to the goal"),
            std::string::npos)
      << warned.output;
  expectRefusal(eval + " --strict", walled + ": no collision-free path from the start to the goal for the robot's body (--strict)");
  const auto open = run(kEval + " --model " + kModel + " --scenario " + std::string(DRQN_SOURCE_DIR) +
                        "/data/scenarios/office_1.yaml --episodes 1 --quiet --strict");
  EXPECT_EQ(open.exit_code, 0) << open.output;
  EXPECT_EQ(open.output.find("warning"), std::string::npos) << open.output;
}

TEST(CliErrors, OracleKeysNeedTheOracle) {
  const std::string eval = kEval + " --policy greedy --controller none --scenario office --episodes 1 --quiet";
  expectRefusal(eval + " --set oracle.lookahead=0.5", "oracle keys need --policy oracle or --oracle-agreement");
  const auto beside = run(eval + " --oracle-agreement --set oracle.lookahead=0.5");
  EXPECT_EQ(beside.exit_code, 0) << beside.output;
  EXPECT_NE(beside.output.find("the policy's action against the oracle's at the same state"), std::string::npos)
      << beside.output;
  EXPECT_NE(beside.output.find("  office: "), std::string::npos) << beside.output;
}

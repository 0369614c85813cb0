// drqn-train and drqn-eval under mpirun (docs/scale-out.md): a learner with two actors, resumed
// with one; the sharded evaluation against one process; a lost actor. Open MPI is run as root
// in CI, on two cores: --allow-run-as-root --oversubscribe.
#include "run.hpp"
#include "temp_dir.hpp"

#include "drqn/nav/train/train_config.hpp"
#include "drqn/rl/network.hpp"
#include "drqn/rl/serialize.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using drqn::test::run;
using drqn::test::slurp;

const std::string kTrain = DRQN_TRAIN_EXE;
const std::string kEval = DRQN_EVAL_EXE;
const std::string kMpirun = std::string(DRQN_MPIEXEC) + " --allow-run-as-root --oversubscribe";
const std::string kTiny = std::string(DRQN_SOURCE_DIR) + "/data/configs/tiny.yaml";

fs::path freshDir(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

// log.csv's rank column: episodes per rank.
std::map<int, int> episodesByRank(const fs::path& log) {
  std::map<int, int> n;
  std::istringstream lines(slurp(log));
  std::string line;
  std::getline(lines, line);
  EXPECT_NE(line.find(",mean_q,rank,wall_s"), std::string::npos) << line;
  while (std::getline(lines, line)) {
    std::vector<std::string> cells;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) cells.push_back(c);
    if (cells.size() == 13) ++n[std::stoi(cells[11])];
  }
  return n;
}

long long stateSteps(const fs::path& dir) {
  const std::string s = slurp(dir / "trainer_state.yaml");
  const auto at = s.find("env_steps: ");
  return at == std::string::npos ? -1 : std::stoll(s.substr(at + 11));
}

TEST(Mpi, ThreeRanksTrainAndTheRunResumesWithTwo) {
  const fs::path d = freshDir("mpi_train") / "run";
  const std::string train = kTrain + " --config " + kTiny + " --out " + d.string() + " --threads 1 --quiet";
  const auto r = run(kMpirun + " -np 3 " + train + " --total-steps 800");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Every episode in the replay (one log row each) came from an actor, from both of them.
  const auto ranks = episodesByRank(d / "log.csv");
  EXPECT_EQ(ranks.count(0), 0u);
  EXPECT_GT(ranks.count(1) ? ranks.at(1) : 0, 0);
  EXPECT_GT(ranks.count(2) ? ranks.at(2) : 0, 0);
  EXPECT_GE(stateSteps(d), 800);
  // The learner updated the weights it started from.
  const drqn::nav::TrainConfig config = drqn::nav::TrainConfig::load(kTiny);
  const drqn::rl::Network<float> initial(config.networkConfig(), config.seed);
  const drqn::rl::Network<float> trained = drqn::rl::loadModel((d / "model.bin").string());
  ASSERT_EQ(initial.parameterCount(), trained.parameterCount());
  double change = 0;
  const auto a = initial.parameters(), b = trained.parameters();
  for (std::size_t i = 0; i < a.size(); ++i) change += (a[i]->value - b[i]->value).cwiseAbs().sum();
  EXPECT_GT(change, 0.0);
  // Each actor slot's next episode is kept for the resume.
  const std::string state = slurp(d / "trainer_state.yaml");
  EXPECT_NE(state.find("1.0:"), std::string::npos) << state;
  EXPECT_NE(state.find("2.3:"), std::string::npos) << state;

  // Resumed with one actor: it continues where the run stopped.
  const std::size_t rows = ranks.at(1) + ranks.at(2);
  const auto r2 = run(kMpirun + " -np 2 " + train + " --resume --total-steps 1400");
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  const auto after = episodesByRank(d / "log.csv");
  EXPECT_EQ(after.at(2), ranks.at(2));
  EXPECT_GT(after.at(1), ranks.at(1));
  EXPECT_GT(static_cast<std::size_t>(after.at(1) + after.at(2)), rows);
  EXPECT_GE(stateSteps(d), 1400);
}

TEST(Mpi, ShardedEvaluationEqualsOneProcess) {
  const fs::path d = freshDir("mpi_eval");
  // The hybrid stack around the shipped model, with the perception audit and pictures: every
  // field of every episode crosses the ranks.
  const std::string args = " --model " + std::string(DRQN_SOURCE_DIR) +
                           "/data/models/drqn.bin --controller hybrid --scenario all --episodes 5 --seed 1000 "
                           "--perception-report --threads 1 --quiet";
  const auto one = run(kEval + args + " --json " + (d / "one.json").string() + " --failures " +
                       (d / "one.csv").string() + " --trajectories " + (d / "one").string());
  ASSERT_EQ(one.exit_code, 0) << one.output;
  const auto three = run(kMpirun + " -np 3 " + kEval + args + " --json " + (d / "three.json").string() +
                         " --failures " + (d / "three.csv").string() + " --trajectories " + (d / "three").string());
  ASSERT_EQ(three.exit_code, 0) << three.output;
  EXPECT_EQ(one.output, three.output);
  EXPECT_EQ(slurp(d / "one.json"), slurp(d / "three.json"));
  EXPECT_EQ(slurp(d / "one.csv"), slurp(d / "three.csv"));
  std::set<std::string> pictures;
  for (const auto& e : fs::directory_iterator(d / "one")) {
    pictures.insert(e.path().filename().string());
    EXPECT_EQ(slurp(e.path()), slurp(d / "three" / e.path().filename())) << e.path();
  }
  EXPECT_EQ(pictures.size(), static_cast<std::size_t>(std::distance(fs::directory_iterator(d / "three"), {})));
  EXPECT_FALSE(pictures.empty());
}

// An actor lost mid-run: `signal` is sent to rank 2 once the run is under way.
void expectLostActor(const std::string& signal, const std::string& name) {
  const fs::path base = freshDir("mpi_lost_" + name);
  const fs::path d = base / "run";
  const fs::path config = base / "long.yaml";
  std::ofstream(config) << "inherit: " << kTiny << "\ntrain:\n  total_env_steps: 10000000\n  eval_every: 0\n"
                        << "  checkpoint_every: 0\n  actor_timeout_s: 5\n";
  // mpirun sends SIGTERM to every rank when one dies and SIGKILL after
  // odls_base_sigkill_timeout: 10 s give the learner time for its checkpoint.
  const std::string script =
      kMpirun + " --mca odls_base_sigkill_timeout 10 -np 3 " + kTrain + " --config " + config.string() + " --out " +
      d.string() + " --threads 1 --quiet & m=$!; "
      "for i in $(seq 300); do [ -f '" + d.string() + "/config.yaml' ] && break; sleep 0.1; done; sleep 2; "
      "for i in $(seq 100); do for e in /proc/[0-9]*; do "
      "if grep -qzF -- '" + d.string() + "' $e/cmdline 2>/dev/null && grep -qzx OMPI_COMM_WORLD_RANK=2 $e/environ 2>/dev/null; "
      "then kill -" + signal + " ${e#/proc/} && break 2; fi; done; sleep 0.1; done; "
      "wait $m; rc=$?; echo mpirun-exit=$rc; exit $rc";
  std::ofstream(base / "lose.sh") << script << "\n";
  const auto r = run("bash " + (base / "lose.sh").string());
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("rank 2"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::exists(d / "checkpoint.bin")) << r.output;
  EXPECT_FALSE(fs::exists(d / "checkpoint.bin.tmp")) << r.output;
  const long long steps = stateSteps(d);
  EXPECT_GT(steps, 0);
  // The resumed run continues from that checkpoint, with one actor.
  const auto r2 = run(kMpirun + " -np 2 " + kTrain + " --config " + config.string() + " --out " + d.string() +
                      " --threads 1 --quiet --resume --total-steps " + std::to_string(steps + 300));
  ASSERT_EQ(r2.exit_code, 0) << r2.output;
  EXPECT_GE(stateSteps(d), steps + 300);
}

// A sender killed after its message's header arrived and before its body crossed: the receive
// never completes, and the abandon test is what ends it (tests/tools/mpi_abandon_probe.cpp).
TEST(Mpi, AReceiveFromAKilledSenderIsGivenUp) {
  const auto r = run(kMpirun + " --mca odls_base_sigkill_timeout 10 -np 2 " + std::string(DRQN_ABANDON_PROBE));
  EXPECT_NE(r.output.find("given up: a message from rank 1 was given up after 1."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("(source 1)"), std::string::npos) << r.output;
}

TEST(Mpi, AKilledActorStopsTheRunWithACheckpoint) { expectLostActor("KILL", "killed"); }
TEST(Mpi, AHungActorStopsTheRunWithACheckpointNamingIt) { expectLostActor("STOP", "hung"); }

}  // namespace

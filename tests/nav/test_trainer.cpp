#include "drqn/nav/train/trainer.hpp"

#include "drqn/nav/control/dwa.hpp"
#include "drqn/nav/train/oracle.hpp"

#include "drqn/rl/serialize.hpp"
#include "drqn/sim/vector_env.hpp"
#include "config_message.hpp"
#include "network_values.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

namespace drqn::nav {
namespace {

namespace fs = std::filesystem;

TrainConfig tinyConfig() {
  return TrainConfig::load(std::string(DRQN_SOURCE_DIR) + "/data/configs/tiny.yaml");
}

fs::path freshDir(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / ("drqn_test_trainer_" + name);
  fs::remove_all(d);
  return d;
}

std::string bytesOf(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

using drqn::test::configMessage;

TEST(TrainConfig, TinyConfigLoads) {
  const TrainConfig c = tinyConfig();
  EXPECT_EQ(c.agent.network.lstm_hidden, 64);
  EXPECT_EQ(c.train.num_envs, 4);
  EXPECT_DOUBLE_EQ(c.train.reward_scale, 0.01);
}

TEST(TrainConfig, BadValuesNameTheKey) {
  EXPECT_NE(configMessage("{agent: {learning_rte: 0.1}}").find("agent.learning_rte"), std::string::npos);
  EXPECT_NE(configMessage("{agent: {learning_rate: -0.1}}").find("agent.learning_rate"), std::string::npos);
  EXPECT_NE(configMessage("{agent: {batch_size: 0}}").find("agent.batch_size"), std::string::npos);
  EXPECT_NE(configMessage("{agent: {learning_rate_final: 0}}").find("agent.learning_rate_final"), std::string::npos);
  EXPECT_NE(configMessage("{agent: {learning_rate_decay_updates: -5}}").find("agent.learning_rate_decay_updates"),
            std::string::npos);
  EXPECT_EQ(configMessage("{agent: {learning_rate_final: 5.0e-5, learning_rate_decay_updates: 50000}}"), "no error");
  EXPECT_NE(configMessage("{agent: {batch_size: 64, replay_capacity: 10}}").find("agent.replay_capacity"),
            std::string::npos);
  EXPECT_NE(configMessage("{agent: {gamma: fast}}").find("agent.gamma"), std::string::npos);
  EXPECT_NE(configMessage("{train: {num_envs: 0}}").find("train.num_envs"), std::string::npos);
  EXPECT_NE(configMessage("{network: resnet}").find("network"), std::string::npos);
  EXPECT_NE(configMessage("{speed: 3}").find("speed"), std::string::npos);
  EXPECT_NE(configMessage("{env: {max_stepz: 3}}").find("max_stepz"), std::string::npos);
  EXPECT_NE(configMessage("{train: {office_share: -0.1}}").find("train.office_share"), std::string::npos);
  EXPECT_NE(configMessage("{train: {coffee_share: 1.5}}").find("train.coffee_share"), std::string::npos);
  EXPECT_NE(configMessage("{train: {office_share: 0.5, coffee_share: 0.5}}").find("below 1"), std::string::npos);
  EXPECT_NE(configMessage("{train: {office_share: 0.2}, env: {scenario: {family: office}}}").find("train.office_share"),
            std::string::npos);
  EXPECT_EQ(configMessage("{train: {office_share: 0.2, coffee_share: 0.3}}"), "no error");
  EXPECT_NE(configMessage("{train: {mix_after_curriculum: true}}").find("train.mix_after_curriculum"), std::string::npos);
  EXPECT_NE(configMessage("{train: {eval_families: [random, random]}}").find("twice"), std::string::npos);
  EXPECT_NE(configMessage("{tracker: {enabled: true}}").find("tracker.enabled"), std::string::npos);
  EXPECT_NE(configMessage("{tracker: {speed: 0.5}}").find("speed"), std::string::npos);
  EXPECT_EQ(configMessage("{waypoints: {enabled: true}, tracker: {enabled: true, horizon: 1.5}}"), "no error");
  EXPECT_NE(configMessage("{train: {eval_families: [random, kitchen]}}").find("train.eval_families"), std::string::npos);
  EXPECT_NE(configMessage("{train: {eval_families: office}}").find("train.eval_families"), std::string::npos);
  EXPECT_NE(configMessage("{train: {timeout_replay_steps: -1}}").find("train.timeout_replay_steps"), std::string::npos);
  EXPECT_NE(configMessage("{algorithm: ppo, network: ppo3, train: {timeout_replay_steps: 50}}").find("dqn only"),
            std::string::npos);
  EXPECT_EQ(configMessage("{train: {office_share: 0.2, mix_after_curriculum: true, eval_families: [coffee, office]}}"),
            "no error");
}

TEST(TrainConfig, MirrorUsesTheRobotsMirrorTable) {
  EXPECT_TRUE(TrainConfig::fromYaml(YAML::Load("{}")).dqnAgent().mirror_actions.empty());
  const rl::DqnConfig a = TrainConfig::fromYaml(YAML::Load("{agent: {mirror: 0.5}}")).dqnAgent();
  EXPECT_DOUBLE_EQ(a.mirror, 0.5);
  ASSERT_EQ(a.mirror_actions.size(), 28u);
  for (int v = 0; v < 4; ++v)
    for (int w = 0; w < 7; ++w) EXPECT_EQ(a.mirror_actions[static_cast<std::size_t>(7 * v + w)], 7 * v + 6 - w);
  for (const char* bad : {"{agent: {mirror: 1.5}}", "{agent: {mirror: 0.5, stored_state: true}}"}) {
    try {
      TrainConfig::fromYaml(YAML::Load(bad));
      ADD_FAILURE() << bad;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("agent.mirror"), std::string::npos) << e.what();
    }
  }
}

TEST(TrainConfig, MixingAfterTheCurriculumWaitsForTheFinalLevel) {
  TrainConfig c = TrainConfig::fromYaml(YAML::Load("{train: {office_share: 0.25, coffee_share: 0.25}}"));
  const int last = c.env.scenario.random.finalLevel();
  ASSERT_GT(last, 0);
  EXPECT_TRUE(c.mixesFamilies(0));
  c.train.mix_after_curriculum = true;
  EXPECT_FALSE(c.mixesFamilies(0));
  EXPECT_FALSE(c.mixesFamilies(last - 1));
  EXPECT_TRUE(c.mixesFamilies(last));
  c.curriculum.enabled = false;  // no curriculum: mixed from the start
  EXPECT_TRUE(c.mixesFamilies(0));
  c.train.office_share = c.train.coffee_share = 0.0;
  EXPECT_FALSE(c.mixesFamilies(last));
  // The resolved configuration keeps both settings.
  const TrainConfig r = TrainConfig::fromYaml(YAML::Load(
      YAML::Dump(TrainConfig::fromYaml(YAML::Load("{train: {office_share: 0.3, mix_after_curriculum: true, "
                                                  "eval_families: [random, coffee]}}"))
                     .toYaml())));
  EXPECT_TRUE(r.train.mix_after_curriculum);
  EXPECT_FALSE(r.train.init_model_refilter);
  EXPECT_TRUE(TrainConfig::fromYaml(YAML::Load(YAML::Dump(
                                        TrainConfig::fromYaml(YAML::Load("{train: {init_model_refilter: true}}")).toYaml())))
                  .train.init_model_refilter);
  ASSERT_EQ(r.train.eval_families.size(), 2u);
  EXPECT_EQ(r.train.eval_families[0], sim::Family::Random);
  EXPECT_EQ(r.train.eval_families[1], sim::Family::Coffee);
}

TEST(TrainConfig, FamilySharesSplitTheTrainingEpisodes) {
  int office = 0, coffee = 0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const std::uint64_t seed = sim::VectorEnv::episodeSeed(7, i % 8, static_cast<std::uint64_t>(i / 8));
    const sim::Family f = trainingFamily(seed, 0.2, 0.3);
    EXPECT_EQ(f, trainingFamily(seed, 0.2, 0.3));
    office += f == sim::Family::Office, coffee += f == sim::Family::Coffee;
    EXPECT_EQ(trainingFamily(seed, 0.0, 0.0), sim::Family::Random);
  }
  EXPECT_NEAR(office / static_cast<double>(n), 0.2, 0.015);
  EXPECT_NEAR(coffee / static_cast<double>(n), 0.3, 0.015);
}

TEST(Trainer, HeldOutEvaluationsPoolTheListedFamilies) {
  TrainConfig c = tinyConfig();
  c.train.total_env_steps = 8;
  c.train.eval_every = 8;
  c.train.eval_episodes = 2;
  c.train.eval_families = {sim::Family::Random, sim::Family::Office, sim::Family::Coffee};
  const fs::path dir = freshDir("eval_families");
  {
    Trainer t(c, dir.string(), false);
    std::atomic<bool> stop{false};
    t.run(stop, {});
  }
  std::istringstream eval(bytesOf(dir / "eval.csv"));
  std::string header, row;
  std::getline(eval, header);
  ASSERT_TRUE(std::getline(eval, row));
  std::vector<std::string> cells;
  std::stringstream ss(row);
  for (std::string cell; std::getline(ss, cell, ',');) cells.push_back(cell);
  ASSERT_GE(cells.size(), 4u);
  EXPECT_EQ(header.substr(0, header.find(",success_rate")), "env_steps,updates,level,episodes");
  EXPECT_EQ(cells[3], "6");  // 2 episodes of each of the three families
}

TEST(Trainer, RefusesToOverwriteARun) {
  TrainConfig c = tinyConfig();
  c.train.total_env_steps = 8;
  c.train.eval_every = 0;
  const fs::path dir = freshDir("overwrite");
  {
    Trainer t(c, dir.string(), false);
    std::atomic<bool> stop{false};
    t.run(stop, {});
  }
  EXPECT_THROW(Trainer(c, dir.string(), false), Error);
  EXPECT_THROW(Trainer(c, freshDir("nothing").string(), true), Error);
}

// Also with office-like and coffee-like episodes mixed in (their running episodes are rebuilt
// from the seed on resume), and steered by waypoints with the passage tracker (the episode maps
// are rebuilt with them).
class TrainerResume : public ::testing::TestWithParam<std::pair<double, bool>> {};

// Runs `c` for 240 steps in one go and stopped at 120 and resumed: the final weights must be the
// same byte for byte, and so the episode logs (all columns but the wall time). Returns the
// straight run's folder.
fs::path expectExactResume(TrainConfig c, const std::string& tag) {
  c.train.learning_starts = 40;
  c.train.eval_every = 0;
  c.train.total_env_steps = 240;
  std::atomic<bool> stop{false};
  const fs::path straight = freshDir("straight" + tag), split = freshDir("split" + tag);
  {
    Trainer t(c, straight.string(), false);
    t.run(stop, {});
    t.agent().saveModel((straight / "final.bin").string());
  }
  {
    TrainConfig half = c;
    half.train.total_env_steps = 120;
    Trainer t(half, split.string(), false);
    t.run(stop, {});
  }
  {
    Trainer t(c, split.string(), true);
    t.run(stop, {});
    t.agent().saveModel((split / "final.bin").string());
    EXPECT_EQ(t.progress().env_steps, 240);
  }
  EXPECT_EQ(bytesOf(straight / "final.bin"), bytesOf(split / "final.bin"));
  auto withoutWallTime = [](const std::string& csv) {
    std::string out;
    std::istringstream lines(csv);
    for (std::string line; std::getline(lines, line);) out += line.substr(0, line.rfind(',')) + "\n";
    return out;
  };
  EXPECT_EQ(withoutWallTime(bytesOf(straight / "log.csv")), withoutWallTime(bytesOf(split / "log.csv")));
  return straight;
}

TEST_P(TrainerResume, GivesTheSameWeightsAsAStraightRun) {
  TrainConfig c = tinyConfig();
  c.train.office_share = c.train.coffee_share = GetParam().first;
  c.waypoints.enabled = c.tracker.enabled = GetParam().second;
  expectExactResume(c, std::string(GetParam().first > 0 ? "_mixed" : "") + (GetParam().second ? "_waypoints" : ""));
}
INSTANTIATE_TEST_SUITE_P(Trainer, TrainerResume,
                         ::testing::Values(std::make_pair(0.0, false), std::make_pair(0.3, false),
                                           std::make_pair(0.3, true)));

// Trained with the passage tracker in office-like rooms: it takes actions (the run differs from
// one without it), and the saved model records it.
TEST(Trainer, PassageTrackerActsAndIsRecorded) {
  TrainConfig c = tinyConfig();
  c.train.office_share = 0.9;
  c.waypoints.enabled = true;
  c.train.learning_starts = 40;
  c.train.eval_every = 0;
  c.train.total_env_steps = 120;
  std::atomic<bool> stop{false};
  const fs::path plain = freshDir("waypoints_only"), tracked = freshDir("tracker");
  {
    Trainer t(c, plain.string(), false);
    t.run(stop, {});
  }
  c.tracker.enabled = true;
  {
    Trainer t(c, tracked.string(), false);
    t.run(stop, {});
    t.saveModel((tracked / "final.bin").string());
  }
  EXPECT_NE(bytesOf(plain / "log.csv"), bytesOf(tracked / "log.csv"));
  const ModelPolicy m = ModelPolicy::load((tracked / "final.bin").string());
  EXPECT_TRUE(m.info().waypoints.enabled);
  EXPECT_TRUE(m.info().tracker.enabled);
  EXPECT_DOUBLE_EQ(m.info().tracker.horizon_m, c.tracker.horizon_m);
  EXPECT_DOUBLE_EQ(m.info().tracker.speed_mps, c.tracker.speed_mps);
}

TEST(Trainer, CheckpointOfAnotherArchitectureIsAClearError) {
  TrainConfig c = tinyConfig();
  c.train.total_env_steps = 8;
  c.train.eval_every = 0;
  const fs::path dir = freshDir("arch");
  {
    Trainer t(c, dir.string(), false);
    std::atomic<bool> stop{false};
    t.run(stop, {});
  }
  TrainConfig other = c;
  other.agent.network.lstm_hidden = 32;
  try {
    Trainer t(other, dir.string(), true);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checkpoint.bin"), std::string::npos) << e.what();
  }
}

TEST(TrainConfig, InitModelIsTakenFromTheConfigurationsFolder) {
  EXPECT_EQ(TrainConfig::fromYaml(YAML::Load("{train: {init_model: ../models/m.bin}}"), "/srv/drqn/configs")
                .train.init_model,
            "/srv/drqn/models/m.bin");
  EXPECT_EQ(TrainConfig::fromYaml(YAML::Load("{train: {init_model: /abs/m.bin}}"), "/srv").train.init_model,
            "/abs/m.bin");
  std::string ppo = "no error";
  try {
    TrainConfig::fromYaml(YAML::Load("{algorithm: ppo, network: ppo3, train: {init_model: m.bin}}"));
  } catch (const Error& e) {
    ppo = e.what();
  }
  EXPECT_NE(ppo.find("train.init_model"), std::string::npos) << ppo;
}

// Fine-tuning: the networks start from the model file's weights, and a model that does not
// fit the run is refused with the key and the file named.
TEST(Trainer, InitModelStartsTheNetworksFromItsWeights) {
  TrainConfig c = tinyConfig();
  c.train.total_env_steps = 8;
  c.train.eval_every = 0;
  const fs::path dir = freshDir("init");
  fs::create_directories(dir);
  const std::string model = (dir / "start.bin").string();
  const rl::Network<float> start(c.agent.network, 12345);
  rl::saveModel(start, model, "agent=dqn\n" + sensingMetadata(c.env.costmap, c.env.pipeline));
  c.train.init_model = model;
  {
    Trainer t(c, (dir / "run").string(), false);
    const auto a = t.agent().online().parameters();
    const auto b = start.parameters();
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i) ASSERT_TRUE(a[i]->value == b[i]->value) << "parameter " << i;
    const auto fresh = rl::Network<float>(c.agent.network, c.seed).parameters();
    EXPECT_FALSE(fresh[0]->value == a[0]->value);  // not the seed's initialisation
  }
  auto message = [&](const TrainConfig& cfg, const std::string& name) {
    try {
      Trainer t(cfg, (dir / name).string(), false);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TrainConfig other = c;
  other.agent.network.lstm_hidden = 32;
  const std::string arch = message(other, "arch");
  EXPECT_NE(arch.find("train.init_model: " + model), std::string::npos) << arch;
  EXPECT_NE(arch.find("architecture"), std::string::npos) << arch;
  TrainConfig filter = c;
  filter.env.pipeline.sor_k = 20;
  const std::string sor = message(filter, "sor");
  EXPECT_NE(sor.find("k = " + std::to_string(c.env.pipeline.sor_k)), std::string::npos) << sor;
  EXPECT_NE(sor.find("init_model_refilter"), std::string::npos) << sor;
  TrainConfig refilter = c;
  refilter.env.pipeline.sor_std = 2.0;
  EXPECT_NE(message(refilter, "sigma").find("sigma 2"), std::string::npos);
  refilter.train.init_model_refilter = true;
  {
    Trainer t(refilter, (dir / "refilter").string(), false);
    EXPECT_TRUE(t.agent().online().parameters()[0]->value == start.parameters()[0]->value);
  }
  TrainConfig missing = c;
  missing.train.init_model = (dir / "none.bin").string();
  EXPECT_NE(message(missing, "missing").find("train.init_model"), std::string::npos);
}

// Seconds of training on the easiest level lift the held-out success rate well above the
// untrained network's, on the same held-out episodes.
TEST(Trainer, ShortRunImprovesHeldOutSuccess) {
  TrainConfig c = tinyConfig();
  c.train.total_env_steps = 3000;
  c.train.eval_every = 3000;
  sim::EnvConfig eval_env = c.env;
  eval_env.scenario.level = 0;
  EvalOptions opt;
  opt.episodes = c.train.eval_episodes;
  opt.first_seed = c.train.eval_seed;
  opt.threads = 2;
  const ModelPolicy untrained(rl::Network<float>(c.agent.network, c.seed));
  const double before = summarize("before", runEpisodes(eval_env, untrained, opt)).success_rate;
  const fs::path dir = freshDir("improve");
  Trainer t(c, dir.string(), false);
  std::atomic<bool> stop{false};
  t.run(stop, {});
  ASSERT_FALSE(t.evaluations().empty());
  const double after = t.evaluations().back().metrics.success_rate;
  EXPECT_GE(after, before + 0.3) << "before " << before << ", after " << after;
  EXPECT_GE(after, 0.8);
  EXPECT_TRUE(fs::exists(dir / "model.bin"));
  EXPECT_TRUE(fs::exists(dir / "curve.png"));
}

// With a teacher (the hybrid stack around the straight-to-goal policy, or the oracle on the ground
// truth) labelling every step and driving a falling share of them, a stop and resume mid-episode
// gives the run of one go: the teacher's state is rebuilt by replaying the episode to it.
class TrainerTeacherResume : public ::testing::TestWithParam<const char*> {};
TEST_P(TrainerTeacherResume, GivesTheSameWeights) {
  TrainConfig c = tinyConfig();
  const std::string param = GetParam();
  c.train.teacher = param.rfind("oracle", 0) == 0 ? "oracle" : param;
  if (param == "oracle-margins") c.oracle.margin_scale_m = 0.3;
  if (param == "oracle-average") c.agent.average_tau = 0.05;
  c.train.teacher_steps = 200;
  c.agent.margin_weight = 1.0;
  c.validate();
  const fs::path taught = expectExactResume(c, std::string("_teacher_") + GetParam());
  // The teacher changed the run: without it the same seed trains other weights.
  c.train.teacher = "none";
  c.train.teacher_steps = 0;
  c.oracle.margin_scale_m = 0.0;
  c.train.learning_starts = 40;
  c.train.eval_every = 0;
  c.train.total_env_steps = 240;
  const fs::path plain = freshDir(std::string("teacher_none_") + GetParam());
  {
    std::atomic<bool> stop{false};
    Trainer t(c, plain.string(), false);
    t.run(stop, {});
    t.agent().saveModel((plain / "final.bin").string());
  }
  EXPECT_NE(bytesOf(taught / "final.bin"), bytesOf(plain / "final.bin"));
}
INSTANTIATE_TEST_SUITE_P(Trainer, TrainerTeacherResume, ::testing::Values("hybrid", "oracle", "oracle-margins", "oracle-average"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           std::string n = i.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

// With oracle.margin_scale the replay keeps the oracle's margins beside its labels: 0 at the
// label, 255 at some actions (not clear, or beyond the scale), graded ones in between.
TEST(Trainer, OracleMarginsReachTheReplay) {
  TrainConfig c = tinyConfig();
  c.train.teacher = "oracle";
  c.train.teacher_steps = 300;
  c.train.total_env_steps = 300;
  c.train.eval_every = 0;
  c.agent.margin_weight = 1.0;
  c.oracle.margin_scale_m = 0.3;
  c.validate();
  EXPECT_TRUE(c.dqnAgent().teacher_margins);
  const fs::path dir = freshDir("oracle_margins");
  Trainer t(c, dir.string(), false);
  std::atomic<bool> stop{false};
  t.run(stop, {});
  const rl::SequenceReplay& r = t.agent().replay();
  int labelled = 0, full = 0, graded = 0;
  for (std::uint64_t g = r.totalFrames() - r.size(); g + 1 < r.totalFrames(); ++g) {
    if (r.teacher(g) < 0) continue;
    ++labelled;
    const std::uint8_t* m = r.teacherMargins(g);
    EXPECT_EQ(m[r.teacher(g)], 0) << g;
    for (int a = 0; a < 28; ++a) full += m[a] == 255, graded += m[a] > 0 && m[a] < 255;
  }
  EXPECT_GT(labelled, 200);
  EXPECT_GT(full, 0);
  EXPECT_GT(graded, 0);
  TrainConfig bad = c;
  bad.train.teacher = "none";
  bad.train.teacher_steps = 0;
  EXPECT_THROW(bad.validate(), Error);
}

TEST(Trainer, WeightAverageActsAndIsSaved) {
  // With agent.average_tau the network that acts, is evaluated and is written as model.bin is the
  // agent's weight average, not its online network.
  TrainConfig c = tinyConfig();
  c.agent.average_tau = 0.1;
  c.train.total_env_steps = 200;
  c.train.learning_starts = 40;
  c.train.eval_every = 0;
  c.validate();
  EXPECT_DOUBLE_EQ(c.dqnAgent().average_tau, 0.1);
  const fs::path dir = freshDir("weight_average");
  Trainer t(c, dir.string(), false);
  std::atomic<bool> stop{false};
  t.run(stop, {});
  ASSERT_GT(t.agent().updates(), 0);
  EXPECT_EQ(&t.network(), &t.agent().policy());
  EXPECT_NE(&t.network(), &t.agent().online());
  t.saveModel((dir / "policy.bin").string());
  t.agent().saveModel((dir / "agent.bin").string());
  const auto values = drqn::test::parameterValues;
  EXPECT_EQ(values(rl::loadModel((dir / "policy.bin").string())), values(t.agent().policy()));
  EXPECT_NE(values(t.agent().policy()), values(t.agent().online()));
  TrainConfig bad = c;
  bad.agent.average_tau = -0.1;
  try {
    bad.validate();
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("agent.average_tau"), std::string::npos) << e.what();
  }
}

TEST(TrainConfig, TeacherKeysAreCheckedByName) {
  EXPECT_EQ(configMessage("{train: {teacher: hybrid, teacher_steps: 1000}}"), "no error");
  EXPECT_NE(configMessage("{train: {teacher: hybird}}").find("train.teacher"), std::string::npos);
  EXPECT_NE(configMessage("{train: {teacher_steps: 100}}").find("needs train.teacher"), std::string::npos);
  EXPECT_NE(configMessage("{train: {teacher: hybrid, teacher_steps: -1}}").find("train.teacher_steps"), std::string::npos);
  EXPECT_NE(configMessage("{train: {teacher: hybrid, teacher_floor: 1.5}}").find("train.teacher_floor"), std::string::npos);
  EXPECT_NE(configMessage("{train: {teacher_floor: 0.2}}").find("needs train.teacher"), std::string::npos);
  EXPECT_EQ(TrainConfig::fromYaml(TrainConfig::fromYaml(YAML::Load("{train: {teacher: oracle, teacher_floor: 0.2}}")).toYaml())
                .train.teacher_floor,
            0.2);
  EXPECT_NE(configMessage("{train: {teacher: hybrid}, waypoints: {enabled: true}}").find("waypoints must be off"),
            std::string::npos);
  const TrainConfig c = TrainConfig::fromYaml(YAML::Load("{train: {teacher: hybrid, teacher_steps: 1000}}"));
  const TrainConfig back = TrainConfig::fromYaml(c.toYaml());
  EXPECT_EQ(back.train.teacher, "hybrid");
  EXPECT_EQ(back.train.teacher_steps, 1000);
  EXPECT_EQ(configMessage("{train: {teacher: oracle, teacher_steps: 1000}}"), "no error");
  EXPECT_EQ(TrainConfig::fromYaml(TrainConfig::fromYaml(YAML::Load("{train: {teacher: oracle}}")).toYaml()).train.teacher,
            "oracle");
  EXPECT_NE(configMessage("{algorithm: ppo, train: {teacher: oracle}}").find("needs algorithm dqn"), std::string::npos);
  // The oracle's keys: only with the oracle teacher, written back with it.
  EXPECT_NE(configMessage("{oracle: {unseen_margin: 0.3}}").find("need train.teacher: oracle"), std::string::npos);
  EXPECT_NE(configMessage("{train: {teacher: oracle}, oracle: {unseen: 0.3}}").find("oracle: unknown key 'unseen'"), std::string::npos);
  const TrainConfig wary =
      TrainConfig::fromYaml(TrainConfig::fromYaml(YAML::Load("{train: {teacher: oracle}, oracle: {unseen_margin: 0.3}}")).toYaml());
  EXPECT_EQ(wary.oracle.unseen_margin_m, 0.3);
}

TEST(TrainConfig, ReplayRecentKeysAreCheckedByName) {
  const std::string ok = "{agent: {replay_capacity: 1000000, replay_recent: 200000, replay_recent_share: 0.5}}";
  EXPECT_EQ(configMessage(ok), "no error");
  const TrainConfig back = TrainConfig::fromYaml(TrainConfig::fromYaml(YAML::Load(ok)).toYaml());
  EXPECT_EQ(back.agent.replay_recent, 200000u);
  EXPECT_DOUBLE_EQ(back.agent.replay_recent_share, 0.5);
  EXPECT_EQ(back.dqnAgent().replay_recent, 200000u);
  EXPECT_NE(configMessage("{agent: {replay_recent: 1000, replay_recent_share: 1.5}}").find("agent.replay_recent_share"),
            std::string::npos);
  EXPECT_NE(configMessage("{agent: {replay_capacity: 5000, replay_recent: 5000, replay_recent_share: 0.5}}").find("agent.replay_recent"),
            std::string::npos);
  EXPECT_NE(configMessage("{agent: {replay_recent_share: 0.5}}").find("agent.replay_recent"), std::string::npos);
}

// The rows of a run's log.csv (header skipped), each split at its commas.
std::vector<std::vector<std::string>> logRows(const fs::path& dir) {
  std::ifstream log(dir / "log.csv");
  std::string line;
  std::getline(log, line);  // header
  std::vector<std::vector<std::string>> rows;
  while (std::getline(log, line)) {
    std::stringstream row(line);
    rows.emplace_back();
    for (std::string field; std::getline(row, field, ',');) rows.back().push_back(field);
  }
  return rows;
}

// train.teacher_floor: the oracle keeps driving that share of the steps. At 1 it drives every
// step of level 0, so every training episode is its and ends at the goal; at 0 with no
// teacher_steps it only labels, and the student, barely trained, misses the goal in some.
TEST(Trainer, TeacherFloorKeepsTheTeacherDriving) {
  auto successes = [](double floor, const fs::path& dir, int& episodes) {
    TrainConfig c = tinyConfig();
    c.train.teacher = "oracle";
    c.train.teacher_floor = floor;
    c.train.total_env_steps = 1500;
    c.train.eval_every = 0;
    c.train.updates_per_step = 0.05;
    c.agent.margin_weight = 1.0;
    c.validate();
    {
      Trainer t(c, dir.string(), false);
      std::atomic<bool> stop{false};
      t.run(stop, {});
    }
    int wins = 0;
    episodes = 0;
    for (const auto& row : logRows(dir)) {
      ++episodes;
      wins += row.at(4) == "1";
    }
    return wins;
  };
  int driven = 0, alone = 0;
  const int won = successes(1.0, freshDir("floor_one"), driven);
  const int won_alone = successes(0.0, freshDir("floor_zero"), alone);
  ASSERT_GT(driven, 20);
  EXPECT_EQ(won, driven);
  EXPECT_LT(won_alone, alone) << won_alone << " of " << alone;  // 50 of 62
}

// train.timeout_replay_steps: a timeout episode stores its last N steps, others all of theirs.
// With a 12-step limit and N = 5, the replay holds exactly the frames the log's episodes give
// (steps + 1 each, min(steps, 5) + 1 for a timeout), and fewer than with every step kept.
TEST(Trainer, TimeoutEpisodesKeepTheirLastStepsInTheReplay) {
  auto frames = [](std::int64_t cap, const fs::path& dir, std::uint64_t& expected, int& timeouts) {
    TrainConfig c = tinyConfig();
    c.env.max_steps = 12;
    c.train.total_env_steps = 500;
    c.train.eval_every = 0;
    c.train.learning_starts = 1000;  // no update: the same episodes either way
    c.train.timeout_replay_steps = cap;
    c.validate();
    Trainer t(c, dir.string(), false);
    std::atomic<bool> stop{false};
    t.run(stop, {});
    expected = 0;
    timeouts = 0;
    for (const auto& row : logRows(dir)) {
      const bool timeout = row.at(6) == "1";
      const std::uint64_t steps = std::stoull(row.at(7));
      timeouts += timeout;
      expected += (timeout && cap > 0 ? std::min<std::uint64_t>(steps, static_cast<std::uint64_t>(cap)) : steps) + 1;
    }
    return t.agent().replay().totalFrames();
  };
  std::uint64_t expected_all = 0, expected_capped = 0;
  int timeouts_all = 0, timeouts_capped = 0;
  const std::uint64_t all = frames(0, freshDir("timeout_all"), expected_all, timeouts_all);
  const std::uint64_t capped = frames(5, freshDir("timeout_capped"), expected_capped, timeouts_capped);
  ASSERT_GT(timeouts_all, 5);
  EXPECT_EQ(timeouts_capped, timeouts_all);
  EXPECT_EQ(all, expected_all);
  EXPECT_EQ(capped, expected_capped);
  EXPECT_EQ(all - capped, static_cast<std::uint64_t>(timeouts_all) * 7);
}

// Trains the tiny network for `steps` steps on level 0 with `teacher` driving at first (its share
// falling to 0 over the run) and the large-margin loss alone on its labels (td_weight 0).
ModelPolicy trainStudent(TrainConfig c, const std::string& teacher, const fs::path& dir, double updates_per_step,
                         std::int64_t steps = 6000) {
  c.train.teacher = teacher;
  c.train.total_env_steps = steps;
  c.train.teacher_steps = steps;
  c.train.eval_every = 0;
  c.train.updates_per_step = updates_per_step;
  c.agent.margin_weight = 1.0;
  c.agent.td_weight = 0.0;  // the labels alone (behaviour cloning)
  c.validate();
  Trainer t(c, (dir / "run").string(), false);
  std::atomic<bool> stop{false};
  t.run(stop, {});
  t.saveModel((dir / "student.bin").string());
  return ModelPolicy::load((dir / "student.bin").string());
}

// The share of the states the teacher visits, driving, on `seeds` held-out seeds (200 steps at
// most each) on which the student picks the teacher's action; their number into `states`.
double agreement(const TrainConfig& c, Policy& teacher, ModelPolicy& student, int seeds, int& states) {
  int agree = 0;
  states = 0;
  for (std::uint64_t seed = c.train.eval_seed; seed < c.train.eval_seed + static_cast<std::uint64_t>(seeds); ++seed) {
    sim::Env env(c.env);
    sim::Observation obs = env.reset(seed);
    if (auto* oracle = dynamic_cast<OraclePolicy*>(&teacher)) oracle->attach(&env);
    teacher.reset();
    student.reset();
    for (int k = 0; k < 200; ++k) {
      teacher.sense(env.costmap());
      const int a = teacher.act(obs);
      agree += student.act(obs) == a;
      ++states;
      const sim::StepResult r = env.step(a);
      obs = r.observation;
      if (r.terminated || r.truncated) break;
    }
  }
  return states ? static_cast<double>(agree) / states : 0.0;
}

// A tiny network so trained picks the teacher's action on at least 90 % of held-out states
// (those the teacher visits on 40 held-out seeds of level 0, the network seeing the same
// observations; 93.9 % measured on an AMD EPYC: the rl module is built for the host CPU, so the
// share varies a little across machines). With the hybrid preset as the teacher the run reaches
// 87 % (measured with the TD loss beside the labels): its start scan and tracker act on what the
// student does not see (the scan's progress, the planned path).
TEST(Trainer, StudentLearnsTheTeachersActions) {
  // The teacher: a controller file with every part off, so the straight-to-goal policy alone (a
  // function of the goal's bearing, which the student sees too).
  const fs::path dir = freshDir("teacher_student");
  fs::create_directories(dir);
  const fs::path teacher_file = dir / "teacher.yaml";
  const ControllerConfig taught;
  std::ofstream(teacher_file) << taught.toYaml();
  const TrainConfig c = tinyConfig();
  ModelPolicy student = trainStudent(c, teacher_file.string(), dir, 0.5);
  auto teacher = buildStack(std::make_unique<GreedyGoalPolicy>(), taught, c.env, DwaConfig{});
  int states = 0;
  const double share = agreement(c, *teacher, student, 40, states);
  ASSERT_GT(states, 250);
  EXPECT_GE(share, 0.9) << states << " states";
}

// The oracle as the teacher: the same run at twice the steps, one update per step, matches its
// actions on at least 90 % of held-out states (on 80 seeds: the oracle's episodes of level 0 are
// short; 94.3 % of 558 measured; at 6 000 steps 92.7 % on one AMD EPYC and 89.4 % on another).
TEST(Trainer, StudentLearnsTheOraclesActions) {
  const fs::path dir = freshDir("oracle_student");
  const TrainConfig c = tinyConfig();
  ModelPolicy student = trainStudent(c, "oracle", dir, 1.0, 12000);
  OraclePolicy oracle;
  int states = 0;
  const double share = agreement(c, oracle, student, 80, states);
  ASSERT_GT(states, 300);
  EXPECT_GE(share, 0.9) << states << " states";
}

}  // namespace
}  // namespace drqn::nav

// Every training configuration under data/configs/ parses and validates (what drqn-train
// --config does first), and each comparison config differs from cpu.yaml only where its method
// requires (docs/training.md "Baselines"). Also the PPO section's validation and the model
// metadata that carries the costmap's 2D slice to drqn-eval.
#include "drqn/nav/train/trainer.hpp"

#include "drqn/rl/serialize.hpp"
#include "drqn/sim/env.hpp"
#include "config_message.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

namespace drqn::nav {
namespace {

namespace fs = std::filesystem;

const fs::path kConfigs = fs::path(DRQN_SOURCE_DIR) / "data" / "configs";

TrainConfig load(const std::string& name) { return TrainConfig::load((kConfigs / name).string()); }

TEST(Configs, EveryFileParsesAndValidates) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(kConfigs)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    TrainConfig c;
    ASSERT_NO_THROW(c = TrainConfig::load(entry.path().string()));
    EXPECT_NO_THROW(c.validate());
    // The resolved configuration (what drqn-train writes to DIR/config.yaml) reads back the same.
    const TrainConfig again = TrainConfig::fromYaml(c.toYaml(), kConfigs.string());
    EXPECT_EQ(YAML::Dump(again.toYaml()), YAML::Dump(c.toYaml()));
    ++n;
  }
  EXPECT_GE(n, 11);  // cpu, the two fine-tuning stages, paper, tiny and the six comparison configs
}

// The resolved configuration as flat "section.key: value" lines.
std::map<std::string, std::string> flat(const YAML::Node& node, const std::string& prefix = "") {
  std::map<std::string, std::string> out;
  if (node.IsMap()) {
    for (const auto& kv : node) {
      const auto sub = flat(kv.second, prefix + kv.first.as<std::string>() + ".");
      out.insert(sub.begin(), sub.end());
    }
  } else {
    out[prefix.substr(0, prefix.size() - 1)] = YAML::Dump(node);
  }
  return out;
}

// Keys whose values differ between two resolved configurations (present in either).
std::set<std::string> differences(const TrainConfig& a, const TrainConfig& b) {
  const auto fa = flat(a.toYaml()), fb = flat(b.toYaml());
  std::set<std::string> keys;
  for (const auto& [k, v] : fa) {
    const auto it = fb.find(k);
    if (it == fb.end() || it->second != v) keys.insert(k);
  }
  for (const auto& [k, v] : fb) {
    if (!fa.count(k)) keys.insert(k);
  }
  return keys;
}

TEST(Configs, ComparisonsDifferFromCpuOnlyWhereTheMethodRequires) {
  const TrainConfig cpu = load("cpu.yaml");
  using Keys = std::set<std::string>;
  // What cpu.yaml changed after the comparison models were trained (docs/training.md): the
  // outlier filter's k; the comparison configs keep what their committed models were trained with.
  Keys moved_on;
  for (const auto& k : differences(cpu, load("dqn3.yaml"))) {
    if (k.rfind("env.pipeline.", 0) == 0 || k.rfind("shield.", 0) == 0) moved_on.insert(k);
  }
  EXPECT_EQ(moved_on, (Keys{"env.pipeline.sor_k"}));
  auto with = [&](Keys keys) {
    keys.insert(moved_on.begin(), moved_on.end());
    return keys;
  };
  EXPECT_EQ(differences(cpu, load("dqn3.yaml")), with({"network", "architecture.lstm_hidden"}));
  EXPECT_EQ(differences(cpu, load("drqn-no-lstm.yaml")), with({"network", "architecture.lstm_hidden"}));
  EXPECT_EQ(differences(cpu, load("drqn-no-curriculum.yaml")), with({"curriculum.enabled", "env.scenario.level"}));
  EXPECT_EQ(differences(cpu, load("drqn-2d.yaml")),
            with({"env.costmap.slice_2d", "env.costmap.slice_min_height", "env.costmap.slice_max_height"}));
  EXPECT_EQ(differences(cpu, load("drqn-r2d2.yaml")), with({"agent.stored_state", "agent.burn_in"}));
  // PPO: its own agent section and algorithm, no replay-ratio keys, no curriculum (the paper's
  // PPO); everything else (budget, environments, evaluations, environment) as cpu.yaml.
  Keys ppo = differences(cpu, load("ppo3.yaml"));
  for (auto it = ppo.begin(); it != ppo.end();) {
    const bool agent_section = it->rfind("agent.", 0) == 0 || it->rfind("ppo.", 0) == 0;
    it = agent_section ? ppo.erase(it) : std::next(it);
  }
  EXPECT_EQ(ppo, with({"algorithm", "network", "architecture.lstm_hidden", "train.updates_per_step",
                       "train.learning_starts", "curriculum.enabled", "env.scenario.level"}));
}

// The fine-tuning of the shipped model (cpu-finetune.yaml) changes only what its header lists,
// and starts from the model cpu.yaml trained.
TEST(Configs, FineTuningDiffersFromCpuOnlyWhereItSays) {
  const TrainConfig cpu = load("cpu.yaml"), ft = load("cpu-finetune.yaml");
  EXPECT_EQ(differences(cpu, ft),
            (std::set<std::string>{"agent.epsilon_start", "train.updates_per_step", "train.eval_every",
                                   "train.checkpoint_every", "train.max_wall_s", "train.office_share",
                                   "train.coffee_share", "train.eval_families", "train.init_model",
                                   "curriculum.start_level"}));
  EXPECT_EQ(ft.curriculum.start_level, ft.env.scenario.random.finalLevel());
  EXPECT_DOUBLE_EQ(ft.agent.epsilon_start, cpu.agent.epsilon_end);
  EXPECT_EQ(fs::path(ft.train.init_model), (kConfigs / "../models/drqn-base.bin").lexically_normal());
}

// The second fine-tuning stage (cpu-finetune2.yaml, the shipped model) changes only what its
// header lists, and starts from the first stage's model.
TEST(Configs, SecondFineTuningDiffersFromTheFirstOnlyWhereItSays) {
  const TrainConfig ft = load("cpu-finetune.yaml"), ft2 = load("cpu-finetune2.yaml");
  EXPECT_EQ(differences(ft, ft2),
            (std::set<std::string>{"seed", "agent.learning_rate", "agent.epsilon_start", "agent.epsilon_end",
                                   "train.office_share", "train.max_wall_s", "train.init_model"}));
  EXPECT_DOUBLE_EQ(ft2.agent.optimizer.learning_rate, 2.0e-4);
  EXPECT_DOUBLE_EQ(ft2.agent.epsilon_start, 0.05);
  EXPECT_DOUBLE_EQ(ft2.train.office_share, 0.45);
  EXPECT_DOUBLE_EQ(ft2.train.coffee_share, 0.3);
  EXPECT_EQ(fs::path(ft2.train.init_model), (kConfigs / "../models/drqn-ft1.bin").lexically_normal());
}

// The one-command run (cpu-2h.yaml): cpu.yaml inside the hybrid preset's controller, mixing the
// families after the curriculum, within the 2-hour budget.
TEST(Configs, OneCommandRunTrainsCpuInsideTheMainJobsController) {
  const TrainConfig cpu = load("cpu.yaml"), two = load("cpu-2h.yaml");
  EXPECT_EQ(differences(cpu, two),
            (std::set<std::string>{"seed", "agent.epsilon_end", "train.total_env_steps", "train.updates_per_step",
                                   "train.max_wall_s", "train.office_share", "train.coffee_share",
                                   "train.mix_after_curriculum", "train.eval_families", "waypoints.enabled",
                                   "tracker.enabled"}));
  EXPECT_TRUE(two.waypoints.enabled);
  EXPECT_TRUE(two.tracker.enabled);
  EXPECT_TRUE(two.train.mix_after_curriculum);
  EXPECT_TRUE(two.train.init_model.empty());
  EXPECT_EQ(two.curriculum.start_level, 0);
  EXPECT_LE(two.train.max_wall_s, 7200.0);
  EXPECT_DOUBLE_EQ(two.train.office_share, 0.45);
  EXPECT_DOUBLE_EQ(two.train.coffee_share, 0.3);
}

// drqn.yaml, the configuration of the shipped model, is drqn-oracle-margins.yaml: the oracle's
// committing clone with margins graded by the oracle's scores, within the two-hour budget on
// one thread.
TEST(Configs, ShippedModelsConfigurationIsTheGradedMarginClone) {
  const TrainConfig shipped = load("drqn.yaml");
  EXPECT_EQ(differences(load("drqn-oracle-margins.yaml"), shipped), std::set<std::string>{});
  EXPECT_EQ(differences(load("drqn-oracle-commit.yaml"), shipped), std::set<std::string>{"oracle.margin_scale"});
  EXPECT_EQ(shipped.train.teacher, "oracle");
  EXPECT_DOUBLE_EQ(shipped.oracle.commit_m, 0.1);
  EXPECT_DOUBLE_EQ(shipped.oracle.margin_scale_m, 0.3);
  EXPECT_TRUE(shipped.dqnAgent().teacher_margins);
  EXPECT_EQ(shipped.train.threads, 1);
  EXPECT_LE(shipped.train.max_wall_s, 7200);
}

// Each configuration written by inheritance resolves to what its former full copy
// (tests/nav/configs_before/, the files before `inherit:`) resolved to: every resolved value,
// the env and architecture sections as read (key by key), the resolved sensing and scenario.
TEST(Configs, InheritedFilesResolveAsTheirFormerFullCopies) {
  const fs::path before = fs::path(DRQN_SOURCE_DIR) / "tests" / "nav" / "configs_before";
  int n = 0;
  for (const auto& entry : fs::directory_iterator(before)) {
    const std::string name = entry.path().filename().string();
    SCOPED_TRACE(name);
    const TrainConfig old = TrainConfig::fromYaml(YAML::LoadFile(entry.path().string()), kConfigs.string());
    const TrainConfig now = load(name);
    EXPECT_EQ(flat(now.toYaml()), flat(old.toYaml()));
    EXPECT_EQ(differences(now, old), std::set<std::string>{});
    const auto &e = now.env, &o = old.env;
    EXPECT_EQ(sensingMetadata(e.costmap, e.pipeline), sensingMetadata(o.costmap, o.pipeline));
    EXPECT_EQ(e.max_steps, o.max_steps);
    EXPECT_EQ(e.scenario.family, o.scenario.family);
    EXPECT_EQ(e.scenario.level, o.scenario.level);
    EXPECT_EQ(e.scenario.fixed.has_value(), o.scenario.fixed.has_value());
    EXPECT_EQ(e.scenario.random.finalLevel(), o.scenario.random.finalLevel());
    EXPECT_EQ(now.train.init_model, old.train.init_model);
    EXPECT_EQ(now.networkConfig().lstm_hidden, old.networkConfig().lstm_hidden);
    EXPECT_EQ(now.networkConfig().fc, old.networkConfig().fc);
    EXPECT_EQ(now.networkConfig().convs.size(), old.networkConfig().convs.size());
    ++n;
  }
  EXPECT_EQ(n, 12);
}

// `inherit:` files for the tests below, in a fresh folder.
struct InheritFiles {
  fs::path dir = drqn::test::tempDir() / "drqn_test_inherit";
  InheritFiles() {
    fs::remove_all(dir);
    fs::create_directories(dir / "sub");
  }
  ~InheritFiles() { fs::remove_all(dir); }
  std::string write(const std::string& name, const std::string& text) const {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  }
};

std::string loadError(const std::string& path) {
  try {
    TrainConfig::load(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Configs, InheritMergesMapsKeyByKeyAndReplacesTheRest) {
  InheritFiles f;
  f.write("sub/base.yaml",
          "seed: 3\nagent: {learning_rate: 1.0e-3, batch_size: 16}\n"
          "train: {eval_families: [random, office], init_model: m.bin}\n");
  f.write("mid.yaml", "inherit: sub/base.yaml\nagent: {batch_size: 32}\n");
  const std::string top = f.write("top.yaml", "inherit: mid.yaml\nseed: 4\ntrain: {eval_families: [random]}\n");
  const TrainConfig c = TrainConfig::load(top);
  EXPECT_EQ(c.seed, 4u);
  EXPECT_DOUBLE_EQ(c.agent.optimizer.learning_rate, 1.0e-3);
  EXPECT_EQ(c.agent.batch_size, 32);
  EXPECT_EQ(c.train.eval_families, std::vector<sim::Family>{sim::Family::Random});  // a list is replaced
  // A relative path in an inherited file resolves from that file's folder.
  EXPECT_EQ(fs::path(c.train.init_model), fs::absolute(f.dir / "sub" / "m.bin").lexically_normal());
  fs::path example;
  for (const auto& entry : fs::directory_iterator(fs::path(DRQN_SOURCE_DIR) / "data" / "scenarios")) {
    if (entry.path().extension() == ".yaml") example = entry.path();
  }
  ASSERT_FALSE(example.empty());
  fs::copy_file(example, f.dir / "sub" / "room.yaml");
  f.write("sub/base.yaml", "env: {scenario: {file: room.yaml}}\n");
  f.write("top.yaml", "inherit: mid.yaml\n");
  EXPECT_TRUE(TrainConfig::load(top).env.scenario.fixed.has_value());
}

// A configuration named by its bare file name (drqn-train --config top.yaml in its folder) loads
// as by its full path, inheriting from another folder and from its own.
TEST(Configs, ABareFileNameLoadsFromTheWorkingDirectory) {
  InheritFiles f;
  f.write("sub/base.yaml", "seed: 3\ntrain: {init_model: m.bin}\n");
  f.write("mid.yaml", "inherit: sub/base.yaml\nagent: {batch_size: 32}\n");
  f.write("top.yaml", "inherit: mid.yaml\nseed: 4\n");
  const fs::path before = fs::current_path();
  fs::current_path(f.dir);
  TrainConfig c;
  std::string error;
  try {
    c = TrainConfig::load("top.yaml");
  } catch (const std::exception& e) {
    error = e.what();
  }
  fs::current_path(before);
  ASSERT_EQ(error, "");
  EXPECT_EQ(c.seed, 4u);
  EXPECT_EQ(c.agent.batch_size, 32);
  EXPECT_EQ(fs::path(c.train.init_model), fs::absolute(f.dir / "sub" / "m.bin").lexically_normal());
}

TEST(Configs, InheritErrorsNameTheFileThatHoldsTheKey) {
  InheritFiles f;
  const std::string base = f.write("sub/base.yaml", "seed: 3\nagent:\n  batch_size: 16\n  learning_rte: 0.1\n");
  f.write("mid.yaml", "inherit: sub/base.yaml\n# a comment\nagent: {batch_size: 32}\n");
  const std::string top = f.write("top.yaml", "inherit: mid.yaml\nseed: 4\n");
  std::string m = loadError(top);
  EXPECT_EQ(m.rfind(base + ": agent.learning_rte: unknown key (line 4)", 0), 0u) << m;
  EXPECT_NE(m.find("inherited by " + top), std::string::npos) << m;
  // The including file's own key: its name and line.
  f.write("sub/base.yaml", "seed: 3\n");
  const std::string mid = f.write("mid.yaml", "inherit: sub/base.yaml\n\nagent: {batch_size: 32, gama: 1}\n");
  m = loadError(top);
  EXPECT_EQ(m.rfind(mid + ": agent.gama: unknown key (line 3)", 0), 0u) << m;
  f.write("mid.yaml", "inherit: sub/base.yaml\n");
  f.write("top.yaml", "inherit: mid.yaml\nenv: {max_stepz: 3}\n");
  m = loadError(top);
  EXPECT_EQ(m.rfind(top + ": ", 0), 0u) << m;
  EXPECT_NE(m.find("max_stepz"), std::string::npos) << m;
  EXPECT_NE(m.find("line 2"), std::string::npos) << m;
  // A missing file, and a cycle naming the files.
  f.write("top.yaml", "inherit: none.yaml\n");
  EXPECT_NE(loadError(top).find("none.yaml: no such file"), std::string::npos) << loadError(top);
  f.write("top.yaml", "inherit: mid.yaml\n");
  f.write("sub/base.yaml", "inherit: ../top.yaml\n");
  m = loadError(top);
  EXPECT_NE(m.find("cycle"), std::string::npos) << m;
  for (const char* name : {"top.yaml", "mid.yaml", "base.yaml"}) EXPECT_NE(m.find(name), std::string::npos) << m;
}

TEST(Configs, ADuplicatedKeyIsRefusedWithItsFileAndLine) {
  InheritFiles f;
  const std::string base = f.write("base.yaml", "seed: 3\nagent:\n  batch_size: 16\n  batch_size: 32\n");
  const std::string top = f.write("top.yaml", "inherit: base.yaml\nseed: 4\n");
  std::string m = loadError(top);
  EXPECT_EQ(m.rfind(base + ":", 0), 0u) << m;
  EXPECT_NE(m.find("duplicate key 'batch_size' (first on line 3)"), std::string::npos) << m;
  EXPECT_NE(m.find("line 4"), std::string::npos) << m;
  f.write("base.yaml", "seed: 3\n");
  f.write("top.yaml", "inherit: base.yaml\nseed: 4\n\nseed: 5\n");
  m = loadError(top);
  EXPECT_EQ(m.rfind(top + ":", 0), 0u) << m;
  EXPECT_NE(m.find("duplicate key 'seed' (first on line 2)"), std::string::npos) << m;
}

// The scenario files under data/scenarios/ (examples and the held-out layouts) load and validate.
TEST(Configs, EveryShippedScenarioLoads) {
  const fs::path dir = fs::path(DRQN_SOURCE_DIR) / "data" / "scenarios";
  int n = 0;
  for (const auto& entry : fs::recursive_directory_iterator(dir)) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const sim::Scenario s = sim::loadScenario(entry.path().string());
    EXPECT_FALSE(s.obstacles.empty());
    ++n;
  }
  EXPECT_GE(n, 8);
}

TEST(Configs, ComparisonNetworksAreTheMethods) {
  const auto dqn3 = load("dqn3.yaml").networkConfig();
  EXPECT_EQ(dqn3.frames_per_step, 3);
  EXPECT_EQ(dqn3.lstm_hidden, 0);
  EXPECT_EQ(dqn3.unroll, 1);
  EXPECT_EQ(dqn3.convs, load("cpu.yaml").networkConfig().convs);
  EXPECT_EQ(dqn3.fc, (std::vector<int>{256, 256}));
  const auto dqn1 = load("drqn-no-lstm.yaml").networkConfig();
  EXPECT_EQ(dqn1.frames_per_step, 1);
  EXPECT_EQ(dqn1.lstm_hidden, 0);
  const TrainConfig ppo = load("ppo3.yaml");
  EXPECT_TRUE(ppo.isPpo());
  EXPECT_EQ(ppo.networkConfig().kind, rl::NetworkKind::ActorCritic);
  EXPECT_EQ(ppo.networkConfig().frames_per_step, 3);
  EXPECT_EQ(ppo.ppoAgent().horizon, 256 * 8);
  EXPECT_EQ(ppo.ppoAgent().minibatch, 256);
  EXPECT_DOUBLE_EQ(ppo.ppoAgent().lambda, 0.95);
  const TrainConfig r2d2 = load("drqn-r2d2.yaml");
  EXPECT_TRUE(r2d2.agent.stored_state);
  EXPECT_EQ(r2d2.agent.burn_in, 3);
  const TrainConfig flat2d = load("drqn-2d.yaml");
  EXPECT_TRUE(flat2d.env.costmap.slice_2d);
  EXPECT_DOUBLE_EQ(flat2d.env.costmap.slice_min_height_m, 0.55);
  EXPECT_DOUBLE_EQ(flat2d.env.costmap.slice_max_height_m, 0.65);
  const TrainConfig nocur = load("drqn-no-curriculum.yaml");
  EXPECT_FALSE(nocur.curriculum.enabled);
  EXPECT_EQ(nocur.env.scenario.level, nocur.env.scenario.random.finalLevel());
}

const auto message = drqn::test::configMessage;

TEST(Configs, MarginLossKeysAreReadAndValidatedByName) {
  // defaults: off, DQfD's margin, no fade
  const TrainConfig d = TrainConfig::fromYaml(YAML::Load("{}"));
  EXPECT_EQ(d.agent.margin, 0.8);
  EXPECT_EQ(d.agent.margin_weight, 0.0);
  EXPECT_FALSE(d.agent.margin_weight_final.has_value());
  EXPECT_EQ(d.agent.margin_decay_updates, 0);
  const TrainConfig c = TrainConfig::fromYaml(YAML::Load(
      "{agent: {margin: 0.5, margin_weight: 1.0, margin_weight_final: 0.1, margin_decay_updates: 20000}}"));
  EXPECT_EQ(c.agent.margin, 0.5);
  EXPECT_EQ(c.agent.margin_weight, 1.0);
  ASSERT_TRUE(c.agent.margin_weight_final.has_value());
  EXPECT_EQ(*c.agent.margin_weight_final, 0.1);
  EXPECT_EQ(c.agent.margin_decay_updates, 20000);
  EXPECT_NEAR(c.agent.marginWeight(10000), 0.55, 1e-12);
  // the resolved configuration reads back the same, with and without the final weight
  for (const TrainConfig* t : {&d, &c}) {
    const TrainConfig again = TrainConfig::fromYaml(t->toYaml());
    EXPECT_EQ(YAML::Dump(again.toYaml()), YAML::Dump(t->toYaml()));
    EXPECT_EQ(again.agent.margin_weight_final, t->agent.margin_weight_final);
  }
  EXPECT_NE(message("{agent: {margin: -0.1}}").find("agent.margin:"), std::string::npos);
  EXPECT_NE(message("{agent: {margin_weight: -1}}").find("agent.margin_weight:"), std::string::npos);
  EXPECT_NE(message("{agent: {margin_weight_final: -1}}").find("agent.margin_weight_final"), std::string::npos);
  EXPECT_NE(message("{agent: {margin_decay_updates: -5}}").find("agent.margin_decay_updates"), std::string::npos);
  EXPECT_NE(message("{agent: {margin_weight: high}}").find("agent.margin_weight"), std::string::npos);
  EXPECT_NE(message("{agent: {margin_wieght: 1}}").find("agent.margin_wieght"), std::string::npos);
}

TEST(Configs, FineWaypointsAreForEvaluationOnly) {
  EXPECT_NE(message("{waypoints: {enabled: true, fine: true}}").find("waypoints.fine"), std::string::npos);
}

TEST(Configs, PpoSettingsAreValidatedByName) {
  EXPECT_EQ(message("{algorithm: ppo}"), "no error");  // ppo3 and the PpoConfig defaults
  EXPECT_EQ(TrainConfig::fromYaml(YAML::Load("{algorithm: ppo}")).network, "ppo3");
  EXPECT_NE(message("{algorithm: a2c}").find("algorithm"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, network: drqn}").find("network"), std::string::npos);
  EXPECT_NE(message("{network: ppo3}").find("algorithm: ppo"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, agent: {batch_size: 4}}").find("agent"), std::string::npos);
  EXPECT_NE(message("{ppo: {clip: 0.2}}").find("ppo"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, train: {updates_per_step: 0.2}}").find("train.updates_per_step"),
            std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, train: {learning_starts: 10}}").find("train.learning_starts"),
            std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {cliprange: 0.2}}").find("ppo.cliprange"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {clip: 0}}").find("ppo.clip"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {gae_lambda: 1.5}}").find("ppo.gae_lambda"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {gamma: 1}}").find("ppo.gamma"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {learning_rate: 0}}").find("ppo.learning_rate"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {entropy_coef: -1}}").find("ppo.entropy_coef"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {value_coef: -1}}").find("ppo.value_coef"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {epochs: 0}}").find("ppo.epochs"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {rollout_steps: 0}}").find("ppo.rollout_steps"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {rollout_steps: 8, minibatch: 65}, train: {num_envs: 8}}")
                .find("ppo.minibatch"),
            std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {epochs: many}}").find("ppo.epochs"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, ppo: {optimizer: sgd}}").find("ppo.optimizer"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, architecture: {lstm_hidden: 64}}").find("lstm_hidden"), std::string::npos);
}

// drqn-train's model files record the 2D slice; drqn-eval applies it, and a model evaluated on
// another costmap is refused instead of silently scoring.
TEST(Configs, The2DSliceTravelsWithTheModel) {
  TrainConfig c = TrainConfig::load((kConfigs / "tiny.yaml").string());
  c.env.costmap.slice_2d = true;
  c.env.costmap.slice_min_height_m = 0.5;
  c.env.costmap.slice_max_height_m = 0.7;
  const fs::path dir = drqn::test::tempDir() / "drqn_test_configs_2d";
  fs::remove_all(dir);
  {
    Trainer t(c, dir.string(), false);
    t.saveModel((dir / "model.bin").string());
  }
  const ModelPolicy model = ModelPolicy::load((dir / "model.bin").string());
  EXPECT_TRUE(model.info().sensing_known);
  EXPECT_TRUE(model.info().slice_2d);
  EXPECT_DOUBLE_EQ(model.info().slice_min_height_m, 0.5);
  EXPECT_DOUBLE_EQ(model.info().slice_max_height_m, 0.7);
  EXPECT_EQ(model.info().agent, "dqn");
  sim::EnvConfig full;  // DESIGN.md's 3D costmap
  try {
    model.checkCompatible(full);
    FAIL() << "a 2D model passed on the 3D costmap";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("2D-slice"), std::string::npos) << e.what();
  }
  sim::EnvConfig other = full;
  other.costmap.slice_2d = true;  // the default band 0.55-0.65 m, not the model's
  EXPECT_THROW(model.checkCompatible(other), Error);
  model.applySensing(full);
  EXPECT_NO_THROW(model.checkCompatible(full));
  EXPECT_TRUE(full.costmap.slice_2d);
  EXPECT_DOUBLE_EQ(full.costmap.slice_max_height_m, 0.7);

  // A model without the keys (written before the option) is a 3D model.
  const rl::Network<float> net(c.agent.network, 3);
  rl::saveModel(net, (dir / "old.bin").string(), "agent=dqn\n");
  const ModelPolicy old = ModelPolicy::load((dir / "old.bin").string());
  EXPECT_FALSE(old.info().slice_2d);
  EXPECT_THROW(old.checkCompatible(full), Error);  // full now has the slice
  EXPECT_NO_THROW(old.checkCompatible(sim::EnvConfig{}));
  // A network built in memory is not checked.
  EXPECT_NO_THROW(ModelPolicy(rl::Network<float>(c.agent.network, 3)).checkCompatible(full));
}

// The outlier filter's settings and the shield travel with the model too: drqn-eval applies
// the first, ModelPolicy::load switches the second on. Files without the keys keep the
// defaults (k = 50, sigma 1, no shield).
TEST(Configs, TheOutlierFilterAndTheShieldTravelWithTheModel) {
  TrainConfig c = TrainConfig::load((kConfigs / "tiny.yaml").string());
  c.env.pipeline.sor_k = 10;
  c.env.pipeline.sor_std = 1.5;
  c.env.pipeline.rescue_neighbors = 2;
  c.env.pipeline.rescue_radius_m = 0.1f;
  c.shield.enabled = true;
  c.shield.horizon_s = 0.6;
  c.shield.margin_m = 0.02;
  const fs::path dir = drqn::test::tempDir() / "drqn_test_configs_sensing";
  fs::remove_all(dir);
  {
    Trainer t(c, dir.string(), false);
    t.saveModel((dir / "model.bin").string());
  }
  const ModelPolicy model = ModelPolicy::load((dir / "model.bin").string());
  EXPECT_EQ(model.info().sor_k, 10);
  EXPECT_DOUBLE_EQ(model.info().sor_std, 1.5);
  EXPECT_EQ(model.info().rescue_neighbors, 2);
  EXPECT_DOUBLE_EQ(model.info().rescue_radius_m, static_cast<double>(0.1f));
  ASSERT_TRUE(model.shield().has_value());
  EXPECT_DOUBLE_EQ(model.shield()->config().horizon_s, 0.6);
  EXPECT_DOUBLE_EQ(model.shield()->config().margin_m, 0.02);
  sim::EnvConfig env;
  model.applySensing(env);
  EXPECT_EQ(env.pipeline.sor_k, 10);
  EXPECT_DOUBLE_EQ(env.pipeline.sor_std, 1.5);
  EXPECT_EQ(env.pipeline.rescue_neighbors, 2);
  EXPECT_FLOAT_EQ(env.pipeline.rescue_radius_m, 0.1f);

  const rl::Network<float> net(c.agent.network, 3);
  rl::saveModel(net, (dir / "old.bin").string(), "agent=dqn\ncostmap.slice_2d=0\n");
  const ModelPolicy old = ModelPolicy::load((dir / "old.bin").string());
  EXPECT_EQ(old.info().sor_k, 50);
  EXPECT_DOUBLE_EQ(old.info().sor_std, 1.0);
  EXPECT_EQ(old.info().rescue_neighbors, 0);
  EXPECT_FALSE(old.shield().has_value());
  rl::saveModel(net, (dir / "bad.bin").string(), "agent=dqn\npipeline.sor_k=2.5\n");
  EXPECT_THROW(ModelPolicy::load((dir / "bad.bin").string()), Error);
  rl::saveModel(net, (dir / "bad.bin").string(), "agent=dqn\npipeline.rescue_neighbors=-1\npipeline.rescue_radius=0.1\n");
  EXPECT_THROW(ModelPolicy::load((dir / "bad.bin").string()), Error);
  rl::saveModel(net, (dir / "bad.bin").string(), "agent=dqn\npipeline.rescue_neighbors=2\npipeline.rescue_radius=0\n");
  EXPECT_THROW(ModelPolicy::load((dir / "bad.bin").string()), Error);
  rl::saveModel(net, (dir / "bad.bin").string(), "agent=dqn\nshield=1\nshield.horizon=-1\nshield.margin=0\n");
  EXPECT_THROW(ModelPolicy::load((dir / "bad.bin").string()), Error);
}

TEST(Configs, ShieldSectionIsCheckedByKey) {
  EXPECT_NE(message("{shield: {enabled: true, horizn: 1}}").find("horizn"), std::string::npos);
  EXPECT_NE(message("{shield: {horizon: 0}}").find("horizon"), std::string::npos);
  EXPECT_NE(message("{shield: {margin: -0.1}}").find("margin"), std::string::npos);
  EXPECT_NE(message("{shield: {enabled: maybe}}").find("enabled"), std::string::npos);
  EXPECT_NE(message("{algorithm: ppo, shield: {enabled: true}}").find("shield"), std::string::npos);
  const TrainConfig c = TrainConfig::fromYaml(YAML::Load("{shield: {enabled: true, horizon: 0.6}}"));
  EXPECT_TRUE(c.shield.enabled);
  EXPECT_DOUBLE_EQ(c.shield.horizon_s, 0.6);
  EXPECT_DOUBLE_EQ(c.shield.margin_m, ShieldConfig{}.margin_m);
}

}  // namespace
}  // namespace drqn::nav

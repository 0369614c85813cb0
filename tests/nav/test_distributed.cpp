// The scale-out's messages and shards in one process (the mpirun tests are in
// tests/tools/test_mpi.cpp): episode results cross as they are, a damaged message is refused,
// the shards of an evaluation are its episodes.
#include "drqn/nav/distributed/sharded_eval.hpp"
#include "drqn/nav/train/train_config.hpp"
#include "drqn/sim/env.hpp"

#include <gtest/gtest.h>

#include <stdexcept>

namespace drqn::nav {
namespace {

void expectSame(const EpisodeResult& a, const EpisodeResult& b) {
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.success, b.success);
  EXPECT_EQ(a.collision, b.collision);
  EXPECT_EQ(a.timeout, b.timeout);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.episode_return, b.episode_return);
  EXPECT_EQ(a.time_s, b.time_s);
  EXPECT_EQ(a.sum_abs_dw, b.sum_abs_dw);
  EXPECT_TRUE(a.scenario == b.scenario);
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (std::size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].x_m, b.trajectory[k].x_m);
    EXPECT_EQ(a.trajectory[k].y_m, b.trajectory[k].y_m);
    EXPECT_EQ(a.trajectory[k].yaw_rad, b.trajectory[k].yaw_rad);
  }
  EXPECT_EQ(a.actions, b.actions);
  EXPECT_EQ(a.drivers, b.drivers);
  ASSERT_EQ(a.cause.has_value(), b.cause.has_value());
  if (a.cause) {
    EXPECT_EQ(a.cause->obstacle, b.cause->obstacle);
    EXPECT_EQ(a.cause->type, b.cause->type);
    EXPECT_EQ(a.cause->elevated, b.cause->elevated);
    EXPECT_EQ(a.cause->map, b.cause->map);
  }
  EXPECT_EQ(a.perception.cells, b.perception.cells);
  EXPECT_EQ(a.perception.collisions, b.perception.collisions);
  EXPECT_EQ(a.agreement.steps, b.agreement.steps);
  EXPECT_EQ(a.agreement.agreed, b.agreement.agreed);
  EXPECT_EQ(a.agreement.near, b.agreement.near);
}

std::vector<EpisodeResult> greedyEpisodes(int episodes, int shard = 0, int shards = 1) {
  sim::EnvConfig env;
  env.scenario.family = sim::Family::Office;
  EvalOptions opt;
  opt.episodes = episodes;
  opt.first_seed = 1000;
  opt.threads = 1;
  opt.perception_report = true;
  opt.oracle_agreement = OracleConfig{};
  opt.shard = shard;
  opt.shards = shards;
  return runEpisodes(env, GreedyGoalPolicy(), opt);
}

TEST(Distributed, EpisodeResultsCrossAsTheyAre) {
  const auto results = greedyEpisodes(3);
  int collisions = 0;
  for (const auto& r : results) collisions += r.cause.has_value();
  ASSERT_GT(collisions, 0);  // the collision's cause crosses too
  ASSERT_GT(results[0].agreement.steps[0] + results[0].agreement.steps[1] + results[0].agreement.steps[2], 0);
  const auto back = distributed::unpackResults(distributed::packResults(results));
  ASSERT_EQ(back.size(), results.size());
  for (std::size_t i = 0; i < results.size(); ++i) expectSame(results[i], back[i]);
}

TEST(Distributed, ADamagedMessageIsRefused) {
  auto bytes = distributed::packResults(greedyEpisodes(1));
  auto shorter = bytes;
  shorter.resize(bytes.size() - 3);
  EXPECT_THROW(distributed::unpackResults(shorter), std::runtime_error);
  bytes.push_back(0);
  EXPECT_THROW(distributed::unpackResults(bytes), std::runtime_error);
}

TEST(Distributed, ShardsRunTheirOwnEpisodes) {
  const auto all = greedyEpisodes(5);
  const auto odd = greedyEpisodes(5, 1, 2);
  ASSERT_EQ(odd.size(), 5u);
  for (int i = 0; i < 5; ++i) {
    if (i % 2 == 1) {
      expectSame(all[i], odd[i]);
    } else {
      EXPECT_EQ(odd[i].steps, 0) << i;  // not this shard's
      EXPECT_TRUE(odd[i].trajectory.empty());
    }
  }
  sim::EnvConfig env;
  EvalOptions bad;
  bad.shard = 2;
  bad.shards = 2;
  EXPECT_THROW(runEpisodes(env, GreedyGoalPolicy(), bad), Error);
}

TEST(Distributed, OneProcessIsAWorldOfOne) {
  int argc = 1;
  char name[] = "test";
  char* args[] = {name, nullptr};
  char** argv = args;
  distributed::Comm comm(&argc, &argv);  // ctest starts no MPI launcher
  EXPECT_EQ(comm.rank(), 0);
  EXPECT_EQ(comm.size(), 1);
  EXPECT_FALSE(comm.distributed());
  EXPECT_EQ(comm.name(), "");
  sim::EnvConfig env;
  env.scenario.family = sim::Family::Office;
  EvalOptions opt;
  opt.episodes = 2;
  opt.first_seed = 1000;
  opt.threads = 1;
  opt.perception_report = true;
  opt.oracle_agreement = OracleConfig{};
  const auto a = distributed::runEpisodesSharded(comm, env, GreedyGoalPolicy(), opt);
  const auto b = greedyEpisodes(2);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) expectSame(a[i], b[i]);
}

TEST(Distributed, TrainingKeysRefuseBadValues) {
  TrainConfig c;
  c.train.sync_every = 0;
  EXPECT_THROW(c.validate(), Error);
  c.train.sync_every = 1;
  c.train.actor_timeout_s = 0;
  EXPECT_THROW(c.validate(), Error);
  c.train.actor_timeout_s = 0.5;
  EXPECT_NO_THROW(c.validate());
}

}  // namespace
}  // namespace drqn::nav

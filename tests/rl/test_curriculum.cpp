// Curriculum scheduler: level-up rule, window, history, state round trip.
#include "drqn/rl/curriculum.hpp"
#include "drqn/rl/tensor.hpp"

#include <gtest/gtest.h>

using namespace drqn::rl;

TEST(Curriculum, LevelsUpWhenTheWindowRateReachesTheThreshold) {
  CurriculumConfig c = paperCurriculum();
  c.window = 10;
  c.threshold = 0.8;
  Curriculum cur(c);
  EXPECT_EQ(cur.level(), 0);
  EXPECT_DOUBLE_EQ(cur.param("goal_max_m"), 1.0);
  // 7 successes then 3 failures: 0.7, stays
  for (int i = 0; i < 10; ++i) EXPECT_FALSE(cur.record(i < 7));
  EXPECT_EQ(cur.level(), 0);
  EXPECT_DOUBLE_EQ(cur.successRate(), 0.7);
  // each new success pushes out an old success: the rate stays 0.7 for 7 more episodes
  for (int i = 0; i < 7; ++i) EXPECT_FALSE(cur.record(true));
  EXPECT_DOUBLE_EQ(cur.successRate(), 0.7);
  // the 8th pushes out a failure: 0.8 over the last 10 → level up
  EXPECT_TRUE(cur.record(true));
  EXPECT_EQ(cur.level(), 1);
  EXPECT_DOUBLE_EQ(cur.successRate(), 0.0);  // window restarts
  ASSERT_EQ(cur.history().size(), 1u);
  EXPECT_EQ(cur.history()[0].episode, 18);
  EXPECT_DOUBLE_EQ(cur.history()[0].success_rate, 0.8);
  EXPECT_NE(cur.historyText().find("episode=18 level 0 -> 1 (level1) success_rate=0.8"), std::string::npos)
      << cur.historyText();
  EXPECT_THROW(cur.param("friction"), ConfigError);
}

TEST(Curriculum, NeverLeavesTheLastLevelAndFinalLevelIsFarEnough) {
  CurriculumConfig c = paperCurriculum();
  c.window = 3;
  Curriculum cur(c);
  for (int i = 0; i < 100; ++i) cur.record(true);
  EXPECT_EQ(cur.level(), cur.levels() - 1);
  EXPECT_EQ(cur.history().size(), static_cast<std::size_t>(cur.levels() - 1));
  EXPECT_GE(cur.param("goal_min_m"), 3.0);
}

TEST(Curriculum, StateRoundTripAndBadConfig) {
  CurriculumConfig c = paperCurriculum();
  c.window = 4;
  Curriculum a(c);
  for (int i = 0; i < 9; ++i) a.record(i % 3 != 0);
  Curriculum b(c);
  b.loadState(a.saveState());
  EXPECT_EQ(b.saveState(), a.saveState());
  EXPECT_EQ(b.record(true), a.record(true));
  EXPECT_EQ(b.level(), a.level());
  EXPECT_THROW(b.loadState("level=99\nepisodes=0\nrecent=\nhistory=\n"), Error);
  EXPECT_THROW(b.loadState("episodes=0\n"), Error);
  EXPECT_THROW(Curriculum(CurriculumConfig{}), ConfigError);
  c.threshold = 1.5;
  EXPECT_THROW(Curriculum{c}, ConfigError);
}

TEST(Curriculum, StartsAtItsStartLevelAndRestoresAWindow) {
  CurriculumConfig c = paperCurriculum();
  c.window = 4;
  c.threshold = 0.75;
  c.start_level = 2;
  Curriculum cur(c);
  EXPECT_EQ(cur.level(), 2);
  cur.restore(1, {true, false, true, true, true});  // the oldest beyond the window is dropped
  EXPECT_EQ(cur.level(), 1);
  EXPECT_EQ(cur.window(), (std::deque<bool>{false, true, true, true}));
  EXPECT_TRUE(cur.record(true));  // a full window, 4 successes ≥ 0.75 · 4
  EXPECT_EQ(cur.level(), 2);
  EXPECT_TRUE(cur.window().empty());
  EXPECT_THROW(cur.restore(9, {}), Error);
  c.start_level = 5;
  EXPECT_THROW(Curriculum{c}, ConfigError);
}

// PPO: the policy gradient of the clipped objective, and learning a contextual bandit.
#include "drqn/rl/ppo_agent.hpp"

#include "gradcheck.hpp"

#include <gtest/gtest.h>

using namespace drqn::rl;

namespace {

// One-step episodes: the map shows a cue (left or right half lit); action 0 is right for the left
// cue, action 1 for the right one (+1), any other action 0. Three actions, so chance is 1/3 per
// draw and 1/2 for a policy that only avoids action 2.
struct Bandit {
  int cue = 0;
  Rng rng;
  std::vector<std::uint8_t> map = std::vector<std::uint8_t>(36, 0);
  std::vector<float> state = std::vector<float>(1, 1.0f);
  explicit Bandit(std::uint64_t seed) : rng(seed) {}
  Frame reset() {
    cue = static_cast<int>(rng.uniformInt(2));
    std::fill(map.begin(), map.end(), 0);
    for (int r = 0; r < 6; ++r)
      for (int c = 0; c < 3; ++c) map[static_cast<std::size_t>(r * 6 + c + 3 * cue)] = 255;
    return Frame{map.data(), map.size(), state.data(), 1};
  }
  float reward(int a) const { return a == cue ? 1.0f : 0.0f; }
};

PpoConfig banditConfig() {
  PpoConfig c;
  NetworkConfig& n = c.network;
  n = ppoConfig(1);
  n.map_height = 6;
  n.map_width = 6;
  n.state_dim = 1;
  n.convs = {{8, 3, 1}, {8, 2, 2}};
  n.fc = {32};
  n.num_actions = 3;
  c.horizon = 128;
  c.minibatch = 32;
  c.epochs = 4;
  c.optimizer.learning_rate = 1e-3;
  c.seed = 4;
  return c;
}

double greedySuccess(PpoAgent& agent, std::uint64_t seed) {
  Bandit env(seed);
  int wins = 0;
  for (int i = 0; i < 200; ++i) {
    agent.beginEpisode(env.reset());
    const int a = agent.act(false);
    wins += env.reward(a) > 0;
    agent.observe(a, env.reward(a), true, env.reset());
  }
  return wins / 200.0;
}

}  // namespace

TEST(Ppo, LossGradientMatchesCentralDifferences) {
  using drqn::rl::test::Md;
  Rng rng(17);
  const int A = 5, B = 6;
  Md logits = drqn::rl::test::randomMatrix(A, B, rng, 2.0), value = drqn::rl::test::randomMatrix(1, B, rng);
  std::vector<int> actions(B);
  Vector<double> old_logp(B), adv(B), ret(B);
  for (int b = 0; b < B; ++b) {
    actions[static_cast<std::size_t>(b)] = static_cast<int>(rng.uniformInt(A));
    // old log-probabilities around the current ones: ratios inside and outside [1 − ε, 1 + ε]
    const double lse = std::log((logits.col(b).array() - logits.col(b).maxCoeff()).exp().sum()) + logits.col(b).maxCoeff();
    old_logp(b) = logits(actions[static_cast<std::size_t>(b)], b) - lse + (b % 3 - 1) * 0.5;
    adv(b) = (b % 2 ? 1.0 : -1.0) * (0.5 + rng.uniform());
    ret(b) = rng.normal();
  }
  Md dl, dv, dl2, dv2;
  auto loss = [&] { return ppoLoss<double>(logits, value, actions, old_logp, adv, ret, 0.2, 0.5, 0.01, dl2, dv2); };
  ppoLoss<double>(logits, value, actions, old_logp, adv, ret, 0.2, 0.5, 0.01, dl, dv);
  EXPECT_LT(drqn::rl::test::checkGradient(logits, dl, loss, rng), 1e-4);
  EXPECT_LT(drqn::rl::test::checkGradient(value, dv, loss, rng), 1e-4);
  PpoStats st;
  ppoLoss<double>(logits, value, actions, old_logp, adv, ret, 0.2, 0.5, 0.01, dl, dv, &st);
  EXPECT_GT(st.clip_fraction, 0.0);  // some samples are clipped, so both branches are covered
  EXPECT_LT(st.clip_fraction, B);
}

TEST(Ppo, ImprovesAContextualBandit) {
  PpoAgent agent(banditConfig());
  Bandit env(1);
  double first_rollout_return = -1, last_rollout_return = 0;
  for (int it = 0; it < 25; ++it) {
    double ret = 0;
    while (!agent.rolloutFull()) {
      agent.beginEpisode(env.reset());
      const int a = agent.act();
      const float r = env.reward(a);
      ret += r;
      agent.observe(a, r, true, env.reset());
    }
    ret /= agent.config().horizon;
    if (first_rollout_return < 0) first_rollout_return = ret;
    last_rollout_return = ret;
    const PpoStats s = agent.update();
    EXPECT_TRUE(std::isfinite(s.policy_loss) && std::isfinite(s.value_loss));
  }
  EXPECT_LT(first_rollout_return, 0.5) << "seed 4";  // near chance (1/3) at the start
  EXPECT_GT(last_rollout_return, 0.8) << "seed 4";
  EXPECT_GE(greedySuccess(agent, 99), 0.95) << "seed 4";
}

TEST(Ppo, RejectsBadConfigsAndMisuse) {
  PpoConfig c = banditConfig();
  c.network = dqnConfig(1);
  EXPECT_THROW(PpoAgent{c}, ConfigError);
  c = banditConfig();
  c.clip = 0;
  EXPECT_THROW(PpoAgent{c}, ConfigError);
  PpoAgent agent(banditConfig());
  EXPECT_THROW(agent.act(), Error);
  EXPECT_THROW(agent.update(), Error);
  Bandit env(2);
  agent.beginEpisode(env.reset());
  const int a = agent.act();
  EXPECT_THROW(agent.observe((a + 1) % 3, 0.0f, true, env.reset()), Error);
}

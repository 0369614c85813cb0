// Double DQN / DRQN agent: targets by hand, a gridworld, a memory task, checkpoints, bad input,
// DQfD's large-margin loss (values by hand, gradient, learning the teacher's actions).
#include "drqn/rl/dqn_agent.hpp"

#include "gradcheck.hpp"
#include "network_values.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

using namespace drqn::rl;

namespace {

std::string tempPath(const std::string& name) { return (drqn::test::tempDir() / ("rl_test_" + name)).string(); }

// 4x4 gridworld drawn as a 4x4 image: agent 255, goal 128. Start (0,0), goal (3,3).
// Actions: 0 up, 1 down, 2 left, 3 right. −1 per step, +10 on reaching the goal (terminal),
// timeout after 20 steps. Optimal return: 5·(−1) + 10 = 5 in 6 steps.
struct Grid {
  int r = 0, c = 0, t = 0;
  std::vector<std::uint8_t> map = std::vector<std::uint8_t>(16, 0);
  std::vector<float> state;  // none
  Frame frame() {
    std::fill(map.begin(), map.end(), 0);
    map[15] = 128;
    map[static_cast<std::size_t>(r * 4 + c)] = 255;
    return Frame{map.data(), map.size(), state.data(), 0};
  }
  Frame reset() {
    r = c = t = 0;
    return frame();
  }
  // returns reward; sets done/terminal
  float step(int a, bool& done, bool& terminal) {
    if (a == 0) r = std::max(0, r - 1);
    if (a == 1) r = std::min(3, r + 1);
    if (a == 2) c = std::max(0, c - 1);
    if (a == 3) c = std::min(3, c + 1);
    ++t;
    terminal = r == 3 && c == 3;
    done = terminal || t >= 20;
    return terminal ? 10.0f : -1.0f;
  }
};

DqnConfig gridConfig(std::uint64_t seed) {
  DqnConfig c;
  NetworkConfig& n = c.network;
  n = dqnConfig(1);
  n.map_height = 4;
  n.map_width = 4;
  n.state_dim = 0;
  n.convs = {{16, 2, 1}, {16, 2, 1}};  // 4 → 3 → 2
  n.fc = {64};
  n.num_actions = 4;
  c.batch_size = 32;
  c.replay_capacity = 5000;
  c.target_period = 100;
  c.epsilon_decay_steps = 2000;
  c.gamma = 0.9;
  c.seed = seed;
  return c;
}

double greedyReturn(DqnAgent& agent, Grid& env) {
  agent.beginEpisode(env.reset());
  double ret = 0;
  bool done = false, terminal = false;
  while (!done) {
    const int a = agent.act(false);
    ret += env.step(a, done, terminal);
    agent.observe(a, 0.0f, terminal, env.frame());
  }
  return ret;
}

// The memory task: a cue (left or right half lit) at step 0, blank maps at steps 1 and 2; at
// step 2 the action must name the cue (+1, else −1). State: [steps left].
struct Memory {
  int cue = 0, t = 0;
  Rng rng;
  std::vector<std::uint8_t> map = std::vector<std::uint8_t>(36, 0);
  std::vector<float> state = std::vector<float>(1, 0.0f);
  explicit Memory(std::uint64_t seed) : rng(seed) {}
  Frame frame() {
    std::fill(map.begin(), map.end(), 0);
    if (t == 0)
      for (int r = 0; r < 6; ++r)
        for (int c = 0; c < 3; ++c) map[static_cast<std::size_t>(r * 6 + c + 3 * cue)] = 255;
    state[0] = static_cast<float>(2 - t);
    return Frame{map.data(), map.size(), state.data(), 1};
  }
  Frame reset() {
    cue = static_cast<int>(rng.uniformInt(2));
    t = 0;
    return frame();
  }
  float step(int a, bool& done) {
    float r = 0;
    if (t == 2) r = a == cue ? 1.0f : -1.0f;
    ++t;
    done = t == 3;
    return r;
  }
};

DqnConfig memoryConfig(bool lstm, std::uint64_t seed) {
  DqnConfig c;
  NetworkConfig& n = c.network;
  n = lstm ? drqnConfig() : dqnConfig(1);
  n.map_height = 6;
  n.map_width = 6;
  n.state_dim = 1;
  n.convs = {{8, 3, 1}, {8, 2, 2}};  // 6 → 4 → 2
  if (lstm) n.lstm_hidden = 16;
  n.fc = {32};
  n.num_actions = 2;
  c.batch_size = 32;
  c.replay_capacity = 3000;
  c.target_period = 50;
  c.epsilon_decay_steps = 900;
  c.seed = seed;
  return c;
}

double trainMemory(DqnAgent& agent, int episodes, std::uint64_t env_seed) {
  Memory env(env_seed);
  for (int e = 0; e < episodes; ++e) {
    agent.beginEpisode(env.reset());
    bool done = false;
    while (!done) {
      const int a = agent.act();
      const float r = env.step(a, done);
      agent.observe(a, r, done, env.frame());
      if (agent.replay().size() >= 200) agent.update();
    }
  }
  Memory test(env_seed + 1000);
  int wins = 0;
  const int n = 200;
  for (int e = 0; e < n; ++e) {
    agent.beginEpisode(test.reset());
    bool done = false;
    float r = 0;
    while (!done) {
      const int a = agent.act(false);
      r = test.step(a, done);
      agent.observe(a, r, done, test.frame());
    }
    wins += r > 0;
  }
  return static_cast<double>(wins) / n;
}

// Memory-task episodes with fixed actions (drawn from `seed`, not from the agent), each step
// labelled with the teacher's action `cue` when `label` (the right answer at the last step).
void feedMemory(DqnAgent& agent, int episodes, std::uint64_t seed, bool label, float reward_scale = 1.0f) {
  Memory env(seed);
  Rng actions(seed + 77);
  for (int e = 0; e < episodes; ++e) {
    agent.beginEpisode(env.reset());
    bool done = false;
    while (!done) {
      const int a = static_cast<int>(actions.uniformInt(2));
      const int cue = env.cue;
      const float r = env.step(a, done);
      agent.observe(a, reward_scale * r, done, env.frame(), label ? cue : -1);
    }
  }
}

// Greedy actions equal to the cue on every step of `episodes` test episodes.
double teacherAgreement(DqnAgent& agent, int episodes, std::uint64_t seed) {
  Memory env(seed);
  int same = 0, steps = 0;
  for (int e = 0; e < episodes; ++e) {
    agent.beginEpisode(env.reset());
    bool done = false;
    while (!done) {
      const int a = agent.act(false);
      same += a == env.cue;
      ++steps;
      const float r = env.step(a, done);
      agent.observe(a, r, done, env.frame());
    }
  }
  return static_cast<double>(same) / steps;
}

void expectSameParameters(const DqnAgent& a, const DqnAgent& b) {
  auto pa = const_cast<DqnAgent&>(a).online().parameters();
  auto pb = const_cast<DqnAgent&>(b).online().parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i]->value, pb[i]->value) << pa[i]->name;
}

}  // namespace

TEST(DqnAgentMargin, ValuesByHand) {
  Matrix<double> q(3, 1), dq;
  q << 1, 2, 0.5;
  int n = -1;
  // max(1 + 0, 2 + 0.8, 0.5 + 0.8) − 1
  EXPECT_DOUBLE_EQ(largeMarginLoss<double>(q, {0}, 0.8, dq, &n), 1.8);
  EXPECT_EQ(n, 1);
  EXPECT_EQ(dq(0, 0), -1.0);
  EXPECT_EQ(dq(1, 0), 1.0);
  EXPECT_EQ(dq(2, 0), 0.0);
  // teacher's action 1: max(1.8, 2, 1.3) − 2 = 0, no gradient
  EXPECT_EQ(largeMarginLoss<double>(q, {1}, 0.8, dq), 0.0);
  EXPECT_EQ(dq.cwiseAbs().sum(), 0.0);
  // the teacher's action already best by more than the margin: 0
  q << 3, 2, 0.5;
  EXPECT_EQ(largeMarginLoss<double>(q, {0}, 0.8, dq), 0.0);
  EXPECT_EQ(dq.cwiseAbs().sum(), 0.0);
  // best, but by less than the margin: max(3, 2.5 + 0.8, 0.8) − 3
  q << 3, 2.5, 0;
  EXPECT_DOUBLE_EQ(largeMarginLoss<double>(q, {0}, 0.8, dq), 0.3);
  // margin 0: how far the best action leads the teacher's
  EXPECT_DOUBLE_EQ(largeMarginLoss<double>(q, {2}, 0.0, dq), 3.0);
  // a batch: the mean over all columns, unlabelled ones adding nothing
  Matrix<float> qb(3, 3), dqb;
  qb << 1, 7, 3,  //
      2, 7, 2,    //
      0.5f, 7, 0;
  EXPECT_FLOAT_EQ(largeMarginLoss<float>(qb, {0, -1, 0}, 0.8f, dqb, &n), (1.8f + 0.0f + 0.0f) / 3);
  EXPECT_EQ(n, 2);
  EXPECT_FLOAT_EQ(dqb(1, 0), 1.0f / 3);
  EXPECT_FLOAT_EQ(dqb(0, 0), -1.0f / 3);
  EXPECT_EQ(dqb.col(1).cwiseAbs().sum(), 0.0f);
  EXPECT_FLOAT_EQ(largeMarginLoss<float>(qb, {-1, -1, -1}, 0.8f, dqb, &n), 0.0f);
  EXPECT_EQ(n, 0);
  EXPECT_THROW(largeMarginLoss<float>(qb, {0, 3, -1}, 0.8f, dqb), Error);
  EXPECT_THROW(largeMarginLoss<float>(qb, {0, -2, -1}, 0.8f, dqb), Error);
  EXPECT_THROW(largeMarginLoss<float>(qb, {0, 1}, 0.8f, dqb), ShapeError);
}

TEST(DqnAgentMargin, PerActionMarginsByHand) {
  Matrix<double> q(3, 2), l(3, 2), dq;
  q << 1, 1,  //
      2, 2,   //
      0.5, 0.5;
  l << 0.9, 0,  // the label's own margin is never used
      0.1, 0.1,  //
      2.0, 2.0;
  // column 0, label 0: max(1, 2 + 0.1, 0.5 + 2) − 1 = 1.5 (the far action); column 1, label 1:
  // max(1 + 0, 2, 0.5 + 2) − 2 = 0.5
  EXPECT_DOUBLE_EQ(largeMarginLoss<double>(q, {0, 1}, 0.8, dq, nullptr, nullptr, &l), (1.5 + 0.5) / 2);
  EXPECT_EQ(dq(2, 0), 0.5);
  EXPECT_EQ(dq(0, 0), -0.5);
  EXPECT_EQ(dq(2, 1), 0.5);
  EXPECT_EQ(dq(1, 1), -0.5);
  EXPECT_EQ(dq(1, 0), 0.0);
  // margins all equal to `margin`: the plain loss
  Matrix<double> same = Matrix<double>::Constant(3, 2, 0.8), dq2;
  EXPECT_EQ(largeMarginLoss<double>(q, {0, 1}, 0.8, dq, nullptr, nullptr, &same),
            largeMarginLoss<double>(q, {0, 1}, 0.8, dq2));
  EXPECT_EQ(dq, dq2);
  Matrix<double> wrong(2, 2);
  EXPECT_THROW(largeMarginLoss<double>(q, {0, 1}, 0.8, dq, nullptr, nullptr, &wrong), ShapeError);
}

TEST(DqnAgentMargin, PerActionMarginGradientMatchesCentralDifferences) {
  using drqn::rl::test::Md;
  Rng rng(22);
  const int A = 5, B = 8;
  Md q = drqn::rl::test::randomMatrix(A, B, rng);
  Md l = (drqn::rl::test::randomMatrix(A, B, rng).array() + 1.0) * 0.5;
  std::vector<int> teacher(B);
  for (int b = 0; b < B; ++b) teacher[static_cast<std::size_t>(b)] = b % 4 == 3 ? -1 : static_cast<int>(rng.uniformInt(A));
  Md dq, dq2;
  auto loss = [&] { return largeMarginLoss<double>(q, teacher, 0.4, dq2, nullptr, nullptr, &l); };
  EXPECT_GT(largeMarginLoss<double>(q, teacher, 0.4, dq, nullptr, nullptr, &l), 0.0);
  EXPECT_GT(dq.cwiseAbs().sum(), 0.0);
  EXPECT_LT(drqn::rl::test::checkGradient(q, dq, loss, rng), 1e-8);
}

TEST(DqnAgentMargin, CountsTheLabelsTheGreedyActionMatches) {
  Matrix<float> q(3, 4), dq;
  q << 1, 3, 2, 2,  //
      2, 2, 2, 2,   //
      0.5f, 0, 1, 9;
  int n = -1, agreed = -1;
  // column 0: greedy 1, label 0; column 1: greedy 0 = label (leading by less than the margin);
  // column 2: a tie between 0 and 1 goes to 0, label 1; column 3: unlabelled
  largeMarginLoss<float>(q, {0, 0, 1, -1}, 0.8f, dq, &n, &agreed);
  EXPECT_EQ(n, 3);
  EXPECT_EQ(agreed, 1);
  largeMarginLoss<float>(q, {1, 0, 0, 2}, 0.8f, dq, &n, &agreed);
  EXPECT_EQ(n, 4);
  EXPECT_EQ(agreed, 4);
}

TEST(DqnAgentMargin, GradientMatchesCentralDifferences) {
  using drqn::rl::test::Md;
  Rng rng(21);
  const int A = 5, B = 8;
  Md q = drqn::rl::test::randomMatrix(A, B, rng);
  std::vector<int> teacher(B);
  for (int b = 0; b < B; ++b) teacher[static_cast<std::size_t>(b)] = b % 4 == 3 ? -1 : static_cast<int>(rng.uniformInt(A));
  q(teacher[0], 0) += 3.0;  // one column where the teacher's action already leads by the margin
  Md dq, dq2;
  auto loss = [&] { return largeMarginLoss<double>(q, teacher, 0.4, dq2); };
  const double l = largeMarginLoss<double>(q, teacher, 0.4, dq);
  EXPECT_GT(l, 0.0);
  EXPECT_EQ(dq.col(0).cwiseAbs().sum(), 0.0);
  EXPECT_GT(dq.cwiseAbs().sum(), 0.0);
  EXPECT_LT(drqn::rl::test::checkGradient(q, dq, loss, rng), 1e-8);

  // through a DRQN (the recurrent agent's loss is on the window's last step): d loss / d params
  NetworkConfig n = memoryConfig(true, 1).network;
  Network<double> net(n, 3);
  const int Bn = 4, T = n.unroll;
  Workspace<double> ws;
  ws.resizeInput(n.frames_per_step * n.map_height * n.map_width, n.state_dim, T, Bn);
  ws.maps = (drqn::rl::test::randomMatrix(ws.maps.rows(), ws.maps.cols(), rng).array() + 1.0) / 2.0;
  ws.states = drqn::rl::test::randomMatrix(ws.states.rows(), ws.states.cols(), rng);
  const std::vector<int> tn{1, -1, 0, 1};
  auto net_loss = [&] {
    Workspace<double> w2;
    net.forward(ws.maps, ws.states, Bn, w2);
    Md d;
    return largeMarginLoss<double>(w2.out, tn, 0.8, d);
  };
  net.zeroGrad();
  net.forward(ws, Bn);
  ASSERT_EQ(ws.out.cols(), Bn);
  Md dqn;
  EXPECT_GT(largeMarginLoss<double>(ws.out, tn, 0.8, dqn), 0.0);
  net.backward(ws, dqn);
  // Through the network's parameters. J_E does not depend on the dueling value stream (V shifts
  // every Q of a column alike), so its gradient there is zero: checked as such, since a relative
  // error between two rounding noises means nothing.
  const double base = net_loss();
  for (auto* p : net.parameters()) {
    SCOPED_TRACE(p->name);
    if (p->name.rfind("value.", 0) == 0) {
      EXPECT_LT(p->grad.cwiseAbs().maxCoeff(), 1e-12);
      p->value.array() += 0.25;
      EXPECT_NEAR(net_loss(), base, 1e-12);
      p->value.array() -= 0.25;
      continue;
    }
    EXPECT_GT(p->grad.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_LT(drqn::rl::test::checkGradient(p->value, p->grad, net_loss, rng, 20), 1e-4);
  }
}

TEST(DqnAgentMargin, MarginAloneTeachesAFixedBatch) {
  // Only the margin term, on 8 fixed inputs with the teacher's actions drawn at random: Adam on
  // J_E makes the greedy action the teacher's on every one of them.
  NetworkConfig n = memoryConfig(true, 1).network;
  n.num_actions = 4;
  Network<float> net(n, 7);
  Optimizer opt(OptimizerConfig{});
  Rng rng(5);
  const int B = 8;
  Workspace<float> ws;
  ws.resizeInput(n.frames_per_step * n.map_height * n.map_width, n.state_dim, n.unroll, B);
  for (Eigen::Index i = 0; i < ws.maps.size(); ++i) ws.maps.data()[i] = static_cast<float>(rng.uniformInt(2));
  for (Eigen::Index i = 0; i < ws.states.size(); ++i) ws.states.data()[i] = static_cast<float>(rng.uniform());
  std::vector<int> teacher(B);
  for (auto& t : teacher) t = static_cast<int>(rng.uniformInt(4));
  Matrix<float> dq;
  float first = 0, last = 0;
  for (int it = 0; it < 300; ++it) {
    net.zeroGrad();
    net.forward(ws, B);
    last = largeMarginLoss<float>(ws.out, teacher, 0.8f, dq);
    if (it == 0) first = last;
    net.backward(ws, dq);
    opt.step(net.parameters());
  }
  EXPECT_GT(first, 0.3f);
  EXPECT_LT(last, 0.02f);  // (nearly) every teacher action leads by the margin
  net.forward(ws, B);
  for (int b = 0; b < B; ++b) {
    Eigen::Index a = 0;
    ws.out.col(b).maxCoeff(&a);
    EXPECT_EQ(a, teacher[static_cast<std::size_t>(b)]) << "sample " << b;
  }
}

TEST(DqnAgent, MarginWeightFadesLinearly) {
  DqnConfig c;
  EXPECT_EQ(c.margin, 0.8);
  EXPECT_EQ(c.margin_weight, 0.0);
  EXPECT_EQ(c.marginWeight(0), 0.0);
  c.margin_weight = 1.0;
  EXPECT_EQ(c.marginWeight(12345), 1.0);  // no final weight: constant
  c.margin_decay_updates = 100;
  EXPECT_EQ(c.marginWeight(50), 1.0);
  c.margin_weight_final = 0.2;
  EXPECT_EQ(c.marginWeight(0), 1.0);
  EXPECT_NEAR(c.marginWeight(50), 0.6, 1e-12);
  EXPECT_NEAR(c.marginWeight(75), 0.4, 1e-12);
  EXPECT_EQ(c.marginWeight(100), 0.2);
  EXPECT_EQ(c.marginWeight(1000), 0.2);
  c.margin_decay_updates = 0;  // 0: constant start weight
  EXPECT_EQ(c.marginWeight(1000), 1.0);
  EXPECT_NO_THROW(c.validate());
  c.margin_weight = -1;
  EXPECT_THROW(c.validate(), ConfigError);
  c.margin_weight = 1;
  c.margin = -0.1;
  EXPECT_THROW(c.validate(), ConfigError);
  c.margin = 0.8;
  c.margin_weight_final = -0.5;
  EXPECT_THROW(c.validate(), ConfigError);
  c.margin_weight_final = 0.0;
  c.margin_decay_updates = -1;
  EXPECT_THROW(c.validate(), ConfigError);
}

TEST(DqnAgent, ZeroMarginWeightLeavesTheUpdateBitIdentical) {
  // Same seed, same steps and so the same batches: labels in the replay and the margin keys set
  // with weight 0 change nothing in the update; a positive weight does.
  for (const bool stored : {false, true}) {
    SCOPED_TRACE(stored ? "stored state, burn-in 2" : "zero-state windows");
    DqnConfig c = memoryConfig(true, 8);
    c.batch_size = 16;
    c.n_step = 2;
    if (stored) {
      c.stored_state = true;
      c.burn_in = 2;
    }
    DqnConfig zero = c;
    zero.margin = 0.5;
    zero.margin_weight = 0.0;
    zero.margin_weight_final = 0.0;
    zero.margin_decay_updates = 10;
    DqnConfig on = c;
    on.margin_weight = 1.0;
    DqnAgent plain(c), labelled(zero), margin(on);
    feedMemory(plain, 30, 4, false);
    feedMemory(labelled, 30, 4, true);
    feedMemory(margin, 30, 4, true);
    for (int i = 0; i < 20; ++i) {
      const UpdateStats sp = plain.update(), sl = labelled.update(), sm = margin.update();
      EXPECT_EQ(sp.loss, sl.loss);
      EXPECT_EQ(sp.grad_norm, sl.grad_norm);
      EXPECT_EQ(sp.mean_q, sl.mean_q);
      EXPECT_EQ(sl.margin_loss, 0.0);
      EXPECT_EQ(sl.labelled, 0);
      EXPECT_EQ(sm.labelled, 16);  // every step of these episodes is labelled
      EXPECT_GT(sm.margin_loss, 0.0);
    }
    expectSameParameters(plain, labelled);
    const auto pp = plain.online().parameters();
    const auto pm = margin.online().parameters();
    double diff = 0;
    for (std::size_t i = 0; i < pp.size(); ++i) diff += (pp[i]->value - pm[i]->value).cwiseAbs().sum();
    EXPECT_GT(diff, 0.0);
  }
}

TEST(DqnAgent, MarginLossMakesTheGreedyActionTheTeachers) {
  // A recurrent agent trained on labelled memory-task episodes with all rewards 0 (TD targets
  // 0 for γ = 0): after a few hundred updates the greedy action is the teacher's (the cue seen
  // two steps earlier) on every step, which is also the task's answer.
  DqnConfig c = memoryConfig(true, 9);
  c.gamma = 0.0;
  c.margin_weight = 1.0;
  DqnAgent agent(c);
  feedMemory(agent, 40, 6, true, 0.0f);
  UpdateStats st;
  for (int i = 0; i < 300; ++i) st = agent.update();
  EXPECT_LT(st.margin_loss, 0.05);
  EXPECT_EQ(teacherAgreement(agent, 50, 31), 1.0);
}

TEST(DqnAgent, TdWeightZeroIsTheMarginLossAlone) {
  // td_weight 1 is the plain update bit for bit; td_weight 0 learns the labels alone (rewards
  // that would teach the other action change nothing) and leaves the network as it is on a
  // replay without labels.
  DqnConfig c = memoryConfig(true, 12);
  c.batch_size = 16;
  c.margin_weight = 1.0;
  DqnConfig one = c;
  one.td_weight = 1.0;
  DqnConfig zero = c;
  zero.td_weight = 0.0;
  DqnAgent plain(c), weighted(one), cloning(zero), unlabelled(zero);
  feedMemory(plain, 30, 4, true);
  feedMemory(weighted, 30, 4, true);
  feedMemory(cloning, 40, 6, true, -1.0f);  // rewards for the wrong answer
  feedMemory(unlabelled, 30, 4, false);
  const auto before = unlabelled.online().parameters();
  std::vector<Matrix<float>> start;
  for (const auto* p : before) start.push_back(p->value);
  UpdateStats sc;
  for (int i = 0; i < 300; ++i) {
    const UpdateStats sp = plain.update(), sw = weighted.update();
    sc = cloning.update();
    const UpdateStats su = unlabelled.update();
    EXPECT_EQ(sp.loss, sw.loss);
    EXPECT_EQ(su.loss, 0.0);
    EXPECT_EQ(su.grad_norm, 0.0);
  }
  expectSameParameters(plain, weighted);
  const auto after = unlabelled.online().parameters();
  for (std::size_t i = 0; i < after.size(); ++i) EXPECT_EQ((after[i]->value - start[i]).cwiseAbs().maxCoeff(), 0.0f);
  EXPECT_EQ(sc.loss, sc.margin_loss);
  EXPECT_LT(sc.margin_loss, 0.05);
  EXPECT_EQ(teacherAgreement(cloning, 50, 31), 1.0);
  DqnConfig bad = c;
  bad.td_weight = -1.0;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad.td_weight = 0.0;
  bad.margin_weight = 0.0;
  EXPECT_THROW(bad.validate(), ConfigError);
}

// Copycat data: each step's label is the sign of the goal bearing (state 1, ±0.1), and ω
// (state 3) is ±0.9 with the same sign, as when a teacher's last turn shows in the velocities.
DqnConfig copycatConfig(double shuffle) {
  DqnConfig c = memoryConfig(true, 5);  // the memory task's 6×6 DRQN with two actions
  c.network.state_dim = 4;
  c.network.convs = {{4, 3, 1}, {4, 2, 2}};
  c.network.fc = {16};
  c.td_weight = 0.0;
  c.margin_weight = 1.0;
  c.velocity_shuffle = shuffle;
  return c;
}

int greedyFor(DqnAgent& agent, float bearing, float omega) {
  const std::vector<std::uint8_t> map(36, 0);
  const std::vector<float> st{2.0f, bearing, 0.2f, omega};
  agent.beginEpisode(Frame{map.data(), map.size(), st.data(), st.size()});
  return agent.act(false);
}

TEST(DqnAgent, VelocityShuffleLearnsFromTheBearingNotFromTheLastTurn) {
  // Trained on copycat data, the plain clone follows ω where it and the bearing disagree; with
  // every window's velocities another sample's, it follows the bearing (and still fits it).
  for (const double shuffle : {0.0, 1.0}) {
    SCOPED_TRACE(shuffle);
    DqnAgent agent(copycatConfig(shuffle));
    Rng rng(8);
    const std::vector<std::uint8_t> map(36, 0);
    for (int e = 0; e < 40; ++e) {
      auto frame = [&](float sign, std::vector<float>& st) {
        st = {2.0f, 0.1f * sign, 0.2f, 0.9f * sign};
        return Frame{map.data(), map.size(), st.data(), st.size()};
      };
      std::vector<float> st;
      float sign = rng.uniform() < 0.5 ? -1.0f : 1.0f;
      agent.beginEpisode(frame(sign, st));
      for (int t = 0; t < 10; ++t) {
        const int label = sign > 0 ? 1 : 0;
        sign = rng.uniform() < 0.5 ? -1.0f : 1.0f;
        std::vector<float> next;
        agent.observe(0, 0.0f, t == 9, frame(sign, next), label);
      }
    }
    for (int i = 0; i < 400; ++i) agent.update();
    EXPECT_EQ(greedyFor(agent, 0.1f, 0.9f), 1);
    EXPECT_EQ(greedyFor(agent, -0.1f, -0.9f), 0);
    if (shuffle == 0.0) {
      EXPECT_EQ(greedyFor(agent, 0.1f, -0.9f), 0);  // the last turn, not the bearing
      EXPECT_EQ(greedyFor(agent, -0.1f, 0.9f), 1);
    } else {
      EXPECT_EQ(greedyFor(agent, 0.1f, -0.9f), 1);  // the bearing
      EXPECT_EQ(greedyFor(agent, -0.1f, 0.9f), 0);
    }
  }
  DqnConfig bad = copycatConfig(1.5);
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = copycatConfig(0.5);
  bad.network.state_dim = 1;
  EXPECT_THROW(bad.validate(), ConfigError);
}

// 6×6 maps, [distance, bearing, v, ω], 6 actions = 2 speeds × 3 turns (mirror: turn ↔ −turn).
DqnConfig mirrorConfig(bool lstm, double mirror) {
  DqnConfig c = memoryConfig(lstm, 13);
  if (!lstm) c.network.frames_per_step = 3;  // channels of one step swapped together
  c.network.state_dim = 4;
  c.network.num_actions = 6;
  c.network.dueling = true;
  c.batch_size = 16;
  c.n_step = 2;
  c.margin_weight = 1.0;
  c.mirror = mirror;
  c.mirror_actions = {2, 1, 0, 5, 4, 3};
  return c;
}

// Random episodes (maps, states, actions, labels, rewards from `seed`), fed as drawn or as
// their mirror images.
void feedRandomEpisodes(DqnAgent& agent, bool mirrored, std::uint64_t seed) {
  Rng rng(seed);
  const int mirror_of[6] = {2, 1, 0, 5, 4, 3};
  std::vector<std::uint8_t> map(36);
  std::vector<float> st(4);
  auto frame = [&] {
    for (auto& m : map) m = static_cast<std::uint8_t>(rng.uniformInt(4) * 85);
    st = {static_cast<float>(rng.uniform() * 3), static_cast<float>(rng.uniform() * 6 - 3),
          static_cast<float>(rng.uniform() * 0.6), static_cast<float>(rng.uniform() * 1.8 - 0.9)};
    if (mirrored) {
      for (int r = 0; r < 6; ++r) std::reverse(map.begin() + r * 6, map.begin() + r * 6 + 6);
      st[1] = -st[1];
      st[3] = -st[3];
    }
    return Frame{map.data(), map.size(), st.data(), st.size()};
  };
  for (int e = 0; e < 12; ++e) {
    agent.beginEpisode(frame());
    const int len = 3 + static_cast<int>(rng.uniformInt(6));
    for (int t = 0; t < len; ++t) {
      int a = static_cast<int>(rng.uniformInt(6));
      int label = rng.uniform() < 0.3 ? -1 : static_cast<int>(rng.uniformInt(6));
      const auto reward = static_cast<float>(rng.uniform() * 2 - 1);
      if (mirrored) {
        a = mirror_of[a];
        if (label >= 0) label = mirror_of[label];
      }
      agent.observe(a, reward, t + 1 == len && e % 2 == 0, frame(), label);
    }
  }
}

TEST(DqnAgent, MirroredUpdateIsTheUpdateOnTheMirroredEpisodes) {
  // With every sample mirrored, updates on the episodes are bit for bit those of the plain agent
  // on the episodes' mirror images (maps' columns reversed, bearing and ω negated, actions and
  // labels mirrored), for a DRQN window of 3 steps and a DQN step of 3 channels alike.
  for (const bool lstm : {true, false}) {
    SCOPED_TRACE(lstm);
    DqnAgent mirroring(mirrorConfig(lstm, 1.0)), plain(mirrorConfig(lstm, 0.0)), unmirrored(mirrorConfig(lstm, 0.0));
    feedRandomEpisodes(mirroring, false, 5);
    feedRandomEpisodes(plain, true, 5);
    feedRandomEpisodes(unmirrored, false, 5);
    for (int i = 0; i < 6; ++i) {
      const UpdateStats sm = mirroring.update(), sp = plain.update(), su = unmirrored.update();
      EXPECT_EQ(sm.loss, sp.loss) << i;
      EXPECT_EQ(sm.margin_loss, sp.margin_loss) << i;
      EXPECT_EQ(sm.agreed, sp.agreed) << i;
      EXPECT_GT(sm.labelled, 0);
      if (i == 0) {
        EXPECT_NE(sm.loss, su.loss);  // the mirror image is another sample
      }
    }
    expectSameParameters(mirroring, plain);
  }
}

TEST(DqnAgent, MirrorConfigurationErrors) {
  EXPECT_NO_THROW(mirrorConfig(true, 0.5).validate());
  DqnConfig bad = mirrorConfig(true, 1.5);
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = mirrorConfig(true, 0.5);
  bad.mirror_actions = {2, 1, 0, 5, 4};
  EXPECT_THROW(bad.validate(), ConfigError);
  bad.mirror_actions = {1, 2, 0, 5, 4, 3};  // a permutation, not an involution
  EXPECT_THROW(bad.validate(), ConfigError);
  bad.mirror_actions = {2, 1, 0, 5, 4, 6};
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = mirrorConfig(true, 0.5);
  bad.network.state_dim = 2;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = mirrorConfig(true, 0.5);
  bad.stored_state = true;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = mirrorConfig(true, 0.0);
  bad.mirror_actions.clear();
  EXPECT_NO_THROW(bad.validate());
}

TEST(DqnAgent, LearningRateScheduleByHand) {
  DqnConfig c = memoryConfig(true, 3);
  c.optimizer.learning_rate = 1e-3;
  EXPECT_DOUBLE_EQ(c.learningRate(500), 1e-3);  // no schedule
  c.learning_rate_final = 2e-4;
  c.learning_rate_decay_updates = 100;
  EXPECT_DOUBLE_EQ(c.learningRate(0), 1e-3);
  EXPECT_DOUBLE_EQ(c.learningRate(25), 8e-4);
  EXPECT_DOUBLE_EQ(c.learningRate(100), 2e-4);
  EXPECT_DOUBLE_EQ(c.learningRate(1000), 2e-4);
  DqnConfig bad = c;
  bad.learning_rate_final = 0.0;
  EXPECT_THROW(bad.validate(), ConfigError);
  bad = c;
  bad.learning_rate_decay_updates = -1;
  EXPECT_THROW(bad.validate(), ConfigError);
  Optimizer opt;
  EXPECT_THROW(opt.setLearningRate(0.0), ConfigError);
  EXPECT_THROW(opt.setLearningRate(std::nan("")), ConfigError);
}

TEST(DqnAgent, LearningRateScheduleSetsEachUpdatesRate) {
  // The first update runs at learning_rate, those after the decay at learning_rate_final: the
  // scheduled agent follows the constant-rate agent of each rate, and checkpoints resume it.
  DqnConfig c = memoryConfig(true, 4);
  c.optimizer.learning_rate = 1e-3;
  DqnConfig sched = c;
  sched.learning_rate_final = 1e-4;
  sched.learning_rate_decay_updates = 1;
  DqnAgent scheduled(sched), fast(c);
  feedMemory(scheduled, 20, 2, false);
  feedMemory(fast, 20, 2, false);
  EXPECT_EQ(scheduled.update().loss, fast.update().loss);
  expectSameParameters(scheduled, fast);
  const std::string path = tempPath("ckpt_lr.drqn");
  scheduled.saveCheckpoint(path);
  DqnAgent resumed(sched);
  resumed.loadCheckpoint(path);
  std::remove(path.c_str());
  std::vector<Matrix<float>> before;
  for (const auto* p : fast.online().parameters()) before.push_back(p->value);
  scheduled.update();
  fast.update();
  resumed.update();
  expectSameParameters(scheduled, resumed);
  // Same weights, batch and moments: Adam's second step at a tenth of the rate is a tenth as long.
  auto ps = scheduled.online().parameters(), pf = fast.online().parameters();
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const Matrix<float> ds = ps[i]->value - before[i], df = pf[i]->value - before[i];
    EXPECT_GT(df.cwiseAbs().maxCoeff(), 0.0f) << ps[i]->name;
    EXPECT_LE((ds - 0.1f * df).cwiseAbs().maxCoeff(), 1e-6f * (1.0f + df.cwiseAbs().maxCoeff())) << ps[i]->name;
  }
}

TEST(DqnAgent, WeightAverageIsThePolyakAverageOfTheOnlineWeights) {
  // average_tau leaves the online training as it is; policy() is the running average
  // average ← (1 − τ)·average + τ·online after each update, saveModel() writes it, and
  // checkpoints resume it exactly.
  const auto values = drqn::test::parameterValues;
  DqnConfig c = memoryConfig(true, 8);
  DqnConfig avg = c;
  avg.average_tau = 0.25;
  DqnAgent plain(c), averaged(avg);
  EXPECT_EQ(&plain.policy(), &plain.online());
  EXPECT_NE(&averaged.policy(), &averaged.online());
  feedMemory(plain, 20, 3, false);
  feedMemory(averaged, 20, 3, false);
  std::vector<Matrix<float>> expected = values(averaged.online());
  EXPECT_EQ(values(averaged.policy()), expected);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(averaged.update().loss, plain.update().loss);
    expectSameParameters(averaged, plain);
    const auto online = values(averaged.online());
    for (std::size_t i = 0; i < expected.size(); ++i) expected[i] = 0.75f * expected[i] + 0.25f * online[i];
    EXPECT_EQ(values(averaged.policy()), expected);
  }
  EXPECT_NE(values(averaged.policy()), values(averaged.online()));
  const std::string model = tempPath("avg_model.drqn");
  averaged.saveModel(model);
  EXPECT_EQ(values(loadModel(model)), expected);
  std::remove(model.c_str());
  const std::string path = tempPath("ckpt_avg.drqn");
  averaged.saveCheckpoint(path);
  DqnAgent resumed(avg);
  resumed.loadCheckpoint(path);
  EXPECT_EQ(values(resumed.policy()), expected);
  averaged.update();
  resumed.update();
  expectSameParameters(averaged, resumed);
  EXPECT_EQ(values(resumed.policy()), values(averaged.policy()));
  // A checkpoint without the average does not load into an averaging agent.
  plain.saveCheckpoint(path);
  DqnAgent other(avg);
  EXPECT_THROW(other.loadCheckpoint(path), FormatError);
  std::remove(path.c_str());
  avg.average_tau = 1.5;
  EXPECT_THROW(avg.validate(), ConfigError);
  avg.average_tau = 0.0;
  avg.replay_recent_share = 0.5;  // replay_recent 0: not in [1, replay_capacity)
  EXPECT_THROW(avg.validate(), ConfigError);
  avg.replay_recent = avg.replay_capacity / 2;
  EXPECT_NO_THROW(avg.validate());
  avg.replay_recent_share = -0.1;
  EXPECT_THROW(avg.validate(), ConfigError);
}

TEST(DqnAgent, TeacherMarginsOfAllFullAreThePlainLargeMarginLoss) {
  // Margins 255 on every action (or none given) are `margin` on every action: the same updates
  // as without teacher_margins; other margins give other updates, and resume exactly.
  DqnConfig c = memoryConfig(true, 6);
  c.margin_weight = 1.0;
  DqnConfig with = c;
  with.teacher_margins = true;
  DqnAgent plain(c), full(with), unset(with), graded(with);
  Memory env(4);
  Rng actions(5);
  const std::uint8_t all[2] = {255, 255}, some[2] = {40, 200};
  for (int e = 0; e < 30; ++e) {
    const Frame f0 = env.reset();
    for (DqnAgent* a : {&plain, &full, &unset, &graded}) a->beginEpisode(f0);
    bool done = false;
    while (!done) {
      const int a = static_cast<int>(actions.uniformInt(2));
      const int cue = env.cue;
      const float r = env.step(a, done);
      const Frame f = env.frame();
      plain.observe(a, r, done, f, cue);
      full.observe(a, r, done, f, cue, all);
      unset.observe(a, r, done, f, cue);
      graded.observe(a, r, done, f, cue, some);
    }
  }
  EXPECT_EQ(full.replay().teacherMargins(1)[1], 255);
  EXPECT_EQ(graded.replay().teacherMargins(1)[1], 200);
  bool differ = false;
  for (int i = 0; i < 20; ++i) {
    const UpdateStats sp = plain.update(), sf = full.update(), su = unset.update(), sg = graded.update();
    EXPECT_EQ(sp.loss, sf.loss);
    EXPECT_EQ(sp.loss, su.loss);
    differ |= sg.margin_loss != sp.margin_loss;
  }
  expectSameParameters(plain, full);
  expectSameParameters(plain, unset);
  EXPECT_TRUE(differ);
  const std::string path = tempPath("ckpt_margins.drqn");
  graded.saveCheckpoint(path);
  DqnAgent back(with);
  back.loadCheckpoint(path);
  std::remove(path.c_str());
  for (int i = 0; i < 3; ++i) EXPECT_EQ(graded.update().loss, back.update().loss);
  expectSameParameters(graded, back);
}

TEST(DqnAgent, CheckpointWithTeacherLabelsResumesExactly) {
  DqnConfig c = memoryConfig(true, 10);
  c.batch_size = 16;
  c.margin_weight = 1.0;
  c.margin_weight_final = 0.1;
  c.margin_decay_updates = 40;
  DqnAgent a(c);
  feedMemory(a, 30, 2, true);
  for (int i = 0; i < 10; ++i) a.update();
  const std::string path = tempPath("ckpt_teacher.drqn");
  a.saveCheckpoint(path);
  DqnAgent b(c);
  b.loadCheckpoint(path);
  std::remove(path.c_str());
  const auto& ra = a.replay();
  for (std::uint64_t g = 0; g + 1 < ra.totalFrames(); ++g) EXPECT_EQ(b.replay().teacher(g), ra.teacher(g)) << g;
  EXPECT_EQ(b.updates(), a.updates());
  for (int i = 0; i < 5; ++i) {
    const UpdateStats sa = a.update(), sb = b.update();
    EXPECT_EQ(sa.loss, sb.loss);
    EXPECT_EQ(sa.margin_loss, sb.margin_loss);
    EXPECT_GT(sa.margin_loss, 0.0);
  }
  expectSameParameters(a, b);
}

TEST(DqnAgent, TeacherActionOutOfRangeThrows) {
  DqnAgent agent(memoryConfig(true, 1));
  Memory env(1);
  agent.beginEpisode(env.reset());
  EXPECT_THROW(agent.observe(0, 0.0f, false, env.frame(), 2), Error);
  EXPECT_THROW(agent.observe(0, 0.0f, false, env.frame(), -2), Error);
  EXPECT_NO_THROW(agent.observe(0, 0.0f, false, env.frame(), 1));
  EXPECT_NO_THROW(agent.observe(0, 0.0f, false, env.frame(), -1));
}

TEST(DqnAgent, DoubleQTargetsByHand) {
  // 3 actions, batch 3: online picks the argmax, the target network values it.
  Matrix<float> qo(3, 3), qt(3, 3);
  qo << 1, 5, 0,  //
      2, 1, 0,    //
      0, 2, 9;
  qt << 10, 30, 70,  //
      20, 40, 80,    //
      90, 50, 60;
  std::vector<TransitionRef> b(3);
  b[0].reward = 1.0f;   // argmax online col 0 = action 1 → qt 20
  b[1].reward = -2.0f;  // argmax online col 1 = action 0 → qt 30
  b[2].reward = 5.0f;
  b[2].terminal = true;  // no bootstrap
  Vector<float> y;
  DqnAgent::targets(qo, qt, b, 0.5, true, y);
  EXPECT_FLOAT_EQ(y(0), 1.0f + 0.5f * 20.0f);
  EXPECT_FLOAT_EQ(y(1), -2.0f + 0.5f * 30.0f);
  EXPECT_FLOAT_EQ(y(2), 5.0f);
  DqnAgent::targets(qo, qt, b, 0.5, false, y);  // plain DQN: max of the target network
  EXPECT_FLOAT_EQ(y(0), 1.0f + 0.5f * 90.0f);
  EXPECT_FLOAT_EQ(y(1), -2.0f + 0.5f * 50.0f);
}

TEST(DqnAgent, EpsilonScheduleIsLinear) {
  DqnConfig c = gridConfig(1);
  c.epsilon_decay_steps = 100;
  DqnAgent agent(c);
  Grid env;
  agent.beginEpisode(env.reset());
  EXPECT_DOUBLE_EQ(agent.epsilon(), 1.0);
  for (int i = 0; i < 50; ++i) agent.act();
  EXPECT_NEAR(agent.epsilon(), 0.55, 1e-12);
  for (int i = 0; i < 100; ++i) agent.act();
  EXPECT_DOUBLE_EQ(agent.epsilon(), 0.1);
  agent.act(false);  // greedy acting does not count
  EXPECT_EQ(agent.envSteps(), 150);
}

TEST(DqnAgent, LearnsGridworldToOptimalReturn) {
  DqnAgent agent(gridConfig(3));
  Grid env;
  int steps = 0;
  while (steps < 4000) {
    agent.beginEpisode(env.reset());
    bool done = false, terminal = false;
    while (!done) {
      const int a = agent.act();
      const float r = env.step(a, done, terminal);
      agent.observe(a, r, terminal, env.frame());
      ++steps;
      if (agent.replay().size() >= 200) agent.update();
    }
  }
  EXPECT_DOUBLE_EQ(greedyReturn(agent, env), 5.0) << "seed 3";
}

TEST(DqnAgent, DrqnSolvesTheMemoryTaskThatOneFrameDqnCannot) {
  DqnAgent drqn(memoryConfig(true, 5));
  DqnAgent dqn(memoryConfig(false, 5));
  const double drqn_rate = trainMemory(drqn, 500, 11);
  const double dqn_rate = trainMemory(dqn, 500, 11);
  EXPECT_GE(drqn_rate, 0.95) << "seed 5";
  EXPECT_LE(dqn_rate, 0.65) << "seed 5";
  std::printf("memory task success: DRQN %.3f, 1-frame DQN %.3f\n", drqn_rate, dqn_rate);
}

TEST(DqnAgent, StoredStateBurnInSolvesTheMemoryTask) {
  DqnConfig c = memoryConfig(true, 6);
  c.stored_state = true;
  c.burn_in = 2;
  DqnAgent agent(c);
  EXPECT_GE(trainMemory(agent, 500, 12), 0.95) << "seed 6";
  // the replay holds the LSTM state carried while acting (non-zero after the first frame)
  const auto& r = agent.replay();
  const std::uint64_t g = r.totalFrames() - 2;
  EXPECT_GT(Eigen::Map<const Vector<float>>(r.storedH(g), 16).norm(), 0.0f);
  EXPECT_EQ(Eigen::Map<const Vector<float>>(r.storedH(r.episodeStart(g)), 16).norm(), 0.0f);
}

TEST(DqnAgent, CheckpointResumesExactly) {
  DqnConfig c = memoryConfig(true, 8);
  c.batch_size = 16;
  DqnAgent a(c);
  trainMemory(a, 40, 3);
  const std::string path = tempPath("ckpt.drqn");
  a.saveCheckpoint(path);
  DqnAgent b(c);
  b.loadCheckpoint(path);
  EXPECT_EQ(b.envSteps(), a.envSteps());
  EXPECT_EQ(b.updates(), a.updates());
  for (int i = 0; i < 5; ++i) {
    const UpdateStats sa = a.update(), sb = b.update();
    EXPECT_EQ(sa.loss, sb.loss);
  }
  auto pa = a.online().parameters();
  auto pb = b.online().parameters();
  for (std::size_t i = 0; i < pa.size(); ++i) EXPECT_EQ(pa[i]->value, pb[i]->value) << pa[i]->name;
  // same exploration draws
  Memory ea(1), eb(1);
  a.beginEpisode(ea.reset());
  b.beginEpisode(eb.reset());
  for (int i = 0; i < 20; ++i) EXPECT_EQ(a.act(), b.act());
  // a checkpoint of another architecture is refused
  DqnAgent other(memoryConfig(false, 8));
  EXPECT_THROW(other.loadCheckpoint(path), FormatError);
  // a model file is not a checkpoint
  a.saveModel(path + ".model");
  EXPECT_THROW(b.loadCheckpoint(path + ".model"), FormatError);
  EXPECT_EQ(loadModel(path + ".model").parameterCount(), a.online().parameterCount());
  std::remove(path.c_str());
  std::remove((path + ".model").c_str());
}

TEST(DqnAgent, WrongSizeObservationThrows) {
  DqnAgent agent(memoryConfig(true, 1));
  std::vector<std::uint8_t> map(35);
  std::vector<float> st(1, 0.0f);
  EXPECT_THROW(agent.beginEpisode(Frame{map.data(), map.size(), st.data(), 1}), ObservationError);
  map.resize(36);
  EXPECT_THROW(agent.beginEpisode(Frame{map.data(), map.size(), st.data(), 4}), ObservationError);
  agent.beginEpisode(Frame{map.data(), map.size(), st.data(), 1});
  EXPECT_THROW(agent.observe(0, 0.0f, false, Frame{map.data(), 3600, st.data(), 1}), ObservationError);
  EXPECT_THROW(agent.observe(7, 0.0f, false, Frame{map.data(), map.size(), st.data(), 1}), Error);
  try {
    agent.observe(0, 0.0f, false, Frame{map.data(), 30, st.data(), 1});
  } catch (const ObservationError& e) {
    EXPECT_NE(std::string(e.what()).find("30 bytes, expected 36"), std::string::npos) << e.what();
  }
}

TEST(QPolicy, MatchesTheFullWindowForwardAtEveryStep) {
  // The policy evaluates windows incrementally; compare with forward() over each full window
  // (first frame repeated at the start), over two episodes.
  NetworkConfig n = memoryConfig(true, 1).network;
  Network<float> net(n, 4);
  QPolicy policy(net);
  Rng rng(2);
  for (int episode = 0; episode < 2; ++episode) {
    policy.reset();
    std::vector<std::vector<std::uint8_t>> maps;
    std::vector<float> states;
    for (int t = 0; t < 7; ++t) {
      std::vector<std::uint8_t> m(36);
      for (auto& v : m) v = static_cast<std::uint8_t>(64 * rng.uniformInt(4));
      float st = static_cast<float>(rng.uniform());
      maps.push_back(m);
      states.push_back(st);
      policy.act(Frame{maps.back().data(), 36, &states.back(), 1});
      Workspace<float> ws;
      ws.resizeInput(36, 1, 3, 1);
      for (int s = 0; s < 3; ++s) {
        const int f = std::max(0, t - 2 + s);
        for (int p = 0; p < 36; ++p) ws.maps(p, s) = maps[static_cast<std::size_t>(f)][static_cast<std::size_t>(p)] / 255.0f;
        ws.states(0, s) = states[static_cast<std::size_t>(f)];
      }
      net.forward(ws, 1);
      EXPECT_LT((ws.out - policy.qValues()).cwiseAbs().maxCoeff(), 1e-5f) << "episode " << episode << " step " << t;
    }
  }
}

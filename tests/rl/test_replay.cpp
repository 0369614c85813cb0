// Sequence replay: windows never cross episodes, eviction, deterministic sampling, memory.
#include "drqn/rl/replay.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

using namespace drqn::rl;

namespace {

constexpr int kH = 4, kW = 4;

// Frame whose first map byte is the episode id and second the step within the episode.
struct Maker {
  std::vector<std::uint8_t> map = std::vector<std::uint8_t>(kH * kW, 0);
  std::vector<float> state = std::vector<float>(2, 0.0f);
  Frame make(int episode, int step) {
    map[0] = static_cast<std::uint8_t>(episode);
    map[1] = static_cast<std::uint8_t>(step);
    state[0] = static_cast<float>(episode);
    state[1] = static_cast<float>(step);
    return Frame{map.data(), map.size(), state.data(), state.size()};
  }
};

ReplayConfig config(std::size_t capacity, std::uint64_t seed, int history = 3) {
  ReplayConfig c;
  c.capacity = capacity;
  c.map_height = kH;
  c.map_width = kW;
  c.state_dim = 2;
  c.history = history;
  c.seed = seed;
  return c;
}

// Episodes of varying lengths; the last one ends by timeout (not terminal).
void fill(SequenceReplay& r, int episodes, std::uint64_t seed) {
  Maker m;
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    const int len = 1 + static_cast<int>(rng.uniformInt(9));
    r.beginEpisode(m.make(e, 0));
    for (int t = 0; t < len; ++t) {
      const bool terminal = (e % 3 != 2) && t == len - 1;
      r.append(t % 5, static_cast<float>(10 * e + t), terminal, m.make(e, t + 1));
    }
  }
}

// Like fill(), with a teacher label on most steps: (episode + step) % 4, none on every third.
int teacherLabel(int episode, int step) { return step % 3 == 2 ? -1 : (episode + step) % 4; }
void fillLabelled(SequenceReplay& r, int episodes, std::uint64_t seed) {
  Maker m;
  Rng rng(seed);
  for (int e = 0; e < episodes; ++e) {
    const int len = 1 + static_cast<int>(rng.uniformInt(9));
    r.beginEpisode(m.make(e, 0));
    for (int t = 0; t < len; ++t) {
      const bool terminal = (e % 3 != 2) && t == len - 1;
      r.append(t % 5, static_cast<float>(10 * e + t), terminal, m.make(e, t + 1), nullptr, nullptr, teacherLabel(e, t));
    }
  }
}

void expectSameSamples(SequenceReplay& a, SequenceReplay& b, bool same_teachers) {
  std::vector<TransitionRef> sa, sb;
  a.sample(500, sa, 3, 0.9);
  b.sample(500, sb, 3, 0.9);
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].index, sb[i].index);
    EXPECT_EQ(sa[i].action, sb[i].action);
    EXPECT_EQ(sa[i].reward, sb[i].reward);
    EXPECT_EQ(sa[i].terminal, sb[i].terminal);
    EXPECT_EQ(sa[i].steps, sb[i].steps);
    EXPECT_EQ(sb[i].teacher, same_teachers ? sa[i].teacher : -1);
  }
}

}  // namespace

TEST(Replay, TeacherLabelsAreSampledWithTheirTransitions) {
  SequenceReplay r(config(1000, 2));
  fillLabelled(r, 60, 3);
  std::vector<TransitionRef> batch;
  r.sample(2000, batch, 3, 0.9);
  std::set<int> labels;
  for (const auto& t : batch) {
    const int ep = r.map(t.index)[0], step = r.map(t.index)[1];
    EXPECT_EQ(t.teacher, teacherLabel(ep, step)) << "transition " << t.index;  // the first step's label
    EXPECT_EQ(r.teacher(t.index), t.teacher);
    labels.insert(t.teacher);
  }
  EXPECT_EQ(labels, (std::set<int>{-1, 0, 1, 2, 3}));
  // unlabelled appends (the default) sample −1
  SequenceReplay u(config(1000, 2));
  fill(u, 20, 3);
  u.sample(200, batch);
  for (const auto& t : batch) EXPECT_EQ(t.teacher, -1);
  // labels outside int8's non-negative range (or below −1) are refused
  Maker m;
  u.beginEpisode(m.make(0, 0));
  EXPECT_THROW(u.append(0, 0.0f, false, m.make(0, 1), nullptr, nullptr, -2), Error);
  EXPECT_THROW(u.append(0, 0.0f, false, m.make(0, 1), nullptr, nullptr, 128), Error);
  EXPECT_NO_THROW(u.append(0, 0.0f, false, m.make(0, 1), nullptr, nullptr, 127));
  EXPECT_EQ(u.teacher(u.totalFrames() - 2), 127);
}

TEST(Replay, TeacherLabelsRoundTripThroughACheckpoint) {
  // a replay that wrapped around (labels of evicted frames overwritten), saved to a file
  SequenceReplay a(config(120, 7));
  fillLabelled(a, 40, 8);
  ASSERT_GT(a.totalFrames(), 120u);
  std::vector<TransitionRef> warm;
  a.sample(10, warm);  // the sampler's state is part of the checkpoint
  Container c;
  c.kind = FileKind::Checkpoint;
  a.save(c.tensors);
  const TensorRecord* t = c.find("replay.teachers");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->dtype, DType::UInt8);
  EXPECT_EQ(t->elements(), 120u);
  const std::string path = (drqn::test::tempDir() / "rl_test_replay_teachers.drqn").string();
  writeContainer(path, c);
  const Container back = readContainer(path, FileKind::Checkpoint);
  std::remove(path.c_str());

  SequenceReplay b(config(120, 99));  // another seed: the generator state comes from the file
  b.load(back);
  EXPECT_EQ(b.totalFrames(), a.totalFrames());
  for (std::uint64_t g = a.totalFrames() - a.size(); g < a.totalFrames(); ++g) EXPECT_EQ(b.teacher(g), a.teacher(g)) << g;
  expectSameSamples(a, b, true);

  // a checkpoint written before teacher labels existed: no "replay.teachers", every label −1
  SequenceReplay a2(config(120, 7)), old(config(120, 5));
  fillLabelled(a2, 40, 8);
  a2.sample(10, warm);
  Container legacy = back;
  legacy.tensors.erase(std::remove_if(legacy.tensors.begin(), legacy.tensors.end(),
                                      [](const TensorRecord& r) { return r.name == "replay.teachers"; }),
                       legacy.tensors.end());
  ASSERT_EQ(legacy.find("replay.teachers"), nullptr);
  old.load(legacy);
  for (std::uint64_t g = old.totalFrames() - old.size(); g < old.totalFrames(); ++g) EXPECT_EQ(old.teacher(g), -1);
  expectSameSamples(a2, old, false);

  // a labels tensor of another size is refused
  Container wrong = back;
  for (auto& r : wrong.tensors)
    if (r.name == "replay.teachers") {
      r.data.resize(10);
      r.shape = {10};
    }
  SequenceReplay w(config(120, 1));
  EXPECT_THROW(w.load(wrong), FormatError);
}

// Margins (bytes per action) stored with each transition: (episode·7 + step + a) % 256 for a
// labelled step, none (all 255) for the others.
std::uint8_t marginOf(int episode, int step, int a) { return static_cast<std::uint8_t>((episode * 7 + step + a) % 256); }

TEST(Replay, TeacherMarginsAreKeptWithTheirTransitionsAndRoundTrip) {
  ReplayConfig cfg = config(120, 7);
  cfg.teacher_margins = 3;
  SequenceReplay a(cfg);
  EXPECT_EQ(a.memoryBytes(), SequenceReplay(config(120, 7)).memoryBytes() + 120u * 3);
  Maker m;
  Rng rng(8);
  for (int e = 0; e < 40; ++e) {
    const int len = 1 + static_cast<int>(rng.uniformInt(9));
    a.beginEpisode(m.make(e, 0));
    for (int t = 0; t < len; ++t) {
      std::uint8_t mg[3] = {marginOf(e, t, 0), marginOf(e, t, 1), marginOf(e, t, 2)};
      a.append(t % 3, 0.0f, t == len - 1, m.make(e, t + 1), nullptr, nullptr, t % 3, t % 2 == 0 ? mg : nullptr);
    }
  }
  ASSERT_GT(a.totalFrames(), 120u);
  auto expectMargins = [&](const SequenceReplay& r) {
    int checked = 0;
    for (std::uint64_t g = r.totalFrames() - r.size(); g + 1 < r.totalFrames(); ++g) {
      if (!r.valid(g)) continue;
      const int e = r.map(g)[0], t = r.map(g)[1];
      for (int k = 0; k < 3; ++k)
        EXPECT_EQ(r.teacherMargins(g)[k], t % 2 == 0 ? marginOf(e, t, k) : 255) << g;
      ++checked;
    }
    EXPECT_GT(checked, 50);
  };
  expectMargins(a);
  EXPECT_EQ(SequenceReplay(config(120, 7)).teacherMargins(0), nullptr);

  Container c;
  c.kind = FileKind::Checkpoint;
  a.save(c.tensors);
  ASSERT_NE(c.find("replay.margins"), nullptr);
  const std::string path = (drqn::test::tempDir() / "rl_test_replay_margins.drqn").string();
  writeContainer(path, c);
  const Container back = readContainer(path, FileKind::Checkpoint);
  std::remove(path.c_str());
  SequenceReplay b(cfg);
  b.load(back);
  expectMargins(b);

  // without "replay.margins" (a run without them): every margin 255; into a replay without
  // margins, a checkpoint with them is refused
  Container legacy = back;
  legacy.tensors.erase(std::remove_if(legacy.tensors.begin(), legacy.tensors.end(),
                                      [](const TensorRecord& r) { return r.name == "replay.margins"; }),
                       legacy.tensors.end());
  SequenceReplay old(cfg);
  old.load(legacy);
  for (std::uint64_t g = old.totalFrames() - old.size(); g < old.totalFrames(); ++g)
    for (int k = 0; k < 3; ++k) EXPECT_EQ(old.teacherMargins(g)[k], 255);
  SequenceReplay plain(config(120, 7));
  EXPECT_THROW(plain.load(back), FormatError);
  EXPECT_NO_THROW(plain.load(legacy));
}

TEST(Replay, WindowsNeverCrossEpisodes) {
  SequenceReplay r(config(1000, 1, 4));
  fill(r, 60, 2);
  std::vector<TransitionRef> batch;
  r.sample(2000, batch);
  for (const auto& t : batch) {
    const int ep = r.map(t.index)[0], step = r.map(t.index)[1];
    EXPECT_EQ(t.action, step % 5);
    EXPECT_FLOAT_EQ(t.reward, static_cast<float>(10 * ep + step));
    for (int shift = 0; shift <= 1; ++shift) {
      const std::uint64_t g = t.index + static_cast<std::uint64_t>(shift);
      for (int j = 0; j < 4; ++j) {
        const std::uint8_t* m = r.map(r.windowFrame(g, 4, j));
        EXPECT_EQ(m[0], ep) << "window of transition " << t.index << " left its episode";
        // consecutive steps, the first frame repeated before the episode start
        EXPECT_EQ(m[1], std::max(0, step + shift - (3 - j)));
        EXPECT_EQ(r.state(r.windowFrame(g, 4, j))[1], static_cast<float>(m[1]));
      }
    }
  }
}

TEST(Replay, TerminalFlagsAndLastFrameNeverSampled) {
  SequenceReplay r(config(1000, 3));
  Maker m;
  r.beginEpisode(m.make(0, 0));
  r.append(1, 1.0f, false, m.make(0, 1));
  r.append(2, 2.0f, true, m.make(0, 2));
  EXPECT_THROW(r.append(3, 0.0f, false, m.make(0, 3)), Error);  // the episode ended
  std::vector<TransitionRef> batch;
  r.sample(500, batch);
  std::set<std::uint64_t> seen;
  for (const auto& t : batch) {
    seen.insert(t.index);
    EXPECT_EQ(t.terminal, t.index == 1);
  }
  EXPECT_EQ(seen, (std::set<std::uint64_t>{0, 1}));  // frame 2 has no successor
}

TEST(Replay, EvictionKeepsCapacityAndDropsBrokenWindows) {
  const std::size_t cap = 50;
  SequenceReplay r(config(cap, 4));
  fill(r, 40, 5);
  ASSERT_GT(r.totalFrames(), cap);
  EXPECT_EQ(r.size(), cap);
  const std::uint64_t oldest = r.totalFrames() - cap;
  // frames before `oldest` are gone; transitions whose window needs them are invalid
  for (std::uint64_t g = oldest; g + 1 < r.totalFrames(); ++g) {
    const std::uint64_t first = r.windowFrame(g, 3, 0);
    if (first < oldest) {
      EXPECT_FALSE(r.valid(g)) << g;
    }
  }
  EXPECT_FALSE(r.valid(oldest - 1));
  std::vector<TransitionRef> batch;
  r.sample(3000, batch);
  for (const auto& t : batch) {
    EXPECT_GE(r.windowFrame(t.index, 3, 0), oldest);
    EXPECT_LT(t.index + 1, r.totalFrames());
  }
  EXPECT_EQ(r.memoryBytes(), cap * (kH * kW + 2 * 4 + 4 + 1 + 4 + 1 + 8));
}

TEST(Replay, SamplingIsDeterministicPerSeed) {
  SequenceReplay a(config(500, 9)), b(config(500, 9)), c(config(500, 10));
  fill(a, 50, 1);
  fill(b, 50, 1);
  fill(c, 50, 1);
  std::vector<TransitionRef> sa, sb, sc;
  a.sample(256, sa);
  b.sample(256, sb);
  c.sample(256, sc);
  int same_c = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    EXPECT_EQ(sa[i].index, sb[i].index);
    same_c += sa[i].index == sc[i].index;
  }
  EXPECT_LT(same_c, 64);  // another seed draws other transitions
}

// recent_share p: a draw comes from the newest `recent` frames with probability p, else from
// all stored frames. With 400 of 2000 frames recent, the newest 400 get p + (1 - p) / 5 of the
// draws (within 4 standard deviations over 20 000), p = 1 all of them, and p = 0 draws exactly
// what a replay without the keys draws.
TEST(Replay, RecentShareDrawsFromTheNewestFrames) {
  auto newestShare = [](double share, std::vector<TransitionRef>* out = nullptr) {
    ReplayConfig c = config(2000, 12);
    c.recent = 400;
    c.recent_share = share;
    SequenceReplay r(c);
    fill(r, 600, 3);
    EXPECT_EQ(r.size(), 2000u);
    std::vector<TransitionRef> batch;
    r.sample(20000, batch);
    const std::uint64_t newest = r.totalFrames() - 400;
    int in_newest = 0;
    for (const auto& t : batch) in_newest += t.index >= newest;
    if (out) *out = batch;
    return in_newest / 20000.0;
  };
  const double sd = std::sqrt(0.6 * 0.4 / 20000.0);
  EXPECT_NEAR(newestShare(0.5), 0.5 + 0.5 * 0.2, 4 * sd);
  EXPECT_NEAR(newestShare(0.0), 0.2, 4 * std::sqrt(0.2 * 0.8 / 20000.0));
  EXPECT_DOUBLE_EQ(newestShare(1.0), 1.0);
  std::vector<TransitionRef> off, plain;
  newestShare(0.0, &off);
  SequenceReplay r(config(2000, 12));
  fill(r, 600, 3);
  r.sample(20000, plain);
  ASSERT_EQ(off.size(), plain.size());
  for (std::size_t i = 0; i < off.size(); ++i) ASSERT_EQ(off[i].index, plain[i].index) << i;
}

TEST(Replay, BadFramesAndEmptyReplayThrow) {
  SequenceReplay r(config(100, 1));
  std::vector<std::uint8_t> small(kH * kW - 1);
  std::vector<float> st(2, 0.0f);
  EXPECT_THROW(r.beginEpisode(Frame{small.data(), small.size(), st.data(), st.size()}), ObservationError);
  std::vector<std::uint8_t> ok(kH * kW);
  EXPECT_THROW(r.beginEpisode(Frame{ok.data(), ok.size(), st.data(), 3}), ObservationError);
  st[1] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(r.beginEpisode(Frame{ok.data(), ok.size(), st.data(), st.size()}), ObservationError);
  std::vector<TransitionRef> batch;
  EXPECT_THROW(r.sample(4, batch), Error);
  EXPECT_THROW(r.append(0, 0.0f, false, Frame{ok.data(), ok.size(), st.data(), st.size()}), Error);
}

TEST(Replay, PaperCapacityMemory) {
  ReplayConfig c;  // 2e5 frames of 60x60
  SequenceReplay r(c);
  // 3600 map bytes + 16 state + 4 action + 1 teacher + 4 reward + 1 flags + 8 episode start per frame
  EXPECT_EQ(r.memoryBytes(), 200000u * (3600 + 16 + 4 + 1 + 4 + 1 + 8));
}

// n-step transitions against a hand-built table: a terminal episode, a timed-out one and a
// running one; the return stops at the terminal step and at each episode's last frame.
TEST(Replay, NStepReturnsStopAtEpisodeEnds) {
  SequenceReplay r(config(1000, 5));
  Maker m;
  const int lengths[3] = {5, 4, 2};
  const bool terminal_end[3] = {true, false, false};  // episode 2 is still running
  std::vector<int> ep_of, step_of;
  for (int e = 0; e < 3; ++e) {
    r.beginEpisode(m.make(e, 0));
    for (int t = 0; t < lengths[e]; ++t) {
      ep_of.push_back(e);
      step_of.push_back(t);
      r.append(t, static_cast<float>(100 * e + t + 1), terminal_end[e] && t == lengths[e] - 1, m.make(e, t + 1));
    }
    ep_of.push_back(e);
    step_of.push_back(lengths[e]);  // the episode's last frame
  }
  const double gamma = 0.5;
  std::vector<TransitionRef> batch;
  r.sample(3000, batch, 3, gamma);
  std::set<std::uint64_t> seen;
  for (const auto& t : batch) {
    seen.insert(t.index);
    const int e = ep_of[t.index], s = step_of[t.index];
    const int steps = std::min(3, lengths[e] - s);
    double sum = 0;
    for (int k = 0; k < steps; ++k) sum += std::pow(gamma, k) * (100 * e + s + k + 1);
    EXPECT_EQ(t.steps, steps) << "transition " << t.index;
    EXPECT_FLOAT_EQ(t.reward, static_cast<float>(sum)) << "transition " << t.index;
    EXPECT_EQ(t.terminal, terminal_end[e] && s + steps == lengths[e]) << "transition " << t.index;
    EXPECT_EQ(r.map(t.index + static_cast<std::uint64_t>(t.steps))[0], e);  // bootstrap frame in the episode
    EXPECT_EQ(t.action, s);
  }
  EXPECT_EQ(seen.size(), 5u + 4u + 2u);
  EXPECT_THROW(r.sample(1, batch, 0, gamma), Error);
}

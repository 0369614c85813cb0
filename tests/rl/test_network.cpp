// Whole networks: gradient checks in double, shapes, float/double agreement, model files.
#include "drqn/rl/network.hpp"
#include "drqn/rl/serialize.hpp"

#include "gradcheck.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <cstring>
#include <limits>

#include <cstdio>
#include <fstream>
#include <iterator>

using namespace drqn::rl;
using drqn::rl::test::checkGradient;
using drqn::rl::test::Md;
using drqn::rl::test::randomMatrix;

namespace {

// Small versions of the four networks (same structure as the paper's, fewer units).
NetworkConfig small(NetworkConfig c) {
  c.map_height = 12;
  c.map_width = 12;
  c.convs = {{4, 4, 2}, {6, 3, 1}, {5, 2, 1}};  // 12 → 5 → 3 → 2
  if (c.lstm_hidden > 0) c.lstm_hidden = 7;
  c.fc = {9, 8};
  c.num_actions = 5;
  return c;
}

struct Case {
  const char* name;
  NetworkConfig config;
};

std::vector<Case> cases() {
  NetworkConfig plain = small(dqnConfig(1));
  plain.dueling = false;
  NetworkConfig relu = small(drqnConfig());
  relu.activation = Activation::Relu;
  return {{"drqn", small(drqnConfig())},    {"dqn3", small(dqnConfig(3))}, {"dqn1", small(dqnConfig(1))},
          {"ppo3", small(ppoConfig(3))},    {"dqn1_plain_head", plain},   {"drqn_relu", relu}};
}

std::string tempPath(const std::string& name) {
  return (drqn::test::tempDir() / ("rl_test_" + name)).string();
}

void fillInputs(Workspace<double>& ws, const NetworkConfig& c, int batch, Rng& rng, int steps = -1) {
  const int T = steps > 0 ? steps : c.unroll;
  ws.resizeInput(c.frames_per_step * c.map_height * c.map_width, c.state_dim, T, batch);
  // maps in [0, 1] like costmaps / 255; states of physical magnitude
  ws.maps = (randomMatrix(ws.maps.rows(), ws.maps.cols(), rng).array() + 1.0) * 0.5;
  ws.states = randomMatrix(c.state_dim, ws.states.cols(), rng, 2.0);
}

}  // namespace

TEST(Network, PaperDrqnShapesAndParameterCount) {
  Network<float> net(drqnConfig(), 1);
  EXPECT_EQ(net.inputShape(), (Shape{1, 60, 60}));
  const std::string s = net.summary();
  EXPECT_NE(s.find("conv0 32x14x14"), std::string::npos) << s;
  EXPECT_NE(s.find("conv1 64x6x6"), std::string::npos) << s;
  EXPECT_NE(s.find("conv2 64x4x4"), std::string::npos) << s;
  EXPECT_NE(s.find("lstm 1024 -> 512"), std::string::npos) << s;
  // conv 2080 + 32832 + 36928, state 320, LSTM 2097152 + 1048576 + 2048, fc 2·262656, V 513, A 14364
  EXPECT_EQ(net.parameterCount(), 3760125u);
  Network<float> dqn3(dqnConfig(3), 1);
  EXPECT_EQ(dqn3.inputShape(), (Shape{3, 60, 60}));
  EXPECT_THROW(Network<float>([] {
                 NetworkConfig c = drqnConfig();
                 c.convs.push_back({64, 5, 1});  // 4x4 input, 5x5 kernel
                 return c;
               }(), 0),
               ConfigError);
  EXPECT_THROW(Network<float>([] {
                 NetworkConfig c = dqnConfig(1);
                 c.unroll = 3;
                 return c;
               }(), 0),
               ConfigError);
}

TEST(Network, FlopsOfThePaperUpdate) {
  Network<float> net(drqnConfig(), 1);
  // by hand, batch 1024 × 3 steps = 3072 images, 2 FLOP per multiply-add:
  const double n = 3072, conv = 2 * n * (32 * 64 * 196 + 64 * 512 * 36 + 64 * 576 * 16);
  const double state = 2 * n * 4 * 64, lstm_x = 2 * n * 2048 * 1024;
  const double lstm_h = 2.0 * 2 * 1024 * 2048 * 512;  // steps 2 and 3 (zero state before step 1)
  const double fc = 2 * 1024 * (2 * 512 * 512 + 512 * 29);
  const double f = net.forwardFlops(1024), b = net.backwardFlops(1024);
  EXPECT_NEAR(f, conv + state + lstm_x + lstm_h + fc, 1.0);
  // backward: weight and input gradients, no input gradient for the first convolution
  EXPECT_NEAR(b, 2 * f - 2 * n * 32 * 64 * 196, 1.0);
  // one double-DQN update: online, online-next and target forwards, one backward ≈ 156 GFLOP
  EXPECT_NEAR((3 * f + b) / 1e9, 155.65, 0.01);
}

class NetworkGradient : public ::testing::TestWithParam<int> {};

TEST_P(NetworkGradient, MatchesCentralDifferences) {
  const Case k = cases()[static_cast<std::size_t>(GetParam())];
  SCOPED_TRACE(k.name);
  Rng rng(100 + static_cast<std::uint64_t>(GetParam()));
  Network<double> net(k.config, 5);
  // perturb biases away from zero so that the check covers them fully
  for (auto* p : net.parameters())
    if (p->value.cols() == 1) p->value += randomMatrix(p->value.rows(), 1, rng, 0.1);
  const int B = 2;
  Workspace<double> ws;
  fillInputs(ws, k.config, B, rng);
  const bool ac = k.config.kind == NetworkKind::ActorCritic;
  const Md r = randomMatrix(k.config.num_actions, B, rng), rv = randomMatrix(1, B, rng);
  auto loss = [&] {
    Workspace<double> w2;
    net.forward(ws.maps, ws.states, B, w2);
    double l = (w2.out.array() * r.array()).sum();
    if (ac) l += (w2.value.array() * rv.array()).sum();
    return l;
  };
  net.zeroGrad();
  net.forward(ws, B);
  net.backward(ws, r, ac ? &rv : nullptr);
  for (auto* p : net.parameters()) {
    SCOPED_TRACE(p->name);
    EXPECT_LT(checkGradient(p->value, p->grad, loss, rng, 60), 1e-4);
  }
}

INSTANTIATE_TEST_SUITE_P(AllKinds, NetworkGradient, ::testing::Range(0, 6), [](const auto& p) {
  return std::string(cases()[static_cast<std::size_t>(p.param)].name);
});

TEST(Network, PaperDrqnGradientSampled) {
  // The full-size DRQN (60x60, LSTM 512) in double, 8 sampled entries per tensor.
  Rng rng(77);
  Network<double> net(drqnConfig(), 3);
  const int B = 2;
  Workspace<double> ws;
  fillInputs(ws, drqnConfig(), B, rng);
  const Md r = randomMatrix(28, B, rng);
  auto loss = [&] {
    Workspace<double> w2;
    net.forward(ws.maps, ws.states, B, w2);
    return (w2.out.array() * r.array()).sum();
  };
  net.zeroGrad();
  net.forward(ws, B);
  net.backward(ws, r);
  for (auto* p : net.parameters()) {
    SCOPED_TRACE(p->name);
    EXPECT_LT(checkGradient(p->value, p->grad, loss, rng, 8), 1e-4);
  }
}

TEST(Network, InitialStateGradientAndLongerUnroll) {
  Rng rng(31);
  NetworkConfig c = small(drqnConfig());
  Network<double> net(c, 2);
  const int B = 3, T = 5;  // forward over more steps than the configured unroll
  Workspace<double> ws;
  fillInputs(ws, c, B, rng, T);
  Md h0 = randomMatrix(c.lstm_hidden, B, rng), c0 = randomMatrix(c.lstm_hidden, B, rng);
  const Md r = randomMatrix(c.num_actions, B, rng);
  auto loss = [&] {
    Workspace<double> w2;
    net.forward(ws.maps, ws.states, B, w2, &h0, &c0);
    return (w2.out.array() * r.array()).sum();
  };
  net.zeroGrad();
  net.forward(ws, B, &h0, &c0);
  Md dh0, dc0;
  net.backward(ws, r, nullptr, &dh0, &dc0);
  EXPECT_LT(checkGradient(h0, dh0, loss, rng), 1e-4);
  EXPECT_LT(checkGradient(c0, dc0, loss, rng), 1e-4);
  for (auto* p : net.parameters()) EXPECT_LT(checkGradient(p->value, p->grad, loss, rng, 20), 1e-4) << p->name;
}

TEST(Network, FloatAgreesWithDoubleAndBatchesAreIndependent) {
  Rng rng(8);
  NetworkConfig c = drqnConfig();
  Network<double> nd(c, 9);
  Network<float> nf(c, 9);
  nf.copyParametersFrom(nd);
  const int B = 4;
  Workspace<double> wd;
  fillInputs(wd, c, B, rng);
  Workspace<float> wf;
  wf.maps = wd.maps.cast<float>();
  wf.states = wd.states.cast<float>();
  nd.forward(wd, B);
  nf.forward(wf, B);
  EXPECT_LT((wf.out.cast<double>() - wd.out).cwiseAbs().maxCoeff(), 1e-4 * (1 + wd.out.cwiseAbs().maxCoeff()));
  // sample 2 alone gives the same Q-values as inside the batch
  Workspace<double> one;
  one.resizeInput(3600, 4, 3, 1);
  for (int t = 0; t < 3; ++t) {
    one.maps.col(t) = wd.maps.col(t * B + 2);
    one.states.col(t) = wd.states.col(t * B + 2);
  }
  nd.forward(one, 1);
  EXPECT_LT((one.out.col(0) - wd.out.col(2)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Network, WrongInputSizeThrows) {
  Network<float> net(drqnConfig(), 1);
  Workspace<float> ws;
  ws.resizeInput(3599, 4, 3, 2);
  EXPECT_THROW(net.forward(ws, 2), ShapeError);
  ws.resizeInput(3600, 3, 3, 2);
  EXPECT_THROW(net.forward(ws, 2), ShapeError);
  ws.resizeInput(3600, 4, 3, 2);
  ws.maps.setZero();
  ws.states.setZero();
  EXPECT_THROW(net.forward(ws, 4), ShapeError);  // 6 columns is not a whole number of steps of 4
}

TEST(Network, ArchitectureTextRoundTrip) {
  for (const auto& k : cases()) {
    EXPECT_EQ(NetworkConfig::fromText(k.config.toText()).toText(), k.config.toText()) << k.name;
  }
  EXPECT_THROW(NetworkConfig::fromText("kind=q\nbogus=1\n"), FormatError);
  EXPECT_THROW(NetworkConfig::fromText("unroll=x\n"), FormatError);
  EXPECT_THROW(NetworkConfig::fromText("convs=32:8\n"), FormatError);
}

// ---- model files ------------------------------------------------------------------------------

class ModelRoundTrip : public ::testing::TestWithParam<int> {};

TEST_P(ModelRoundTrip, BitExact) {
  const Case k = cases()[static_cast<std::size_t>(GetParam())];
  Network<float> net(k.config, 42);
  const std::string path = tempPath(std::string(k.name) + ".drqn");
  saveModel(net, path, "note=test\n");
  Network<float> back = loadModel(path);
  EXPECT_EQ(back.config().toText(), k.config.toText());
  auto a = net.parameters();
  auto b = back.parameters();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]->name, b[i]->name);
    ASSERT_EQ(a[i]->value.size(), b[i]->value.size());
    EXPECT_EQ(std::memcmp(a[i]->value.data(), b[i]->value.data(), sizeof(float) * a[i]->value.size()), 0) << a[i]->name;
  }
  // same outputs
  Rng rng(3);
  Workspace<float> w1, w2;
  w1.resizeInput(k.config.frames_per_step * 144, 4, k.config.unroll, 2);
  w1.maps = Matrix<float>::Random(w1.maps.rows(), w1.maps.cols()).cwiseAbs();
  w1.states = Matrix<float>::Random(4, w1.states.cols());
  w2.maps = w1.maps;
  w2.states = w1.states;
  net.forward(w1, 2);
  back.forward(w2, 2);
  EXPECT_EQ(w1.out, w2.out);
  std::remove(path.c_str());
}

INSTANTIATE_TEST_SUITE_P(AllKinds, ModelRoundTrip, ::testing::Range(0, 6), [](const auto& p) {
  return std::string(cases()[static_cast<std::size_t>(p.param)].name);
});

namespace {
std::vector<char> readAll(const std::string& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}
void writeAll(const std::string& p, const std::vector<char>& b) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  f.write(b.data(), static_cast<std::streamsize>(b.size()));
}
void expectFormatError(const std::string& path, const std::string& needle) {
  try {
    loadModel(path);
    ADD_FAILURE() << "no error for " << needle;
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}
}  // namespace

TEST(ModelFile, BadFilesGiveClearErrors) {
  Network<float> net(small(drqnConfig()), 1);
  const std::string good = tempPath("good.drqn"), bad = tempPath("bad.drqn");
  saveModel(net, good);
  const auto bytes = readAll(good);
  ASSERT_GT(bytes.size(), 100u);

  expectFormatError(tempPath("does_not_exist.drqn"), "cannot open");
  writeAll(bad, {'P', 'K', 0x03, 0x04, 'x', 'y', 'z', 'w', 0, 0, 0, 0});  // a zip, say
  expectFormatError(bad, "bad magic");
  auto v = bytes;
  v[8] = 2;  // version 2
  writeAll(bad, v);
  expectFormatError(bad, "version 2");
  v = bytes;
  v.resize(bytes.size() / 2);
  writeAll(bad, v);
  expectFormatError(bad, "truncated");
  v = bytes;
  v.resize(20);
  writeAll(bad, v);
  expectFormatError(bad, "truncated");
  v = bytes;
  v[bytes.size() / 2] ^= 0x40;  // one flipped bit in the weights
  writeAll(bad, v);
  expectFormatError(bad, "checksum");
  v = bytes;
  v.push_back(0);
  writeAll(bad, v);
  expectFormatError(bad, "unexpected bytes");
  // a checkpoint is not a model
  Container c;
  c.kind = FileKind::Checkpoint;
  writeContainer(bad, c);
  expectFormatError(bad, "checkpoint file");
  // a model whose tensors do not fit its architecture
  Container m;
  m.kind = FileKind::Model;
  m.architecture = small(drqnConfig()).toText();
  appendParameters(net, "", m.tensors);
  const std::uint64_t row = m.tensors[0].elements() / m.tensors[0].shape[0];
  m.tensors[0].shape[0] -= 1;  // one filter fewer than the architecture says
  m.tensors[0].data.resize(m.tensors[0].data.size() - 4 * row);
  writeContainer(bad, m);
  expectFormatError(bad, "conv0.weight");
  // a NaN in the weights is refused on load, naming the tensor
  Container nan_model;
  nan_model.kind = FileKind::Model;
  nan_model.architecture = small(drqnConfig()).toText();
  appendParameters(net, "", nan_model.tensors);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(nan_model.tensors[2].data.data() + 4, &nan, 4);
  writeContainer(bad, nan_model);
  expectFormatError(bad, "tensor '" + nan_model.tensors[2].name + "' holds a NaN or an infinity");
  // an architecture too large to allocate is named, not a bad_alloc
  Container huge;
  huge.kind = FileKind::Model;
  NetworkConfig big = small(drqnConfig());
  big.map_height = 100000000;
  huge.architecture = big.toText();
  writeContainer(bad, huge);
  expectFormatError(bad, "map_height = 100000000 is larger than 4096");
  big = small(drqnConfig());
  big.fc = {65536, 65536};
  huge.architecture = big.toText();
  writeContainer(bad, huge);
  expectFormatError(bad, "the parameter count");
  // a folder
  expectFormatError(testing::TempDir(), "is a folder");
  m.tensors.erase(m.tensors.begin());
  writeContainer(bad, m);
  expectFormatError(bad, "missing");
  std::remove(good.c_str());
  std::remove(bad.c_str());
}

TEST(ModelFile, AViewedTensorWritesTheSameBytesAsItsCopy) {
  // A checkpoint's replay is written from its own buffers (TensorRecord::view), not a copy.
  Network<float> net(small(drqnConfig()), 3);
  Container copied;
  copied.kind = FileKind::Checkpoint;
  copied.metadata = "k=v\n";
  appendParameters(net, "", copied.tensors);
  Container viewed = copied;
  std::vector<std::vector<std::uint8_t>> kept;
  for (auto& t : viewed.tensors) {
    kept.push_back(std::move(t.data));
    t.data.clear();
    t.view = kept.back().data();
  }
  const std::string a = tempPath("copied.drqn"), b = tempPath("viewed.drqn");
  writeContainer(a, copied);
  writeContainer(b, viewed);
  EXPECT_EQ(readAll(a), readAll(b));
  const Container back = readContainer(b, FileKind::Checkpoint);
  ASSERT_EQ(back.tensors.size(), copied.tensors.size());
  for (std::size_t i = 0; i < back.tensors.size(); ++i) {
    EXPECT_EQ(back.tensors[i].data, copied.tensors[i].data) << copied.tensors[i].name;
    EXPECT_EQ(back.tensors[i].view, nullptr);
  }
  std::remove(a.c_str());
  std::remove(b.c_str());
}

TEST(ModelFile, LayoutIsRowMajorLittleEndian) {
  // A reader in another language relies on this: check the bytes of one known tensor.
  NetworkConfig c = small(dqnConfig(1));
  Network<float> net(c, 1);
  auto* w = net.parameters()[0];  // conv0.weight (4, 2·2… ) stored as [Cout, k, k, Cin]
  for (Eigen::Index i = 0; i < w->value.rows(); ++i)
    for (Eigen::Index j = 0; j < w->value.cols(); ++j) w->value(i, j) = static_cast<float>(i * 1000 + j);
  const std::string path = tempPath("layout.drqn");
  saveModel(net, path);
  const Container cont = readContainer(path, FileKind::Model);
  const TensorRecord* t = cont.find("conv0.weight");
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->shape, (std::vector<std::uint64_t>{4, 4, 4, 1}));
  float third;
  std::memcpy(&third, t->data.data() + 2 * 4, 4);
  EXPECT_EQ(third, 2.0f);  // element [0, 0, 2, 0] = W(0, 2)
  float row1;
  std::memcpy(&row1, t->data.data() + 16 * 4, 4);
  EXPECT_EQ(row1, 1000.0f);  // element [1, 0, 0, 0] = W(1, 0)
  const auto raw = readAll(path);
  EXPECT_EQ(std::string(raw.data(), 8), "DRQNMODL");
  EXPECT_EQ(raw[8], 1);
  std::remove(path.c_str());
}

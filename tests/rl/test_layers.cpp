// Layers: known-value forward passes, numeric gradient checks in double, initialisers.
#include "drqn/rl/layers.hpp"

#include "gradcheck.hpp"

#include <gtest/gtest.h>

using namespace drqn::rl;
using drqn::rl::test::checkGradient;
using drqn::rl::test::Md;
using drqn::rl::test::randomMatrix;

namespace {

constexpr double kTol = 1e-4;

// Direct convolution, the oracle for Conv2d's im2col path.
Md directConv(const Conv2d<double>& conv, const Md& in) {
  const Shape is = conv.inputShape(), os = conv.outputShape();
  const int k = conv.kernel(), s = conv.stride();
  Md out(os.size(), in.cols());
  for (Eigen::Index n = 0; n < in.cols(); ++n)
    for (int oy = 0; oy < os.height; ++oy)
      for (int ox = 0; ox < os.width; ++ox)
        for (int o = 0; o < os.channels; ++o) {
          double acc = conv.bias().value(o, 0);
          for (int ky = 0; ky < k; ++ky)
            for (int kx = 0; kx < k; ++kx)
              for (int c = 0; c < is.channels; ++c)
                acc += conv.weight().value(o, c + is.channels * (kx + k * ky)) *
                       in(c + is.channels * ((ox * s + kx) + is.width * (oy * s + ky)), n);
          out(o + os.channels * (ox + os.width * oy), n) = acc;
        }
  return out;
}

}  // namespace

TEST(Conv2d, OutputShapesOfThePaperTrunk) {
  Conv2d<float> c1("c1", {1, 60, 60}, 32, 8, 4);
  EXPECT_EQ(c1.outputShape(), (Shape{32, 14, 14}));
  Conv2d<float> c2("c2", c1.outputShape(), 64, 4, 2);
  EXPECT_EQ(c2.outputShape(), (Shape{64, 6, 6}));
  Conv2d<float> c3("c3", c2.outputShape(), 64, 3, 1);
  EXPECT_EQ(c3.outputShape(), (Shape{64, 4, 4}));
  EXPECT_THROW(Conv2d<float>("big", {1, 3, 3}, 4, 5, 1), ShapeError);
}

TEST(Conv2d, KnownValues) {
  // 1 channel 3x3 input 1..9 (row-major), 2x2 kernel [[1, 2], [3, 4]], bias 0.5, stride 1.
  Conv2d<double> conv("c", {1, 3, 3}, 1, 2, 1);
  conv.weight().value << 1, 2, 3, 4;  // column c + (kx + 2 ky): (0,0) (1,0) (0,1) (1,1)
  conv.bias().value << 0.5;
  Md in(9, 1);
  in << 1, 2, 3, 4, 5, 6, 7, 8, 9;
  Md out;
  Scratch<double> scratch;
  conv.forward(in, out, scratch);
  ASSERT_EQ(out.rows(), 4);
  // top-left patch 1 2 / 4 5 → 1 + 4 + 12 + 20 = 37
  EXPECT_DOUBLE_EQ(out(0, 0), 37.5);
  EXPECT_DOUBLE_EQ(out(1, 0), 2 + 6 + 15 + 24 + 0.5);
  EXPECT_DOUBLE_EQ(out(2, 0), 4 + 10 + 21 + 32 + 0.5);
  EXPECT_DOUBLE_EQ(out(3, 0), 5 + 12 + 24 + 36 + 0.5);
}

TEST(Conv2d, MatchesDirectConvolutionOverManySamples) {
  Rng rng(7);
  Conv2d<double> conv("c", {3, 13, 11}, 5, 4, 3);
  conv.weight().value = randomMatrix(5, 3 * 16, rng);
  conv.bias().value = randomMatrix(5, 1, rng);
  const Md in = randomMatrix(3 * 13 * 11, 37, rng);  // several chunks, several threads
  Md out;
  Scratch<double> scratch;
  conv.forward(in, out, scratch);
  EXPECT_LT((out - directConv(conv, in)).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Conv2d, GradientCheck) {
  Rng rng(11);
  Conv2d<double> conv("c", {2, 7, 8}, 3, 3, 2);
  conv.weight().value = randomMatrix(3, 18, rng);
  conv.bias().value = randomMatrix(3, 1, rng);
  Md in = randomMatrix(2 * 7 * 8, 3, rng);
  Scratch<double> scratch;
  Md out;
  conv.forward(in, out, scratch);
  const Md r = randomMatrix(out.rows(), out.cols(), rng);
  auto loss = [&] {
    Md o;
    conv.forward(in, o, scratch);
    return (o.array() * r.array()).sum();
  };
  conv.weight().zeroGrad();
  conv.bias().zeroGrad();
  Md din;
  conv.backward(in, r, &din, scratch);
  EXPECT_LT(checkGradient(conv.weight().value, conv.weight().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(conv.bias().value, conv.bias().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(in, din, loss, rng), kTol);
}

TEST(Conv2d, WrongInputSizeThrows) {
  Conv2d<float> conv("c", {1, 8, 8}, 2, 3, 1);
  Matrix<float> in = Matrix<float>::Zero(63, 1), out;
  Scratch<float> scratch;
  EXPECT_THROW(conv.forward(in, out, scratch), ShapeError);
}

TEST(Linear, KnownValuesAndGradient) {
  Linear<double> lin("l", 3, 2);
  lin.weight().value << 1, 2, 3, -1, 0, 1;
  lin.bias().value << 0.5, -0.5;
  Md x(3, 2);
  x << 1, 0, 2, 1, 3, -1;
  Md y;
  lin.forward(x, y);
  EXPECT_DOUBLE_EQ(y(0, 0), 1 + 4 + 9 + 0.5);
  EXPECT_DOUBLE_EQ(y(1, 0), -1 + 0 + 3 - 0.5);
  EXPECT_DOUBLE_EQ(y(0, 1), 0 + 2 - 3 + 0.5);
  EXPECT_DOUBLE_EQ(y(1, 1), 0 + 0 - 1 - 0.5);

  Rng rng(3);
  lin.weight().value = randomMatrix(2, 3, rng);
  const Md r = randomMatrix(2, 2, rng);
  auto loss = [&] {
    Md o;
    lin.forward(x, o);
    return (o.array() * r.array()).sum();
  };
  lin.weight().zeroGrad();
  lin.bias().zeroGrad();
  Md dx;
  lin.backward(x, r, &dx);
  EXPECT_LT(checkGradient(lin.weight().value, lin.weight().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(lin.bias().value, lin.bias().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(x, dx, loss, rng), kTol);
}

TEST(Activation, KnownValuesAndGradient) {
  Md y(1, 4);
  y << -2, -0.5, 0.5, 3;
  Md l = y, r = y;
  activate<double>(Activation::LeakyRelu, 0.2, l);
  activate<double>(Activation::Relu, 0.2, r);
  EXPECT_DOUBLE_EQ(l(0), -0.4);
  EXPECT_DOUBLE_EQ(l(1), -0.1);
  EXPECT_DOUBLE_EQ(l(3), 3);
  EXPECT_DOUBLE_EQ(r(0), 0);
  EXPECT_DOUBLE_EQ(r(2), 0.5);
  Rng rng(5);
  for (Activation a : {Activation::LeakyRelu, Activation::Relu, Activation::Identity}) {
    Md x = randomMatrix(5, 3, rng);
    const Md w = randomMatrix(5, 3, rng);
    auto loss = [&] {
      Md o = x;
      activate<double>(a, 0.2, o);
      return (o.array() * w.array()).sum();
    };
    Md out = x;
    activate<double>(a, 0.2, out);
    Md d = w;
    activationBackward<double>(a, 0.2, out, d);
    EXPECT_LT(checkGradient(x, d, loss, rng), kTol);
  }
}

TEST(TileAdd, KnownValuesAndGradient) {
  // 2 channels, 3 pixels, 1 sample: map rows c + 2p.
  Md map(6, 1), v(2, 1);
  map << 1, 2, 3, 4, 5, 6;
  v << 10, 20;
  Md out;
  TileAdd<double>::forward(map, v, out);
  Md expected(6, 1);
  expected << 11, 22, 13, 24, 15, 26;
  EXPECT_EQ(out, expected);
  EXPECT_THROW(TileAdd<double>::forward(map, Md::Zero(4, 1), out), ShapeError);

  Rng rng(9);
  Md m = randomMatrix(12, 2, rng), vv = randomMatrix(3, 2, rng);
  const Md r = randomMatrix(12, 2, rng);
  auto loss = [&] {
    Md o;
    TileAdd<double>::forward(m, vv, o);
    return (o.array() * r.array()).sum();
  };
  Md dv;
  TileAdd<double>::backward(r, 3, dv);
  EXPECT_LT(checkGradient(vv, dv, loss, rng), kTol);
  EXPECT_LT(checkGradient(m, r, loss, rng), kTol);
}

TEST(Dueling, MeanAdvantageIsZeroAndGradient) {
  Md v(1, 2), a(3, 2);
  v << 1.0, -2.0;
  a << 1, 4, 2, 5, 6, 0;
  Md q;
  Dueling<double>::forward(v, a, q);
  // Q − V has zero mean over actions, and Q − V − A is constant per column
  for (int n = 0; n < 2; ++n) {
    EXPECT_NEAR((q.col(n).array() - v(0, n)).mean(), 0.0, 1e-12);
    EXPECT_NEAR(q(0, n) - a(0, n), q(2, n) - a(2, n), 1e-12);
  }
  EXPECT_DOUBLE_EQ(q(0, 0), 1 + 1 - 3);
  Rng rng(13);
  const Md r = randomMatrix(3, 2, rng);
  auto loss = [&] {
    Md o;
    Dueling<double>::forward(v, a, o);
    return (o.array() * r.array()).sum();
  };
  Md dv, da;
  Dueling<double>::backward(r, dv, da);
  EXPECT_LT(checkGradient(v, dv, loss, rng), kTol);
  EXPECT_LT(checkGradient(a, da, loss, rng), kTol);
  EXPECT_NEAR(da.colwise().sum().cwiseAbs().maxCoeff(), 0.0, 1e-12);
}

TEST(Lstm, KnownValuesOneUnit) {
  // 1 input, 1 hidden unit, weights chosen by hand, two steps from a zero state.
  Lstm<double> lstm("l", 1, 1);
  lstm.wx().value << 0.5, -0.5, 1.0, 2.0;  // i f g o
  lstm.wh().value << 0.1, 0.2, 0.3, 0.4;
  lstm.bias().value << 0.0, 1.0, 0.0, -1.0;
  Md x(1, 2);
  x << 1.0, -1.0;
  LstmCache<double> cache;
  lstm.forward(x, 1, nullptr, nullptr, cache);
  auto sig = [](double z) { return 1.0 / (1.0 + std::exp(-z)); };
  double h = 0, c = 0;
  for (int t = 0; t < 2; ++t) {
    const double xt = x(0, t);
    const double i = sig(0.5 * xt + 0.1 * h), f = sig(-0.5 * xt + 0.2 * h + 1.0);
    const double g = std::tanh(1.0 * xt + 0.3 * h), o = sig(2.0 * xt + 0.4 * h - 1.0);
    c = f * c + i * g;
    h = o * std::tanh(c);
    EXPECT_NEAR(cache.h(0, t), h, 1e-12);
    EXPECT_NEAR(cache.c(0, t), c, 1e-12);
  }
}

class LstmGradient : public ::testing::TestWithParam<bool> {};

TEST_P(LstmGradient, ThreeStepsBpttMatchesNumeric) {
  const bool with_initial = GetParam();
  Rng rng(with_initial ? 21 : 22);
  const int I = 4, H = 3, B = 2, T = 3;
  Lstm<double> lstm("l", I, H);
  lstm.wx().value = randomMatrix(4 * H, I, rng);
  lstm.wh().value = randomMatrix(4 * H, H, rng);
  lstm.bias().value = randomMatrix(4 * H, 1, rng);
  Md x = randomMatrix(I, T * B, rng);
  Md h0 = randomMatrix(H, B, rng), c0 = randomMatrix(H, B, rng);
  const Md r = randomMatrix(H, T * B, rng);      // weights of every step's output
  const Md rh = randomMatrix(H, B, rng), rc = randomMatrix(H, B, rng);  // of the final state
  LstmCache<double> cache;
  auto loss = [&] {
    LstmCache<double> cc;
    lstm.forward(x, B, with_initial ? &h0 : nullptr, with_initial ? &c0 : nullptr, cc);
    return (cc.h.array() * r.array()).sum() + (cc.h.rightCols(B).array() * rh.array()).sum() +
           (cc.c.rightCols(B).array() * rc.array()).sum();
  };
  lstm.forward(x, B, with_initial ? &h0 : nullptr, with_initial ? &c0 : nullptr, cache);
  for (auto* p : {&lstm.wx(), &lstm.wh(), &lstm.bias()}) p->zeroGrad();
  Md dx, dh0, dc0;
  lstm.backward(x, r, &rh, &rc, cache, &dx, &dh0, &dc0);
  EXPECT_LT(checkGradient(lstm.wx().value, lstm.wx().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(lstm.wh().value, lstm.wh().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(lstm.bias().value, lstm.bias().grad, loss, rng), kTol);
  EXPECT_LT(checkGradient(x, dx, loss, rng), kTol);
  if (with_initial) {
    EXPECT_LT(checkGradient(h0, dh0, loss, rng), kTol);
    EXPECT_LT(checkGradient(c0, dc0, loss, rng), kTol);
  }
}

INSTANTIATE_TEST_SUITE_P(WithAndWithoutInitialState, LstmGradient, ::testing::Bool());

TEST(Lstm, WrongInitialStateShapeThrows) {
  Lstm<float> lstm("l", 4, 3);
  Matrix<float> x = Matrix<float>::Zero(4, 6), h0 = Matrix<float>::Zero(3, 3);
  LstmCache<float> cache;
  EXPECT_THROW(lstm.forward(x, 2, &h0, nullptr, cache), ShapeError);
  EXPECT_THROW(lstm.forward(x, 4, nullptr, nullptr, cache), ShapeError);
}

TEST(Init, OrthogonalHeGlorotSeeded) {
  Rng rng(1);
  Matrix<double> w(6, 10), t(10, 6);
  initialize(Init::Orthogonal, w, rng);
  initialize(Init::Orthogonal, t, rng);
  EXPECT_LT((w * w.transpose() - Md::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((t.transpose() * t - Md::Identity(6, 6)).cwiseAbs().maxCoeff(), 1e-12);
  Matrix<double> he(400, 500);
  initialize(Init::He, he, rng);
  EXPECT_NEAR(he.array().square().mean(), 2.0 / 500, 0.02 * 2.0 / 500);
  Matrix<double> gl(300, 200);
  initialize(Init::Glorot, gl, rng);
  const double lim = std::sqrt(6.0 / 500);
  EXPECT_LE(gl.cwiseAbs().maxCoeff(), lim);
  EXPECT_NEAR(gl.array().square().mean(), lim * lim / 3, 0.03 * lim * lim / 3);
  Rng a(42), b(42);
  Matrix<float> x(5, 5), y(5, 5);
  initialize(Init::He, x, a);
  initialize(Init::He, y, b);
  EXPECT_EQ(x, y);
}

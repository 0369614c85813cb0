/// @file Forward and backward passes of the layers, instantiated for float and double.
#include "drqn/rl/layers.hpp"

#include "parallel.hpp"

#include <Eigen/QR>

#include <cassert>
#include <cmath>
#include <string>

namespace drqn::rl {

// ---- activations ------------------------------------------------------------------------------

template <typename S>
void activate(Activation a, S slope, Eigen::Ref<Matrix<S>> y) {
  switch (a) {
    case Activation::Identity:
      return;
    case Activation::Relu:
      y = y.cwiseMax(S(0));
      return;
    case Activation::LeakyRelu:
      y = (y.array() > S(0)).select(y, y * slope);
      return;
  }
}

template <typename S>
void activationBackward(Activation a, S slope, const Eigen::Ref<const Matrix<S>>& y,
                        Eigen::Ref<Matrix<S>> dy) {
  switch (a) {
    case Activation::Identity:
      return;
    case Activation::Relu:
      dy = (y.array() > S(0)).select(dy, S(0));
      return;
    case Activation::LeakyRelu:
      dy = (y.array() > S(0)).select(dy, dy * slope);
      return;
  }
}

// ---- initialisers -----------------------------------------------------------------------------

template <typename S>
void initialize(Init init, Matrix<S>& w, Rng& rng, double gain) {
  const double fan_out = static_cast<double>(w.rows()), fan_in = static_cast<double>(w.cols());
  switch (init) {
    case Init::Zero:
      w.setZero();
      return;
    case Init::He: {
      const double sd = gain * std::sqrt(2.0 / std::max(1.0, fan_in));
      for (Eigen::Index j = 0; j < w.cols(); ++j)
        for (Eigen::Index i = 0; i < w.rows(); ++i) w(i, j) = static_cast<S>(sd * rng.normal());
      return;
    }
    case Init::Glorot: {
      const double lim = gain * std::sqrt(6.0 / std::max(1.0, fan_in + fan_out));
      for (Eigen::Index j = 0; j < w.cols(); ++j)
        for (Eigen::Index i = 0; i < w.rows(); ++i)
          w(i, j) = static_cast<S>(lim * (2.0 * rng.uniform() - 1.0));
      return;
    }
    case Init::Orthogonal: {
      const bool tall = w.rows() >= w.cols();
      const Eigen::Index r = tall ? w.rows() : w.cols(), c = tall ? w.cols() : w.rows();
      Eigen::MatrixXd g(r, c);
      for (Eigen::Index j = 0; j < c; ++j)
        for (Eigen::Index i = 0; i < r; ++i) g(i, j) = rng.normal();
      Eigen::HouseholderQR<Eigen::MatrixXd> qr(g);
      Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(r, c);
      // sign correction makes the distribution uniform (Haar) over orthogonal matrices
      const Eigen::MatrixXd& R = qr.matrixQR();
      for (Eigen::Index j = 0; j < c; ++j)
        if (R(j, j) < 0) q.col(j) = -q.col(j);
      q *= gain;
      if (tall)
        w = q.cast<S>();
      else
        w = q.transpose().cast<S>();
      return;
    }
  }
}

template <typename S>
S* Scratch<S>::get(int t, Eigen::Index n) {
  assert(t >= 0 && t < static_cast<int>(per_thread.size()));
  if (per_thread[t].size() < n) per_thread[t].resize(n);
  return per_thread[t].data();
}

namespace {
template <typename S>
void prepareScratch(Scratch<S>& s) {
  const std::size_t n = static_cast<std::size_t>(std::max(1, threads()));
  if (s.per_thread.size() < n) s.per_thread.resize(n);
}
void requireRows(const char* what, const std::string& name, Eigen::Index got, Eigen::Index want) {
  if (got != want)
    throw ShapeError(std::string(what) + " '" + name + "': input has " + std::to_string(got) +
                     " rows, expected " + std::to_string(want));
}
}  // namespace

// ---- Conv2d -----------------------------------------------------------------------------------

template <typename S>
Conv2d<S>::Conv2d(std::string name, Shape in, int out_channels, int kernel, int stride)
    : in_(in), k_(kernel), s_(stride) {
  if (in.channels < 1 || in.height < 1 || in.width < 1 || out_channels < 1 || kernel < 1 || stride < 1)
    throw ShapeError("Conv2d '" + name + "': invalid configuration (input " + in.str() + ", " +
                     std::to_string(out_channels) + " filters " + std::to_string(kernel) + "x" +
                     std::to_string(kernel) + " stride " + std::to_string(stride) + ")");
  if (kernel > in.height || kernel > in.width)
    throw ShapeError("Conv2d '" + name + "': kernel " + std::to_string(kernel) +
                     " larger than input " + in.str());
  out_ = Shape{out_channels, (in.height - kernel) / stride + 1, (in.width - kernel) / stride + 1};
  w_.name = name + ".weight";
  w_.value = Matrix<S>::Zero(out_channels, in.channels * kernel * kernel);
  b_.name = name + ".bias";
  b_.value = Matrix<S>::Zero(out_channels, 1);
  w_.zeroGrad();
  b_.zeroGrad();
}

template <typename S>
int Conv2d<S>::chunkSamples() const {
  const double per_sample = static_cast<double>(w_.value.cols()) * out_.height * out_.width * sizeof(S);
  const double budget = 1024.0 * 1024.0;  // im2col block kept within L2
  return std::max(1, static_cast<int>(budget / per_sample));
}

namespace {
// cols (K, P·nc), column p + P·j holds the patch of output pixel p of sample n0 + j.
template <typename S, typename In>
void im2col(const In& in, Eigen::Index n0, Eigen::Index nc, Shape is, Shape os, int k, int s, S* cols) {
  const int cin = is.channels, run = cin * k;
  const Eigen::Index K = static_cast<Eigen::Index>(run) * k;
  S* dst = cols;
  for (Eigen::Index j = 0; j < nc; ++j) {
    const S* src = in.col(n0 + j).data();
    for (int oy = 0; oy < os.height; ++oy)
      for (int ox = 0; ox < os.width; ++ox) {
        for (int ky = 0; ky < k; ++ky) {
          const S* row = src + static_cast<Eigen::Index>(cin) * (ox * s + is.width * (oy * s + ky));
          std::copy(row, row + run, dst + static_cast<Eigen::Index>(ky) * run);
        }
        dst += K;
      }
  }
}
template <typename S>
void col2im(const S* cols, Eigen::Index n0, Eigen::Index nc, Shape is, Shape os, int k, int s, Matrix<S>& din) {
  const int cin = is.channels, run = cin * k;
  const Eigen::Index K = static_cast<Eigen::Index>(run) * k;
  const S* src = cols;
  for (Eigen::Index j = 0; j < nc; ++j) {
    S* img = din.col(n0 + j).data();
    std::fill(img, img + is.size(), S(0));
    for (int oy = 0; oy < os.height; ++oy)
      for (int ox = 0; ox < os.width; ++ox) {
        for (int ky = 0; ky < k; ++ky) {
          S* row = img + static_cast<Eigen::Index>(cin) * (ox * s + is.width * (oy * s + ky));
          const S* c = src + static_cast<Eigen::Index>(ky) * run;
          for (int q = 0; q < run; ++q) row[q] += c[q];
        }
        src += K;
      }
  }
}
}  // namespace

template <typename S>
void Conv2d<S>::forward(const Eigen::Ref<const Matrix<S>>& in, Matrix<S>& out, Scratch<S>& scratch) const {
  requireRows("Conv2d", w_.name, in.rows(), in_.size());
  const Eigen::Index n = in.cols();
  const Eigen::Index P = static_cast<Eigen::Index>(out_.height) * out_.width, K = w_.value.cols();
  const Eigen::Index cout = out_.channels;
  out.resize(out_.size(), n);
  const Eigen::Index chunk = chunkSamples();
  const Eigen::Index nchunks = (n + chunk - 1) / chunk;
  prepareScratch(scratch);
  auto body = [&](Eigen::Index ci, int tid) {
    const Eigen::Index n0 = ci * chunk, nc = std::min(chunk, n - n0);
    S* buf = scratch.get(tid, K * P * chunk);
    im2col(in, n0, nc, in_, out_, k_, s_, buf);
    Eigen::Map<const Matrix<S>> cols(buf, K, P * nc);
    Eigen::Map<Matrix<S>> o(out.data() + n0 * out_.size(), cout, P * nc);
    o.noalias() = w_.value * cols;
    o.colwise() += b_.value.col(0);
  };
  if (nchunks > 1 && detail::mayParallelize()) {
#pragma omp parallel for num_threads(threads()) schedule(dynamic, 1)
    for (Eigen::Index ci = 0; ci < nchunks; ++ci) body(ci, omp_get_thread_num());
  } else {
    for (Eigen::Index ci = 0; ci < nchunks; ++ci) body(ci, 0);
  }
}

template <typename S>
void Conv2d<S>::backward(const Eigen::Ref<const Matrix<S>>& in, const Eigen::Ref<const Matrix<S>>& dout,
                         Matrix<S>* din, Scratch<S>& scratch) {
  requireRows("Conv2d backward", w_.name, dout.rows(), out_.size());
  requireRows("Conv2d backward", w_.name, in.rows(), in_.size());
  assert(dout.cols() == in.cols());
  assert(dout.outerStride() == dout.rows());
  const Eigen::Index n = in.cols();
  const Eigen::Index P = static_cast<Eigen::Index>(out_.height) * out_.width, K = w_.value.cols();
  const Eigen::Index cout = out_.channels;
  if (din) din->resize(in_.size(), n);
  const Eigen::Index chunk = chunkSamples();
  const Eigen::Index nchunks = (n + chunk - 1) / chunk;
  prepareScratch(scratch);
  const int nt = (nchunks > 1 && detail::mayParallelize()) ? threads() : 1;
  const Eigen::Index cols_size = K * P * chunk;
  const Eigen::Index gw_size = cout * K + cout;
  for (int t = 0; t < nt; ++t) {
    S* b = scratch.get(t, 2 * cols_size + gw_size);
    std::fill(b + 2 * cols_size, b + 2 * cols_size + gw_size, S(0));
  }
  auto body = [&](Eigen::Index ci, int tid) {
    const Eigen::Index n0 = ci * chunk, nc = std::min(chunk, n - n0);
    S* buf = scratch.per_thread[tid].data();
    im2col(in, n0, nc, in_, out_, k_, s_, buf);
    Eigen::Map<const Matrix<S>> cols(buf, K, P * nc);
    Eigen::Map<const Matrix<S>> d(dout.data() + n0 * out_.size(), cout, P * nc);
    Eigen::Map<Matrix<S>> gw(buf + 2 * cols_size, cout, K);
    Eigen::Map<Vector<S>> gb(buf + 2 * cols_size + cout * K, cout);
    gw.noalias() += d * cols.transpose();
    gb += d.rowwise().sum();
    if (din) {
      Eigen::Map<Matrix<S>> dcols(buf + cols_size, K, P * nc);
      dcols.noalias() = w_.value.transpose() * d;
      col2im(dcols.data(), n0, nc, in_, out_, k_, s_, *din);
    }
  };
  if (nt > 1) {
    // Static schedule: which chunks a thread sums into its partial gradient is fixed, so the
    // result is bit-identical from run to run (a dynamic schedule reorders the float sums).
#pragma omp parallel for num_threads(nt) schedule(static, 1)
    for (Eigen::Index ci = 0; ci < nchunks; ++ci) body(ci, omp_get_thread_num());
  } else {
    for (Eigen::Index ci = 0; ci < nchunks; ++ci) body(ci, 0);
  }
  for (int t = 0; t < nt; ++t) {
    const S* b = scratch.per_thread[t].data() + 2 * cols_size;
    w_.grad += Eigen::Map<const Matrix<S>>(b, cout, K);
    b_.grad += Eigen::Map<const Matrix<S>>(b + cout * K, cout, 1);
  }
}

template <typename S>
double Conv2d<S>::forwardFlops(double n) const {
  return 2.0 * n * static_cast<double>(w_.value.size()) * out_.height * out_.width;
}

// ---- Linear -----------------------------------------------------------------------------------

template <typename S>
Linear<S>::Linear(std::string name, int in, int out) {
  if (in < 1 || out < 1)
    throw ShapeError("Linear '" + name + "': invalid size " + std::to_string(in) + " -> " + std::to_string(out));
  w_.name = name + ".weight";
  w_.value = Matrix<S>::Zero(out, in);
  b_.name = name + ".bias";
  b_.value = Matrix<S>::Zero(out, 1);
  w_.zeroGrad();
  b_.zeroGrad();
}

template <typename S>
void Linear<S>::forward(const Eigen::Ref<const Matrix<S>>& in, Matrix<S>& out) const {
  requireRows("Linear", w_.name, in.rows(), w_.value.cols());
  out.resize(w_.value.rows(), in.cols());
  detail::gemm(out, w_.value, in);
  out.colwise() += b_.value.col(0);
}

template <typename S>
void Linear<S>::backward(const Eigen::Ref<const Matrix<S>>& in, const Eigen::Ref<const Matrix<S>>& dout,
                         Matrix<S>* din) {
  requireRows("Linear backward", w_.name, dout.rows(), w_.value.rows());
  detail::gemm(w_.grad, dout, in.transpose(), true);
  b_.grad += dout.rowwise().sum();
  if (din) {
    din->resize(w_.value.cols(), dout.cols());
    detail::gemm(*din, w_.value.transpose(), dout);
  }
}

template <typename S>
double Linear<S>::forwardFlops(double n) const {
  return 2.0 * n * static_cast<double>(w_.value.size());
}

// ---- TileAdd ----------------------------------------------------------------------------------

template <typename S>
void TileAdd<S>::forward(const Eigen::Ref<const Matrix<S>>& map, const Eigen::Ref<const Matrix<S>>& v,
                         Matrix<S>& out) {
  if (map.cols() != v.cols() || v.rows() < 1 || map.rows() % v.rows() != 0)
    throw ShapeError("TileAdd: feature map (" + std::to_string(map.rows()) + ", " +
                     std::to_string(map.cols()) + ") and vector (" + std::to_string(v.rows()) + ", " +
                     std::to_string(v.cols()) + ") do not tile");
  const Eigen::Index c = v.rows(), p = map.rows() / c;
  out.resize(map.rows(), map.cols());
  for (Eigen::Index n = 0; n < map.cols(); ++n) {
    Eigen::Map<Matrix<S>> o(out.col(n).data(), c, p);
    o = Eigen::Map<const Matrix<S>>(map.col(n).data(), c, p);
    o.colwise() += v.col(n);
  }
}

template <typename S>
void TileAdd<S>::backward(const Eigen::Ref<const Matrix<S>>& dout, int channels, Matrix<S>& dv) {
  const Eigen::Index c = channels, p = dout.rows() / c;
  dv.resize(c, dout.cols());
  for (Eigen::Index n = 0; n < dout.cols(); ++n)
    dv.col(n) = Eigen::Map<const Matrix<S>>(dout.col(n).data(), c, p).rowwise().sum();
}

// ---- LSTM -------------------------------------------------------------------------------------

template <typename S>
Lstm<S>::Lstm(std::string name, int input, int hidden) {
  if (input < 1 || hidden < 1)
    throw ShapeError("Lstm '" + name + "': invalid size " + std::to_string(input) + " -> " + std::to_string(hidden));
  wx_.name = name + ".wx";
  wx_.value = Matrix<S>::Zero(4 * hidden, input);
  wh_.name = name + ".wh";
  wh_.value = Matrix<S>::Zero(4 * hidden, hidden);
  b_.name = name + ".bias";
  b_.value = Matrix<S>::Zero(4 * hidden, 1);
  wx_.zeroGrad();
  wh_.zeroGrad();
  b_.zeroGrad();
}

template <typename S>
void Lstm<S>::forward(const Eigen::Ref<const Matrix<S>>& x, int batch, const Matrix<S>* h0,
                      const Matrix<S>* c0, LstmCache<S>& cache) const {
  const Eigen::Index H = hiddenSize(), B = batch;
  requireRows("Lstm", wx_.name, x.rows(), wx_.value.cols());
  if (B < 1 || x.cols() % B != 0)
    throw ShapeError("Lstm '" + wx_.name + "': " + std::to_string(x.cols()) +
                     " columns is not a whole number of steps of batch " + std::to_string(B));
  for (const Matrix<S>* s : {h0, c0})
    if (s && (s->rows() != H || s->cols() != B))
      throw ShapeError("Lstm '" + wx_.name + "': initial state is (" + std::to_string(s->rows()) + ", " +
                       std::to_string(s->cols()) + "), expected (" + std::to_string(H) + ", " +
                       std::to_string(B) + ")");
  const Eigen::Index T = x.cols() / B;
  cache.steps = static_cast<int>(T);
  cache.batch = batch;
  cache.gates.resize(4 * H, T * B);
  cache.c.resize(H, T * B);
  cache.h.resize(H, T * B);
  cache.has_h0 = h0 != nullptr;
  if (h0) cache.h0 = *h0; else cache.h0.setZero(H, B);
  if (c0) cache.c0 = *c0; else cache.c0.setZero(H, B);
  detail::gemm(cache.gates, wx_.value, x);
  cache.gates.colwise() += b_.value.col(0);
  for (Eigen::Index t = 0; t < T; ++t) {
    auto g = cache.gates.middleCols(t * B, B);
    if (t > 0)
      detail::gemm(g, wh_.value, cache.h.middleCols((t - 1) * B, B), true);
    else if (h0)
      detail::gemm(g, wh_.value, cache.h0, true);
    // sigmoid via the exp of the negated argument
    g.topRows(2 * H) = (((-g.topRows(2 * H)).array().exp()) + S(1)).inverse().matrix();
    g.middleRows(2 * H, H) = g.middleRows(2 * H, H).array().tanh().matrix();
    g.bottomRows(H) = (((-g.bottomRows(H)).array().exp()) + S(1)).inverse().matrix();
    const auto cprev = (t > 0) ? Eigen::Ref<const Matrix<S>>(cache.c.middleCols((t - 1) * B, B))
                               : Eigen::Ref<const Matrix<S>>(cache.c0);
    auto ct = cache.c.middleCols(t * B, B);
    ct = (g.middleRows(H, H).array() * cprev.array() + g.topRows(H).array() * g.middleRows(2 * H, H).array()).matrix();
    cache.h.middleCols(t * B, B) = (g.bottomRows(H).array() * ct.array().tanh()).matrix();
  }
}

template <typename S>
void Lstm<S>::backward(const Eigen::Ref<const Matrix<S>>& x, const Eigen::Ref<const Matrix<S>>& dh_out,
                       const Matrix<S>* dh_final, const Matrix<S>* dc_final, LstmCache<S>& cache,
                       Matrix<S>* dx, Matrix<S>* dh0, Matrix<S>* dc0) {
  const Eigen::Index H = hiddenSize(), B = cache.batch, T = cache.steps;
  if (dh_out.rows() != H || dh_out.cols() != T * B)
    throw ShapeError("Lstm '" + wx_.name + "' backward: output gradient is (" + std::to_string(dh_out.rows()) +
                     ", " + std::to_string(dh_out.cols()) + "), expected (" + std::to_string(H) + ", " +
                     std::to_string(T * B) + ")");
  cache.dgates.resize(4 * H, T * B);
  if (dh_final) cache.dh = *dh_final; else cache.dh.setZero(H, B);
  if (dc_final) cache.dc = *dc_final; else cache.dc.setZero(H, B);
  for (Eigen::Index t = T - 1; t >= 0; --t) {
    const auto g = cache.gates.middleCols(t * B, B);
    auto dg = cache.dgates.middleCols(t * B, B);
    cache.dh += dh_out.middleCols(t * B, B);
    const auto cprev = (t > 0) ? Eigen::Ref<const Matrix<S>>(cache.c.middleCols((t - 1) * B, B))
                               : Eigen::Ref<const Matrix<S>>(cache.c0);
    cache.tmp = cache.c.middleCols(t * B, B).array().tanh().matrix();  // tanh(c_t)
    const auto i = g.topRows(H).array(), f = g.middleRows(H, H).array();
    const auto gg = g.middleRows(2 * H, H).array(), o = g.bottomRows(H).array();
    const auto dh = cache.dh.array();
    const auto tc = cache.tmp.array();
    dg.bottomRows(H) = (dh * tc * o * (S(1) - o)).matrix();
    cache.dc.array() += dh * o * (S(1) - tc * tc);
    const auto dc = cache.dc.array();
    dg.topRows(H) = (dc * gg * i * (S(1) - i)).matrix();
    dg.middleRows(H, H) = (dc * cprev.array() * f * (S(1) - f)).matrix();
    dg.middleRows(2 * H, H) = (dc * i * (S(1) - gg * gg)).matrix();
    cache.dc.array() *= f;
    if (t > 0 || dh0) {
      cache.dh.resize(H, B);
      detail::gemm(cache.dh, wh_.value.transpose(), dg);
    }
  }
  // recurrent weights: dWh = Σ_t dgates_t · h_{t−1}ᵀ
  if (T > 1)
    detail::gemm(wh_.grad, cache.dgates.rightCols((T - 1) * B), cache.h.leftCols((T - 1) * B).transpose(), true);
  if (cache.has_h0) detail::gemm(wh_.grad, cache.dgates.leftCols(B), cache.h0.transpose(), true);
  detail::gemm(wx_.grad, cache.dgates, x.transpose(), true);
  b_.grad += cache.dgates.rowwise().sum();
  if (dx) {
    dx->resize(wx_.value.cols(), T * B);
    detail::gemm(*dx, wx_.value.transpose(), cache.dgates);
  }
  if (dh0) *dh0 = cache.dh;
  if (dc0) *dc0 = cache.dc;
}

template <typename S>
double Lstm<S>::forwardFlops(double steps, double batch) const {
  return 2.0 * steps * batch * static_cast<double>(wx_.value.size() + wh_.value.size());
}

// ---- Dueling ----------------------------------------------------------------------------------

template <typename S>
void Dueling<S>::forward(const Eigen::Ref<const Matrix<S>>& value, const Eigen::Ref<const Matrix<S>>& adv,
                         Matrix<S>& q) {
  if (value.rows() != 1 || value.cols() != adv.cols())
    throw ShapeError("Dueling: value (" + std::to_string(value.rows()) + ", " + std::to_string(value.cols()) +
                     ") does not match advantages (" + std::to_string(adv.rows()) + ", " +
                     std::to_string(adv.cols()) + ")");
  q.resize(adv.rows(), adv.cols());
  for (Eigen::Index n = 0; n < adv.cols(); ++n)
    q.col(n) = adv.col(n).array() + (value(0, n) - adv.col(n).mean());
}

template <typename S>
void Dueling<S>::backward(const Eigen::Ref<const Matrix<S>>& dq, Matrix<S>& dvalue, Matrix<S>& dadv) {
  dvalue = dq.colwise().sum();
  dadv.resize(dq.rows(), dq.cols());
  for (Eigen::Index n = 0; n < dq.cols(); ++n) dadv.col(n) = dq.col(n).array() - dq.col(n).mean();
}

// ---- instantiations ---------------------------------------------------------------------------

#define DRQN_RL_INSTANTIATE(S)                                                                    \
  template void activate<S>(Activation, S, Eigen::Ref<Matrix<S>>);                               \
  template void activationBackward<S>(Activation, S, const Eigen::Ref<const Matrix<S>>&,          \
                                      Eigen::Ref<Matrix<S>>);                                     \
  template void initialize<S>(Init, Matrix<S>&, Rng&, double);                                    \
  template struct Scratch<S>;                                                                     \
  template class Conv2d<S>;                                                                       \
  template class Linear<S>;                                                                       \
  template struct TileAdd<S>;                                                                     \
  template class Lstm<S>;                                                                         \
  template struct Dueling<S>;
DRQN_RL_INSTANTIATE(float)
DRQN_RL_INSTANTIATE(double)
#undef DRQN_RL_INSTANTIATE

}  // namespace drqn::rl

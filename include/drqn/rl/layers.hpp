/// @file Layers with forward and backward passes, batched, templated on the scalar (float for
/// training and acting, double for gradient checks). Instantiated for float and double.
#pragma once

#include "drqn/rl/tensor.hpp"

#include <string>
#include <vector>

namespace drqn::rl {

/// Element-wise activation. Backward passes use the activation's OUTPUT (the sign of the
/// output equals the sign of the input for ReLU and leaky ReLU with slope > 0), so no
/// pre-activation copy is kept.
enum class Activation { Identity, Relu, LeakyRelu };

/// y ← f(y) in place. `slope` is the leaky ReLU's negative slope (ignored otherwise).
template <typename S>
void activate(Activation a, S slope, Eigen::Ref<Matrix<S>> y);
/// dy ← dy ⊙ f'(x) in place, where y = f(x) is the forward output.
template <typename S>
void activationBackward(Activation a, S slope, const Eigen::Ref<const Matrix<S>>& y,
                        Eigen::Ref<Matrix<S>> dy);

/// Weight initialisers, all seeded.
enum class Init {
  He,          ///< N(0, 2/fan_in) (Kaiming, for (leaky) ReLU layers)
  Glorot,      ///< U(±sqrt(6/(fan_in+fan_out))) (Xavier)
  Orthogonal,  ///< rows (or columns) orthonormal, by QR of a Gaussian matrix (Saxe et al.)
  Zero
};
/// Fills `w` (rows = fan_out, cols = fan_in) with the initialiser; `gain` scales the result.
template <typename S>
void initialize(Init init, Matrix<S>& w, Rng& rng, double gain = 1.0);

/// Scratch buffers a layer may use during forward/backward (one per thread). Reused across
/// calls: once sized, a forward pass of the same batch size does not allocate.
template <typename S>
struct Scratch {
  std::vector<Vector<S>> per_thread;
  /// Buffer of thread `t` with at least `n` scalars.
  S* get(int t, Eigen::Index n);
};

/// 2-D convolution, VALID padding, square kernel, stride s, with bias (no activation).
/// Input (Cin·H·W, N), output (Cout·Ho·Wo, N) with Ho = (H−k)/s + 1, layout as in Matrix.
/// weight: (Cout, Cin·k·k), column index c + Cin·(kx + k·ky) (TensorFlow's HWIO kernel
/// transposed to O,HWI); bias: (Cout, 1). Computed as im2col + GEMM, in chunks of samples
/// spread over threads.
template <typename S>
class Conv2d {
 public:
  Conv2d() = default;
  /// Throws ShapeError when the kernel does not fit the input.
  Conv2d(std::string name, Shape in, int out_channels, int kernel, int stride);

  Shape inputShape() const { return in_; }
  Shape outputShape() const { return out_; }
  int kernel() const { return k_; }
  int stride() const { return s_; }
  Parameter<S>& weight() { return w_; }
  Parameter<S>& bias() { return b_; }
  const Parameter<S>& weight() const { return w_; }
  const Parameter<S>& bias() const { return b_; }

  /// out ← conv(in). `in` (Cin·H·W, N); `out` resized to (Cout·Ho·Wo, N).
  void forward(const Eigen::Ref<const Matrix<S>>& in, Matrix<S>& out, Scratch<S>& scratch) const;
  /// Accumulates weight/bias gradients from dout (Cout·Ho·Wo, N); writes din (Cin·H·W, N)
  /// unless din is null (first layer).
  void backward(const Eigen::Ref<const Matrix<S>>& in, const Eigen::Ref<const Matrix<S>>& dout,
                Matrix<S>* din, Scratch<S>& scratch);
  /// Multiply-adds ×2 of one forward pass over n samples.
  double forwardFlops(double n) const;

 private:
  int chunkSamples() const;
  Shape in_, out_;
  int k_ = 0, s_ = 1;
  Parameter<S> w_, b_;
};

/// Fully connected layer y = W x + b. Input (in, N), output (out, N); weight (out, in), bias (out, 1).
template <typename S>
class Linear {
 public:
  Linear() = default;
  Linear(std::string name, int in, int out);
  int inputSize() const { return static_cast<int>(w_.value.cols()); }
  int outputSize() const { return static_cast<int>(w_.value.rows()); }
  Parameter<S>& weight() { return w_; }
  Parameter<S>& bias() { return b_; }
  const Parameter<S>& weight() const { return w_; }
  const Parameter<S>& bias() const { return b_; }
  /// out ← W·in + b; `out` resized to (out, N).
  void forward(const Eigen::Ref<const Matrix<S>>& in, Matrix<S>& out) const;
  /// Accumulates gradients; writes din (in, N) unless null.
  void backward(const Eigen::Ref<const Matrix<S>>& in, const Eigen::Ref<const Matrix<S>>& dout,
                Matrix<S>* din);
  double forwardFlops(double n) const;

 private:
  Parameter<S> w_, b_;
};

/// The authors' goal/velocity fusion: a vector v (C, N) tiled over every pixel of a feature
/// map (C·H·W, N) and added: out(c + C·p, n) = map(c + C·p, n) + v(c, n).
template <typename S>
struct TileAdd {
  /// out ← map + tile(v); requires map.rows() divisible by v.rows().
  static void forward(const Eigen::Ref<const Matrix<S>>& map, const Eigen::Ref<const Matrix<S>>& v,
                      Matrix<S>& out);
  /// dv(c, n) = Σ_p dout(c + C·p, n); the map's gradient is dout itself.
  static void backward(const Eigen::Ref<const Matrix<S>>& dout, int channels, Matrix<S>& dv);
};

/// What an LSTM forward pass keeps for backpropagation through time.
template <typename S>
struct LstmCache {
  int steps = 0, batch = 0;
  Matrix<S> gates;  ///< (4H, T·B) activated gates i, f, g, o (rows [0,H) i, [H,2H) f, [2H,3H) g, [3H,4H) o)
  Matrix<S> c;      ///< (H, T·B) cell state after each step
  Matrix<S> h;      ///< (H, T·B) output after each step
  Matrix<S> h0, c0; ///< (H, B) initial state (zeros when none was given)
  bool has_h0 = false;  ///< an initial h was given (else the first recurrent product is skipped)
  Matrix<S> dgates; ///< (4H, T·B) backward scratch
  Matrix<S> dh, dc, tmp;  ///< (H, B) backward scratch
};

/// LSTM (Hochreiter & Schmidhuber; gate order i, f, g, o like PyTorch, no peepholes):
///   [i f g o] = [σ σ tanh σ](Wx x_t + Wh h_{t−1} + b),  c_t = f⊙c_{t−1} + i⊙g,  h_t = o⊙tanh(c_t).
/// Input x (I, T·B) step-major; weights wx (4H, I), wh (4H, H), bias (4H, 1).
/// Orthogonal initialisation of both weight matrices; forget-gate bias starts at `forget_bias`.
template <typename S>
class Lstm {
 public:
  Lstm() = default;
  Lstm(std::string name, int input, int hidden);
  int inputSize() const { return static_cast<int>(wx_.value.cols()); }
  int hiddenSize() const { return static_cast<int>(wh_.value.cols()); }
  Parameter<S>& wx() { return wx_; }
  Parameter<S>& wh() { return wh_; }
  Parameter<S>& bias() { return b_; }
  const Parameter<S>& wx() const { return wx_; }
  const Parameter<S>& wh() const { return wh_; }
  const Parameter<S>& bias() const { return b_; }

  /// Runs T = x.cols()/batch steps. h0/c0 (H, batch) or null for a zero initial state.
  /// Outputs every step's h in cache.h; the final state is cache.h/c's last B columns.
  void forward(const Eigen::Ref<const Matrix<S>>& x, int batch, const Matrix<S>* h0,
               const Matrix<S>* c0, LstmCache<S>& cache) const;
  /// Backpropagation through time. dh_out (H, T·B) is the loss gradient w.r.t. every step's
  /// output; dh_final/dc_final (H, B), if given, w.r.t. the final state. Accumulates weight
  /// gradients; writes dx (I, T·B) unless null and dh0/dc0 (H, B) unless null.
  void backward(const Eigen::Ref<const Matrix<S>>& x, const Eigen::Ref<const Matrix<S>>& dh_out,
                const Matrix<S>* dh_final, const Matrix<S>* dc_final, LstmCache<S>& cache,
                Matrix<S>* dx, Matrix<S>* dh0, Matrix<S>* dc0);
  double forwardFlops(double steps, double batch) const;

 private:
  Parameter<S> wx_, wh_, b_;
};

/// Dueling combination (Wang et al.): Q = V + A − mean_a A. value (1, N), adv (A, N) → q (A, N).
template <typename S>
struct Dueling {
  static void forward(const Eigen::Ref<const Matrix<S>>& value, const Eigen::Ref<const Matrix<S>>& adv,
                      Matrix<S>& q);
  /// dvalue = Σ_a dq, dadv = dq − mean_a dq.
  static void backward(const Eigen::Ref<const Matrix<S>>& dq, Matrix<S>& dvalue, Matrix<S>& dadv);
};

}  // namespace drqn::rl

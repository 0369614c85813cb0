/// @file The paper's networks (DRQN, 3-frame / 1-frame DQN, 3-frame PPO actor-critic) built from
/// a config, with batched forward and backward passes over a reusable workspace.
#pragma once

#include "drqn/rl/layers.hpp"
#include "drqn/rl/tensor.hpp"

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

namespace drqn::rl {

/// What the head computes.
enum class NetworkKind {
  QNetwork,    ///< Q-values for every action (dueling or plain)
  ActorCritic  ///< categorical policy logits for every action and a state value
};

/// One convolution: filters, square kernel size, stride (VALID padding).
struct ConvSpec {
  int channels = 0;
  int kernel = 0;
  int stride = 1;
  bool operator==(const ConvSpec& o) const {
    return channels == o.channels && kernel == o.kernel && stride == o.stride;
  }
};

/// Architecture. Defaults are the paper's DRQN. Per time step the network sees
/// `frames_per_step` costmaps of map_height × map_width as input channels and a state vector
/// [goal distance m, goal bearing rad, v m/s, ω rad/s]:
///   maps → convs (activation after each) → + tile(activation(Linear(state → last conv channels)))
///   → flatten → [LSTM over `unroll` steps, last output] → fc layers (activation) → head.
struct NetworkConfig {
  NetworkKind kind = NetworkKind::QNetwork;
  int map_height = 60;
  int map_width = 60;
  int frames_per_step = 1;  ///< C: maps stacked as channels per step (3 for the 3-frame DQN/PPO)
  int unroll = 3;           ///< T: time steps per sample (must be 1 without an LSTM)
  int state_dim = 4;
  std::vector<ConvSpec> convs{{32, 8, 4}, {64, 4, 2}, {64, 3, 1}};
  int lstm_hidden = 512;  ///< 0: no LSTM
  std::vector<int> fc{512, 512};
  int num_actions = 28;
  bool dueling = true;  ///< QNetwork only: Q = V + A − mean A
  Activation activation = Activation::LeakyRelu;
  double leaky_slope = 0.2;  ///< TensorFlow's tf.nn.leaky_relu default (the authors' framework)
  double forget_bias = 1.0;  ///< initial LSTM forget-gate bias

  /// Throws ConfigError naming the first inconsistent value.
  void validate() const;
  /// Maps per sample the network reads from an episode: T + C − 1 consecutive frames.
  int historyFrames() const { return unroll + frames_per_step - 1; }
  /// Architecture as `key=value` lines (the text stored in model files).
  std::string toText() const;
  /// Parses toText(); throws FormatError on unknown keys or bad values.
  static NetworkConfig fromText(const std::string& text);
  bool operator==(const NetworkConfig& o) const { return toText() == o.toText(); }
};

/// The paper's double DRQN: 1 map per step, unroll 3, LSTM 512, FC 512-512, dueling, 28 actions.
NetworkConfig drqnConfig();
/// DQN with `frames` maps stacked as channels and no LSTM (3: the prior work; 1: "− LSTM").
NetworkConfig dqnConfig(int frames);
/// 3-frame PPO actor-critic: the DQN trunk, policy logits over 28 actions and a value head.
NetworkConfig ppoConfig(int frames = 3);

/// Every intermediate tensor of one forward/backward pass. Reused across calls: once sized for
/// a batch, further passes at that batch size do not allocate.
template <typename S>
struct Workspace {
  int batch = 0;  ///< B
  int steps = 0;  ///< T
  /// Input maps (C·H·W, T·B), values in [0, 1] (uint8 / 255), layout as in Matrix, column t·B + b.
  Matrix<S> maps;
  /// Input state vectors (state_dim, T·B), column t·B + b.
  Matrix<S> states;
  std::vector<Matrix<S>> conv;  ///< each conv layer's activated output (C·H·W, T·B)
  Matrix<S> state_feat;         ///< (C_last, T·B)
  Matrix<S> fused;              ///< (C_last·H_last·W_last, T·B)
  LstmCache<S> lstm;
  Matrix<S> features;           ///< (F, B) input of the fc stack (last LSTM output or fused)
  std::vector<Matrix<S>> fc;    ///< each fc layer's activated output (width, B)
  Matrix<S> value;              ///< (1, B) state value (dueling V or critic)
  Matrix<S> adv;                ///< (A, B) dueling advantages
  Matrix<S> out;                ///< (A, B) Q-values or policy logits
  // backward buffers
  Matrix<S> d_value, d_adv, d_a, d_b, d_lstm_h, d_fused, d_state;
  std::vector<Matrix<S>> d_conv;
  Scratch<S> scratch;
  const Matrix<S>* in_maps = nullptr;    ///< inputs of the last forward (see Network::forward)
  const Matrix<S>* in_states = nullptr;
  /// Resizes the inputs for B samples of T steps (no allocation when the size is unchanged).
  void resizeInput(int channels_hw, int state_dim, int steps_, int batch_);
};

/// State of the incremental batch-1 evaluation of window mode (Network::windowStep).
template <typename S>
struct WindowState {
  Matrix<S> h, c;          ///< (H, T−1): column k−1 = LSTM state after k steps from zero, ending at the last committed frame
  Matrix<S> h_new, c_new;  ///< same, ending at the frame of the last windowStep
  int valid = 0;           ///< columns of h/c that are valid
  int pending = 0;         ///< k-step states computed by the last windowStep
  Matrix<S> gx, rec, hh, cc, z;  ///< scratch
  Workspace<S> ws;               ///< batch-1 single-step workspace
  /// Makes the last windowStep's states the committed ones.
  void commit() {
    const Eigen::Index keep = std::min<Eigen::Index>(pending, h.cols());
    h.leftCols(keep) = h_new.leftCols(keep);
    c.leftCols(keep) = c_new.leftCols(keep);
    valid = static_cast<int>(keep);
  }
};

/// A network built from a NetworkConfig. Parameter names: conv<i>.weight/bias, state.weight/bias,
/// lstm.wx/wh/bias, fc<i>.weight/bias, then value.*, advantage.* (dueling), q.* (plain Q) or
/// policy.*, value.* (actor-critic). Copyable (the target network is a copy).
template <typename S>
class Network {
 public:
  /// Builds and initialises (He for conv/fc/state, orthogonal for the LSTM, Glorot for heads)
  /// from `seed`. Throws ConfigError for an inconsistent config.
  Network(const NetworkConfig& config, std::uint64_t seed);

  const NetworkConfig& config() const { return config_; }
  Shape inputShape() const { return convs_.front().inputShape(); }
  /// Output shape of each layer, for logs: "conv0 32x14x14", ….
  std::string summary() const;

  std::vector<Parameter<S>*> parameters();
  std::vector<const Parameter<S>*> parameters() const;
  /// Total number of trainable scalars.
  std::size_t parameterCount() const;
  void zeroGrad();
  /// Copies parameter values from a network of the same architecture (any scalar type).
  template <typename U>
  void copyParametersFrom(const Network<U>& other);
  /// this ← (1 − tau)·this + tau·other (Polyak averaging), same architecture.
  void blendFrom(const Network<S>& other, S tau);

  /// Forward pass over ws.maps / ws.states holding `batch` samples of T = maps.cols() / batch
  /// steps (T = config().unroll for training windows; any T ≥ 1 with an LSTM, 1 without).
  /// h0, c0 (lstm_hidden, batch): initial LSTM state, or null for zeros. Results in ws.out
  /// (and ws.value for dueling / actor-critic). Throws ShapeError when the inputs' shapes differ.
  void forward(Workspace<S>& ws, int batch, const Matrix<S>* h0 = nullptr, const Matrix<S>* c0 = nullptr) const {
    forward(ws.maps, ws.states, batch, ws, h0, c0);
  }
  /// Same on inputs held elsewhere (maps (C·H·W, T·B), states (state_dim, T·B)), e.g. one input
  /// evaluated by two networks. The inputs must outlive the matching backward() call.
  void forward(const Matrix<S>& maps, const Matrix<S>& states, int batch, Workspace<S>& ws,
               const Matrix<S>* h0 = nullptr, const Matrix<S>* c0 = nullptr) const;
  /// Backward pass of the last forward on `ws`: d_out (A, B) is the loss gradient w.r.t. ws.out,
  /// d_value (1, B) w.r.t. the critic value (actor-critic only, may be null). Accumulates into the
  /// parameters' gradients; writes the gradient w.r.t. the initial LSTM state if dh0/dc0 given.
  void backward(Workspace<S>& ws, const Matrix<S>& d_out, const Matrix<S>* d_value = nullptr,
                Matrix<S>* dh0 = nullptr, Matrix<S>* dc0 = nullptr);
  /// Incremental window mode at batch 1 (LSTM networks): the output for the window of T steps
  /// ending at a new step — ws.maps/ws.states of `st.ws` hold that one step's input — equals
  /// forward() over the whole window with a zero initial state, but reuses the k-step states
  /// kept from the previous step: one pass over the input weights for the new step and one over
  /// the recurrent weights for all T−1 carried states. Result in st.ws.out (and st.ws.value).
  /// commit: make the new step the last committed one (st.valid grows up to T−1).
  void windowStep(WindowState<S>& st, bool commit) const;

  /// Final LSTM state (lstm_hidden, B) of the last forward on ws (throws if there is no LSTM).
  void finalState(const Workspace<S>& ws, Matrix<S>& h, Matrix<S>& c) const;

  /// Floating-point operations (2 per multiply-add) of a forward pass at `batch`, from the layer
  /// shapes; with_initial_state counts the recurrent product of the first LSTM step.
  double forwardFlops(int batch, bool with_initial_state = false) const;
  /// Floating-point operations of the matching backward pass (weight and input gradients,
  /// except the input gradient of the first convolution, which is not computed).
  double backwardFlops(int batch) const;

 private:
  template <typename U>
  friend class Network;
  NetworkConfig config_;
  std::vector<Conv2d<S>> convs_;
  Linear<S> state_;
  Lstm<S> lstm_;
  std::vector<Linear<S>> fc_;
  Linear<S> head_a_;  ///< advantage / q / policy
  Linear<S> head_v_;  ///< value (dueling or critic); unused for a plain Q head
  bool hasValueHead() const { return config_.kind == NetworkKind::ActorCritic || config_.dueling; }
};

/// Writes one sample's maps into column `col` of `maps` (C·H·W rows, layout as in Matrix):
/// frames[k] points at the k-th channel's H·W uint8 image, row-major (row r = y, column c = x);
/// the value stored is pixel / 255.
template <typename S>
void encodeMaps(const std::uint8_t* const* frames, int channels, int height, int width,
                Matrix<S>& maps, Eigen::Index col);

}  // namespace drqn::rl

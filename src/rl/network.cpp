/// @file network.cpp  Network construction and the forward/backward passes.
#include "drqn/rl/network.hpp"

#include "parallel.hpp"

#include <cassert>
#include <cmath>
#include <map>
#include <sstream>

namespace drqn::rl {

template <typename S>
void Workspace<S>::resizeInput(int channels_hw, int state_dim, int steps_, int batch_) {
  steps = steps_;
  batch = batch_;
  maps.resize(channels_hw, static_cast<Eigen::Index>(steps_) * batch_);
  states.resize(state_dim, static_cast<Eigen::Index>(steps_) * batch_);
}

// ---- Network ----------------------------------------------------------------------------------

template <typename S>
Network<S>::Network(const NetworkConfig& config, std::uint64_t seed) : config_(config) {
  config_.validate();
  Rng rng(seed);
  Shape s{config_.frames_per_step, config_.map_height, config_.map_width};
  for (std::size_t i = 0; i < config_.convs.size(); ++i) {
    const ConvSpec& c = config_.convs[i];
    convs_.emplace_back("conv" + std::to_string(i), s, c.channels, c.kernel, c.stride);
    s = convs_.back().outputShape();
    initialize(Init::He, convs_.back().weight().value, rng);
  }
  const int fused = s.size();
  if (config_.state_dim > 0) {
    state_ = Linear<S>("state", config_.state_dim, s.channels);
    initialize(Init::He, state_.weight().value, rng);
  }
  int width = fused;
  if (config_.lstm_hidden > 0) {
    const int H = config_.lstm_hidden;
    lstm_ = Lstm<S>("lstm", fused, H);
    // orthogonal per gate block (H × I for the input weights, H × H for the recurrent ones)
    for (int g = 0; g < 4; ++g) {
      Matrix<S> wx(H, fused), wh(H, H);
      initialize(Init::Orthogonal, wx, rng);
      initialize(Init::Orthogonal, wh, rng);
      lstm_.wx().value.middleRows(g * H, H) = wx;
      lstm_.wh().value.middleRows(g * H, H) = wh;
    }
    lstm_.bias().value.middleRows(H, H).setConstant(static_cast<S>(config_.forget_bias));
    width = H;
  }
  for (std::size_t i = 0; i < config_.fc.size(); ++i) {
    fc_.emplace_back("fc" + std::to_string(i), width, config_.fc[i]);
    initialize(Init::He, fc_.back().weight().value, rng);
    width = config_.fc[i];
  }
  const int A = config_.num_actions;
  if (config_.kind == NetworkKind::ActorCritic) {
    head_a_ = Linear<S>("policy", width, A);
    initialize(Init::Glorot, head_a_.weight().value, rng, 0.01);
    head_v_ = Linear<S>("value", width, 1);
    initialize(Init::Glorot, head_v_.weight().value, rng);
  } else if (config_.dueling) {
    head_v_ = Linear<S>("value", width, 1);
    initialize(Init::Glorot, head_v_.weight().value, rng);
    head_a_ = Linear<S>("advantage", width, A);
    initialize(Init::Glorot, head_a_.weight().value, rng);
  } else {
    head_a_ = Linear<S>("q", width, A);
    initialize(Init::Glorot, head_a_.weight().value, rng);
  }
}

template <typename S>
std::string Network<S>::summary() const {
  std::ostringstream o;
  o << "input " << inputShape().str() << " x " << config_.unroll << " steps\n";
  for (std::size_t i = 0; i < convs_.size(); ++i) o << "conv" << i << " " << convs_[i].outputShape().str() << "\n";
  if (config_.state_dim > 0) o << "state " << config_.state_dim << " -> " << state_.outputSize() << " (tiled, added)\n";
  if (config_.lstm_hidden > 0) o << "lstm " << lstm_.inputSize() << " -> " << lstm_.hiddenSize() << "\n";
  for (std::size_t i = 0; i < fc_.size(); ++i) o << "fc" << i << " " << fc_[i].outputSize() << "\n";
  o << (config_.kind == NetworkKind::ActorCritic ? "policy " : (config_.dueling ? "dueling " : "q "))
    << config_.num_actions << "\n";
  return o.str();
}

template <typename S>
std::vector<Parameter<S>*> Network<S>::parameters() {
  std::vector<Parameter<S>*> p;
  for (auto& c : convs_) {
    p.push_back(&c.weight());
    p.push_back(&c.bias());
  }
  if (config_.state_dim > 0) {
    p.push_back(&state_.weight());
    p.push_back(&state_.bias());
  }
  if (config_.lstm_hidden > 0) {
    p.push_back(&lstm_.wx());
    p.push_back(&lstm_.wh());
    p.push_back(&lstm_.bias());
  }
  for (auto& f : fc_) {
    p.push_back(&f.weight());
    p.push_back(&f.bias());
  }
  if (config_.kind == NetworkKind::QNetwork && config_.dueling) {
    p.push_back(&head_v_.weight());
    p.push_back(&head_v_.bias());
  }
  p.push_back(&head_a_.weight());
  p.push_back(&head_a_.bias());
  if (config_.kind == NetworkKind::ActorCritic) {
    p.push_back(&head_v_.weight());
    p.push_back(&head_v_.bias());
  }
  return p;
}

template <typename S>
std::vector<const Parameter<S>*> Network<S>::parameters() const {
  auto p = const_cast<Network<S>*>(this)->parameters();
  return {p.begin(), p.end()};
}

template <typename S>
std::size_t Network<S>::parameterCount() const {
  std::size_t n = 0;
  for (const auto* p : parameters()) n += static_cast<std::size_t>(p->value.size());
  return n;
}

template <typename S>
void Network<S>::zeroGrad() {
  for (auto* p : parameters()) p->zeroGrad();
}

template <typename S>
template <typename U>
void Network<S>::copyParametersFrom(const Network<U>& other) {
  if (!(config_ == other.config()))
    throw ConfigError("copyParametersFrom: architectures differ");
  auto dst = parameters();
  auto src = other.parameters();
  for (std::size_t i = 0; i < dst.size(); ++i) dst[i]->value = src[i]->value.template cast<S>();
}

template <typename S>
void Network<S>::blendFrom(const Network<S>& other, S tau) {
  if (!(config_ == other.config_)) throw ConfigError("blendFrom: architectures differ");
  auto dst = parameters();
  auto src = other.parameters();
  for (std::size_t i = 0; i < dst.size(); ++i)
    dst[i]->value = (S(1) - tau) * dst[i]->value + tau * src[i]->value;
}

template <typename S>
void Network<S>::forward(const Matrix<S>& maps, const Matrix<S>& states, int batch, Workspace<S>& ws,
                         const Matrix<S>* h0, const Matrix<S>* c0) const {
  if (batch < 1) throw ShapeError("Network::forward: batch must be >= 1");
  // T comes from the input (unroll for training windows; 1 when acting step by step with a
  // carried state, or the burn-in length); a network without LSTM takes exactly one step.
  const int T = static_cast<int>(maps.cols() / batch);
  if (T < 1 || (config_.lstm_hidden == 0 && T != 1))
    throw ShapeError("Network::forward: " + std::to_string(maps.cols()) + " input columns for batch " +
                     std::to_string(batch) + (config_.lstm_hidden == 0 ? " (one step expected without LSTM)" : ""));
  const Eigen::Index cols = static_cast<Eigen::Index>(T) * batch;
  if (maps.rows() != inputShape().size() || maps.cols() != cols)
    throw ShapeError("Network::forward: maps are (" + std::to_string(maps.rows()) + ", " +
                     std::to_string(maps.cols()) + "), expected (" + std::to_string(inputShape().size()) +
                     ", " + std::to_string(cols) + ") for input " + inputShape().str() + ", " +
                     std::to_string(T) + " steps, batch " + std::to_string(batch));
  if (config_.state_dim > 0 && (states.rows() != config_.state_dim || states.cols() != cols))
    throw ShapeError("Network::forward: states are (" + std::to_string(states.rows()) + ", " +
                     std::to_string(states.cols()) + "), expected (" + std::to_string(config_.state_dim) +
                     ", " + std::to_string(cols) + ")");
  ws.batch = batch;
  ws.steps = T;
  ws.in_maps = &maps;
  ws.in_states = &states;
  const S slope = static_cast<S>(config_.leaky_slope);
  ws.conv.resize(convs_.size());
  for (std::size_t i = 0; i < convs_.size(); ++i) {
    const Matrix<S>& in = i == 0 ? maps : ws.conv[i - 1];
    convs_[i].forward(in, ws.conv[i], ws.scratch);
    activate<S>(config_.activation, slope, ws.conv[i]);
  }
  if (config_.state_dim > 0) {
    state_.forward(states, ws.state_feat);
    activate<S>(config_.activation, slope, ws.state_feat);
    TileAdd<S>::forward(ws.conv.back(), ws.state_feat, ws.fused);
  } else {
    ws.fused = ws.conv.back();
  }
  if (config_.lstm_hidden > 0) {
    lstm_.forward(ws.fused, batch, h0, c0, ws.lstm);
    ws.features = ws.lstm.h.rightCols(batch);
  } else {
    if (h0 || c0) throw ShapeError("Network::forward: initial state given to a network without LSTM");
    ws.features = ws.fused;
  }
  ws.fc.resize(fc_.size());
  for (std::size_t i = 0; i < fc_.size(); ++i) {
    fc_[i].forward(i == 0 ? ws.features : ws.fc[i - 1], ws.fc[i]);
    activate<S>(config_.activation, slope, ws.fc[i]);
  }
  const Matrix<S>& top = fc_.empty() ? ws.features : ws.fc.back();
  if (config_.kind == NetworkKind::ActorCritic) {
    head_a_.forward(top, ws.out);
    head_v_.forward(top, ws.value);
  } else if (config_.dueling) {
    head_v_.forward(top, ws.value);
    head_a_.forward(top, ws.adv);
    Dueling<S>::forward(ws.value, ws.adv, ws.out);
  } else {
    head_a_.forward(top, ws.out);
  }
}

template <typename S>
void Network<S>::backward(Workspace<S>& ws, const Matrix<S>& d_out, const Matrix<S>* d_value,
                          Matrix<S>* dh0, Matrix<S>* dc0) {
  const int B = ws.batch, T = ws.steps;
  if (d_out.rows() != config_.num_actions || d_out.cols() != B)
    throw ShapeError("Network::backward: output gradient is (" + std::to_string(d_out.rows()) + ", " +
                     std::to_string(d_out.cols()) + "), expected (" + std::to_string(config_.num_actions) +
                     ", " + std::to_string(B) + ")");
  if (!ws.in_maps) throw ShapeError("Network::backward: no forward pass on this workspace");
  const S slope = static_cast<S>(config_.leaky_slope);
  const Matrix<S>& top = fc_.empty() ? ws.features : ws.fc.back();
  Matrix<S>* d_top = &ws.d_a;
  Matrix<S>* other = &ws.d_b;
  if (config_.kind == NetworkKind::ActorCritic) {
    head_a_.backward(top, d_out, d_top);
    if (d_value) {
      head_v_.backward(top, *d_value, other);
      *d_top += *other;
    }
  } else if (config_.dueling) {
    Dueling<S>::backward(d_out, ws.d_value, ws.d_adv);
    head_a_.backward(top, ws.d_adv, d_top);
    head_v_.backward(top, ws.d_value, other);
    *d_top += *other;
  } else {
    head_a_.backward(top, d_out, d_top);
  }
  for (std::size_t i = fc_.size(); i-- > 0;) {
    activationBackward<S>(config_.activation, slope, ws.fc[i], *d_top);
    fc_[i].backward(i == 0 ? ws.features : ws.fc[i - 1], *d_top, other);
    std::swap(d_top, other);
  }
  // d_top: gradient w.r.t. features (F, B)
  if (config_.lstm_hidden > 0) {
    const Eigen::Index H = config_.lstm_hidden;
    ws.d_lstm_h.setZero(H, static_cast<Eigen::Index>(T) * B);
    ws.d_lstm_h.rightCols(B) = *d_top;
    lstm_.backward(ws.fused, ws.d_lstm_h, nullptr, nullptr, ws.lstm, &ws.d_fused, dh0, dc0);
  } else {
    ws.d_fused = *d_top;
  }
  if (config_.state_dim > 0) {
    TileAdd<S>::backward(ws.d_fused, convs_.back().outputShape().channels, ws.d_state);
    activationBackward<S>(config_.activation, slope, ws.state_feat, ws.d_state);
    state_.backward(*ws.in_states, ws.d_state, nullptr);
  }
  ws.d_conv.resize(convs_.size());
  Matrix<S>* d = &ws.d_fused;
  for (std::size_t i = convs_.size(); i-- > 0;) {
    activationBackward<S>(config_.activation, slope, ws.conv[i], *d);
    Matrix<S>* din = i == 0 ? nullptr : &ws.d_conv[i - 1];
    convs_[i].backward(i == 0 ? *ws.in_maps : ws.conv[i - 1], *d, din, ws.scratch);
    d = din;
  }
}

template <typename S>
void Network<S>::windowStep(WindowState<S>& st, bool commit) const {
  if (config_.lstm_hidden == 0) throw ConfigError("windowStep: the network has no LSTM");
  const Eigen::Index H = config_.lstm_hidden, K = config_.unroll - 1;
  Workspace<S>& ws = st.ws;
  const S slope = static_cast<S>(config_.leaky_slope);
  if (st.h.rows() != H || st.h.cols() != K) {
    st.h.setZero(H, K);
    st.c.setZero(H, K);
    st.valid = 0;
  }
  st.h_new.resize(H, K);
  st.c_new.resize(H, K);
  // trunk on the new step
  ws.conv.resize(convs_.size());
  for (std::size_t i = 0; i < convs_.size(); ++i) {
    convs_[i].forward(i == 0 ? ws.maps : ws.conv[i - 1], ws.conv[i], ws.scratch);
    activate<S>(config_.activation, slope, ws.conv[i]);
  }
  if (config_.state_dim > 0) {
    state_.forward(ws.states, ws.state_feat);
    activate<S>(config_.activation, slope, ws.state_feat);
    TileAdd<S>::forward(ws.conv.back(), ws.state_feat, ws.fused);
  } else {
    ws.fused = ws.conv.back();
  }
  // gates of the new step: x part once, recurrent part for every carried k-step state at once
  st.gx.resize(4 * H, 1);
  detail::gemm(st.gx, lstm_.wx().value, ws.fused);
  st.gx += lstm_.bias().value;
  const int carried = std::min<int>(st.valid, static_cast<int>(K));
  if (carried > 0) {
    st.rec.resize(4 * H, carried);
    detail::gemm(st.rec, lstm_.wh().value, st.h.leftCols(carried));
  }
  // one LSTM cell step: gates z (4H) and previous cell state (null: zero) → h, c
  auto cell = [&](const S* cprev, S* hout, S* cout) {
    auto zi = st.z.topRows(H).array(), zf = st.z.middleRows(H, H).array();
    auto zg = st.z.middleRows(2 * H, H).array(), zo = st.z.bottomRows(H).array();
    zi = ((-zi).exp() + S(1)).inverse();
    zf = ((-zf).exp() + S(1)).inverse();
    zg = zg.tanh();
    zo = ((-zo).exp() + S(1)).inverse();
    Eigen::Map<Vector<S>> c(cout, H), h(hout, H);
    if (cprev)
      c = (zf * Eigen::Map<const Vector<S>>(cprev, H).array() + zi * zg).matrix();
    else
      c = (zi * zg).matrix();
    h = (zo * c.array().tanh()).matrix();
  };
  // k-step states ending at the new step: s_1 from zero, s_{k+1} from the carried s_k
  st.hh.resize(H, 1);
  st.cc.resize(H, 1);
  const int steps = carried + 1;
  for (int k = 1; k <= steps; ++k) {
    if (k == 1)
      st.z = st.gx;
    else
      st.z = st.gx + st.rec.col(k - 2);
    S* hout = k <= K ? st.h_new.col(k - 1).data() : st.hh.data();
    S* cout = k <= K ? st.c_new.col(k - 1).data() : st.cc.data();
    cell(k == 1 ? nullptr : st.c.col(k - 2).data(), hout, cout);
  }
  st.pending = steps;
  // the window output is the T-step state (or, before T−1 steps are carried, the longest one)
  if (steps == K + 1)
    ws.features = st.hh;
  else
    ws.features = st.h_new.col(steps - 1);
  ws.fc.resize(fc_.size());
  for (std::size_t i = 0; i < fc_.size(); ++i) {
    fc_[i].forward(i == 0 ? ws.features : ws.fc[i - 1], ws.fc[i]);
    activate<S>(config_.activation, slope, ws.fc[i]);
  }
  const Matrix<S>& top = fc_.empty() ? ws.features : ws.fc.back();
  if (config_.kind == NetworkKind::ActorCritic) {
    head_a_.forward(top, ws.out);
    head_v_.forward(top, ws.value);
  } else if (config_.dueling) {
    head_v_.forward(top, ws.value);
    head_a_.forward(top, ws.adv);
    Dueling<S>::forward(ws.value, ws.adv, ws.out);
  } else {
    head_a_.forward(top, ws.out);
  }
  if (commit) st.commit();
}

template <typename S>
void Network<S>::finalState(const Workspace<S>& ws, Matrix<S>& h, Matrix<S>& c) const {
  if (config_.lstm_hidden == 0) throw ConfigError("finalState: the network has no LSTM");
  h = ws.lstm.h.rightCols(ws.batch);
  c = ws.lstm.c.rightCols(ws.batch);
}

template <typename S>
double Network<S>::forwardFlops(int batch, bool with_initial_state) const {
  const double n = static_cast<double>(config_.unroll) * batch;
  double f = 0;
  for (const auto& c : convs_) f += c.forwardFlops(n);
  if (config_.state_dim > 0) f += state_.forwardFlops(n);
  if (config_.lstm_hidden > 0) {
    const double H = config_.lstm_hidden;
    f += 2.0 * n * lstm_.wx().value.size();
    f += 2.0 * (config_.unroll - (with_initial_state ? 0 : 1)) * batch * 4.0 * H * H;
  }
  for (const auto& l : fc_) f += l.forwardFlops(batch);
  f += head_a_.forwardFlops(batch);
  if (hasValueHead()) f += head_v_.forwardFlops(batch);
  return f;
}

template <typename S>
double Network<S>::backwardFlops(int batch) const {
  // weight gradient + input gradient per layer, each as costly as the forward product; the
  // first convolution computes no input gradient. (Zero initial LSTM state assumed.)
  const double n = static_cast<double>(config_.unroll) * batch;
  return 2.0 * forwardFlops(batch) - convs_.front().forwardFlops(n);
}

template <typename S>
void encodeMaps(const std::uint8_t* const* frames, int channels, int height, int width, Matrix<S>& maps,
                Eigen::Index col) {
  assert(maps.rows() == static_cast<Eigen::Index>(channels) * height * width);
  S* dst = maps.col(col).data();
  const S scale = S(1) / S(255);
  const std::size_t hw = static_cast<std::size_t>(height) * width;
  if (channels == 1) {
    const std::uint8_t* f = frames[0];
    for (std::size_t p = 0; p < hw; ++p) dst[p] = static_cast<S>(f[p]) * scale;
    return;
  }
  for (std::size_t p = 0; p < hw; ++p)
    for (int k = 0; k < channels; ++k) dst[p * channels + k] = static_cast<S>(frames[k][p]) * scale;
}

template struct Workspace<float>;
template struct WindowState<float>;
template struct WindowState<double>;
template struct Workspace<double>;
template class Network<float>;
template class Network<double>;
template void Network<float>::copyParametersFrom<float>(const Network<float>&);
template void Network<float>::copyParametersFrom<double>(const Network<double>&);
template void Network<double>::copyParametersFrom<float>(const Network<float>&);
template void Network<double>::copyParametersFrom<double>(const Network<double>&);
template void encodeMaps<float>(const std::uint8_t* const*, int, int, int, Matrix<float>&, Eigen::Index);
template void encodeMaps<double>(const std::uint8_t* const*, int, int, int, Matrix<double>&, Eigen::Index);

}  // namespace drqn::rl

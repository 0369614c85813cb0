/// @file Batch-1 action selection.
#include "drqn/rl/policy.hpp"

#include "parallel.hpp"

namespace drqn::rl {

ActionSelector::ActionSelector(const NetworkConfig& config, bool carry_state)
    : cfg_(config), carry_(carry_state),
      hist_(config.historyFrames(), config.map_height, config.map_width, config.state_dim) {
  config.validate();
  if (carry_ && config.lstm_hidden == 0) throw ConfigError("ActionSelector: carry mode needs an LSTM network");
  const int steps = carry_ ? 1 : config.unroll;
  ws_.resizeInput(config.frames_per_step * config.map_height * config.map_width, config.state_dim, steps, 1);
  incremental_ = !carry_ && config.lstm_hidden > 0 && config.unroll > 1;
  if (incremental_)
    wst_.ws.resizeInput(config.frames_per_step * config.map_height * config.map_width, config.state_dim, 1, 1);
  if (config.lstm_hidden > 0) {
    h_.setZero(config.lstm_hidden, 1);
    c_.setZero(config.lstm_hidden, 1);
    h_next_ = h_;
    c_next_ = c_;
  }
}

void ActionSelector::fillStep(int first_frame) {
  fillSample<float>(
      cfg_, 1, 1, 0, [&](int j) { return hist_.map(first_frame + j); },
      [&](int j) { return hist_.state(first_frame + j); }, wst_.ws);
}

void ActionSelector::prime(const Network<float>& net) {
  // k-step states ending at the frame before the newest: step through window steps 0 … T−2
  wst_.valid = 0;
  for (int s = 0; s + 1 < cfg_.unroll; ++s) {
    fillStep(s);
    net.windowStep(wst_, true);
  }
  primed_ = true;
}

void ActionSelector::reset(const Frame& first) {
  primed_ = false;
  hist_.reset(first);
  h_.setZero();
  c_.setZero();
  evaluated_ = false;
}

void ActionSelector::push(const Frame& next, const Network<float>& net) {
  checkFrame(next, cfg_.map_height, cfg_.map_width, cfg_.state_dim);
  if (carry_) {
    if (!evaluated_) evaluate(net);
    h_ = h_next_;
    c_ = c_next_;
  }
  if (incremental_ && primed_) {
    if (!evaluated_) evaluate(net);
    wst_.commit();
  }
  hist_.push(next);
  evaluated_ = false;
}

void ActionSelector::setCarriedState(const Matrix<float>& h, const Matrix<float>& c) {
  if (!carry_) throw ConfigError("ActionSelector::setCarriedState: not in carry mode");
  if (h.rows() != h_.rows() || h.cols() != 1 || c.rows() != c_.rows() || c.cols() != 1)
    throw ShapeError("ActionSelector::setCarriedState: expected (" + std::to_string(h_.rows()) + ", 1) states");
  h_ = h;
  c_ = c;
  evaluated_ = false;
}

const Matrix<float>& ActionSelector::evaluate(const Network<float>& net) {
  const detail::SequentialScope sequential;
  if (incremental_) {
    if (!primed_) prime(net);
    fillStep(cfg_.unroll - 1);
    net.windowStep(wst_, false);
    evaluated_ = true;
    return wst_.ws.out;
  }
  const int steps = carry_ ? 1 : cfg_.unroll;
  const int offset = hist_.frames() - (steps + cfg_.frames_per_step - 1);  // carry: newest C frames
  fillSample<float>(
      cfg_, steps, 1, 0, [&](int j) { return hist_.map(offset + j); }, [&](int j) { return hist_.state(offset + j); },
      ws_);
  if (carry_) {
    net.forward(ws_, 1, &h_, &c_);
    h_next_ = ws_.lstm.h.rightCols(1);
    c_next_ = ws_.lstm.c.rightCols(1);
  } else {
    net.forward(ws_, 1);
  }
  evaluated_ = true;
  return ws_.out;
}

int ActionSelector::greedy(const Network<float>& net) {
  const Matrix<float>& q = evaluate(net);
  Eigen::Index best = 0;
  for (Eigen::Index a = 1; a < q.rows(); ++a)
    if (q(a, 0) > q(best, 0)) best = a;
  return static_cast<int>(best);
}

QPolicy::QPolicy(Network<float> net, bool carry_state) : net_(std::move(net)), sel_(net_.config(), carry_state) {}

int QPolicy::act(const Frame& f) {
  if (!started_) {
    sel_.reset(f);
    started_ = true;
  } else {
    sel_.push(f, net_);
  }
  const int a = sel_.greedy(net_);
  q_ = sel_.output();
  return a;
}

}  // namespace drqn::rl

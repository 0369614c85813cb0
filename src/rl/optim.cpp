/// @file Adam, RMSProp, clipping, losses.
#include "drqn/rl/optim.hpp"

#include <cmath>

namespace drqn::rl {

Optimizer::Optimizer(const OptimizerConfig& config) : config_(config) {
  if (!(config.learning_rate > 0)) throw ConfigError("Optimizer: learning_rate must be > 0");
  if (!(config.beta1 >= 0 && config.beta1 < 1 && config.beta2 >= 0 && config.beta2 < 1))
    throw ConfigError("Optimizer: betas must be in [0, 1)");
  if (!(config.rms_decay >= 0 && config.rms_decay < 1)) throw ConfigError("Optimizer: rms_decay must be in [0, 1)");
  if (!(config.epsilon > 0)) throw ConfigError("Optimizer: epsilon must be > 0");
}

void Optimizer::setLearningRate(double learning_rate) {
  if (!(learning_rate > 0 && std::isfinite(learning_rate)))
    throw ConfigError("Optimizer: learning_rate must be finite and > 0, got " + std::to_string(learning_rate));
  config_.learning_rate = learning_rate;
}

void Optimizer::step(const std::vector<Parameter<float>*>& params) {
  if (m_.empty()) {
    for (const auto* p : params) {
      m_.push_back(Matrix<float>::Zero(p->value.rows(), p->value.cols()));
      v_.push_back(Matrix<float>::Zero(p->value.rows(), p->value.cols()));
    }
  }
  if (m_.size() != params.size()) throw ConfigError("Optimizer::step: parameter list changed");
  ++t_;
  const float lr = static_cast<float>(config_.learning_rate);
  const float eps = static_cast<float>(config_.epsilon);
  if (config_.kind == OptimizerKind::Adam) {
    const float b1 = static_cast<float>(config_.beta1), b2 = static_cast<float>(config_.beta2);
    const double c1 = 1.0 - std::pow(config_.beta1, static_cast<double>(t_));
    const double c2 = 1.0 - std::pow(config_.beta2, static_cast<double>(t_));
    const float alpha = static_cast<float>(config_.learning_rate * std::sqrt(c2) / c1);
    const float eps_hat = static_cast<float>(config_.epsilon * std::sqrt(c2));
    for (std::size_t i = 0; i < params.size(); ++i) {
      auto& g = params[i]->grad;
      m_[i] = b1 * m_[i] + (1 - b1) * g;
      v_[i] = b2 * v_[i] + (1 - b2) * g.cwiseProduct(g);
      // θ −= lr·m̂/(sqrt(v̂)+ε), written with the bias corrections folded into α and ε̂
      params[i]->value.array() -= alpha * m_[i].array() / (v_[i].array().sqrt() + eps_hat);
    }
  } else {
    const float d = static_cast<float>(config_.rms_decay);
    for (std::size_t i = 0; i < params.size(); ++i) {
      auto& g = params[i]->grad;
      v_[i] = d * v_[i] + (1 - d) * g.cwiseProduct(g);
      params[i]->value.array() -= lr * g.array() / (v_[i].array() + eps).sqrt();
    }
  }
}

std::vector<Optimizer::NamedTensor> Optimizer::state(const std::vector<Parameter<float>*>& params) const {
  std::vector<NamedTensor> out;
  const std::string kind = config_.kind == OptimizerKind::Adam ? "adam" : "rmsprop";
  for (std::size_t i = 0; i < m_.size() && i < params.size(); ++i) {
    if (config_.kind == OptimizerKind::Adam) out.push_back({kind + ".m." + params[i]->name, m_[i]});
    out.push_back({kind + ".v." + params[i]->name, v_[i]});
  }
  return out;
}

void Optimizer::setState(const std::vector<Parameter<float>*>& params, const std::vector<NamedTensor>& tensors,
                         std::int64_t steps) {
  t_ = steps;
  m_.clear();
  v_.clear();
  if (steps == 0) return;
  const std::string kind = config_.kind == OptimizerKind::Adam ? "adam" : "rmsprop";
  auto find = [&](const std::string& name, const Parameter<float>& p) {
    for (const auto& t : tensors)
      if (t.name == name) {
        if (t.value.rows() != p.value.rows() || t.value.cols() != p.value.cols())
          throw FormatError("optimizer state '" + name + "' has shape " + std::to_string(t.value.rows()) + "x" +
                            std::to_string(t.value.cols()) + ", parameter is " + std::to_string(p.value.rows()) +
                            "x" + std::to_string(p.value.cols()));
        return t.value;
      }
    throw FormatError("optimizer state '" + name + "' missing from checkpoint");
  };
  for (const auto* p : params) {
    m_.push_back(config_.kind == OptimizerKind::Adam ? find(kind + ".m." + p->name, *p)
                                                     : Matrix<float>::Zero(p->value.rows(), p->value.cols()));
    v_.push_back(find(kind + ".v." + p->name, *p));
  }
}

double gradNorm(const std::vector<Parameter<float>*>& params) {
  double s = 0;
  for (const auto* p : params) s += p->grad.cast<double>().squaredNorm();
  return std::sqrt(s);
}

double clipGradNorm(const std::vector<Parameter<float>*>& params, double max_norm) {
  if (!(max_norm > 0)) throw ConfigError("clipGradNorm: max_norm must be > 0");
  const double n = gradNorm(params);
  if (n > max_norm) {
    const float scale = static_cast<float>(max_norm / n);
    for (auto* p : params) p->grad *= scale;
  }
  return n;
}

template <typename S>
S huberLoss(const Eigen::Ref<const Vector<S>>& pred, const Eigen::Ref<const Vector<S>>& target, S delta,
            Vector<S>& grad) {
  const Eigen::Index n = pred.size();
  grad.resize(n);
  S loss = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const S e = pred(i) - target(i);
    const S a = std::abs(e);
    if (a <= delta) {
      loss += S(0.5) * e * e;
      grad(i) = e / S(n);
    } else {
      loss += delta * (a - S(0.5) * delta);
      grad(i) = (e > 0 ? delta : -delta) / S(n);
    }
  }
  return loss / S(n);
}

template <typename S>
S mseLoss(const Eigen::Ref<const Vector<S>>& pred, const Eigen::Ref<const Vector<S>>& target, Vector<S>& grad) {
  const Eigen::Index n = pred.size();
  grad = (pred - target) / S(n);
  return S(0.5) * (pred - target).squaredNorm() / S(n);
}

template float huberLoss<float>(const Eigen::Ref<const Vector<float>>&, const Eigen::Ref<const Vector<float>>&,
                                float, Vector<float>&);
template double huberLoss<double>(const Eigen::Ref<const Vector<double>>&, const Eigen::Ref<const Vector<double>>&,
                                  double, Vector<double>&);
template float mseLoss<float>(const Eigen::Ref<const Vector<float>>&, const Eigen::Ref<const Vector<float>>&,
                              Vector<float>&);
template double mseLoss<double>(const Eigen::Ref<const Vector<double>>&, const Eigen::Ref<const Vector<double>>&,
                                Vector<double>&);

}  // namespace drqn::rl

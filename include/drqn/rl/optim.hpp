/// @file Optimisers (Adam, RMSProp), gradient-norm clipping and the Huber / MSE losses.
#pragma once

#include "drqn/rl/tensor.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace drqn::rl {

enum class OptimizerKind { Adam, RmsProp };

/// Hyper-parameters. Defaults: Adam as in the paper (lr 1e-3, β 0.9 / 0.999, ε 1e-8); for
/// RMSProp, TensorFlow 1's defaults that the authors' code used (decay 0.9, no momentum, ε 1e-10).
struct OptimizerConfig {
  OptimizerKind kind = OptimizerKind::Adam;
  double learning_rate = 1e-3;
  double beta1 = 0.9;      ///< Adam
  double beta2 = 0.999;    ///< Adam
  double epsilon = 1e-8;   ///< Adam: added to sqrt(v̂); RMSProp: added inside the sqrt
  double rms_decay = 0.9;  ///< RMSProp
};

/// Adam or RMSProp over a fixed, ordered list of parameters. Its state (moments per parameter,
/// step count) is held per parameter index and saved with the parameter's name, so that a
/// checkpoint restores it regardless of addresses.
class Optimizer {
 public:
  explicit Optimizer(const OptimizerConfig& config = {});
  const OptimizerConfig& config() const { return config_; }
  /// One update θ ← θ − step(∇θ) of every parameter (their .grad fields). The list must be the
  /// same (names and shapes) at every call; the first call sizes the state.
  void step(const std::vector<Parameter<float>*>& params);
  std::int64_t steps() const { return t_; }
  /// Sets the learning rate of the steps that follow (a schedule); throws ConfigError unless > 0.
  void setLearningRate(double learning_rate);

  /// State for checkpoints: tensors named "<kind>.<slot>.<parameter name>".
  struct NamedTensor {
    std::string name;
    Matrix<float> value;
  };
  std::vector<NamedTensor> state(const std::vector<Parameter<float>*>& params) const;
  /// Restores state(); throws FormatError when a tensor is missing or has another shape.
  void setState(const std::vector<Parameter<float>*>& params, const std::vector<NamedTensor>& tensors,
                std::int64_t steps);

 private:
  OptimizerConfig config_;
  std::int64_t t_ = 0;
  std::vector<Matrix<float>> m_, v_;
};

/// Scales all gradients so that their global L2 norm is at most max_norm (> 0); returns the
/// norm before clipping.
double clipGradNorm(const std::vector<Parameter<float>*>& params, double max_norm);
/// Global L2 norm of the gradients.
double gradNorm(const std::vector<Parameter<float>*>& params);

/// Huber loss mean_i h(pred_i − target_i), h(e) = e²/2 for |e| ≤ δ, δ(|e| − δ/2) otherwise.
/// pred/target (n); writes d/dpred into grad (n). Returns the loss.
template <typename S>
S huberLoss(const Eigen::Ref<const Vector<S>>& pred, const Eigen::Ref<const Vector<S>>& target, S delta,
            Vector<S>& grad);
/// Mean squared error mean_i (pred_i − target_i)² / 2 (the ½ makes d/dpred = (pred − target)/n).
template <typename S>
S mseLoss(const Eigen::Ref<const Vector<S>>& pred, const Eigen::Ref<const Vector<S>>& target, Vector<S>& grad);

}  // namespace drqn::rl

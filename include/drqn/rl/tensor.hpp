/// @file Common types of the rl module: matrices, shapes, named parameters, errors, threads, seeded RNG.
#pragma once

#include "drqn/core/rng.hpp"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <functional>
#include <stdexcept>
#include <string>

namespace drqn::rl {

/// Dense column-major matrix. Batched activations are stored with one sample per column
/// ("each column is an observation"); a feature map of shape (C, H, W) occupies one column of
/// C·H·W rows in channel-last order: row index = c + C·(x + W·y) (TensorFlow's NHWC flatten).
/// A batch of B sequences of T steps has T·B columns, step-major: column = t·B + b.
template <typename S>
using Matrix = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
/// Dense column vector.
template <typename S>
using Vector = Eigen::Matrix<S, Eigen::Dynamic, 1>;

/// Base of every exception the rl module throws for bad input (user data, files, configs).
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};
/// A tensor or layer shape does not match what the layer or network expects.
class ShapeError : public Error {
 public:
  using Error::Error;
};
/// An observation handed to an agent or policy has the wrong size or non-finite values.
class ObservationError : public Error {
 public:
  using Error::Error;
};
/// A model or checkpoint file is foreign, of another version, truncated or corrupt.
class FormatError : public Error {
 public:
  using Error::Error;
};
/// A configuration value is out of range or inconsistent.
class ConfigError : public Error {
 public:
  using Error::Error;
};

/// Shape of one feature map (one sample): channels × height × width.
struct Shape {
  int channels = 0;
  int height = 0;
  int width = 0;
  /// Number of scalars, C·H·W.
  int size() const { return channels * height * width; }
  bool operator==(const Shape& o) const {
    return channels == o.channels && height == o.height && width == o.width;
  }
  bool operator!=(const Shape& o) const { return !(*this == o); }
  /// "CxHxW", for error messages.
  std::string str() const;
};

/// A trainable tensor with its gradient. Both are matrices of the same shape; the meaning of
/// rows and columns is documented by the layer that owns the parameter. Parameters are
/// identified by their name (unique within a network), never by address.
template <typename S>
struct Parameter {
  std::string name;
  Matrix<S> value;
  Matrix<S> grad;
  void zeroGrad() { grad.setZero(value.rows(), value.cols()); }
};

/// Sets the number of threads the module's kernels use (GEMM, convolutions); n ≥ 1.
/// Default: the OpenMP default (number of cores, or OMP_NUM_THREADS). Throws ConfigError for n < 1.
void setThreads(int n);
/// The number of threads the module's kernels use.
int threads();

/// Runs fn(0) … fn(n − 1) concurrently on the module's OpenMP thread pool, one call per
/// thread, and rethrows the first exception after all returned. Kernels called inside run
/// sequentially. Work done between parallel kernels this way reuses the pool's threads
/// instead of competing with them for the cores (its idle workers spin for a while).
void parallelWorkers(int n, const std::function<void(int)>& fn);

/// c = a·b with the module's threads and SIMD kernels (the GEMM every layer uses).
/// a (m, k), b (k, n); c is resized to (m, n). Throws ShapeError when the inner sizes differ.
void matmul(const Matrix<float>& a, const Matrix<float>& b, Matrix<float>& c);

/// Small, fast, seedable random generator (xoshiro256**, seeded through splitmix64). Its
/// sequence depends only on the seed, on every platform; its state can be saved and restored.
class Rng : public core::Xoshiro256 {
 public:
  explicit Rng(std::uint64_t seed = 0) : Xoshiro256(seed) {}
  /// Uniform integer in [0, n); n ≥ 1.
  std::uint64_t uniformInt(std::uint64_t n);
  /// Standard normal (Box–Muller).
  double normal();
};

}  // namespace drqn::rl

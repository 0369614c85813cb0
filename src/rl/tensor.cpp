/// @file Threads, shapes and the random generator of the rl module.
#include "drqn/rl/tensor.hpp"

#include "parallel.hpp"

#include <omp.h>

#include <atomic>
#include <exception>
#include <cmath>
#include <string>

namespace drqn::rl {

namespace {
// Eigen's built-in OpenMP GEMM allocates its packing buffers on every call; this module
// parallelises its kernels itself (detail::gemm, convolution chunks) and keeps Eigen
// sequential, which also makes the batch-1 action path allocation-free.
std::atomic<int>& threadCount() {
  static std::atomic<int> n{[] {
    Eigen::setNbThreads(1);
    return std::max(1, omp_get_max_threads());
  }()};
  return n;
}
[[maybe_unused]] const int g_init = threadCount().load();
}  // namespace

void setThreads(int n) {
  if (n < 1) throw ConfigError("setThreads: thread count must be >= 1, got " + std::to_string(n));
  threadCount().store(n);
  Eigen::setNbThreads(1);
}

int threads() { return threadCount().load(std::memory_order_relaxed); }

void parallelWorkers(int n, const std::function<void(int)>& fn) {
  if (n < 1) throw ConfigError("parallelWorkers: worker count must be >= 1, got " + std::to_string(n));
  if (n == 1) {
    fn(0);
    return;
  }
  std::exception_ptr failure;
#pragma omp parallel for num_threads(n) schedule(static, 1)
  for (int w = 0; w < n; ++w) {
    try {
      fn(w);
    } catch (...) {
#pragma omp critical(drqn_parallel_workers)
      if (!failure) failure = std::current_exception();
    }
  }
  if (failure) std::rethrow_exception(failure);
}

void matmul(const Matrix<float>& a, const Matrix<float>& b, Matrix<float>& c) {
  if (a.cols() != b.rows())
    throw ShapeError("matmul: (" + std::to_string(a.rows()) + ", " + std::to_string(a.cols()) + ") x (" +
                     std::to_string(b.rows()) + ", " + std::to_string(b.cols()) + ")");
  c.resize(a.rows(), b.cols());
  detail::gemm(c, a, b);
}

std::string Shape::str() const {
  return std::to_string(channels) + "x" + std::to_string(height) + "x" + std::to_string(width);
}

std::uint64_t Rng::uniformInt(std::uint64_t n) {
  // Lemire's nearly divisionless method would be faster; rejection keeps it exactly uniform.
  const std::uint64_t limit = ~std::uint64_t{0} - (~std::uint64_t{0} % n);
  std::uint64_t x;
  do {
    x = next();
  } while (x >= limit);
  return x % n;
}

double Rng::normal() {
  double u1 = uniform();
  while (u1 <= 0.0) u1 = uniform();
  const double u2 = uniform();
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(6.283185307179586 * u2);
}

}  // namespace drqn::rl

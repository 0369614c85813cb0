// rl::parallelWorkers: every worker index once, exceptions after all workers returned, kernels
// inside the workers sequential and bit-equal to the same kernel outside.
#include "drqn/rl/tensor.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

namespace drqn::rl {
namespace {

TEST(ParallelWorkers, RunsEveryIndexOnce) {
  for (int n : {1, 2, 3}) {
    std::vector<std::atomic<int>> calls(static_cast<std::size_t>(n));
    parallelWorkers(n, [&](int w) { calls[static_cast<std::size_t>(w)].fetch_add(1); });
    for (int w = 0; w < n; ++w) EXPECT_EQ(calls[static_cast<std::size_t>(w)].load(), 1) << "n " << n << " worker " << w;
  }
}

TEST(ParallelWorkers, RethrowsAfterEveryWorkerReturned) {
  std::atomic<int> finished{0};
  EXPECT_THROW(parallelWorkers(2,
                               [&](int w) {
                                 if (w == 1) throw std::runtime_error("worker 1");
                                 finished.fetch_add(1);
                               }),
               std::runtime_error);
  EXPECT_EQ(finished.load(), 1);
  EXPECT_THROW(parallelWorkers(0, [](int) {}), ConfigError);
}

TEST(ParallelWorkers, KernelsInsideGiveTheSameResult) {
  const int saved = threads();
  setThreads(2);
  Rng rng(3);
  Matrix<float> a(300, 200), b(200, 250);
  for (Eigen::Index i = 0; i < a.size(); ++i) a.data()[i] = static_cast<float>(rng.uniform() - 0.5);
  for (Eigen::Index i = 0; i < b.size(); ++i) b.data()[i] = static_cast<float>(rng.uniform() - 0.5);
  Matrix<float> outside;
  matmul(a, b, outside);
  std::vector<Matrix<float>> inside(2);
  parallelWorkers(2, [&](int w) { matmul(a, b, inside[static_cast<std::size_t>(w)]); });
  for (const auto& m : inside) EXPECT_TRUE((m.array() == outside.array()).all());
  setThreads(saved);
}

}  // namespace
}  // namespace drqn::rl

// Batch-1 action selection does not allocate once warm. Counts every malloc / calloc /
// realloc / posix_memalign of the process (this executable interposes them).
#include "drqn/rl/policy.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#if !defined(__SANITIZE_ADDRESS__)
namespace {
std::atomic<long> g_allocs{0};
std::atomic<bool> g_counting{false};
void count() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocs.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* __libc_memalign(std::size_t, std::size_t);
void* malloc(std::size_t n) {
  count();
  return __libc_malloc(n);
}
void* calloc(std::size_t a, std::size_t b) {
  count();
  return __libc_calloc(a, b);
}
void* realloc(void* p, std::size_t n) {
  count();
  return __libc_realloc(p, n);
}
int posix_memalign(void** p, std::size_t align, std::size_t n) {
  count();
  *p = __libc_memalign(align, n);
  return *p ? 0 : 12;
}
}
#define DRQN_COUNTING_ALLOCATIONS 1
#endif

using namespace drqn::rl;

class NoAllocation : public ::testing::TestWithParam<int> {};

TEST_P(NoAllocation, ActAfterWarmUp) {
#ifndef DRQN_COUNTING_ALLOCATIONS
  GTEST_SKIP() << "allocation counting is disabled under AddressSanitizer";
#else
  const int kind = GetParam();  // 0: DRQN window, 1: DRQN carried state, 2: 3-frame DQN
  NetworkConfig cfg = kind == 2 ? dqnConfig(3) : drqnConfig();
  QPolicy policy(Network<float>(cfg, 1), kind == 1);
  std::vector<std::uint8_t> map(3600, 128);
  std::vector<float> st{3.0f, 0.5f, 0.2f, 0.1f};
  const Frame f{map.data(), map.size(), st.data(), st.size()};
  policy.reset();
  policy.act(f);  // warm-up: sizes the workspace
  policy.act(f);
  // the probe works: an allocation in the window is counted
  g_allocs = 0;
  g_counting = true;
  void* probe = std::malloc(64);
  g_counting = false;
  std::free(probe);
  ASSERT_EQ(g_allocs.load(), 1);
  g_allocs = 0;
  g_counting = true;
  int sum = 0;
  for (int i = 0; i < 20; ++i) {
    map[static_cast<std::size_t>(i)] = 255;
    sum += policy.act(f);
  }
  g_counting = false;
  EXPECT_EQ(g_allocs.load(), 0) << "allocations during 20 act() calls";
  EXPECT_GE(sum, 0);
#endif
}

INSTANTIATE_TEST_SUITE_P(Networks, NoAllocation, ::testing::Range(0, 3));

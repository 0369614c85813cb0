#include "fixtures.hpp"

#include "../../src/pointcloud/knn_kernels.hpp"

#include <algorithm>
#include <random>

namespace drqn::pointcloud::test {
namespace {

// Mean distance to the k nearest other points (PCL's definition), by brute force.
std::vector<double> bruteForceMeans(const Cloud& c, int k) {
  std::vector<double> means;
  std::vector<float> d2;
  for (const auto& p : c) {
    d2.clear();
    for (const auto& q : c) {
      const float dx = p.x - q.x, dy = p.y - q.y, dz = p.z - q.z;
      d2.push_back(dx * dx + dy * dy + dz * dz);
    }
    std::sort(d2.begin(), d2.end());
    double sum = 0;
    for (std::size_t i = 1; i < std::min<std::size_t>(d2.size(), k + 1); ++i) sum += std::sqrt(double(d2[i]));
    means.push_back(sum / k);
  }
  return means;
}

TEST(StatisticalOutlierRemoval, KeepsExactlyWhatPclKeeps) {
  StatisticalOutlierRemoval ours(50, 1.0);
  VoxelGrid voxel(0.05f);
  for (const auto& [name, raw] : equalityClouds()) {
    for (bool voxelize : {false, true}) {
      SCOPED_TRACE(name + (voxelize ? " voxelized" : " raw"));
      Cloud cloud;
      if (voxelize) {
        voxel.filter(raw, cloud);
      } else {
        cloud = raw;
        cloud.width = static_cast<std::uint32_t>(cloud.size());
        cloud.height = 1;  // unorganized: PCL then uses its k-d tree
      }
      if (cloud.size() > 60000) continue;  // the raw full frames: PCL takes seconds
      Cloud a, b, b_finite;
      ours.filter(cloud, a);
      reference::statisticalOutlierRemoval(cloud, 50, 1.0, b);
      // PCL gives non-finite points a mean distance of 0 and so keeps them; they are dropped
      // here (the pipeline never passes them: the voxel grid removes them first).
      heightCut(b, std::numeric_limits<float>::max(), b_finite);
      expectSameCloud(a, b_finite, 0.f);
    }
  }
}

// The scalar kernels (CPUs without AVX-512) keep the same points too.
TEST(StatisticalOutlierRemoval, ScalarKernelsKeepWhatPclKeeps) {
  detail::setVectorKernels(false);
  ASSERT_FALSE(detail::usingAvx512());
  StatisticalOutlierRemoval ours(50, 1.0);
  VoxelGrid voxel(0.05f);
  for (const auto& [name, raw] : equalityClouds()) {
    SCOPED_TRACE(name);
    Cloud cloud, a, b, b_finite;
    voxel.filter(raw, cloud);
    ours.filter(cloud, a);
    reference::statisticalOutlierRemoval(cloud, 50, 1.0, b);
    heightCut(b, std::numeric_limits<float>::max(), b_finite);
    expectSameCloud(a, b_finite, 0.f);
  }
  detail::setVectorKernels(true);
}

// Each kernel, vector and scalar, against a sort: random sizes, ties, zeros.
TEST(StatisticalOutlierRemoval, KernelsMatchBruteForce) {
  std::mt19937 gen(7);
  for (bool vector : {true, false}) {
    detail::setVectorKernels(vector);
    SCOPED_TRACE(vector ? "vector kernels" : "scalar kernels");
    for (int trial = 0; trial < 400; ++trial) {
      const std::size_t n = 1 + gen() % 700;
      std::vector<float> v(n);
      for (float& x : v) x = (gen() % 4 == 0) ? static_cast<float>(gen() % 5) * 0.25f : std::ldexp(static_cast<float>(gen() % 100000), -17);
      const std::size_t k = 1 + gen() % n;
      std::vector<float> sorted = v;
      std::sort(sorted.begin(), sorted.end());
      float kth = -1.f;
      const double sum = detail::sumSqrtSmallest(v.data(), n, k, &kth);
      double expect = 0;
      for (std::size_t i = 0; i < k; ++i) expect += std::sqrt(static_cast<double>(sorted[i]));
      ASSERT_EQ(kth, sorted[k - 1]) << "n " << n << " k " << k;
      ASSERT_NEAR(sum, expect, 1e-12 * std::max(1.0, expect)) << "n " << n << " k " << k;
      // The same selection given a bracket (lo, hi] of the k-th smallest.
      const auto count_at_most = [&](float x) {
        return static_cast<std::size_t>(std::upper_bound(sorted.begin(), sorted.end(), x) - sorted.begin());
      };
      float lo = gen() % 3 == 0 ? -1.f : sorted[gen() % k];
      if (count_at_most(lo) >= k) lo = -1.f;
      const float hi = sorted[k - 1 + gen() % (n - k + 1)];
      std::vector<float> scratch(2 * n + 32);
      float kth_b = -1.f;
      const double sum_b = detail::sumSqrtSmallestBracketed(v.data(), n, k, lo, hi, scratch.data(), &kth_b);
      ASSERT_EQ(kth_b, sorted[k - 1]) << "n " << n << " k " << k << " lo " << lo << " hi " << hi;
      ASSERT_NEAR(sum_b, expect, 1e-12 * std::max(1.0, expect)) << "n " << n << " k " << k;
      float ladder[8];
      std::size_t counts[8];
      for (int j = 0; j < 8; ++j) ladder[j] = sorted[gen() % n];
      detail::countAtMostMany(v.data(), n, ladder, counts);
      for (int j = 0; j < 8; ++j)
        ASSERT_EQ(counts[j], static_cast<std::size_t>(std::upper_bound(sorted.begin(), sorted.end(), ladder[j]) - sorted.begin()));
    }
  }
  detail::setVectorKernels(true);
}

// The fused distance-and-threshold kernel against squaredDistances and a filter, both paths.
TEST(StatisticalOutlierRemoval, DistancesAtMostMatchesTheUnfusedKernels) {
  std::mt19937 gen(11);
  std::uniform_real_distribution<float> u(-2.f, 2.f);
  for (bool vector : {true, false}) {
    detail::setVectorKernels(vector);
    SCOPED_TRACE(vector ? "vector kernels" : "scalar kernels");
    for (int trial = 0; trial < 300; ++trial) {
      const std::size_t m = gen() % 300;
      std::vector<float> cx(m), cy(m), cz(m), d2(m), out(m + 16);
      for (std::size_t i = 0; i < m; ++i) cx[i] = u(gen), cy[i] = u(gen), cz[i] = u(gen);
      if (m > 0 && trial % 5 == 0) cx[m / 2] = cx[0], cy[m / 2] = cy[0], cz[m / 2] = cz[0];  // a tie
      const float px = u(gen), py = u(gen), pz = u(gen);
      detail::squaredDistances(cx.data(), cy.data(), cz.data(), m, px, py, pz, d2.data());
      const float t = m > 0 && trial % 4 != 0 ? d2[gen() % m] : u(gen) + 2.f;
      const std::size_t kept = detail::distancesAtMost(cx.data(), cy.data(), cz.data(), m, px, py, pz, t, out.data());
      std::vector<float> want;
      for (float x : d2) if (x <= t) want.push_back(x);
      ASSERT_EQ(kept, want.size()) << "m " << m;
      for (std::size_t i = 0; i < kept; ++i) ASSERT_EQ(out[i], want[i]) << "m " << m << " i " << i;
    }
  }
  detail::setVectorKernels(true);
}

TEST(StatisticalOutlierRemoval, OtherParametersMatchPcl) {
  Cloud cloud;
  VoxelGrid(0.05f).filter(robotFrameSample("kinect_like_80x60.pcd"), cloud);
  for (auto [k, s] : {std::pair{1, 1.0}, {8, 0.5}, {30, 2.0}, {120, -0.3}}) {
    SCOPED_TRACE(k);
    StatisticalOutlierRemoval ours(k, s);
    Cloud a, b;
    ours.filter(cloud, a);
    reference::statisticalOutlierRemoval(cloud, k, s, b);
    expectSameCloud(a, b, 0.f);
  }
}

TEST(StatisticalOutlierRemoval, MeanDistancesMatchBruteForce) {
  for (const auto& cloud : {clusteredCloud(3), uniformCloud(1500, 4, 2.0f), uniformCloud(30, 5)}) {
    StatisticalOutlierRemoval ours(50, 1.0);
    Cloud out;
    ours.filter(cloud, out);
    const auto expected = bruteForceMeans(cloud, 50);
    ASSERT_EQ(ours.meanDistances().size(), expected.size());
    for (std::size_t i = 0; i < expected.size(); ++i) {
      ASSERT_NEAR(ours.meanDistances()[i], expected[i], 1e-6 * expected[i] + 1e-9) << "point " << i;
    }
  }
}

TEST(StatisticalOutlierRemoval, ThreadsDoNotChangeTheResult) {
  Cloud cloud;
  VoxelGrid(0.05f).filter(robotFrameSample("kinect_like.pcd"), cloud);
  StatisticalOutlierRemoval one(50, 1.0), two(50, 1.0);
  Cloud a, b;
  one.filter(cloud, a, 1);
  two.filter(cloud, b, 2);
  expectSameCloud(a, b, 0.f);
  EXPECT_EQ(one.meanDistances(), two.meanDistances());
}

TEST(StatisticalOutlierRemoval, RemovesAnIsolatedPoint) {
  Cloud cloud;
  for (int i = 0; i < 20; ++i)
    for (int j = 0; j < 20; ++j) cloud.push_back(Point(0.05f * i, 0.05f * j, 0.f));
  cloud.push_back(Point(0.5f, 0.5f, 3.f));
  StatisticalOutlierRemoval sor(50, 1.0);
  Cloud out;
  sor.filter(cloud, out);
  ASSERT_FALSE(out.empty());
  for (const auto& p : out) EXPECT_LT(p.z, 1.f);
}

TEST(StatisticalOutlierRemoval, BadParametersAreRejected) {
  EXPECT_THROW(StatisticalOutlierRemoval(0, 1.0), Error);
  EXPECT_THROW(StatisticalOutlierRemoval(-3, 1.0), Error);
  EXPECT_THROW(StatisticalOutlierRemoval(50, std::numeric_limits<double>::quiet_NaN()), Error);
  try {
    StatisticalOutlierRemoval(0, 1.0);
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("k"), std::string::npos);
  }
}

}  // namespace
}  // namespace drqn::pointcloud::test

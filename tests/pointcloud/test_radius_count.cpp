#include "fixtures.hpp"

#include <cmath>

namespace drqn::pointcloud::test {
namespace {

// Brute force: other points strictly nearer than r.
int bruteCount(const Cloud& c, std::size_t i, float r) {
  int n = 0;
  for (std::size_t j = 0; j < c.size(); ++j) {
    const float dx = c[j].x - c[i].x, dy = c[j].y - c[i].y, dz = c[j].z - c[i].z;
    if (j != i && dx * dx + dy * dy + dz * dz < r * r) ++n;
  }
  return n;
}

TEST(RadiusCounter, SameCountsAsBruteForce) {
  for (const float r : {0.05f, 0.2f, 0.7f}) {
    const Cloud c = clusteredCloud(5);
    RadiusCounter counter;
    counter.build(c, r);
    for (std::size_t i = 0; i < c.size(); i += 7) {
      ASSERT_EQ(counter.count(i, 1 << 30), bruteCount(c, i, r)) << "r " << r << " point " << i;
    }
    // The cap stops the count early.
    for (std::size_t i = 0; i < c.size(); i += 97) EXPECT_EQ(counter.count(i, 2), std::min(2, bruteCount(c, i, r)));
  }
}

TEST(RadiusCounter, NegativeCoordinatesAndCellBorders) {
  Cloud c;
  c.push_back(Point(-0.001f, 0.f, 0.f));
  c.push_back(Point(0.001f, 0.f, 0.f));   // across the x = 0 cell border, 0.002 away
  c.push_back(Point(-0.149f, 0.f, 0.f));  // 0.148 from the first, two cells away at r = 0.1
  RadiusCounter counter;
  counter.build(c, 0.1f);
  EXPECT_EQ(counter.count(0, 10), 1);
  EXPECT_EQ(counter.count(1, 10), 1);
  EXPECT_EQ(counter.count(2, 10), 0);
  counter.build(c, 0.149f);
  EXPECT_EQ(counter.count(2, 10), 1);
  EXPECT_THROW(counter.build(c, 0.f), Error);
  EXPECT_THROW(counter.build(c, std::nanf("")), Error);
}

TEST(RadiusRescue, SameMaskAsPclRadiusOutlierRemoval) {
  for (const auto& [name, cloud] : equalityClouds()) {
    SCOPED_TRACE(name);
    Cloud finite;
    for (const auto& p : cloud) {
      if (std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z)) finite.push_back(p);
    }
    for (const int m : {1, 2}) {
      std::vector<char> ours(finite.size(), 0), pcl(finite.size(), 0);
      RadiusCounter counter;
      radiusRescue(finite, 0.075f, m, counter, ours);
      reference::radiusOutlierRemovalKeep(finite, 0.075f, m, pcl);
      ASSERT_EQ(ours, pcl) << "min_neighbors " << m;
    }
  }
}

// A top's edge seen side-on: one row of voxels, 5 cm apart, beside a dense floor. The
// statistical filter drops the row; the rescue keeps it and still drops an isolated speckle.
TEST(Pipeline, RescueKeepsARowOfVoxelsAndDropsSpeckles) {
  Cloud c;
  for (int i = 0; i < 60; ++i) {
    for (int j = 0; j < 60; ++j) c.push_back(Point(1.f + 0.025f * i, -0.75f + 0.025f * j, 0.f));
  }
  for (int i = 0; i < 16; ++i) c.push_back(Point(1.225f + 0.05f * i, 0.525f, 0.575f));  // the edge
  c.push_back(Point(1.5f, -0.3f, 0.9f));                                          // a speckle
  auto count = [](const Cloud& out, float z_lo, float z_hi) {
    int n = 0;
    for (const auto& p : out) n += p.z > z_lo && p.z < z_hi;
    return n;
  };
  PipelineConfig cfg;
  cfg.sor_k = 10;
  Cloud plain, rescued, rescued_pcl;
  Pipeline(cfg).run(c, plain);
  EXPECT_LT(count(plain, 0.5f, 0.6f), 4);
  cfg.rescue_neighbors = 2;
  Pipeline(cfg).run(c, rescued);
  EXPECT_EQ(count(rescued, 0.5f, 0.6f), 14);  // the two end voxels have one neighbour
  EXPECT_EQ(count(rescued, 0.8f, 1.f), 0);
  cfg.reference_pcl = true;
  Pipeline(cfg).run(c, rescued_pcl);
  expectSameCloud(rescued, rescued_pcl);
}

TEST(Pipeline, RescueSameOutputAsThePclChain) {
  PipelineConfig cfg;
  cfg.sor_k = 10;
  cfg.rescue_neighbors = 2;
  expectSameAsPclChain(cfg);
}

}  // namespace
}  // namespace drqn::pointcloud::test

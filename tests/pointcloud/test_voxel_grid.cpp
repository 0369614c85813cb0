#include "fixtures.hpp"

#include <map>
#include <tuple>

namespace drqn::pointcloud::test {
namespace {

TEST(VoxelGrid, SameAsPclOnEveryCloud) {
  VoxelGrid ours(0.05f);
  for (const auto& [name, cloud] : equalityClouds()) {
    SCOPED_TRACE(name);
    Cloud a, b;
    ours.filter(cloud, a);
    reference::voxelGrid(cloud, 0.05f, b);
    expectSameCloud(a, b);
  }
}

TEST(VoxelGrid, SameAsPclForOtherLeaves) {
  const Cloud cloud = robotFrameSample("kinect/five_people.pcd");
  for (float leaf : {0.01f, 0.03f, 0.1f, 0.37f}) {
    SCOPED_TRACE(leaf);
    VoxelGrid ours(leaf);
    Cloud a, b;
    ours.filter(cloud, a);
    reference::voxelGrid(cloud, leaf, b);
    // PCL sums the coordinates in float; with thousands of points in a 0.37 m voxel its
    // centroid drifts by about 1e-5 from the double-precision one computed here.
    expectSameCloud(a, b, leaf > 0.2f ? 1e-4f : 1e-5f);
  }
}

TEST(VoxelGrid, ReusedObjectGivesTheSameAnswer) {
  VoxelGrid ours(0.05f);
  const Cloud big = robotFrameSample("kinect_like.pcd");
  const Cloud small = uniformCloud(500, 9);
  Cloud first, again, other;
  ours.filter(big, first);
  ours.filter(small, other);
  ours.filter(big, again);
  expectSameCloud(first, again, 0.f);
}

// Brute force: a map from voxel coordinates to sums, in 64-bit integers and doubles.
Cloud bruteForceVoxels(const Cloud& in, float leaf) {
  const float inv = 1.0f / leaf;
  std::map<std::tuple<long long, long long, long long>, std::array<double, 4>> cells;
  for (const auto& p : in) {
    auto key = std::make_tuple(static_cast<long long>(std::floor(p.z * inv)),
                               static_cast<long long>(std::floor(p.y * inv)),
                               static_cast<long long>(std::floor(p.x * inv)));
    auto& s = cells[key];
    s[0] += p.x, s[1] += p.y, s[2] += p.z, s[3] += 1;
  }
  Cloud out;
  for (const auto& [k, s] : cells) {
    out.push_back(Point(float(s[0] / s[3]), float(s[1] / s[3]), float(s[2] / s[3])));
  }
  return out;
}

TEST(VoxelGrid, CloudSpanningKilometresIsRightWherePclGivesUp) {
  // 2 km x 2 km x 10 m at 5 cm: 4e10 x 200 cells, far beyond PCL's 32-bit voxel index.
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> u(-1000.f, 1000.f), h(0.f, 10.f);
  Cloud cloud;
  for (int i = 0; i < 5000; ++i) {
    const Point p(u(rng), u(rng), h(rng));
    cloud.push_back(p);
    cloud.push_back(Point(p.x + 0.001f, p.y, p.z));  // most voxels get two points
  }
  VoxelGrid ours(0.05f);
  Cloud a;
  ours.filter(cloud, a);
  const Cloud expected = bruteForceVoxels(cloud, 0.05f);
  Cloud pcl_out;
  reference::voxelGrid(cloud, 0.05f, pcl_out);
  EXPECT_EQ(pcl_out.size(), cloud.size()) << "PCL returns its input unchanged here";
  // Same voxels (brute-force order is z, y, x: the same as the linear index order).
  expectSameCloud(a, expected, 1e-3f);
  EXPECT_LT(a.size(), cloud.size());
}

TEST(VoxelGrid, TooSmallLeafForTheSpanIsAClearError) {
  Cloud cloud;
  cloud.push_back(Point(-3e4f, -3e4f, -3e4f));
  cloud.push_back(Point(3e4f, 3e4f, 3e4f));
  VoxelGrid tiny(1e-6f);  // 6e10 cells per axis: more than 2^62 in all
  Cloud out;
  try {
    tiny.filter(cloud, out);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("voxel"), std::string::npos) << e.what();
  }
}

TEST(VoxelGrid, NonPositiveOrNonFiniteLeafIsRejected) {
  for (float leaf : {0.f, -0.05f, std::numeric_limits<float>::infinity(),
                     std::numeric_limits<float>::quiet_NaN()}) {
    EXPECT_THROW(VoxelGrid{leaf}, Error) << leaf;
  }
}

TEST(VoxelGrid, KnownCentroids) {
  Cloud c;
  c.push_back(Point(0.01f, 0.01f, 0.01f));
  c.push_back(Point(0.03f, 0.03f, 0.03f));   // same voxel as the first
  c.push_back(Point(-0.01f, 0.01f, 0.01f));  // x in [-0.05, 0): its own voxel
  VoxelGrid v(0.05f);
  Cloud out;
  v.filter(c, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FLOAT_EQ(out[0].x, -0.01f);  // lower voxel index first
  EXPECT_FLOAT_EQ(out[1].x, 0.02f);
  EXPECT_FLOAT_EQ(out[1].z, 0.02f);
}

}  // namespace
}  // namespace drqn::pointcloud::test

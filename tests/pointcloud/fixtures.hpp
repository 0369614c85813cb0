/// @file fixtures.hpp  Clouds shared by the pointcloud tests: random, clustered, degenerate,
/// the synthetic Kinect-like frame and the real Kinect frames (robot frame).
#pragma once

#include "drqn/pointcloud.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace drqn::pointcloud::test {

inline std::string samplePath(const std::string& name) {
  return std::string(DRQN_SOURCE_DIR) + "/data/samples/" + name;
}

inline Cloud uniformCloud(std::size_t n, unsigned seed, float extent = 4.0f) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-extent / 2, extent / 2);
  Cloud c;
  for (std::size_t i = 0; i < n; ++i) c.push_back(Point(u(rng), u(rng), u(rng) + extent / 2));
  return c;
}

inline Cloud clusteredCloud(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> centre(-3.f, 3.f);
  std::normal_distribution<float> spread(0.f, 0.08f);
  std::uniform_real_distribution<float> far(-10.f, 10.f);
  Cloud c;
  for (int k = 0; k < 12; ++k) {
    const float cx = centre(rng), cy = centre(rng), cz = centre(rng) + 3.f;
    for (int i = 0; i < 400; ++i) c.push_back(Point(cx + spread(rng), cy + spread(rng), cz + spread(rng)));
  }
  for (int i = 0; i < 60; ++i) c.push_back(Point(far(rng), far(rng), far(rng)));  // outliers
  return c;
}

/// A PCD from data/samples/ in the camera's optical frame, moved to the robot frame.
inline Cloud robotFrameSample(const std::string& name) {
  Cloud c = loadPcd(samplePath(name));
  transformCloud(c, CameraMount{}.cameraToRobot(), c);
  return c;
}

/// Same size, same order, coordinates within tol.
inline void expectSameCloud(const Cloud& a, const Cloud& b, float tol = 1e-5f) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_NEAR(a[i].x, b[i].x, tol) << "point " << i;
    ASSERT_NEAR(a[i].y, b[i].y, tol) << "point " << i;
    ASSERT_NEAR(a[i].z, b[i].z, tol) << "point " << i;
  }
}

struct NamedCloud {
  std::string name;
  Cloud cloud;
};

/// Every cloud the equality tests run on.
inline std::vector<NamedCloud> equalityClouds() {
  std::vector<NamedCloud> v;
  v.push_back({"uniform", uniformCloud(3000, 7)});
  v.push_back({"clustered", clusteredCloud(11)});
  v.push_back({"kinect_like", robotFrameSample("kinect_like.pcd")});
  v.push_back({"kinect_like_80x60", robotFrameSample("kinect_like_80x60.pcd")});
  v.push_back({"kinect_real", robotFrameSample("kinect/frame_20121214T142255.814212.pcd")});
  v.push_back({"kinect_five_people", robotFrameSample("kinect/five_people.pcd")});
  v.push_back({"empty", Cloud()});
  Cloud one;
  one.push_back(Point(1.f, 2.f, 0.5f));
  v.push_back({"one_point", one});
  v.push_back({"fewer_than_k", uniformCloud(20, 3, 1.0f)});
  Cloud nan_cloud;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 50; ++i) nan_cloud.push_back(Point(nan, nan, nan));
  nan_cloud.is_dense = false;
  v.push_back({"all_nan", nan_cloud});
  Cloud dup;
  for (int i = 0; i < 300; ++i) dup.push_back(Point(0.3f, -0.2f, 0.7f));
  v.push_back({"all_duplicates", dup});
  Cloud mixed = uniformCloud(2000, 5);
  for (std::size_t i = 0; i < mixed.size(); i += 7) mixed[i].x = nan;
  mixed.is_dense = false;
  v.push_back({"with_nans", mixed});
  return v;
}

/// The pipeline at `config` and the same chain of PCL's filters (reference_pcl) give the same
/// points on every equality cloud; returns the project's outputs.
inline std::vector<Cloud> expectSameAsPclChain(PipelineConfig config) {
  config.reference_pcl = false;
  PipelineConfig pcl_config = config;
  pcl_config.reference_pcl = true;
  Pipeline ours(config), pcl_chain(pcl_config);
  std::vector<Cloud> outputs;
  for (const auto& [name, cloud] : equalityClouds()) {
    SCOPED_TRACE(name);
    Cloud a, b;
    ours.run(cloud, a);
    pcl_chain.run(cloud, b);
    expectSameCloud(a, b);
    outputs.push_back(a);
  }
  return outputs;
}

}  // namespace drqn::pointcloud::test

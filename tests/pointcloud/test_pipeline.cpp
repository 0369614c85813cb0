#include "fixtures.hpp"

#include <yaml-cpp/yaml.h>

namespace drqn::pointcloud::test {
namespace {

TEST(Pipeline, SameOutputAsThePclChain) {
  for (const auto& out : expectSameAsPclChain(PipelineConfig{})) {
    for (const auto& p : out) EXPECT_LE(p.z, 1.35f);
  }
}

TEST(Pipeline, RealKinectFrameKeepsTheExpectedCounts) {
  // Robot frame, default mount; the counts are what PCL's own chain gives on this frame.
  Pipeline ours;
  PipelineConfig ref_cfg;
  ref_cfg.reference_pcl = true;
  Pipeline pcl_chain(ref_cfg);
  const Cloud cloud = robotFrameSample("kinect/frame_20121214T142255.814212.pcd");
  Cloud a, b;
  ours.run(cloud, a);
  pcl_chain.run(cloud, b);
  EXPECT_EQ(a.size(), b.size());
  EXPECT_GT(a.size(), 100u);
  EXPECT_LT(a.size(), cloud.size());
}

TEST(Pipeline, BuffersAreReusedAcrossFrames) {
  Pipeline p;
  const Cloud f1 = robotFrameSample("kinect_like.pcd");
  const Cloud f2 = robotFrameSample("kinect_like_80x60.pcd");
  Cloud a1, a2, b1;
  p.run(f1, a1);
  p.run(f2, a2);
  p.run(f1, b1);
  expectSameCloud(a1, b1, 0.f);
  EXPECT_GE(p.lastTiming().total_ms, p.lastTiming().sor_ms);
}

TEST(Pipeline, TheReferencePathRefusesWhatTheDefaultPathRefuses) {
  Cloud far;
  far.push_back(Point(0.f, 0.f, 0.f));
  far.push_back(Point(1e30f, 0.f, 0.f));
  for (bool reference : {false, true}) {
    PipelineConfig c;
    c.reference_pcl = reference;
    Pipeline p(c);
    Cloud out;
    try {
      p.run(far, out);
      ADD_FAILURE() << "no error, reference_pcl " << reference;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("voxel index overflow"), std::string::npos) << e.what();
    }
  }
}

TEST(HeightCut, BoundaryAndNonFinite) {
  Cloud c;
  c.push_back(Point(0, 0, 1.35f));                     // kept: not higher than 1.35
  c.push_back(Point(0, 0, std::nextafter(1.35f, 2.f))); // dropped
  c.push_back(Point(0, 0, -0.2f));                     // kept
  c.push_back(Point(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  c.push_back(Point(0, std::numeric_limits<float>::infinity(), 0));
  Cloud out;
  heightCut(c, 1.35f, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].z, 1.35f);
  EXPECT_EQ(out[1].z, -0.2f);
}

TEST(PipelineConfig, FromYaml) {
  const auto cfg = PipelineConfig::fromYaml(YAML::Load("{leaf: 0.1, sor_k: 20, sor_std: 2.0, max_height: 1.2}"));
  EXPECT_FLOAT_EQ(cfg.leaf_m, 0.1f);
  EXPECT_EQ(cfg.sor_k, 20);
  EXPECT_DOUBLE_EQ(cfg.sor_std, 2.0);
  EXPECT_FLOAT_EQ(cfg.max_height_m, 1.2f);
  const auto rescue = PipelineConfig::fromYaml(YAML::Load("{rescue_neighbors: 2, rescue_radius: 0.1}"));
  EXPECT_EQ(rescue.rescue_neighbors, 2);
  EXPECT_FLOAT_EQ(rescue.rescue_radius_m, 0.1f);
  const auto defaults = PipelineConfig::fromYaml(YAML::Load("{}"));
  EXPECT_FLOAT_EQ(defaults.leaf_m, 0.05f);
  EXPECT_EQ(defaults.sor_k, 50);
  EXPECT_EQ(defaults.rescue_neighbors, 0);
}

TEST(PipelineConfig, BadValuesNameTheKey) {
  auto message = [](const char* yaml) {
    try {
      PipelineConfig::fromYaml(YAML::Load(yaml));
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("{leaf: -0.05}").find("leaf"), std::string::npos);
  EXPECT_NE(message("{leaf: 0}").find("leaf"), std::string::npos);
  EXPECT_NE(message("{sor_k: 0}").find("sor_k"), std::string::npos);
  EXPECT_NE(message("{sor_k: many}").find("sor_k"), std::string::npos);
  EXPECT_NE(message("{leef: 0.05}").find("leef"), std::string::npos);
  EXPECT_NE(message("{threads: 0}").find("threads"), std::string::npos);
  EXPECT_NE(message("{rescue_neighbors: -1}").find("rescue_neighbors"), std::string::npos);
  EXPECT_NE(message("{rescue_radius: 0}").find("rescue_radius"), std::string::npos);
}

}  // namespace
}  // namespace drqn::pointcloud::test

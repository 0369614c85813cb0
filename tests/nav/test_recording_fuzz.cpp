// Bounded fuzzing of the readers a user's files reach: poses.csv and actions.csv
// (recording.hpp), PCD frames (pointcloud::loadPcd), scenario and training-configuration YAML,
// and model files (rl::loadModel). Valid files are mutated with a fixed seed (byte flips,
// insertions, deletions, truncation, duplicated lines, odd number tokens); every reader must
// either return a well-formed result or throw its documented error type — never crash, hang,
// or throw anything else. Each fuzzer stops after a fixed number of cases or a few seconds.
#include "drqn/nav/deploy/recording.hpp"
#include "drqn/nav/train/train_config.hpp"
#include "drqn/rl/serialize.hpp"
#include "drqn/sim/scenario.hpp"

#include "drqn/pointcloud/io.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

namespace drqn {
namespace {

namespace fs = std::filesystem;

constexpr std::uint64_t kSeed = 20240607;
constexpr int kMaxCases = 4000;
constexpr double kMaxSeconds = 3.0;

class Mutator {
 public:
  explicit Mutator(std::uint64_t seed) : rng_(seed) {}

  std::string mutate(const std::string& in) {
    std::string s = in;
    const int edits = 1 + static_cast<int>(pick(4));
    for (int e = 0; e < edits; ++e) {
      switch (pick(8)) {
        case 0:  // flip a bit
          if (!s.empty()) s[pick(s.size())] ^= static_cast<char>(1u << pick(8));
          break;
        case 1:  // overwrite a byte
          if (!s.empty()) s[pick(s.size())] = static_cast<char>(pick(256));
          break;
        case 2:  // insert bytes
          s.insert(pick(s.size() + 1), std::string(1 + pick(4), static_cast<char>(pick(256))));
          break;
        case 3: {  // delete a range
          if (s.empty()) break;
          const std::size_t at = pick(s.size());
          s.erase(at, 1 + pick(std::min<std::size_t>(64, s.size() - at)));
          break;
        }
        case 4:  // truncate
          s.resize(pick(s.size() + 1));
          break;
        case 5: {  // duplicate a line
          const std::size_t a = s.find('\n', pick(s.size() + 1));
          if (a == std::string::npos) break;
          const std::size_t b = s.find('\n', a + 1);
          s.insert(a + 1, s.substr(a + 1, b == std::string::npos ? std::string::npos : b - a));
          break;
        }
        case 6: {  // replace a token between separators with an odd one
          static const char* tokens[] = {"nan", "-inf", "1e999", "", "-", "0x1p3", "1e-400", "99999999999999999999",
                                         "-0", " ", "\"", "4294967296", "-2147483649", "1,2", "\r", "1e308"};
          const std::size_t at = pick(s.size() + 1);
          const std::size_t end = s.find_first_of(",\n ", at);
          s.replace(at, end == std::string::npos ? s.size() - at : end - at, tokens[pick(std::size(tokens))]);
          break;
        }
        default: {  // swap two bytes
          if (s.size() < 2) break;
          std::swap(s[pick(s.size())], s[pick(s.size())]);
          break;
        }
      }
    }
    return s;
  }

 private:
  std::size_t pick(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(rng_() % n); }
  std::mt19937_64 rng_;
};

std::string validPoses() {
  std::string s = "frame,stamp_s,file,odom_stamp_s,x_m,y_m,yaw_rad,v_mps,w_radps\n";
  for (int i = 0; i < 12; ++i) {
    char line[192];  // the longest line the format can give is 170 bytes
    std::snprintf(line, sizeof line, "%d,%.17g,frames/%06d.pcd,%.17g,%.17g,%.17g,%.17g,0.4,-0.3\n", i, 0.2 * i, i,
                  0.2 * i, 0.1 * i, -0.05 * i, 0.3 - 0.06 * i);
    s += line;
  }
  return s;
}

std::string validActions() {
  std::string s = "frame,stamp_s,action,v_mps,w_radps\n";
  for (int i = 0; i < 12; ++i) s += std::to_string(i) + "," + std::to_string(0.2 * i) + "," + std::to_string((i * 5) % 28) + ",0.4,0\n";
  return s;
}

template <typename F>
int fuzzFor(F&& one_case) {
  const auto t0 = std::chrono::steady_clock::now();
  int n = 0;
  for (; n < kMaxCases; ++n) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > kMaxSeconds) break;
    one_case(n);
  }
  return n;
}

TEST(RecordingFuzz, PosesCsvReaderNeverCrashes) {
  const std::string valid = validPoses();
  ASSERT_EQ(parsePosesCsv(valid, "poses.csv").size(), 12u);
  Mutator m(kSeed);
  int accepted = 0, rejected = 0;
  const int cases = fuzzFor([&](int n) {
    const std::string text = m.mutate(valid);
    try {
      const auto frames = parsePosesCsv(text, "poses.csv");
      ++accepted;
      for (const auto& f : frames) {
        ASSERT_TRUE(std::isfinite(f.stamp) && std::isfinite(f.odom.x) && std::isfinite(f.odom.y) &&
                    std::isfinite(f.odom.yaw) && std::isfinite(f.odom.v) && std::isfinite(f.odom.omega) &&
                    std::isfinite(f.odom.stamp))
            << "case " << n;
        ASSERT_FALSE(f.file.empty()) << "case " << n;
        ASSERT_GE(f.index, 0) << "case " << n;
      }
    } catch (const NavigatorError& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find("poses.csv"), std::string::npos) << e.what();
    }
  });
  std::printf("poses.csv: %d cases (seed %llu): %d accepted, %d rejected\n", cases,
              static_cast<unsigned long long>(kSeed), accepted, rejected);
  EXPECT_GT(cases, 100);
  EXPECT_GT(rejected, 0);
}

TEST(RecordingFuzz, ActionsCsvReaderNeverCrashes) {
  const std::string valid = validActions();
  ASSERT_EQ(parseActionsCsv(valid, "actions.csv").size(), 12u);
  Mutator m(kSeed + 1);
  int rejected = 0;
  const int cases = fuzzFor([&](int n) {
    try {
      for (int a : parseActionsCsv(m.mutate(valid), "actions.csv")) ASSERT_TRUE(a >= -1 && a <= 27) << "case " << n;
    } catch (const NavigatorError& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find("actions.csv"), std::string::npos) << e.what();
    }
  });
  std::printf("actions.csv: %d cases (seed %llu): %d rejected\n", cases, static_cast<unsigned long long>(kSeed + 1),
              rejected);
  EXPECT_GT(cases, 100);
  EXPECT_GT(rejected, 0);
}

// A small organized cloud with NaNs in each PCD encoding, then mutated files through loadPcd.
TEST(RecordingFuzz, PcdReaderNeverCrashes) {
  const fs::path dir = drqn::test::tempDir() / "drqn_test_recording_fuzz";
  fs::remove_all(dir);
  fs::create_directories(dir);
  pointcloud::Cloud cloud(8, 6);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    cloud[i].x = 0.01f * static_cast<float>(i);
    cloud[i].y = -0.02f * static_cast<float>(i);
    cloud[i].z = i % 7 == 0 ? std::nanf("") : 1.0f + 0.03f * static_cast<float>(i);
  }
  cloud.is_dense = false;
  std::vector<std::string> valid;
  for (bool compressed : {false, true}) {
    const fs::path p = dir / (compressed ? "compressed.pcd" : "binary.pcd");
    pointcloud::savePcd(p.string(), cloud, compressed);
    std::ifstream f(p, std::ios::binary);
    valid.emplace_back(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
  }
  {
    std::string ascii = "# .PCD v0.7\nVERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 8\n"
                        "HEIGHT 6\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 48\nDATA ascii\n";
    for (const auto& p : cloud.points) ascii += std::to_string(p.x) + " " + std::to_string(p.y) + " " + std::to_string(p.z) + "\n";
    valid.push_back(ascii);
  }
  for (std::size_t k = 0; k < valid.size(); ++k) {
    const fs::path p = dir / ("valid" + std::to_string(k) + ".pcd");
    std::ofstream(p, std::ios::binary) << valid[k];
    ASSERT_EQ(pointcloud::loadPcd(p.string()).size(), 48u) << "encoding " << k;
  }
  Mutator m(kSeed + 2);
  int accepted = 0, rejected = 0;
  const fs::path p = dir / "case.pcd";
  const int cases = fuzzFor([&](int n) {
    {
      std::ofstream f(p, std::ios::binary | std::ios::trunc);
      f << m.mutate(valid[static_cast<std::size_t>(n) % valid.size()]);
    }
    try {
      const pointcloud::Cloud c = pointcloud::loadPcd(p.string());
      ++accepted;
      ASSERT_EQ(c.points.size(), static_cast<std::size_t>(c.width) * c.height) << "case " << n;
    } catch (const pointcloud::Error& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find(p.string()), std::string::npos) << e.what();
    }
  });
  std::printf("pcd: %d cases (seed %llu): %d accepted, %d rejected\n", cases, static_cast<unsigned long long>(kSeed + 2),
              accepted, rejected);
  EXPECT_GT(cases, 50);
  EXPECT_GT(rejected, 0);
}

TEST(RecordingFuzz, ScenarioYamlReaderNeverCrashes) {
  const std::string valid = sim::toYaml(sim::generateOffice(3));
  ASSERT_NO_THROW(sim::parseScenario(valid, "fuzz.yaml"));
  Mutator m(kSeed + 3);
  int accepted = 0, rejected = 0;
  const int cases = fuzzFor([&](int n) {
    try {
      const sim::Scenario s = sim::parseScenario(m.mutate(valid), "fuzz.yaml");
      ++accepted;
      ASSERT_NO_THROW(sim::validate(s)) << "case " << n;
    } catch (const sim::Error& e) {
      ++rejected;
      ASSERT_EQ(std::string(e.what()).rfind("fuzz.yaml", 0), 0u) << e.what();
    }
  });
  std::printf("scenario yaml: %d cases (seed %llu): %d accepted, %d rejected\n", cases,
              static_cast<unsigned long long>(kSeed + 3), accepted, rejected);
  EXPECT_GT(cases, 50);
  EXPECT_GT(rejected, 0);
}

TEST(RecordingFuzz, TrainingConfigReaderNeverCrashes) {
  std::ifstream in(std::string(DRQN_SOURCE_DIR) + "/data/configs/tiny.yaml");
  const std::string valid((std::istreambuf_iterator<char>(in)), {});
  const fs::path dir = drqn::test::tempDir() / "fuzz_config";
  fs::create_directories(dir);
  const fs::path p = dir / "case.yaml";
  Mutator m(kSeed + 4);
  int accepted = 0, rejected = 0;
  const int cases = fuzzFor([&](int n) {
    {
      std::ofstream f(p, std::ios::binary | std::ios::trunc);
      f << m.mutate(valid);
    }
    try {
      nav::TrainConfig c = nav::TrainConfig::load(p.string());
      c.validate();
      ++accepted;
    } catch (const std::exception& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find(p.string()), std::string::npos) << "case " << n << ": " << e.what();
    }
  });
  std::printf("training config yaml: %d cases (seed %llu): %d accepted, %d rejected\n", cases,
              static_cast<unsigned long long>(kSeed + 4), accepted, rejected);
  EXPECT_GT(cases, 50);
  EXPECT_GT(rejected, 0);
}

TEST(RecordingFuzz, ModelReaderNeverCrashes) {
  // A small model; mutations of its header and of the whole file (the checksum catches most of
  // the latter, the header's fields are read before it).
  rl::NetworkConfig cfg = rl::drqnConfig();
  cfg.convs = {{4, 8, 4}, {4, 4, 2}, {4, 3, 1}};
  cfg.lstm_hidden = 8;
  cfg.fc = {8};
  const fs::path dir = drqn::test::tempDir() / "fuzz_model";
  fs::create_directories(dir);
  const fs::path good = dir / "good.bin";
  rl::saveModel(rl::Network<float>(cfg, 1), good.string(), "note=fuzz\n");
  std::ifstream in(good, std::ios::binary);
  const std::string valid((std::istreambuf_iterator<char>(in)), {});
  const fs::path p = dir / "case.bin";
  Mutator m(kSeed + 5);
  int accepted = 0, rejected = 0;
  const int cases = fuzzFor([&](int n) {
    const std::string head = valid.substr(0, 64);
    const std::string text = n % 2 == 0 ? m.mutate(head) + valid.substr(64) : m.mutate(valid);
    {
      std::ofstream f(p, std::ios::binary | std::ios::trunc);
      f << text;
    }
    try {
      const rl::Network<float> net = rl::loadModel(p.string());
      ++accepted;
      ASSERT_GT(net.parameterCount(), 0u) << "case " << n;
    } catch (const rl::Error& e) {
      ++rejected;
      ASSERT_NE(std::string(e.what()).find(p.string()), std::string::npos) << "case " << n << ": " << e.what();
    }
  });
  std::printf("model: %d cases (seed %llu): %d accepted, %d rejected\n", cases, static_cast<unsigned long long>(kSeed + 5),
              accepted, rejected);
  EXPECT_GT(cases, 50);
  EXPECT_GT(rejected, 0);
}

}  // namespace
}  // namespace drqn

#include "fixtures.hpp"
#include "temp_dir.hpp"

#include <filesystem>
#include <fstream>

namespace drqn::pointcloud::test {
namespace {

namespace fs = std::filesystem;

fs::path tempDir(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / ("drqn_test_io_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string errorOf(const std::string& path) {
  try {
    loadPcd(path);
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(Pcd, RoundTripBinaryAndCompressed) {
  const auto dir = tempDir("roundtrip");
  const Cloud c = uniformCloud(1000, 1);
  for (bool compressed : {false, true}) {
    const std::string path = (dir / (compressed ? "c.pcd" : "b.pcd")).string();
    savePcd(path, c, compressed);
    expectSameCloud(loadPcd(path), c, 0.f);
  }
  savePcd((dir / "empty.pcd").string(), Cloud());
  EXPECT_EQ(loadPcd((dir / "empty.pcd").string()).size(), 0u);
  for (const auto& e : fs::directory_iterator(dir)) {
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
  }
}

TEST(Pcd, ReadsTheRealKinectFrame) {
  const Cloud c = loadPcd(samplePath("kinect/five_people.pcd"));
  EXPECT_EQ(c.width, 640u);
  EXPECT_EQ(c.height, 480u);
}

TEST(Pcd, MissingFileNamesThePath) {
  const std::string msg = errorOf("/nonexistent/cloud.pcd");
  EXPECT_NE(msg.find("/nonexistent/cloud.pcd"), std::string::npos) << msg;
  EXPECT_NE(msg.find("no such file"), std::string::npos) << msg;
}

TEST(Pcd, CorruptAndTruncatedFilesAreClearErrors) {
  const auto dir = tempDir("corrupt");
  const std::string garbage = (dir / "garbage.pcd").string();
  std::ofstream(garbage) << "this is not a point cloud\n\x01\x02\x03";
  EXPECT_NE(errorOf(garbage).find(garbage), std::string::npos);

  const std::string good = (dir / "good.pcd").string();
  savePcd(good, uniformCloud(500, 2));
  const auto size = fs::file_size(good);
  const std::string truncated = (dir / "truncated.pcd").string();
  fs::copy_file(good, truncated);
  fs::resize_file(truncated, size - 1000);
  EXPECT_NE(errorOf(truncated).find(truncated), std::string::npos) << errorOf(truncated);

  const std::string no_xyz = (dir / "no_xyz.pcd").string();
  std::ofstream(no_xyz) << "VERSION .7\nFIELDS a b\nSIZE 4 4\nTYPE F F\nCOUNT 1 1\nWIDTH 1\n"
                           "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2\n";
  EXPECT_NE(errorOf(no_xyz).find("'x'"), std::string::npos) << errorOf(no_xyz);
  EXPECT_NE(errorOf(dir.string()).find("directory"), std::string::npos);

  // a coordinate of another type or size would come back as 0: refused, naming the field
  const std::string double_y = (dir / "double_y.pcd").string();
  std::ofstream(double_y) << "VERSION .7\nFIELDS x y z\nSIZE 4 8 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                             "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(errorOf(double_y).find("field 'y' must be TYPE F, SIZE 4"), std::string::npos) << errorOf(double_y);
  const std::string int_z = (dir / "int_z.pcd").string();
  std::ofstream(int_z) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F I\nCOUNT 1 1 1\nWIDTH 1\n"
                          "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(errorOf(int_z).find("field 'z'"), std::string::npos) << errorOf(int_z);

  // a header announcing far more data than the file holds: refused before PCL allocates it
  for (const char* data : {"binary", "binary_compressed", "ascii"}) {
    const std::string huge = (dir / (std::string("huge_") + data + ".pcd")).string();
    std::ofstream(huge) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 4000000000\n"
                           "HEIGHT 3\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 12000000000\nDATA " << data << "\n1 2 3\n";
    EXPECT_NE(errorOf(huge).find("header is inconsistent"), std::string::npos) << data << ": " << errorOf(huge);
  }
  // ASCII data that is not a number (PCL reads it as 0): refused with its line
  const std::string words = (dir / "words.pcd").string();
  std::ofstream(words) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\n"
                          "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\n1 two 3\n";
  EXPECT_EQ(errorOf(words), words + ": line 12: 'two' is not a number");
  const std::string nan = (dir / "nan.pcd").string();
  std::ofstream(nan) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 2\n"
                        "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 2\nDATA ascii\n1 2 3\nnan nan nan\n";
  EXPECT_EQ(errorOf(nan), "no error");
  const std::string twice = (dir / "twice.pcd").string();
  std::ofstream(twice) << "VERSION .7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1\n"
                          "HEIGHT 1\nVIEWPOINT 0 0 0 1 0 0 0\nPOINTS 4294967296\nPOINTS 1\nDATA ascii\n1 2 3\n";
  EXPECT_NE(errorOf(twice).find("a second POINTS line"), std::string::npos) << errorOf(twice);
}

TEST(Pcd, SavingIntoAMissingDirectoryFailsAndWritesNothing) {
  EXPECT_THROW(savePcd("/nonexistent_dir_drqn/out.pcd", uniformCloud(10, 1)), Error);
  EXPECT_FALSE(fs::exists("/nonexistent_dir_drqn"));
}

}  // namespace
}  // namespace drqn::pointcloud::test

#include "drqn/core/files.hpp"
#include "temp_dir.hpp"


#include <gtest/gtest.h>

#include <fstream>

namespace fs = std::filesystem;
using drqn::core::FileError;
using drqn::core::NamedPath;

namespace {

fs::path fresh(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p) << text; }

std::string read(const fs::path& p) {
  std::ifstream in(p);
  return std::string((std::istreambuf_iterator<char>(in)), {});
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const FileError& e) {
    return e.what();
  }
  return "";
}

std::size_t entries(const fs::path& d) {
  return static_cast<std::size_t>(std::distance(fs::directory_iterator(d), fs::directory_iterator()));
}

}  // namespace

TEST(Files, SameFileSeesThroughDotsSymlinksAndHardLinks) {
  const fs::path d = fresh("same");
  write(d / "a.txt", "a");
  write(d / "b.txt", "b");
  fs::create_symlink(d / "a.txt", d / "link.txt");
  fs::create_hard_link(d / "a.txt", d / "hard.txt");
  const std::string a = (d / "a.txt").string();
  EXPECT_TRUE(drqn::core::sameFile(a, (d / "." / "a.txt").string()));
  EXPECT_TRUE(drqn::core::sameFile(a, (d / ".." / "same" / "a.txt").string()));
  EXPECT_TRUE(drqn::core::sameFile(a, (d / "link.txt").string()));
  EXPECT_TRUE(drqn::core::sameFile((d / "hard.txt").string(), a));
  EXPECT_FALSE(drqn::core::sameFile(a, (d / "b.txt").string()));
  EXPECT_FALSE(drqn::core::sameFile(a, (d / "missing.txt").string()));
  EXPECT_FALSE(drqn::core::sameFile((d / "missing.txt").string(), (d / "missing.txt").string()));
}

TEST(Files, IsWithinComparesWholeComponents) {
  const fs::path d = fresh("within");
  fs::create_directories(d / "run");
  fs::create_directories(d / "run2");
  fs::create_directory_symlink(d / "run", d / "alias");
  EXPECT_TRUE(drqn::core::isWithin((d / "run").string(), (d / "run").string()));
  EXPECT_TRUE(drqn::core::isWithin((d / "run" / "x" / "y.png").string(), (d / "run").string()));
  EXPECT_TRUE(drqn::core::isWithin((d / "alias" / "new.png").string(), (d / "run" / "").string()));
  EXPECT_TRUE(drqn::core::isWithin((d / "run" / ".." / "run" / "a").string(), (d / "alias").string()));
  EXPECT_FALSE(drqn::core::isWithin((d / "run2" / "a").string(), (d / "run").string()));
  EXPECT_FALSE(drqn::core::isWithin(d.string(), (d / "run").string()));
}

TEST(Files, AnOutputThatIsAnInputIsRefusedByName) {
  const fs::path d = fresh("refuse");
  write(d / "cloud.pcd", "x");
  fs::create_symlink(d / "cloud.pcd", d / "alias.png");
  const std::vector<NamedPath> inputs{{"IN", (d / "cloud.pcd").string()}};
  const std::string e = errorOf([&] { drqn::core::refuseInputAsOutput({"OUT", (d / "alias.png").string()}, inputs); });
  EXPECT_NE(e.find("OUT '" + (d / "alias.png").string() + "' is IN '" + (d / "cloud.pcd").string() + "'"),
            std::string::npos)
      << e;
  EXPECT_EQ(errorOf([&] { drqn::core::refuseInputAsOutput({"OUT", (d / "new.png").string()}, inputs); }), "");
  EXPECT_EQ(read(d / "cloud.pcd"), "x");
}

TEST(Files, AnOutputFolderMayNotHoldOrBeInsideAnInput) {
  const fs::path d = fresh("folders");
  fs::create_directories(d / "rec" / "frames");
  write(d / "rec" / "poses.csv", "p");
  write(d / "model.bin", "m");
  const std::vector<NamedPath> inputs{{"--recording", (d / "rec").string()}, {"--model", (d / "model.bin").string()}};
  for (const fs::path& out : {d / "rec", d / "rec" / "frames", d / "rec" / "new", fs::path(d)}) {
    EXPECT_NE(errorOf([&] { drqn::core::refuseFolderHoldingInputs({"--out", out.string()}, inputs); }), "") << out;
  }
  const std::string e = errorOf([&] { drqn::core::refuseFolderHoldingInputs({"--out", (d / "rec" / "frames").string()}, inputs); });
  EXPECT_NE(e.find("--out '" + (d / "rec" / "frames").string() + "' holds or is inside --recording '"), std::string::npos) << e;
  EXPECT_EQ(errorOf([&] { drqn::core::refuseFolderHoldingInputs({"--out", (d / "out").string()}, inputs); }), "");
}

TEST(Files, CheckWritableNamesTheReasonAndLeavesNothing) {
  const fs::path d = fresh("writable");
  EXPECT_NE(errorOf([&] { drqn::core::checkWritable({"--json", d.string()}); }).find("is a folder"), std::string::npos);
  EXPECT_NE(errorOf([&] { drqn::core::checkWritable({"--json", (d / "no" / "x.json").string()}); })
                .find("folder '" + (d / "no").string() + "' does not exist"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { drqn::core::checkWritable({"--json", "/proc/x.json"}); }).find("--json '/proc/x.json'"),
            std::string::npos);
  EXPECT_EQ(errorOf([&] { drqn::core::checkWritable({"--json", (d / "x.json").string()}); }), "");
  EXPECT_EQ(entries(d), 0u);
}

TEST(Files, WriteAtomicallyKeepsTheOldFileOnFailure) {
  const fs::path d = fresh("atomic");
  const std::string p = (d / "out.txt").string();
  write(p, "old");
  EXPECT_THROW(drqn::core::writeAtomically(p,
                                           [](const std::string& tmp) {
                                             std::ofstream(tmp) << "half";
                                             throw std::runtime_error("disk full");
                                           }),
               std::runtime_error);
  EXPECT_EQ(read(p), "old");
  EXPECT_EQ(entries(d), 1u);
  drqn::core::writeAtomically(p, [](const std::string& tmp) { std::ofstream(tmp) << "new"; });
  EXPECT_EQ(read(p), "new");
  EXPECT_EQ(entries(d), 1u);
}

TEST(Files, WriteFileAtomicallyWritesItsPartsAndNamesThePath) {
  const fs::path d = fresh("bytes");
  const std::string p = (d / "out.bin").string();
  drqn::core::writeFileAtomically(p, {"ab", "cd"});
  EXPECT_EQ(read(p), "abcd");
  EXPECT_EQ(entries(d), 1u);
  const std::string missing = (d / "no" / "x.bin").string();
  EXPECT_NE(errorOf([&] { drqn::core::writeFileAtomically(missing, "x"); }).find(missing + ": cannot open"),
            std::string::npos);
  struct ModuleError : std::runtime_error {
    using std::runtime_error::runtime_error;
  };
  EXPECT_THROW(drqn::core::writeFileAtomically<ModuleError>(missing, "x"), ModuleError);
  EXPECT_EQ(entries(d), 1u);
}

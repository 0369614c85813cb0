// drqn-sim record and drqn-run end to end: a recorded simulated episode replayed through the
// Navigator reproduces the recorded actions; bad recordings and arguments are clear errors.
#include "run.hpp"

#include "drqn/nav/control/policy.hpp"
#include "drqn/nav/deploy/recording.hpp"
#include "drqn/rl/serialize.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <opencv2/videoio.hpp>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <sstream>

namespace {

namespace fs = std::filesystem;
using drqn::test::run;

const std::string kRun = DRQN_RUN_EXE;
const std::string kSim = DRQN_SIM_EXE;
const std::string kModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";

fs::path freshDir(const std::string& name) {
  const fs::path d = drqn::test::tempDir() / ("drqn_test_run_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

// Column `col` of every data row of a CSV file.
std::vector<std::string> column(const fs::path& csv, const std::string& col) {
  std::istringstream in(slurp(csv));
  std::string line;
  std::getline(in, line);
  std::size_t k = 0;
  {
    std::istringstream h(line);
    std::string name;
    while (std::getline(h, name, ',') && name != col) ++k;
  }
  std::vector<std::string> out;
  while (std::getline(in, line)) {
    std::istringstream r(line);
    std::string field;
    for (std::size_t i = 0; i <= k; ++i) std::getline(r, field, ',');
    out.push_back(field);
  }
  return out;
}

void replayReproducesTheRecording(const std::string& format, const std::string& model = kModel) {
  const fs::path d = freshDir("replay_" + format + (model == kModel ? "" : "_model"));
  const std::string rec = (d / "rec").string(), out = (d / "out").string();
  const auto r = run(kSim + " record --random 3 --model " + model + " --format " + format + " --max-steps 40 --out " + rec);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_TRUE(fs::exists(d / "rec" / "frames" / ("000000." + format)));
  const auto recorded = column(d / "rec" / "actions.csv", "action");
  ASSERT_GE(recorded.size(), 10u);
  const auto frames = column(d / "rec" / "poses.csv", "frame");
  EXPECT_EQ(frames.size(), recorded.size() + 1);  // the last frame has no action

  const auto p = run(kRun + " --model " + model + " --recording " + rec + " --out " + out + " --strict");
  ASSERT_EQ(p.exit_code, 0) << p.output;
  const std::string n = std::to_string(recorded.size());
  EXPECT_NE(p.output.find("recorded actions: " + n + " of " + n + " reproduced"), std::string::npos) << p.output;
  const auto replayed = column(d / "out" / "commands.csv", "action");
  ASSERT_EQ(replayed.size(), frames.size());
  for (std::size_t i = 0; i < recorded.size(); ++i) EXPECT_EQ(replayed[i], recorded[i]) << "frame " << i;
  // A costmap per accepted frame and one video frame per recorded frame.
  EXPECT_TRUE(fs::exists(d / "out" / "costmaps" / "000000.png"));
  cv::VideoCapture video((d / "out" / "run.avi").string());
  ASSERT_TRUE(video.isOpened());
  int count = 0;
  cv::Mat img;
  while (video.read(img)) ++count;
  EXPECT_EQ(count, static_cast<int>(frames.size()));
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator()), 2);  // rec and out: no temporary left
}

TEST(DrqnRun, HelpExitsZero) {
  const auto r = run(kRun + " --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find("--recording"), std::string::npos);
  EXPECT_NE(r.output.find("--goal"), std::string::npos);
  const auto s = run(kSim + " record --help");
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_NE(s.output.find("--format"), std::string::npos);
}

TEST(DrqnRun, ReplayOfPcdRecordingReproducesTheActions) { replayReproducesTheRecording("pcd"); }
TEST(DrqnRun, ReplayOfDepthPngRecordingReproducesTheActions) { replayReproducesTheRecording("png"); }
// The shipped weights with waypoint steering in their metadata: drqn-sim record and the
// Navigator steer them alike.
TEST(DrqnRun, ReplayOfAModelSteeredByWaypointsReproducesTheActions) {
  namespace nav = drqn::nav;
  namespace rl = drqn::rl;
  const fs::path d = freshDir("waypoint_model");
  const rl::Container c = rl::readContainer(kModel, rl::FileKind::Model);
  std::string metadata = c.metadata;
  if (metadata.find("waypoints=1") == std::string::npos) {
    nav::WaypointConfig w;
    w.enabled = true;
    metadata += nav::waypointMetadata(w);
  }
  const std::string model = (d / "steered.bin").string();
  rl::saveModel(rl::loadModel(kModel), model, metadata);
  ASSERT_TRUE(nav::ModelPolicy::load(model).info().waypoints.enabled);
  replayReproducesTheRecording("pcd", model);
}

// A user's folder: no recording.yaml, no actions.csv, stamps and a dropped frame of their own.
TEST(DrqnRun, UserFolderWithGoalOnTheCommandLine) {
  const fs::path d = freshDir("user");
  const std::string rec = (d / "rec").string();
  ASSERT_EQ(run(kSim + " record --random 3 --greedy --max-steps 6 --out " + rec).exit_code, 0);
  fs::remove(d / "rec" / "recording.yaml");
  fs::remove(d / "rec" / "actions.csv");
  fs::remove(d / "rec" / "scenario.yaml");
  // Keep frames 0, 1, 3, 4 (frame 2 dropped) with only the required columns.
  const auto stamps = column(d / "rec" / "poses.csv", "stamp_s"), files = column(d / "rec" / "poses.csv", "file");
  const auto xs = column(d / "rec" / "poses.csv", "x_m"), ys = column(d / "rec" / "poses.csv", "y_m");
  const auto yaws = column(d / "rec" / "poses.csv", "yaw_rad");
  {
    std::ofstream f(d / "rec" / "poses.csv");
    f << "file,stamp_s,x_m,y_m,yaw_rad\n";
    for (int i : {0, 1, 3, 4}) f << files[i] << "," << stamps[i] << "," << xs[i] << "," << ys[i] << "," << yaws[i] << "\n";
  }
  const std::string out = (d / "out").string();
  const auto none = run(kRun + " --model " + kModel + " --recording " + rec + " --out " + out);
  EXPECT_EQ(none.exit_code, 1);
  EXPECT_NE(none.output.find("no goal"), std::string::npos) << none.output;
  const auto r = run(kRun + " --model " + kModel + " --recording " + rec + " --out " + out + " --goal 1.775,3.027");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("status: ok 4"), std::string::npos) << r.output;
  EXPECT_EQ(column(d / "out" / "commands.csv", "dropped_frames"), (std::vector<std::string>{"0", "0", "1", "0"}));
  // The output folder is not overwritten without --overwrite.
  const auto again = run(kRun + " --model " + kModel + " --recording " + rec + " --out " + out + " --goal 1,1");
  EXPECT_EQ(again.exit_code, 1);
  EXPECT_NE(again.output.find("exists"), std::string::npos) << again.output;
  EXPECT_EQ(run(kRun + " --model " + kModel + " --recording " + rec + " --out " + out + " --goal 1,1 --overwrite --no-video").exit_code, 0);
  EXPECT_FALSE(fs::exists(d / "out" / "run.avi"));
}

TEST(DrqnRun, BadInputIsAOneLineError) {
  const fs::path d = freshDir("bad");
  const std::string rec = (d / "rec").string(), out = (d / "out").string();
  ASSERT_EQ(run(kSim + " record --random 3 --actions 24,24,3 --max-steps 3 --out " + rec).exit_code, 0);
  auto expectError = [&](const std::string& args, const std::string& part) {
    const auto r = run(kRun + " " + args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(part), std::string::npos) << args << "\n" << r.output;
    EXPECT_FALSE(fs::exists(out));
  };
  expectError("--model " + kModel + " --recording " + (d / "nothing").string() + " --out " + out, "not a folder");
  expectError("--model " + (d / "none.bin").string() + " --recording " + rec + " --out " + out, "none.bin");
  expectError("--model " + kModel + " --recording " + rec + " --out " + out + " --goal 1", "--goal");
  expectError("--model " + kModel + " --recording " + rec + " --out " + out + " --config " + (d / "no.yaml").string(), "no.yaml");
  std::string poses = slurp(d / "rec" / "poses.csv");
  {
    std::string bad = poses;
    bad.replace(bad.find(",0,0\n"), 5, ",0,zero\n");  // the first row's w_radps
    std::ofstream(d / "rec" / "poses.csv") << bad;
  }
  expectError("--model " + kModel + " --recording " + rec + " --out " + out, "poses.csv:2 (column w_radps)");
  std::ofstream(d / "rec" / "poses.csv") << poses;
  fs::remove(d / "rec" / "frames" / "000001.pcd");
  expectError("--model " + kModel + " --recording " + rec + " --out " + out, "000001.pcd");
  // drqn-sim record refuses an existing folder and needs a policy.
  const auto exists = run(kSim + " record --random 3 --greedy --out " + rec);
  EXPECT_EQ(exists.exit_code, 1);
  EXPECT_NE(exists.output.find("exists"), std::string::npos) << exists.output;
  const auto nopolicy = run(kSim + " record --random 3 --out " + (d / "rec2").string());
  EXPECT_EQ(nopolicy.exit_code, 1);
  EXPECT_NE(nopolicy.output.find("--model FILE, --greedy or --actions"), std::string::npos) << nopolicy.output;
  EXPECT_FALSE(fs::exists(d / "rec2"));
}

}  // namespace

// drqn_ros_node against a real roscore: the test process starts roscore on a private port of
// 127.0.0.1 (ROS_HOME and ROS_LOG_DIR in a temporary folder), starts the node (directly, or
// through the launch file), plays the simulator's camera clouds and odometry into it, and
// checks that the Twist, the OccupancyGrid and the Image it publishes are what an in-process
// drqn::Navigator computes for the same messages, and that stale odometry gives a stop.
// Every wait is bounded; every process it started is ended, by pid, before it exits.
#include "process.hpp"

#include "drqn/nav/deploy/navigator.hpp"
#include "drqn/sim/env.hpp"
#include "drqn_ros/conversions.hpp"
#include "drqn_ros/sync.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/OccupancyGrid.h>
#include <nav_msgs/Odometry.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/PointCloud2.h>
#include <std_msgs/String.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iomanip>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace drqn::rosnode::test {
namespace {

namespace fs = std::filesystem;

const std::string kModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";
constexpr const char* kTokenName = "DRQN_ROS_TEST_TOKEN";
constexpr double kStartTimeout = 30.0;  // s: roscore, node start-up and connections
constexpr double kReplyTimeout = 10.0;  // s: one Navigator update, far above its cost
constexpr double kStampOffset = 100.0;  // s added to the simulator's time (ROS time 0 means "unset")

/// A free TCP port on 127.0.0.1 (bound to port 0, then released).
int freePort() {
  const int s = socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  addr.sin_port = 0;
  if (s < 0 || bind(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    if (s >= 0) close(s);
    throw std::runtime_error("cannot bind a socket on 127.0.0.1");
  }
  socklen_t len = sizeof addr;
  getsockname(s, reinterpret_cast<sockaddr*>(&addr), &len);
  close(s);
  return ntohs(addr.sin_port);
}

/// True once something accepts TCP connections on 127.0.0.1:port while `owner` runs; false
/// if `owner` exits first or `timeout_s` passes.
bool waitForListener(int port, Child& owner, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (!owner.running()) return false;
    const int s = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    const bool ok = s >= 0 && connect(s, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
    if (s >= 0) close(s);
    if (ok) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

/// Spins the test's callbacks until `done` holds or `timeout_s` passes (wall time).
bool spinUntil(const std::function<bool()>& done, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (!done()) {
    if (std::chrono::steady_clock::now() > deadline || !ros::ok()) return false;
    ros::spinOnce();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

std::string seconds(double t) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(9) << t;
  return os.str();
}

/// The value of `key=` in a status line ("" if absent; quoted values unquoted).
std::string field(const std::string& line, const std::string& key) {
  const std::string k = " " + key + "=";
  const std::size_t p = line.find(k);
  if (p == std::string::npos) return "";
  std::istringstream in(line.substr(p + k.size()));
  std::string v;
  if (in.peek() == '"') {
    in >> std::quoted(v);
  } else {
    in >> v;
  }
  return v;
}

std::string firstWord(const std::string& line) { return line.substr(0, line.find(' ')); }

/// One simulator step as messages, and as the node decodes them.
struct Frame {
  nav_msgs::Odometry odom_msg;
  sensor_msgs::PointCloud2 cloud_msg;
  Odometry odom;                           ///< odometryFromMsg(odom_msg)
  pcl::PointCloud<pcl::PointXYZ> cloud;    ///< cloudFromMsg(cloud_msg)
  double stamp = 0.0;                      ///< the cloud's stamp, s
};

/// The environment's odometry and camera cloud, stamped kStampOffset + env.time() (the cloud
/// `cloud_delay_s` later).
Frame frameOf(const sim::Env& env, double cloud_delay_s = 0.0) {
  Frame f;
  const double t = kStampOffset + env.time();
  const Odometry o{env.pose().x_m, env.pose().y_m, env.pose().yaw_rad, env.velocity().v_mps,
                   env.velocity().w_radps, t};
  f.odom_msg = odometryToMsg(o, "odom", "base_link");
  f.odom = odometryFromMsg(f.odom_msg);
  std_msgs::Header h;
  h.frame_id = "camera_depth_optical_frame";
  h.stamp = ros::Time(t + cloud_delay_s);
  cloudToMsg(env.lastCameraCloud(), h, f.cloud_msg);
  cloudFromMsg(f.cloud_msg, f.cloud);
  f.stamp = f.cloud_msg.header.stamp.toSec();
  return f;
}

struct Episode {
  std::vector<int> actions;
  bool success = false;
};

/// An episode of the environment driven by an in-process Navigator on the same decoded
/// messages as the node gets (no ROS): the reference run.
Episode inProcess(const sim::EnvConfig& cfg, const std::string& nav_cfg_path, std::uint64_t seed) {
  sim::Env env(cfg);
  Navigator nav(kModel, NavigatorConfig::load(nav_cfg_path));
  env.reset(seed);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  Episode e;
  while (!env.episodeOver()) {
    const Frame f = frameOf(env);
    const NavResult r = nav.update(f.cloud, f.odom, goal, f.stamp);
    if (r.diag.status != NavStatus::Ok) break;
    e.actions.push_back(r.diag.action);
    e.success = env.step(r.diag.action).info.success;
  }
  return e;
}

/// roscore on a private port for the whole test process, and ros::init against it.
class RosEnvironment : public ::testing::Environment {
 public:
  void SetUp() override {
    char tmpl[] = "/tmp/drqn_ros_test.XXXXXX";
    const char* dir = mkdtemp(tmpl);
    ASSERT_NE(dir, nullptr) << "mkdtemp failed";
    tmp_ = dir;
    token_ = "pid" + std::to_string(getpid());
    setenv("ROS_IP", "127.0.0.1", 1);
    unsetenv("ROS_HOSTNAME");
    setenv("ROS_HOME", (tmp_ / "ros_home").c_str(), 1);
    setenv("ROS_LOG_DIR", (tmp_ / "log").c_str(), 1);
    setenv(kTokenName, token_.c_str(), 1);
    // The build tree's package layout, for roslaunch (ros/CMakeLists.txt).
    const std::string pkg_path = std::string(DRQN_ROS_DEVEL_DIR) + "/share";
    setenv("ROS_PACKAGE_PATH", pkg_path.c_str(), 1);
    const char* prefix = std::getenv("CMAKE_PREFIX_PATH");
    const std::string prefix_path =
        std::string(DRQN_ROS_DEVEL_DIR) + (prefix && *prefix ? std::string(":") + prefix : "");
    setenv("CMAKE_PREFIX_PATH", prefix_path.c_str(), 1);
    fs::create_directories(tmp_ / "ros_home");
    fs::create_directories(tmp_ / "log");

    // A free port can be taken again before roscore binds it: then roscore exits, and the next
    // attempt takes another port. ros::init reads ROS_MASTER_URI once, so this comes first.
    std::string uri;
    bool listening = false;
    for (int attempt = 0; attempt < 3 && !listening; ++attempt) {
      roscore_.stop(SIGINT, 10.0);
      port_ = freePort();
      uri = "http://127.0.0.1:" + std::to_string(port_);
      setenv("ROS_MASTER_URI", uri.c_str(), 1);
      roscore_.start({DRQN_ROSCORE_EXE, "-p", std::to_string(port_)},
                     (tmp_ / ("roscore" + std::to_string(attempt) + ".log")).string());
      listening = waitForListener(port_, roscore_, kStartTimeout);
    }
    ASSERT_TRUE(listening) << "roscore did not come up on a free port in 3 attempts; last log:\n"
                           << roscore_.log();
    int argc = 1;
    char name[] = "drqn_ros_node_test";
    char* argv[] = {name, nullptr};
    ros::init(argc, argv, "drqn_ros_node_test",
              ros::init_options::AnonymousName | ros::init_options::NoSigintHandler);
    const bool up = spinUntil([] { return ros::master::check(); }, kStartTimeout);
    ASSERT_TRUE(up) << "no ROS master at " << uri << " after " << kStartTimeout << " s; roscore log:\n"
                    << roscore_.log();
    // The master on that port must be the one this process started.
    XmlRpc::XmlRpcValue args, result, payload;
    args[0] = ros::this_node::getName();
    ASSERT_TRUE(ros::master::execute("getPid", args, result, payload, true)) << "getPid failed";
    const pid_t master_pid = static_cast<int>(payload);
    const std::vector<pid_t> ours = processesWithEnv(kTokenName, token_);
    ASSERT_NE(std::find(ours.begin(), ours.end(), master_pid), ours.end())
        << "the master at " << uri << " (pid " << master_pid << ") was not started by this test";
    nh_ = std::make_unique<ros::NodeHandle>();
  }

  void TearDown() override {
    nh_.reset();
    if (ros::isInitialized()) ros::shutdown();
    roscore_.stop(SIGINT, 20.0);
    const std::size_t left = endProcessesWithEnv(kTokenName, token_);
    EXPECT_EQ(left, 0u) << "processes left running after roscore stopped (ended now)";
    std::error_code ec;
    fs::remove_all(tmp_, ec);
  }

  static RosEnvironment* instance;
  const fs::path& tmp() const { return tmp_; }
  const std::string& token() const { return token_; }
  ros::NodeHandle& nh() { return *nh_; }

 private:
  fs::path tmp_;
  std::string token_;
  int port_ = 0;
  Child roscore_;
  std::unique_ptr<ros::NodeHandle> nh_;
};

RosEnvironment* RosEnvironment::instance = static_cast<RosEnvironment*>(
    ::testing::AddGlobalTestEnvironment(new RosEnvironment));

/// What the test sends and what it hears back from one node named /drqn_navigator.
class NodeTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(ros::isInitialized() && ros::master::check()) << "no ROS master";
    env_cfg_.scenario.family = sim::Family::Random;
    env_cfg_.scenario.level = env_cfg_.scenario.random.finalLevel();
    nav_cfg_path_ = (RosEnvironment::instance->tmp() / "navigator.yaml").string();
    std::ofstream(nav_cfg_path_) << NavigatorConfig::fromSensing(env_cfg_, env_cfg_.reward.goal_tolerance_m).toYaml();
    // The reference reads the same file as the node.
    ref_ = std::make_unique<Navigator>(kModel, NavigatorConfig::load(nav_cfg_path_));

    ros::NodeHandle& nh = RosEnvironment::instance->nh();
    cloud_pub_ = nh.advertise<sensor_msgs::PointCloud2>("camera/depth/points", 2);
    odom_pub_ = nh.advertise<nav_msgs::Odometry>("odom", 10);
    goal_pub_ = nh.advertise<geometry_msgs::PoseStamped>("move_base_simple/goal", 1, /*latch=*/true);
    twist_sub_ = nh.subscribe<geometry_msgs::Twist>(
        "cmd_vel", 100, [this](const geometry_msgs::Twist::ConstPtr& m) { twists_.push_back(*m); });
    status_sub_ = nh.subscribe<std_msgs::String>(
        "drqn_navigator/status", 100,
        [this](const std_msgs::String::ConstPtr& m) { statuses_.push_back(m->data); });
    grid_sub_ = nh.subscribe<nav_msgs::OccupancyGrid>(
        "drqn_navigator/costmap", 10,
        [this](const nav_msgs::OccupancyGrid::ConstPtr& m) { grids_.push_back(*m); });
    image_sub_ = nh.subscribe<sensor_msgs::Image>(
        "drqn_navigator/costmap_image", 10,
        [this](const sensor_msgs::Image::ConstPtr& m) { images_.push_back(*m); });
  }

  void TearDown() override {
    node_.stop(SIGINT, 10.0);
    cloud_pub_.shutdown();
    odom_pub_.shutdown();
    goal_pub_.shutdown();
    twist_sub_.shutdown();
    status_sub_.shutdown();
    grid_sub_.shutdown();
    image_sub_.shutdown();
  }

  std::string logPath(const std::string& name) const {
    return (RosEnvironment::instance->tmp() / (name + ".log")).string();
  }

  /// Starts the node executable with private parameters `_name:=value`.
  /// Without a `_stale_after` among them the cloud watchdog is off: the tests pace the clouds by
  /// their own work.
  void startNode(const std::vector<std::string>& params) {
    std::vector<std::string> argv = {DRQN_ROS_NODE_EXE, "__name:=drqn_navigator",
                                     "_model:=" + kModel, "_config:=" + nav_cfg_path_};
    bool watchdog = false;
    for (const auto& p : params) watchdog |= p.rfind("_stale_after:=", 0) == 0;
    if (!watchdog) argv.push_back("_stale_after:=0");
    argv.insert(argv.end(), params.begin(), params.end());
    node_.start(argv, logPath("node"));
  }

  /// Starts the node through the launch file.
  void launchNode(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {DRQN_ROSLAUNCH_EXE, "drqn_ros", "drqn_navigator.launch",
                                     "model:=" + kModel, "config:=" + nav_cfg_path_};
    argv.insert(argv.end(), args.begin(), args.end());
    node_.start(argv, logPath("roslaunch"));
  }

  /// Waits for both directions of every connection, then sends the goal and waits for the node
  /// to acknowledge it.
  void connectAndSendGoal(const Goal& goal) {
    const bool connected = spinUntil(
        [&] {
          return cloud_pub_.getNumSubscribers() > 0 && odom_pub_.getNumSubscribers() > 0 &&
                 goal_pub_.getNumSubscribers() > 0 && twist_sub_.getNumPublishers() > 0 &&
                 status_sub_.getNumPublishers() > 0 && grid_sub_.getNumPublishers() > 0 &&
                 image_sub_.getNumPublishers() > 0;
        },
        kStartTimeout);
    ASSERT_TRUE(connected) << "the node did not connect within " << kStartTimeout << " s; its log:\n"
                           << node_.log();
    geometry_msgs::PoseStamped g;
    g.header.frame_id = "odom";
    g.header.stamp = ros::Time(kStampOffset);
    g.pose.position.x = goal.x;
    g.pose.position.y = goal.y;
    g.pose.orientation.w = 1.0;
    goal_pub_.publish(g);
    const bool acked = spinUntil(
        [&] {
          for (const auto& s : statuses_) {
            if (firstWord(s) == "goal_received") return true;
          }
          return false;
        },
        kReplyTimeout);
    ASSERT_TRUE(acked) << "no goal_received status; node log:\n" << node_.log();
  }

  /// The status line of the update at `stamp` (waits for it and for one more Twist).
  std::string awaitUpdate(double stamp, std::size_t twists_before) {
    const std::string want = seconds(stamp);
    std::string found;
    const bool ok = spinUntil(
        [&] {
          if (found.empty()) {
            for (const auto& s : statuses_) {
              if (field(s, "stamp") == want) found = s;
            }
          }
          return !found.empty() && twists_.size() > twists_before;
        },
        kReplyTimeout);
    EXPECT_TRUE(ok) << "no update for the cloud at " << want << " within " << kReplyTimeout
                    << " s; node log:\n" << node_.log();
    return found;
  }

  /// A grid (or image) with this stamp, waiting for it.
  template <typename Msg>
  const Msg* awaitStamped(const std::deque<Msg>& q, double stamp) {
    const Msg* got = nullptr;
    spinUntil(
        [&] {
          for (const auto& m : q) {
            if (m.header.stamp == ros::Time(stamp)) got = &m;
          }
          return got != nullptr;
        },
        kReplyTimeout);
    return got;
  }

  /// Sends frameOf(env, cloud_delay_s) (without its odometry when `send_odometry` is false;
  /// the odometry `odometry_after_s` after the cloud when that is >= 0).
  /// Returns the reference's result for the messages as the node decodes them, and checks the
  /// node's Twist, status, grid and image against it.
  NavResult playStep(const sim::Env& env, const Goal& goal, double cloud_delay_s = 0.0,
                     bool send_odometry = true, double odometry_after_s = -1.0) {
    const Frame f = frameOf(env, cloud_delay_s);
    if (send_odometry) last_odom_ = f.odom;
    const double stamp = f.stamp;
    const std::size_t before = twists_.size();
    if (odometry_after_s >= 0.0) {
      // The cloud first: the node must hold it until its odometry comes.
      cloud_pub_.publish(f.cloud_msg);
      spinUntil([] { return false; }, odometry_after_s);
      EXPECT_EQ(twists_.size(), before) << "the node did not wait for the cloud's odometry";
      odom_pub_.publish(f.odom_msg);
    } else {
      if (send_odometry) odom_pub_.publish(f.odom_msg);
      cloud_pub_.publish(f.cloud_msg);
    }
    const NavResult ref = ref_->update(f.cloud, last_odom_, goal, stamp);

    const std::string status = awaitUpdate(stamp, before);
    if (status.empty() || twists_.size() <= before) return ref;
    const geometry_msgs::Twist& tw = twists_[before];
    EXPECT_EQ(tw.linear.x, ref.command.v) << status;
    EXPECT_EQ(tw.angular.z, ref.command.omega) << status;
    EXPECT_EQ(tw.linear.y, 0.0);
    EXPECT_EQ(tw.angular.x, 0.0);
    EXPECT_EQ(firstWord(status), toString(ref.diag.status)) << status;
    if (!field(status, "ms_total").empty()) node_ms_.push_back(std::stod(field(status, "ms_total")));
    EXPECT_EQ(field(status, "action"), std::to_string(ref.diag.action)) << status;
    EXPECT_EQ(field(status, "points_in"), std::to_string(ref.diag.points_in)) << status;
    EXPECT_EQ(field(status, "points_kept"), std::to_string(ref.diag.points_kept)) << status;

    if (!ref.diag.costmap.empty()) {
      const nav_msgs::OccupancyGrid* grid = awaitStamped(grids_, stamp);
      const sensor_msgs::Image* image = awaitStamped(images_, stamp);
      EXPECT_NE(grid, nullptr) << "no costmap grid at " << seconds(stamp);
      EXPECT_NE(image, nullptr) << "no costmap image at " << seconds(stamp);
      if (grid) {
        nav_msgs::OccupancyGrid expected;
        const Odometry& po = last_odom_;
        costmapToOccupancyGrid(ref.diag.costmap, ref_->config().costmap.resolution_m, po.x, po.y,
                               po.yaw, grid->header, expected);
        EXPECT_EQ(grid->header.frame_id, "odom");
        EXPECT_EQ(grid->info.width, expected.info.width);
        EXPECT_EQ(grid->info.origin.position.x, expected.info.origin.position.x);
        EXPECT_EQ(grid->info.origin.position.y, expected.info.origin.position.y);
        EXPECT_TRUE(grid->data == expected.data) << "grid differs at " << seconds(stamp);
      }
      if (image) {
        const std::vector<std::uint8_t> expected(ref.diag.costmap.datastart, ref.diag.costmap.dataend);
        EXPECT_EQ(image->encoding, "mono8");
        EXPECT_EQ(image->header.frame_id, "base_link");
        EXPECT_TRUE(image->data == expected) << "image differs at " << seconds(stamp);
      }
    }
    return ref;
  }

  sim::EnvConfig env_cfg_;
  std::string nav_cfg_path_;
  std::unique_ptr<Navigator> ref_;
  Odometry last_odom_;
  Child node_;
  ros::Publisher cloud_pub_, odom_pub_, goal_pub_;
  ros::Subscriber twist_sub_, status_sub_, grid_sub_, image_sub_;
  std::deque<geometry_msgs::Twist> twists_;
  std::deque<std::string> statuses_;
  std::deque<nav_msgs::OccupancyGrid> grids_;
  std::deque<sensor_msgs::Image> images_;
  std::vector<double> node_ms_;  ///< ms_total of the node's updates
};

// Closed loop through ROS: the environment moves by the action of the reference Navigator,
// whose command must be exactly the Twist the node published for the same messages, on a whole
// episode to the goal (the first seed of the evaluation level on which the in-process run
// succeeds: searched, so that a retrained model still finds one), then the stop at the goal.
TEST_F(NodeTest, TwistEqualsTheNavigatorsCommandOnAnEpisodeToTheGoal) {
  std::uint64_t seed = 0;
  Episode expected;
  for (; seed < 30; ++seed) {
    expected = inProcess(env_cfg_, nav_cfg_path_, seed);
    if (expected.success) break;
  }
  ASSERT_TRUE(expected.success) << "the in-process Navigator reached no goal in 30 seeds";
  startNode({"_odom_wait:=5.0"});
  sim::Env env(env_cfg_);
  env.reset(seed);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  ASSERT_NO_FATAL_FAILURE(connectAndSendGoal(goal));
  Episode got;
  while (!env.episodeOver() && !HasFailure()) {
    const NavResult ref = playStep(env, goal);
    ASSERT_EQ(ref.diag.status, NavStatus::Ok) << ref.diag.message;
    got.actions.push_back(ref.diag.action);
    got.success = env.step(ref.diag.action).info.success;
  }
  EXPECT_EQ(got.actions, expected.actions) << "seed " << seed;
  EXPECT_TRUE(got.success);
  // At the goal: the Navigator's GoalReached and its stop, through the node.
  const NavResult last = playStep(env, goal);
  EXPECT_EQ(last.diag.status, NavStatus::GoalReached);
  ASSERT_EQ(twists_.size(), got.actions.size() + 1);
  EXPECT_EQ(twists_.back().linear.x, 0.0);
  EXPECT_EQ(twists_.back().angular.z, 0.0);
  std::vector<double> ms = node_ms_;
  ASSERT_EQ(ms.size(), twists_.size()) << "a status line without ms_total";
  std::sort(ms.begin(), ms.end());
  std::printf("seed %llu: %zu updates through the node to the goal; Navigator update in the node "
              "%.2f ms median, %.2f ms max\n",
              static_cast<unsigned long long>(seed), twists_.size(), ms[ms.size() / 2], ms.back());
}

// A cloud 1 s after the last odometry (stale_odometry is 0.5 s): after ~odom_wait the node
// updates with the old odometry, and the Navigator's stop comes out on cmd_vel.
TEST_F(NodeTest, StaleOdometryGivesAStop) {
  startNode({"_odom_wait:=1.0"});
  sim::Env env(env_cfg_);
  env.reset(7);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  ASSERT_NO_FATAL_FAILURE(connectAndSendGoal(goal));
  NavResult r = playStep(env, goal);
  ASSERT_EQ(r.diag.status, NavStatus::Ok);
  ASSERT_TRUE(r.command.v != 0.0 || r.command.omega != 0.0) << "the first command is already a stop";
  env.step(r.diag.action);
  // The simulator is 0.2 s on; the cloud comes 0.8 s after that, 1.0 s after the odometry.
  r = playStep(env, goal, /*cloud_delay_s=*/0.8, /*send_odometry=*/false);
  EXPECT_EQ(r.diag.status, NavStatus::StaleOdometry) << r.diag.message;
  ASSERT_FALSE(twists_.empty());
  EXPECT_EQ(twists_.back().linear.x, 0.0);
  EXPECT_EQ(twists_.back().angular.z, 0.0);
}

// Odometry that comes 0.3 s after its cloud: the cloud waits for it (~odom_wait 5 s) and is
// paired with it, not with the previous one.
TEST_F(NodeTest, CloudWaitsForItsOdometry) {
  startNode({"_odom_wait:=5.0"});
  sim::Env env(env_cfg_);
  env.reset(7);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  ASSERT_NO_FATAL_FAILURE(connectAndSendGoal(goal));
  for (int k = 0; k < 3 && !HasFailure(); ++k) {
    const NavResult r = playStep(env, goal, 0.0, true, /*odometry_after_s=*/0.3);
    ASSERT_EQ(r.diag.status, NavStatus::Ok) << r.diag.message;
    env.step(r.diag.action);
  }
  EXPECT_EQ(twists_.size(), 3u);
}

// Clouds stop coming while the robot moves: after ~stale_after (0.5 s) the node stops it,
// status no_cloud, once; the next cloud drives again.
TEST_F(NodeTest, NoCloudForStaleAfterStopsTheRobot) {
  startNode({"_odom_wait:=5.0", "_stale_after:=0.5"});
  sim::Env env(env_cfg_);
  env.reset(7);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  ASSERT_NO_FATAL_FAILURE(connectAndSendGoal(goal));
  const NavResult r = playStep(env, goal);
  ASSERT_EQ(r.diag.status, NavStatus::Ok);
  ASSERT_TRUE(r.command.v != 0.0 || r.command.omega != 0.0) << "the first command is already a stop";
  const std::size_t before = twists_.size();
  const bool stopped = spinUntil(
      [&] {
        for (const auto& s : statuses_)
          if (firstWord(s) == "no_cloud") return twists_.size() > before;
        return false;
      },
      5.0);
  ASSERT_TRUE(stopped) << "no stop within 5 s; node log:\n" << node_.log();
  EXPECT_EQ(twists_.back().linear.x, 0.0);
  EXPECT_EQ(twists_.back().angular.z, 0.0);
  // One stop, not one per check.
  spinUntil([] { return false; }, 1.0);
  EXPECT_EQ(twists_.size(), before + 1);
}

// A cloud with no odometry ever received: a stop, status no_odometry.
TEST_F(NodeTest, NoOdometryGivesAStop) {
  startNode({"_odom_wait:=0.5"});
  sim::Env env(env_cfg_);
  env.reset(7);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  ASSERT_NO_FATAL_FAILURE(connectAndSendGoal(goal));
  std_msgs::Header h;
  h.frame_id = "camera_depth_optical_frame";
  h.stamp = ros::Time(kStampOffset);
  sensor_msgs::PointCloud2 msg;
  cloudToMsg(env.lastCameraCloud(), h, msg);
  cloud_pub_.publish(msg);
  const std::string status = awaitUpdate(kStampOffset, 0);
  EXPECT_EQ(firstWord(status), "no_odometry") << status;
  ASSERT_EQ(twists_.size(), 1u);
  EXPECT_EQ(twists_[0].linear.x, 0.0);
  EXPECT_EQ(twists_[0].angular.z, 0.0);
}

// The launch file starts the same node (found by roslaunch in the build tree's package layout),
// which answers like the reference.
TEST_F(NodeTest, LaunchFileStartsTheNode) {
  launchNode({"odom_wait:=5.0", "stale_after:=0", "output:=log"});
  sim::Env env(env_cfg_);
  env.reset(7);
  const Goal goal{env.scenario().goal_x_m, env.scenario().goal_y_m};
  ASSERT_NO_FATAL_FAILURE(connectAndSendGoal(goal));
  for (int k = 0; k < 3 && !HasFailure(); ++k) {
    const NavResult r = playStep(env, goal);
    ASSERT_EQ(r.diag.status, NavStatus::Ok) << r.diag.message;
    env.step(r.diag.action);
  }
  EXPECT_EQ(twists_.size(), 3u);
}

}  // namespace
}  // namespace drqn::rosnode::test

/// @file test_navigator_faults.cpp  The Navigator under a faulty robot: a recorded episode (the
/// simulator's camera clouds, odometry and stamps) replayed with faults injected, each alone and
/// in seeded random combinations. For every fault: nothing throws, a frame that is not used
/// gives a stop naming the fault, and the Navigator is back to `ok` once the fault ends.
#include "drqn/nav/deploy/navigator.hpp"
#include "drqn/nav/control/policy.hpp"
#include "drqn/sim/env.hpp"
#include "drqn/sim/scenario.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

using namespace drqn;

namespace {

using Cloud = pcl::PointCloud<pcl::PointXYZ>;

const std::string kModel = std::string(DRQN_SOURCE_DIR) + "/data/models/drqn.bin";

struct Frame {
  Cloud cloud;
  Odometry odom;
  double stamp = 0;
};

// 40 frames of a straight-to-goal drive past a desk, a box and a table, as a robot would
// deliver them (the goal is 10 m away: 40 steps do not reach it).
struct Recording {
  sim::EnvConfig env;
  std::vector<Frame> frames;
  Goal goal;
};

const Recording& recording() {
  static const Recording rec = [] {
    Recording r;
    r.env.scenario.fixed = sim::parseScenario(
        "format: drqn-scenario/1\narena: {size: [12, 8]}\nstart: {x: -5, y: 0}\ngoal: {x: 5, y: 0}\n"
        "obstacles:\n"
        "  - {type: desk, center: [-2.5, 1.3], size: [1.2, 0.6]}\n"
        "  - {type: box, center: [-1.5, -1.4], size: [0.5, 0.5], height: 0.8}\n"
        "  - {type: round_table, center: [0.5, 1.5], radius: 0.4}\n",
        "faults.yaml");
    sim::Env env(r.env);
    sim::Observation obs = env.reset(0);
    r.goal = {env.scenario().goal_x_m, env.scenario().goal_y_m};
    nav::GreedyGoalPolicy greedy;
    for (int k = 0; k < 40; ++k) {
      const sim::Pose2D p = env.pose();
      const sim::Velocity v = env.velocity();
      r.frames.push_back({env.lastCameraCloud(), Odometry{p.x_m, p.y_m, p.yaw_rad, v.v_mps, v.w_radps, env.time()},
                          env.time()});
      const sim::StepResult s = env.step(greedy.act(obs));
      obs = s.observation;
      if (s.terminated || s.truncated) break;
    }
    return r;
  }();
  return rec;
}

NavigatorConfig config() { return NavigatorConfig::fromSensing(recording().env, recording().env.reward.goal_tolerance_m); }

bool isStop(const NavResult& r) { return r.command.v == 0.0 && r.command.omega == 0.0; }

// Replays the recording through `nav`, frame k transformed by `fault(k, frame)` (which may
// return false to drop it), and returns every result in order.
std::vector<NavResult> replay(Navigator& nav, const std::function<bool(int, Frame&, Goal&)>& fault) {
  std::vector<NavResult> out;
  const Recording& rec = recording();
  for (int k = 0; k < static_cast<int>(rec.frames.size()); ++k) {
    Frame f = rec.frames[static_cast<std::size_t>(k)];
    Goal g = rec.goal;
    if (!fault(k, f, g)) continue;
    EXPECT_NO_THROW(out.push_back(nav.update(f.cloud, f.odom, g, f.stamp))) << "frame " << k;
  }
  return out;
}

// Every result is either ok/goal_reached or a stop; the statuses seen.
void expectSafe(const std::vector<NavResult>& results) {
  for (std::size_t i = 0; i < results.size(); ++i) {
    const NavResult& r = results[i];
    if (r.diag.status != NavStatus::Ok) {
      EXPECT_TRUE(isStop(r)) << "result " << i << ": " << toString(r.diag.status) << " without a stop";
      EXPECT_FALSE(r.diag.message.empty()) << "result " << i << ": " << toString(r.diag.status) << " without a reason";
    }
    EXPECT_GE(r.command.v, 0.0);
    EXPECT_TRUE(std::isfinite(r.command.v) && std::isfinite(r.command.omega));
  }
}

int countStatus(const std::vector<NavResult>& results, NavStatus s) {
  int n = 0;
  for (const auto& r : results) n += r.diag.status == s;
  return n;
}

}  // namespace

TEST(NavigatorFaults, TheCleanRecordingDrivesWithoutAStop) {
  Navigator nav(kModel, config());
  const auto r = replay(nav, [](int, Frame&, Goal&) { return true; });
  ASSERT_EQ(r.size(), 40u);
  EXPECT_EQ(countStatus(r, NavStatus::Ok), static_cast<int>(r.size()));
}

TEST(NavigatorFaults, EachFaultStopsNamesItselfAndEnds) {
  struct Case {
    const char* name;
    NavStatus expected;  // the status of the faulty frame (Ok: the frame is used)
    std::function<bool(int, Frame&, Goal&)> fault;
  };
  const Recording& rec = recording();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int at = 10;  // the faulty frame
  const std::vector<Case> cases = {
      {"dropped frames", NavStatus::Ok, [&](int k, Frame&, Goal&) { return k < at || k > at + 2; }},
      {"duplicated stamp", NavStatus::TimeWentBackwards,
       [&](int k, Frame& f, Goal&) {
         if (k == at) f.stamp = rec.frames[at - 1].stamp;
         return true;
       }},
      {"out-of-order stamp", NavStatus::TimeWentBackwards,
       [&](int k, Frame& f, Goal&) {
         if (k == at) f = rec.frames[at - 2];
         return true;
       }},
      {"empty cloud", NavStatus::Ok,
       [&](int k, Frame& f, Goal&) {
         if (k == at) f.cloud.clear();
         return true;
       }},
      {"all-NaN cloud", NavStatus::Ok,
       [&](int k, Frame& f, Goal&) {
         if (k == at)
           for (auto& p : f.cloud.points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
         return true;
       }},
      {"odometry jump of 1 m", NavStatus::PoseJump,
       [&](int k, Frame& f, Goal&) {
         if (k >= at) f.odom.x += 1.0;  // the odometry stays shifted: the map restarts in its frame
         return true;
       }},
      {"odometry jump of 90 deg", NavStatus::PoseJump,
       [&](int k, Frame& f, Goal&) {
         if (k == at) f.odom.yaw += M_PI / 2;
         return true;
       }},
      {"stalled odometry", NavStatus::StaleOdometry,
       [&](int k, Frame& f, Goal&) {
         if (k >= at - 3 && k <= at) f.odom = rec.frames[at - 3].odom;  // 0.6 s without a new odometry
         return true;
       }},
      {"NaN odometry", NavStatus::InvalidInput,
       [&](int k, Frame& f, Goal&) {
         if (k == at) f.odom.yaw = nan;
         return true;
       }},
      {"clock set back", NavStatus::TimeWentBackwards,
       [&](int k, Frame& f, Goal&) {
         if (k >= at) {  // from frame `at` on, both clocks run 100 s behind
           f.stamp -= 100.0;
           f.odom.stamp -= 100.0;
         }
         return true;
       }},
      {"goal changed mid-run", NavStatus::Ok,
       [&](int k, Frame&, Goal& g) {
         if (k >= at) g = {g.x, g.y + 1.0};
         return true;
       }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    Navigator nav(kModel, config());
    const auto r = replay(nav, c.fault);
    expectSafe(r);
    ASSERT_GT(r.size(), static_cast<std::size_t>(at + 5));
    const NavResult& faulty = r[static_cast<std::size_t>(c.name == std::string("dropped frames") ? at : at)];
    if (c.expected != NavStatus::Ok) {
      // The first frame of the fault gives its status (a stalled odometry: once it is stale).
      bool seen = false;
      for (std::size_t i = at - 3; i <= static_cast<std::size_t>(at); ++i) seen |= r[i].diag.status == c.expected;
      EXPECT_TRUE(seen) << "no " << toString(c.expected) << " at frame " << at << ": " << toString(faulty.diag.status)
                        << " " << faulty.diag.message;
    } else {
      EXPECT_EQ(faulty.diag.status, NavStatus::Ok) << faulty.diag.message;
    }
    // The fault has ended (or the Navigator has re-based on it) two frames later: ok to the end.
    for (std::size_t i = at + 2; i < r.size(); ++i) {
      EXPECT_EQ(r[i].diag.status, NavStatus::Ok) << "result " << i << ": " << r[i].diag.message;
    }
  }
}

TEST(NavigatorFaults, AnAllNanCloudIsNamedInTheMessage) {
  Navigator nav(kModel, config());
  const auto r = replay(nav, [](int k, Frame& f, Goal&) {
    if (k >= 5 && k <= 7)
      for (auto& p : f.cloud.points) p.x = p.y = p.z = std::numeric_limits<float>::quiet_NaN();
    return true;
  });
  EXPECT_NE(r[7].diag.message.find("no valid depth point for 0.4 s: driving on the costmap memory"), std::string::npos)
      << r[7].diag.message;
  EXPECT_EQ(r[8].diag.message.find("no valid depth point"), std::string::npos) << r[8].diag.message;
}

TEST(NavigatorFaults, SeededRandomCombinationsNeverThrowAndEnd) {
  const Recording& rec = recording();
  for (std::uint32_t seed = 0; seed < 12; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    std::mt19937 rng(seed);
    std::uniform_int_distribution<int> kind(0, 7), coin(0, 3);
    const int faulty_until = static_cast<int>(rec.frames.size()) - 8;  // the last 8 frames are clean
    double clock_offset = 0.0, odom_x = 0.0;
    Navigator nav(kModel, config());
    const auto r = replay(nav, [&](int k, Frame& f, Goal&) {
      f.stamp += clock_offset;
      f.odom.stamp += clock_offset;
      f.odom.x += odom_x;
      if (k >= faulty_until || coin(rng) != 0) return true;
      switch (kind(rng)) {
        case 0: return false;                                                       // dropped
        case 1: f.stamp -= 0.1; break;                                              // late, out of order
        case 2: f.cloud.clear(); break;                                             // empty
        case 3: for (auto& p : f.cloud.points) p.z = std::numeric_limits<float>::quiet_NaN(); break;
        case 4: odom_x += 1.0; f.odom.x += 1.0; break;                              // a lasting jump
        case 5: f.odom.yaw += M_PI / 2; break;                                      // a one-frame jump
        case 6: f.odom.stamp -= 0.8; break;                                         // stale odometry
        case 7: clock_offset -= 50.0; f.stamp -= 50.0; f.odom.stamp -= 50.0; break; // clock set back
      }
      return true;
    });
    expectSafe(r);
    ASSERT_GE(r.size(), 4u);
    // Two clean frames after the last fault, the Navigator drives again.
    for (std::size_t i = r.size() - 6; i < r.size(); ++i) {
      EXPECT_EQ(r[i].diag.status, NavStatus::Ok) << "result " << i << ": " << r[i].diag.message;
    }
  }
}

// The worst case of update(): a 2M-point cloud (docs/benchmarks.md reports its time; no timing
// assertion here) is filtered and used.
TEST(NavigatorFaults, TwoMillionPointsAreUsed) {
  Navigator nav(kModel, config());
  const Frame& f = recording().frames[5];
  Cloud big;
  big.points.reserve(2000000);
  while (big.size() < 2000000) big.points.insert(big.points.end(), f.cloud.points.begin(), f.cloud.points.end());
  big.points.resize(2000000);
  big.width = 2000000;
  big.height = 1;
  big.is_dense = false;
  NavResult r;
  ASSERT_NO_THROW(r = nav.update(big, f.odom, recording().goal, f.stamp));
  EXPECT_EQ(r.diag.status, NavStatus::Ok) << r.diag.message;
  EXPECT_EQ(r.diag.points_in, 2000000u);
  EXPECT_GT(r.diag.points_kept, 0u);
}

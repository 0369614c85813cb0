// renderTopView: highlighted steps of the trajectory are drawn orange, the others purple.
#include "drqn/sim/render.hpp"

#include <gtest/gtest.h>

#include <string>

namespace drqn::sim {
namespace {

const cv::Vec3b kOrange(20, 140, 250), kPurple(200, 40, 150);

Scenario emptyRoom() {
  Scenario s;
  s.name = "empty";
  s.arena.size_x_m = s.arena.size_y_m = 6.0;
  s.start_x_m = -2.0;
  s.goal_x_m = 2.0;
  return s;
}

// Poses along y = 1 from x = -2 to x = 2, 0.2 m apart (20 steps).
TopViewOptions straightLine() {
  TopViewOptions o;
  for (int k = 0; k <= 20; ++k) o.trajectory.push_back(Pose2D{-2.0 + 0.2 * k, 1.0, 0.0});
  o.legend = false;
  return o;
}

// Columns of the pixels that are exactly `colour`: [min, max], or {-1, -1} if there is none.
std::pair<int, int> columnsOf(const cv::Mat& img, const cv::Vec3b& colour) {
  int lo = -1, hi = -1;
  for (int r = 0; r < img.rows; ++r) {
    for (int c = 0; c < img.cols; ++c) {
      if (img.at<cv::Vec3b>(r, c) != colour) continue;
      lo = lo < 0 ? c : std::min(lo, c);
      hi = std::max(hi, c);
    }
  }
  return {lo, hi};
}

TEST(TopView, HighlightedStepsAreOrangeAndTheOthersPurple) {
  TopViewOptions o = straightLine();
  const auto plain = columnsOf(renderTopView(emptyRoom(), o), kOrange);
  EXPECT_EQ(plain.first, -1) << "orange without highlights";
  // Steps 10..19 (x from 0 to 2 m) highlighted.
  o.highlight_steps.assign(20, 0);
  for (int k = 10; k < 20; ++k) o.highlight_steps[static_cast<std::size_t>(k)] = 1;
  const cv::Mat img = renderTopView(emptyRoom(), o);
  const auto orange = columnsOf(img, kOrange), purple = columnsOf(img, kPurple);
  ASSERT_GE(orange.first, 0);
  ASSERT_GE(purple.first, 0);
  // x = 0 m is 3.0 m (+ the wall) from the left edge at 60 px/m: orange starts there (the
  // thick line's cap reaches 2 px back), purple ends there (its last arrow, 0.22 m and its
  // head, may reach 0.3 m on).
  const int x0 = static_cast<int>(std::lround((3.0 + emptyRoom().arena.wall_thickness_m) * o.px_per_m));
  EXPECT_GE(orange.first, x0 - 2);
  EXPECT_LE(purple.second, x0 + static_cast<int>(0.3 * o.px_per_m));
  EXPECT_GT(orange.second, x0 + static_cast<int>(1.5 * o.px_per_m));
  EXPECT_LT(purple.first, x0 - static_cast<int>(1.5 * o.px_per_m));
}

TEST(TopView, HighlightFlagsMustBeOnePerStep) {
  TopViewOptions o = straightLine();
  o.highlight_steps.assign(21, 1);
  try {
    renderTopView(emptyRoom(), o);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("21 highlight flags for 21 poses"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace drqn::sim

#include "drqn/nav/eval/plot.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace drqn::nav {
namespace {

TEST(Plot, LegendEntriesDoNotOverlapAndWrapInsideTheWidth) {
  const std::vector<std::string> labels = {"graded margins, seed 11 (drqn.bin)", "plain labels, seed 11 (drqn-commit.bin)",
                                           "graded margins, seed 12", "S = 0.6"};
  const std::vector<cv::Rect> boxes = legendBoxes(labels, 90, 48, 880);
  ASSERT_EQ(boxes.size(), labels.size());
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    EXPECT_GE(boxes[i].x, 90) << i;
    EXPECT_LE(boxes[i].x + boxes[i].width, 90 + 880) << i;
    EXPECT_GT(boxes[i].width, 25 + 5 + 8 * static_cast<int>(labels[i].size()) / 2) << i;  // the text's width
    for (std::size_t j = 0; j < i; ++j) EXPECT_TRUE((boxes[i] & boxes[j]).empty()) << i << " overlaps " << j;
  }
  EXPECT_EQ(boxes[0].y, 48);
  EXPECT_GT(boxes.back().y, boxes[0].y);  // too long for one row: the last entry wraps
  // Short labels share the first row, left to right.
  const std::vector<cv::Rect> row = legendBoxes({"a", "b", "c"}, 90, 48, 880);
  for (std::size_t i = 1; i < row.size(); ++i) {
    EXPECT_EQ(row[i].y, 48);
    EXPECT_GT(row[i].x, row[i - 1].x + row[i - 1].width);
  }
  // An entry wider than the width keeps a row of its own.
  const std::vector<cv::Rect> wide = legendBoxes({std::string(200, 'x'), "b"}, 90, 48, 300);
  EXPECT_EQ(wide[0].x, 90);
  EXPECT_EQ(wide[1].x, 90);
  EXPECT_GT(wide[1].y, wide[0].y);
}

TEST(Plot, CurvesAreDrawnAtTheRequestedSize) {
  CurveSeries a;
  a.label = "run";
  for (int i = 0; i < 300; ++i) {
    a.steps.push_back(100.0 * i);
    a.returns.push_back(i % 7);
    a.successes.push_back(i % 2);
    a.levels.push_back(i < 100 ? 0 : 1);
  }
  a.eval_steps = {10000, 20000};
  a.eval_success = {0.5, 0.5};
  const cv::Mat img = plotCurves({a, a}, 20, 800, 600);
  EXPECT_EQ(img.cols, 800);
  EXPECT_EQ(img.rows, 600);
  EXPECT_EQ(img.type(), CV_8UC3);
}

}  // namespace
}  // namespace drqn::nav

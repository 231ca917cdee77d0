// The one chart painter: lines with gaps, panels inside a larger image, category ticks, grid.
#include "soty/view/chart.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"

namespace soty::view {
namespace {

const cv::Scalar kRed(0, 0, 255);

bool IsRed(const cv::Mat& img, cv::Point2d p) {
  const cv::Vec3b px = img.at<cv::Vec3b>(static_cast<int>(std::lround(p.y)),
                                         static_cast<int>(std::lround(p.x)));
  return px[2] > 200 && px[1] < 80 && px[0] < 80;
}

TEST(Chart, NonFinitePointsBreakTheLine) {
  Chart c(400, 300, "t");
  c.SetX({0, 10}, "x");
  c.SetY({0, 1}, "y");
  const std::vector<double> xs{1, 4, NAN, 6, 9}, ys{0.5, 0.5, 0.5, 0.5, 0.5};
  c.Line(xs, ys, kRed, 2);
  const cv::Mat& img = c.Finish();
  EXPECT_TRUE(IsRed(img, c.ToPixel(2.5, 0.5)));
  EXPECT_TRUE(IsRed(img, c.ToPixel(7.5, 0.5)));
  EXPECT_FALSE(IsRed(img, c.ToPixel(5.0, 0.5)));  // the gap
}

TEST(Chart, PanelDrawsInsideItsPlotAreaOnly) {
  cv::Mat img(200, 300, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Rect plot(100, 20, 150, 100);
  Chart c(img, plot);
  c.SetX({0, 1}, "");
  c.SetY({0.5, 3.5}, "");
  c.SetYTicks({{1, "one"}, {2, "two"}, {3, "three"}});
  c.Grid();
  const std::vector<double> xs{-1, 2}, ys{2, 2};  // runs past both ends of the x axis
  c.Line(xs, ys, kRed, 1);
  c.Finish();
  // The canvas is the caller's image: the line is in it, at the level of category 2, and
  // clipped to the plot area.
  EXPECT_TRUE(IsRed(img, c.ToPixel(0.5, 2)));
  EXPECT_DOUBLE_EQ(c.ToPixel(0, 2).y, 20 + 100 * (1 - 1.5 / 3.0));
  EXPECT_FALSE(IsRed(img, {plot.x - 3.0, c.ToPixel(0, 2).y}));
  EXPECT_FALSE(IsRed(img, {plot.x + plot.width + 3.0, c.ToPixel(0, 2).y}));
  // A grid line (light grey) at category 3, and tick text left of the axis (dark pixels).
  const cv::Vec3b g = img.at<cv::Vec3b>(static_cast<int>(std::lround(c.ToPixel(0, 3).y)), 150);
  EXPECT_EQ(g, cv::Vec3b(225, 225, 225));
  int dark = 0;
  for (int y = plot.y; y < plot.y + plot.height; ++y)
    for (int x = 0; x < plot.x - 5; ++x) dark += img.at<cv::Vec3b>(y, x)[0] < 128;
  EXPECT_GT(dark, 20);
  // Nothing was drawn above the plot area (no title in a panel).
  for (int y = 0; y < plot.y - 10; ++y)
    for (int x = 0; x < img.cols; ++x) ASSERT_EQ(img.at<cv::Vec3b>(y, x), cv::Vec3b(255, 255, 255));
}

TEST(WritePng, WritesAndNamesTheFileOnFailure) {
  const test::TempDir dir;
  const cv::Mat img(10, 10, CV_8UC3, cv::Scalar(1, 2, 3));
  WritePng(dir.Path("a.png"), img);
  WritePng(dir.Path("b.png"), img, 1);
  EXPECT_FALSE(test::ReadFile(dir.Path("a.png")).empty());
  EXPECT_FALSE(test::ReadFile(dir.Path("b.png")).empty());
  test::ExpectDataError([&] { WritePng(dir.Path("no/such/dir/c.png"), img); },
                        dir.Path("no/such/dir/c.png"), "", "cannot create a file");
}

}  // namespace
}  // namespace soty::view

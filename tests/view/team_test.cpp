// The areas figure: each robot's area is tinted in its colour where only it reaches, and the
// same inputs give the same pixels.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "soty/view/team.hpp"

namespace soty::view {
namespace {

TEST(AreasFigure, TintsEachAreaInItsRobotsColour) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  const team::Strategy& s = *team::BuiltinStrategies().Find("1-1-1");
  const double ppm = 600.0;
  const cv::Mat img = DrawAreasFigure(f, s, ppm);
  ASSERT_FALSE(img.empty());
  // The same transform as the figure: margin 30 px, title band 64 px.
  const double half_w = f.HalfLength() + f.goal_depth + f.wall_thickness;
  const double half_h = f.HalfWidth() + f.wall_thickness;
  auto pixel = [&](Vec2 p) {
    const int x = static_cast<int>(std::lround(30 + (half_w + p.x) * ppm));
    const int y = static_cast<int>(std::lround(64 + 30 + (half_h - p.y) * ppm));
    return img.at<cv::Vec3b>(y, x);
  };
  // Dominant channel of the tint (BGR colours of AreaColour: robot index 0 green, 1 blue,
  // 2 red).
  auto dominant = [](cv::Vec3b c) { return c[0] > c[1] && c[0] > c[2] ? 0 : c[1] > c[2] ? 1 : 2; };
  EXPECT_EQ(dominant(pixel({-0.55, 0.1})), 2);  // R channel: the goal-keeper (robot 3)
  EXPECT_EQ(dominant(pixel({-0.2, 0.3})), 0);   // B channel: the defender (robot 2)
  EXPECT_EQ(dominant(pixel({0.4, -0.3})), 1);   // G channel: the striker (robot 1)
  const cv::Mat again = DrawAreasFigure(f, s, ppm);
  EXPECT_EQ(cv::norm(img, again, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace soty::view

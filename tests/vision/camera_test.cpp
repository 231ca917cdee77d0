#include "soty/vision/camera.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>

namespace soty::vision {
namespace {

CameraModel Tilted() {
  CameraModel m = LookAt(640, 480, 520.0, {0.1, -0.6, 1.9}, {0.0, 0.0, 0.0});
  m.dist = {-0.15, 0.03, 0.001, -0.0005, 0.0};
  return m;
}

TEST(CameraTest, StraightDownKeepsFieldAxes) {
  const CameraModel m = LookAt(640, 480, 500.0, {0, 0, 2}, {0, 0, 0});
  Vec2 c, px, py;
  ASSERT_TRUE(m.Project({0, 0, 0}, &c));
  ASSERT_TRUE(m.Project({0.1, 0, 0}, &px));
  ASSERT_TRUE(m.Project({0, 0.1, 0}, &py));
  EXPECT_NEAR(c.x, 319.5, 1e-9);
  EXPECT_NEAR(c.y, 239.5, 1e-9);
  EXPECT_NEAR(px.x - c.x, 25.0, 1e-9);  // +x to the right
  EXPECT_NEAR(py.y - c.y, -25.0, 1e-9);  // +y up the image
  EXPECT_NEAR(m.Centre().z, 2.0, 1e-12);
  std::string why;
  EXPECT_TRUE(m.IsValid(&why)) << why;
}

TEST(CameraTest, ProjectMatchesOpenCv) {
  const CameraModel m = Tilted();
  cv::Mat r(3, 3, CV_64F, const_cast<double*>(m.rotation.data())), rvec;
  cv::Rodrigues(r, rvec);
  const cv::Mat t(3, 1, CV_64F, const_cast<double*>(m.translation.data()));
  const cv::Mat k = (cv::Mat_<double>(3, 3) << m.fx, 0, m.cx, 0, m.fy, m.cy, 0, 0, 1);
  const cv::Mat d(1, 5, CV_64F, const_cast<double*>(m.dist.data()));
  std::vector<cv::Point3d> pts{{0.5, 0.3, 0.0}, {-0.6, -0.4, 0.075}, {0.0, 0.0, 0.02}};
  std::vector<cv::Point2d> ref;
  cv::projectPoints(pts, rvec, t, k, d, ref);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    Vec2 px;
    ASSERT_TRUE(m.Project({pts[i].x, pts[i].y, pts[i].z}, &px));
    EXPECT_NEAR(px.x, ref[i].x, 1e-6);
    EXPECT_NEAR(px.y, ref[i].y, 1e-6);
  }
}

TEST(CameraTest, BackProjectInvertsProjectOnEachPlane) {
  const CameraModel m = Tilted();
  for (double z : {0.0, 0.02135, 0.075})
    for (double x = -0.7; x <= 0.7; x += 0.35)
      for (double y = -0.45; y <= 0.45; y += 0.3) {
        Vec2 px, back;
        ASSERT_TRUE(m.Project({x, y, z}, &px));
        ASSERT_TRUE(m.BackProject(px, z, &back));
        EXPECT_NEAR(back.x, x, 1e-7);
        EXPECT_NEAR(back.y, y, 1e-7);
      }
}

TEST(CameraTest, ParallaxOfTheRobotTopIsLargeEnoughToMatter) {
  // A point on a robot's top (7.5 cm) seen where the carpet would be: centimetres off at the
  // field's edge, which is why the detector back-projects onto the top's plane.
  const CameraModel m = LookAt(640, 480, 500.0, {0, 0, 2}, {0, 0, 0});
  Vec2 px, carpet;
  ASSERT_TRUE(m.Project({0.6, 0.4, 0.075}, &px));
  ASSERT_TRUE(m.BackProject(px, 0.0, &carpet));
  EXPECT_GT(Distance(carpet, {0.6, 0.4}), 0.02);
}

TEST(CameraTest, GroundHomographyMapsUndistortedPixelsToTheCarpet) {
  CameraModel m = Tilted();
  m.dist = {};
  const auto h = m.GroundHomography();
  Vec2 px;
  ASSERT_TRUE(m.Project({0.4, -0.2, 0.0}, &px));
  const double w = h[6] * px.x + h[7] * px.y + h[8];
  EXPECT_NEAR((h[0] * px.x + h[1] * px.y + h[2]) / w, 0.4, 1e-9);
  EXPECT_NEAR((h[3] * px.x + h[4] * px.y + h[5]) / w, -0.2, 1e-9);
}

TEST(CameraTest, InvalidModelsSayWhy) {
  std::string why;
  CameraModel m = Tilted();
  m.fx = -1;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("focal"), std::string::npos);
  m = Tilted();
  m.rotation[0] = 2.0;
  EXPECT_FALSE(m.IsValid(&why));
  EXPECT_NE(why.find("rotation"), std::string::npos);
  m = Tilted();
  m.translation[2] = -m.translation[2] - 10.0;
  EXPECT_FALSE(m.IsValid(&why));
}

}  // namespace
}  // namespace soty::vision

#include "soty/view/render.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "soty/core/error.hpp"

namespace soty::view {
namespace {

// A log of `n` frames at 60 Hz: the ball rolls along +x from (-0.4, 0.15) at 0.3 m/s, robot 0
// (team 0) stands at (-0.3, 0.1) heading 0.5 rad, robot 1 (team 1) at (0.25, -0.2) heading 2.5.
io::GameLog MakeLog(int n = 120, FieldGeometry field = FieldGeometry::Mirosot96()) {
  io::GameLog log;
  log.header.uuid = "test-log";
  log.header.field = std::move(field);
  log.header.frame_period = 1.0 / 60.0;
  log.header.robot_team = {0, 1};
  log.header.robot_id = {3, 7};
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    log.time.push_back(t);
    log.ball.push_back({-0.4 + 0.3 * t, 0.15});
    log.robots.push_back({{-0.3, 0.1}, 0.5});
    log.robots.push_back({{0.25, -0.2}, 2.5});
    log.action.push_back(-1);
    log.action.push_back(-1);
  }
  return log;
}

cv::Vec3b At(const cv::Mat& img, const FieldTransform& tf, Vec2 p) {
  const cv::Point2d px = tf.ToPixel(p);
  const int x = static_cast<int>(std::lround(px.x)), y = static_cast<int>(std::lround(px.y));
  EXPECT_TRUE(x >= 0 && y >= 0 && x < img.cols && y < img.rows) << p.x << "," << p.y;
  return img.at<cv::Vec3b>(std::clamp(y, 0, img.rows - 1), std::clamp(x, 0, img.cols - 1));
}

::testing::AssertionResult Near(cv::Vec3b got, const cv::Scalar& want, int tol = 12) {
  for (int c = 0; c < 3; ++c) {
    if (std::abs(got[c] - static_cast<int>(std::lround(want[c]))) > tol)
      return ::testing::AssertionFailure()
             << "pixel (" << int(got[0]) << "," << int(got[1]) << "," << int(got[2])
             << ") is not near (" << want[0] << "," << want[1] << "," << want[2] << ")";
  }
  return ::testing::AssertionSuccess();
}

TEST(RenderTest, SizeAndTransformAgree) {
  const io::GameLog log = MakeLog(1);
  const ViewOptions o;
  const cv::Mat img = RenderFrame(log, 0, o);
  EXPECT_EQ(img.size(), ImageSizeFor(log.header.field, o));
  EXPECT_EQ(img.type(), CV_8UC3);
  // mirosot96 at 700 px/m: (1.30 + 2 * 0.15 + 2 * 0.025 + 2 * 0.03) m wide.
  EXPECT_EQ(img.cols, static_cast<int>(std::ceil(1.71 * 700 - 1e-9)));
  const FieldTransform tf = TransformFor(log.header.field, o);
  const cv::Point2d c = tf.ToPixel({0.0, 0.0});
  EXPECT_NEAR(c.x, 0.5 * (img.cols - 1), 1e-9);
  EXPECT_NEAR(c.y, 0.5 * (img.rows - 1), 1e-9);
  // y up in the field is up in the image.
  EXPECT_LT(tf.ToPixel({0.0, 0.1}).y, c.y);
  const Vec2 back = tf.ToField(tf.ToPixel({0.31, -0.27}));
  EXPECT_NEAR(back.x, 0.31, 1e-12);
  EXPECT_NEAR(back.y, -0.27, 1e-12);
  // A bigger field gives a bigger picture at the same scale.
  const cv::Size vss = ImageSizeFor(FieldGeometry::Vss3v3(), o);
  EXPECT_GT(vss.width, img.cols);
  EXPECT_GT(vss.height, img.rows);
}

TEST(RenderTest, BallAndRobotsAtTheirPixels) {
  const io::GameLog log = MakeLog(1);
  const ViewOptions o;
  const cv::Mat img = RenderFrame(log, 0, o);
  const FieldTransform tf = TransformFor(log.header.field, o);
  const Vec2 ball = log.ball[0];
  EXPECT_TRUE(Near(At(img, tf, ball), kBallColour));
  EXPECT_TRUE(Near(At(img, tf, ball + Vec2{0.012, 0.012}), kBallColour));
  EXPECT_TRUE(Near(At(img, tf, ball + Vec2{0.035, 0.0}), kFieldColour));
  for (int k = 0; k < 2; ++k) {
    const Pose p = log.robot(0, k);
    const cv::Scalar team = RobotColour(log.header.robot_team[static_cast<std::size_t>(k)]);
    // The rear corners of the square are team colour (the id sits at the centre).
    for (Vec2 local : {Vec2{-0.028, 0.028}, Vec2{-0.028, -0.028}, Vec2{0.028, 0.028}})
      EXPECT_TRUE(Near(At(img, tf, p.position + Rotate(local, p.heading)), team)) << k;
    // The heading bar runs to the front edge.
    EXPECT_TRUE(Near(At(img, tf, p.position + Rotate({0.030, 0.0}, p.heading)), kHeadingColour))
        << k;
    // ...and not to the back.
    EXPECT_TRUE(Near(At(img, tf, p.position + Rotate({-0.030, 0.0}, p.heading)), team)) << k;
    // Just outside the square: the field.
    EXPECT_TRUE(Near(At(img, tf, p.position + Rotate({0.0, 0.05}, p.heading)), kFieldColour)) << k;
  }
  // The id is written in black at the centre of each robot.
  int dark = 0;
  const cv::Point2d c = tf.ToPixel(log.robot(0, 0).position);
  for (int dy = -6; dy <= 6; ++dy)
    for (int dx = -6; dx <= 6; ++dx) {
      const cv::Vec3b v = img.at<cv::Vec3b>(static_cast<int>(c.y) + dy, static_cast<int>(c.x) + dx);
      dark += (v[0] + v[1] + v[2] < 150) ? 1 : 0;
    }
  EXPECT_GT(dark, 10);
}

TEST(RenderTest, FieldToScale) {
  const io::GameLog log = MakeLog(1);
  const FieldGeometry& f = log.header.field;
  const ViewOptions o;
  const cv::Mat img = RenderFrame(log, 0, o);
  const FieldTransform tf = TransformFor(f, o);
  const double hx = f.HalfLength(), hy = f.HalfWidth(), t = f.wall_thickness;
  EXPECT_TRUE(Near(At(img, tf, {0.3, 0.3}), kFieldColour));
  EXPECT_TRUE(Near(At(img, tf, {0.0, 0.0}), kLineColour));           // centre spot
  EXPECT_TRUE(Near(At(img, tf, {0.0, -0.3}), kLineColour));          // halfway line
  EXPECT_TRUE(Near(At(img, tf, {f.centre_circle_radius, 0.0}), kLineColour, 40));
  EXPECT_TRUE(Near(At(img, tf, {0.1, hy + 0.5 * t}), kWallColour));   // top wall
  EXPECT_TRUE(Near(At(img, tf, {0.1, -hy - 0.5 * t}), kWallColour));  // bottom wall
  EXPECT_TRUE(Near(At(img, tf, {hx + 0.5 * t, 0.35}), kWallColour));  // end wall beside a goal
  EXPECT_TRUE(Near(At(img, tf, {0.1, hy + t + 0.01}), kBackgroundColour));
  // Corner blocks: solid inside the 45-degree triangle, field outside it.
  EXPECT_TRUE(Near(At(img, tf, {hx - 0.015, hy - 0.015}), kWallColour));
  EXPECT_TRUE(Near(At(img, tf, {-hx + 0.015, -hy + 0.015}), kWallColour));
  EXPECT_TRUE(Near(At(img, tf, {hx - 0.06, hy - 0.06}), kFieldColour));
  // Goals are open holes through the end walls, with their depth, the back wall behind them.
  EXPECT_FALSE(Near(At(img, tf, {hx + 0.5 * t, 0.0}), kWallColour, 30));
  EXPECT_FALSE(Near(At(img, tf, {hx + f.goal_depth - 0.01, 0.1}), kWallColour, 30));
  EXPECT_TRUE(Near(At(img, tf, {hx + f.goal_depth + 0.5 * t, 0.0}), kWallColour));
  EXPECT_TRUE(Near(At(img, tf, {-hx - f.goal_depth - 0.5 * t, 0.0}), kWallColour));
  // The goal box at -x is defended by team 0 and tinted with its colour: more red than green
  // field, less blue than team 1's box at +x.
  const cv::Vec3b left = At(img, tf, {-hx - 0.07, 0.1});
  const cv::Vec3b right = At(img, tf, {hx + 0.07, 0.1});
  EXPECT_GT(left[2], right[2]);
  EXPECT_GT(right[0], left[0]);
}

TEST(RenderTest, Deterministic) {
  const io::GameLog log = MakeLog();
  ViewOptions o;
  o.trails = o.velocities = true;
  const cv::Mat a = RenderFrame(log, 100, o);
  const cv::Mat b = RenderFrame(log, 100, o);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  cv::Mat c = cv::Mat::zeros(10, 10, CV_8UC3);  // a wrong size gets reallocated
  DrawFrame(log, 100, o, &c);
  EXPECT_EQ(cv::norm(a, c, cv::NORM_INF), 0.0);
  // Another frame gives another picture.
  EXPECT_GT(cv::norm(a, RenderFrame(log, 50, o), cv::NORM_INF), 0.0);
}

TEST(RenderTest, TrailsFollowThePastPath) {
  const io::GameLog log = MakeLog();
  ViewOptions o;
  const FieldTransform tf = TransformFor(log.header.field, o);
  const Vec2 past = log.ball[60];  // 1 s back, 0.3 m behind: clear of the ball now
  EXPECT_TRUE(Near(At(RenderFrame(log, 119, o), tf, past), kFieldColour));
  o.trails = true;
  EXPECT_FALSE(Near(At(RenderFrame(log, 119, o), tf, past), kFieldColour, 20));
  // Older than trail_seconds: not drawn.
  o.trail_seconds = 0.5;
  EXPECT_TRUE(Near(At(RenderFrame(log, 119, o), tf, past), kFieldColour));
}

TEST(RenderTest, VelocityArrows) {
  const io::GameLog log = MakeLog();
  const Vec2 v = DrawnVelocity(log, 119, -1, 0.1);
  EXPECT_NEAR(v.x, 0.3, 1e-9);
  EXPECT_NEAR(v.y, 0.0, 1e-9);
  const Vec2 v0 = DrawnVelocity(log, 0, -1, 0.1);  // forward difference at the start
  EXPECT_NEAR(v0.x, 0.3, 1e-9);
  EXPECT_NEAR(DrawnVelocity(log, 50, 0, 0.1).Norm(), 0.0, 1e-12);  // robot 0 stands still
  ViewOptions o;
  const FieldTransform tf = TransformFor(log.header.field, o);
  // The arrow is 0.3 m/s * 0.5 s = 0.15 m long, along +x from the ball.
  const Vec2 on_arrow = log.ball[119] + Vec2{0.09, 0.0};
  EXPECT_TRUE(Near(At(RenderFrame(log, 119, o), tf, on_arrow), kFieldColour));
  o.velocities = true;
  EXPECT_TRUE(Near(At(RenderFrame(log, 119, o), tf, on_arrow), cv::Scalar(255, 255, 255), 40));
}

TEST(RenderTest, ScaleChangesPixelsNotPlaces) {
  const io::GameLog log = MakeLog(1);
  ViewOptions o;
  o.pixels_per_metre = 300.0;
  const cv::Mat img = RenderFrame(log, 0, o);
  const FieldTransform tf = TransformFor(log.header.field, o);
  EXPECT_EQ(img.size(), ImageSizeFor(log.header.field, o));
  EXPECT_TRUE(Near(At(img, tf, log.ball[0]), kBallColour));
  const Pose p = log.robot(0, 1);
  EXPECT_TRUE(Near(At(img, tf, p.position + Rotate({-0.028, 0.028}, p.heading)), RobotColour(1)));
}

TEST(RenderTest, BadOptionsThrow) {
  const io::GameLog log = MakeLog(1);
  ViewOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.pixels_per_metre = 0.0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("pixels_per_metre"), std::string::npos);
  EXPECT_THROW(RenderFrame(log, 0, o), UsageError);
  o = {};
  o.velocity_arrow_seconds = -1.0;
  EXPECT_THROW(RenderFrame(log, 0, o), UsageError);
}

}  // namespace
}  // namespace soty::view

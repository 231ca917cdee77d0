#include "soty/vision/detector.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "soty/core/error.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/vision/render.hpp"

namespace soty::vision {
namespace {

cv::Scalar Bgr(const ColourClass& c) {
  return cv::Scalar(c.rgb[2], c.rgb[1], c.rgb[0]);
}

TEST(ColourLutTest, TableHoldsTheRuleAtCellCentres) {
  const std::vector<ColourClass> classes = DefaultColourClasses();
  const ColourLut lut(classes);
  for (int r = 2; r < 256; r += 12)
    for (int g = 2; g < 256; g += 12)
      for (int b = 2; b < 256; b += 12) {
        const int rc = (r & ~3) + 2, gc = (g & ~3) + 2, bc = (b & ~3) + 2;
        EXPECT_EQ(lut.Classify(static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(g),
                               static_cast<std::uint8_t>(r)),
                  ColourLut::ClassOf(classes, rc, gc, bc));
      }
}

TEST(BlobFinderTest, FindsComponentsWithAreaCentroidAndShape) {
  const std::vector<ColourClass> classes = DefaultColourClasses();
  cv::Mat img(120, 160, CV_8UC3, cv::Scalar(20, 20, 20));
  cv::rectangle(img, cv::Rect(10, 20, 12, 8), Bgr(classes[1]), cv::FILLED);   // blue 12x8
  cv::rectangle(img, cv::Rect(60, 60, 5, 5), Bgr(classes[0]), cv::FILLED);    // orange 5x5
  cv::rectangle(img, cv::Rect(100, 10, 3, 30), Bgr(classes[0]), cv::FILLED);  // orange bar
  // A U shape: two columns joined at the bottom is one component.
  cv::rectangle(img, cv::Rect(120, 60, 3, 20), Bgr(classes[3]), cv::FILLED);
  cv::rectangle(img, cv::Rect(130, 60, 3, 20), Bgr(classes[3]), cv::FILLED);
  cv::rectangle(img, cv::Rect(120, 77, 13, 3), Bgr(classes[3]), cv::FILLED);
  img.at<cv::Vec3b>(5, 5) = cv::Vec3b(20, 120, 255);  // one orange pixel: below the floor
  BlobFinder finder(classes);
  const std::vector<Blob>& blobs = finder.Find(img, 4);
  ASSERT_EQ(blobs.size(), 4u);
  auto find = [&](int colour, int area) -> const Blob* {
    for (const Blob& b : blobs)
      if (b.colour == colour && b.area == area) return &b;
    return nullptr;
  };
  const Blob* blue = find(1, 96);
  ASSERT_NE(blue, nullptr);
  EXPECT_NEAR(blue->centroid.x, 15.5, 1e-9);
  EXPECT_NEAR(blue->centroid.y, 23.5, 1e-9);
  EXPECT_NEAR(blue->elongation, 1.5, 0.05);
  const Blob* square = find(0, 25);
  ASSERT_NE(square, nullptr);
  EXPECT_NEAR(square->elongation, 1.0, 1e-9);
  const Blob* bar = find(0, 90);
  ASSERT_NE(bar, nullptr);
  EXPECT_GT(bar->elongation, 9.0);
  const Blob* u = find(3, 3 * 20 * 2 + 7 * 3);
  ASSERT_NE(u, nullptr);
  EXPECT_EQ(u->x0, 120);
  EXPECT_EQ(u->x1, 132);
}

// A frame drawn straight down the camera: the ball at `ball`, an extra orange blob at `decoy`.
cv::Mat Frame(const Calibration& cal, Vec2 ball, const Vec2* decoy) {
  cv::Mat img(cal.camera.height, cal.camera.width, CV_8UC3, cv::Scalar(22, 22, 22));
  const cv::Scalar orange = Bgr(cal.classes[cal.ClassIndex("orange")]);
  for (const Vec2* p : {static_cast<const Vec2*>(&ball), decoy}) {
    if (!p) continue;
    Vec2 px, edge;
    cal.camera.Project({p->x, p->y, cal.layout.ball_radius}, &px);
    cal.camera.Project({p->x + cal.layout.ball_radius, p->y, cal.layout.ball_radius}, &edge);
    cv::circle(img, cv::Point(static_cast<int>(px.x * 256), static_cast<int>(px.y * 256)),
               static_cast<int>(Distance(px, edge) * 256), orange, cv::FILLED, cv::LINE_AA, 8);
  }
  return img;
}

Calibration StraightDown() {
  io::GameLogHeader h;
  h.robot_team = {0, 1};
  h.robot_id = {0, 0};
  return RenderCalibration(h, RenderOptions{});
}

TEST(DetectorTest, BallPositionCorrectsItsParallax) {
  const Calibration cal = StraightDown();
  Detector d(cal);
  for (Vec2 b : {Vec2{0.0, 0.0}, Vec2{0.55, 0.38}, Vec2{-0.6, -0.3}}) {
    Detector fresh(cal);
    const FrameObservation o = fresh.Process(Frame(cal, b, nullptr), 0.0);
    ASSERT_TRUE(o.ball_observed);
    EXPECT_LT(Distance(o.ball, b), 0.0015) << b.x << " " << b.y;
    EXPECT_FALSE(o.robots_observed[0]);
  }
}

TEST(DetectorTest, TrackerGatesADecoyAndNeverInventsTheBall) {
  const Calibration cal = StraightDown();
  Detector d(cal);
  const Vec2 decoy{-0.5, 0.3};
  double t = 0.0;
  // The ball rolls at 0.5 m/s; a bigger orange blob sits far away from frame 3 on.
  for (int i = 0; i < 10; ++i, t += 1.0 / 60.0) {
    const Vec2 ball{0.2 + 0.5 * t, 0.0};
    const FrameObservation o = d.Process(Frame(cal, ball, i >= 3 ? &decoy : nullptr), t);
    ASSERT_TRUE(o.ball_observed) << i;
    EXPECT_LT(Distance(o.ball, ball), 0.002) << i;
  }
  // No ball at all: not observed (the placeholder is the last position), then it reappears.
  FrameObservation o = d.Process(Frame(cal, {5.0, 5.0}, nullptr), t);
  EXPECT_FALSE(o.ball_observed);
  t += 1.0 / 60.0;
  // Lost for longer than lost_after: found again anywhere.
  t += 1.0;
  o = d.Process(Frame(cal, {-0.3, -0.2}, nullptr), t);
  ASSERT_TRUE(o.ball_observed);
  EXPECT_LT(Distance(o.ball, {-0.3, -0.2}), 0.002);
}

// Draws robot k's two patches (team colour and id colour) at `pose` into `img`.
void DrawRobot(const Calibration& cal, int k, const Pose& pose, cv::Mat* img) {
  const PatchLayout& l = cal.layout;
  const std::string colours[2] = {l.team_colours[cal.robot_team[k]], l.id_colours[cal.robot_id[k]]};
  const Vec2 offsets[2] = {l.team_offset, l.id_offset};
  for (int i = 0; i < 2; ++i) {
    std::vector<cv::Point> pts;
    const double h = 0.5 * l.patch_size;
    for (Vec2 c : {Vec2{-h, -h}, Vec2{h, -h}, Vec2{h, h}, Vec2{-h, h}}) {
      const Vec2 q = pose.position + Rotate(offsets[i] + c, pose.heading);
      Vec2 px;
      cal.camera.Project({q.x, q.y, l.robot_height}, &px);
      pts.emplace_back(static_cast<int>(px.x * 256), static_cast<int>(px.y * 256));
    }
    cv::fillConvexPoly(*img, pts, Bgr(cal.classes[cal.ClassIndex(colours[i])]), cv::LINE_AA, 8);
  }
}

TEST(DetectorTest, APlacementReseedsTheTracksAtOnce) {
  const Calibration cal = StraightDown();
  Detector d(cal);
  double t = 0.0;
  // Play: the ball rolls, robot 0 drives; then the referee places both (0.4 m and more away,
  // far outside the gates) and the next frame shows them there.
  for (int i = 0; i < 6; ++i, t += 1.0 / 60.0) {
    cv::Mat img = Frame(cal, {0.3 + 0.5 * t, 0.1}, nullptr);
    DrawRobot(cal, 0, {{-0.2 + 0.3 * t, -0.1}, 0.3}, &img);
    const FrameObservation o = d.Process(img, t);
    ASSERT_TRUE(o.ball_observed && o.robots_observed[0]) << i;
    EXPECT_EQ(o.reseeded, 0) << i;
  }
  const Vec2 ball{0.0, 0.0};
  const Pose robot{{-0.35, 0.0}, 0.0};
  for (int i = 0; i < 3; ++i, t += 1.0 / 60.0) {
    cv::Mat img = Frame(cal, ball, nullptr);
    DrawRobot(cal, 0, robot, &img);
    const FrameObservation o = d.Process(img, t);
    ASSERT_TRUE(o.ball_observed) << i;
    ASSERT_TRUE(o.robots_observed[0]) << i;
    EXPECT_LT(Distance(o.ball, ball), 0.002) << i;
    EXPECT_LT(Distance(o.robots[0].position, robot.position), 0.002) << i;
    EXPECT_EQ(o.reseeded, i == 0 ? 2 : 0) << i;  // then tracked as usual: no jump velocity
    EXPECT_EQ(o.gated, 0);
  }
  // Two balls far from the track: ambiguous, so the gate holds and says so.
  const Vec2 decoy{0.5, -0.3};
  const FrameObservation o = d.Process(Frame(cal, {-0.5, 0.3}, &decoy), t);
  EXPECT_FALSE(o.ball_observed);
  EXPECT_EQ(o.gated, 1);
  EXPECT_EQ(o.reseeded, 0);
}

TEST(DetectorTest, OccludedDiscCentreUndoesTheSegmentsShift) {
  // Half a disc shows: its centroid lies 4r / (3 pi) from the centre, away from the edge.
  const double r = 0.02;
  const Vec2 visible{1.0 - 4.0 * r / (3.0 * std::numbers::pi), 2.0};
  const Vec2 c = OccludedDiscCentre(visible, 0.5, r, {1.0, 0.0});
  EXPECT_NEAR(c.x, 1.0, 1e-9);
  EXPECT_NEAR(c.y, 2.0, 1e-12);
  // A whole disc is left alone.
  EXPECT_EQ(OccludedDiscCentre(visible, 1.0, r, {1.0, 0.0}), visible);
}

TEST(DetectorTest, BadCalibrationIsADataErrorNamingTheField) {
  Calibration cal = StraightDown();
  cal.layout.team_colours[1] = "violet";
  try {
    Detector d(cal, {}, "cal.yaml");
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "cal.yaml");
    EXPECT_EQ(e.field(), "layout.team_colours[1]");
  }
}

}  // namespace
}  // namespace soty::vision

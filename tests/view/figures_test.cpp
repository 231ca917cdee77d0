#include "soty/view/figures.hpp"
#include "view/figures_layout.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"

namespace soty::view {
namespace {

// A hand-made 10 s log at 60 Hz: the ball rolls along y = 0.2 from x = -0.5 to +0.5; R drives
// along y = -0.3 left to right; O stands at (0.4, 0.1) facing -x. Actions: R intercepts for
// 3 s, shoots for 3 s, then is unknown; O blocks for 5 s, then stops.
io::GameLog MakeLog() {
  io::GameLog log;
  log.header.uuid = "test";
  log.header.frame_period = 1.0 / 60.0;
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  const int n = 601;
  for (int i = 0; i < n; ++i) {
    const double t = i / 60.0;
    log.time.push_back(t);
    log.ball.push_back({-0.5 + 0.1 * t, 0.2});
    log.robots.push_back(Pose{{-0.5 + 0.1 * t, -0.3}, 0.0});
    log.robots.push_back(Pose{{0.4, 0.1}, 3.14159});
    log.action.push_back(static_cast<std::int8_t>(t < 3 ? 2 : t < 6 ? 1 : -1));
    log.action.push_back(static_cast<std::int8_t>(t < 5 ? 6 : 5));
  }
  return log;
}

// Colour distance in BGR.
double Dist(const cv::Vec3b& px, const cv::Scalar& c) {
  return std::sqrt(std::pow(px[0] - c[0], 2) + std::pow(px[1] - c[1], 2) +
                   std::pow(px[2] - c[2], 2));
}

// True if some pixel within `r` px of `at` has nearly colour `c`.
bool ColourNear(const cv::Mat& img, cv::Point2d at, const cv::Scalar& c, int r = 2) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = static_cast<int>(std::lround(at.x)) + dx;
      const int y = static_cast<int>(std::lround(at.y)) + dy;
      if (x < 0 || y < 0 || x >= img.cols || y >= img.rows) continue;
      if (Dist(img.at<cv::Vec3b>(y, x), c) < 40) return true;
    }
  return false;
}

TEST(SelectFrames, Interval) {
  const io::GameLog log = MakeLog();
  FigureOptions o;
  o.from = 2.0;
  o.to = 4.0;
  const FrameRange r = SelectFrames(log, o);
  EXPECT_EQ(r.first, 120);
  EXPECT_EQ(r.last, 240);
  o.to.reset();
  EXPECT_EQ(SelectFrames(log, o).last, 600);
}

TEST(SelectFrames, RejectsEmptyAndBadIntervals) {
  const io::GameLog log = MakeLog();
  FigureOptions o;
  o.from = 20.0;
  try {
    SelectFrames(log, o);
    FAIL() << "no throw";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("10.00 s"), std::string::npos) << e.what();
  }
  o.from = 3.0;
  o.to = 2.0;
  EXPECT_THROW(SelectFrames(log, o), UsageError);
  o.to.reset();
  o.mark_period = 0.0;
  EXPECT_THROW(SelectFrames(log, o), UsageError);
}

TEST(TracksFigure, SizeAndTrackPixels) {
  const io::GameLog log = MakeLog();
  FigureOptions o;
  o.from = 2.0;
  o.to = 7.0;
  const cv::Mat img = DrawTracksFigure(log, o);
  const FieldGeometry& f = log.header.field;
  const double ppm = o.pixels_per_metre;
  EXPECT_EQ(img.cols, static_cast<int>(std::lround(
                          60 + 2 * (f.HalfLength() + f.goal_depth + f.wall_thickness) * ppm)));
  EXPECT_EQ(img.rows, static_cast<int>(std::lround(
                          64 + 60 + 2 * (f.HalfWidth() + f.wall_thickness) * ppm)));
  EXPECT_EQ(img.type(), CV_8UC3);
  const FieldTransform tf = TracksTransform(f, o);
  // The ball's track inside the interval (t = 2.5 s: x = -0.25) and R's (t = 4.5 s: x = -0.05).
  EXPECT_TRUE(ColourNear(img, tf.ToPixel({-0.25, 0.2}), BallColour()));
  EXPECT_TRUE(ColourNear(img, tf.ToPixel({-0.05, -0.3}), TeamColour(0)));
  // Outside the interval (t = 0.5 s and t = 9.5 s) there is no track.
  EXPECT_FALSE(ColourNear(img, tf.ToPixel({-0.45, 0.2}), BallColour(), 1));
  EXPECT_FALSE(ColourNear(img, tf.ToPixel({0.45, 0.2}), BallColour(), 1));
  EXPECT_FALSE(ColourNear(img, tf.ToPixel({-0.45, -0.3}), TeamColour(0), 1));
  // O stood still: its robot is drawn where it stood.
  EXPECT_TRUE(ColourNear(img, tf.ToPixel({0.4, 0.1}), TeamColour(1), 4));
  // The drawing is not empty.
  cv::Mat grey;
  cv::cvtColor(img, grey, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(grey < 200), 1000);
}

TEST(TracksFigure, TimeMarksEverySecond) {
  const io::GameLog log = MakeLog();
  FigureOptions o;
  o.from = 2.0;
  o.to = 7.0;
  const cv::Mat img = DrawTracksFigure(log, o);
  const FieldTransform tf = TracksTransform(log.header.field, o);
  // A mark is a filled dot of 4 px radius with a black rim: dark 4 px above each second.
  for (int s = 2; s <= 7; ++s) {
    const cv::Point2d c = tf.ToPixel({-0.5 + 0.1 * s, 0.2});
    EXPECT_TRUE(ColourNear(img, {c.x, c.y - 4}, cv::Scalar(0, 0, 0), 1)) << "mark at " << s;
  }
  // Halfway between marks the track has no rim above it.
  const cv::Point2d mid = tf.ToPixel({-0.5 + 0.1 * 3.5, 0.2});
  EXPECT_FALSE(ColourNear(img, {mid.x, mid.y - 4}, cv::Scalar(0, 0, 0), 0));
  // Changing the period changes the marks: at 0.5 s there is one at 3.5 s.
  o.mark_period = 0.5;
  const cv::Mat half = DrawTracksFigure(log, o);
  EXPECT_TRUE(ColourNear(half, {mid.x, mid.y - 4}, cv::Scalar(0, 0, 0), 1));
}

TEST(TracksFigure, BreaksTrackAtJumps) {
  io::GameLog log = MakeLog();
  // The ball is placed at (0, -0.35) at t = 5 s (as at a restart): no line across the jump.
  for (std::size_t i = 300; i < log.ball.size(); ++i) log.ball[i] = {0.0, -0.35};
  FigureOptions o;
  const cv::Mat img = DrawTracksFigure(log, o);
  const FieldTransform tf = TracksTransform(log.header.field, o);
  EXPECT_FALSE(ColourNear(img, tf.ToPixel({0.0, -0.075}), BallColour(), 1));
  EXPECT_TRUE(ColourNear(img, tf.ToPixel({-0.1, 0.2}), BallColour(), 1));
}

TEST(ActionFigure, StepPlotPixels) {
  const io::GameLog log = MakeLog();
  FigureOptions o;
  const cv::Mat img = DrawActionFigure(log, o);
  EXPECT_EQ(img.cols, o.plot_width);
  EXPECT_EQ(img.rows, 50 + 2 * o.panel_height + 16);
  const ActionPlotLayout l = ActionLayout(log, o);
  EXPECT_DOUBLE_EQ(l.t0, 0.0);
  EXPECT_DOUBLE_EQ(l.t1, 10.0);
  const cv::Scalar r = TeamColour(0), opp = TeamColour(1);
  // R: intercept_ball (2) at 1.5 s, shoot (1) at 4.5 s, nothing at 8 s (unknown).
  EXPECT_TRUE(ColourNear(img, l.ToPixel(0, 1.5, 2), r, 1));
  EXPECT_FALSE(ColourNear(img, l.ToPixel(0, 1.5, 1), r, 1));
  EXPECT_TRUE(ColourNear(img, l.ToPixel(0, 4.5, 1), r, 1));
  for (int a = 1; a <= 6; ++a) EXPECT_FALSE(ColourNear(img, l.ToPixel(0, 8.0, a), r, 1));
  // The switch at 3 s is a vertical step between levels 2 and 1.
  const cv::Point2d s2 = l.ToPixel(0, 3.0, 2), s1 = l.ToPixel(0, 3.0, 1);
  EXPECT_TRUE(ColourNear(img, 0.5 * (s1 + s2), r, 1));
  // O: block (6) at 2 s, stop (5) at 7 s, in the second panel.
  EXPECT_TRUE(ColourNear(img, l.ToPixel(1, 2.0, 6), opp, 1));
  EXPECT_TRUE(ColourNear(img, l.ToPixel(1, 7.0, 5), opp, 1));
  EXPECT_FALSE(ColourNear(img, l.ToPixel(1, 7.0, 6), opp, 1));
}

TEST(WriteFigures, WritesBothPngs) {
  const io::GameLog log = MakeLog();
  const test::TempDir tmp("figures", /*keep_on_failure=*/true);
  const std::filesystem::path& base = tmp.dir();
  const std::string dir = (base / "out").string();
  FigureOptions o;
  o.from = 1.0;
  o.to = 5.0;
  const FigurePaths p = WriteFigures(log, o, dir, "game");
  EXPECT_EQ(std::filesystem::path(p.tracks).filename(), "game_fig22_tracks.png");
  EXPECT_EQ(std::filesystem::path(p.actions).filename(), "game_fig23_actions.png");
  const cv::Mat a = cv::imread(p.tracks), b = cv::imread(p.actions);
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_EQ(a.size(), DrawTracksFigure(log, o).size());
  EXPECT_EQ(b.size(), DrawActionFigure(log, o).size());
  // A file where the folder should be: DataError.
  const std::string blocker = (base / "file").string();
  std::FILE* f = std::fopen(blocker.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  EXPECT_THROW(WriteFigures(log, o, blocker + "/sub"), DataError);
}

TEST(Replay, ScoreAtCountsGoalsUpToTheFrame) {
  io::GameLog log = MakeLog();
  log.events = {{0, io::EventKind::kKickoff, 0},
                {100, io::EventKind::kGoal, 0},
                {200, io::EventKind::kKickoff, 1},
                {350, io::EventKind::kGoal, 1},
                {500, io::EventKind::kGoal, 0},
                {600, io::EventKind::kEnd, -1}};
  EXPECT_EQ(ScoreAt(log, 99), (std::array<int, 2>{0, 0}));
  EXPECT_EQ(ScoreAt(log, 100), (std::array<int, 2>{1, 0}));
  EXPECT_EQ(ScoreAt(log, 400), (std::array<int, 2>{1, 1}));
  EXPECT_EQ(ScoreAt(log, 600), (std::array<int, 2>{2, 1}));
}

TEST(Replay, StatusFrameAndPngFrames) {
  const io::GameLog log = MakeLog();
  ViewOptions v;
  const cv::Mat img = RenderStatusFrame(log, 10, v);
  const cv::Size field = ImageSizeFor(log.header.field, v);
  EXPECT_EQ(img.cols, field.width);
  EXPECT_EQ(img.rows, field.height + 32);
  // The status band holds light text.
  cv::Mat band;
  cv::cvtColor(img(cv::Rect(0, 0, img.cols, 32)), band, cv::COLOR_BGR2GRAY);
  EXPECT_GT(cv::countNonZero(band > 150), 50);

  const test::TempDir tmp;
  const std::filesystem::path dir = tmp.dir() / "frames";
  EXPECT_EQ(WriteFramePngs(log, dir.string(), 100, v), 7);  // frames 0, 100, ..., 600
  EXPECT_TRUE(std::filesystem::exists(dir / "frame_000600.png"));
  EXPECT_FALSE(std::filesystem::exists(dir / "frame_000601.png"));
  const cv::Mat back = cv::imread((dir / "frame_000100.png").string());
  ASSERT_FALSE(back.empty());
  EXPECT_EQ(cv::norm(back, RenderStatusFrame(log, 100, v), cv::NORM_INF), 0.0);
  EXPECT_THROW(WriteFramePngs(log, dir.string(), 0, v), UsageError);
}

TEST(Replay, ShowGameWithoutDisplayIsAUsageError) {
  ::unsetenv("DISPLAY");
  ::unsetenv("WAYLAND_DISPLAY");
  EXPECT_FALSE(HaveDisplay());
  EXPECT_THROW(ShowGame(MakeLog(), ViewOptions{}), UsageError);
}

}  // namespace
}  // namespace soty::view

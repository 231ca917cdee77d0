#include "soty/label/window.hpp"
#include "label/window_layout.hpp"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "soty/core/error.hpp"

namespace soty::label {
namespace {

io::GameLog MakeLog(int n) {
  io::GameLog log;
  log.header.uuid = "log";
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  for (int i = 0; i < n; ++i) {
    log.time.push_back(i / 60.0);
    log.ball.push_back({0.1, 0.1});
    log.robots.push_back({{-0.3, 0.0}, 0.0});
    log.robots.push_back({{0.3, 0.0}, 3.0});
    log.action.insert(log.action.end(), {-1, -1});
  }
  log.events.push_back({300, io::EventKind::kGoal, 1});
  return log;
}

Session MakeSession(int n) {
  io::LabelSet set;
  set.uuid = "u";
  set.log_uuid = "log";
  set.log_num_frames = n;
  set.intervals.push_back({100, 200, LabelClass::kSweepBall, "ann", 0.0});
  set.intervals.push_back({400, 500, LabelClass::kBlock, "teacher", 0.0});
  set.intervals.push_back({700, 720, LabelClass::kNone, "ann", 0.0});
  return Session(n, 1.0 / 60.0, set);
}

int CountColour(const cv::Mat& img, const cv::Rect& r, const cv::Scalar& c) {
  cv::Mat mask;
  cv::inRange(img(r), c - cv::Scalar::all(6), c + cv::Scalar::all(6), mask);
  return cv::countNonZero(mask);
}

TEST(WindowTest, LayoutStacksFieldStripsAndStatus) {
  const WindowOptions o;
  const WindowLayout l = LayoutFor(FieldGeometry::Mirosot96(), o);
  EXPECT_EQ(l.field.size(), view::ImageSizeFor(FieldGeometry::Mirosot96(), o.view));
  EXPECT_GT(l.overview.y, l.field.br().y - 1);
  EXPECT_GT(l.detail.y, l.overview.br().y - 1);
  EXPECT_GT(l.status.y, l.detail.br().y - 1);
  EXPECT_EQ(l.size.height, l.status.br().y);
  EXPECT_EQ(OverviewX(l.overview, 0, 1000), l.overview.x);
  EXPECT_EQ(OverviewX(l.overview, 999, 1000), l.overview.x + l.overview.width - 1);
}

TEST(WindowTest, LabelsAreBarsAtTheirFrames) {
  const io::GameLog log = MakeLog(1000);
  Session s = MakeSession(1000);
  s.Seek(450);
  const WindowOptions o;
  cv::Mat img;
  DrawWindow(s, log, o, &img);
  const WindowLayout l = LayoutFor(log.header.field, o);
  ASSERT_EQ(img.size(), l.size);
  const int y = l.overview.y + l.overview.height / 2;
  auto px = [&](std::int64_t f) {
    return img.at<cv::Vec3b>(y, OverviewX(l.overview, f, 1000));
  };
  auto is = [](cv::Vec3b v, const cv::Scalar& c) {
    return std::abs(v[0] - c[0]) < 6 && std::abs(v[1] - c[1]) < 6 && std::abs(v[2] - c[2]) < 6;
  };
  EXPECT_TRUE(is(px(150), ClassColour(LabelClass::kSweepBall)));
  EXPECT_TRUE(is(px(420), ClassColour(LabelClass::kBlock)));
  EXPECT_TRUE(is(px(710), ClassColour(LabelClass::kNone)));
  EXPECT_FALSE(is(px(300), ClassColour(LabelClass::kSweepBall)));
  EXPECT_FALSE(is(px(600), ClassColour(LabelClass::kBlock)));
  EXPECT_TRUE(is(px(450), cv::Scalar(255, 255, 255)));  // the playhead
  // The detail strip shows 10 s (600 frames) around the playhead: the block fills its middle.
  const cv::Rect mid(l.detail.x + l.detail.width / 2 + 10, l.detail.y + 10, 20, 5);
  EXPECT_EQ(CountColour(img, mid, ClassColour(LabelClass::kBlock)), mid.area());
  // The field is the view's picture of the playhead's frame.
  view::ViewOptions vo = o.view;
  const cv::Mat field = view::RenderFrame(log, 450, vo);
  EXPECT_EQ(cv::norm(img(l.field), field, cv::NORM_INF), 0.0);
}

TEST(WindowTest, StatusText) {
  const io::GameLog log = MakeLog(1000);
  Session s = MakeSession(1000);
  s.Seek(120);
  std::string t = StatusText(s, log);
  EXPECT_NE(t.find("frame 120/999"), std::string::npos) << t;
  EXPECT_NE(t.find("t 2.00 s"), std::string::npos) << t;
  EXPECT_NE(t.find("x1 paused"), std::string::npos) << t;
  EXPECT_NE(t.find("3 labels"), std::string::npos) << t;
  EXPECT_NE(t.find("saved"), std::string::npos) << t;
  s.Apply(Key::kMinus);
  s.Apply(Key::kSpace);
  s.Apply(Key::kDigit2);
  s.Seek(110);
  t = StatusText(s, log);
  EXPECT_NE(t.find("x1/2 playing"), std::string::npos) << t;
  EXPECT_NE(t.find("drawing block 110..120"), std::string::npos) << t;
  s.Apply(Key::kDigit2);
  t = StatusText(s, log);
  EXPECT_NE(t.find("UNSAVED"), std::string::npos) << t;
  s.MarkSaved();
  EXPECT_EQ(StatusText(s, log).find("UNSAVED"), std::string::npos);
}

TEST(WindowTest, HelpOverlayAndToggles) {
  const io::GameLog log = MakeLog(1000);
  Session s = MakeSession(1000);
  const WindowOptions o;
  const WindowLayout l = LayoutFor(log.header.field, o);
  cv::Mat plain, help, trails;
  DrawWindow(s, log, o, &plain);
  s.Apply(Key::kH);
  DrawWindow(s, log, o, &help);
  EXPECT_LT(cv::mean(help(l.field))[1], cv::mean(plain(l.field))[1] - 10.0);
  EXPECT_EQ(cv::norm(help(l.overview), plain(l.overview), cv::NORM_INF), 0.0);
  s.Apply(Key::kH);
  s.Apply(Key::kV);
  DrawWindow(s, log, o, &trails);
  EXPECT_EQ(cv::norm(trails(l.field), plain(l.field), cv::NORM_INF), 0.0);  // nothing moves
}

TEST(WindowTest, BadOptionsThrow) {
  Session s = MakeSession(1000);
  WindowOptions o;
  o.strip_height = 2;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  cv::Mat img;
  const io::GameLog big = MakeLog(1000);
  EXPECT_THROW(DrawWindow(s, big, o, &img), UsageError);
}

}  // namespace
}  // namespace soty::label

// The calibration's fit without a window (CalibrationSession): clicked marks refined on a
// rendered frame, a fit on the wrong field refused, the positional uncertainty the clicks
// imply, the patch layout read from a file.
#include "soty/vision/calibrate.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/vision/calibration.hpp"
#include "soty/vision/render.hpp"

namespace soty::vision {
namespace {

// One frame of a field with two robots and the ball, rendered through `o` (lossy MJPEG with
// noise, as a camera gives it); *cal gets the exact calibration.
cv::Mat RenderedFrame(const test::TempDir& dir, const std::string& field, RenderOptions o,
                      Calibration* cal) {
  io::GameLog log;
  log.header.field = *FieldGeometry::FromName(field);
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  for (int i = 0; i < 2; ++i) {
    log.time.push_back(i / 60.0);
    log.ball.push_back({0.1, 0.05});
    log.robots.push_back({{-0.3, 0.1}, 0.4});
    log.robots.push_back({{0.35, -0.15}, 2.0});
    log.action.insert(log.action.end(), {-1, -1});
  }
  o.noise = 3.0;
  o.vignetting = 0.3;
  const std::string video = dir.Path(field + ".avi");
  const RenderSummary s = RenderVideo(log, video, o);
  *cal = s.calibration;
  cv::VideoCapture cap(video, cv::CAP_FFMPEG);
  cv::Mat frame;
  EXPECT_TRUE(cap.read(frame));
  return frame;
}

// The clicks a person makes: the true pixel of each mark plus Gaussian noise of `sigma` px,
// then the colour samples (a patch of each class: the ball, team 0, team 1, id 0).
void Click(CalibrationSession* s, const Calibration& truth, double sigma, std::uint64_t seed) {
  Rng rng(seed);
  for (const FieldMark& m : CalibrationMarks(truth.field)) {
    Vec2 px;
    ASSERT_TRUE(truth.camera.Project({m.at.x, m.at.y, 0.0}, &px));
    s->Click({px.x + Normal(rng, 0.0, sigma), px.y + Normal(rng, 0.0, sigma)});
  }
  const PatchLayout& l = truth.layout;
  auto patch = [&](Vec2 centre, double heading, Vec2 offset) {
    const Vec2 c = centre + Rotate(offset, heading);
    Vec2 px;
    truth.camera.Project({c.x, c.y, l.robot_height}, &px);
    return px;
  };
  Vec2 ball;
  truth.camera.Project({0.1, 0.05, l.ball_radius}, &ball);
  for (Vec2 px : {ball, patch({-0.3, 0.1}, 0.4, l.team_offset),
                  patch({0.35, -0.15}, 2.0, l.team_offset), patch({-0.3, 0.1}, 0.4, l.id_offset)})
    s->Click(px);
}

// The largest distance, over a grid of the field at the robots' top, between where the two
// cameras put the same pixel: metres.
double WorstDisagreement(const CameraModel& a, const CameraModel& b, const FieldGeometry& f) {
  double worst = 0.0;
  for (double x = -0.9; x <= 0.91; x += 0.3)
    for (double y = -0.9; y <= 0.91; y += 0.3) {
      Vec2 px, qa, qb;
      if (!a.Project({x * f.HalfLength(), y * f.HalfWidth(), 0.075}, &px)) continue;
      EXPECT_TRUE(a.BackProject(px, 0.075, &qa));
      EXPECT_TRUE(b.BackProject(px, 0.075, &qb));
      worst = std::max(worst, Distance(qa, qb));
    }
  return worst;
}

TEST(RefineMarkTest, MovesEachMarkOntoTheImagesEdges) {
  test::TempDir dir;
  RenderOptions o;
  o.tilt_deg = 15;
  o.k1 = -0.08;
  Calibration truth;
  const cv::Mat frame = RenderedFrame(dir, "mirosot96", o, &truth);
  // A rough camera: the true one moved by a pixel or two across the image.
  CameraModel rough = truth.camera;
  rough.translation[0] += 0.004;
  rough.translation[1] -= 0.003;
  const std::vector<FieldMark> marks = CalibrationMarks(truth.field);
  for (int i = 0; i < static_cast<int>(marks.size()); ++i) {
    Vec2 exact, guess, refined;
    ASSERT_TRUE(truth.camera.Project({marks[i].at.x, marks[i].at.y, 0.0}, &exact));
    rough.Project({marks[i].at.x, marks[i].at.y, 0.0}, &guess);
    ASSERT_TRUE(RefineMark(frame, rough, truth.field, i, 6.0, &refined)) << marks[i].name;
    std::printf("%-36s click off by %.2f px, refined off by %.3f px\n", marks[i].name.c_str(),
                Distance(guess, exact), Distance(refined, exact));
    if (i == 4) {  // the centre spot: moved onto the centre line, not along it
      Vec2 a, b;
      truth.camera.Project({0.0, -0.1, 0.0}, &a);
      truth.camera.Project({0.0, 0.1, 0.0}, &b);
      const Vec2 u = (b - a) / (b - a).Norm();
      EXPECT_LT(std::abs(Cross(refined - a, u)), 0.1);
      continue;
    }
    EXPECT_LT(Distance(refined, exact), 0.35) << marks[i].name;
  }
  // Nothing to refine on a flat grey image.
  const cv::Mat grey(frame.size(), frame.type(), cv::Scalar(90, 90, 90));
  Vec2 refined;
  EXPECT_FALSE(RefineMark(grey, rough, truth.field, 0, 6.0, &refined));
}

CalibrateOptions Fixed(const Calibration& truth) {
  CalibrateOptions o;
  o.focal = truth.camera.fx;  // the lens is known: the focal length held fixed
  o.distortion = truth.camera.dist[0] != 0.0;
  return o;
}

TEST(CalibrationSessionTest, ClicksTwoPixelsOffGiveTheTrueCameraAfterRefinement) {
  test::TempDir dir;
  RenderOptions ro;
  ro.tilt_deg = 15;
  ro.k1 = -0.08;
  Calibration truth;
  const cv::Mat frame = RenderedFrame(dir, "mirosot96", ro, &truth);
  for (std::uint64_t seed : {1, 2, 3}) {
    CalibrationSession raw(truth.field, truth.layout, 1, frame);
    CalibrationSession refined(truth.field, truth.layout, 1, frame);
    Click(&raw, truth, 2.0, seed);
    Click(&refined, truth, 2.0, seed);
    CalibrateOptions o = Fixed(truth);
    o.refine = false;
    double rms_raw = 0.0, rms = 0.0;
    const Calibration a = raw.Solve(o, &rms_raw);
    o.refine = true;
    const Calibration b = refined.Solve(o, &rms);
    const double err_raw = WorstDisagreement(truth.camera, a.camera, truth.field);
    const double err = WorstDisagreement(truth.camera, b.camera, truth.field);
    std::printf(
        "seed %d: as clicked %.2f px, %.2f mm at worst; refined (%d marks) %.2f px, "
        "%.2f mm at worst; uncertainty %.2f mm median\n",
        static_cast<int>(seed), rms_raw, 1e3 * err_raw, refined.marks_refined(), rms, 1e3 * err,
        1e3 * refined.uncertainty().median);
    EXPECT_EQ(refined.marks_refined(), 11);
    EXPECT_LT(rms, 0.5);
    EXPECT_LT(err, 1.5e-3);
    EXPECT_LT(err, 0.5 * err_raw);
    EXPECT_NEAR(refined.clicks_reprojection_error(), rms_raw, 1e-9);
    // The uncertainty the residuals imply: about a millimetre as clicked, less refined.
    EXPECT_GT(raw.uncertainty().median, refined.uncertainty().median);
    EXPECT_GT(raw.uncertainty().median, 0.5e-3);
    EXPECT_LE(raw.uncertainty().median, raw.uncertainty().max);
  }
}

TEST(CalibrationSessionTest, TheWrongFieldIsRefusedNamingTheErrorAndTheOtherPreset) {
  test::TempDir dir;
  Calibration truth;
  const cv::Mat frame = RenderedFrame(dir, "vss3v3", RenderOptions{}, &truth);
  // Clicked right on a vss3v3 field, fitted as a mirosot96 one.
  const FieldGeometry wrong = *FieldGeometry::FromName("mirosot96");
  CalibrationSession s(wrong, truth.layout, 1, frame);
  Calibration as_clicked = truth;
  Click(&s, as_clicked, 0.0, 1);
  double rms = 0.0;
  try {
    s.Solve(Fixed(truth), &rms);
    FAIL() << "accepted";
  } catch (const DataError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("do not fit a mirosot96 field"), std::string::npos) << m;
    EXPECT_NE(m.find("reprojection error"), std::string::npos) << m;
    EXPECT_NE(m.find("`field` vss3v3"), std::string::npos) << m;
    std::printf("%s\n", m.c_str());
  }
  EXPECT_GT(s.clicks_reprojection_error(), 3.0);
  // The right field is accepted.
  CalibrationSession right(truth.field, truth.layout, 1, frame);
  Click(&right, truth, 0.0, 1);
  EXPECT_NO_THROW(right.Solve(Fixed(truth), &rms));
  EXPECT_LT(rms, 0.5);
}

TEST(CalibrationSessionTest, TheLayoutGivenIsTheCalibrations) {
  test::TempDir dir;
  Calibration truth;
  const cv::Mat frame = RenderedFrame(dir, "mirosot96", RenderOptions{}, &truth);
  PatchLayout l;
  l.team_offset = {-0.02, 0.0};
  l.id_offset = {0.02, 0.0};
  l.patch_size = 0.025;
  l.robot_height = 0.06;
  CalibrationSession s(truth.field, l, 1, frame);
  Click(&s, truth, 0.0, 1);
  double rms = 0.0;
  const Calibration c = s.Solve(Fixed(truth), &rms);
  EXPECT_EQ(c.layout, l);
}

TEST(PatchLayoutFileTest, ReadsTheLayoutMapOfAFileAndNamesBadFields) {
  test::TempDir dir;
  const std::string path = dir.Path("layout.yaml");
  test::WriteFile(path,
                  "%YAML:1.0\n---\nlayout:\n  team_offset: [ -0.02, 0.0 ]\n"
                  "  id_offset: [ 0.02, 0.0 ]\n  patch_size: 0.025\n  robot_size: 0.075\n"
                  "  robot_height: 0.06\n  ball_radius: 0.02135\n"
                  "  team_colours: [ blue, yellow ]\n  id_colours: [ green, pink ]\n"
                  "  ball_colour: orange\n");
  const PatchLayout l = ReadPatchLayout(path);
  EXPECT_EQ(l.team_offset, (Vec2{-0.02, 0.0}));
  EXPECT_DOUBLE_EQ(l.patch_size, 0.025);
  EXPECT_DOUBLE_EQ(l.robot_height, 0.06);
  EXPECT_EQ(l.id_colours, (std::vector<std::string>{"green", "pink"}));
  // A CAL.yaml will do.
  Calibration c;
  c.camera = LookAt(640, 480, 600, {0, 0, 2}, {0, 0, 0});
  c.classes = DefaultColourClasses();
  c.field = FieldGeometry::Mirosot96();
  c.layout = l;
  c.robot_team = {0, 1};
  c.robot_id = {0, 0};
  WriteCalibration(dir.Path("cal.yaml"), c);
  EXPECT_EQ(ReadPatchLayout(dir.Path("cal.yaml")), l);
  test::WriteFile(path, "%YAML:1.0\n---\nlayout:\n  team_offset: [ -0.02, 0.0 ]\n");
  test::ExpectDataError([&] { ReadPatchLayout(path); }, path, "layout.id_offset", "missing");
}

}  // namespace
}  // namespace soty::vision

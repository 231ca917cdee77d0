#include "soty/vision/calibrate.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "vision/quiet_decoder.hpp"

namespace soty::vision {

bool CalibrateOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (video.empty() && camera < 0) return fail("give a VIDEO file or --camera N");
  if (!video.empty() && camera >= 0) return fail("give a VIDEO file or --camera N, not both");
  if (out.empty()) return fail("--out: required");
  if (frame < 0) return fail("--frame: must be >= 0");
  if (!FieldGeometry::FromName(field_name)) return fail("--field: unknown preset");
  if (robots < 1 || robots > 3) return fail("--robots: in [1, 3]");
  if (!(focal >= 0.0 && std::isfinite(focal))) return fail("--focal: must be >= 0 pixels");
  return true;
}

std::vector<FieldMark> CalibrationMarks(const FieldGeometry& f) {
  const double x = f.HalfLength(), y = f.HalfWidth(), g = 0.5 * f.goal_width, c = f.corner;
  return {{"left goal, lower post", {-x, -g}},
          {"left goal, upper post", {-x, g}},
          {"right goal, lower post", {x, -g}},
          {"right goal, upper post", {x, g}},
          {"centre spot", {0.0, 0.0}},
          {"centre line, lower end", {0.0, -y}},
          {"centre line, upper end", {0.0, y}},
          {"lower left corner block, wall end", {-x + c, -y}},
          {"upper left corner block, wall end", {-x + c, y}},
          {"lower right corner block, wall end", {x - c, -y}},
          {"upper right corner block, wall end", {x - c, y}}};
}

std::vector<std::string> SampledClasses(const PatchLayout& l, int robots) {
  std::vector<std::string> v{l.ball_colour, l.team_colours[0], l.team_colours[1]};
  for (int i = 0; i < robots && i < static_cast<int>(l.id_colours.size()); ++i)
    v.push_back(l.id_colours[i]);
  return v;
}

struct CalibrationSession::Impl {
  FieldGeometry field;
  PatchLayout layout;
  int robots = 1;
  cv::Mat image;
  std::vector<FieldMark> marks;
  std::vector<std::string> colours;
  // One entry per step taken: a mark's pixel (or skipped), then a colour sample.
  struct Step {
    bool skipped = false;
    Vec2 pixel;
    std::array<double, 3> rgb{};
  };
  std::vector<Step> steps;
  CameraModel fitted;
  bool has_fit = false;

  std::size_t total() const { return marks.size() + colours.size(); }
};

CalibrationSession::CalibrationSession(const FieldGeometry& field, const PatchLayout& layout,
                                       int robots, const cv::Mat& image)
    : impl_(std::make_unique<Impl>()) {
  impl_->field = field;
  impl_->layout = layout;
  impl_->robots = robots;
  impl_->image = image.clone();
  impl_->marks = CalibrationMarks(field);
  impl_->colours = SampledClasses(layout, robots);
}

CalibrationSession::~CalibrationSession() = default;

bool CalibrationSession::Done() const {
  return impl_->steps.size() >= impl_->total();
}

int CalibrationSession::marks_clicked() const {
  int n = 0;
  for (std::size_t i = 0; i < impl_->steps.size() && i < impl_->marks.size(); ++i)
    n += impl_->steps[i].skipped ? 0 : 1;
  return n;
}

void CalibrationSession::Click(Vec2 pixel) {
  Impl& m = *impl_;
  if (Done()) return;
  Impl::Step s;
  s.pixel = pixel;
  if (m.steps.size() >= m.marks.size()) {
    // A colour sample: the mean of the 5x5 pixels around the click.
    const int x = static_cast<int>(std::lround(pixel.x)),
              y = static_cast<int>(std::lround(pixel.y));
    const cv::Rect r = cv::Rect(x - 2, y - 2, 5, 5) & cv::Rect(0, 0, m.image.cols, m.image.rows);
    if (r.area() == 0) return;
    const cv::Scalar mean = cv::mean(m.image(r));
    s.rgb = {mean[2], mean[1], mean[0]};
  }
  m.steps.push_back(s);
}

void CalibrationSession::Skip() {
  Impl& m = *impl_;
  if (m.steps.size() < m.marks.size()) m.steps.push_back({true, {}, {}});
}

void CalibrationSession::Undo() {
  if (!impl_->steps.empty()) impl_->steps.pop_back();
  impl_->has_fit = false;
}

std::string CalibrationSession::Prompt() const {
  const Impl& m = *impl_;
  const std::size_t i = m.steps.size();
  if (i < m.marks.size())
    return "click the " + m.marks[i].name + " (" + std::to_string(i + 1) + "/" +
           std::to_string(m.marks.size()) + "; s skip, u undo)";
  if (i < m.total()) return "click a " + m.colours[i - m.marks.size()] + " patch (u undo)";
  return "done: field fitted (green)";
}

void CalibrationSession::Draw(cv::Mat* out) const {
  const Impl& m = *impl_;
  m.image.copyTo(*out);
  const cv::Scalar red(40, 40, 240), white(255, 255, 255), green(60, 220, 60);
  if (m.has_fit) {
    std::vector<cv::Point> pts;
    const std::vector<Vec2> outline = m.field.Outline();
    for (std::size_t i = 0; i < outline.size(); ++i) {
      const Vec2 a = outline[i], b = outline[(i + 1) % outline.size()];
      for (int j = 0; j < 20; ++j) {
        const Vec2 p = a + (b - a) * (j / 20.0);
        Vec2 px;
        if (m.fitted.Project({p.x, p.y, 0.0}, &px))
          pts.emplace_back(static_cast<int>(std::lround(px.x)),
                           static_cast<int>(std::lround(px.y)));
      }
    }
    cv::polylines(*out, pts, true, green, 1, cv::LINE_AA);
  }
  for (std::size_t i = 0; i < m.steps.size(); ++i) {
    const Impl::Step& s = m.steps[i];
    if (s.skipped) continue;
    const cv::Point p(static_cast<int>(std::lround(s.pixel.x)),
                      static_cast<int>(std::lround(s.pixel.y)));
    if (i < m.marks.size()) {
      cv::drawMarker(*out, p, red, cv::MARKER_CROSS, 10, 1, cv::LINE_AA);
      cv::putText(*out, std::to_string(i + 1), p + cv::Point(4, -4), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                  red, 1, cv::LINE_AA);
    } else {
      cv::rectangle(*out, cv::Rect(p.x - 3, p.y - 3, 7, 7), white, 1);
      cv::putText(*out, m.colours[i - m.marks.size()], p + cv::Point(5, 12),
                  cv::FONT_HERSHEY_SIMPLEX, 0.35, white, 1, cv::LINE_AA);
    }
  }
  cv::rectangle(*out, cv::Rect(0, 0, out->cols, 18), cv::Scalar(0, 0, 0), cv::FILLED);
  cv::putText(*out, Prompt(), cv::Point(4, 13), cv::FONT_HERSHEY_SIMPLEX, 0.42, white, 1,
              cv::LINE_AA);
}

Calibration CalibrationSession::Solve(const CalibrateOptions& o, double* rms) {
  Impl& m = *impl_;
  if (!Done()) throw UsageError("calibration: not every mark and colour has been clicked");
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  for (std::size_t i = 0; i < m.marks.size(); ++i) {
    if (m.steps[i].skipped) continue;
    object.emplace_back(static_cast<float>(m.marks[i].at.x), static_cast<float>(m.marks[i].at.y),
                        0.f);
    image.emplace_back(static_cast<float>(m.steps[i].pixel.x),
                       static_cast<float>(m.steps[i].pixel.y));
  }
  if (object.size() < 6)
    throw UsageError("calibration: " + std::to_string(object.size()) +
                     " field marks clicked, at least 6 are needed");
  const int w = m.image.cols, h = m.image.rows;
  const double f0 = o.focal > 0.0 ? o.focal : static_cast<double>(w);
  cv::Mat k = (cv::Mat_<double>(3, 3) << f0, 0, 0.5 * (w - 1), 0, f0, 0.5 * (h - 1), 0, 0, 1);
  cv::Mat dist = cv::Mat::zeros(1, 5, CV_64F);
  int flags = cv::CALIB_USE_INTRINSIC_GUESS | cv::CALIB_FIX_PRINCIPAL_POINT |
              cv::CALIB_FIX_ASPECT_RATIO | cv::CALIB_ZERO_TANGENT_DIST | cv::CALIB_FIX_K2 |
              cv::CALIB_FIX_K3;
  if (!o.distortion) flags |= cv::CALIB_FIX_K1;
  if (o.focal > 0.0) flags |= cv::CALIB_FIX_FOCAL_LENGTH;
  std::vector<cv::Mat> rvecs, tvecs;
  try {
    *rms = cv::calibrateCamera(std::vector<std::vector<cv::Point3f>>{object},
                               std::vector<std::vector<cv::Point2f>>{image}, cv::Size(w, h), k,
                               dist, rvecs, tvecs, flags);
  } catch (const cv::Exception& e) {
    throw UsageError(std::string("calibration: the camera fit failed: ") + e.err);
  }
  cv::Mat r;
  cv::Rodrigues(rvecs[0], r);
  CameraModel cam;
  cam.width = w;
  cam.height = h;
  cam.fx = k.at<double>(0, 0);
  cam.fy = k.at<double>(1, 1);
  cam.cx = k.at<double>(0, 2);
  cam.cy = k.at<double>(1, 2);
  for (int i = 0; i < 5; ++i) cam.dist[i] = dist.at<double>(0, i);
  for (int i = 0; i < 9; ++i) cam.rotation[i] = r.at<double>(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) cam.translation[i] = tvecs[0].at<double>(i, 0);
  m.fitted = cam;
  m.has_fit = true;

  Calibration cal;
  cal.camera = cam;
  cal.field = m.field;
  cal.layout = m.layout;
  for (std::size_t i = 0; i < m.colours.size(); ++i) {
    ColourClass c;
    c.name = m.colours[i];
    c.rgb = m.steps[m.marks.size() + i].rgb;
    // Light may fall to less than half of what the clicked patch got; keep the floor below it.
    c.min_brightness = std::max(15.0, 0.35 * (c.rgb[0] + c.rgb[1] + c.rgb[2]) / 3.0);
    cal.classes.push_back(c);
  }
  for (int t = 0; t < 2; ++t) {
    for (int i = 0; i < m.robots; ++i) {
      cal.robot_team.push_back(t);
      cal.robot_id.push_back(i);
    }
  }
  return cal;
}

namespace {

constexpr const char* kWindow = "soty-record calibrate";

void OnMouse(int event, int x, int y, int, void* user) {
  if (event == cv::EVENT_LBUTTONDOWN)
    static_cast<CalibrationSession*>(user)->Click({double(x), double(y)});
}

// The clicks file: one event per line, `X Y` (a click at pixel X, Y), `skip` or `undo`;
// `#` starts a comment.
struct ScriptEvent {
  enum Kind { kClick, kSkip, kUndo } kind;
  Vec2 at;
};

std::vector<ScriptEvent> ReadClicks(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DataError(path, "", "cannot open the clicks file");
  std::vector<ScriptEvent> events;
  std::string line;
  for (int no = 1; std::getline(in, line); ++no) {
    if (const std::size_t h = line.find('#'); h != std::string::npos) line.resize(h);
    std::istringstream s(line);
    std::string first;
    if (!(s >> first)) continue;
    if (first == "skip") {
      events.push_back({ScriptEvent::kSkip, {}});
    } else if (first == "undo") {
      events.push_back({ScriptEvent::kUndo, {}});
    } else {
      std::istringstream xs(line);
      double x = 0, y = 0;
      std::string rest;
      if (!(xs >> x >> y) || (xs >> rest) || !std::isfinite(x) || !std::isfinite(y))
        throw DataError(path, "line " + std::to_string(no),
                        "expected `X Y`, `skip` or `undo`, got '" + line + "'");
      events.push_back({ScriptEvent::kClick, {x, y}});
    }
  }
  return events;
}

}  // namespace

CalibrateSummary RunCalibration(const CalibrateOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  std::error_code ec;
  if (!o.overwrite && std::filesystem::exists(o.out, ec))
    throw DataError(o.out, "", "exists (pass --overwrite to replace it)");
  const std::string source = o.video.empty() ? "camera " + std::to_string(o.camera) : o.video;
  if (!o.video.empty() && !std::filesystem::is_regular_file(o.video, ec))
    throw DataError(o.video, "", "no such file");
  std::vector<ScriptEvent> script;
  if (!o.clicks.empty()) script = ReadClicks(o.clicks);
  cv::Mat image;
  {
    cv::VideoCapture cap;
    QuietVideoDecoder();
    try {
      if (o.video.empty())
        cap.open(o.camera);
      else
        cap.open(o.video, cv::CAP_FFMPEG);
    } catch (const cv::Exception& e) {
      throw DataError(source, "", std::string("cannot open: ") + e.err);
    }
    if (!cap.isOpened()) throw DataError(source, "", "cannot open as a video (unknown format?)");
    for (int i = 0; i <= o.frame; ++i) {
      if (!cap.read(image) || image.empty())
        throw DataError(source, "frame " + std::to_string(o.frame), "cannot read that frame");
    }
  }
  CalibrationSession session(*FieldGeometry::FromName(o.field_name), PatchLayout{}, o.robots,
                             image);
  cv::Mat shown;
  try {
    cv::namedWindow(kWindow, cv::WINDOW_AUTOSIZE);
  } catch (const cv::Exception& e) {
    throw UsageError(std::string("calibrate: cannot open a window (no display? run under "
                                 "xvfb-run): ") +
                     e.err);
  }
  cv::setMouseCallback(kWindow, OnMouse, &session);
  std::size_t next = 0;
  bool quit = false;
  while (!session.Done() && !quit) {
    if (!o.clicks.empty()) {
      if (next >= script.size()) {
        cv::destroyWindow(kWindow);
        throw DataError(
            o.clicks, "",
            "ends before every mark and colour was clicked (next: " + session.Prompt() + ")");
      }
      const ScriptEvent& e = script[next++];
      if (e.kind == ScriptEvent::kClick) session.Click(e.at);
      if (e.kind == ScriptEvent::kSkip) session.Skip();
      if (e.kind == ScriptEvent::kUndo) session.Undo();
    }
    session.Draw(&shown);
    cv::imshow(kWindow, shown);
    const int key = cv::waitKey(o.clicks.empty() ? 30 : 1);
    if (key == 'q' || key == 27) quit = true;
    if (key == 's') session.Skip();
    if (key == 'u') session.Undo();
  }
  if (quit) {
    cv::destroyWindow(kWindow);
    throw UsageError("calibrate: quit before the end; nothing written");
  }
  CalibrateSummary summary;
  Calibration cal = session.Solve(o, &summary.reprojection_error);
  session.Draw(&shown);
  cv::imshow(kWindow, shown);
  cv::waitKey(o.clicks.empty() ? 1500 : 1);
  cv::destroyWindow(kWindow);
  cv::waitKey(1);
  if (!o.screenshot.empty() && !cv::imwrite(o.screenshot, shown))
    throw DataError(o.screenshot, "", "cannot write the screenshot");
  WriteCalibration(o.out, cal, o.overwrite);
  summary.marks = session.marks_clicked();
  summary.classes = static_cast<int>(cal.classes.size());
  return summary;
}

}  // namespace soty::vision

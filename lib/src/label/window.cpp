#include "soty/label/window.hpp"
#include "label/window_layout.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <opencv2/imgproc.hpp>

#include "soty/core/error.hpp"

namespace soty::label {
namespace {

constexpr int kGap = 6;
constexpr int kStatusLine = 24;
const cv::Scalar kPanel{45, 45, 45};
const cv::Scalar kStripBack{70, 70, 70};
const cv::Scalar kText{230, 230, 230};
const cv::Scalar kDim{160, 160, 160};
const cv::Scalar kPlayhead{255, 255, 255};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.5;

void Text(cv::Mat* img, const std::string& s, cv::Point at, const cv::Scalar& c,
          double scale = kFontScale) {
  cv::putText(*img, s, at, kFont, scale, c, 1, cv::LINE_AA);
}

int TextWidth(const std::string& s, double scale = kFontScale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline).width;
}

std::string Speed(double s) {
  char buf[32];
  if (s >= 1.0)
    std::snprintf(buf, sizeof buf, "x%g", s);
  else
    std::snprintf(buf, sizeof buf, "x1/%g", 1.0 / s);
  return buf;
}

cv::Scalar EventColour(const io::Event& e) {
  switch (e.kind) {
    case io::EventKind::kGoal: return view::RobotColour(e.team);
    case io::EventKind::kFreeBall: return {200, 200, 60};
    case io::EventKind::kKickoff: return {200, 200, 200};
    default: return {120, 120, 120};
  }
}

// Maps frames onto a strip's x pixels, for frames in [lo, hi].
struct StripScale {
  cv::Rect strip;
  std::int64_t lo = 0;
  std::int64_t hi = 1;  // > lo
  int X(std::int64_t f) const {
    const double t = static_cast<double>(f - lo) / static_cast<double>(hi - lo);
    return strip.x + static_cast<int>(std::lround(t * (strip.width - 1)));
  }
  // Pixel span [x0, x1] of frames [a, b], at least one pixel wide, clipped to the strip.
  bool Span(std::int64_t a, std::int64_t b, int* x0, int* x1) const {
    if (b < lo || a > hi) return false;
    *x0 = X(std::max(a, lo));
    *x1 = std::max(*x0, X(std::min(b, hi)));
    return true;
  }
};

void DrawStrip(cv::Mat* img, const StripScale& sc, const Session& s, const io::GameLog& log) {
  const cv::Rect& r = sc.strip;
  cv::rectangle(*img, r, kStripBack, cv::FILLED);
  int x0 = 0, x1 = 0;
  const int under = s.LabelAt(s.playhead());
  for (std::size_t i = 0; i < s.labels().intervals.size(); ++i) {
    const io::LabelInterval& l = s.labels().intervals[i];
    if (!sc.Span(l.start_frame, l.end_frame, &x0, &x1)) continue;
    const cv::Rect bar(x0, r.y + 7, x1 - x0 + 1, r.height - 9);
    cv::rectangle(*img, bar, ClassColour(l.cls, s.labels().classes), cv::FILLED);
    if (static_cast<int>(i) == under) cv::rectangle(*img, bar, kPlayhead, 1);
  }
  if (const auto& open = s.open_interval()) {
    const std::int64_t a = std::min(open->start, s.playhead());
    const std::int64_t b = std::max(open->start, s.playhead());
    if (sc.Span(a, b, &x0, &x1)) {
      const cv::Rect bar(x0, r.y + 7, x1 - x0 + 1, r.height - 9);
      // Hatched: the interval is not a label until it is closed.
      cv::Mat roi = (*img)(bar & cv::Rect(0, 0, img->cols, img->rows));
      for (int x = -roi.rows; x < roi.cols; x += 6)
        cv::line(roi, {x, roi.rows}, {x + roi.rows, 0}, ClassColour(open->cls, s.labels().classes),
                 2);
      cv::rectangle(*img, bar, ClassColour(open->cls, s.labels().classes), 1);
    }
  }
  for (const io::Event& e : log.events) {
    if (e.frame < sc.lo || e.frame > sc.hi) continue;
    const int x = sc.X(e.frame);
    const int h = e.kind == io::EventKind::kGoal ? 6 : 4;
    cv::line(*img, {x, r.y}, {x, r.y + h}, EventColour(e), e.kind == io::EventKind::kGoal ? 3 : 1);
  }
  const int px = sc.X(s.playhead());
  cv::line(*img, {px, r.y}, {px, r.y + r.height - 1}, kPlayhead, 2);
}

void DrawHelp(cv::Mat* img, const cv::Rect& field, const ClassSet& classes) {
  const std::vector<KeyHelp> map = KeyMap(classes);
  const int line = 22;
  const int width = std::min(field.width - 40, 800);
  const int height = line * static_cast<int>(map.size() + 3);
  const cv::Rect box(field.x + (field.width - width) / 2, field.y + (field.height - height) / 2,
                     width, height);
  cv::Mat roi = (*img)(box);
  cv::Mat dark(roi.size(), roi.type(), cv::Scalar(15, 15, 15));
  cv::addWeighted(roi, 0.2, dark, 0.8, 0.0, roi);
  cv::rectangle(*img, box, kDim, 1);
  int y = box.y + line + 4;
  Text(img, "soty-label keys (h hides this help)", {box.x + 16, y}, kText, 0.6);
  y += line + 6;
  for (const KeyHelp& k : map) {
    Text(img, k.keys, {box.x + 16, y}, {120, 230, 255});
    Text(img, k.action, {box.x + 190, y}, kText);
    y += line;
  }
}

}  // namespace

bool WindowOptions::IsValid(std::string* why) const {
  if (!view.IsValid(why)) return false;
  if (strip_height < 12 || strip_height > 200) {
    if (why) *why = "strip_height must be in [12, 200] pixels";
    return false;
  }
  if (!(detail_seconds > 0.0 && std::isfinite(detail_seconds))) {
    if (why) *why = "detail_seconds must be > 0";
    return false;
  }
  return true;
}

cv::Scalar ClassColour(LabelClass cls, const ClassSet& classes) {
  // By name (the class's key): the same colour for a class in every set.
  switch (ClassKeyDigit(classes.Name(cls))) {
    case 1:
      return {220, 80, 200};  // sweep_ball: magenta
    case 2:
      return {60, 60, 235};  // block: red
    case 3:
      return {80, 200, 80};  // guard: green
    case 4:
      return {235, 170, 40};  // keeper_out: blue
    case 5:
      return {40, 200, 230};  // clear_wing: yellow
    default:
      return {175, 175, 175};  // grey: explicit none
  }
}

WindowLayout LayoutFor(const FieldGeometry& field, const WindowOptions& options) {
  WindowLayout l;
  const cv::Size f = view::ImageSizeFor(field, options.view);
  l.field = {0, 0, f.width, f.height};
  const int x = 8, w = f.width - 16;
  l.overview = {x, f.height + kGap, w, options.strip_height};
  l.detail = {x, l.overview.y + l.overview.height + kGap, w, options.strip_height};
  l.status = {0, l.detail.y + l.detail.height + kGap, f.width, 2 * kStatusLine + 4};
  l.size = {f.width, l.status.y + l.status.height};
  return l;
}

int OverviewX(const cv::Rect& strip, std::int64_t frame, std::int64_t num_frames) {
  return StripScale{strip, 0, std::max<std::int64_t>(1, num_frames - 1)}.X(frame);
}

std::string StatusText(const Session& s, const io::GameLog& log) {
  const std::int64_t f = s.playhead();
  char buf[160];
  std::snprintf(buf, sizeof buf, "frame %lld/%lld  t %.2f s  %s %s",
                static_cast<long long>(f), static_cast<long long>(s.num_frames() - 1),
                log.time[static_cast<std::size_t>(f)], Speed(s.speed()).c_str(),
                s.playing() ? "playing" : "paused");
  std::string out = buf;
  if (const auto& open = s.open_interval()) {
    out += "  | drawing " + std::string(s.labels().classes.Name(open->cls)) + " " +
           std::to_string(std::min(open->start, f)) + ".." +
           std::to_string(std::max(open->start, f));
  }
  out += "  | " + std::to_string(s.labels().intervals.size()) + " labels  | ";
  out += s.saved() ? "saved" : "UNSAVED";
  return out;
}

void DrawWindow(const Session& s, const io::GameLog& log, const WindowOptions& options,
                cv::Mat* image) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("window options: " + why);
  const WindowLayout layout = LayoutFor(log.header.field, options);
  if (image->size() != layout.size || image->type() != CV_8UC3) image->create(layout.size, CV_8UC3);
  image->setTo(kPanel);
  view::ViewOptions vo = options.view;
  vo.trails = s.trails();
  vo.velocities = s.velocities();
  cv::Mat field = (*image)(layout.field);
  view::DrawFrame(log, s.playhead(), vo, &field);

  const std::int64_t n = s.num_frames();
  DrawStrip(image, StripScale{layout.overview, 0, std::max<std::int64_t>(1, n - 1)}, s, log);
  const auto half = std::max<std::int64_t>(
      1, std::llround(0.5 * options.detail_seconds / s.frame_period()));
  DrawStrip(image, StripScale{layout.detail, s.playhead() - half, s.playhead() + half}, s, log);

  // Status: line 1 the state, line 2 the go-to entry, the message or the label under the
  // playhead, with the class legend on the right.
  const int y1 = layout.status.y + kStatusLine - 6, y2 = y1 + kStatusLine;
  std::string status = StatusText(s, log);
  const std::string saved = s.saved() ? "saved" : "UNSAVED";
  status.resize(status.size() - saved.size());
  if (!options.title.empty()) status = options.title + "  " + status;
  Text(image, status, {10, y1}, kText);
  Text(image, saved, {10 + TextWidth(status), y1},
       s.saved() ? cv::Scalar(120, 220, 120) : cv::Scalar(80, 80, 255));
  std::string line2;
  cv::Scalar colour2 = kDim;
  if (s.goto_entry()) {
    line2 = "go to frame: " + *s.goto_entry() + "_  (enter go, esc cancel)";
    colour2 = {120, 230, 255};
  } else if (!s.message().empty()) {
    line2 = s.message();
    colour2 = {120, 230, 255};
  } else if (const int at = s.LabelAt(s.playhead()); at >= 0) {
    const io::LabelInterval& l = s.labels().intervals[static_cast<std::size_t>(at)];
    line2 = "under the playhead: " + std::string(s.labels().classes.Name(l.cls)) + " " +
            std::to_string(l.start_frame) + ".." + std::to_string(l.end_frame) + " by " +
            l.annotator;
  } else {
    line2 = "unlabelled";
  }
  Text(image, line2, {10, y2}, colour2);
  int x = layout.size.width - 10;
  // The legend, right to left: none, then the classes from the last to the first.
  const ClassSet& classes = s.labels().classes;
  for (int v = 0; v <= classes.size(); ++v) {
    const LabelClass cls = v == 0 ? LabelClass::kNone : ClassAt(classes.size() - v);
    const std::string_view cname = classes.Name(cls);
    const std::string name = std::to_string(ClassKeyDigit(cname)) + " " + std::string(cname);
    x -= TextWidth(name) + 22;
    cv::rectangle(*image, cv::Rect(x, y2 - 11, 12, 12), ClassColour(cls, classes), cv::FILLED);
    Text(image, name, {x + 16, y2}, kText);
  }
  Text(image, "h help", {x - TextWidth("h help") - 22, y2}, kDim);
  if (s.help()) DrawHelp(image, layout.field, s.labels().classes);
}

}  // namespace soty::label

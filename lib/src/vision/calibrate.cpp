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
  if (video.empty() && camera < 0) return fail("give a VIDEO file or `camera` N");
  if (!video.empty() && camera >= 0) return fail("give a VIDEO file or `camera` N, not both");
  if (out.empty()) return fail("`out`: required");
  if (frame < 0) return fail("`frame`: must be >= 0");
  if (!FieldGeometry::FromName(field_name)) return fail("`field`: unknown preset");
  if (robots < 1 || robots > 3) return fail("`robots`: in [1, 3]");
  if (!(focal >= 0.0 && std::isfinite(focal))) return fail("`focal`: must be >= 0 pixels");
  if (!(max_reprojection_error > 0.0 && std::isfinite(max_reprojection_error)))
    return fail("`max_reprojection_error`: must be > 0 pixels");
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

// ---------------------------------------------------------------------------------------------
// Refining the clicked marks on the image

namespace {

// One field line through a mark: the rays from the mark along it (unit directions, metres of
// the line on each) and what the line is: the edge of the carpet against a white wall (the
// carpet on the side of `carpet`, a unit normal) or the white centre line (a ridge).
struct MarkLine {
  std::vector<std::pair<Vec2, double>> rays;
  bool ridge = false;
  Vec2 carpet;
};

std::vector<MarkLine> MarkLines(const FieldGeometry& f, int mark) {
  const double hx = f.HalfLength(), hy = f.HalfWidth(), g = 0.5 * f.goal_width, c = f.corner;
  const double centre_reach = std::min(0.15, 0.9 * f.centre_circle_radius);
  const double r2 = 1.0 / std::sqrt(2.0);
  auto edge = [](Vec2 dir, double len, Vec2 carpet) {
    return MarkLine{{{dir, len}}, false, carpet};
  };
  switch (mark) {
    case 0:
    case 1:
    case 2:
    case 3: {  // goal posts: the side wall and the goal box's side
      const double sx = mark < 2 ? -1.0 : 1.0, sy = mark % 2 == 0 ? -1.0 : 1.0;
      return {edge({0.0, sy}, hy - c - g, {-sx, 0.0}), edge({sx, 0.0}, f.goal_depth, {0.0, -sy})};
    }
    case 4:  // the centre spot: on the centre line only
      return {MarkLine{{{{0.0, 1.0}, centre_reach}, {{0.0, -1.0}, centre_reach}}, true, {}}};
    case 5:
    case 6: {  // the centre line's ends: the line and the wall it meets
      const double sy = mark == 5 ? -1.0 : 1.0;
      return {MarkLine{{{{0.0, -sy}, hy - f.centre_circle_radius}}, true, {}},
              MarkLine{{{{1.0, 0.0}, hx - c}, {{-1.0, 0.0}, hx - c}}, false, {0.0, -sy}}};
    }
    default: {  // corner blocks' wall ends: the side wall and the block's diagonal
      const int i = mark - 7;
      const double sx = i < 2 ? -1.0 : 1.0, sy = i % 2 == 0 ? -1.0 : 1.0;
      return {edge({-sx, 0.0}, f.length - 2.0 * c, {0.0, -sy}),
              edge({sx * r2, -sy * r2}, c * std::sqrt(2.0), {-sx * r2, -sy * r2})};
    }
  }
}

// Bilinear grey level at a pixel (OpenCV's coordinates); -1 outside the image.
double Grey(const cv::Mat& grey, Vec2 p) {
  if (!(p.x >= 0.0 && p.y >= 0.0 && p.x <= grey.cols - 1.001 && p.y <= grey.rows - 1.001))
    return -1.0;
  const int x = static_cast<int>(p.x), y = static_cast<int>(p.y);
  const double ax = p.x - x, ay = p.y - y;
  const float* r0 = grey.ptr<float>(y);
  const float* r1 = grey.ptr<float>(y + 1);
  return (1 - ay) * ((1 - ax) * r0[x] + ax * r0[x + 1]) + ay * ((1 - ax) * r1[x] + ax * r1[x + 1]);
}

constexpr double kStep = 0.25;  // pixels between the samples of a profile

// Where along `n` (a unit image direction, from the carpet to the wall) around `p` the edge is:
// the strongest rise, then its half-contrast crossing. False if there is none clear.
bool FindEdge(const cv::Mat& grey, Vec2 p, Vec2 n, double search, Vec2* at) {
  const int m = static_cast<int>(std::ceil(search / kStep));
  std::vector<double> g(static_cast<std::size_t>(2 * m + 1));
  for (int i = -m; i <= m; ++i) {
    g[i + m] = Grey(grey, p + n * (i * kStep));
    if (g[i + m] < 0.0) return false;
  }
  int best = -1;
  double rise = 0.0;
  const int d = static_cast<int>(1.0 / kStep);  // a pixel apart
  for (int i = d; i + d < static_cast<int>(g.size()); ++i)
    if (g[i + d] - g[i - d] > rise) {
      rise = g[i + d] - g[i - d];
      best = i;
    }
  if (best < 0) return false;
  const int w = static_cast<int>(3.0 / kStep);  // the levels: within 3 pixels either side
  double lo = g[best], hi = g[best];
  for (int i = std::max(0, best - w); i <= best; ++i) lo = std::min(lo, g[i]);
  for (int i = best; i <= std::min(static_cast<int>(g.size()) - 1, best + w); ++i)
    hi = std::max(hi, g[i]);
  if (hi - lo < 40.0) return false;
  const double mid = 0.5 * (lo + hi);
  int i = best;
  while (i > 0 && g[i] > mid) --i;
  while (i + 1 < static_cast<int>(g.size()) && g[i + 1] <= mid) ++i;
  if (i + 1 >= static_cast<int>(g.size()) || g[i + 1] == g[i]) return false;
  const double s = (i + (mid - g[i]) / (g[i + 1] - g[i]) - m) * kStep;
  *at = p + n * s;
  return true;
}

// The centre of a thin bright line crossing the profile along `n` around `p`.
bool FindRidge(const cv::Mat& grey, Vec2 p, Vec2 n, double search, Vec2* at) {
  const int m = static_cast<int>(std::ceil(search / kStep));
  std::vector<double> g(static_cast<std::size_t>(2 * m + 1));
  for (int i = -m; i <= m; ++i) {
    g[i + m] = Grey(grey, p + n * (i * kStep));
    if (g[i + m] < 0.0) return false;
  }
  std::vector<double> sorted = g;
  std::nth_element(sorted.begin(), sorted.begin() + m, sorted.end());
  const double base = sorted[m];
  const int best = static_cast<int>(std::max_element(g.begin(), g.end()) - g.begin());
  const double peak = g[best] - base;
  if (peak < 30.0) return false;
  const int w = static_cast<int>(2.0 / kStep);
  double sw = 0.0, ss = 0.0;
  for (int i = std::max(0, best - w); i <= std::min(2 * m, best + w); ++i) {
    const double v = std::max(0.0, g[i] - base - 0.2 * peak);
    sw += v;
    ss += v * (i - m) * kStep;
  }
  if (sw <= 0.0) return false;
  *at = p + n * (ss / sw);
  return true;
}

// A straight line through points (total least squares), with one pass dropping outliers.
bool FitLine(std::vector<Vec2> pts, Vec2* point, Vec2* dir) {
  for (int pass = 0; pass < 2; ++pass) {
    if (pts.size() < 4) return false;
    Vec2 c;
    for (Vec2 q : pts) c = c + q;
    c = c / static_cast<double>(pts.size());
    double sxx = 0, syy = 0, sxy = 0;
    for (Vec2 q : pts) {
      sxx += (q.x - c.x) * (q.x - c.x);
      syy += (q.y - c.y) * (q.y - c.y);
      sxy += (q.x - c.x) * (q.y - c.y);
    }
    const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    *point = c;
    *dir = {std::cos(angle), std::sin(angle)};
    const Vec2 nrm{-dir->y, dir->x};
    std::vector<double> res;
    for (Vec2 q : pts) res.push_back(std::abs(Dot(q - c, nrm)));
    std::vector<double> sorted = res;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double cut = std::max(0.5, 3.0 * sorted[sorted.size() / 2]);
    std::vector<Vec2> kept;
    for (std::size_t i = 0; i < pts.size(); ++i)
      if (res[i] <= cut) kept.push_back(pts[i]);
    if (kept.size() == pts.size()) return true;
    pts = std::move(kept);
  }
  return pts.size() >= 4;
}

}  // namespace

bool RefineMark(const cv::Mat& image, const CameraModel& rough, const FieldGeometry& field,
                int mark, double search, Vec2* refined) {
  const std::vector<FieldMark> marks = CalibrationMarks(field);
  if (mark < 0 || mark >= static_cast<int>(marks.size()) || image.empty()) return false;
  cv::Mat grey;
  if (image.channels() == 3) {
    cv::cvtColor(image, grey, cv::COLOR_BGR2GRAY);
    grey.convertTo(grey, CV_32F);
  } else {
    image.convertTo(grey, CV_32F);
  }
  const Vec2 at = marks[mark].at;
  auto project = [&](Vec2 q, Vec2* px) { return rough.Project({q.x, q.y, 0.0}, px); };
  Vec2 mark_px;
  if (!project(at, &mark_px)) return false;
  std::vector<std::pair<Vec2, Vec2>> lines;  // (point, direction), pixels
  for (const MarkLine& line : MarkLines(field, mark)) {
    std::vector<Vec2> found;
    for (const auto& [dir, len] : line.rays) {
      for (double d = 0.015; d <= std::min(0.12, len - 0.01); d += 0.004) {
        const Vec2 q = at + dir * d;
        Vec2 p, a, b;
        if (!project(q, &p) || !project(q - dir * 0.002, &a) || !project(q + dir * 0.002, &b))
          continue;
        const Vec2 t = (b - a) / (b - a).Norm();
        Vec2 n{-t.y, t.x};
        if (!line.ridge) {
          Vec2 c;
          if (!project(q + line.carpet * 0.005, &c)) continue;
          if (Dot(n, p - c) < 0.0) n = n * -1.0;  // from the carpet towards the wall
        }
        Vec2 e;
        if (line.ridge ? FindRidge(grey, p, n, search, &e) : FindEdge(grey, p, n, search, &e))
          found.push_back(e);
      }
    }
    Vec2 point, dir;
    if (!FitLine(found, &point, &dir)) return false;
    lines.emplace_back(point, dir);
  }
  Vec2 out;
  if (lines.size() == 1) {  // onto the line, nearest to where the rough camera puts the mark
    const auto& [p, u] = lines[0];
    out = p + u * Dot(mark_px - p, u);
  } else {
    const auto& [p, u] = lines[0];
    const auto& [q, v] = lines[1];
    const double den = Cross(u, v);
    if (std::abs(den) < 0.2) return false;  // nearly parallel in the image
    out = p + u * (Cross(q - p, v) / den);
  }
  if (Distance(out, mark_px) > search + 1.0) return false;
  *refined = out;
  return true;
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
  double clicks_rms = 0.0;                  // pixels, the fit to the raw clicks
  int refined = 0;                          // marks refined by the last Solve
  std::vector<cv::Point2f> refined_pixels;  // where they went
  PositionUncertainty uncertainty;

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

int CalibrationSession::marks_refined() const {
  return impl_->refined;
}
double CalibrationSession::clicks_reprojection_error() const {
  return impl_->clicks_rms;
}
PositionUncertainty CalibrationSession::uncertainty() const {
  return impl_->uncertainty;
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

namespace {

// One planar view's camera by cv::calibrateCamera: the pose, the focal length unless fixed,
// k1 if asked; principal point at the image centre, square pixels.
CameraModel FitCamera(const std::vector<cv::Point3f>& object, const std::vector<cv::Point2f>& image,
                      int w, int h, const CalibrateOptions& o, double* rms) {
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
  return cam;
}

// The camera with its free parameters moved by `dp`: rotation vector (3), translation (3),
// then the focal length and k1 when they were fitted.
CameraModel Perturbed(const CameraModel& cam, const std::vector<double>& dp, bool focal, bool k1) {
  CameraModel c = cam;
  cv::Mat r(3, 3, CV_64F), rv;
  for (int i = 0; i < 9; ++i) r.at<double>(i / 3, i % 3) = cam.rotation[i];
  cv::Rodrigues(r, rv);
  for (int i = 0; i < 3; ++i) rv.at<double>(i, 0) += dp[i];
  cv::Rodrigues(rv, r);
  for (int i = 0; i < 9; ++i) c.rotation[i] = r.at<double>(i / 3, i % 3);
  for (int i = 0; i < 3; ++i) c.translation[i] += dp[3 + i];
  std::size_t j = 6;
  if (focal) {
    c.fx += dp[j];
    c.fy += dp[j++];
  }
  if (k1) c.dist[0] += dp[j];
  return c;
}

// What the residuals of the fit leave uncertain at `height` (PositionUncertainty).
PositionUncertainty Uncertainty(const CameraModel& cam, const std::vector<cv::Point3f>& object,
                                double rms, bool focal, bool k1, const FieldGeometry& field,
                                double height) {
  const int m = 6 + (focal ? 1 : 0) + (k1 ? 1 : 0);
  const int n = 2 * static_cast<int>(object.size());
  PositionUncertainty u;
  if (n <= m) return u;
  const double sigma2 = rms * rms * n / (n - m);  // per coordinate, unbiased
  const std::vector<double> steps{1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-6, 1e-3, 1e-6};
  auto step = [&](int i) { return i < 6 ? steps[i] : (focal && i == 6 ? 1e-3 : 1e-6); };
  // J: d(pixels of the marks) / d(parameters), by central differences.
  cv::Mat jac(n, m, CV_64F);
  for (int i = 0; i < m; ++i) {
    std::vector<double> dp(static_cast<std::size_t>(m), 0.0);
    dp[i] = step(i);
    const CameraModel a = Perturbed(cam, dp, focal, k1);
    dp[i] = -step(i);
    const CameraModel b = Perturbed(cam, dp, focal, k1);
    for (std::size_t k = 0; k < object.size(); ++k) {
      Vec2 pa, pb;
      a.Project({object[k].x, object[k].y, 0.0}, &pa);
      b.Project({object[k].x, object[k].y, 0.0}, &pb);
      jac.at<double>(static_cast<int>(2 * k), i) = (pa.x - pb.x) / (2 * step(i));
      jac.at<double>(static_cast<int>(2 * k + 1), i) = (pa.y - pb.y) / (2 * step(i));
    }
  }
  cv::Mat cov;
  if (cv::invert(jac.t() * jac, cov, cv::DECOMP_SVD) <= 0.0) return u;
  cov *= sigma2;
  std::vector<double> sds;
  for (double fx = -0.9; fx <= 0.91; fx += 0.15)
    for (double fy = -0.9; fy <= 0.91; fy += 0.15) {
      const Vec2 q{fx * field.HalfLength(), fy * field.HalfWidth()};
      Vec2 px;
      if (!cam.Project({q.x, q.y, height}, &px)) continue;
      // G: d(position where the ray through px meets the plane) / d(parameters).
      cv::Mat g(2, m, CV_64F);
      bool ok = true;
      for (int i = 0; i < m && ok; ++i) {
        std::vector<double> dp(static_cast<std::size_t>(m), 0.0);
        dp[i] = step(i);
        Vec2 qa, qb;
        ok = Perturbed(cam, dp, focal, k1).BackProject(px, height, &qa);
        dp[i] = -step(i);
        ok = ok && Perturbed(cam, dp, focal, k1).BackProject(px, height, &qb);
        g.at<double>(0, i) = (qa.x - qb.x) / (2 * step(i));
        g.at<double>(1, i) = (qa.y - qb.y) / (2 * step(i));
      }
      if (!ok) continue;
      const cv::Mat c = g * cov * g.t();
      sds.push_back(std::sqrt(std::max(0.0, c.at<double>(0, 0) + c.at<double>(1, 1))));
    }
  if (sds.empty()) return u;
  std::sort(sds.begin(), sds.end());
  u.median = sds[sds.size() / 2];
  u.max = sds.back();
  return u;
}

std::string OtherPresets(const std::string& name) {
  std::string s;
  for (const char* p : {"mirosot96", "vss3v3"})
    if (name != p) s += (s.empty() ? "`field` " : " or `field` ") + std::string(p);
  return s;
}

}  // namespace

Calibration CalibrationSession::Solve(const CalibrateOptions& o, double* rms) {
  Impl& m = *impl_;
  if (!Done()) throw UsageError("calibration: not every mark and colour has been clicked");
  std::vector<cv::Point3f> object;
  std::vector<cv::Point2f> image;
  std::vector<int> index;  // mark of each point
  for (std::size_t i = 0; i < m.marks.size(); ++i) {
    if (m.steps[i].skipped) continue;
    object.emplace_back(static_cast<float>(m.marks[i].at.x), static_cast<float>(m.marks[i].at.y),
                        0.f);
    image.emplace_back(static_cast<float>(m.steps[i].pixel.x),
                       static_cast<float>(m.steps[i].pixel.y));
    index.push_back(static_cast<int>(i));
  }
  if (object.size() < 6)
    throw UsageError("calibration: " + std::to_string(object.size()) +
                     " field marks clicked, at least 6 are needed");
  const int w = m.image.cols, h = m.image.rows;
  auto refuse = [&](double err, const char* what) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "%.2f px, more than %.2f px", err, o.max_reprojection_error);
    const std::string source = !o.clicks.empty()  ? o.clicks
                               : !o.video.empty() ? o.video
                                                  : "camera " + std::to_string(o.camera);
    throw DataError(source, "",
                    "the " + std::string(what) + " do not fit a " + m.field.name +
                        " field: reprojection error " + buf + ". Is it another field (" +
                        OtherPresets(m.field.name) +
                        ")? Otherwise a mark was clicked in the wrong place or order (u undoes)" +
                        (o.distortion ? "" : ", or the lens bends the lines (`distortion`)"));
  };
  CameraModel cam = FitCamera(object, image, w, h, o, &m.clicks_rms);
  *rms = m.clicks_rms;
  m.refined = 0;
  if (m.clicks_rms > o.max_reprojection_error) refuse(m.clicks_rms, "clicked marks");
  if (o.refine) {
    // Twice: the second search around the first refined fit's prediction, narrower.
    double search = std::clamp(3.0 * m.clicks_rms + 3.0, 4.0, 10.0);
    for (int pass = 0; pass < 2; ++pass) {
      std::vector<cv::Point2f> refined = image;
      int n = 0;
      for (std::size_t k = 0; k < index.size(); ++k) {
        Vec2 px;
        if (RefineMark(m.image, cam, m.field, index[k], search, &px)) {
          refined[k] = cv::Point2f(static_cast<float>(px.x), static_cast<float>(px.y));
          ++n;
        }
      }
      if (n == 0) break;
      double err = 0.0;
      const CameraModel c = FitCamera(object, refined, w, h, o, &err);
      if (err > *rms && pass > 0) break;  // no better than the first pass: keep it
      cam = c;
      *rms = err;
      m.refined = n;
      m.refined_pixels = refined;
      search = std::clamp(3.0 * err + 2.0, 3.0, search);
    }
  }
  if (*rms > o.max_reprojection_error) refuse(*rms, "refined marks");
  m.uncertainty =
      Uncertainty(cam, object, *rms, o.focal <= 0.0, o.distortion, m.field, m.layout.robot_height);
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
    throw DataError(o.out, "", "exists (pass `overwrite` to replace it)");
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
  const PatchLayout layout = o.layout.empty() ? PatchLayout{} : ReadPatchLayout(o.layout);
  if (o.robots > static_cast<int>(layout.id_colours.size()))
    throw DataError(o.layout, "layout.id_colours",
                    "names " + std::to_string(layout.id_colours.size()) +
                        " id colours, fewer than `robots` " + std::to_string(o.robots));
  CalibrationSession session(*FieldGeometry::FromName(o.field_name), layout, o.robots, image);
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
  summary.refined = session.marks_refined();
  summary.clicks_error = session.clicks_reprojection_error();
  summary.uncertainty = session.uncertainty();
  summary.classes = static_cast<int>(cal.classes.size());
  return summary;
}

}  // namespace soty::vision

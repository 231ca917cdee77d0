#include "soty/vision/render.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <numbers>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"

namespace soty::vision {
namespace {

constexpr int kShift = 8;  // sub-pixel bits of the drawing coordinates
constexpr double kScale = 1 << kShift;
constexpr double kVisibleBall = 0.6;  // fraction of the ball that must show to count as visible

const cv::Scalar kFloor(105, 105, 105);
const cv::Scalar kWall(215, 215, 215);
const cv::Scalar kCarpet(22, 22, 22);
const cv::Scalar kLine(200, 200, 200);
const cv::Scalar kRobotSide(55, 55, 55);
const cv::Scalar kRobotTop(32, 32, 32);

cv::Scalar Bgr(const std::array<double, 3>& rgb) {
  return cv::Scalar(rgb[2], rgb[1], rgb[0]);
}

// Projects a field polyline at height z, each edge cut into pieces of at most `step` metres so
// that the lens's curvature shows; points in drawing coordinates (kShift bits).
std::vector<cv::Point> ProjectPath(const CameraModel& cam, const std::vector<Vec2>& pts, double z,
                                   double step, bool closed) {
  std::vector<cv::Point> out;
  const std::size_t n = pts.size();
  const std::size_t edges = closed ? n : n - 1;
  auto put = [&](Vec2 p) {
    Vec2 px;
    if (!cam.Project({p.x, p.y, z}, &px)) return;
    out.emplace_back(static_cast<int>(std::lround(px.x * kScale)),
                     static_cast<int>(std::lround(px.y * kScale)));
  };
  for (std::size_t i = 0; i < edges; ++i) {
    const Vec2 a = pts[i], b = pts[(i + 1) % n];
    const int pieces = std::max(1, static_cast<int>(std::ceil(Distance(a, b) / step)));
    for (int j = 0; j < pieces; ++j) put(a + (b - a) * (static_cast<double>(j) / pieces));
  }
  if (!closed && n > 0) put(pts[n - 1]);
  return out;
}

void FillPath(cv::Mat& img, const std::vector<cv::Point>& pts, const cv::Scalar& colour,
              bool aa = true) {
  if (pts.size() < 3) return;
  const cv::Point* p = pts.data();
  const int n = static_cast<int>(pts.size());
  cv::fillPoly(img, &p, &n, 1, colour, aa ? cv::LINE_AA : cv::LINE_8, kShift);
}

std::vector<Vec2> Square(const Pose& pose, Vec2 centre, double side) {
  const double h = 0.5 * side;
  std::vector<Vec2> v;
  for (Vec2 c : {Vec2{-h, -h}, Vec2{h, -h}, Vec2{h, h}, Vec2{-h, h}})
    v.push_back(pose.position + Rotate(centre + c, pose.heading));
  return v;
}

// The ball's outline as the camera sees it: the circle where the view rays touch the sphere.
std::vector<cv::Point> BallOutline(const CameraModel& cam, Vec2 ball, double r) {
  const Vec3 c{ball.x, ball.y, r};
  const Vec3 e = cam.Centre();
  const Vec3 d{e.x - c.x, e.y - c.y, e.z - c.z};
  const double dn2 = d.x * d.x + d.y * d.y + d.z * d.z;
  const double dn = std::sqrt(dn2);
  const Vec3 u{d.x / dn, d.y / dn, d.z / dn};
  const Vec3 centre{c.x + r * r / dn2 * d.x, c.y + r * r / dn2 * d.y, c.z + r * r / dn2 * d.z};
  const double rho = r * std::sqrt(std::max(0.0, 1.0 - r * r / dn2));
  // Two unit vectors perpendicular to u.
  Vec3 a = std::abs(u.z) < 0.9 ? Vec3{-u.y, u.x, 0.0} : Vec3{1.0, 0.0, 0.0};
  const double ad = a.x * u.x + a.y * u.y + a.z * u.z;
  a = {a.x - ad * u.x, a.y - ad * u.y, a.z - ad * u.z};
  const double an = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  a = {a.x / an, a.y / an, a.z / an};
  const Vec3 b{u.y * a.z - u.z * a.y, u.z * a.x - u.x * a.z, u.x * a.y - u.y * a.x};
  std::vector<cv::Point> out;
  constexpr int kPoints = 48;
  for (int i = 0; i < kPoints; ++i) {
    const double t = 2.0 * std::numbers::pi * i / kPoints;
    const double ct = std::cos(t) * rho, st = std::sin(t) * rho;
    Vec2 px;
    if (!cam.Project({centre.x + ct * a.x + st * b.x, centre.y + ct * a.y + st * b.y,
                      centre.z + ct * a.z + st * b.z},
                     &px))
      continue;
    out.emplace_back(static_cast<int>(std::lround(px.x * kScale)),
                     static_cast<int>(std::lround(px.y * kScale)));
  }
  return out;
}

struct Scene {
  Vec2 ball;
  std::vector<Pose> robots;
};

// The scene at time `t` (seconds since the log's start), interpolated between frames.
Scene SceneAt(const io::GameLog& log, double t) {
  const std::int64_t n = log.num_frames();
  const std::size_t k = log.header.robot_team.size();
  auto it = std::upper_bound(log.time.begin(), log.time.end(), t);
  std::int64_t i1 = std::clamp<std::int64_t>(it - log.time.begin(), 1, n - 1);
  std::int64_t i0 = i1 - 1;
  if (n == 1) i0 = i1 = 0;
  const double t0 = log.time[i0], t1 = log.time[i1];
  double a = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
  // A placement by the referee jumps: never blur across it.
  bool jump = Distance(log.ball[i0], log.ball[i1]) > 0.1;
  for (std::size_t r = 0; r < k; ++r)
    jump = jump || Distance(log.robot(i0, static_cast<int>(r)).position,
                            log.robot(i1, static_cast<int>(r)).position) > 0.1;
  if (jump) a = a < 0.5 ? 0.0 : 1.0;
  Scene s;
  s.ball = log.ball[i0] + (log.ball[i1] - log.ball[i0]) * a;
  for (std::size_t r = 0; r < k; ++r) {
    const Pose& p0 = log.robot(i0, static_cast<int>(r));
    const Pose& p1 = log.robot(i1, static_cast<int>(r));
    s.robots.push_back({p0.position + (p1.position - p0.position) * a,
                        WrapAngle(p0.heading + WrapAngle(p1.heading - p0.heading) * a)});
  }
  return s;
}

class Painter {
 public:
  Painter(const Calibration& cal, const io::GameLogHeader& header) : cal_(cal), header_(header) {
    // The field is drawn once, at kSuper times the resolution without anti-aliasing, then
    // averaged down: each pixel gets the share of it each surface covers. (OpenCV's
    // anti-aliased fill grows a polygon by about half a pixel, which moved the carpet's edge
    // against the walls outwards by that much.)
    constexpr int kSuper = 4;
    CameraModel cam = cal_.camera;
    cam.width *= kSuper;
    cam.height *= kSuper;
    cam.fx *= kSuper;
    cam.fy *= kSuper;
    cam.cx = (cam.cx + 0.5) * kSuper - 0.5;  // pixel centres at integers in both images
    cam.cy = (cam.cy + 0.5) * kSuper - 0.5;
    cv::Mat big(cam.height, cam.width, CV_8UC3, kFloor);
    const FieldGeometry& f = cal_.field;
    const std::vector<Vec2> outline = f.Outline();
    // Walls: a band along the outline, then the carpet inside it.
    const std::vector<cv::Point> wall = ProjectPath(cam, outline, 0.0, 0.02, true);
    const Vec2 a = {0, 0};
    Vec2 px0, px1;
    cam.Project({a.x, a.y, 0}, &px0);
    cam.Project({a.x + f.wall_thickness, a.y, 0}, &px1);
    const int thick = std::max(1, static_cast<int>(std::lround(2.0 * Distance(px0, px1))));
    cv::polylines(big, wall, true, kWall, thick, cv::LINE_8, kShift);
    FillPath(big, wall, kCarpet, false);
    // Centre line and circle, 3 mm of white; the circle a pixel wide.
    std::vector<Vec2> line{{-0.0015, -f.HalfWidth()},
                           {0.0015, -f.HalfWidth()},
                           {0.0015, f.HalfWidth()},
                           {-0.0015, f.HalfWidth()}};
    FillPath(big, ProjectPath(cam, line, 0.0, 0.02, true), kLine, false);
    std::vector<Vec2> circle;
    for (int i = 0; i < 96; ++i) {
      const double t = 2.0 * std::numbers::pi * i / 96;
      circle.push_back(FromPolar(f.centre_circle_radius, t));
    }
    cv::polylines(big, ProjectPath(cam, circle, 0.0, 0.01, true), true, kLine, kSuper, cv::LINE_8,
                  kShift);
    cv::resize(big, background_, cv::Size(cal_.camera.width, cal_.camera.height), 0, 0,
               cv::INTER_AREA);
    ball_colour_ = Bgr(cal_.classes[cal_.ClassIndex(cal_.layout.ball_colour)].rgb);
    for (std::size_t k = 0; k < header_.robot_team.size(); ++k) {
      team_colour_.push_back(
          Bgr(cal_.classes[cal_.ClassIndex(cal_.layout.team_colours[header_.robot_team[k]])].rgb));
      id_colour_.push_back(
          Bgr(cal_.classes[cal_.ClassIndex(cal_.layout.id_colours[header_.robot_id[k]])].rgb));
    }
  }

  // Draws the scene over the background into `img` (8UC3).
  void Draw(const Scene& s, cv::Mat* img) const {
    background_.copyTo(*img);
    const CameraModel& cam = cal_.camera;
    const Vec3 e = cam.Centre();
    // Far to near, so that nearer objects cover farther ones.
    struct Item {
      double depth;
      int robot;  // -1 = ball
    };
    std::vector<Item> items;
    const double rb = cal_.layout.ball_radius;
    auto depth = [&](Vec2 p, double z) { return std::hypot(p.x - e.x, p.y - e.y, z - e.z); };
    items.push_back({depth(s.ball, rb), -1});
    for (std::size_t k = 0; k < s.robots.size(); ++k)
      items.push_back(
          {depth(s.robots[k].position, 0.5 * cal_.layout.robot_height), static_cast<int>(k)});
    std::sort(items.begin(), items.end(),
              [](const Item& a, const Item& b) { return a.depth > b.depth; });
    for (const Item& it : items) {
      if (it.robot < 0) {
        FillPath(*img, BallOutline(cam, s.ball, rb), ball_colour_);
      } else {
        DrawRobot(s.robots[it.robot], it.robot, img);
      }
    }
  }

  // Fraction of the ball not hidden by robots nearer the camera (0 if it is off the image).
  double BallVisible(const Scene& s) const {
    const CameraModel& cam = cal_.camera;
    const std::vector<cv::Point> ball = BallOutline(cam, s.ball, cal_.layout.ball_radius);
    if (ball.size() < 3) return 0.0;
    cv::Rect box = cv::boundingRect(ball);
    box = cv::Rect(box.x >> kShift, box.y >> kShift, (box.width >> kShift) + 2,
                   (box.height >> kShift) + 2);
    const cv::Rect image(0, 0, cam.width, cam.height);
    if ((box & image) != box) return 0.0;
    cv::Mat ball_mask = cv::Mat::zeros(cam.height, cam.width, CV_8U);
    FillPath(ball_mask, ball, cv::Scalar(255), false);
    const double total = cv::countNonZero(ball_mask(box));
    if (total <= 0) return 0.0;
    const Vec3 e = cam.Centre();
    const double ball_depth =
        std::hypot(s.ball.x - e.x, s.ball.y - e.y, cal_.layout.ball_radius - e.z);
    cv::Mat cover = cv::Mat::zeros(cam.height, cam.width, CV_8U);
    for (std::size_t k = 0; k < s.robots.size(); ++k) {
      const Vec2 p = s.robots[k].position;
      if (std::hypot(p.x - e.x, p.y - e.y, 0.5 * cal_.layout.robot_height - e.z) > ball_depth)
        continue;
      std::vector<cv::Point> hull_in;
      for (double z : {0.0, cal_.layout.robot_height}) {
        const auto c =
            ProjectPath(cam, Square(s.robots[k], {}, cal_.layout.robot_size), z, 1.0, true);
        hull_in.insert(hull_in.end(), c.begin(), c.end());
      }
      std::vector<cv::Point> hull;
      cv::convexHull(hull_in, hull);
      FillPath(cover, hull, cv::Scalar(255), false);
    }
    cv::Mat hidden;
    cv::bitwise_and(ball_mask(box), cover(box), hidden);
    return 1.0 - cv::countNonZero(hidden) / total;
  }

  bool RobotVisible(const Pose& p) const {
    const CameraModel& cam = cal_.camera;
    for (Vec2 c : Square(p, {}, cal_.layout.robot_size)) {
      Vec2 px;
      if (!cam.Project({c.x, c.y, cal_.layout.robot_height}, &px)) return false;
      if (px.x < 1 || px.y < 1 || px.x > cam.width - 2 || px.y > cam.height - 2) return false;
    }
    return true;
  }

 private:
  void DrawRobot(const Pose& p, int k, cv::Mat* img) const {
    const CameraModel& cam = cal_.camera;
    const PatchLayout& l = cal_.layout;
    const std::vector<Vec2> base = Square(p, {}, l.robot_size);
    const Vec3 e = cam.Centre();
    for (std::size_t i = 0; i < 4; ++i) {
      const Vec2 a = base[i], b = base[(i + 1) % 4];
      const Vec2 mid = (a + b) * 0.5;
      const Vec2 normal = mid - p.position;
      // Only the sides that face the camera.
      if (Dot(normal, Vec2{e.x, e.y} - mid) <= 0.0) continue;
      std::vector<cv::Point> face;
      Vec2 px;
      for (const Vec3& q : {Vec3{a.x, a.y, 0.0}, Vec3{b.x, b.y, 0.0},
                            Vec3{b.x, b.y, l.robot_height}, Vec3{a.x, a.y, l.robot_height}}) {
        if (!cam.Project(q, &px)) return;
        face.emplace_back(static_cast<int>(std::lround(px.x * kScale)),
                          static_cast<int>(std::lround(px.y * kScale)));
      }
      FillPath(*img, face, kRobotSide);
    }
    FillPath(*img, ProjectPath(cam, base, l.robot_height, 1.0, true), kRobotTop);
    FillPath(*img,
             ProjectPath(cam, Square(p, l.team_offset, l.patch_size), l.robot_height, 1.0, true),
             team_colour_[k]);
    FillPath(*img,
             ProjectPath(cam, Square(p, l.id_offset, l.patch_size), l.robot_height, 1.0, true),
             id_colour_[k]);
  }

  const Calibration& cal_;
  const io::GameLogHeader& header_;
  cv::Mat background_;
  cv::Scalar ball_colour_;
  std::vector<cv::Scalar> team_colour_, id_colour_;
};

int FourCc(const std::string& codec) {
  if (codec == "ffv1") return cv::VideoWriter::fourcc('F', 'F', 'V', '1');
  return cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
}

}  // namespace

bool RenderOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (width < 64 || height < 48 || width > 4096 || height > 4096)
    return fail("`width`, `height`: must be in [64, 4096] x [48, 4096] pixels");
  if (!(camera_height > 0.3 && camera_height < 20.0))
    return fail("`camera_height`: in (0.3, 20) m");
  if (!(tilt_deg >= 0.0 && tilt_deg < 60.0)) return fail("`tilt`: in [0, 60) degrees");
  if (!(focal >= 0.0 && std::isfinite(focal))) return fail("`focal`: must be >= 0 pixels");
  if (!(margin >= 0.0 && margin < 0.5)) return fail("`margin`: in [0, 0.5)");
  if (!(std::abs(k1) < 1.0 && std::abs(k2) < 1.0)) return fail("`k1`, `k2`: in (-1, 1)");
  if (!(vignetting >= 0.0 && vignetting <= 0.9)) return fail("`vignetting`: in [0, 0.9]");
  if (!(gradient >= 0.0 && gradient <= 0.9)) return fail("`gradient`: in [0, 0.9]");
  if (!(flicker >= 0.0 && flicker <= 0.5)) return fail("`flicker`: in [0, 0.5]");
  if (!(flicker_hz >= 0.0 && std::isfinite(flicker_hz))) return fail("`flicker_hz`: >= 0");
  if (!(noise >= 0.0 && noise <= 50.0)) return fail("`noise`: in [0, 50] grey levels");
  if (!(exposure >= 0.0 && exposure <= 0.1)) return fail("`exposure`: in [0, 0.1] s");
  if (blur_samples < 1 || blur_samples > 64) return fail("`blur_samples`: in [1, 64]");
  if (codec != "mjpg" && codec != "ffv1") return fail("`codec`: mjpg or ffv1");
  if (quality < 1 || quality > 100) return fail("`quality`: in [1, 100]");
  if (!(start >= 0.0 && duration >= 0.0)) return fail("`start`, `duration`: must be >= 0 s");
  return true;
}

Calibration RenderCalibration(const io::GameLogHeader& header, const RenderOptions& o) {
  Calibration cal;
  cal.classes = DefaultColourClasses();
  cal.field = header.field;
  cal.robot_team = header.robot_team;
  cal.robot_id = header.robot_id;
  cal.team_names = header.team_names;
  cal.team_sides = header.team_sides;
  const double tilt = o.tilt_deg * std::numbers::pi / 180.0;
  const Vec3 centre{0.0, -o.camera_height * std::tan(tilt), o.camera_height};
  const Vec3 target{0.0, 0.0, 0.0};
  double focal = o.focal;
  if (focal <= 0.0) {
    // The largest focal length that keeps the field, its goals and walls inside the image.
    const CameraModel unit = LookAt(o.width, o.height, 1.0, centre, target);
    const FieldGeometry& f = header.field;
    const double hx = f.HalfLength() + f.goal_depth + f.wall_thickness;
    const double hy = f.HalfWidth() + f.wall_thickness;
    focal = std::numeric_limits<double>::infinity();
    for (Vec2 c : {Vec2{-hx, -hy}, Vec2{hx, -hy}, Vec2{hx, hy}, Vec2{-hx, hy}}) {
      Vec2 n;
      unit.Project({c.x, c.y, 0.0}, &n);
      const Vec2 d = n - Vec2{unit.cx, unit.cy};
      if (std::abs(d.x) > 0)
        focal = std::min(focal, 0.5 * o.width * (1.0 - o.margin) / std::abs(d.x));
      if (std::abs(d.y) > 0)
        focal = std::min(focal, 0.5 * o.height * (1.0 - o.margin) / std::abs(d.y));
    }
  }
  cal.camera = LookAt(o.width, o.height, focal, centre, target);
  cal.camera.dist = {o.k1, o.k2, 0.0, 0.0, 0.0};
  return cal;
}

RenderSummary RenderVideo(const io::GameLog& log, const std::string& video_path,
                          const RenderOptions& o, const std::string& truth_path,
                          const std::string& calibration_path) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  const auto wall0 = std::chrono::steady_clock::now();
  const std::int64_t n = log.num_frames();
  if (n == 0) throw DataError("", "/time", "the log has no frames to render");
  RenderSummary summary;
  summary.calibration = RenderCalibration(log.header, o);
  const Calibration& cal = summary.calibration;
  if (!cal.IsValid(&why)) throw UsageError("render: " + why);
  std::error_code ec;
  for (const std::string& p : {video_path, truth_path, calibration_path})
    if (!p.empty() && !o.overwrite && std::filesystem::exists(p, ec))
      throw DataError(p, "", "exists (pass `overwrite` to replace it)");

  // Frames [first, last).
  const double t_start = log.time[0] + o.start;
  std::int64_t first =
      std::lower_bound(log.time.begin(), log.time.end(), t_start - 1e-9) - log.time.begin();
  std::int64_t last = n;
  if (o.duration > 0.0)
    last = std::lower_bound(log.time.begin(), log.time.end(), t_start + o.duration - 1e-9) -
           log.time.begin();
  if (first >= last) throw UsageError("`start`, `duration`: no frame of the log in that range");
  summary.first_log_frame = first;

  const double fps = 1.0 / log.header.frame_period;
  cv::VideoWriter writer;
  try {
    std::vector<int> params;
    if (o.codec == "mjpg") params = {cv::VIDEOWRITER_PROP_QUALITY, o.quality};
    // MJPG through OpenCV's own AVI writer (it honours the quality), FFV1 through FFmpeg.
    const int api = o.codec == "mjpg" ? cv::CAP_OPENCV_MJPEG : cv::CAP_FFMPEG;
    writer.open(video_path, api, FourCc(o.codec), fps, cv::Size(o.width, o.height), params);
  } catch (const cv::Exception& e) {
    throw DataError(video_path, "", std::string("cannot open the video writer: ") + e.err);
  }
  if (!writer.isOpened())
    throw DataError(video_path, "",
                    "cannot open the video writer (codec " + o.codec + "; use .avi or .mkv)");

  const Painter painter(cal, log.header);
  const CameraModel& cam = cal.camera;
  // Light: vignetting (falling with the square of the distance from the centre) and a
  // left-to-right gradient, per pixel; flicker per frame.
  cv::Mat gain(o.height, o.width, CV_32FC3);
  const double rmax2 = cam.cx * cam.cx + cam.cy * cam.cy;
  for (int y = 0; y < o.height; ++y) {
    auto* g = gain.ptr<cv::Vec3f>(y);
    for (int x = 0; x < o.width; ++x) {
      const double r2 = ((x - cam.cx) * (x - cam.cx) + (y - cam.cy) * (y - cam.cy)) / rmax2;
      const auto v = static_cast<float>((1.0 - o.vignetting * r2) *
                                        (1.0 - o.gradient * x / std::max(1, o.width - 1)));
      g[x] = cv::Vec3f(v, v, v);
    }
  }
  const double phase =
      2.0 * std::numbers::pi * static_cast<double>(Mix64(o.seed) >> 11) * 0x1.0p-53;
  cv::Mat sub, acc, noise(o.height, o.width, CV_32FC3), out;
  const std::size_t k = log.header.robot_team.size();

  io::GameLog truth;
  truth.header = log.header;
  truth.header.uuid = NameUuid("soty.render/" + log.header.uuid + "/" + std::to_string(first) +
                               "/" + std::to_string(last));
  truth.header.notes = "truth of a rendered video (soty-record render), frames " +
                       std::to_string(first) + "-" + std::to_string(last - 1) + " of " +
                       log.header.uuid;
  for (std::int64_t i = first; i < last; ++i) {
    const double t = log.time[i];
    acc = cv::Mat::zeros(o.height, o.width, CV_32FC3);
    const int samples = o.exposure > 0.0 ? o.blur_samples : 1;
    for (int s = 0; s < samples; ++s) {
      const double ts = samples == 1 ? t : t + o.exposure * ((s + 0.5) / samples - 0.5);
      painter.Draw(SceneAt(log, ts), &sub);
      cv::accumulate(sub, acc);
    }
    const double light =
        1.0 +
        o.flicker * std::sin(2.0 * std::numbers::pi * o.flicker_hz * (t - log.time[first]) + phase);
    cv::multiply(acc, gain, acc, light / samples);
    if (o.noise > 0.0) {
      cv::RNG rng(Mix64(o.seed ^ Mix64(static_cast<std::uint64_t>(i) + 1)));
      rng.fill(noise, cv::RNG::NORMAL, 0.0, o.noise);
      acc += noise;
    }
    acc.convertTo(out, CV_8UC3);
    writer.write(out);

    // Truth: the logged poses, and which objects the camera shows.
    const Scene s = SceneAt(log, t);
    const auto u = static_cast<std::size_t>(i);
    truth.time.push_back(t - log.time[first]);
    truth.ball.push_back(log.ball[u]);
    truth.ball_observed.push_back(painter.BallVisible(s) >= kVisibleBall ? 1 : 0);
    for (std::size_t r = 0; r < k; ++r) {
      truth.robots.push_back(log.robots[u * k + r]);
      truth.action.push_back(log.action[u * k + r]);
      truth.robots_observed.push_back(painter.RobotVisible(log.robots[u * k + r]) ? 1 : 0);
    }
    ++summary.frames;
    ReportProgress({"render", i - first + 1, last - first, video_path});
  }
  writer.release();
  for (const io::Event& e : log.events)
    if (e.frame >= first && e.frame < last)
      truth.events.push_back({e.frame - first, e.kind, e.team});
  // A clip that stops before the log's end still ends: its truth is closed, not cut.
  if (truth.num_frames() > 0 &&
      std::none_of(truth.events.begin(), truth.events.end(),
                   [](const io::Event& e) { return e.kind == EventKind::kEnd; }))
    truth.events.push_back({truth.num_frames() - 1, EventKind::kEnd, -1});

  if (!truth_path.empty()) {
    io::GameLogWriterOptions wo;
    wo.overwrite = o.overwrite;
    wo.flush_interval = 0.0;
    io::GameLogWriter w(truth_path, truth.header, wo);
    io::FrameRecord fr;
    for (std::int64_t i = 0; i < truth.num_frames(); ++i) {
      const auto u = static_cast<std::size_t>(i);
      fr.time = truth.time[u];
      fr.ball = truth.ball[u];
      fr.ball_observed = truth.ball_observed[u] != 0;
      fr.robots.assign(truth.robots.begin() + u * k, truth.robots.begin() + (u + 1) * k);
      fr.action.assign(truth.action.begin() + u * k, truth.action.begin() + (u + 1) * k);
      fr.robots_observed.assign(truth.robots_observed.begin() + u * k,
                                truth.robots_observed.begin() + (u + 1) * k);
      w.Append(fr);
    }
    for (const io::Event& e : truth.events) w.AddEvent(e);
    w.Close();
  }
  if (!calibration_path.empty()) WriteCalibration(calibration_path, cal, o.overwrite);
  summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return summary;
}

}  // namespace soty::vision

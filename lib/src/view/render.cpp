#include "soty/view/render.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include <opencv2/imgproc.hpp>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"

namespace soty::view {
namespace {

// OpenCV draws with fixed-point sub-pixel coordinates: kShift fractional bits.
constexpr int kShift = 4;
constexpr double kScale = 1 << kShift;

cv::Point Fixed(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x * kScale)), static_cast<int>(std::lround(p.y * kScale))};
}

int Px(double v) { return std::max(1, static_cast<int>(std::lround(v))); }

cv::Scalar Mix(const cv::Scalar& a, const cv::Scalar& b, double t) {
  return a * (1.0 - t) + b * t;
}

void FillPolygon(cv::Mat* img, const FieldTransform& tf, const std::vector<Vec2>& poly,
                 const cv::Scalar& colour) {
  std::vector<cv::Point> pts;
  pts.reserve(poly.size());
  for (Vec2 p : poly) pts.push_back(Fixed(tf.ToPixel(p)));
  cv::fillPoly(*img, std::vector<std::vector<cv::Point>>{pts}, colour, cv::LINE_AA, kShift);
}

void FillRect(cv::Mat* img, const FieldTransform& tf, Vec2 lo, Vec2 hi, const cv::Scalar& c) {
  FillPolygon(img, tf, {{lo.x, lo.y}, {hi.x, lo.y}, {hi.x, hi.y}, {lo.x, hi.y}}, c);
}

void Line(cv::Mat* img, const FieldTransform& tf, Vec2 a, Vec2 b, const cv::Scalar& c,
          int thickness) {
  cv::line(*img, Fixed(tf.ToPixel(a)), Fixed(tf.ToPixel(b)), c, thickness, cv::LINE_AA, kShift);
}

void DrawField(cv::Mat* img, const FieldGeometry& f, const io::GameLogHeader& header,
               const FieldTransform& tf, double ppm) {
  img->setTo(kBackgroundColour);
  const double hx = f.HalfLength(), hy = f.HalfWidth(), gy = 0.5 * f.goal_width;
  const double t = f.wall_thickness, gx = hx + f.goal_depth;
  // Walls: the rectangle around the playing area and the boxes around both goals, filled in
  // wall colour; the playing area (corner blocks cut out) and the goals are then painted
  // over them, which leaves walls of the real thickness and solid corner blocks.
  FillRect(img, tf, {-hx - t, -hy - t}, {hx + t, hy + t}, kWallColour);
  FillRect(img, tf, {-gx - t, -gy - t}, {gx + t, gy + t}, kWallColour);
  FillPolygon(img, tf, f.Outline(), kFieldColour);
  const int line = Px(0.006 * ppm);
  // Goal boxes tinted with the colour of the team that defends them.
  for (int team = 0; team < 2; ++team) {
    const double s = Sign(header.team_sides[static_cast<std::size_t>(team)]);
    const cv::Scalar tint = Mix(kFieldColour, RobotColour(team), 0.35);
    FillRect(img, tf, {std::min(s * hx, s * gx), -gy}, {std::max(s * hx, s * gx), gy}, tint);
    Line(img, tf, {s * hx, -gy}, {s * hx, gy}, RobotColour(team), line + 1);
  }
  // Halfway line, centre circle and spot.
  Line(img, tf, {0.0, -hy}, {0.0, hy}, kLineColour, line);
  cv::circle(*img, Fixed(tf.ToPixel({0.0, 0.0})),
             static_cast<int>(std::lround(f.centre_circle_radius * ppm * kScale)), kLineColour,
             line, cv::LINE_AA, kShift);
  cv::circle(*img, Fixed(tf.ToPixel({0.0, 0.0})), static_cast<int>(std::lround(0.008 * ppm * kScale)),
             kLineColour, cv::FILLED, cv::LINE_AA, kShift);
}

// Position of robot k (or the ball for k < 0) at frame i.
Vec2 PositionOf(const io::GameLog& log, std::int64_t i, int k) {
  return k < 0 ? log.ball[static_cast<std::size_t>(i)] : log.robot(i, k).position;
}

void DrawTrail(cv::Mat* img, const io::GameLog& log, std::int64_t frame, int k,
               const FieldTransform& tf, const ViewOptions& o, const cv::Scalar& colour) {
  const double now = log.time[static_cast<std::size_t>(frame)];
  std::int64_t first = frame;
  while (first > 0 && now - log.time[static_cast<std::size_t>(first - 1)] <= o.trail_seconds)
    --first;
  if (first == frame) return;
  const int thickness = Px(0.004 * o.pixels_per_metre);
  const double span = std::max(o.trail_seconds, 1e-9);
  for (std::int64_t i = first; i < frame; ++i) {
    const double age = now - log.time[static_cast<std::size_t>(i + 1)];
    const cv::Scalar c = Mix(colour, kFieldColour, std::clamp(age / span, 0.0, 1.0) * 0.85);
    Line(img, tf, PositionOf(log, i, k), PositionOf(log, i + 1, k), c, thickness);
  }
}

void DrawArrow(cv::Mat* img, const FieldTransform& tf, Vec2 from, Vec2 velocity,
               const ViewOptions& o, const cv::Scalar& colour) {
  const Vec2 to = from + velocity * o.velocity_arrow_seconds;
  const double length_px = Distance(from, to) * o.pixels_per_metre;
  if (length_px < 2.0) return;
  const double tip = std::min(0.35, 10.0 / length_px);
  cv::arrowedLine(*img, Fixed(tf.ToPixel(from)), Fixed(tf.ToPixel(to)), colour,
                  Px(0.003 * o.pixels_per_metre), cv::LINE_AA, kShift, tip);
}

void DrawRobot(cv::Mat* img, const FieldTransform& tf, const Pose& pose, int team, int id,
               const ViewOptions& o) {
  const double h = 0.5 * o.robot_size;
  std::vector<Vec2> corners;
  for (Vec2 c : std::array<Vec2, 4>{{{h, h}, {-h, h}, {-h, -h}, {h, -h}}})
    corners.push_back(pose.position + Rotate(c, pose.heading));
  FillPolygon(img, tf, corners, RobotColour(team));
  std::vector<cv::Point> outline;
  for (Vec2 c : corners) outline.push_back(Fixed(tf.ToPixel(c)));
  cv::polylines(*img, std::vector<std::vector<cv::Point>>{outline}, true, cv::Scalar(20, 20, 20),
                1, cv::LINE_AA, kShift);
  // Heading bar: from the centre to the middle of the front edge.
  const Vec2 front = pose.position + Rotate({h, 0.0}, pose.heading);
  const Vec2 start = pose.position + Rotate({0.35 * h, 0.0}, pose.heading);
  Line(img, tf, start, front, kHeadingColour, Px(0.010 * o.pixels_per_metre));
  if (o.ids) {
    const std::string text = std::to_string(id);
    const double font_scale = 0.0006 * o.pixels_per_metre;
    const int thickness = Px(0.0022 * o.pixels_per_metre);
    int baseline = 0;
    const cv::Size size =
        cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font_scale, thickness, &baseline);
    const cv::Point2d c = tf.ToPixel(pose.position);
    cv::putText(*img, text,
                cv::Point(static_cast<int>(std::lround(c.x - 0.5 * size.width)),
                          static_cast<int>(std::lround(c.y + 0.5 * size.height))),
                cv::FONT_HERSHEY_SIMPLEX, font_scale, cv::Scalar(0, 0, 0), thickness,
                cv::LINE_AA);
  }
}

}  // namespace

bool ViewOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(pixels_per_metre >= 50.0 && pixels_per_metre <= 5000.0))
    return fail("pixels_per_metre must be in [50, 5000]");
  if (!(trail_seconds >= 0.0 && std::isfinite(trail_seconds)))
    return fail("trail_seconds must be >= 0");
  if (!(velocity_arrow_seconds > 0.0 && std::isfinite(velocity_arrow_seconds)))
    return fail("velocity_arrow_seconds must be > 0");
  if (!(velocity_window > 0.0 && std::isfinite(velocity_window)))
    return fail("velocity_window must be > 0");
  if (!(margin >= 0.0 && margin < 1.0)) return fail("margin must be in [0, 1) metres");
  if (!(robot_size > 0.0 && robot_size < 0.5)) return fail("robot_size must be in (0, 0.5)");
  if (!(ball_radius > 0.0 && ball_radius < 0.2)) return fail("ball_radius must be in (0, 0.2)");
  return true;
}

cv::Scalar RobotColour(int team) {
  switch (team) {
    case 0: return {0, 215, 255};    // yellow
    case 1: return {255, 140, 30};   // blue
    default: return {180, 180, 180};
  }
}

cv::Size ImageSizeFor(const FieldGeometry& field, const ViewOptions& options) {
  const double outer_x = field.length + 2.0 * (field.goal_depth + field.wall_thickness);
  const double outer_y = field.width + 2.0 * field.wall_thickness;
  const double ppm = options.pixels_per_metre;
  return {static_cast<int>(std::ceil((outer_x + 2.0 * options.margin) * ppm)),
          static_cast<int>(std::ceil((outer_y + 2.0 * options.margin) * ppm))};
}

FieldTransform TransformFor(const FieldGeometry& field, const ViewOptions& options) {
  const cv::Size size = ImageSizeFor(field, options);
  FieldTransform tf;
  tf.pixels_per_metre = options.pixels_per_metre;
  // Pixel centres sit at integer coordinates: the middle of a W-pixel row is (W - 1) / 2.
  tf.origin_px = {0.5 * (size.width - 1), 0.5 * (size.height - 1)};
  return tf;
}

Vec2 DrawnVelocity(const io::GameLog& log, std::int64_t frame, int k, double window) {
  const std::int64_t n = log.num_frames();
  SOTY_CHECK(frame >= 0 && frame < n, "frame " + std::to_string(frame) + " outside the log");
  if (n < 2) return {};
  // Back over `window`; at the start of the log, forward instead.
  std::int64_t j = frame;
  const double now = log.time[static_cast<std::size_t>(frame)];
  while (j > 0 && now - log.time[static_cast<std::size_t>(j)] < window) --j;
  std::int64_t a = j, b = frame;
  if (a == b) {
    b = frame;
    while (b + 1 < n && log.time[static_cast<std::size_t>(b)] - now < window) ++b;
    a = frame;
  }
  const double dt = log.time[static_cast<std::size_t>(b)] - log.time[static_cast<std::size_t>(a)];
  if (!(dt > 0.0)) return {};
  return (PositionOf(log, b, k) - PositionOf(log, a, k)) / dt;
}

void DrawFrame(const io::GameLog& log, std::int64_t frame, const ViewOptions& options,
               cv::Mat* image) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("view options: " + why);
  SOTY_CHECK(frame >= 0 && frame < log.num_frames(), "frame " + std::to_string(frame) + " outside the log");
  const FieldGeometry& field = log.header.field;
  const cv::Size size = ImageSizeFor(field, options);
  if (image->size() != size || image->type() != CV_8UC3) image->create(size, CV_8UC3);
  const FieldTransform tf = TransformFor(field, options);
  const double ppm = options.pixels_per_metre;
  DrawField(image, field, log.header, tf, ppm);

  const int num_robots = log.header.num_robots();
  auto team_of = [&](int k) { return log.header.robot_team[static_cast<std::size_t>(k)]; };
  if (options.trails) {
    for (int k = 0; k < num_robots; ++k)
      DrawTrail(image, log, frame, k, tf, options, RobotColour(team_of(k)));
    DrawTrail(image, log, frame, -1, tf, options, kBallColour);
  }
  for (int k = 0; k < num_robots; ++k)
    DrawRobot(image, tf, log.robot(frame, k), team_of(k),
              log.header.robot_id[static_cast<std::size_t>(k)], options);
  const Vec2 ball = log.ball[static_cast<std::size_t>(frame)];
  cv::circle(*image, Fixed(tf.ToPixel(ball)),
             static_cast<int>(std::lround(options.ball_radius * ppm * kScale)), kBallColour,
             cv::FILLED, cv::LINE_AA, kShift);
  if (options.velocities) {
    for (int k = 0; k < num_robots; ++k)
      DrawArrow(image, tf, log.robot(frame, k).position,
                DrawnVelocity(log, frame, k, options.velocity_window), options,
                Mix(RobotColour(team_of(k)), cv::Scalar(255, 255, 255), 0.5));
    DrawArrow(image, tf, ball, DrawnVelocity(log, frame, -1, options.velocity_window), options,
              cv::Scalar(255, 255, 255));
  }
}

cv::Mat RenderFrame(const io::GameLog& log, std::int64_t frame, const ViewOptions& options) {
  cv::Mat image;
  DrawFrame(log, frame, options, &image);
  return image;
}

}  // namespace soty::view

#include "soty/view/figures.hpp"
#include "view/figures_layout.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <functional>
#include <system_error>
#include <thread>
#include <vector>

#include <opencv2/highgui.hpp>
#include <opencv2/imgproc.hpp>

#include "soty/agent/action.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/view/chart.hpp"

namespace soty::view {
namespace {

constexpr int kMargin = 30;       // px around the field drawing
constexpr int kTitleBand = 64;    // px above it for the title and legend
constexpr int kPlotLeft = 190;    // px, room for the action names in Fig. 23
constexpr int kPlotRight = 30;    // px
constexpr int kPlotTitleBand = 50;  // px above the first panel
constexpr int kPanelTop = 28;     // px inside a panel above its plotting area
constexpr int kPanelBottom = 36;  // px inside a panel below it (tick labels)
constexpr int kPlotBottomBand = 16;  // px below the last panel (axis name)
constexpr int kNumActions = 6;
// A robot or the ball moving further than this between two frames was placed (kick-off, free
// ball), so the track is broken there instead of drawing the jump (metres).
constexpr double kJump = 0.15;

const cv::Scalar kWhite(255, 255, 255);
const cv::Scalar kBlack(0, 0, 0);
const cv::Scalar kGrey(150, 150, 150);
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;

cv::Point Px(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

void Text(cv::Mat& img, const std::string& s, cv::Point at, double scale, cv::Scalar colour,
          int thickness = 1) {
  cv::putText(img, s, at, kFont, scale, colour, thickness, cv::LINE_AA);
}

std::string Seconds(double t, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, t);
  return buf;
}

std::string RobotName(const io::GameLog& log, int k) {
  const int team = log.header.robot_team[k];
  std::string name = (team >= 0 && team < 2) ? log.header.team_names[team]
                                             : "team " + std::to_string(team);
  int same_team = 0;
  for (int j = 0; j < log.header.num_robots(); ++j)
    if (log.header.robot_team[j] == team) ++same_team;
  if (same_team > 1) name += " #" + std::to_string(log.header.robot_id[k]);
  return name;
}

// Square robot outline (side `size` metres) at `pose`, with a heading tick.
void DrawRobot(cv::Mat& img, const FieldTransform& tf, const Pose& pose, double size,
               cv::Scalar colour, bool filled) {
  std::vector<cv::Point> corners;
  for (Vec2 c : {Vec2{0.5, 0.5}, Vec2{-0.5, 0.5}, Vec2{-0.5, -0.5}, Vec2{0.5, -0.5}})
    corners.push_back(Px(tf.ToPixel(pose.position + Rotate(c * size, pose.heading))));
  if (filled) cv::fillConvexPoly(img, corners, colour, cv::LINE_AA);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{corners}, true,
                filled ? kBlack : colour, 2, cv::LINE_AA);
  const Vec2 nose = pose.position + FromPolar(0.75 * size, pose.heading);
  cv::line(img, Px(tf.ToPixel(pose.position)), Px(tf.ToPixel(nose)), filled ? kBlack : colour,
           2, cv::LINE_AA);
}

using PointAt = std::function<Vec2(std::int64_t frame)>;

// One track: a polyline broken at jumps.
void DrawTrack(cv::Mat& img, const FieldTransform& tf, FrameRange r, const PointAt& at,
               cv::Scalar colour) {
  std::vector<cv::Point> run;
  auto flush = [&] {
    if (run.size() >= 2)
      cv::polylines(img, std::vector<std::vector<cv::Point>>{run}, false, colour, 2, cv::LINE_AA);
    run.clear();
  };
  for (std::int64_t i = r.first; i <= r.last; ++i) {
    if (i > r.first && Distance(at(i), at(i - 1)) > kJump) flush();
    const cv::Point p = Px(tf.ToPixel(at(i)));
    if (run.empty() || run.back() != p) run.push_back(p);
  }
  flush();
}

// Time marks along a track at whole multiples of `period` seconds of game time.
void DrawTimeMarks(cv::Mat& img, const FieldTransform& tf, const io::GameLog& log, FrameRange r,
                   const PointAt& at, cv::Scalar colour, double period, cv::Point label_offset) {
  // Marks at whole multiples of the period inside the interval.
  const double t_first = log.time[r.first], t_last = log.time[r.last];
  const int digits = period >= 1.0 && std::abs(period - std::round(period)) < 1e-9 ? 0 : 1;
  std::int64_t i = r.first;
  for (double k = std::ceil(t_first / period - 1e-9); k * period <= t_last + 1e-9; k += 1.0) {
    const double tm = k * period;
    while (i < r.last && log.time[i] < tm - 1e-9) ++i;
    const cv::Point p = Px(tf.ToPixel(at(i)));
    cv::circle(img, p, 4, colour, cv::FILLED, cv::LINE_AA);
    cv::circle(img, p, 4, kBlack, 1, cv::LINE_AA);
    Text(img, Seconds(tm, digits), p + label_offset, 0.4, colour * 0.7, 1);
  }
}

}  // namespace

void DrawFigureField(cv::Mat& img, const FieldGeometry& field, const FieldTransform& tf) {
  const std::vector<Vec2> outline = field.Outline();
  std::vector<cv::Point> poly;
  for (Vec2 p : outline) poly.push_back(Px(tf.ToPixel(p)));
  cv::fillPoly(img, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(246, 246, 246),
               cv::LINE_AA);
  // Goal lines across the mouths, centre line and circle.
  const double hx = field.HalfLength(), gy = 0.5 * field.goal_width;
  for (double s : {-1.0, 1.0}) {
    cv::line(img, Px(tf.ToPixel({s * hx, -gy})), Px(tf.ToPixel({s * hx, gy})), cv::Scalar(150, 150, 150), 1,
             cv::LINE_AA);
  }
  cv::line(img, Px(tf.ToPixel({0, -field.HalfWidth()})), Px(tf.ToPixel({0, field.HalfWidth()})),
           cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  cv::circle(img, Px(tf.ToPixel({0, 0})),
             static_cast<int>(std::lround(field.centre_circle_radius * tf.pixels_per_metre)),
             cv::Scalar(150, 150, 150), 1, cv::LINE_AA);
  cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, cv::Scalar(0, 0, 0), 2, cv::LINE_AA);
}

bool FigureOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(from) && from >= 0.0)) return fail("`from` must be a time >= 0 s");
  if (to && !(std::isfinite(*to) && *to > from)) return fail("`to` must be later than `from`");
  if (!(mark_period > 0.0 && std::isfinite(mark_period)))
    return fail("`mark_every` must be a positive number of seconds");
  if (!(pixels_per_metre >= 50.0 && pixels_per_metre <= 5000.0))
    return fail("`scale` must be in [50, 5000] px/m");
  if (plot_width < 400 || plot_width > 10000) return fail("`plot_width` must be in [400, 10000] px");
  if (panel_height < 120 || panel_height > 2000)
    return fail("`panel_height` must be in [120, 2000] px");
  return true;
}

FrameRange SelectFrames(const io::GameLog& log, const FigureOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const std::int64_t n = log.num_frames();
  const double end = n > 0 ? log.time.back() : 0.0;
  const double to = options.to.value_or(end);
  const auto first_it = std::lower_bound(log.time.begin(), log.time.end(), options.from - 1e-9);
  const auto last_it = std::upper_bound(log.time.begin(), log.time.end(), to + 1e-9);
  const std::int64_t first = first_it - log.time.begin();
  const std::int64_t last = (last_it - log.time.begin()) - 1;
  if (n < 2 || last - first < 1) {
    throw UsageError("`from` " + Seconds(options.from, 2) + " s `to` " + Seconds(to, 2) +
                     " s selects fewer than two frames; the log runs from " +
                     Seconds(n ? log.time.front() : 0.0, 2) + " s to " + Seconds(end, 2) + " s (" +
                     std::to_string(n) + " frames)");
  }
  return {first, last};
}

cv::Scalar BallColour() { return {0, 140, 255}; }
cv::Scalar TeamColour(int team) {
  return team == 0 ? cv::Scalar(200, 90, 20) : cv::Scalar(40, 40, 200);
}

FieldTransform TracksTransform(const FieldGeometry& field, const FigureOptions& options) {
  const double ppm = options.pixels_per_metre;
  const double half_w = field.HalfLength() + field.goal_depth + field.wall_thickness;
  const double half_h = field.HalfWidth() + field.wall_thickness;
  FieldTransform tf;
  tf.pixels_per_metre = ppm;
  tf.origin_px = {kMargin + half_w * ppm, kTitleBand + kMargin + half_h * ppm};
  return tf;
}

cv::Mat DrawTracksFigure(const io::GameLog& log, const FigureOptions& options) {
  const FrameRange r = SelectFrames(log, options);
  const FieldGeometry& field = log.header.field;
  const FieldTransform tf = TracksTransform(field, options);
  const double ppm = options.pixels_per_metre;
  const int width = static_cast<int>(std::lround(
      2 * kMargin + 2 * (field.HalfLength() + field.goal_depth + field.wall_thickness) * ppm));
  const int height = static_cast<int>(std::lround(
      kTitleBand + 2 * kMargin + 2 * (field.HalfWidth() + field.wall_thickness) * ppm));
  cv::Mat img(height, width, CV_8UC3, kWhite);
  DrawFigureField(img, field, tf);

  const int k_robots = log.header.num_robots();
  const double t0 = log.time[r.first], t1 = log.time[r.last];
  // Tracks: robots first, the ball on top.
  const cv::Point offsets[] = {{7, 16}, {7, -8}, {-24, -8}, {-24, 16}};
  std::vector<PointAt> robot_at;
  for (int k = 0; k < k_robots; ++k)
    robot_at.push_back([&log, k](std::int64_t i) { return log.robot(i, k).position; });
  const PointAt ball_at = [&log](std::int64_t i) { return log.ball[i]; };
  for (int k = 0; k < k_robots; ++k) {
    const cv::Scalar c = TeamColour(log.header.robot_team[k]);
    DrawTrack(img, tf, r, robot_at[k], c);
    DrawRobot(img, tf, log.robot(r.first, k), 0.075, c, false);
    DrawRobot(img, tf, log.robot(r.last, k), 0.075, c, true);
  }
  DrawTrack(img, tf, r, ball_at, BallColour());
  const int ball_px = std::max(3, static_cast<int>(std::lround(0.02135 * ppm)));
  cv::circle(img, Px(tf.ToPixel(log.ball[r.first])), ball_px, BallColour(), 2, cv::LINE_AA);
  cv::circle(img, Px(tf.ToPixel(log.ball[r.last])), ball_px, BallColour(), cv::FILLED,
             cv::LINE_AA);
  cv::circle(img, Px(tf.ToPixel(log.ball[r.last])), ball_px, kBlack, 1, cv::LINE_AA);
  // Time marks on top of everything, so the end poses do not hide the last ones.
  for (int k = 0; k < k_robots; ++k) {
    DrawTimeMarks(img, tf, log, r, robot_at[k], TeamColour(log.header.robot_team[k]),
                  options.mark_period, offsets[(k + 1) % 4]);
  }
  DrawTimeMarks(img, tf, log, r, ball_at, BallColour(), options.mark_period, offsets[0]);

  // Title and legend.
  const std::string title = "Tracks of ball and robots, t = " + Seconds(t0, 1) + " to " +
                            Seconds(t1, 1) + " s (marks every " + Seconds(options.mark_period, 
                            options.mark_period < 1 ? 1 : 0) + " s; hollow = start, filled = end)";
  Text(img, title, {kMargin, 24}, 0.5, kBlack, 1);
  int x = kMargin;
  auto legend = [&](const std::string& name, cv::Scalar c) {
    cv::line(img, {x, 46}, {x + 28, 46}, c, 3, cv::LINE_AA);
    Text(img, name, {x + 34, 51}, 0.45, kBlack, 1);
    int baseline = 0;
    x += 34 + cv::getTextSize(name, kFont, 0.45, 1, &baseline).width + 24;
  };
  legend("ball", BallColour());
  for (int k = 0; k < k_robots; ++k) legend(RobotName(log, k), TeamColour(log.header.robot_team[k]));
  return img;
}

cv::Point2d ActionPlotLayout::ToPixel(int panel, double time, int action_id) const {
  const double fx = (time - t0) / (t1 - t0);
  const double x = left + fx * (right - left);
  const double top = panel_top0 + panel * panel_pitch;
  const double y = top + plot_height - (action_id - 0.5) / kNumActions * plot_height;
  return {x, y};
}

ActionPlotLayout ActionLayout(const io::GameLog& log, const FigureOptions& options) {
  const FrameRange r = SelectFrames(log, options);
  ActionPlotLayout l;
  l.t0 = log.time[r.first];
  l.t1 = log.time[r.last];
  l.left = kPlotLeft;
  l.right = options.plot_width - kPlotRight;
  l.panel_top0 = kPlotTitleBand + kPanelTop;
  l.panel_pitch = options.panel_height;
  l.plot_height = options.panel_height - kPanelTop - kPanelBottom;
  return l;
}

cv::Mat DrawActionFigure(const io::GameLog& log, const FigureOptions& options) {
  const FrameRange r = SelectFrames(log, options);
  const ActionPlotLayout l = ActionLayout(log, options);
  const int k_robots = log.header.num_robots();
  const int height =
      kPlotTitleBand + std::max(1, k_robots) * options.panel_height + kPlotBottomBand;
  cv::Mat img(height, options.plot_width, CV_8UC3, kWhite);
  Text(img,
       "Selected action over time, t = " + Seconds(l.t0, 1) + " to " + Seconds(l.t1, 1) + " s",
       {kPlotLeft, 30}, 0.55, kBlack, 1);

  std::vector<std::pair<double, std::string>> names;
  for (int a = 1; a <= kNumActions; ++a)
    names.emplace_back(a, std::to_string(a) + " " +
                              std::string(agent::ActionName(static_cast<agent::ActionId>(a))));
  for (int k = 0; k < k_robots; ++k) {
    const cv::Scalar c = TeamColour(log.header.robot_team[k]);
    const int top = l.panel_top0 + k * l.panel_pitch;
    Text(img, RobotName(log, k), {l.left, top - 8}, 0.5, c, 1);
    // One panel: the chart painter on this robot's plotting area, actions 1..6 as categories
    // (level a at a, the axis from 0.5 to 6.5 as in ActionPlotLayout::ToPixel).
    Chart chart(img, cv::Rect(l.left, top, l.right - l.left, l.plot_height));
    chart.SetX({l.t0, l.t1}, k + 1 == k_robots ? "time [s]" : "", 12);
    chart.SetY({0.5, kNumActions + 0.5}, "");
    chart.SetYTicks(names);
    chart.Grid();

    // The step line: each run of equal actions holds from its first frame to the next change
    // (or the last frame); runs of unknown actions (-1) break it.
    const auto action_at = [&](std::int64_t i) {
      return static_cast<int>(log.action[static_cast<std::size_t>(i) * k_robots + k]);
    };
    const auto known = [](int a) { return a >= 1 && a <= kNumActions; };
    std::vector<double> xs, ys;
    std::int64_t i = r.first;
    while (i <= r.last) {
      const int a = action_at(i);
      std::int64_t j = i;
      while (j < r.last && action_at(j + 1) == a) ++j;
      const double t_end = log.time[j < r.last ? j + 1 : j];
      const double level = known(a) ? a : std::nan("");
      xs.insert(xs.end(), {log.time[i], t_end});
      ys.insert(ys.end(), {level, level});
      i = j + 1;
    }
    chart.Line(xs, ys, c, 2);
    chart.Finish();
  }
  return img;
}

FigurePaths FigurePathsFor(const std::string& out_dir, const std::string& prefix) {
  const std::string stem = prefix.empty() ? "" : prefix + "_";
  FigurePaths paths;
  paths.tracks = (std::filesystem::path(out_dir) / (stem + "fig22_tracks.png")).string();
  paths.actions = (std::filesystem::path(out_dir) / (stem + "fig23_actions.png")).string();
  return paths;
}

FigurePaths WriteFigures(const io::GameLog& log, const FigureOptions& options,
                         const std::string& out_dir, const std::string& prefix) {
  const cv::Mat tracks = DrawTracksFigure(log, options);
  const cv::Mat actions = DrawActionFigure(log, options);
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw DataError(out_dir, "", "cannot create the folder: " + ec.message());
  const FigurePaths paths = FigurePathsFor(out_dir, prefix);
  WritePng(paths.tracks, tracks);
  WritePng(paths.actions, actions);
  return paths;
}

std::array<int, 2> ScoreAt(const io::GameLog& log, std::int64_t frame) {
  std::array<int, 2> score{0, 0};
  for (const io::Event& e : log.events) {
    if (e.kind == io::EventKind::kGoal && e.frame <= frame && (e.team == 0 || e.team == 1))
      ++score[static_cast<std::size_t>(e.team)];
  }
  return score;
}

cv::Mat RenderStatusFrame(const io::GameLog& log, std::int64_t frame,
                          const ViewOptions& options) {
  constexpr int kBand = 32;
  const cv::Size size = ImageSizeFor(log.header.field, options);
  cv::Mat img(size.height + kBand, size.width, CV_8UC3, kBackgroundColour);
  cv::Mat field_part = img(cv::Rect(0, kBand, size.width, size.height));
  DrawFrame(log, frame, options, &field_part);
  const std::array<int, 2> score = ScoreAt(log, frame);
  const std::string status = "t = " + Seconds(log.time[frame], 2) + " s   " +
                             log.header.team_names[0] + " " + std::to_string(score[0]) + " : " +
                             std::to_string(score[1]) + " " + log.header.team_names[1];
  Text(img, status, {10, 22}, 0.6, kLineColour, 1);
  return img;
}

std::int64_t WriteFramePngs(const io::GameLog& log, const std::string& dir, int every,
                            const ViewOptions& options) {
  if (every < 1) throw UsageError("`render_every` must be at least 1");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw DataError(dir, "", "cannot create the folder: " + ec.message());
  const std::int64_t n = log.num_frames();
  const std::int64_t total = (n + every - 1) / every;
  std::int64_t written = 0;
  for (std::int64_t i = 0; i < n; i += every) {
    char name[32];
    std::snprintf(name, sizeof name, "frame_%06lld.png", static_cast<long long>(i));
    const std::string path = (std::filesystem::path(dir) / name).string();
    WritePng(path, RenderStatusFrame(log, i, options), std::nullopt, /*sync=*/false);
    ++written;
    if (written % 60 == 0 || written == total)
      ReportProgress({"render", written, total, path});
  }
  return written;
}

bool HaveDisplay() {
  for (const char* var : {"DISPLAY", "WAYLAND_DISPLAY"}) {
    const char* v = std::getenv(var);
    if (v != nullptr && *v != '\0') return true;
  }
  return false;
}

void ShowGame(const io::GameLog& log, const ViewOptions& options, double speed,
              const std::string& title) {
  if (!HaveDisplay())
    throw UsageError("`view` needs a display ($DISPLAY is not set); use `render` DIR to write "
                     "the frames as PNG instead");
  if (!(speed > 0.0 && std::isfinite(speed))) throw UsageError("`speed` must be positive");
  const std::int64_t n = log.num_frames();
  if (n == 0) return;
  using Clock = std::chrono::steady_clock;
  try {
    cv::namedWindow(title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
    const double t_start = log.time.front();
    Clock::time_point wall_start = Clock::now();
    double paused_at = -1.0;  // game time where the replay is paused, < 0 when running
    std::int64_t i = 0;
    while (i < n) {
      cv::imshow(title, RenderStatusFrame(log, i, options));
      const int key = cv::waitKey(1);
      if (key == 'q' || key == 27) break;
      if (key == ' ') {
        if (paused_at < 0.0) {
          paused_at = log.time[i];
        } else {  // resume: restart the wall clock from the paused moment
          wall_start = Clock::now() - std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(
                                              (paused_at - t_start) / speed));
          paused_at = -1.0;
        }
      }
      if (paused_at >= 0.0) {
        std::this_thread::sleep_for(std::chrono::milliseconds(15));
        continue;
      }
      // The frame due now; wait for the next one if we are early.
      const double elapsed = std::chrono::duration<double>(Clock::now() - wall_start).count();
      const double game_now = t_start + elapsed * speed;
      std::int64_t next = i + 1;
      while (next < n && log.time[next] < game_now) ++next;  // skip frames when behind
      if (next < n) {
        const double wait = (log.time[next] - game_now) / speed;
        if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
      }
      i = next;
    }
    cv::destroyWindow(title);
  } catch (const cv::Exception& e) {
    throw UnavailableError(std::string("the replay window failed (OpenCV): ") + e.what() +
                           "; use `render` DIR to write the frames as PNG instead");
  }
}

}  // namespace soty::view

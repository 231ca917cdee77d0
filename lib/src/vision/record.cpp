#include "soty/vision/record.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"

namespace soty::vision {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(std::clamp(q * static_cast<double>(v.size() - 1), 0.0,
                                                     static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

constexpr int kMaxFrameWarnings = 10;

}  // namespace

bool VideoRecordOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (video.empty() && camera < 0) return fail("give a VIDEO file or --camera N");
  if (!video.empty() && camera >= 0) return fail("give a VIDEO file or --camera N, not both");
  if (calibration.empty()) return fail("--calibration: required");
  if (out.empty()) return fail("--out: required");
  if (max_frames < 0) return fail("--max-frames: must be >= 0");
  if (!video.empty() || camera >= 0) {
    std::string w;
    if (!detector.IsValid(&w)) {
      if (why) *why = "detector: " + w;
      return false;
    }
  }
  return true;
}

VideoRecordSummary RecordVideo(const VideoRecordOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  const Calibration cal = ReadCalibration(o.calibration);
  const std::string source = o.video.empty() ? "camera " + std::to_string(o.camera) : o.video;
  std::error_code ec;
  if (!o.overwrite && std::filesystem::exists(o.out, ec))
    throw DataError(o.out, "", "exists (pass --overwrite to replace it)");
  if (!o.video.empty() && !std::filesystem::is_regular_file(o.video, ec))
    throw DataError(o.video, "", "no such file");

  cv::VideoCapture cap;
  try {
    if (o.video.empty()) {
      cap.open(o.camera);
    } else {
      cap.open(o.video, cv::CAP_FFMPEG);
    }
  } catch (const cv::Exception& e) {
    throw DataError(source, "", std::string("cannot open: ") + e.err);
  }
  if (!cap.isOpened()) throw DataError(source, "", "cannot open as a video (unknown format?)");
  const bool live = o.video.empty();
  const int w = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_WIDTH));
  const int h = static_cast<int>(cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (w != cal.camera.width || h != cal.camera.height)
    throw DataError(o.calibration, "camera.image_width",
                    "calibration is for " + std::to_string(cal.camera.width) + "x" +
                        std::to_string(cal.camera.height) + " but " + source + " gives " +
                        std::to_string(w) + "x" + std::to_string(h));
  double fps = cap.get(cv::CAP_PROP_FPS);
  if (!(fps > 0.0 && fps < 10000.0)) fps = 30.0;

  Detector detector(cal, o.detector, o.calibration);
  io::GameLogHeader header;
  header.field = cal.field;
  header.frame_period = 1.0 / fps;
  header.source = "video";
  header.team_names = cal.team_names;
  header.team_sides = cal.team_sides;
  header.robot_team = cal.robot_team;
  header.robot_id = cal.robot_id;
  header.notes = "soty-record video: " + source + ", calibration " + o.calibration;
  io::GameLogWriterOptions wo;
  wo.overwrite = o.overwrite;
  io::GameLogWriter writer(o.out, header, wo);

  VideoRecordSummary summary;
  summary.uuid = writer.uuid();
  const std::size_t k = cal.robot_team.size();
  summary.robot_missed.assign(k, 0);
  cv::Mat frame;
  io::FrameRecord fr;
  fr.action.assign(k, -1);
  const auto clock0 = std::chrono::steady_clock::now();
  double last_time = -1.0;
  double cpu = 0.0;
  int warnings = 0;
  bool warned_time = false;
  const double total = live ? 0.0 : cap.get(cv::CAP_PROP_FRAME_COUNT);
  for (std::int64_t i = 0; o.max_frames == 0 || i < o.max_frames; ++i) {
    bool ok = false;
    try {
      ok = cap.read(frame);
    } catch (const cv::Exception& e) {
      throw DataError(source, "frame " + std::to_string(i), std::string("cannot read: ") + e.err);
    }
    if (!ok || frame.empty()) break;
    if (frame.type() != CV_8UC3 || frame.cols != w || frame.rows != h)
      throw DataError(source, "frame " + std::to_string(i), "is not an 8-bit colour frame of the video's size");
    // The frame's own time: the video's timestamp, or for a camera the clock at the grab.
    double t = live ? std::chrono::duration<double>(std::chrono::steady_clock::now() - clock0).count()
                    : cap.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
    if (!(std::isfinite(t) && t > last_time)) {
      if (!warned_time) {
        LogWarn(source + ": frame " + std::to_string(i) +
                ": timestamp does not increase; using the frame period from here on");
        warned_time = true;
      }
      t = last_time + header.frame_period;
    }
    last_time = t;
    const double c0 = ThreadCpuSeconds();
    const FrameObservation obs = detector.Process(frame, t);
    cpu += ThreadCpuSeconds() - c0;
    fr.time = t;
    fr.ball = obs.ball;
    fr.ball_observed = obs.ball_observed;
    fr.robots = obs.robots;
    fr.robots_observed = obs.robots_observed;
    bool any = obs.ball_observed;
    if (!obs.ball_observed) ++summary.ball_missed;
    for (std::size_t r = 0; r < k; ++r) {
      any = any || obs.robots_observed[r];
      if (!obs.robots_observed[r]) ++summary.robot_missed[r];
    }
    if (!any) {
      ++summary.empty_frames;
      if (++warnings <= kMaxFrameWarnings)
        LogWarn(source + ": frame " + std::to_string(i) + " (t = " + std::to_string(t) +
                " s): nothing found (" + std::to_string(obs.blobs) + " candidate blobs)" +
                (warnings == kMaxFrameWarnings ? "; further such warnings left out" : ""));
    }
    writer.Append(fr);
    ++summary.frames;
    if (total > 0) ReportProgress({"video", i + 1, static_cast<long long>(total), source});
  }
  writer.Close();
  if (summary.frames == 0) LogWarn(source + ": no frame could be read");
  if (summary.empty_frames > kMaxFrameWarnings)
    LogWarn(source + ": nothing found in " + std::to_string(summary.empty_frames) + " frames");
  summary.cpu_seconds_per_frame = summary.frames ? cpu / static_cast<double>(summary.frames) : 0.0;
  return summary;
}

AccuracyReport CompareToTruth(const io::GameLog& truth, const io::GameLog& measured) {
  AccuracyReport rep;
  rep.frames = std::min(truth.num_frames(), measured.num_frames());
  const int kt = truth.header.num_robots();
  std::vector<int> map(static_cast<std::size_t>(kt), -1);  // truth robot -> measured robot
  for (int r = 0; r < kt; ++r)
    map[r] = measured.RobotIndex(truth.header.robot_team[r], truth.header.robot_id[r]);
  for (std::int64_t i = 0; i < rep.frames; ++i) {
    const auto u = static_cast<std::size_t>(i);
    if (truth.BallObserved(i)) {
      ++rep.visible;
      if (measured.BallObserved(i)) {
        ++rep.found;
        rep.position_errors.push_back(Distance(truth.ball[u], measured.ball[u]));
      }
    } else if (measured.BallObserved(i)) {
      ++rep.false_found;
    }
    for (int r = 0; r < kt; ++r) {
      const int m = map[r];
      const bool seen = m >= 0 && measured.RobotObserved(i, m);
      if (!truth.RobotObserved(i, r)) {
        if (seen) ++rep.false_found;
        continue;
      }
      ++rep.visible;
      if (!seen) continue;
      ++rep.found;
      const Pose& a = truth.robot(i, r);
      const Pose& b = measured.robot(i, m);
      const double d = Distance(a.position, b.position);
      rep.position_errors.push_back(d);
      rep.heading_errors.push_back(std::abs(WrapAngle(a.heading - b.heading)));
      for (int q = 0; q < kt; ++q)
        if (q != r && Distance(truth.robot(i, q).position, b.position) < d) ++rep.swaps;
    }
  }
  rep.position_median = Quantile(rep.position_errors, 0.5);
  rep.position_p99 = Quantile(rep.position_errors, 0.99);
  rep.heading_median = Quantile(rep.heading_errors, 0.5);
  rep.heading_p99 = Quantile(rep.heading_errors, 0.99);
  return rep;
}

}  // namespace soty::vision

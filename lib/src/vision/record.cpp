#include "soty/vision/record.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"

namespace soty::vision {
namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto i = static_cast<std::size_t>(
      std::clamp(q * static_cast<double>(v.size() - 1), 0.0, static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(i), v.end());
  return v[i];
}

}  // namespace

SourceOptions VideoRecordOptions::Source() const {
  SourceOptions s;
  s.video = video;
  s.camera = camera;
  s.calibration = calibration;
  s.detector = detector;
  return s;
}

bool VideoRecordOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!Source().IsValid(why)) return false;
  if (out.empty()) return fail("`out`: required");
  if (max_frames < 0) return fail("`max_frames`: must be >= 0");
  return true;
}

VideoRecordSummary RecordVideo(const VideoRecordOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  std::error_code ec;
  if (!o.overwrite && std::filesystem::exists(o.out, ec))
    throw DataError(o.out, "", "exists (pass `overwrite` to replace it)");
  ObservationSource source(o.Source());
  const Calibration& cal = source.calibration();

  io::GameLogHeader header;
  header.field = cal.field;
  header.frame_period = source.frame_period();
  header.source = "video";
  header.team_names = cal.team_names;
  header.team_sides = cal.team_sides;
  header.robot_team = cal.robot_team;
  header.robot_id = cal.robot_id;
  header.notes = "soty-record video: " + source.name() + ", calibration " + o.calibration;
  io::GameLogWriterOptions wo;
  wo.overwrite = o.overwrite;
  io::GameLogWriter writer(o.out, header, wo);

  VideoRecordSummary summary;
  summary.uuid = writer.uuid();
  const std::size_t k = cal.robot_team.size();
  summary.robot_missed.assign(k, 0);
  io::FrameRecord fr;
  fr.action.assign(k, -1);
  FrameObservation obs;
  while ((o.max_frames == 0 || summary.frames < o.max_frames) && source.Next(&obs)) {
    fr.time = obs.time;
    fr.ball = obs.ball;
    fr.ball_observed = obs.ball_observed;
    fr.robots = obs.robots;
    fr.robots_observed = obs.robots_observed;
    if (!obs.ball_observed) ++summary.ball_missed;
    for (std::size_t r = 0; r < k; ++r)
      if (!obs.robots_observed[r]) ++summary.robot_missed[r];
    writer.Append(fr);
    ++summary.frames;
    if (source.total_frames() > 0)
      ReportProgress({"video", summary.frames, source.total_frames(), source.name()});
  }
  // The end event marks a log closed on purpose (without it a reader calls it cut).
  if (writer.frames_written() > 0)
    writer.AddEvent({writer.frames_written() - 1, EventKind::kEnd, -1});
  writer.Close();
  summary.empty_frames = source.empty_frames();
  summary.cpu_seconds_per_frame =
      summary.frames ? source.cpu_seconds() / static_cast<double>(summary.frames) : 0.0;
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
      ++rep.ball_visible;
      if (measured.BallObserved(i)) {
        ++rep.found;
        ++rep.ball_found;
        rep.position_errors.push_back(Distance(truth.ball[u], measured.ball[u]));
        rep.ball_errors.push_back(rep.position_errors.back());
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
      ++rep.robots_visible;
      if (!seen) continue;
      ++rep.found;
      ++rep.robots_found;
      const Pose& a = truth.robot(i, r);
      const Pose& b = measured.robot(i, m);
      const double d = Distance(a.position, b.position);
      rep.position_errors.push_back(d);
      rep.robot_errors.push_back(d);
      rep.heading_errors.push_back(std::abs(WrapAngle(a.heading - b.heading)));
      for (int q = 0; q < kt; ++q)
        if (q != r && Distance(truth.robot(i, q).position, b.position) < d) ++rep.swaps;
    }
  }
  rep.position_median = Quantile(rep.position_errors, 0.5);
  rep.position_p99 = Quantile(rep.position_errors, 0.99);
  rep.heading_median = Quantile(rep.heading_errors, 0.5);
  rep.heading_p99 = Quantile(rep.heading_errors, 0.99);
  rep.robot_median = Quantile(rep.robot_errors, 0.5);
  rep.robot_p99 = Quantile(rep.robot_errors, 0.99);
  rep.ball_median = Quantile(rep.ball_errors, 0.5);
  rep.ball_p99 = Quantile(rep.ball_errors, 0.99);
  return rep;
}

}  // namespace soty::vision

#include "soty/rules/teacher.hpp"

#include <algorithm>
#include <cassert>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <numbers>
#include <string>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/rules/roles.hpp"

namespace soty::rules {
namespace {

// Positions in R's frame (R's goal at -x): the same rotation ComputeSituation applies.
struct Frame {
  Vec2 ball;
  Vec2 home;
  Vec2 opponent;
};

Frame ToHomeFrame(Side home_side, const Scene& scene) {
  const double m = home_side == Side::kPosX ? -1.0 : 1.0;
  return {scene.ball * m, scene.home.position * m, scene.opponent.position * m};
}

// The leads' and margins' loosening while a class holds: at least the camera's jitter.
double HysteresisDistance(const TeacherOptions& o) {
  return std::max(o.hysteresis_distance, NoiseMargin(o.readiness.position_noise));
}

// relax: 0 for a class that is not holding, 1 for the one that holds (its rule is relaxed).

bool BlockHolds(const FieldGeometry& field, Side home_side, const Scene& scene,
                const SituationVector& v, double relax, const TeacherOptions& o) {
  const double k = 1.0 + relax * o.hysteresis;
  const double loosen = relax * HysteresisDistance(o);
  const double mouth = 0.5 * field.goal_width + o.block_mouth_margin;
  if (!(v[kDIRG] <= mouth * k                                 // O's line into R's mouth
        && v[kDBO] <= o.block_opponent_reach * k              // O about to play the ball
        && v[kDBO] <= v[kDBR] - o.block_lead + loosen         // O gets there first
        && v[kDBRG] <= o.block_danger_distance * GoalWidthScale(field) * k  // near R's goal
        && v[kThetaBO] <= std::min(o.block_opponent_angle * k, std::numbers::pi)))
    return false;
  if (!o.check_readiness) return true;
  // R can get to the block action's point without running the ball into its own goal.
  const Vec2 point = BlockPoint(field, home_side, scene.ball, scene.ball_velocity,
                                scene.home.position, o.ball_radius, o.body, o.block_point);
  return BlockReady(field, home_side, scene.ball, scene.home.position, point, relax > 0.0,
                    o.readiness);
}

bool SweepHolds(const FieldGeometry& field, Side home_side, const Scene& scene, const Frame& f,
                const SituationVector& v, double relax, const TeacherOptions& o) {
  const double k = 1.0 + relax * o.hysteresis;
  const double loosen = relax * HysteresisDistance(o);
  if (!(f.ball.x <= o.sweep_ball_x + loosen                  // ball in R's half
        && v[kDBRG] <= o.sweep_danger_distance * GoalWidthScale(field) * k  // near R's goal
        && v[kDBO] <= o.sweep_opponent_reach * k               // O pressing
        && v[kDBR] <= o.sweep_reach * k                        // R close to the ball
        && v[kDBR] <= v[kDBO] + o.sweep_lead + loosen))        // R not behind O in the race
    return false;
  if (!o.check_readiness) return true;
  // R goal-side and lined up: its run through the ball heads away from its own goal.
  return SweepReady(field, home_side, scene.ball, scene.home.position, relax > 0.0, o.readiness);
}

double Now() {
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::int64_t SecondsToFrames(double seconds, double frame_period) {
  return static_cast<std::int64_t>(std::lround(seconds / frame_period));
}

std::string LogName(const io::GameLog& log) {
  return log.header.uuid.empty() ? std::string("game log") : "game log " + log.header.uuid;
}

// Every option that changes the intervals, for the labels' name-based UUID.
std::string OptionsKey(const TeacherOptions& o) {
  std::string key = "annotator=" + o.annotator;
  key += o.check_readiness ? "/readiness=1" : "/readiness=0";
  const double values[] = {o.situation.still_speed, o.situation.max_intercept_distance,
                           o.situation.velocity_window, o.block_mouth_margin,
                           o.block_opponent_reach, o.block_lead, o.block_danger_distance,
                           o.block_opponent_angle, o.sweep_ball_x, o.sweep_opponent_reach,
                           o.sweep_reach, o.sweep_lead, o.sweep_danger_distance, o.hysteresis,
                           o.hysteresis_distance, o.min_interval, o.merge_gap,
                           o.stoppage.restart_seconds};
  char buf[32];
  for (double v : values) {
    std::snprintf(buf, sizeof buf, "/%.17g", v);
    key += buf;
  }
  if (o.check_readiness) {
    // Only with readiness do its limits change the labels (so the default labels' UUIDs stay).
    const rules::ReadinessParams& r = o.readiness;
    const double more[] = {r.sweep_ready_angle, r.sweep_keep_angle, r.sweep_goal_side,
                           r.block_goal_side, r.block_clearance, r.keep_margin,
                           o.block_point.distance, o.block_point.gap, o.block_point.turn_time,
                           o.body.size, o.body.wall_inset, o.body.approach_speed, o.ball_radius};
    for (double v : more) {
      std::snprintf(buf, sizeof buf, "/%.17g", v);
      key += buf;
    }
  }
  if (o.readiness.position_noise != 0.0) {  // widens the hysteresis; the default keeps its UUID
    std::snprintf(buf, sizeof buf, "/noise=%.17g", o.readiness.position_noise);
    key += buf;
  }
  return key;
}

}  // namespace

bool TeacherOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why != nullptr) *why = m;
    return false;
  };
  std::string inner;
  if (!situation.IsValid(&inner)) return fail("situation: " + inner);
  struct Named {
    const char* name;
    double value;
  };
  const Named positive[] = {{"block_opponent_reach", block_opponent_reach},
                            {"block_danger_distance", block_danger_distance},
                            {"sweep_opponent_reach", sweep_opponent_reach},
                            {"sweep_reach", sweep_reach},
                            {"sweep_danger_distance", sweep_danger_distance}};
  for (const Named& p : positive)
    if (!(std::isfinite(p.value) && p.value > 0.0))
      return fail(std::string(p.name) + " must be finite and > 0 m");
  const Named finite[] = {{"block_mouth_margin", block_mouth_margin},
                          {"block_lead", block_lead},
                          {"sweep_ball_x", sweep_ball_x},
                          {"sweep_lead", sweep_lead}};
  for (const Named& p : finite)
    if (!std::isfinite(p.value)) return fail(std::string(p.name) + " must be finite");
  if (!(block_opponent_angle > 0.0 && block_opponent_angle <= std::numbers::pi))
    return fail("block_opponent_angle must be in (0, pi] rad");
  if (!readiness.IsValid(&inner)) return fail("readiness: " + inner);
  if (!block_point.IsValid(&inner)) return fail("block_point: " + inner);
  if (!stoppage.IsValid(&inner)) return fail("stoppage: " + inner);
  if (!(body.size > 0.0 && body.wall_inset >= 0.0 && body.approach_speed > 0.0 &&
        std::isfinite(body.size + body.wall_inset + body.approach_speed)))
    return fail("body: size and approach_speed must be > 0, wall_inset >= 0");
  if (!(std::isfinite(ball_radius) && ball_radius > 0.0)) return fail("ball_radius must be > 0 m");
  if (!(hysteresis >= 0.0 && hysteresis <= 1.0)) return fail("hysteresis must be in [0, 1]");
  const Named durations[] = {{"hysteresis_distance", hysteresis_distance},
                             {"min_interval", min_interval},
                             {"merge_gap", merge_gap}};
  for (const Named& p : durations)
    if (!(std::isfinite(p.value) && p.value >= 0.0))
      return fail(std::string(p.name) + " must be finite and >= 0");
  if (annotator.empty()) return fail("annotator must not be empty");
  if (edited_at && !std::isfinite(*edited_at)) return fail("edited_at must be finite");
  return true;
}

LabelClass JudgeFrame(const FieldGeometry& field, Side home_side, const Scene& scene,
                      const SituationVector& situation, LabelClass current,
                      const TeacherOptions& options) {
  const Frame f = ToHomeFrame(home_side, scene);
  // A class that holds keeps holding while its relaxed rule does (no flicker, and no switch
  // in the middle of an action); otherwise block before sweep_ball.
  if (current == LabelClass::kBlock &&
      BlockHolds(field, home_side, scene, situation, 1.0, options))
    return LabelClass::kBlock;
  if (current == LabelClass::kSweepBall &&
      SweepHolds(field, home_side, scene, f, situation, 1.0, options))
    return LabelClass::kSweepBall;
  if (BlockHolds(field, home_side, scene, situation, 0.0, options)) return LabelClass::kBlock;
  if (SweepHolds(field, home_side, scene, f, situation, 0.0, options))
    return LabelClass::kSweepBall;
  return LabelClass::kNone;
}

std::function<ClassOutputs(const Scene&, const SituationVector&)> LivePolicy(
    const FieldGeometry& field, Side home_side, const TeacherOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("teacher options: " + why);
  // The hysteresis state lives in the function object itself, so that each copy (each robot
  // of a team, pipeline::Intervention::MakeAgent) judges its own robot; a shared state made
  // three robots' teachers one.
  return [field, home_side, options, current = LabelClass::kNone](
             const Scene& scene, const SituationVector& situation) mutable {
    current = JudgeFrame(field, home_side, scene, situation, current, options);
    return EncodeTarget(current);
  };
}

std::vector<io::LabelInterval> FramesToIntervals(std::span<const LabelClass> per_frame,
                                                 const std::vector<bool>& live,
                                                 std::int64_t min_frames,
                                                 std::int64_t merge_gap_frames) {
  assert(live.size() == per_frame.size());
  const auto n = static_cast<std::int64_t>(per_frame.size());
  std::vector<io::LabelInterval> runs;
  for (std::int64_t i = 0; i < n;) {
    const LabelClass c = per_frame[i];
    std::int64_t j = i;
    while (j + 1 < n && per_frame[j + 1] == c) ++j;
    if (c != LabelClass::kNone) {
      // Runs are maximal, so between two consecutive runs of the same class lie only kNone
      // frames: fill them when they are few and all live.
      bool merged = false;
      if (!runs.empty() && runs.back().cls == c &&
          i - runs.back().end_frame - 1 <= merge_gap_frames) {
        bool all_live = true;
        for (std::int64_t g = runs.back().end_frame + 1; g < i; ++g) all_live = all_live && live[g];
        if (all_live) {
          runs.back().end_frame = j;
          merged = true;
        }
      }
      if (!merged) {
        io::LabelInterval iv;
        iv.start_frame = i;
        iv.end_frame = j;
        iv.cls = c;
        runs.push_back(iv);
      }
    }
    i = j + 1;
  }
  std::erase_if(runs, [min_frames](const io::LabelInterval& iv) {
    return iv.end_frame - iv.start_frame + 1 < min_frames;
  });
  return runs;
}

namespace {

// The teacher over given R and O tracks (TracksOf's, or one fixed O's); `opponent` names O
// in the labels' UUID. The log and the options are checked by the callers.
TeacherTrace TraceTracks(const io::GameLog& log, int home_robot_index, const RobotTracks& tracks,
                         const std::string& opponent, const TeacherOptions& options) {
  const int home_team = log.header.robot_team[static_cast<std::size_t>(home_robot_index)];
  const FieldGeometry& field = log.header.field;
  const Side home_side = log.header.team_sides[static_cast<std::size_t>(home_team)];
  const auto n = static_cast<std::size_t>(log.num_frames());
  const std::vector<std::size_t>& starts = tracks.segment_starts;

  // The still speed follows the camera's noise when the options name it (research/README.md).
  const SituationParams situation =
      NoiseAwareSituation(options.situation, options.readiness.position_noise);
  TeacherTrace trace;
  trace.live = PlayableFrames(log, options.stoppage);
  trace.situation.reserve(n);
  trace.per_frame.assign(n, LabelClass::kNone);
  LabelClass current = LabelClass::kNone;
  std::size_t seg = 0;
  for (std::size_t i = 0; i < n; ++i) {
    while (seg + 1 < starts.size() && starts[seg + 1] <= i) ++seg;
    const Scene scene = SceneFromTracks(log.time, log.ball, tracks.home, tracks.opponent, i,
                                        situation, starts[seg]);
    const SituationVector v = ComputeSituation(field, home_side, scene, situation);
    trace.situation.push_back(v);
    current = trace.live[i] ? JudgeFrame(field, home_side, scene, v, current, options)
                            : LabelClass::kNone;
    trace.per_frame[i] = current;
  }

  const double fp = log.header.frame_period;
  const std::int64_t min_frames = std::max<std::int64_t>(1, SecondsToFrames(options.min_interval, fp));
  const std::int64_t gap_frames = SecondsToFrames(options.merge_gap, fp);
  trace.labels.uuid = NameUuid("soty-label/teacher/log=" + log.header.uuid +
                               "/home=" + std::to_string(home_robot_index) +
                               "/opponent=" + opponent + "/" + OptionsKey(options));
  trace.labels.log_uuid = log.header.uuid;
  trace.labels.log_num_frames = log.num_frames();
  trace.labels.intervals = FramesToIntervals(trace.per_frame, trace.live, min_frames, gap_frames);
  const double edited = options.edited_at ? *options.edited_at : Now();
  for (io::LabelInterval& iv : trace.labels.intervals) {
    iv.annotator = options.annotator;
    iv.edited_at = edited;
  }
  return trace;
}

void CheckHomeRobot(const io::GameLog& log, int home_robot_index) {
  const int k = log.header.num_robots();
  if (home_robot_index < 0 || home_robot_index >= k)
    throw UsageError("home robot index " + std::to_string(home_robot_index) +
                     " is not a robot of the log (it has " + std::to_string(k) + ")");
  const int home_team = log.header.robot_team[static_cast<std::size_t>(home_robot_index)];
  if (home_team < 0 || home_team > 1)
    throw DataError(LogName(log), "/robot_team",
                    "team " + std::to_string(home_team) + " is not 0 or 1");
}

}  // namespace

TeacherTrace TraceTeacher(const io::GameLog& log, int home_robot_index, int opponent_robot_index,
                          const TeacherOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("teacher options: " + why);
  const int k = log.header.num_robots();
  if (home_robot_index < 0 || home_robot_index >= k)
    throw UsageError("home robot index " + std::to_string(home_robot_index) +
                     " is not a robot of the log (it has " + std::to_string(k) + ")");
  if (opponent_robot_index < 0 || opponent_robot_index >= k)
    throw UsageError("opponent robot index " + std::to_string(opponent_robot_index) +
                     " is not a robot of the log (it has " + std::to_string(k) + ")");
  const int home_team = log.header.robot_team[home_robot_index];
  const int opp_team = log.header.robot_team[opponent_robot_index];
  if (home_team == opp_team)
    throw UsageError("home robot " + std::to_string(home_robot_index) + " and opponent robot " +
                     std::to_string(opponent_robot_index) + " are in the same team");
  CheckHomeRobot(log, home_robot_index);
  io::CheckGameLog(log, LogName(log));

  const auto n = static_cast<std::size_t>(log.num_frames());
  RobotTracks tracks;
  tracks.home.resize(n);
  tracks.opponent.resize(n);
  tracks.opponent_robot.assign(n, opponent_robot_index);
  for (std::size_t i = 0; i < n; ++i) {
    tracks.home[i] = log.robot(static_cast<std::int64_t>(i), home_robot_index);
    tracks.opponent[i] = log.robot(static_cast<std::int64_t>(i), opponent_robot_index);
  }
  // Velocities never span a placement by the referee.
  tracks.segment_starts = PlacementStarts(log);
  return TraceTracks(log, home_robot_index, tracks, std::to_string(opponent_robot_index), options);
}

io::LabelSet TeachLabels(const io::GameLog& log, int home_robot_index, int opponent_robot_index,
                         const TeacherOptions& options) {
  return TraceTeacher(log, home_robot_index, opponent_robot_index, options).labels;
}

TeacherTrace TraceRobotTeacher(const io::GameLog& log, int home_robot_index,
                               const TeacherOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("teacher options: " + why);
  CheckHomeRobot(log, home_robot_index);
  const int home_team = log.header.robot_team[static_cast<std::size_t>(home_robot_index)];
  const std::vector<int> others = TeamRobots(log.header, 1 - home_team);
  // One opponent: it is every frame's O, and the labels are TraceTeacher's, UUID included.
  if (others.size() == 1) return TraceTeacher(log, home_robot_index, others[0], options);
  io::CheckGameLog(log, LogName(log));
  return TraceTracks(log, home_robot_index, TracksOf(log, home_robot_index, LogName(log)),
                     "nearest-to-ball", options);
}

io::LabelSet TeachRobotLabels(const io::GameLog& log, int home_robot_index,
                              const TeacherOptions& options) {
  return TraceRobotTeacher(log, home_robot_index, options).labels;
}

}  // namespace soty::rules

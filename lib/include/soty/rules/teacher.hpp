#pragma once
// The rule-based teacher behind `soty-label auto`: it marks the stretches of a game where the
// opponent O disturbs the home robot R's play enough that R should drop its internal motive
// and either block (stand between ball and goal) or sweep the ball away. Its labels pre-fill
// a person's review and train the intervention module, so it marks real danger to R's goal,
// not every contact. The rules, their thresholds and the reasons are in docs/teacher.md.
//
// Everything is judged in R's frame (R's own goal at -x, see soty/features/situation.hpp):
//  block       O is nearer the ball than R, in contact range and heading at it, the line from
//              O through the ball runs into R's goal mouth, and the ball is within reach of
//              R's goal: O is about to shoot and R cannot get there first, so R must cover the
//              goal (with check_readiness: only when R is already goal-side with a clear way
//              to the block point; driving back through the ball would push it into R's own
//              goal).
//  sweep_ball  the ball is in front of R's goal, O is pressing it, and R is close to the ball,
//              no farther than O (plus a small lead): R should clear it at once instead of
//              taking its time to line up a shot (with check_readiness: only when R is
//              goal-side and lined up for a straight run through it away from its goal).
// Block wins when both start on the same frame; a class that holds keeps holding while its
// relaxed rule (hysteresis) holds. Then gaps up to merge_gap are closed and
// intervals shorter than min_interval dropped. Stoppages (rules::PlayableFrames: goal to
// kick-off, the first seconds after a kick-off or a free ball) are never labelled.
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "soty/features/labels.hpp"
#include "soty/features/situation.hpp"
#include "soty/geometry/field.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/rules/readiness.hpp"
#include "soty/rules/stoppages.hpp"

namespace soty::rules {

struct TeacherOptions {
  /// Velocity window, still speed and intercept cap used for the situation variables.
  SituationParams situation;

  // ---- block
  /// O's line through the ball must meet R's goal line within the mouth widened by this much
  /// beyond each post: D_IRG <= goal_width / 2 + block_mouth_margin (metres).
  double block_mouth_margin = 0.04;
  /// O close enough to the ball to shoot soon: D_BO <= this (metres).
  double block_opponent_reach = 0.15;
  /// O nearer the ball than R by at least this: D_BO <= D_BR - block_lead (metres).
  double block_lead = 0.02;
  /// The ball within this distance of R's goal centre, times rules::GoalWidthScale(field)
  /// (1 on both presets: the distance follows the goal's width): D_BRG <= this (metres).
  double block_danger_distance = 0.60;
  /// O heading (or moving) at the ball: theta_BO <= this (radians).
  double block_opponent_angle = 1.0;
  // ---- sweep_ball
  /// The ball in R's half: its x in R's frame <= this (metres; 0 = the centre line).
  double sweep_ball_x = 0.0;
  /// O pressing: D_BO <= this (metres).
  double sweep_opponent_reach = 0.15;
  /// R close to the ball: D_BR <= this (metres).
  double sweep_reach = 0.30;
  /// R no farther from the ball than O plus this: D_BR <= D_BO + sweep_lead (metres).
  double sweep_lead = 0.05;
  /// The ball within this distance of R's goal centre, times rules::GoalWidthScale(field):
  /// D_BRG <= this (metres).
  double sweep_danger_distance = 0.45;
  // ---- readiness
  /// Also require R's readiness in the labels (rules::SweepReady, rules::BlockReady, the same
  /// rules the intervention module applies before it lets an output fire; while a class holds,
  /// its readiness is judged as running). Off by default: whether R stands where it can run
  /// the action is not in the ten situation variables, so a model cannot learn it; the ASM
  /// checks the same conditions itself when the model fires (docs/asm.md). The labels then
  /// mark the danger alone.
  bool check_readiness = false;
  /// R's readiness limits (check_readiness only). Defaults: the ASM's.
  ReadinessParams readiness;
  /// Where the block action would stand (check_readiness only). Defaults: the ASM's.
  BlockPointParams block_point;
  /// R's size, wall inset and run speed for the block point (check_readiness only). Defaults:
  /// the default agent's (0.075 m robot, 0.005 m wall margin, 0.45 m/s intercept speed).
  RobotBody body;
  /// The log's ball radius is not in the log: the default ball's (metres).
  double ball_radius = 0.02135;

  // ---- smoothing
  /// While a class holds, its upper limits (reaches, danger distance, mouth half-width, angle)
  /// grow by this fraction, so a label does not flicker at a boundary. 0 = no hysteresis.
  double hysteresis = 0.2;
  /// While a class holds, its leads and margins (block_lead, sweep_lead, sweep_ball_x) loosen
  /// by this much (metres).
  double hysteresis_distance = 0.03;
  /// Intervals shorter than this are dropped (seconds).
  double min_interval = 0.25;
  /// Gaps of at most this between two intervals of the same class are filled (seconds).
  double merge_gap = 0.2;
  /// Stoppages are never labelled (rules::PlayableFrames, the mask `soty-train dataset` uses).
  StoppageParams stoppage;

  std::string annotator = "teacher";  ///< written into every interval
  /// edited_at of every interval, seconds since the Unix epoch (UTC); nullopt: now.
  std::optional<double> edited_at;

  /// All thresholds finite, reaches and distances > 0, the angle in (0, pi], hysteresis in
  /// [0, 1], hysteresis_distance and durations >= 0, a non-empty annotator and a valid
  /// `situation`. Fills *why (if not null) on failure.
  bool IsValid(std::string* why) const;
};

/// Judges one frame. `scene` in the field frame, R defending `home_side`; `situation` is
/// ComputeSituation(field, home_side, scene, options.situation) (passed in so that callers
/// computing a whole track do not compute it twice); `current` is the class that held on the
/// previous frame (for hysteresis; kNone if none). Returns the class for this frame.
LabelClass JudgeFrame(const FieldGeometry& field, Side home_side, const Scene& scene,
                      const SituationVector& situation, LabelClass current,
                      const TeacherOptions& options);

/// The teacher played live, as the intervention module's rule (agent::InterventionPolicy):
/// for each frame's scene (field frame, R defending `home_side`) and its situation variables,
/// the paper's two outputs (sweep_ball, block) = (1, 0), (0, 1) or (0, 0) as JudgeFrame
/// decides, its hysteresis carried from one call to the next. It has state, in the function
/// object (each copy its own): make one per game and robot (a copy made before the game starts
/// will do). No interval smoothing (that needs the future); the ASM's own hysteresis and hold
/// frames apply instead. `soty-play match --teacher` plays it: what a model trained on the
/// teacher's labels imitates.
std::function<ClassOutputs(const Scene&, const SituationVector&)> LivePolicy(
    const FieldGeometry& field, Side home_side, const TeacherOptions& options = {});

/// Turns per-frame classes into intervals: runs of one class (not kNone), with gaps of at most
/// merge_gap_frames kNone frames between two runs of the same class filled (never across a
/// frame where `live` is false), then runs shorter than min_frames dropped.
/// per_frame, live: shape = [N]. Intervals come sorted, disjoint, with annotator and
/// edited_at left empty / 0.
std::vector<io::LabelInterval> FramesToIntervals(std::span<const LabelClass> per_frame,
                                                 const std::vector<bool>& live,
                                                 std::int64_t min_frames,
                                                 std::int64_t merge_gap_frames);

/// Everything the teacher computed for one log, for inspection and plots.
struct TeacherTrace {
  std::vector<SituationVector> situation;  ///< shape = [N, 10], R's situation variables
  std::vector<bool> live;                  ///< shape = [N], rules::PlayableFrames
  std::vector<LabelClass> per_frame;       ///< shape = [N], JudgeFrame with hysteresis
  io::LabelSet labels;                     ///< the smoothed intervals (what TeachLabels gives)
};

/// Labels one log. home_robot_index / opponent_robot_index: robots k of the log (0 <= k < K),
/// of different teams; R defends its team's side from the header. Throws UsageError for bad
/// indices or options, DataError for an inconsistent log (the field names the column).
/// The LabelSet's uuid is derived from the log's UUID and the annotator, so the same log and
/// options give the same labels.
io::LabelSet TeachLabels(const io::GameLog& log, int home_robot_index, int opponent_robot_index,
                         const TeacherOptions& options = {});

/// TeachLabels with everything it computed on the way.
TeacherTrace TraceTeacher(const io::GameLog& log, int home_robot_index, int opponent_robot_index,
                          const TeacherOptions& options = {});

/// Labels home robot `home_robot_index` of a log against, at each frame, the opponent nearest
/// to the ball (rules::TracksOf, the rule of each robot's O in three a side: soty/rules/roles.hpp;
/// velocities restart where O becomes another robot). What `soty-label auto` gives each home
/// robot. With one opponent robot in the log: TeachLabels(log, home, that robot), UUID
/// included. Throws as TeachLabels (DataError when the other team has no robot).
io::LabelSet TeachRobotLabels(const io::GameLog& log, int home_robot_index,
                              const TeacherOptions& options = {});

/// TeachRobotLabels with everything it computed on the way.
TeacherTrace TraceRobotTeacher(const io::GameLog& log, int home_robot_index,
                               const TeacherOptions& options = {});

}  // namespace soty::rules

namespace soty {

/// The teacher's options (IsValid stays by hand; the table names them for the labs' --set).
template <>
struct opt::Table<rules::TeacherOptions> {
  using S = rules::TeacherOptions;
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr std::array kEntries = {
      opt::Sub<&S::situation>("situation", "The situation variables' parameters"),
      opt::Real(&S::block_mouth_margin, "block_mouth_margin", "m", opt::AnyFinite(),
                "O's line must meet the goal line within the mouth widened by this"),
      opt::Real(&S::block_opponent_reach, "block_opponent_reach", "m", opt::Above(0),
                "O close enough to the ball to shoot soon"),
      opt::Real(&S::block_lead, "block_lead", "m", opt::AnyFinite(),
                "O nearer the ball than R by at least this"),
      opt::Real(&S::block_danger_distance, "block_danger_distance", "m", opt::Above(0),
                "The ball within this of R's goal centre"),
      opt::Real(&S::block_opponent_angle, "block_opponent_angle", "rad", opt::OpenLo(0, kPi),
                "O heading at the ball"),
      opt::Real(&S::sweep_ball_x, "sweep_ball_x", "m", opt::AnyFinite(),
                "The ball's x in R's frame at most this"),
      opt::Real(&S::sweep_opponent_reach, "sweep_opponent_reach", "m", opt::Above(0),
                "O pressing"),
      opt::Real(&S::sweep_reach, "sweep_reach", "m", opt::Above(0), "R close to the ball"),
      opt::Real(&S::sweep_lead, "sweep_lead", "m", opt::AnyFinite(),
                "R no farther from the ball than O plus this"),
      opt::Real(&S::sweep_danger_distance, "sweep_danger_distance", "m", opt::Above(0),
                "The ball within this of R's goal centre"),
      opt::Bool(&S::check_readiness, "check_readiness", "Also require R's readiness"),
      opt::Sub<&S::readiness>("readiness", "R's readiness limits"),
      opt::Sub<&S::block_point>("block_point", "Where the block action would stand"),
      opt::Custom<S>("body", "R's size, wall inset and run speed", nullptr),
      opt::Real(&S::ball_radius, "ball_radius", "m", opt::Above(0), "The ball's radius"),
      opt::Real(&S::hysteresis, "hysteresis", "", opt::Closed(0, 1),
                "While a class holds, its upper limits grow by this fraction"),
      opt::Real(&S::hysteresis_distance, "hysteresis_distance", "m", opt::AtLeast(0),
                "While a class holds, its leads and margins loosen by this"),
      opt::Real(&S::min_interval, "min_interval", "s", opt::AtLeast(0),
                "Intervals shorter than this are dropped"),
      opt::Real(&S::merge_gap, "merge_gap", "s", opt::AtLeast(0),
                "Gaps of at most this between intervals of a class are filled"),
      opt::Sub<&S::stoppage>("stoppage", "Stoppages are never labelled"),
      opt::Text(&S::annotator, "annotator", "Written into every interval"),
      opt::Custom<S>("edited_at", "edited_at of every interval (unset: now)", nullptr),
  };
};
static_assert(opt::Covers<rules::TeacherOptions>());

}  // namespace soty

#pragma once
// R's readiness for the intervention's two actions, and the point the block action stands on:
// the one place where these rules live. The intervention module (agent::Intervention) checks
// them before it lets a model output fire, the sweep and block actions use the same angle and
// point to steer, and the teacher (rules/teacher.hpp) applies them to its labels with
// TeacherOptions::check_readiness. See docs/asm.md ("Preconditions") and docs/teacher.md.
//
// The ten situation variables do not say on which side of the ball R stands; these rules do.
// `running` is true while the action is already running: the limits then loosen (hysteresis),
// so that an action is not cut short by the drift its own run causes.
#include <string>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/features/situation.hpp"
#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty::rules {

// ---- Constants that follow the field and the camera (issue 13; research/README.md)
// The rules' lengths were tuned on mirosot96. Lengths that describe "near R's goal" (the
// teacher's danger distances) follow the field's length, those that describe the goal mouth
// (the block point's distance from the goal centre) its goal width; lengths that describe the
// robot and the ball (reaches, margins, the block point's gap) stay. Tolerances that keep a
// running action from being cut short by the camera's jitter grow with the position noise.

/// The field the constants were tuned on: mirosot96 (1.30 m long, goal mouth 0.40 m).
inline constexpr double kTunedFieldLength = 1.30;  ///< metres
inline constexpr double kTunedGoalWidth = 0.40;    ///< metres
/// field.length / 1.30 m: 1 on mirosot96, 1.154 on vss3v3. No rule uses it now (scaling the
/// danger distances by it lost on vss3v3, research/README.md); kept for the next attempt.
double FieldLengthScale(const FieldGeometry& field);
/// field.goal_width / 0.40 m: 1 on mirosot96 and vss3v3.
double GoalWidthScale(const FieldGeometry& field);
/// The jitter of the distance between two points each seen with position noise sigma
/// (metres, per axis): 3 standard deviations of their difference, 3 sqrt(2) sigma. A
/// tolerance below this is crossed by noise alone in about one frame in a hundred.
double NoiseMargin(double position_noise);
/// The camera noise the tuned constants already allow for: the default camera's 2 mm, with
/// which the teacher's labels and models/default.h5 were made (metres, per axis).
inline constexpr double kTunedPositionNoise = 0.002;
/// `situation` with its still speed (below it a robot's moving direction is its heading, see
/// features/situation.hpp) raised to the speed a standing robot shows through camera noise
/// beyond the tuned camera's: NoiseMargin(position_noise - kTunedPositionNoise) / velocity
/// window (0.127 m/s at 5 mm, 0.34 m/s at 1 cm), so that theta_BO of a standing robot is its
/// heading, not noise. Unchanged up to 2 mm. position_noise in metres (0 = not known).
SituationParams NoiseAwareSituation(const SituationParams& situation, double position_noise);

/// The host loop the agent's counts of decisions were tuned at: one decision every simulation
/// frame of the default 60 Hz (seconds).
inline constexpr double kTunedDecisionPeriod = 1.0 / 60.0;
/// Seconds between the host's decisions: every simulation frame (`frame_period`), or, when the
/// host decides only on camera frames (sim::SensingDef::control_on_frames), every camera frame
/// (`camera_period`, when longer than a simulation frame). Seconds in, seconds out.
double DecisionPeriod(double frame_period, double camera_period, bool control_on_frames);
/// A count of decisions tuned at kTunedDecisionPeriod (the final selection's min_hold_frames,
/// 6 = 0.1 s) for a host deciding every `decision_period` seconds: the same time, rounded up
/// to whole decisions, at least 1 (0 stays 0). Unchanged at 60 Hz; 1 at the paper's 150 ms
/// camera (research/README.md).
int DecisionsFor(int tuned_decisions, double decision_period);

struct ReadinessParams {
  /// sweep_ball may start only while the angle between own goal centre -> ball and R -> ball
  /// is at most this (radians): R lined up for a straight run through the ball away from its
  /// goal. pi = no precondition.
  double sweep_ready_angle = 0.8;
  /// The same limit while a sweep runs (radians, >= sweep_ready_angle); also the cone within
  /// which the sweep action and an engaged block run straight through the ball.
  double sweep_keep_angle = 1.1;
  /// sweep_ball: R no farther upfield than the ball plus this, along the field's length
  /// (metres; the own goal line is "down").
  double sweep_goal_side = 0.03;
  /// block: R nearer its own goal centre than the ball by at least this (metres), so that its
  /// way back to the block point does not run through the ball ...
  double block_goal_side = 0.05;
  /// ... and its straight way to the block point passes the ball at least this far off
  /// (metres).
  double block_clearance = 0.08;
  /// While an action runs, its distance limits loosen by this much (metres): sweep_goal_side
  /// for a sweep, block_goal_side and block_clearance for a block.
  double keep_margin = 0.03;
  /// The camera's position noise the limits allow for (metres, std dev per axis; 0 = none):
  /// the running margin is at least NoiseMargin(position_noise) (EffectiveKeepMargin). With
  /// up to 7 mm (3 sqrt(2) x 7 mm = 0.03 m) keep_margin stands as it is. Hashed only when set.
  double position_noise = 0.0;
  /// max(keep_margin, NoiseMargin(position_noise)), metres.
  double EffectiveKeepMargin() const;

  /// Feeds every field into `h` (the configuration UUID of a log), as its table says.
  void Hash(Hasher& h) const;
  /// Angles in (0, pi] with sweep_keep_angle >= sweep_ready_angle; distances finite;
  /// keep_margin >= 0. Fills *why (if not null) on failure.
  bool IsValid(std::string* why) const;
};

/// Where the block action stands, on the line from the own goal centre G to the ball.
struct BlockPointParams {
  /// At least this far out from G (metres) ...
  double distance = 0.16;
  /// ... and at least this far short of the ball (metres); against a ball rolling towards the
  /// goal, nearer the goal, where the robot gets before the ball (running at its approach
  /// speed, plus turn_time seconds for turning).
  double gap = 0.12;
  double turn_time = 0.15;  ///< seconds
  /// Feeds every field into `h` (the configuration UUID of a log), as its table says.
  void Hash(Hasher& h) const;
  /// distance > 0, gap >= 0, turn_time >= 0, all finite. Fills *why on failure.
  bool IsValid(std::string* why) const;
};

/// The robot R whose readiness is judged, as the rules need it (field frame).
struct RobotBody {
  double size = 0.075;          ///< metres, side of the square robot
  double wall_inset = 0.0425;   ///< metres from the walls that the robot's centre keeps
  double approach_speed = 0.45; ///< m/s, the speed R is assumed to run at to the block point
};

/// The angle (radians, [0, pi]) at the ball between the direction own goal centre -> ball and
/// the direction R -> ball: 0 when R stands straight behind the ball as seen from its goal.
/// 0 when R or the goal centre coincides with the ball.
double SweepAngle(const FieldGeometry& field, Side side, Vec2 ball, Vec2 robot);

/// True when R (defending `side`) is lined up for sweep_ball: SweepAngle within
/// sweep_ready_angle (sweep_keep_angle while `running`) and R at most sweep_goal_side
/// (+ keep_margin while running) upfield of the ball.
bool SweepReady(const FieldGeometry& field, Side side, Vec2 ball, Vec2 robot, bool running,
                const ReadinessParams& params);

/// The block action's point this frame (field frame): on the line from the own goal centre G
/// to the ball, where R gets onto it soonest (its projection), but at least params.distance
/// out from G and at least params.gap (and a robot's half size plus the ball's radius and
/// 1 cm) short of the ball; against a ball rolling at the goal, moved goalwards until R gets
/// there first; at least the robot's wall inset inside the goal line, clipped to the field.
Vec2 BlockPoint(const FieldGeometry& field, Side side, Vec2 ball, Vec2 ball_velocity,
                Vec2 robot, double ball_radius, const RobotBody& body,
                const BlockPointParams& params);

/// True when R can run block: nearer its goal centre than the ball by block_goal_side and its
/// straight way to `block_point` passing the ball at least block_clearance off (both loosened
/// by keep_margin while `running`).
bool BlockReady(const FieldGeometry& field, Side side, Vec2 ball, Vec2 robot, Vec2 block_point,
                bool running, const ReadinessParams& params);

}  // namespace soty::rules

namespace soty {

template <>
struct opt::Table<rules::ReadinessParams> {
  using S = rules::ReadinessParams;
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr std::array kEntries = {
      opt::Real(&S::sweep_ready_angle, "sweep_ready_angle", "rad", opt::OpenLo(0, kPi),
                "Largest goal-ball-R angle at which sweep_ball may start"),
      opt::Real(&S::sweep_keep_angle, "sweep_keep_angle", "rad", opt::OpenLo(0, kPi),
                "The same limit while a sweep runs (>= sweep_ready_angle)"),
      opt::Real(&S::sweep_goal_side, "sweep_goal_side", "m", opt::AnyFinite(),
                "sweep_ball: R at most this upfield of the ball"),
      opt::Real(&S::block_goal_side, "block_goal_side", "m", opt::AnyFinite(),
                "block: R nearer its goal than the ball by at least this"),
      opt::Real(&S::block_clearance, "block_clearance", "m", opt::AnyFinite(),
                "block: R's way to the block point passes the ball at least this far off"),
      opt::Real(&S::keep_margin, "keep_margin", "m", opt::AtLeast(0),
                "How much the distance limits loosen while an action runs"),
      opt::Real(&S::position_noise, "position_noise", "m", opt::Closed(0, 0.05),
                "The camera's position noise the limits allow for (std dev per axis)")
          .WhenSet("position_noise"),
  };
};
static_assert(opt::Covers<rules::ReadinessParams>());

template <>
struct opt::Table<rules::BlockPointParams> {
  using S = rules::BlockPointParams;
  static constexpr std::array kEntries = {
      opt::Real(&S::distance, "distance", "m", opt::Above(0),
                "The block point at least this far out from the own goal centre"),
      opt::Real(&S::gap, "gap", "m", opt::AtLeast(0), "... and at least this far short of the ball"),
      opt::Real(&S::turn_time, "turn_time", "s", opt::AtLeast(0),
                "Seconds for turning, against a ball rolling at the goal"),
  };
};
static_assert(opt::Covers<rules::BlockPointParams>());

}  // namespace soty

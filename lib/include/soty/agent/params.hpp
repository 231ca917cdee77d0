#pragma once
// Tuning of the ASM's actions and modules (Shim, Kim et al. 1997, sections 4 and 5.1). Every
// field has a documented default; AgentConfig (agent.hpp) holds one of each. See docs/asm.md.
#include <string>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/features/situation.hpp"
#include "soty/rules/readiness.hpp"

namespace soty::agent {

/// Run-time parameters of the six actions. Velocity levels are the 3-bit levels of the
/// paper's command (Fig. 4): level v drives at about v/7 of the robot's top speed.
struct ActionParams {
  // --- shoot ---
  /// Metres: the goal mouth used by the shoot condition is narrowed by this at each post, so
  /// the ball (and a small aiming error) still passes inside the posts.
  double shoot_post_margin = 0.04;
  /// Metres: while already shooting, the mouth is narrowed only by this (hysteresis: a shot in
  /// progress is not dropped for a few millimetres of drift).
  double shoot_keep_margin = 0.0;
  /// Metres robot-ball: farther than this, shoot is not feasible (a long straight run at a
  /// ball rarely stays on line). Scaled by aggression, see AgentConfig.
  double shoot_max_distance = 0.40;
  /// Metres behind the goal line, along the robot-ball line: where a shot's run ends.
  double shoot_overshoot = 0.05;
  int shoot_level = 7;  ///< velocity level 0..7

  // --- intercept_ball ---
  /// Fraction of the commanded run speed assumed for the robot in eq. 1 (turning and
  /// acceleration make its mean speed lower than the level's top speed).
  double intercept_speed_fraction = 0.75;
  /// Seconds: meeting points later than this are not trusted (friction, walls); the robot
  /// then heads for the ball's predicted position at this horizon.
  double intercept_max_time = 1.5;
  /// Radians: the internal motive intercepts only if the robot's way to the meeting point
  /// points at most this far from the line towards the opponent's goal (so the touch pushes
  /// the ball forwards, never towards the own goal). Scaled by aggression.
  double intercept_cone = 0.70;
  /// Metres: nearer than this to the ball, intercept_ball aims at the ball itself rather than
  /// at eq. 1's meeting point (which is then at the robot and its direction meaningless).
  double intercept_near = 0.12;
  /// Metres: no intercept whose push would run the ball into the opponent's end wall beside
  /// the goal within this distance (the ball would only jam against the wall).
  double intercept_end_clearance = 0.25;
  /// Radians: while already intercepting, the cone is this much wider (hysteresis).
  double intercept_cone_keep = 0.25;
  /// Metres: the run goes this far past the meeting point (along the robot's line), so the
  /// robot meets the ball at speed instead of braking on it.
  double intercept_through = 0.08;
  int intercept_level = 7;  ///< velocity level 0..7

  // --- position_to_shoot ---
  /// Metres from the ball centre to the point behind the ball (on the line from the opponent
  /// goal centre through the ball) where the robot's centre goes.
  double behind_distance = 0.10;
  /// Metres from the ball centre: the robot's path may not pass closer than this in front of
  /// the ball; otherwise it detours around the ball's side.
  double detour_clearance = 0.09;
  /// Seconds: the ball's position is predicted at most this far ahead (ball lead).
  double lead_max_time = 0.6;
  /// Metres: the robot counts as lined up behind the ball when its centre lies within this of
  /// the push line through the ball ...
  double push_lateral_tolerance = 0.02;
  /// ... and at most behind_distance plus this from the ball along it.
  double push_along_tolerance = 0.03;
  /// Metres: within this of the target the robot counts as there and pushes on (the firmware
  /// stops within its near distance, 0.04 m, rather than turn round for the last centimetres).
  double push_arrive_distance = 0.045;
  /// Metres beyond the ball where position_to_shoot's dribble runs to, once lined up behind
  /// the ball (or when a wall leaves no shot). Chosen by measurement (docs/asm.md): the plain
  /// ASM scores more with 0.12 m than with 0.20 m, for both teams alike.
  double dribble_through = 0.12;
  int position_level = 6;  ///< velocity level 0..7

  // --- sweep_ball ---
  /// Metres beyond the ball, along the push direction, where the sweeping run ends (also the
  /// push of an engaged block and of a shot with no line to the goal).
  double sweep_through = 0.20;
  int sweep_level = 7;  ///< velocity level 0..7

  // --- block ---
  /// Where the blocking point lies (rules::BlockPoint): at least `distance` out from the own
  /// goal centre, `gap` short of the ball, moved goalwards against a ball rolling at the goal.
  /// The intervention's block precondition checks R's way to this same point.
  rules::BlockPointParams block_point;
  /// Metres: a blocking robot on the goal side of a ball nearer than this drives through it,
  /// away from the goal (a standing block is pushed into the goal with the ball).
  double block_engage_distance = 0.30;
  int block_level = 7;  ///< velocity level 0..7

  // --- pushes through the ball (intercept_ball, dribbling, sweep_ball, engaged block) ---
  /// Metres: the ball counts as in front of a face of the robot when its centre lies within
  /// this of the robot's axis (half the robot side is 0.0375 m) ...
  double face_corridor = 0.03;
  /// ... and within this along the axis; the robot then drives straight on along its axis
  /// (forwards or backwards) instead of turning to aim first ...
  double straight_push_range = 0.20;
  /// ... provided the axis points within this (radians) of the wanted push direction.
  double straight_push_cone = 0.9;

  // --- all moves ---
  /// Metres: the robot counts as arrived within this of its destination.
  double arrive_distance = 0.02;
  /// Metres of clearance kept between the robot's centre line and the walls for destinations
  /// (added to half the robot size).
  double wall_margin = 0.005;
  /// Drive backwards when the destination lies behind the robot (saves a half turn).
  bool allow_backwards = true;
  /// IR obstacle avoidance (the firmware's Fig. 9 manoeuvre) for the moves that do not touch
  /// the ball on purpose (position_to_shoot, block). Off by default: contact is part of the
  /// game, the manoeuvre costs about half a second, and a blocking robot must not dodge the
  /// attacker. Shoot, intercept_ball and sweep_ball never avoid.
  bool avoid_obstacles = false;
  /// Set the exit bit on the first frame of a new action. The firmware then drops its move and
  /// rotates to within a degree before running again; without it a new destination continues
  /// a run in progress. Off by default: every action here is a move to a destination.
  bool exit_on_switch = false;

  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

/// The supervisor module: enforces or modifies actions (kick-off, free ball, stuck).
struct SupervisorParams {
  /// Seconds over which a robot that should move but does not counts as stuck.
  double stuck_time = 0.8;
  /// Metres: moving less than this over stuck_time (and turning less than stuck_angle) is
  /// "not moving".
  double stuck_distance = 0.015;
  /// Progress below this fraction of the commanded speed over stuck_time also counts as
  /// stuck: the robot is pushing against something (a wall, the ball in a shoving match with
  /// the opponent) and barely moves.
  double stuck_speed_fraction = 0.2;
  double stuck_angle = 0.15;  ///< radians
  /// Metres: a robot whose destination is nearer than this is not stuck, it has arrived
  /// (the firmware also stops on passing its destination).
  double stuck_min_distance = 0.05;
  /// Seconds and metres of the back-off manoeuvre once stuck.
  double backoff_time = 0.5;
  double backoff_distance = 0.12;
  int backoff_level = 5;  ///< velocity level 0..7
  /// Radians: the back-off runs this far off the straight line back, to the side with more
  /// room, so that the robot comes at the ball from a new angle afterwards.
  double backoff_angle = 0.6;
  /// Metres: with the ball this near the own goal centre and the robot nearer the goal than
  /// the ball, a stuck robot does not back off (it would open the goal).
  double defend_distance = 0.35;
  /// Metres: a ball jump larger than this between two frames is a placement by the referee
  /// (velocity estimates restart).
  double teleport_distance = 0.10;

  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

/// The intervention module (the MLP on the ten situation variables).
struct InterventionParams {
  /// Once intervening, keep intervening while the disturbance stays at or above
  /// threshold - hysteresis.
  double hysteresis = 0.1;
  /// R's readiness (rules::SweepReady, rules::BlockReady): the intervention module may start or
  /// keep sweep_ball or block only while R is placed to run it. The ten situation variables do
  /// not say on which side of the ball R stands; a sweep from the wrong side goes round the
  /// ball in front of the own goal, which costs goals (docs/asm.md). Its sweep_keep_angle is
  /// also the cone within which the sweep action runs straight through the ball.
  rules::ReadinessParams readiness;
  /// The situation variables' parameters (velocity window of the VelocityTrackers, still
  /// speed, distance cap). Keep the features module's defaults so that live values match the
  /// ones the model was trained on.
  SituationParams situation;

  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

}  // namespace soty::agent

namespace soty {

template <>
struct opt::Table<agent::ActionParams> {
  using S = agent::ActionParams;
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr std::array kEntries = {
      opt::Real(&S::shoot_post_margin, "shoot_post_margin", "m", opt::AtLeast(0),
                "The goal mouth of the shoot condition narrowed by this at each post"),
      opt::Real(&S::shoot_keep_margin, "shoot_keep_margin", "m", opt::AnyFinite(),
                "The same while shooting (<= shoot_post_margin)"),
      opt::Real(&S::shoot_max_distance, "shoot_max_distance", "m", opt::Above(0),
                "Farthest robot-ball distance of a shot"),
      opt::Real(&S::shoot_overshoot, "shoot_overshoot", "m", opt::AtLeast(0),
                "Where a shot's run ends behind the goal line"),
      opt::Int(&S::shoot_level, "shoot_level", "", opt::Level(), "Velocity level of a shot"),
      opt::Real(&S::intercept_speed_fraction, "intercept_speed_fraction", "",
                opt::OpenLo(0, 1), "Share of the run speed assumed in eq. 1"),
      opt::Real(&S::intercept_max_time, "intercept_max_time", "s", opt::Above(0),
                "Latest meeting point trusted"),
      opt::Real(&S::intercept_cone, "intercept_cone", "rad", opt::Closed(0, kPi),
                "Cone around the line to the opponent's goal the internal motive intercepts in"),
      opt::Real(&S::intercept_near, "intercept_near", "m", opt::AtLeast(0),
                "Nearer than this, intercept_ball aims at the ball itself"),
      opt::Real(&S::intercept_end_clearance, "intercept_end_clearance", "m", opt::AtLeast(0),
                "No intercept running the ball into the end wall within this"),
      opt::Real(&S::intercept_cone_keep, "intercept_cone_keep", "rad", opt::AtLeast(0),
                "The cone's widening while intercepting"),
      opt::Real(&S::intercept_through, "intercept_through", "m", opt::AtLeast(0),
                "The run goes this far past the meeting point"),
      opt::Int(&S::intercept_level, "intercept_level", "", opt::Level(),
               "Velocity level of intercept_ball"),
      opt::Real(&S::behind_distance, "behind_distance", "m", opt::Above(0),
                "Ball centre to the point behind the ball"),
      opt::Real(&S::detour_clearance, "detour_clearance", "m", opt::Above(0),
                "Closest pass in front of the ball before detouring"),
      opt::Real(&S::lead_max_time, "lead_max_time", "s", opt::AtLeast(0),
                "Farthest ahead the ball is predicted"),
      opt::Real(&S::push_lateral_tolerance, "push_lateral_tolerance", "m", opt::Above(0),
                "Lined up: within this of the push line"),
      opt::Real(&S::push_along_tolerance, "push_along_tolerance", "m", opt::AtLeast(0),
                "Lined up: at most behind_distance plus this from the ball"),
      opt::Real(&S::push_arrive_distance, "push_arrive_distance", "m", opt::AtLeast(0),
                "Within this of the target the robot pushes on"),
      opt::Real(&S::dribble_through, "dribble_through", "m", opt::Above(0),
                "How far beyond the ball the dribble runs"),
      opt::Int(&S::position_level, "position_level", "", opt::Level(),
               "Velocity level of position_to_shoot"),
      opt::Real(&S::sweep_through, "sweep_through", "m", opt::Above(0),
                "How far beyond the ball the sweeping run ends"),
      opt::Int(&S::sweep_level, "sweep_level", "", opt::Level(), "Velocity level of sweep_ball"),
      opt::Sub<&S::block_point>("block_point", "Where the block action stands"),
      opt::Real(&S::block_engage_distance, "block_engage_distance", "m", opt::AtLeast(0),
                "A blocking robot drives through a ball nearer than this"),
      opt::Int(&S::block_level, "block_level", "", opt::Level(), "Velocity level of block"),
      opt::Real(&S::face_corridor, "face_corridor", "m", opt::AtLeast(0),
                "The ball is in front of a face within this of the robot's axis"),
      opt::Real(&S::straight_push_range, "straight_push_range", "m", opt::AtLeast(0),
                "... and within this along the axis: the robot drives straight on"),
      opt::Real(&S::straight_push_cone, "straight_push_cone", "rad", opt::Closed(0, kPi),
                "... if the axis points within this of the push direction"),
      opt::Real(&S::arrive_distance, "arrive_distance", "m", opt::Above(0),
                "Arrived within this of the destination"),
      opt::Real(&S::wall_margin, "wall_margin", "m", opt::AtLeast(0),
                "Clearance kept from the walls for destinations"),
      opt::Bool(&S::allow_backwards, "allow_backwards",
                "Drive backwards when the destination lies behind"),
      opt::Bool(&S::avoid_obstacles, "avoid_obstacles",
                "IR obstacle avoidance for position_to_shoot and block"),
      opt::Bool(&S::exit_on_switch, "exit_on_switch", "Set the exit bit on a new action"),
  };
};
static_assert(opt::Covers<agent::ActionParams>());

template <>
struct opt::Table<agent::SupervisorParams> {
  using S = agent::SupervisorParams;
  static constexpr double kPi = 3.14159265358979323846;
  static constexpr std::array kEntries = {
      opt::Real(&S::stuck_time, "stuck_time", "s", opt::Above(0),
                "Time over which a robot that does not move counts as stuck"),
      opt::Real(&S::stuck_distance, "stuck_distance", "m", opt::Above(0),
                "Moving less than this over stuck_time is not moving"),
      opt::Real(&S::stuck_speed_fraction, "stuck_speed_fraction", "", opt::OpenHi(0, 1),
                "Progress below this share of the commanded speed counts as stuck"),
      opt::Real(&S::stuck_angle, "stuck_angle", "rad", opt::Above(0),
                "Turning less than this over stuck_time is not moving"),
      opt::Real(&S::stuck_min_distance, "stuck_min_distance", "m", opt::AtLeast(0),
                "Nearer its destination than this a robot has arrived"),
      opt::Real(&S::backoff_time, "backoff_time", "s", opt::Above(0), "Length of the back-off"),
      opt::Real(&S::backoff_distance, "backoff_distance", "m", opt::Above(0),
                "Distance of the back-off"),
      opt::Int(&S::backoff_level, "backoff_level", "", opt::Closed(1, 7),
               "Velocity level of the back-off"),
      opt::Real(&S::backoff_angle, "backoff_angle", "rad", opt::OpenHi(0, kPi / 2),
                "The back-off runs this far off the straight line back"),
      opt::Real(&S::defend_distance, "defend_distance", "m", opt::AtLeast(0),
                "With the ball this near the own goal a stuck robot keeps its place"),
      opt::Real(&S::teleport_distance, "teleport_distance", "m", opt::Above(0),
                "A ball jump larger than this is a placement"),
  };
};
static_assert(opt::Covers<agent::SupervisorParams>());

template <>
struct opt::Table<agent::InterventionParams> {
  using S = agent::InterventionParams;
  static constexpr std::array kEntries = {
      opt::Real(&S::hysteresis, "hysteresis", "", opt::OpenHi(0, 1),
                "Keep intervening while the disturbance stays above threshold - this"),
      opt::Sub<&S::readiness>("readiness", "R's readiness for sweep_ball and block"),
      opt::Sub<&S::situation>("situation", "The situation variables' parameters"),
  };
};
static_assert(opt::Covers<agent::InterventionParams>());

}  // namespace soty

#pragma once
// The six actions of the ASM (Shim, Kim et al. 1997, section 5.1, Fig. 23): for each, a
// feasibility predicate on the observed situation and its run-time parameters (targets),
// turned into the robot's 3-byte command. Positions are in the field frame; internally the
// actions work in the agent's own frame, where its own goal lies at -x. See docs/asm.md.
#include <optional>

#include "soty/agent/action.hpp"
#include "soty/agent/agent.hpp"
#include "soty/geometry/field.hpp"
#include "soty/link/command.hpp"

namespace soty::agent {

/// The mirror between the field frame and the agent's own frame (own goal at -x): the
/// identity when defending -x, a rotation by pi when defending +x.
struct OwnFrame {
  Side side = Side::kNegX;
  Vec2 Point(Vec2 p) const { return side == Side::kNegX ? p : -p; }  ///< metres, both ways
  Vec2 Vector(Vec2 v) const { return side == Side::kNegX ? v : -v; }  ///< either unit
  double Heading(double h) const {  ///< radians, both ways
    return side == Side::kNegX ? h : WrapAngle(h + std::numbers::pi);
  }
  Pose Of(const Pose& p) const { return {Point(p.position), Heading(p.heading)}; }
  Scene Of(const Scene& w) const;
};

/// Parameters after applying AgentConfig::aggression (identical at aggression 0.5):
/// shoot_max_distance and intercept_cone scale by 0.7 + 0.6 a; the position and intercept
/// velocity levels move by round(4 (a - 0.5)) within 1..7.
ActionParams EffectiveActionParams(const AgentConfig& config);
/// EffectiveActionParams(config).shoot_max_distance and .intercept_cone (metres, radians),
/// without copying the rest: for the tests made every frame.
double EffectiveShootMaxDistance(const AgentConfig& config);
double EffectiveInterceptCone(const AgentConfig& config);

// ---------------------------------------------------------------------------------------
// shoot (1)

/// The angles of the shoot condition, own frame: theta_b is the direction robot -> ball,
/// theta_l and theta_h the directions from the ball to the two (narrowed) posts of the
/// opponent's goal. All radians in (-pi, pi].
struct ShootGeometry {
  double theta_b = 0.0;   ///< radians
  double theta_l = 0.0;   ///< radians, towards the post at -y (own frame)
  double theta_h = 0.0;   ///< radians, towards the post at +y (own frame)
  double distance = 0.0;  ///< metres, robot - ball
  bool ball_before_goal_line = false;  ///< the ball lies in front of the opponent's goal line
};
ShootGeometry ComputeShootGeometry(const AgentConfig& config, Vec2 robot, Vec2 ball,
                                   double post_margin);
/// Feasible when the ball lies between robot and opponent goal and the robot -> ball line
/// points into the narrowed goal mouth (theta_l <= theta_b <= theta_h), within
/// shoot_max_distance. `keep` uses the hysteresis margin of a shot already in progress.
bool ShootFeasible(const AgentConfig& config, const Scene& world, bool keep = false);
/// Where the shot's run ends: on the robot -> ball line, shoot_overshoot past the goal line.
Vec2 ShootTarget(const AgentConfig& config, const Scene& world);

// ---------------------------------------------------------------------------------------
// intercept_ball (2)

/// A solution of the paper's eq. 1: |B + v_b t - R| = s t.
struct Intercept {
  double time = 0.0;  ///< seconds from now
  Vec2 point;         ///< metres, where ball and robot meet
};
/// Solves eq. 1 for the ball at `ball` moving at `ball_velocity` (linear motion) and a robot at
/// `robot` moving at `speed` (m/s, > 0). Writing D = B - R, it is the quadratic
/// (|v_b|^2 - s^2) t^2 + 2 (D . v_b) t + |D|^2 = 0; the root taken is the smallest t > 0 (the
/// first meeting along the ball's direction of travel). A still ball gives t = |D| / s;
/// s == |v_b| leaves the linear equation; nullopt when no real positive root exists (the ball
/// runs away faster than the robot).
std::optional<Intercept> SolveIntercept(Vec2 ball, Vec2 ball_velocity, Vec2 robot,
                                        double speed);
/// The speed (m/s) the intercept assumes for this agent's robot.
double InterceptSpeed(const AgentConfig& config);
/// The meeting point the action drives to: eq. 1's point when it exists within
/// intercept_max_time and inside the field; otherwise the ball's position predicted at the
/// horizon (or at the wall), clipped to the field. Field frame.
Vec2 InterceptTarget(const AgentConfig& config, const Scene& world);
/// True when the robot's way to the meeting point points within `cone` radians of the
/// direction towards the opponent's goal line (+x in the own frame): the touch then pushes
/// the ball away from the own goal.
bool InterceptPushesForward(const AgentConfig& config, const Scene& world, double cone);

// ---------------------------------------------------------------------------------------
// position_to_shoot (3)

/// The ball's position predicted `horizon` seconds ahead (linear), clipped to the field.
Vec2 PredictBall(const AgentConfig& config, const Scene& world, double horizon);
/// The point behind the (predicted) ball on the line from the opponent's goal centre through
/// it, behind_distance from the ball, clipped to the field. Field frame.
Vec2 PositionToShootTarget(const AgentConfig& config, const Scene& world);
/// The next waypoint towards PositionToShootTarget: the target itself, or a detour point
/// beside the ball when the straight way would touch the ball from the goal side (pushing it
/// towards the own goal). Field frame.
Vec2 PositionToShootWaypoint(const AgentConfig& config, const Scene& world);

// ---------------------------------------------------------------------------------------
// sweep_ball (4)

/// Where the sweep's run ends: sweep_through beyond the ball, along the robot's line through
/// the ball when that points away from the own goal (within sweep_cone of the own goal ->
/// ball direction), else along the own goal -> ball direction. Field frame.
Vec2 SweepTarget(const AgentConfig& config, const Scene& world);
/// True when the robot is placed to sweep at once: the ball -> robot line within
/// readiness.sweep_keep_angle of the own goal -> ball direction (rules::SweepAngle, the angle
/// test of rules::SweepReady for R already running; the action drives on to reach the rest).
bool SweepReady(const AgentConfig& config, const Scene& world);

// ---------------------------------------------------------------------------------------
// block (6)

/// The expected attack point: on the line from the own goal centre to the ball,
/// block_distance from the goal centre (nearer when the ball is closer), at least a robot's
/// half size in front of the goal line and clipped to the field. Field frame.
Vec2 BlockTarget(const AgentConfig& config, const Scene& world);

// ---------------------------------------------------------------------------------------
// all actions

/// Every action can be run in every situation (stop, block, sweep and the defence moves
/// always; the others
/// fall back to sensible targets). The feasibility the internal motive uses is narrower:
/// shoot is feasible only under the shoot condition, intercept only when it pushes the ball
/// forwards, and none is feasible with the ball outside the playing area except stop.
bool ActionFeasible(ActionId action, const AgentConfig& config, const Scene& world);

/// The command that runs `action` this frame. Field frame. The defence moves (guard,
/// keeper_out, clear_wing) run agent::DefenceCommand with the default DefenceParams.
link::RobotCommand ActionCommand(ActionId action, const AgentConfig& config,
                                 const Scene& world);
/// The same with EffectiveActionParams(config) computed once by the caller (an agent's
/// config does not change: agent::Agent keeps them).
link::RobotCommand ActionCommand(ActionId action, const AgentConfig& config,
                                 const ActionParams& effective, const Scene& world);

/// A move to `destination` (field frame) at `level`, backwards when that saves a half turn.
link::RobotCommand MoveTo(const AgentConfig& config, const Pose& self, Vec2 destination,
                          int level, bool avoid_obstacles);

}  // namespace soty::agent

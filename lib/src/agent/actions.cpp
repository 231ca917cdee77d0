#include "soty/agent/actions.hpp"

#include <algorithm>
#include <cmath>

#include "soty/agent/defence.hpp"
#include "soty/core/check.hpp"

namespace soty::agent {
namespace {

constexpr double kEps = 1e-12;
constexpr double kSqrt2 = 1.4142135623730951;

Vec2 Unit(Vec2 v, Vec2 fallback) {
  const double n = v.Norm();
  return n > kEps ? v / n : fallback;
}


int LevelSpeedLevel(int level) { return std::clamp(level, 0, 7); }

double LevelSpeed(const AgentConfig& c, int level) { return link::LevelSpeed(level, c.max_speed); }

// EffectiveActionParams one value at a time, for the tests made every frame that need one or
// two (copying all the parameters was 2% of a recording's CPU): the aggression's scale of
// distances and cones, and its shift of velocity levels.
double AggressionScale(const AgentConfig& c) { return 0.7 + 0.6 * c.aggression; }
int AggressiveLevel(const AgentConfig& c, int level) {
  const int shift = static_cast<int>(std::lround(4.0 * (c.aggression - 0.5)));
  return std::clamp(level + shift, 1, 7);
}

// Inset from the walls for a robot centre.
double RobotInset(const AgentConfig& c, const ActionParams& p) {
  return 0.5 * c.robot_size + p.wall_margin;
}

// The intercept's speed at velocity level `level` (m/s, at least 1 mm/s).
double InterceptSpeedAt(const AgentConfig& c, int level) {
  return std::max(LevelSpeed(c, level) * c.actions.intercept_speed_fraction, 1e-3);
}
double InterceptSpeedOf(const AgentConfig& c, const ActionParams& p);

// The robot as the block point's rule sees it.
rules::RobotBody Body(const AgentConfig& c) {
  return {c.robot_size, RobotInset(c, c.actions),
          InterceptSpeedAt(c, AggressiveLevel(c, c.actions.intercept_level))};
}

// Everything below works in the own frame (own goal at -x, opponent goal at +x).
struct Own {
  const AgentConfig& c;
  std::optional<ActionParams> held;  // EffectiveActionParams(c) when the caller has none
  const ActionParams& p;             // EffectiveActionParams(c)
  OwnFrame frame;
  Scene w;  // own frame
  double hx, hy, gy;

  Own(const AgentConfig& config, const Scene& world)
      : c(config),
        held(EffectiveActionParams(config)),
        p(*held),
        frame{config.side},
        w(frame.Of(world)),
        hx(config.field.HalfLength()),
        hy(config.field.HalfWidth()),
        gy(0.5 * config.field.goal_width) {}
  Own(const AgentConfig& config, const ActionParams& effective, const Scene& world)
      : c(config),
        p(effective),
        frame{config.side},
        w(frame.Of(world)),
        hx(config.field.HalfLength()),
        hy(config.field.HalfWidth()),
        gy(0.5 * config.field.goal_width) {}
  Own(const Own&) = delete;  // p may refer to held
  Own& operator=(const Own&) = delete;

  Vec2 OppGoal() const { return {hx, 0.0}; }
  Vec2 OwnGoal() const { return {-hx, 0.0}; }
  Vec2 ToField(Vec2 q) const { return frame.Point(q); }
  Vec2 ClipRobot(Vec2 q) const { return ClipToField(c.field, q, RobotInset(c, p)); }
  Vec2 ClipBall(Vec2 q) const { return ClipToPlayable(c.field, q, c.ball_radius); }
  Vec2 ClipRobotPlayable(Vec2 q) const { return ClipToPlayable(c.field, q, RobotInset(c, p)); }

  Vec2 Predict(double horizon) const { return ClipBall(w.ball + w.ball_velocity * horizon); }

  // The ball predicted at the time the robot, moving at level `level`, needs to reach it.
  Vec2 LeadBall(int level) const {
    const double s = std::max(LevelSpeed(c, level) * p.intercept_speed_fraction, 1e-3);
    const double tau = std::min(Distance(w.ball, w.home.position) / s, p.lead_max_time);
    return Predict(tau);
  }

  // A point `behind` metres behind `ball` for a push along unit `push`, reached around the
  // ball when the straight way from the robot would touch it: returns the waypoint.
  Vec2 ApproachWaypoint(Vec2 ball, Vec2 push, Vec2 target) const {
    const Vec2 r = w.home.position;
    if (SegmentDistance(w.ball, r, target) >= p.detour_clearance) return target;
    // Already behind the ball (on the target's side): go straight on.
    if (Dot(r - w.ball, -push) >= 0.5 * p.behind_distance) return target;
    const Vec2 n{-push.y, push.x};  // left of the push direction
    double s = Cross(push, r - ball) >= 0.0 ? 1.0 : -1.0;
    const double side = 1.3 * p.detour_clearance;
    const double back = 0.7 * p.behind_distance;
    auto waypoint = [&](double sign) { return ClipRobot(ball + n * (sign * side) - push * back); };
    Vec2 wp = waypoint(s);
    // Against a wall the clipped waypoint may come too close to the ball: take the other side.
    if (Distance(wp, ball) < p.detour_clearance) {
      const Vec2 other = waypoint(-s);
      if (Distance(other, ball) > Distance(wp, ball)) wp = other;
    }
    return wp;
  }

  // A push through the ball: drive through `aim` (metres), the push wanted along unit `want`.
  // When the ball already lies in front of one of the robot's faces (its centre within
  // face_corridor of the robot's axis, within straight_push_range) and that axis points
  // within straight_push_cone of `want`, drive straight along the axis instead: the firmware
  // would otherwise stop and turn to within a degree first, while the ball gets away.
  Vec2 Through(Vec2 aim, Vec2 want, double through) const {
    const Vec2 r = w.home.position;
    const Vec2 axis{std::cos(w.home.heading), std::sin(w.home.heading)};
    const Vec2 v = w.ball - r;
    const double along = Dot(v, axis), lateral = Cross(axis, v);
    if (std::abs(lateral) <= p.face_corridor && std::abs(along) <= p.straight_push_range &&
        (along >= 0.0 || p.allow_backwards)) {
      const Vec2 dir = along >= 0.0 ? axis : -axis;
      if (Dot(dir, want) >= std::cos(p.straight_push_cone))
        return ClipRobotPlayable(r + dir * (std::abs(along) + through));
    }
    return ClipRobotPlayable(aim + Unit(aim - r, want) * through);
  }

  // position_to_shoot's push direction at ball `b`: towards the opponent's goal centre; when
  // the point behind the ball for that push lies outside the field (the ball at a wall), the
  // reachable direction nearest to it, in steps of 10 degrees (the more forward one on a tie).
  Vec2 ShootPush(Vec2 b) const {
    const Vec2 want = Unit(OppGoal() - b, {1.0, 0.0});
    // Inside the field, RobotInset from the walls and corner blocks (what ClipRobot keeps).
    const double inset = RobotInset(c, p);
    const double ax = hx - inset, ay = hy - inset;
    const double diag = hx + hy - c.field.corner - inset * kSqrt2;
    auto fits = [&](Vec2 dir) {
      const Vec2 q = b - dir * p.behind_distance;
      const double qx = std::abs(q.x), qy = std::abs(q.y);
      return qx <= ax && qy <= ay && qx + qy <= diag;
    };
    if (fits(want)) return want;
    // Rotations by +-10 degrees, k times (no trigonometry in the loop).
    constexpr double kCos = 0.98480775301220802, kSin = 0.17364817766693033;
    Vec2 up = want, down = want;
    for (int k = 1; k <= 12; ++k) {
      up = {kCos * up.x - kSin * up.y, kSin * up.x + kCos * up.y};
      down = {kCos * down.x + kSin * down.y, -kSin * down.x + kCos * down.y};
      const bool fu = fits(up), fd = fits(down);
      if (fu && fd) return up.x >= down.x ? up : down;
      if (fu) return up;
      if (fd) return down;
    }
    return want;
  }
  Vec2 PositionTarget() const {
    const Vec2 b = LeadBall(p.position_level);
    return ClipRobot(b - ShootPush(b) * p.behind_distance);
  }
  // True when the robot stands at the point behind the ball, lined up with the push.
  bool AtPushPoint(Vec2 push) const {
    const Vec2 v = w.ball - w.home.position;
    const double along = Dot(v, push);
    return along > 0.0 && along <= p.behind_distance + p.push_along_tolerance &&
           std::abs(Cross(push, v)) <= p.push_lateral_tolerance;
  }
  Vec2 PositionWaypoint() const {
    const Vec2 b = LeadBall(p.position_level);
    const Vec2 push = ShootPush(b);
    const Vec2 target = ClipRobot(b - push * p.behind_distance);
    // Lined up behind a ball that cannot be shot from here (at a wall), or at the target but
    // not quite lined up (the firmware stops within its near distance rather than turning
    // round): dribble the ball on along the push.
    if (AtPushPoint(push) || Distance(w.home.position, target) <= p.push_arrive_distance)
      return Through(w.ball, push, p.dribble_through);
    return ApproachWaypoint(b, push, target);
  }

  // Where intercept_ball aims: the meeting point, or the ball itself when it is near.
  Vec2 InterceptAim() const {
    if (Distance(w.ball, w.home.position) < p.intercept_near) return w.ball;
    return InterceptPoint();
  }
  Vec2 InterceptPoint() const {
    const double s = InterceptSpeed(c);
    const auto sol = SolveIntercept(w.ball, w.ball_velocity, w.home.position, s);
    if (sol && sol->time <= p.intercept_max_time) {
      const Vec2 clipped = ClipBall(sol->point);
      if (Distance(clipped, sol->point) < 1e-9) return sol->point;
    }
    const double horizon = sol ? std::min(sol->time, p.intercept_max_time) : p.intercept_max_time;
    return Predict(horizon);
  }

  // Lined up for a straight run through the ball away from the own goal (the readiness
  // angle's keep limit, rules::ReadinessParams::sweep_keep_angle).
  bool SweepIsReady() const {
    return rules::SweepAngle(c.field, Side::kNegX, w.ball, w.home.position) <=
           c.intervention.readiness.sweep_keep_angle;
  }
  Vec2 SweepDestination() const {
    const Vec2 away = Unit(w.ball - OwnGoal(), {1.0, 0.0});
    if (SweepIsReady()) {
      const Vec2 line = Unit(w.ball - w.home.position, away);
      return ClipRobot(w.ball + line * p.sweep_through);
    }
    const Vec2 behind = ClipRobot(w.ball - away * p.behind_distance);
    return ApproachWaypoint(w.ball, away, behind);
  }

  // The blocking point (rules::BlockPoint, in the own frame).
  Vec2 BlockPoint() const {
    return rules::BlockPoint(c.field, Side::kNegX, w.ball, w.ball_velocity, w.home.position,
                             c.ball_radius, Body(c), p.block_point);
  }

  // block's destination this frame: the blocking point, reached around the ball when the
  // robot comes from upfield; on the goal side of a near ball, through the ball.
  Vec2 BlockDestination() const {
    const Vec2 away = Unit(w.ball - OwnGoal(), {1.0, 0.0});
    const Vec2 r = w.home.position;
    if (Distance(w.ball, r) <= p.block_engage_distance && Dot(w.ball - r, away) > 0.0 &&
        SweepIsReady()) {
      return Through(w.ball, away, p.sweep_through);
    }
    return ApproachWaypoint(w.ball, away, BlockPoint());
  }

  Vec2 ShootPoint() const {
    const Vec2 r = w.home.position;
    const Vec2 dir = Unit(w.ball - r, {1.0, 0.0});
    if (dir.x <= 1e-6) return ClipRobot(w.ball + dir * p.sweep_through);
    const double t = (hx + p.shoot_overshoot - r.x) / dir.x;
    Vec2 q = r + dir * t;
    q.y = std::clamp(q.y, -gy + 0.5 * c.robot_size, gy - 0.5 * c.robot_size);
    return q;
  }
};

double InterceptSpeedOf(const AgentConfig& c, const ActionParams& p) {
  return InterceptSpeedAt(c, p.intercept_level);
}

}  // namespace

Scene OwnFrame::Of(const Scene& w) const {
  Scene o = w;
  o.ball = Point(w.ball);
  o.ball_velocity = Vector(w.ball_velocity);
  o.home = Of(w.home);
  o.home_velocity = Vector(w.home_velocity);
  o.opponent = Of(w.opponent);
  o.opponent_velocity = Vector(w.opponent_velocity);
  return o;
}

double EffectiveShootMaxDistance(const AgentConfig& c) {
  return c.actions.shoot_max_distance * AggressionScale(c);
}
double EffectiveInterceptCone(const AgentConfig& c) {
  return c.actions.intercept_cone * AggressionScale(c);
}

ActionParams EffectiveActionParams(const AgentConfig& config) {
  ActionParams p = config.actions;
  p.shoot_max_distance = EffectiveShootMaxDistance(config);
  p.intercept_cone = EffectiveInterceptCone(config);
  p.position_level = AggressiveLevel(config, p.position_level);
  p.intercept_level = AggressiveLevel(config, p.intercept_level);
  return p;
}

// ---------------------------------------------------------------------------------------

ShootGeometry ComputeShootGeometry(const AgentConfig& config, Vec2 robot, Vec2 ball,
                                   double post_margin) {
  const OwnFrame f{config.side};
  const Vec2 r = f.Point(robot), b = f.Point(ball);
  const double hx = config.field.HalfLength();
  const double gy = 0.5 * config.field.goal_width - post_margin;
  ShootGeometry g;
  g.theta_b = (b - r).Angle();
  g.theta_l = (Vec2{hx, -gy} - b).Angle();
  g.theta_h = (Vec2{hx, gy} - b).Angle();
  g.distance = Distance(r, b);
  g.ball_before_goal_line = b.x < hx;
  return g;
}

bool ShootFeasible(const AgentConfig& config, const Scene& world, bool keep) {
  const ActionParams& p = config.actions;  // the margins; the distance is aggression's
  if (!BallPlayable(config.field, world.ball)) return false;
  // ComputeShootGeometry's angle test without the arc tangents: with the ball in front of the
  // goal line both post directions point to +x, so theta_l <= theta_b <= theta_h holds iff
  // the robot -> ball direction d lies between them: cross(P_l - B, d) >= 0 and
  // cross(d, P_h - B) >= 0, with d pointing to +x.
  const OwnFrame f{config.side};
  const Vec2 r = f.Point(world.home.position), b = f.Point(world.ball);
  const double hx = config.field.HalfLength();
  const double gy = 0.5 * config.field.goal_width - (keep ? p.shoot_keep_margin : p.shoot_post_margin);
  const double max_distance = EffectiveShootMaxDistance(config) * (keep ? 1.25 : 1.0);
  const Vec2 d = b - r;
  const double dist2 = d.SquaredNorm();
  if (!(b.x < hx) || d.x <= 0.0 || dist2 <= 1e-12 || dist2 > max_distance * max_distance)
    return false;
  return Cross(Vec2{hx, -gy} - b, d) >= 0.0 && Cross(d, Vec2{hx, gy} - b) >= 0.0;
}

Vec2 ShootTarget(const AgentConfig& config, const Scene& world) {
  const Own o(config, world);
  return o.ToField(o.ShootPoint());
}

// ---------------------------------------------------------------------------------------

std::optional<Intercept> SolveIntercept(Vec2 ball, Vec2 ball_velocity, Vec2 robot,
                                        double speed) {
  SOTY_CHECK(speed > 0.0, "the robot's speed must be positive");
  const Vec2 d = ball - robot;
  const double c = d.SquaredNorm();
  if (c <= kEps) return Intercept{0.0, ball};
  const double vv = ball_velocity.SquaredNorm();
  if (vv <= kEps) return Intercept{std::sqrt(c) / speed, ball};
  const double a = vv - speed * speed;
  const double b = 2.0 * Dot(d, ball_velocity);
  double t = -1.0;
  if (std::abs(a) <= 1e-9 * speed * speed) {
    // s == |v_b|: b t + c = 0; a meeting only if the ball comes towards the robot.
    if (b >= 0.0) return std::nullopt;
    t = -c / b;
  } else {
    const double disc = b * b - 4.0 * a * c;
    if (disc < 0.0) return std::nullopt;
    // Numerically stable roots: q = -(b + sign(b) sqrt(disc)) / 2, t = q / a and c / q.
    const double q = -0.5 * (b + std::copysign(std::sqrt(disc), b));
    const double t1 = q / a;
    const double t2 = q != 0.0 ? c / q : t1;
    const double lo = std::min(t1, t2), hi = std::max(t1, t2);
    t = lo > 0.0 ? lo : hi;
    if (!(t > 0.0)) return std::nullopt;
  }
  return Intercept{t, ball + ball_velocity * t};
}

double InterceptSpeed(const AgentConfig& config) {
  return InterceptSpeedOf(config, EffectiveActionParams(config));
}

Vec2 InterceptTarget(const AgentConfig& config, const Scene& world) {
  const Own o(config, world);
  return o.ToField(o.InterceptPoint());
}

bool InterceptPushesForward(const AgentConfig& config, const Scene& world, double cone) {
  const Own o(config, world);
  const Vec2 meet = o.InterceptAim();
  const Vec2 way = meet - o.w.home.position;
  if (way.Norm() < 1e-6) return true;
  if (std::abs(way.Angle()) > cone) return false;
  // Where the push would carry the ball to the opponent's goal line: into the end wall beside
  // the goal (not the mouth, not a 45-degree corner block, which deflects the ball towards
  // the goal) and near, it would only jam the ball against the wall.
  const Vec2 dir = way / way.Norm();
  if (dir.x <= 1e-9) return true;
  const double run = std::max(o.hx - meet.x, 0.0) / dir.x;
  const double y_end = std::abs(meet.y + dir.y * run);
  const bool end_wall = y_end > o.gy - config.ball_radius && y_end < o.hy - config.field.corner;
  return !end_wall || run >= o.p.intercept_end_clearance;
}

// ---------------------------------------------------------------------------------------

Vec2 PredictBall(const AgentConfig& config, const Scene& world, double horizon) {
  const Own o(config, world);
  return o.ToField(o.Predict(horizon));
}

Vec2 PositionToShootTarget(const AgentConfig& config, const Scene& world) {
  const Own o(config, world);
  return o.ToField(o.PositionTarget());
}

Vec2 PositionToShootWaypoint(const AgentConfig& config, const Scene& world) {
  const Own o(config, world);
  return o.ToField(o.PositionWaypoint());
}

Vec2 SweepTarget(const AgentConfig& config, const Scene& world) {
  const Own o(config, world);
  return o.ToField(o.SweepDestination());
}

bool SweepReady(const AgentConfig& config, const Scene& world) {
  return Own(config, world).SweepIsReady();
}

Vec2 BlockTarget(const AgentConfig& config, const Scene& world) {
  const Own o(config, world);
  return o.ToField(o.BlockPoint());
}

// ---------------------------------------------------------------------------------------

bool ActionFeasible(ActionId action, const AgentConfig& config, const Scene& world) {
  const bool in_play = BallPlayable(config.field, world.ball);
  switch (action) {
    case ActionId::kShoot: return ShootFeasible(config, world);
    case ActionId::kInterceptBall:
      return in_play &&
             InterceptPushesForward(config, world, EffectiveInterceptCone(config));
    case ActionId::kPositionToShoot: return in_play;
    case ActionId::kSweepBall:
    case ActionId::kBlock:
    case ActionId::kGuard:
    case ActionId::kKeeperOut:
    case ActionId::kClearWing:
      return in_play;
    case ActionId::kStop: return true;
    default: return false;
  }
}

link::RobotCommand MoveTo(const AgentConfig& config, const Pose& self, Vec2 destination,
                          int level, bool avoid_obstacles) {
  link::RobotCommand cmd;
  cmd.destination = destination;
  cmd.avoid_obstacles = avoid_obstacles;
  const Vec2 way = destination - self.position;
  if (way.Norm() <= config.actions.arrive_distance) {
    cmd.velocity_level = 0;
    return cmd;
  }
  cmd.velocity_level = LevelSpeedLevel(level);
  const double error = WrapAngle(way.Angle() - self.heading);
  cmd.backwards = config.actions.allow_backwards && std::abs(error) > 0.5 * std::numbers::pi;
  return cmd;
}

link::RobotCommand ActionCommand(ActionId action, const AgentConfig& config,
                                 const Scene& world) {
  return ActionCommand(action, config, EffectiveActionParams(config), world);
}

link::RobotCommand ActionCommand(ActionId action, const AgentConfig& config,
                                 const ActionParams& effective, const Scene& world) {
  const Own o(config, effective, world);
  const ActionParams& p = o.p;
  switch (action) {
    case ActionId::kShoot:
      return MoveTo(config, world.home, o.ToField(o.ShootPoint()), p.shoot_level, false);
    case ActionId::kInterceptBall: {
      // Drive through the meeting point rather than stopping on it, so the touch is a kick.
      const Vec2 meet = o.InterceptAim();
      const Vec2 line = Unit(meet - o.w.home.position, {1.0, 0.0});
      const Vec2 dest = o.Through(meet, line, p.intercept_through);
      return MoveTo(config, world.home, o.ToField(dest), p.intercept_level, false);
    }
    case ActionId::kPositionToShoot:
      return MoveTo(config, world.home, o.ToField(o.PositionWaypoint()), p.position_level,
                    p.avoid_obstacles);
    case ActionId::kSweepBall:
      return MoveTo(config, world.home, o.ToField(o.SweepDestination()), p.sweep_level, false);
    case ActionId::kBlock:
      return MoveTo(config, world.home, o.ToField(o.BlockDestination()), p.block_level,
                    p.avoid_obstacles);
    case ActionId::kGuard:
    case ActionId::kKeeperOut:
    case ActionId::kClearWing: {
      // The defence moves (soty/agent/defence.hpp) with their default parameters, on the
      // scene the other actions see.
      Observation seen;
      seen.ball = world.ball;
      seen.self = world.home;
      seen.opponent = world.opponent;
      seen.has_opponent = world.has_opponent;
      const DefenceMove move = action == ActionId::kGuard       ? DefenceMove::kGuard
                               : action == ActionId::kKeeperOut ? DefenceMove::kKeeperOut
                                                                : DefenceMove::kClearWing;
      return DefenceCommand(move, config, seen);
    }
    case ActionId::kStop:
    default: {
      link::RobotCommand cmd;
      cmd.destination = world.home.position;
      cmd.velocity_level = 0;
      cmd.avoid_obstacles = false;
      return cmd;
    }
  }
}

}  // namespace soty::agent

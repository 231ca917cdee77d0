#include "soty/rules/readiness.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "soty/core/check.hpp"

namespace soty::rules {
namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why != nullptr) *why = message;
  return false;
}

// The agent's own frame (own goal at -x): the identity when defending -x, a rotation by pi
// when defending +x. Both ways.
Vec2 Own(Side side, Vec2 p) { return side == Side::kNegX ? p : -p; }

Vec2 Unit(Vec2 v, Vec2 fallback) {
  const double n = v.Norm();
  return n > 1e-12 ? v / n : fallback;
}

}  // namespace

double FieldLengthScale(const FieldGeometry& field) { return field.length / kTunedFieldLength; }
double GoalWidthScale(const FieldGeometry& field) { return field.goal_width / kTunedGoalWidth; }
double NoiseMargin(double position_noise) { return 3.0 * std::numbers::sqrt2 * position_noise; }

double DecisionPeriod(double frame_period, double camera_period, bool control_on_frames) {
  return control_on_frames ? std::max(frame_period, camera_period) : frame_period;
}

int DecisionsFor(int tuned_decisions, double decision_period) {
  SOTY_CHECK(tuned_decisions >= 0 && decision_period > 0.0,
             "decisions must be >= 0 and the decision period > 0 s");
  if (tuned_decisions == 0) return 0;
  const double seconds = static_cast<double>(tuned_decisions) * kTunedDecisionPeriod;
  // The tolerance keeps 6 x (1/60 s) / (1/60 s) at 6 despite rounding.
  const double n = std::ceil(seconds / decision_period - 1e-9);
  return std::max(1, static_cast<int>(n));
}
SituationParams NoiseAwareSituation(const SituationParams& situation, double position_noise) {
  SituationParams s = situation;
  const double excess = std::max(position_noise - kTunedPositionNoise, 0.0);
  s.still_speed = std::max(s.still_speed, NoiseMargin(excess) / s.velocity_window);
  return s;
}
double ReadinessParams::EffectiveKeepMargin() const {
  return std::max(keep_margin, NoiseMargin(position_noise));
}

bool ReadinessParams::IsValid(std::string* why) const {
  if (!opt::CheckAll(*this, why)) return false;
  if (!(sweep_keep_angle >= sweep_ready_angle))
    return Fail(why, "`sweep_keep_angle` must be >= `sweep_ready_angle`, not " +
                         opt::Num(sweep_keep_angle) + " < " + opt::Num(sweep_ready_angle));
  return true;
}

bool BlockPointParams::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

double SweepAngle(const FieldGeometry& field, Side side, Vec2 ball, Vec2 robot) {
  const Vec2 away = ball - field.GoalCentre(side);
  const Vec2 line = ball - robot;
  if (line.Norm() < 1e-9 || away.Norm() < 1e-9) return 0.0;
  return std::abs(WrapAngle(line.Angle() - away.Angle()));
}

bool SweepReady(const FieldGeometry& field, Side side, Vec2 ball, Vec2 robot, bool running,
                const ReadinessParams& params) {
  const double limit = running ? params.sweep_keep_angle : params.sweep_ready_angle;
  if (SweepAngle(field, side, ball, robot) > limit) return false;
  const double upfield = -Sign(side) * (robot.x - ball.x);
  return upfield <= params.sweep_goal_side + (running ? params.EffectiveKeepMargin() : 0.0);
}

Vec2 BlockPoint(const FieldGeometry& field, Side side, Vec2 ball_field, Vec2 ball_velocity,
                Vec2 robot_field, double ball_radius, const RobotBody& body,
                const BlockPointParams& params) {
  // Worked in the own frame, where the own goal centre is G = (-hx, 0).
  const Vec2 ball = Own(side, ball_field), v = Own(side, ball_velocity);
  const Vec2 r = Own(side, robot_field);
  const double hx = field.HalfLength();
  const Vec2 g{-hx, 0.0};
  const Vec2 d = ball - g;
  const double dist = d.Norm();
  const Vec2 u = Unit(d, {1.0, 0.0});
  const double keep_off = ball_radius + 0.5 * body.size + 0.01;
  const double hi = std::max(dist - std::max(params.gap, keep_off), 0.0);
  const double lo = std::min(params.distance * GoalWidthScale(field), hi);
  // A ball rolling towards the goal reaches points on the line in |B - P| / v; the robot must
  // get there first (with a turning allowance), else it runs beside the ball for ever: move
  // the point goalwards until it does.
  const double towards = -Dot(v, u);  // m/s, ball speed towards the goal
  const double speed = body.approach_speed;
  auto in_time = [&](double at) {
    if (towards <= 1e-3) return true;
    const Vec2 q = g + u * at;
    return Distance(q, r) / speed + params.turn_time <= (dist - at) / towards;
  };
  double s = std::clamp(Dot(r - g, u), lo, hi);
  constexpr int kSteps = 8;
  const double step = (s - lo) / kSteps;
  for (int i = 0; i < kSteps && !in_time(s); ++i) s -= step;
  Vec2 t = g + u * s;
  t.x = std::max(t.x, -hx + body.wall_inset);
  return Own(side, ClipToField(field, t, body.wall_inset));
}

bool BlockReady(const FieldGeometry& field, Side side, Vec2 ball, Vec2 robot, Vec2 block_point,
                bool running, const ReadinessParams& params) {
  const double loosen = running ? params.EffectiveKeepMargin() : 0.0;
  const Vec2 goal = field.GoalCentre(side);
  const double ball_to_goal = Distance(ball, goal);
  return Distance(robot, goal) <= ball_to_goal - params.block_goal_side + loosen &&
         SegmentDistance(ball, robot, block_point) >= params.block_clearance - loosen;
}

void ReadinessParams::Hash(Hasher& h) const { opt::HashAll(*this, h); }

void BlockPointParams::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty::rules

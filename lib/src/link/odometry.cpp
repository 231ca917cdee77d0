#include "soty/link/odometry.hpp"

#include <cmath>

namespace soty::link {

Pose DeadReckon(const Pose& pose, double left, double right, double dt, double wheel_track,
                double left_mismatch) {
  const double counted_left = left * (1.0 + left_mismatch);
  const double turn_rate = (right - counted_left) / wheel_track;
  const double mid = pose.heading + 0.5 * turn_rate * dt;
  Pose out = pose;
  out.position += Vec2{std::cos(mid), std::sin(mid)} * (0.5 * (counted_left + right) * dt);
  out.heading = WrapAngle(pose.heading + turn_rate * dt);
  return out;
}

OdometryTracker::OdometryTracker(const EncoderCalibration& calibration) : cal_(calibration) {}

void OdometryTracker::Reset(double time) {
  reset_time_ = time;
  tracking_ = false;
}

void OdometryTracker::Observe(double time, const Pose& seen) {
  if (time < reset_time_) return;
  if (!tracking_) {
    tracking_ = true;
    seen_ = seen;
    believed_ = seen;
    return;
  }
  // The body's motion since the last frame, taken as one arc: its turn and its travel along
  // the mid heading (a sideways shove moves no wheel, so the encoders do not see it).
  const double turn = WrapAngle(seen.heading - seen_.heading);
  const double mid = seen_.heading + 0.5 * turn;
  const Vec2 step = seen.position - seen_.position;
  const double travel = step.x * std::cos(mid) + step.y * std::sin(mid);
  // The wheels behind it (the slip: the body turns turn_efficiency of their difference) and
  // what the encoders count (sim::World's dead reckoning: the left one reads long).
  const double wheel_turn = turn / cal_.turn_efficiency;
  const double left = travel - 0.5 * wheel_turn * cal_.wheel_track;
  const double right = travel + 0.5 * wheel_turn * cal_.wheel_track;
  believed_ = DeadReckon(believed_, left, right, 1.0, cal_.wheel_track, cal_.encoder_mismatch);
  seen_ = seen;
}

Vec2 OdometryTracker::ToBelieved(Vec2 field_point) const {
  if (!tracking_) return field_point;
  return believed_.position +
         Rotate(field_point - seen_.position, WrapAngle(believed_.heading - seen_.heading));
}

RobotCommand OdometryTracker::Shift(const RobotCommand& command) const {
  RobotCommand c = command;
  c.destination = ToBelieved(command.destination);
  return c;
}

}  // namespace soty::link

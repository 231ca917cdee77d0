#include "soty/link/odometry.hpp"

#include <cmath>

namespace soty::link {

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
  const double left =
      (travel - 0.5 * wheel_turn * cal_.wheel_track) * (1.0 + cal_.encoder_mismatch);
  const double right = travel + 0.5 * wheel_turn * cal_.wheel_track;
  const double counted_turn = (right - left) / cal_.wheel_track;
  const double bmid = believed_.heading + 0.5 * counted_turn;
  believed_.position += Vec2{std::cos(bmid), std::sin(bmid)} * (0.5 * (left + right));
  believed_.heading = WrapAngle(believed_.heading + counted_turn);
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

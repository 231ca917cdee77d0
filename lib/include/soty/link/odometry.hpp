#pragma once
// The host's estimate of a robot's dead reckoning, and destinations sent in the robot's own
// frame (docs/rules-and-robots.md, "Robot firmware"; research/README.md section 11).
//
// A firmware that steers by its wheel encoders (sim::WorldDef::encoder_pose) drifts from the
// pose it was placed at: with wheel slip its encoders count more turn than the body makes,
// and a mismatched encoder adds a turn of its own. The 3-byte command carries only a
// destination, so the robot drives to where its own (wrong) pose says the destination is.
// The host sees the robot's true pose in every camera frame and knows its own robots'
// calibration (the slip and the mismatch a team measures by turning its robot on the spot
// in front of the camera), so it can replay the encoders over the motion it sees and keep
// the robot's believed pose; a destination is then sent shifted by the rigid transform that
// takes the true pose to the believed one, and the robot ends where the host meant.
#include "soty/geometry/vec2.hpp"
#include "soty/link/command.hpp"

namespace soty::link {

/// A robot's encoders as its host has calibrated them (sim::WorldDef's fields of the same
/// names, with the sign of the robot's own encoder mismatch).
struct EncoderCalibration {
  double wheel_track = 0.065;     ///< metres between the wheels
  double turn_efficiency = 1.0;   ///< dimensionless: the body's turn over the wheels' ideal turn
  double encoder_mismatch = 0.0;  ///< dimensionless: the left encoder reads this fraction long
};

/// The one dead-reckoning rule (the firmware's in sim::World, the host's replay in
/// OdometryTracker): `pose` (metres, radians) moved by wheels running `left` and `right` (m/s)
/// for `dt` seconds as the encoders count them, the left one reading `left_mismatch`
/// (dimensionless) long, `wheel_track` metres apart; one arc along the mid heading.
Pose DeadReckon(const Pose& pose, double left, double right, double dt, double wheel_track,
                double left_mismatch);

class OdometryTracker {
 public:
  explicit OdometryTracker(const EncoderCalibration& calibration);
  /// The robot was placed (its firmware's pose is its true pose again) at `time` seconds:
  /// the next frame taken at or after it starts the estimate again; until then (and before
  /// the first frame) Shift leaves destinations alone.
  void Reset(double time);
  /// A camera frame taken at `time` seconds saw the robot at `seen` (metres, radians):
  /// replays the encoders over the motion since the last frame. Frames taken before the
  /// last Reset (still showing the robot before it was placed) are ignored.
  void Observe(double time, const Pose& seen);
  /// True once a frame since the last Reset has been observed.
  bool tracking() const { return tracking_; }
  /// The pose the robot believes it has at the last observed frame (metres, radians).
  const Pose& believed() const { return believed_; }
  /// The true pose the last observed frame saw (metres, radians).
  const Pose& seen() const { return seen_; }
  /// `field_point` (metres, field frame) in the robot's believed frame: the point the robot
  /// must be sent to so that it drives to `field_point`.
  Vec2 ToBelieved(Vec2 field_point) const;
  /// The command with its destination in the robot's believed frame (ToBelieved).
  RobotCommand Shift(const RobotCommand& command) const;

 private:
  EncoderCalibration cal_;
  double reset_time_ = 0.0;
  bool tracking_ = false;
  Pose seen_;
  Pose believed_;
};

}  // namespace soty::link

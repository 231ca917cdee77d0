#include "soty/agent/params.hpp"

#include <cmath>
#include <numbers>

namespace soty::agent {
namespace {

bool Fail(std::string* why, const std::string& message) {
  if (why) *why = message;
  return false;
}
bool Level(int v) { return v >= 0 && v <= 7; }
bool Positive(double v) { return v > 0.0 && std::isfinite(v); }
bool NonNegative(double v) { return v >= 0.0 && std::isfinite(v); }

}  // namespace

bool ActionParams::IsValid(std::string* why) const {
  if (!NonNegative(shoot_post_margin)) return Fail(why, "shoot_post_margin must be >= 0 m");
  if (!(std::isfinite(shoot_keep_margin) && shoot_keep_margin <= shoot_post_margin))
    return Fail(why, "shoot_keep_margin must be finite and <= shoot_post_margin");
  if (!Positive(shoot_max_distance)) return Fail(why, "shoot_max_distance must be > 0 m");
  if (!NonNegative(shoot_overshoot)) return Fail(why, "shoot_overshoot must be >= 0 m");
  if (!(intercept_speed_fraction > 0.0 && intercept_speed_fraction <= 1.0))
    return Fail(why, "intercept_speed_fraction must lie in (0, 1]");
  if (!Positive(intercept_max_time)) return Fail(why, "intercept_max_time must be > 0 s");
  if (!(intercept_cone >= 0.0 && intercept_cone <= std::numbers::pi))
    return Fail(why, "intercept_cone must lie in [0, pi] rad");
  if (!NonNegative(intercept_end_clearance))
    return Fail(why, "intercept_end_clearance must be >= 0 m");
  if (!NonNegative(intercept_cone_keep)) return Fail(why, "intercept_cone_keep must be >= 0");
  if (!NonNegative(intercept_through)) return Fail(why, "intercept_through must be >= 0 m");
  if (!Positive(behind_distance)) return Fail(why, "behind_distance must be > 0 m");
  if (!Positive(detour_clearance)) return Fail(why, "detour_clearance must be > 0 m");
  if (!Positive(push_lateral_tolerance) || !NonNegative(push_along_tolerance))
    return Fail(why, "push_lateral_tolerance must be > 0 m and push_along_tolerance >= 0 m");
  if (!NonNegative(push_arrive_distance))
    return Fail(why, "push_arrive_distance must be >= 0 m");
  if (!NonNegative(lead_max_time)) return Fail(why, "lead_max_time must be >= 0 s");
  if (!Positive(sweep_through)) return Fail(why, "sweep_through must be > 0 m");
  if (!Positive(dribble_through)) return Fail(why, "dribble_through must be > 0 m");
  {
    std::string sub;
    if (!block_point.IsValid(&sub)) return Fail(why, "block_point: " + sub);
  }
  if (!NonNegative(block_engage_distance))
    return Fail(why, "block_engage_distance must be >= 0 m");
  if (!NonNegative(intercept_near)) return Fail(why, "intercept_near must be >= 0 m");
  if (!NonNegative(face_corridor) || !NonNegative(straight_push_range))
    return Fail(why, "face_corridor and straight_push_range must be >= 0 m");
  if (!(straight_push_cone >= 0.0 && straight_push_cone <= std::numbers::pi))
    return Fail(why, "straight_push_cone must lie in [0, pi] rad");
  if (!Positive(arrive_distance)) return Fail(why, "arrive_distance must be > 0 m");
  if (!NonNegative(wall_margin)) return Fail(why, "wall_margin must be >= 0 m");
  if (!Level(shoot_level) || !Level(intercept_level) || !Level(position_level) ||
      !Level(sweep_level) || !Level(block_level))
    return Fail(why, "velocity levels must lie in 0..7");
  return true;
}

bool SupervisorParams::IsValid(std::string* why) const {
  if (!Positive(stuck_time)) return Fail(why, "stuck_time must be > 0 s");
  if (!Positive(stuck_distance)) return Fail(why, "stuck_distance must be > 0 m");
  if (!(stuck_speed_fraction >= 0.0 && stuck_speed_fraction < 1.0))
    return Fail(why, "stuck_speed_fraction must lie in [0, 1)");
  if (!(backoff_angle >= 0.0 && backoff_angle < 0.5 * std::numbers::pi))
    return Fail(why, "backoff_angle must lie in [0, pi/2) rad");
  if (!Positive(stuck_angle)) return Fail(why, "stuck_angle must be > 0 rad");
  if (!NonNegative(stuck_min_distance)) return Fail(why, "stuck_min_distance must be >= 0 m");
  if (!Positive(backoff_time)) return Fail(why, "backoff_time must be > 0 s");
  if (!Positive(backoff_distance)) return Fail(why, "backoff_distance must be > 0 m");
  if (!(backoff_level >= 1 && backoff_level <= 7))
    return Fail(why, "backoff_level must lie in 1..7");
  if (!NonNegative(defend_distance)) return Fail(why, "defend_distance must be >= 0 m");
  if (!Positive(teleport_distance)) return Fail(why, "teleport_distance must be > 0 m");
  return true;
}

bool InterventionParams::IsValid(std::string* why) const {
  if (!(hysteresis >= 0.0 && hysteresis < 1.0)) return Fail(why, "hysteresis must lie in [0, 1)");
  std::string sub;
  if (!readiness.IsValid(&sub)) return Fail(why, "readiness: " + sub);
  if (!situation.IsValid(&sub)) return Fail(why, "situation: " + sub);
  return true;
}

void ActionParams::Hash(Hasher& h) const {
  static_assert(sizeof(ActionParams) == 272, "ActionParams changed: hash the new field here");
  h.F64(shoot_post_margin).F64(shoot_keep_margin).F64(shoot_max_distance).F64(shoot_overshoot);
  h.I64(shoot_level);
  h.F64(intercept_speed_fraction).F64(intercept_max_time).F64(intercept_cone).F64(intercept_near);
  h.F64(intercept_end_clearance).F64(intercept_cone_keep).F64(intercept_through);
  h.I64(intercept_level);
  h.F64(behind_distance).F64(detour_clearance).F64(lead_max_time).F64(push_lateral_tolerance);
  h.F64(push_along_tolerance).F64(push_arrive_distance).F64(dribble_through).I64(position_level);
  h.F64(sweep_through).I64(sweep_level);
  block_point.Hash(h);
  h.F64(block_engage_distance).I64(block_level);
  h.F64(face_corridor).F64(straight_push_range).F64(straight_push_cone);
  h.F64(arrive_distance).F64(wall_margin);
  h.Bool(allow_backwards).Bool(avoid_obstacles).Bool(exit_on_switch);
}

void SupervisorParams::Hash(Hasher& h) const {
  static_assert(sizeof(SupervisorParams) == 88, "SupervisorParams changed: hash the new field here");
  h.F64(stuck_time).F64(stuck_distance).F64(stuck_speed_fraction).F64(stuck_angle);
  h.F64(stuck_min_distance).F64(backoff_time).F64(backoff_distance).I64(backoff_level);
  h.F64(backoff_angle).F64(defend_distance).F64(teleport_distance);
}

void InterventionParams::Hash(Hasher& h) const {
  static_assert(sizeof(InterventionParams) == 88, "InterventionParams changed: hash the new field here");
  h.F64(hysteresis);
  readiness.Hash(h);
  situation.Hash(h);
}

}  // namespace soty::agent

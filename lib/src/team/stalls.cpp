#include "soty/team/stalls.hpp"

#include <cmath>

#include "soty/core/check.hpp"

namespace soty::team {

bool StallParams::IsValid(std::string* why) const {
  if (!std::isfinite(idle_speed) || idle_speed < 0.0 || !std::isfinite(min_seconds) ||
      min_seconds <= 0.0 || !std::isfinite(velocity_window) || velocity_window <= 0.0) {
    if (why) *why = "stall parameters: idle_speed >= 0, min_seconds > 0, velocity_window > 0";
    return false;
  }
  return true;
}

StallCounter::StallCounter(StallParams params) : params_(params) {
  std::string why;
  SOTY_CHECK(params_.IsValid(&why), why);
}

void StallCounter::Push(double time, PlayState state, const std::vector<Pose>& robots) {
  if (tracks_.size() != robots.size()) {
    tracks_.assign(robots.size(), VelocityTracker(params_.velocity_window));
  }
  auto end_stretch = [&] {
    stalled_ += open_;
    open_ = 0.0;
    idle_since_ = -1.0;
    counted_ = false;
  };
  if (state != PlayState::kPlay || robots.empty()) {
    for (VelocityTracker& t : tracks_) t.Reset();
    end_stretch();
    return;
  }
  bool idle = true;
  bool warm = true;  // every track has a velocity (two samples)
  for (std::size_t k = 0; k < robots.size(); ++k) {
    tracks_[k].Push(time, robots[k].position);
    warm = warm && tracks_[k].size() >= 2;
    idle = idle && tracks_[k].Velocity().Norm() < params_.idle_speed;
  }
  if (!warm || !idle) {
    end_stretch();
    return;
  }
  if (idle_since_ < 0.0) idle_since_ = time;
  const double length = time - idle_since_;
  if (length > params_.min_seconds) {
    if (!counted_) ++stalls_;
    counted_ = true;
    open_ = length;
  }
}

double StallCounter::stalled_seconds() const { return stalled_ + open_; }

}  // namespace soty::team

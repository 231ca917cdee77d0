#include "host/vision_clock.hpp"

#include <algorithm>

namespace soty::host {

std::optional<double> VisionClock::FromStep(std::uint32_t step, double now) {
  if (!started_) {
    started_ = true;
    base_step_ = last_step_ = step;
    base_time_ = last_time_ = 0;
    last_now_ = now;
    return 0.0;
  }
  double t = 0;
  if (step > last_step_) {
    t = base_time_ + static_cast<double>(step - base_step_) * 1e-3;
  } else if (step == last_step_ && step != 0) {
    return std::nullopt;  // a duplicate (or a truncated copy that still parsed)
  } else if (step != 0 && last_step_ - step < 1000) {
    return std::nullopt;  // reordered: an older frame arriving late
  } else {
    // The sender restarted (its step went back by more than a second) or does not count
    // steps: continue on the receive clock, at least a millisecond on.
    base_step_ = step;
    base_time_ = last_time_ + std::max(now - last_now_, 1e-3);
    t = base_time_;
  }
  last_step_ = step;
  last_time_ = t;
  last_now_ = now;
  return t;
}

bool VisionClock::FromTime(double time, double now) {
  if (started_ && !(time > last_time_)) return false;
  started_ = true;
  last_time_ = time;
  last_now_ = now;
  return true;
}

}  // namespace soty::host

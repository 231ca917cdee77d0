#include "soty/team/stalls.hpp"

#include <cmath>

#include "soty/core/check.hpp"

namespace soty::team {

bool StallParams::IsValid(std::string* why) const {
  if (!std::isfinite(progress_radius) || progress_radius <= 0.0 || !std::isfinite(min_seconds) ||
      min_seconds <= 0.0) {
    if (why) *why = "stall parameters: progress_radius > 0, min_seconds > 0";
    return false;
  }
  return true;
}

StallCounter::StallCounter(StallParams params) : params_(params) {
  std::string why;
  SOTY_CHECK(params_.IsValid(&why), why);
}

void StallCounter::Push(double time, PlayState state, const std::vector<Pose>& robots) {
  auto end_stretch = [&] {
    stalled_ += open_;
    open_ = 0.0;
    since_ = -1.0;
    counted_ = false;
  };
  auto begin_stretch = [&] {
    anchor_.clear();
    for (const Pose& p : robots) anchor_.push_back(p.position);
    since_ = time;
  };
  if (state != PlayState::kPlay || robots.empty()) {
    end_stretch();
    return;
  }
  if (since_ < 0.0 || anchor_.size() != robots.size()) {
    begin_stretch();
    return;
  }
  for (std::size_t k = 0; k < robots.size(); ++k) {
    if (Distance(robots[k].position, anchor_[k]) > params_.progress_radius) {
      // Some robot made progress: a new stretch begins here.
      end_stretch();
      begin_stretch();
      return;
    }
  }
  const double length = time - since_;
  if (length > params_.min_seconds) {
    if (!counted_) ++stalls_;
    counted_ = true;
    open_ = length;
  }
}

double StallCounter::stalled_seconds() const { return stalled_ + open_; }

}  // namespace soty::team

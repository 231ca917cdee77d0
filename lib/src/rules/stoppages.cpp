#include "soty/rules/stoppages.hpp"

#include <algorithm>
#include <cmath>

namespace soty::rules {

bool StoppageParams::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

std::vector<bool> PlayableFrames(const io::GameLog& log, const StoppageParams& params) {
  // Frame times are sums of a float period: a frame exactly restart_seconds after the event
  // must count as played whatever the rounding.
  constexpr double kTimeEps = 1e-9;
  const std::int64_t n = log.num_frames();
  std::vector<bool> playable(static_cast<std::size_t>(n), true);
  std::vector<io::Event> events = log.events;
  std::stable_sort(events.begin(), events.end(),
                   [](const io::Event& a, const io::Event& b) { return a.frame < b.frame; });
  auto clamp = [n](std::int64_t f) { return std::clamp<std::int64_t>(f, 0, n); };
  auto blank = [&](std::int64_t from, std::int64_t to) {  // [from, to)
    for (std::int64_t f = clamp(from); f < clamp(to); ++f)
      playable[static_cast<std::size_t>(f)] = false;
  };
  for (std::size_t e = 0; e < events.size(); ++e) {
    const io::Event& ev = events[e];
    switch (ev.kind) {
      case EventKind::kGoal: {
        std::int64_t until = n;
        for (std::size_t k = e + 1; k < events.size(); ++k) {
          if (events[k].kind == EventKind::kKickoff) {
            until = events[k].frame;
            break;
          }
        }
        blank(ev.frame, until);
        break;
      }
      case EventKind::kKickoff:
      case EventKind::kFreeBall:
      case EventKind::kPenaltyKick:
      case EventKind::kFreeKick:
      case EventKind::kGoalKick: {
        const std::int64_t start = clamp(ev.frame);
        if (start >= n) break;
        const double t0 = log.time[static_cast<std::size_t>(start)];
        std::int64_t f = start;
        while (f < n &&
               log.time[static_cast<std::size_t>(f)] - t0 < params.restart_seconds - kTimeEps)
          ++f;
        blank(start, f);
        break;
      }
      case EventKind::kEnd:
        blank(ev.frame, n);
        break;
    }
  }
  for (std::int64_t f = 0; f < n; ++f)
    if (!log.FrameObserved(f)) playable[static_cast<std::size_t>(f)] = false;
  return playable;
}

std::vector<bool> ObservedFrames(const io::GameLog& log) {
  std::vector<bool> seen(static_cast<std::size_t>(log.num_frames()));
  for (std::int64_t f = 0; f < log.num_frames(); ++f)
    seen[static_cast<std::size_t>(f)] = log.FrameObserved(f);
  return seen;
}

std::vector<std::size_t> PlacementStarts(const io::GameLog& log) {
  const auto n = static_cast<std::int64_t>(log.num_frames());
  std::vector<std::size_t> starts{0};
  for (const io::Event& e : log.events)
    if (IsPlacement(e.kind) && e.frame > 0 &&
        e.frame < n)
      starts.push_back(static_cast<std::size_t>(e.frame));
  for (std::int64_t f = 1; f < n; ++f)
    if (log.FrameObserved(f) && !log.FrameObserved(f - 1)) starts.push_back(static_cast<std::size_t>(f));
  std::sort(starts.begin(), starts.end());
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  return starts;
}

}  // namespace soty::rules

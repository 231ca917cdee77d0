// ServePacer and LockstepGate: the pace of soty-play serve.
#include "soty/serve/clock.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <thread>

namespace soty::serve {

bool PaceOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(speed == 0 || (speed >= 0.01 && speed <= 10000)))
    return fail("`speed` must be max or in [0.01, 10000] (game seconds per wall second)");
  if (speed == 0 && !lockstep)
    return fail("`speed` max needs `lockstep`: without it nothing paces the frames");
  if (lockstep && !clients[0] && !clients[1])
    return fail("`clients`: lockstep needs at least one client (blue, yellow)");
  if (!(timeout >= 0.001 && timeout <= 60))
    return fail("`lockstep_timeout` must be in [0.001, 60] s");
  if (!(repeat >= 0.001 && repeat <= 10))
    return fail("lockstep: the first frame's repeat period must be in [0.001, 10] s");
  return true;
}

ServePacer::ServePacer(double frame_period, double speed) {
  if (speed > 0)
    period_ = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(frame_period / speed));
}

void ServePacer::WaitForNextFrame() {
  const Clock::time_point now = Clock::now();
  if (!started_) {
    started_ = true;
    first_ = next_ = now;
  }
  if (period_ == Clock::duration::zero()) return;
  next_ += period_;
  // Far behind (machine busy, a client slow): start again from now rather than burst.
  if (now - next_ > std::max(5 * period_, Clock::duration(std::chrono::milliseconds(100))))
    next_ = now;
  std::this_thread::sleep_until(next_);
}

double ServePacer::seconds() const {
  return started_ ? std::chrono::duration<double>(Clock::now() - first_).count() : 0.0;
}

LockstepGate::LockstepGate(const PaceOptions& o)
    : enabled_(o.lockstep),
      expected_(o.clients),
      timeout_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.timeout))),
      repeat_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(o.repeat))) {}

void LockstepGate::FrameSent(Clock::time_point now) {
  answered_ = {false, false};
  deadline_ = now + timeout_;
  if (!sent_) {
    sent_ = true;
    first_ = last_copy_ = now;
  }
}

void LockstepGate::Answered(int team, Clock::time_point now) {
  if ((team != 0 && team != 1) || !sent_) return;
  answered_[team] = true;
  if (!started_ && (answered_[0] || !expected_[0]) && (answered_[1] || !expected_[1])) {
    started_ = true;
    settled_ = now + repeat_;
  }
}

bool LockstepGate::waiting(Clock::time_point now) const {
  if (!enabled_ || !sent_) return false;
  if (!started_ || now < settled_) return true;
  for (int t = 0; t < 2; ++t)
    if (expected_[t] && !answered_[t]) return true;
  return false;
}

std::chrono::microseconds LockstepGate::Remaining(Clock::time_point now,
                                                  std::chrono::microseconds cap) const {
  using std::chrono::microseconds;
  if (!waiting(now)) return microseconds(0);
  const auto until = [&](Clock::time_point t) {
    return now >= t ? microseconds(0) : std::min(cap, std::chrono::ceil<microseconds>(t - now));
  };
  if (!started_) return until(last_copy_ + repeat_);
  if (now < settled_) return until(settled_);
  return until(deadline_);
}

bool LockstepGate::RepeatDue(Clock::time_point now) const {
  return enabled_ && sent_ && !started_ && now >= last_copy_ + repeat_;
}

void LockstepGate::Repeated(Clock::time_point now) {
  last_copy_ = now;
  ++repeats_;
}

bool LockstepGate::TimedOut(Clock::time_point now) {
  if (!waiting(now) || !started_ || now < settled_ || now < deadline_) return false;
  ++timeouts_;
  answered_ = expected_;  // advance without them
  return true;
}

double LockstepGate::startup_seconds() const {
  if (!enabled_ || !started_) return 0.0;
  return std::chrono::duration<double>(settled_ - first_).count();
}

std::optional<double> ParseSpeed(const std::string& text, std::string* why) {
  if (text == "max") return 0.0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v) || v <= 0) {
    if (why) *why = "`speed`: '" + text + "' is not max or a positive number";
    return std::nullopt;
  }
  return v;
}

std::optional<std::array<bool, 2>> ParseClients(const std::string& text, std::string* why) {
  std::array<bool, 2> c{false, false};
  std::stringstream in(text);
  std::string item;
  int n = 0;
  while (std::getline(in, item, ',')) {
    ++n;
    const int t = item == "blue" ? 0 : item == "yellow" ? 1 : -1;
    if (t < 0 || c[t]) {
      if (why) *why = "`clients`: '" + text + "' is not blue, yellow or blue,yellow";
      return std::nullopt;
    }
    c[t] = true;
  }
  if (n == 0) {
    if (why) *why = "`clients`: give blue, yellow or blue,yellow";
    return std::nullopt;
  }
  return c;
}

}  // namespace soty::serve

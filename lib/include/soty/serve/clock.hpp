#pragma once
// The pace of `soty-play serve` (docs/serve.md): how fast its frames advance against the wall
// clock (`--speed X`, or `--speed max`), and the lockstep gate (`--lockstep --clients
// blue,yellow`): the world advances one frame only when every expected client has sent its
// command for the last frame sent, or after a timeout, which is counted.
//
// Both are small classes without sockets: RunServe asks the pacer when the next frame is due
// and asks the gate how long it may still wait for a team's packet.
#include <array>
#include <chrono>
#include <optional>
#include <string>

namespace soty::serve {

/// How serve paces its frames.
struct PaceOptions {
  /// Game seconds per wall second: 1 = real time, 10 = ten times faster. 0 = "max": no wall
  /// pacing at all, frames go as fast as the clients keep up (needs lockstep).
  double speed = 1.0;
  /// Advance one frame only when every expected client answered the last one.
  bool lockstep = false;
  /// The clients lockstep waits for: [0] blue, [1] yellow (`--clients blue,yellow`).
  std::array<bool, 2> clients{true, true};
  /// Seconds of wall time lockstep waits for a client's command before the frame advances
  /// without it (counted as a timeout). Before the first frame serve waits without limit for
  /// a first packet of every expected client (they say they are up).
  double timeout = 1.0;
  bool IsValid(std::string* why) const;
};

/// Wall pacing: the next frame is due one frame period / speed after the last one, counted
/// from the first frame sent. A pacer far behind (the machine busy, or lockstep waiting for a
/// client) does not burst to catch up.
class ServePacer {
 public:
  using Clock = std::chrono::steady_clock;
  /// frame_period: seconds of game time per frame; speed as PaceOptions::speed.
  ServePacer(double frame_period, double speed);
  /// Called right after each frame went out: sleeps until the next is due (returns at once
  /// at speed max). The first call starts the clock.
  void WaitForNextFrame();
  /// The wall period between frames; zero at speed max.
  Clock::duration period() const { return period_; }
  /// Wall seconds since the first frame went out (0 before it).
  double seconds() const;

 private:
  Clock::duration period_{};
  bool started_ = false;
  Clock::time_point first_;
  Clock::time_point next_;
};

/// Which expected clients have answered the frame last sent. Team index 0 is blue, 1 yellow.
class LockstepGate {
 public:
  using Clock = std::chrono::steady_clock;
  /// Disabled (never waits) unless options.lockstep.
  explicit LockstepGate(const PaceOptions& options);
  /// The frame was sent at `now`: wait for every expected client again, until now + timeout.
  void FrameSent(Clock::time_point now);
  /// A packet with commands for `team` (0 blue, 1 yellow) arrived.
  void Answered(int team);
  /// True while an expected client has not answered the frame last sent (or, before the
  /// first frame, has sent nothing yet).
  bool waiting() const;
  /// How long RunServe may still wait for packets: zero when not waiting; at most `cap`
  /// (so that the caller checks its stop flag); before the first frame, always `cap`.
  std::chrono::microseconds Remaining(Clock::time_point now, std::chrono::microseconds cap) const;
  /// Called when Remaining() reached zero while waiting(): the frame advances without the
  /// missing clients. Returns true (and counts a timeout) when that happened now.
  bool TimedOut(Clock::time_point now);
  long long timeouts() const { return timeouts_; }  ///< frames advanced without a client
  bool started() const { return started_; }  ///< the first packet of every client is in

 private:
  bool enabled_ = false;
  std::array<bool, 2> expected_{};
  std::array<bool, 2> answered_{};
  bool started_ = false;
  Clock::duration timeout_{};
  Clock::time_point deadline_{};
  long long timeouts_ = 0;
};

/// "max" or a positive number of game seconds per wall second; nullopt (with *why) otherwise.
/// "max" gives 0.
std::optional<double> ParseSpeed(const std::string& text, std::string* why);
/// "blue", "yellow", "blue,yellow" (either order); nullopt (with *why) otherwise.
std::optional<std::array<bool, 2>> ParseClients(const std::string& text, std::string* why);

}  // namespace soty::serve

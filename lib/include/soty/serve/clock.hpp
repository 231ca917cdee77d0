#pragma once
// The pace of `soty-play serve` (docs/serve.md): how fast its frames advance against the wall
// clock (`--speed X`, or `--speed max`), and the lockstep gate (`--lockstep --clients
// blue,yellow`): the world advances one frame only when every expected client has sent its
// command for the last frame sent, or after a timeout, which is counted. Clients may start in
// any order and wait for vision before they send anything: until every expected client has
// answered the first frame, serve sends that frame again every PaceOptions::repeat seconds
// without advancing.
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
  /// without it (counted as a timeout). The first frame waits without limit: it goes out
  /// again every `repeat` seconds until every expected client has answered it.
  double timeout = 1.0;
  /// Seconds of wall time between the copies of the first frame while lockstep waits for
  /// its clients, and the settling time after the last of them answered (the answers to the
  /// last copy are taken before the world advances). The same copy's answers must come within
  /// it for a game to repeat exactly.
  double repeat = 0.05;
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
///
/// The start: the first frame goes out at once (clients wait for vision before they send
/// anything). Until every expected client has answered it, RepeatDue() says when to send it
/// again (every PaceOptions::repeat), without limit and without a timeout; an answer to any
/// copy counts, and a client that answers every copy it gets sends the same command each
/// time, since the copies are the same frame. When the last client answered, the gate waits
/// one more repeat period ("settling") for the answers to the last copy still on their way,
/// so that none of them is taken for an answer to the second frame. Then it is started:
/// each frame waits for every expected client until `timeout`.
class LockstepGate {
 public:
  using Clock = std::chrono::steady_clock;
  /// Disabled (never waits) unless options.lockstep.
  explicit LockstepGate(const PaceOptions& options);
  /// A new frame (not a copy) was sent at `now`: wait for every expected client again, until
  /// now + timeout (after the start).
  void FrameSent(Clock::time_point now);
  /// A packet with commands for `team` (0 blue, 1 yellow) arrived at `now`. Packets before
  /// the first frame count for nothing.
  void Answered(int team, Clock::time_point now);
  /// True while the next frame must wait: before the first frame, never; then while an
  /// expected client has not answered the frame last sent, or while the start settles.
  bool waiting(Clock::time_point now) const;
  /// How long RunServe may still wait for packets: zero when not waiting; at most `cap`
  /// (so that the caller checks its stop flag); before the start, until the next copy is due.
  std::chrono::microseconds Remaining(Clock::time_point now, std::chrono::microseconds cap) const;
  /// Before the start: true when the first frame is due to go out again.
  bool RepeatDue(Clock::time_point now) const;
  /// The first frame went out again at `now`.
  void Repeated(Clock::time_point now);
  /// Called when Remaining() reached zero while waiting(): the frame advances without the
  /// missing clients. Returns true (and counts a timeout) when that happened now. Never
  /// before the start.
  bool TimedOut(Clock::time_point now);
  long long timeouts() const { return timeouts_; }  ///< frames advanced without a client
  long long repeats() const { return repeats_; }    ///< copies of the first frame sent again
  /// Every expected client answered the first frame (the start may still be settling).
  bool started() const { return started_; }
  /// Wall seconds from the first frame to the end of the start's settling (0 before it, and
  /// without lockstep).
  double startup_seconds() const;

 private:
  bool enabled_ = false;
  std::array<bool, 2> expected_{};
  std::array<bool, 2> answered_{};
  bool sent_ = false;     // the first frame went out
  bool started_ = false;  // every expected client answered the first frame
  Clock::duration timeout_{};
  Clock::duration repeat_{};
  Clock::time_point first_{};      // the first frame went out
  Clock::time_point last_copy_{};  // the first frame (or its last copy) went out
  Clock::time_point settled_{};    // the start settles until then
  Clock::time_point deadline_{};
  long long timeouts_ = 0;
  long long repeats_ = 0;
};

/// "max" or a positive number of game seconds per wall second; nullopt (with *why) otherwise.
/// "max" gives 0.
std::optional<double> ParseSpeed(const std::string& text, std::string* why);
/// "blue", "yellow", "blue,yellow" (either order); nullopt (with *why) otherwise.
std::optional<std::array<bool, 2>> ParseClients(const std::string& text, std::string* why);

}  // namespace soty::serve

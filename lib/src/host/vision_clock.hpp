#pragma once
// Private to lib host: the host's clock, read off the vision (one of HostCore's parts).
#include <cstdint>
#include <optional>

namespace soty::host {

/// Time from the frames themselves: FIRASim's step counter (simulated milliseconds), or the
/// receive clock when the sender restarted or counts no steps; a camera's own frame times.
class VisionClock {
 public:
  /// The time (seconds from the first frame) of a datagram with step `step` received at `now`
  /// (seconds, the host's clock). nullopt for a step that is not after the last one (a
  /// duplicate, or an older frame arriving late).
  std::optional<double> FromStep(std::uint32_t step, double now);
  /// A frame whose source gives its time (seconds): false when it is not after the last one.
  bool FromTime(double time, double now);
  bool started() const { return started_; }   ///< a frame has been timed
  double last() const { return last_time_; }  ///< seconds, the last frame's time

 private:
  bool started_ = false;
  std::uint32_t base_step_ = 0, last_step_ = 0;
  double base_time_ = 0, last_time_ = 0, last_now_ = 0;
};

}  // namespace soty::host

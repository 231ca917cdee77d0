#pragma once
// The host's sensing pipeline (docs/simulator.md, "Sensing"): WorldDef::sensing (SensingDef)
// played out frame by frame: which simulation frames the camera takes, which are lost, and
// which one the host has now.
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

#include "soty/core/random.hpp"
#include "soty/sim/world.hpp"

namespace soty::sim {

/// One simulation frame as the camera and the host saw it.
struct SensedFrame {
  /// What the camera measured in this simulation frame (truth plus noise): the game log's row.
  /// Measured in every frame, so that the noise does not depend on the camera's rate.
  const Snapshot* camera = nullptr;
  /// True when a camera frame was taken in this simulation frame (every frame at
  /// camera_period 0) and not lost: it reaches the host, vision_latency later.
  bool taken = true;
  /// False when this frame's camera frame was lost (SensingDef::frame_drop): the log's
  /// observed flags. Frames between camera frames (a camera slower than the simulation) stay
  /// observed in the log: their rows are what the camera measured (docs/simulator.md).
  bool observed = true;
  /// What the host has now: the latest camera frame delivered (time = when it was taken).
  const Snapshot* host = nullptr;
  double age = 0.0;  ///< seconds: how old `host` is now (latency plus the time it was held)
  /// True when `host` is new in this simulation frame: a camera frame reached the host now
  /// (and in the first frame of a game). SensingDef::control_on_frames decides only then.
  bool delivered = false;
};

/// The sensing pipeline of one game: call Sense once per simulation frame, in order, before
/// the host decides. Deterministic for the world's seed (the drops use their own stream, so
/// the camera noise is the same with and without drops).
class Camera {
 public:
  /// `frame_period`: the simulation's (WorldDef::frame_period); `seed` seeds the drops.
  Camera(const SensingDef& def, double frame_period, std::uint64_t seed);
  /// Measures the world (World::Observe) and returns this frame's view. The pointers stay
  /// valid until the next call.
  SensedFrame Sense(World& world);
  int latency_frames() const { return latency_frames_; }  ///< vision_latency in frames

 private:
  bool CameraFrameAt(std::int64_t frame) const;

  SensingDef def_;
  double frame_period_;
  int latency_frames_;
  Rng rng_;
  std::int64_t frame_ = 0;
  Snapshot camera_;
  std::deque<std::pair<std::int64_t, Snapshot>> in_flight_;  // (frame taken, what it saw)
  Snapshot host_;
  std::int64_t host_frame_ = -1;  // frame the host's view was taken in; -1: none yet
};

}  // namespace soty::sim

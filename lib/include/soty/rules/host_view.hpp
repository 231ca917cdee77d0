#pragma once
// What the host acts on under vision latency (docs/simulator.md "Sensing", docs/asm.md
// "Prediction"): the camera frame taken vision_latency ago, with the agent's forward prediction
// moving ball and robots along their velocities by the frame's age plus the link's delay. The
// one place of the prediction rule: agent::Agent predicts with PredictScene, and `soty-train
// dataset --vision-latency S [--predict]` computes each training row from the scene the agent
// would have acted on in that frame (HostSceneFrame, PredictScene), so that a model is trained
// on the variables it plays with and on the label of what happened in that frame (research/README.md).
#include <cstdint>
#include <string>

#include "soty/core/options.hpp"
#include "soty/features/situation.hpp"
#include "soty/geometry/field.hpp"

namespace soty::rules {

/// Ball and robots moved along their velocity estimates by `horizon` seconds (> 0; otherwise
/// the scene as it is), kept inside the playable area: the ball by `ball_radius`, the robots by
/// half of `robot_size` (metres). Headings are not extrapolated.
Scene PredictScene(const FieldGeometry& field, const Scene& scene, double horizon,
                   double ball_radius, double robot_size);

/// How a log's frames were seen by the agent whose training rows are built from it (a log
/// holds the camera's on-time measurements and does not record its host's latency).
struct HostView {
  /// Seconds a camera frame is old when the host acts on it (WorldDef's
  /// sensing.vision_latency); the host's view in frame f is the frame vision_latency /
  /// frame_period frames before (rounded, as sim::Camera), or the first frame.
  double vision_latency = 0.0;
  /// The agent predicts forward (agent::AgentConfig::predict) by the frame's age plus
  /// link_latency.
  bool predict = false;
  double link_latency = 0.0;     ///< seconds the link takes to deliver a command (predict only)
  double ball_radius = 0.02135;  ///< metres, the default ball's (a log does not record it)
  double robot_size = 0.075;     ///< metres, the default robot's side
  /// True when the agent acts on the on-time frame as it is (the rows are the log's frames).
  bool IsOnTime() const { return vision_latency == 0.0 && !predict; }
  /// Latencies finite in [0, 1] s, sizes finite and > 0.
  bool IsValid(std::string* why) const;
};

/// The frame of a log whose camera frame the host has in frame `frame` (frame_period seconds
/// apart, camera at the simulation's rate, no frames lost): frame - round(vision_latency /
/// frame_period), at least 0.
std::int64_t HostSceneFrame(const HostView& view, std::int64_t frame, double frame_period);

}  // namespace soty::rules

namespace soty {

template <>
struct opt::Table<rules::HostView> {
  using S = rules::HostView;
  static constexpr std::array kEntries = {
      opt::Real(&S::vision_latency, "vision_latency", "s", opt::Closed(0, 1),
                "Seconds the agent's camera frames were late"),
      opt::Bool(&S::predict, "predict", "The agent predicted forward"),
      opt::Real(&S::link_latency, "link_latency", "s", opt::Closed(0, 1),
                "Seconds the link took to deliver a command (with predict)"),
      opt::Real(&S::ball_radius, "ball_radius", "m", opt::OpenLo(0, 1), "The ball's radius"),
      opt::Real(&S::robot_size, "robot_size", "m", opt::OpenLo(0, 1), "The robot's side"),
  };
};
static_assert(opt::Covers<rules::HostView>());

}  // namespace soty

#include "soty/rules/host_view.hpp"

#include <algorithm>
#include <cmath>

namespace soty::rules {

Scene PredictScene(const FieldGeometry& field, const Scene& scene, double horizon,
                   double ball_radius, double robot_size) {
  Scene s = scene;
  if (!(horizon > 0)) return s;
  s.ball = ClipToPlayable(field, s.ball + s.ball_velocity * horizon, ball_radius);
  const double r = 0.5 * robot_size;
  s.home.position = ClipToPlayable(field, s.home.position + s.home_velocity * horizon, r);
  if (s.has_opponent)
    s.opponent.position =
        ClipToPlayable(field, s.opponent.position + s.opponent_velocity * horizon, r);
  return s;
}

bool HostView::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(vision_latency) && vision_latency >= 0.0 && vision_latency <= 1.0))
    return fail("--vision-latency must be in [0, 1] s");
  if (!(std::isfinite(link_latency) && link_latency >= 0.0 && link_latency <= 1.0))
    return fail("--link-latency must be in [0, 1] s");
  if (!(std::isfinite(ball_radius) && ball_radius > 0.0 && std::isfinite(robot_size) &&
        robot_size > 0.0))
    return fail("ball_radius and robot_size must be finite and > 0 m");
  return true;
}

std::int64_t HostSceneFrame(const HostView& view, std::int64_t frame, double frame_period) {
  const auto lag = static_cast<std::int64_t>(std::lround(view.vision_latency / frame_period));
  return std::max<std::int64_t>(0, frame - lag);
}

}  // namespace soty::rules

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

bool HostView::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

std::int64_t HostSceneFrame(const HostView& view, std::int64_t frame, double frame_period) {
  const auto lag = static_cast<std::int64_t>(std::lround(view.vision_latency / frame_period));
  return std::max<std::int64_t>(0, frame - lag);
}

}  // namespace soty::rules

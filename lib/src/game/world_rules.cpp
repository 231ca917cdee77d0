#include "soty/game/world_rules.hpp"

namespace soty::game {

rules::PitchDef PitchOf(const sim::WorldDef& w) {
  rules::PitchDef p;
  p.field = w.field;
  p.frame_period = w.frame_period;
  p.robot_size = w.robot_size;
  p.ball_radius = w.ball_radius;
  return p;
}

const rules::PitchState& ReadPitch(const sim::World& world, rules::PitchState* s) {
  const auto n = static_cast<std::size_t>(world.num_robots());
  if (s->slots.size() != n) {
    s->slots.clear();
    for (int k = 0; k < world.num_robots(); ++k)
      s->slots.push_back({world.robot_spec(k).team, world.robot_spec(k).id});
  }
  s->robots.resize(n);
  s->frame = world.frame();
  s->ball = world.ball();
  for (std::size_t k = 0; k < n; ++k) s->robots[k] = world.robot(static_cast<int>(k));
  return *s;
}

}  // namespace soty::game

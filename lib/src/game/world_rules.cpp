#include "soty/game/world_rules.hpp"

#include "soty/link/command.hpp"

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

namespace {

// A pipeline view of the camera's snapshot (pointing into it, valid until the next Sense).
pipeline::View ViewOf(const sim::Snapshot& s) {
  return {s.time, s.ball, s.robots};
}

}  // namespace

SimSource::SimSource(sim::World& world, const sim::WorldDef& def)
    : world_(world),
      hands_(world),
      camera_(def.sensing, def.frame_period, def.seed),
      last_position_(static_cast<std::size_t>(world.num_robots())),
      distance_(static_cast<std::size_t>(world.num_robots()), 0.0) {
  for (int i = 0; i < world_.num_robots(); ++i)
    for (int j = i + 1; j < world_.num_robots(); ++j)
      if (world_.robot_spec(i).team == world_.robot_spec(j).team) mates_.push_back({i, j});
  last_touch_.assign(mates_.size(), -1e300);
}

const rules::PitchState& SimSource::Truth() {
  return ReadPitch(world_, &state_);
}

pipeline::Sensed SimSource::Sense() {
  const sim::SensedFrame s = camera_.Sense(world_);
  camera_view_ = ViewOf(*s.camera);
  host_view_ = ViewOf(*s.host);
  return {&camera_view_, &host_view_, s.observed, s.age, s.delivered, {}};
}

void SimSource::Send(int k, const link::RobotCommand& command) {
  world_.Send(k, link::Encode(world_.def().field, command));
}

void SimSource::Advance() {
  constexpr double kApart = 0.5;  // seconds apart before a touch counts again
  const double time = world_.time();
  const int n = world_.num_robots();
  for (int k = 0; k < n; ++k)
    last_position_[static_cast<std::size_t>(k)] = world_.robot(k).position;
  world_.StepFrame();
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const double d = Distance(world_.robot(k).position, last_position_[ku]);
    distance_[ku] += d;
    team_distance_[static_cast<std::size_t>(world_.robot_spec(k).team)] += d;
  }
  for (std::size_t p = 0; p < mates_.size(); ++p) {
    if (!world_.RobotsTouching(mates_[p][0], mates_[p][1])) continue;
    if (time - last_touch_[p] > kApart)
      ++collisions_[static_cast<std::size_t>(world_.robot_spec(mates_[p][0]).team)];
    last_touch_[p] = time;
  }
}

}  // namespace soty::game

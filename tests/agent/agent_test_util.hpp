#pragma once
// Scenes and configs for the agent's unit tests (field frame, mirosot96 unless set).
#include "soty/agent/params.hpp"
#include "soty/features/situation.hpp"

namespace soty::agent::test {

inline AgentConfig Config(Side side = Side::kNegX) {
  AgentConfig c;
  c.side = side;
  return c;
}

/// R alone at `robot` (heading in radians), the ball at `ball` (metres) moving at
/// `ball_velocity` (m/s); no opponent.
inline Scene World(Vec2 robot, Vec2 ball, Vec2 ball_velocity = {}, double heading = 0.0) {
  Scene w;
  w.home = {robot, heading};
  w.ball = ball;
  w.ball_velocity = ball_velocity;
  w.has_opponent = false;
  return w;
}

}  // namespace soty::agent::test

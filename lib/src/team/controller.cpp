#include "soty/team/controller.hpp"

namespace soty::team {

agent::Observation RobotObservation(const TeamObservation& o, std::size_t k) {
  const int opp = NearestToBall(o.opponents, o.ball);
  agent::Observation a;
  a.time = o.time;
  a.state = o.state;
  a.ball = o.ball;
  a.self = o.own.at(k);
  a.has_opponent = opp >= 0;
  if (opp >= 0) a.opponent = o.opponents[static_cast<std::size_t>(opp)];
  a.age = o.age;
  return a;
}

TeamController::~TeamController() = default;

}  // namespace soty::team

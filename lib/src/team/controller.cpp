#include "soty/team/controller.hpp"

namespace soty::team {

int NearestToBall(const std::vector<Pose>& robots, Vec2 ball) {
  int best = -1;
  double best_d2 = 0.0;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const double d2 = (robots[i].position - ball).SquaredNorm();
    if (best < 0 || d2 < best_d2) {
      best = static_cast<int>(i);
      best_d2 = d2;
    }
  }
  return best;
}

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

#include "soty/team/independent.hpp"

#include <string>

#include "soty/core/error.hpp"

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

IndependentController::IndependentController(std::vector<agent::Agent> agents)
    : agents_(std::move(agents)) {
  if (agents_.empty()) throw UsageError("team: a controller needs at least one robot");
}

IndependentController::~IndependentController() = default;

std::vector<agent::Decision> IndependentController::Step(const TeamObservation& o) {
  if (o.own.size() != agents_.size())
    throw UsageError("team: the observation holds " + std::to_string(o.own.size()) +
                     " own robots, the controller " + std::to_string(agents_.size()));
  const int opp = NearestToBall(o.opponents, o.ball);
  std::vector<agent::Decision> out;
  out.reserve(agents_.size());
  for (std::size_t k = 0; k < agents_.size(); ++k) {
    agent::Observation a;
    a.time = o.time;
    a.state = o.state;
    a.ball = o.ball;
    a.self = o.own[k];
    a.has_opponent = opp >= 0;
    if (opp >= 0) a.opponent = o.opponents[static_cast<std::size_t>(opp)];
    out.push_back(agents_[k].Step(a));
  }
  return out;
}

void IndependentController::Reset() {
  for (agent::Agent& a : agents_) a.Reset();
}

}  // namespace soty::team

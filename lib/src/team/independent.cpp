#include "soty/team/independent.hpp"

#include <string>

#include "soty/core/error.hpp"

namespace soty::team {

IndependentController::IndependentController(std::vector<agent::Agent> agents)
    : agents_(std::move(agents)) {
  if (agents_.empty()) throw UsageError("team: a controller needs at least one robot");
}

IndependentController::~IndependentController() = default;

std::vector<agent::Decision> IndependentController::Step(const TeamObservation& o) {
  std::vector<agent::Decision> out;
  StepInto(o, &out);
  return out;
}

void IndependentController::StepInto(const TeamObservation& o, std::vector<agent::Decision>* out) {
  if (o.own.size() != agents_.size())
    throw UsageError("team: the observation holds " + std::to_string(o.own.size()) +
                     " own robots, the controller " + std::to_string(agents_.size()));
  out->resize(agents_.size());
  for (std::size_t k = 0; k < agents_.size(); ++k)
    (*out)[k] = agents_[k].Step(RobotObservation(o, k));
}

void IndependentController::Reset() {
  for (agent::Agent& a : agents_) a.Reset();
}

}  // namespace soty::team

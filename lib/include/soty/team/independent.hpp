#pragma once
// The baseline team: every robot runs its own one-on-one ASM (agent::Agent) and knows nothing
// of its teammates. Robot k sees team::RobotObservation (controller.hpp): its O is the
// opponent robot nearest to the ball this frame. The team's roles and zone
// defenses (team/roles.hpp, team/zones.hpp) replace this.
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/team/controller.hpp"

namespace soty::team {

class IndependentController : public TeamController {
 public:
  /// One agent per robot, in id order (shape = [K], K >= 1). Throws UsageError when empty.
  explicit IndependentController(std::vector<agent::Agent> agents);
  ~IndependentController() override;
  /// Throws UsageError when observation.own does not hold K robots.
  std::vector<agent::Decision> Step(const TeamObservation& observation) override;
  void StepInto(const TeamObservation& observation,
                std::vector<agent::Decision>* decisions) override;
  void Reset() override;
  int num_robots() const { return static_cast<int>(agents_.size()); }
  const agent::Agent& agent(int k) const { return agents_.at(static_cast<std::size_t>(k)); }

 private:
  std::vector<agent::Agent> agents_;
};

}  // namespace soty::team

// The baseline team controller: one ASM per robot, O = the opponent nearest to the ball.
#include "soty/team/independent.hpp"

#include <vector>

#include <gtest/gtest.h>

#include "soty/core/error.hpp"

namespace soty::team {
namespace {

TEST(NearestToBall, PicksTheClosestAndTheLowestIdOnATie) {
  EXPECT_EQ(NearestToBall({}, {0, 0}), -1);
  const std::vector<Pose> r = {{{0.5, 0}, 0}, {{0.1, 0}, 0}, {{-0.1, 0}, 0}};
  EXPECT_EQ(NearestToBall(r, {0.0, 0.0}), 1);  // 1 and 2 tie: the lower id
  EXPECT_EQ(NearestToBall(r, {0.45, 0.0}), 0);
  EXPECT_EQ(NearestToBall(r, {-0.2, 0.0}), 2);
}

std::vector<agent::Agent> Agents(int k) {
  std::vector<agent::Agent> a;
  for (int i = 0; i < k; ++i) a.emplace_back(agent::AgentConfig{});
  return a;
}

TEST(IndependentController, EachRobotDecidesAsItsOwnAgentAgainstTheNearestOpponent) {
  IndependentController team(Agents(3));
  EXPECT_EQ(team.num_robots(), 3);
  std::vector<agent::Agent> alone = Agents(3);
  TeamObservation o;
  o.own = {{{-0.4, 0.2}, 0.0}, {{-0.2, -0.2}, 1.0}, {{-0.55, 0.0}, 0.0}};
  o.opponents = {{{0.5, 0.3}, 3.0}, {{0.12, 0.05}, 3.0}, {{0.4, -0.3}, 3.0}};
  for (int f = 0; f < 30; ++f) {
    o.time = f / 60.0;
    o.ball = {0.1 - 0.004 * f, 0.0};
    const std::vector<agent::Decision> d = team.Step(o);
    ASSERT_EQ(d.size(), 3u);
    for (int k = 0; k < 3; ++k) {
      agent::Observation a;
      a.time = o.time;
      a.ball = o.ball;
      a.self = o.own[k];
      a.opponent = o.opponents[1];  // nearest to the ball
      const agent::Decision e = alone[k].Step(a);
      EXPECT_EQ(d[k].command, e.command) << k;
      EXPECT_EQ(d[k].action, e.action) << k;
    }
  }
  o.own.pop_back();
  EXPECT_THROW(team.Step(o), UsageError);
  EXPECT_THROW(IndependentController({}), UsageError);
}

}  // namespace
}  // namespace soty::team

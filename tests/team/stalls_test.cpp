// Stalls: no robot of the team making progress (each within 0.05 m of where the stretch began)
// for more than 2 s of play, once per stretch; held play is none.
#include <gtest/gtest.h>

#include <cmath>

#include "soty/team/stalls.hpp"

namespace soty::team {
namespace {

std::vector<Pose> Team(double x0) { return {{{x0, 0.0}, 0.0}, {{0.0, 0.2}, 0.0}, {{0.0, -0.2}, 0.0}}; }

TEST(Stalls, CountsNoProgressForMoreThanTwoSecondsOnce) {
  StallCounter c;
  double t = 0.0;
  for (int f = 0; f < 60 * 5; ++f, t += 1.0 / 60) c.Push(t, PlayState::kPlay, Team(0.1));
  EXPECT_EQ(c.stalls(), 1);
  EXPECT_NEAR(c.stalled_seconds(), 5.0 - 1.0 / 60, 0.05);
  // One robot moves: the stretch ends; a new stretch of 1.5 s is no stall.
  for (int f = 0; f < 30; ++f, t += 1.0 / 60) c.Push(t, PlayState::kPlay, Team(0.1 + 0.005 * f));
  for (int f = 0; f < 90; ++f, t += 1.0 / 60) c.Push(t, PlayState::kPlay, Team(0.25));
  EXPECT_EQ(c.stalls(), 1);
  for (int f = 0; f < 60; ++f, t += 1.0 / 60) c.Push(t, PlayState::kPlay, Team(0.25));
  EXPECT_EQ(c.stalls(), 2);
}

TEST(Stalls, ABlockedRobotJigglingOnTheSpotMakesNoProgress) {
  // The striker pushes against a blocker: it shakes by 3 cm at 0.6 m/s, but goes nowhere.
  StallCounter c;
  double t = 0.0;
  for (int f = 0; f < 60 * 3; ++f, t += 1.0 / 60) {
    c.Push(t, PlayState::kPlay, Team(0.3 + 0.015 * std::sin(40.0 * t)));
  }
  EXPECT_EQ(c.stalls(), 1);
}

TEST(Stalls, OneMovingRobotOrHeldPlayIsNoStall) {
  StallCounter c;
  double t = 0.0;
  // 0.03 m/s: slow, but 0.06 m in 2 s is progress.
  for (int f = 0; f < 60 * 5; ++f, t += 1.0 / 60) c.Push(t, PlayState::kPlay, Team(0.03 * t));
  EXPECT_EQ(c.stalls(), 0);
  for (int f = 0; f < 60 * 5; ++f, t += 1.0 / 60) {
    c.Push(t, f % 90 == 0 ? PlayState::kKickoff : PlayState::kPlay, Team(0.0));
  }
  EXPECT_EQ(c.stalls(), 0);  // interrupted every 1.5 s by a restart
}

}  // namespace
}  // namespace soty::team

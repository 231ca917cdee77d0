// Three-a-side statistics of a game result: goals conceded within 5 s of a foul's restart,
// and the options' checks.
#include <gtest/gtest.h>

#include "soty/core/error.hpp"
#include "soty/game/tournament.hpp"

namespace soty::game {
namespace {

TEST(TeamGameStats, CountsGoalsConcededWithinFiveSecondsOfAFoul) {
  GameResult r;
  const double fp = 1.0 / 60;
  auto at = [&](double seconds, EventKind k, int team) {
    r.events.push_back({static_cast<std::int64_t>(seconds * 60), k, team});
  };
  at(0, EventKind::kKickoff, 0);
  at(3, EventKind::kGoal, 0);          // no foul before: not counted
  at(10, EventKind::kPenaltyKick, 1);
  at(14, EventKind::kGoal, 1);         // 4 s after: R conceded one
  at(30, EventKind::kFreeBall, -1);
  at(36, EventKind::kGoal, 0);         // 6 s after: not counted
  at(50, EventKind::kGoalKick, 0);
  at(54.9, EventKind::kGoal, 0);       // O conceded one
  r.teams[0].stalls = 2;
  r.teams[1].teammate_collisions = 7;
  r.fouls_for = {1, 1};
  const TeamGameStats s = ComputeTeamGameStats(r, fp);
  EXPECT_EQ(s.conceded_after_foul[0], 1);
  EXPECT_EQ(s.conceded_after_foul[1], 1);
  EXPECT_EQ(s.stalls[0], 2);
  EXPECT_EQ(s.teammate_collisions[1], 7);
  const std::vector<TeamGameStats> games = {s, s};
  const TeamSummary sum = SummariseTeamGames(games);
  EXPECT_DOUBLE_EQ(sum.stalls[0].mean, 2.0);
  EXPECT_NE(FormatTeamSummary(sum).find("teammate collisions"), std::string::npos);
}

TEST(TeamPlayOptions, StrategiesNeedThreeASide) {
  TournamentOptions t;
  std::string why;
  EXPECT_TRUE(t.IsValid(&why));
  t.team_play.strategy = "1-1-1";
  EXPECT_FALSE(t.IsValid(&why));
  t.team_size = 3;
  EXPECT_TRUE(t.IsValid(&why)) << why;
  t.team_size = 2;
  EXPECT_FALSE(t.IsValid(&why));
  t.team_size = 3;
  t.solo = true;
  EXPECT_FALSE(t.IsValid(&why));
}

TEST(TournamentGame, ThreeASideWithStrategiesNamesTheControllers) {
  TournamentOptions t;
  t.team_size = 3;
  t.team_play.strategy = "0-2-1";
  t.opponent_speed = 0.4;
  const GameConfig c = TournamentGame(t, std::nullopt, 0);
  EXPECT_EQ(c.team_size, 3);
  EXPECT_TRUE(static_cast<bool>(c.controllers));
  EXPECT_NE(c.controller_name.find("R 0-2-1 modified zone with set plays"), std::string::npos)
      << c.controller_name;
  EXPECT_NE(c.controller_name.find("O independent"), std::string::npos);
  EXPECT_DOUBLE_EQ(c.teams[1].agent.max_speed, 0.4);
  t.team_play.strategy = "9-9-9";
  EXPECT_THROW(TournamentGame(t, std::nullopt, 0), UsageError);
}

}  // namespace
}  // namespace soty::game

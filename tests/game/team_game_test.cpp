// Three a side (GameConfig::team_size 3): K robots a team, a controller per team, the fouls.
#include <gtest/gtest.h>

#include <set>

#include "soty/core/error.hpp"
#include "soty/game/match.hpp"
#include "soty/game/tournament.hpp"
#include "soty/team/independent.hpp"

namespace soty::game {
namespace {

GameConfig ThreeASide(const std::string& field, double seconds, std::uint64_t seed) {
  GameConfig c;
  c.SetField(*FieldGeometry::FromName(field));
  c.SetTeamSize(3);
  c.referee.duration = seconds;
  c.seed = seed;
  c.keep_log = true;
  return c;
}

TEST(TeamSize, OneIsTheOriginalGameAndItsUuid) {
  GameConfig a, b;
  b.SetTeamSize(1);
  EXPECT_EQ(MakeLogHeader(a).uuid, MakeLogHeader(b).uuid);
  EXPECT_FALSE(b.referee.fouls);
  GameConfig c;
  c.SetTeamSize(3);
  EXPECT_TRUE(c.referee.fouls);
  EXPECT_NE(MakeLogHeader(a).uuid, MakeLogHeader(c).uuid);
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  c.team_size = 4;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("team_size"), std::string::npos);
  c.team_size = 3;
  c.solo = true;
  EXPECT_FALSE(c.IsValid(&why));
}

class ThreeASideGame : public ::testing::TestWithParam<std::string> {};

TEST_P(ThreeASideGame, SixRobotsMoveTheLogHoldsThemAndTheRestartsAreCounted) {
  const GameConfig c = ThreeASide(GetParam(), 120.0, 11);
  const GameResult r = RunGame(c);
  ASSERT_TRUE(r.log);
  const io::GameLog& log = *r.log;
  ASSERT_EQ(log.header.num_robots(), 6);
  EXPECT_EQ(log.header.robot_team, (std::vector<int>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(log.header.robot_id, (std::vector<int>{0, 1, 2, 0, 1, 2}));
  EXPECT_EQ(log.robots.size(), static_cast<std::size_t>(6 * log.num_frames()));
  ASSERT_EQ(r.robots.size(), 6u);
  for (const RobotStats& s : r.robots) {
    EXPECT_GT(s.distance, 0.5) << "team " << s.team << " robot " << s.id;
    std::int64_t frames = 0;
    for (std::int64_t f : s.action_frames) frames += f;
    EXPECT_EQ(frames, r.frames);
  }
  // The restarts counted are the events logged; each foul names the team that takes it.
  int kickoffs = 0, free_balls = 0, penalties = 0, free_kicks = 0, goal_kicks = 0, goals = 0;
  for (const io::Event& e : log.events) {
    switch (e.kind) {
      case EventKind::kKickoff: ++kickoffs; break;
      case EventKind::kFreeBall: ++free_balls; break;
      case EventKind::kPenaltyKick: ++penalties; break;
      case EventKind::kFreeKick: ++free_kicks; break;
      case EventKind::kGoalKick: ++goal_kicks; break;
      case EventKind::kGoal: ++goals; break;
      case EventKind::kEnd: break;
    }
    if (e.kind == EventKind::kPenaltyKick || e.kind == EventKind::kFreeKick ||
        e.kind == EventKind::kGoalKick) {
      EXPECT_TRUE(e.team == 0 || e.team == 1);
    }
  }
  EXPECT_EQ(kickoffs, r.kickoffs);
  EXPECT_EQ(free_balls, r.free_balls);
  EXPECT_EQ(penalties, r.penalty_kicks);
  EXPECT_EQ(free_kicks, r.free_kicks);
  EXPECT_EQ(goal_kicks, r.goal_kicks);
  EXPECT_EQ(goals, r.goals[0] + r.goals[1]);
  EXPECT_EQ(r.fouls_for[0] + r.fouls_for[1], penalties + free_kicks + goal_kicks);
  EXPECT_GT(penalties + free_kicks + goal_kicks, 0) << "two minutes of three a side, no foul";
  // Deterministic.
  const GameResult again = RunGame(c);
  EXPECT_EQ(ContentHash(*again.log), ContentHash(log));
}

INSTANTIATE_TEST_SUITE_P(Presets, ThreeASideGame, ::testing::Values("mirosot96", "vss3v3"));

// A controller that records what it was shown.
class Spy : public team::TeamController {
 public:
  explicit Spy(std::vector<team::TeamObservation>* seen) : seen_(seen) {}
  std::vector<agent::Decision> Step(const team::TeamObservation& o) override {
    seen_->push_back(o);
    return std::vector<agent::Decision>(o.own.size());
  }
  void Reset() override { ++resets; }
  int resets = 0;

 private:
  std::vector<team::TeamObservation>* seen_;
};

TEST(TeamSize, ControllersSeeTheirTeamAndTheRestart) {
  GameConfig c = ThreeASide("mirosot96", 2.0, 5);
  std::array<std::vector<team::TeamObservation>, 2> seen;
  c.controllers = [&](int t, const GameConfig&) {
    return std::make_unique<Spy>(&seen[static_cast<std::size_t>(t)]);
  };
  c.controller_name = "spy";
  const GameResult r = RunGame(c);
  for (int t = 0; t < 2; ++t) {
    const auto& s = seen[static_cast<std::size_t>(t)];
    ASSERT_EQ(static_cast<std::int64_t>(s.size()), r.frames);
    EXPECT_EQ(s[0].team, t);
    EXPECT_EQ(s[0].own.size(), 3u);
    EXPECT_EQ(s[0].opponents.size(), 3u);
    EXPECT_EQ(s[0].side, c.teams[static_cast<std::size_t>(t)].agent.side);
    ASSERT_TRUE(s[0].restart);
    EXPECT_EQ(s[0].restart->kind, RestartKind::kKickoff);
    EXPECT_EQ(s[0].state, PlayState::kKickoff);
    EXPECT_FALSE(s.back().restart);  // in play by the end
    EXPECT_EQ(s[0].own[0], r.log->robots[static_cast<std::size_t>(3 * t)]);
  }
  GameConfig bad = c;
  bad.controllers = [](int, const GameConfig&) { return std::unique_ptr<team::TeamController>(); };
  EXPECT_THROW(RunGame(bad), UsageError);
}

TEST(TeamSize, TournamentCountsRestartsByKind) {
  TournamentOptions o;
  o.games = 2;
  o.minutes = 1.0;
  o.team_size = 3;
  const TournamentResult r = RunTournament(o);
  EXPECT_EQ(r.info.team_size, 3);
  EXPECT_GE(r.info.restarts.kickoffs, 2);
  const std::string json = TournamentJson(r.games, r.stats, r.info);
  EXPECT_NE(json.find("\"restarts\""), std::string::npos);
  EXPECT_NE(json.find("\"penalty_kick\""), std::string::npos);
  o.team_size = 2;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace soty::game

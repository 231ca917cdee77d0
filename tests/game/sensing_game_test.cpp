// The sensing (sim::SensingDef) in whole games: the game log's observed flags, determinism,
// the agents acting on late frames.
#include <gtest/gtest.h>

#include "soty/game/match.hpp"

namespace soty::game {
namespace {

using sim::SensingDef;

GameConfig ShortGame(const SensingDef& s) {
  GameConfig c;
  c.seed = 3;
  c.referee.duration = 20.0;
  c.world.position_noise = 0.002;
  c.world.sensing = s;
  c.keep_log = true;
  return c;
}

TEST(SensingInGames, SameSeedSameLogAndTheLogMarksUnobservedFrames) {
  SensingDef d;
  d.camera_period = 0.1;
  d.vision_latency = 0.05;
  d.frame_drop = 0.2;
  const GameResult a = RunGame(ShortGame(d)), b = RunGame(ShortGame(d));
  EXPECT_EQ(ContentHash(*a.log), ContentHash(*b.log));
  EXPECT_EQ(a.log->ball_observed, b.log->ball_observed);
  const io::GameLog& log = *a.log;
  ASSERT_EQ(log.ball_observed.size(), static_cast<std::size_t>(log.num_frames()));
  ASSERT_EQ(log.robots_observed.size(), log.ball_observed.size() * 2);
  std::size_t observed = 0;
  for (std::uint8_t o : log.ball_observed) observed += o;
  // A camera frame every 6 frames, a fifth of them lost: only those are unobserved.
  const double lost = static_cast<double>(log.num_frames()) / 6.0 * 0.2;
  EXPECT_NEAR(static_cast<double>(log.num_frames()) - static_cast<double>(observed), lost,
              0.3 * lost);
  // Another sensing, another UUID; ideal sensing writes no flags.
  const GameResult ideal = RunGame(ShortGame({}));
  EXPECT_NE(ideal.uuid, a.uuid);
  EXPECT_TRUE(ideal.log->ball_observed.empty());
}

TEST(SensingInGames, LatencyChangesThePlayButNotTheCamera) {
  // With the robots' decisions late the game differs; the camera still logs every frame.
  SensingDef late;
  late.vision_latency = 0.1;
  const GameResult a = RunGame(ShortGame({})), b = RunGame(ShortGame(late));
  EXPECT_NE(ContentHash(*a.log), ContentHash(*b.log));
  for (std::uint8_t o : b.log->ball_observed) EXPECT_EQ(o, 1);
}

// Switches of R's action that the anti-chattering hold governs: the new action is not shoot
// (which may always start) and neither run is the supervisor's stop. Returns how many came
// after the old action had run less than `frames` simulation frames.
int ShortHeldSwitches(const io::GameLog& log, std::int64_t frames) {
  const auto k = static_cast<std::size_t>(log.header.num_robots());
  int n = 0;
  std::int64_t start = 0;
  for (std::int64_t i = 1; i < log.num_frames(); ++i) {
    const int prev = log.action[static_cast<std::size_t>(i - 1) * k];
    const int now = log.action[static_cast<std::size_t>(i) * k];
    if (now == prev) continue;
    const bool governed = now != 1 && now != 5 && prev != 5 && prev > 0;
    if (governed && i - start < frames) ++n;
    start = i;
  }
  return n;
}

TEST(SensingInGames, TheHoldLastsTheSameTimeWhenTheHostDecidesPerCameraFrame) {
  // The final selection's hold is 6 decisions of 60 Hz (0.1 s). A host deciding only on the
  // paper's 150 ms camera frames holds one decision (rules::DecisionsFor), not six (0.9 s).
  GameConfig c;
  c.seed = 5;
  ApplyPaperPreset(&c);
  c.referee.duration = 120.0;
  c.keep_log = true;
  const GameResult r = RunGame(c);
  EXPECT_GT(ShortHeldSwitches(*r.log, 54), 0);
  for (TeamConfig& t : c.teams) t.agent.min_hold_frames = 54;  // 0.9 s: the old hold
  const GameResult old = RunGame(c);
  EXPECT_EQ(ShortHeldSwitches(*old.log, 54), 0);
}

}  // namespace
}  // namespace soty::game

namespace soty::game {
namespace {

// Three a side plays the same frame pipeline as one on one (pipeline::FrameLoop): the
// sensing flags work for it too, and a seeded game repeats exactly.
GameConfig TeamGame(const SensingDef& s, bool predict) {
  GameConfig c;
  c.SetField(FieldGeometry::Vss3v3());
  c.SetTeamSize(3);
  c.seed = 11;
  c.referee.duration = 15.0;
  c.world.position_noise = 0.005;
  c.world.heading_noise = 0.05;
  c.world.sensing = s;
  c.SetPrediction(predict);
  c.keep_log = true;
  return c;
}

TEST(SensingInGames, ThreeASideTakesTheSensingAndRepeatsExactly) {
  SensingDef late;
  late.vision_latency = 0.05;
  late.frame_drop = 0.1;
  const GameResult a = RunGame(TeamGame(late, true)), b = RunGame(TeamGame(late, true));
  ASSERT_TRUE(a.log && b.log);
  EXPECT_EQ(ContentHash(*a.log), ContentHash(*b.log));
  EXPECT_EQ(a.log->ball_observed, b.log->ball_observed);
  EXPECT_EQ(a.goals, b.goals);
  // Six robots, each frame's observed flags logged; some frames lost.
  EXPECT_EQ(a.log->robots_observed.size(), a.log->ball_observed.size() * 6);
  std::size_t lost = 0;
  for (std::uint8_t o : a.log->ball_observed) lost += o == 0;
  EXPECT_GT(lost, 0u);
  // The late view changes the play.
  const GameResult ideal = RunGame(TeamGame({}, false));
  EXPECT_NE(ContentHash(*ideal.log), ContentHash(*a.log));
  EXPECT_NE(ideal.uuid, a.uuid);
}

}  // namespace
}  // namespace soty::game

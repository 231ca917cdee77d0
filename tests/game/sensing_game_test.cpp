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

}  // namespace
}  // namespace soty::game

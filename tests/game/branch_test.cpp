// game::Branch and game::RebuildRecordedGame (soty/game/branch.hpp): a branch that forces
// nothing, or forces "none" on a game without intervention, is the game itself; the forced
// stretch bypasses R's own rule exactly over its frames; a recorded training game's config is
// rebuilt from its header and notes under every condition soty-record sim takes.
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/game/branch.hpp"
#include "soty/game/match.hpp"

namespace soty::game {
namespace {

GameConfig ShortGame(double seconds = 12.0) {
  GameConfig c = TrainingGame(FieldGeometry::Mirosot96(), 3, 0, seconds);
  c.world.position_noise = 0.002;
  c.world.heading_noise = 0.02;
  return c;
}

TEST(Branch, ReplayAndForcedNoneAreTheGame) {
  GameConfig c = ShortGame();
  c.keep_log = true;
  const GameResult game = RunGame(c);
  ASSERT_TRUE(game.log);
  BranchSpec replay;
  replay.to = game.frames + 1;
  replay.keep_log = true;
  const BranchResult r = Branch(c, replay);
  ASSERT_TRUE(r.log);
  EXPECT_EQ(ContentHash(*r.log), ContentHash(*game.log));
  BranchSpec none = replay;
  none.from = 100;
  none.hold_frames = 200;
  none.forced = LabelClass::kNone;
  const BranchResult n = Branch(c, none);
  EXPECT_EQ(ContentHash(*n.log), ContentHash(*game.log))
      << "both outputs 0 must play as the ASM without intervention";
  // The window's goals come from the branch's events.
  EXPECT_EQ(WindowGoals(r.events, 0, game.frames), game.goals);
}

TEST(Branch, ForcedStretchBypassesTheOwnRuleOverItsFramesOnly) {
  GameConfig c = ShortGame();
  auto frame = std::make_shared<std::int64_t>(0);
  auto calls = std::make_shared<std::vector<std::int64_t>>();
  c.on_frame = [frame](const sim::World& w) { *frame = w.frame(); };
  c.policy = [frame, calls](const Scene&, const SituationVector&) {
    calls->push_back(*frame);
    return std::array<double, 2>{0.0, 0.0};
  };
  c.policy_name = "counting";
  BranchSpec spec;
  spec.from = 120;
  spec.hold_frames = 60;
  spec.forced = LabelClass::kSweepBall;
  spec.to = 400;
  Branch(c, spec);
  ASSERT_FALSE(calls->empty());
  bool before = false, after = false;
  for (std::int64_t f : *calls) {
    EXPECT_FALSE(f >= 120 && f < 180) << "R's own rule ran at forced frame " << f;
    before |= f < 120;
    after |= f >= 180;
  }
  EXPECT_TRUE(before && after);
  // The game stops soon after `to`.
  EXPECT_LE(calls->back(), spec.to + 2);
}

TEST(Branch, RefusesAModelAndThreeASide) {
  GameConfig c = ShortGame();
  c.model = nn::Model{};
  BranchSpec spec;
  spec.hold_frames = 10;
  spec.to = 20;
  EXPECT_THROW(Branch(c, spec), UsageError);
  GameConfig t = ShortGame();
  t.SetTeamSize(3);
  EXPECT_THROW(Branch(t, BranchSpec{}), UsageError);
}

struct Case {
  std::string name;
  std::string field = "mirosot96";
  double minutes = 0.1;
  double noise = 0.0;
  Conditions conditions;
};

TEST(RebuildRecordedGame, EveryConditionOfSotyRecordSim) {
  std::vector<Case> cases(8);
  cases[0].name = "plain";
  cases[1].name = "noise";
  cases[1].noise = 0.005;
  cases[2].name = "latency and prediction";
  cases[2].conditions.sensing.vision_latency = 0.05;
  cases[2].conditions.predict = true;
  cases[3].name = "paper preset";
  cases[3].conditions.preset = "paper1997";
  cases[4].name = "vss3v3";
  cases[4].field = "vss3v3";
  cases[5].name = "vss3v3 with a link delay";
  cases[5].field = "vss3v3";
  cases[5].conditions.rf_latency = 0.05;
  cases[6].name = "camera period and frame drop";
  cases[6].conditions.sensing.camera_period = 0.05;
  cases[6].conditions.sensing.frame_drop = 0.1;
  cases[7].name = "odd length";
  cases[7].minutes = 0.137;
  const test::TempDir dir;
  for (const Case& k : cases) {
    RecordOptions o;
    o.games = 2;
    o.minutes = k.minutes;
    o.seed = 17;
    o.field = *FieldGeometry::FromName(k.field);
    o.position_noise = k.noise;
    o.heading_noise = k.noise * 10;
    o.conditions = k.conditions;
    o.out_dir = dir.Path(std::to_string(&k - cases.data()));
    const RecordSummary s = RecordTrainingGames(o);
    for (const RecordedGame& g : s.games) {
      const io::GameLog log = io::ReadGameLog(g.path);
      const GameConfig c = RebuildRecordedGame(log.header, log.num_frames(), g.path);
      EXPECT_EQ(MakeLogHeader(c).uuid, log.header.uuid) << k.name;
    }
  }
}

TEST(RebuildRecordedGame, NamesTheFileAndWhy) {
  io::GameLogHeader h = MakeLogHeader(ShortGame());
  h.source = "video";
  test::ExpectDataError([&] { RebuildRecordedGame(h, 720, "cam.h5"); }, "cam.h5", "/@source",
                        "source video");
  h.source = "sim";
  h.notes = "soty-play match: game 1 of 2";
  test::ExpectDataError([&] { RebuildRecordedGame(h, 720, "m.h5"); }, "m.h5", "/@notes",
                        "training game");
  h = MakeLogHeader(ShortGame());
  h.uuid = "00000000-0000-0000-0000-000000000000";
  test::ExpectDataError([&] { RebuildRecordedGame(h, 720, "x.h5"); }, "x.h5", "/@uuid");
}

}  // namespace
}  // namespace soty::game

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
#include "soty/rules/stoppages.hpp"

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

TEST(Branch, RefusesAModelTeamControllersAndBadSpecs) {
  GameConfig c = ShortGame();
  c.model = nn::Model{};
  BranchSpec spec;
  spec.hold_frames = 10;
  spec.to = 20;
  EXPECT_THROW(Branch(c, spec), UsageError);
  GameConfig t = ShortGame();
  t.SetTeamSize(3);
  t.controllers = [](int, const GameConfig&) { return std::unique_ptr<team::TeamController>(); };
  t.controller_name = "someone's";
  EXPECT_THROW(Branch(t, BranchSpec{}), UsageError);
  BranchSpec robot;
  robot.to = 20;
  robot.robot = 1;
  EXPECT_THROW(Branch(ShortGame(), robot), UsageError) << "one on one has robot 0 only";
  BranchSpec both = spec;
  both.forced = LabelClass::kBlock;
  both.command = [](const agent::AgentConfig&, const agent::Observation& o) {
    link::RobotCommand cmd;
    cmd.destination = o.self.position;
    return cmd;
  };
  EXPECT_THROW(Branch(ShortGame(), both), UsageError);
}

// A command that keeps the robot where it stands.
link::RobotCommand Stand(const agent::AgentConfig&, const agent::Observation& o) {
  link::RobotCommand cmd;
  cmd.destination = o.self.position;
  cmd.velocity_level = 0;
  return cmd;
}

// Branches with a command play R's team through the branch's own controller: over an empty
// stretch that is the game itself, one on one and three a side; over a stretch the robot
// stands (in play) and the game goes another way.
TEST(Branch, ACommandForcesOneRobotOverItsStretchOnly) {
  for (int k : {1, 3}) {
    GameConfig c = ShortGame(10.0);
    if (k == 3) c.SetTeamSize(3);
    c.keep_log = true;
    const GameResult game = RunGame(c);
    ASSERT_TRUE(game.log);
    BranchSpec same;
    same.to = game.frames + 1;
    same.keep_log = true;
    same.command = Stand;
    same.robot = k - 1;
    const BranchResult r = Branch(c, same);
    ASSERT_TRUE(r.log);
    EXPECT_EQ(ContentHash(*r.log), ContentHash(*game.log)) << k << " a side";

    BranchSpec stand = same;
    stand.from = 200;
    stand.hold_frames = 60;
    const BranchResult s = Branch(c, stand);
    ASSERT_TRUE(s.log);
    // The firmware brakes within a few frames; then the robot stays (pushed at most), seen
    // through the camera's 2 mm noise. In the game itself it moves on.
    const std::vector<bool> playable = rules::PlayableFrames(*s.log);
    std::int64_t first = -1, last = -1;
    for (std::int64_t f = 215; f < 260; ++f)
      if (playable[static_cast<std::size_t>(f)]) {
        if (first < 0) first = f;
        last = f;
      }
    ASSERT_GT(last - first, 20) << k << " a side";
    auto travel = [&](const io::GameLog& log) {
      double d = 0;
      for (std::int64_t f = first; f < last; ++f)
        d += Distance(log.robot(f, k - 1).position, log.robot(f + 1, k - 1).position);
      return d;
    };
    const double path =
        Distance(s.log->robot(first, k - 1).position, s.log->robot(last, k - 1).position);
    EXPECT_LT(path, 0.02) << k << " a side: the forced robot went " << path << " m";
    EXPECT_GT(travel(*game.log), 0.1) << k << " a side: the robot moves in the game itself";
    EXPECT_NE(ContentHash(*s.log), ContentHash(*game.log)) << k << " a side";
    for (std::int64_t f = 0; f <= 200; ++f)  // untouched before the stretch
      ASSERT_EQ(s.log->ball[static_cast<std::size_t>(f)],
                game.log->ball[static_cast<std::size_t>(f)]);
  }
}

// Three a side, a forced class reaches only the chosen robot's intervention outputs.
TEST(Branch, ThreeASideForcesTheChosenRobotsClass) {
  GameConfig c = ShortGame(10.0);
  c.SetTeamSize(3);
  c.keep_log = true;
  const GameResult game = RunGame(c);
  BranchSpec spec;
  spec.from = 150;
  spec.hold_frames = 120;
  spec.forced = LabelClass::kBlock;
  spec.robot = 2;
  spec.to = 400;
  spec.keep_log = true;
  const BranchResult r = Branch(c, spec);
  ASSERT_TRUE(r.log);
  int blocks[3] = {0, 0, 0};
  for (std::int64_t f = 160; f < 270; ++f)
    for (int k = 0; k < 3; ++k)
      blocks[k] += r.log->action[static_cast<std::size_t>(f) * 6 + k] ==
                   static_cast<std::int8_t>(agent::ActionId::kBlock);
  EXPECT_GT(blocks[2], 0);
  EXPECT_EQ(blocks[0] + blocks[1], 0) << "only robot 2 is forced (the ASM itself never blocks)";
  (void)game;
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

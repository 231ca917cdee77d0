#include "soty/game/match.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>

#include "soty/core/error.hpp"

namespace soty::game {
namespace {

namespace fs = std::filesystem;

GameConfig Short(double seconds, std::uint64_t seed = 3) {
  GameConfig c;
  c.referee.duration = seconds;
  c.seed = seed;
  c.keep_log = true;
  return c;
}

fs::path TempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("soty_match_test_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(GameConfig, DefaultsAreValidAndErrorsNameTheSetting) {
  std::string why;
  EXPECT_TRUE(GameConfig{}.IsValid(&why)) << why;
  GameConfig c;
  c.referee.duration = 0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("duration"), std::string::npos);
  c = {};
  c.teams[1].SetTopSpeed(-1);
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("team 1"), std::string::npos);
  c.solo = true;  // team 1 is not played in solo mode
  EXPECT_TRUE(c.IsValid(&why)) << why;
  c = {};
  c.teams[0].agent.aggression = 2;
  EXPECT_FALSE(c.IsValid(&why));
  c = {};
  c.world.position_noise = -0.1;
  EXPECT_FALSE(c.IsValid(&why));
  // No shadow settings: an agent that disagrees with the world it plays in is refused, not
  // silently overridden.
  c = {};
  c.teams[1].agent.max_speed = 0.9;  // the robot still runs at 0.6 m/s
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("SetTopSpeed"), std::string::npos) << why;
  c = {};
  c.world.field = FieldGeometry::Vss3v3();  // the agents still think mirosot96
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("SetField"), std::string::npos) << why;
  c.SetField(FieldGeometry::Vss3v3());
  EXPECT_TRUE(c.IsValid(&why)) << why;
  c = {};
  c.teams[1].agent.side = Side::kNegX;
  EXPECT_FALSE(c.IsValid(&why));
  c = {};
  c.world.seed = 5;  // the streams derive from c.seed
  EXPECT_FALSE(c.IsValid(&why));
  c = {};
  c.world.substeps = 0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("substeps"), std::string::npos);
  c = {};
  const fs::path dir = TempDir("config");
  io::GameLogWriter w((dir / "w.h5").string(), MakeLogHeader(c));
  c.writer = &w;
  c.record_path = (dir / "x.h5").string();  // both: which one?
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_THROW(RunGame(c), UsageError);
  EXPECT_FALSE(fs::exists(c.record_path));
  w.Close();
  fs::remove_all(dir);
}

// The log's UUID derives from the whole configuration: changing any one parameter group gives
// another UUID (two configs that play differently never share one, and labels are keyed by it).
TEST(MakeLogHeader, EveryParameterGroupChangesTheUuid) {
  const GameConfig base;
  const std::string uuid = MakeLogHeader(base).uuid;
  std::vector<std::pair<std::string, std::function<void(GameConfig&)>>> changes = {
      {"seed", [](GameConfig& c) { c.seed = 99; }},
      {"solo", [](GameConfig& c) { c.solo = true; }},
      {"sides", [](GameConfig& c) { c.SwapSides(); }},
      {"team name", [](GameConfig& c) { c.teams[1].name = "P"; }},
      {"robot", [](GameConfig& c) { c.teams[1].robot.max_wheel_acceleration = 3.0; }},
      {"robot mass", [](GameConfig& c) { c.teams[0].robot.mass = 0.6; }},
      {"agent style", [](GameConfig& c) { c.teams[1].agent.aggression = 0.7; }},
      {"agent hold", [](GameConfig& c) { c.teams[0].agent.min_hold_frames = 4; }},
      {"agent threshold", [](GameConfig& c) { c.teams[0].agent.intervention_threshold = 0.6; }},
      {"actions", [](GameConfig& c) { c.teams[0].agent.actions.dribble_through = 0.2; }},
      {"actions bool", [](GameConfig& c) { c.teams[1].agent.actions.allow_backwards = false; }},
      {"block point", [](GameConfig& c) { c.teams[0].agent.actions.block_point.gap = 0.1; }},
      {"supervisor", [](GameConfig& c) { c.teams[1].agent.supervisor.stuck_time = 0.9; }},
      {"intervention", [](GameConfig& c) { c.teams[0].agent.intervention.hysteresis = 0.2; }},
      {"readiness",
       [](GameConfig& c) { c.teams[0].agent.intervention.readiness.keep_margin = 0.02; }},
      {"situation",
       [](GameConfig& c) { c.teams[0].agent.intervention.situation.still_speed = 0.03; }},
      {"policy", [](GameConfig& c) {
         c.policy = [](const Scene&, const SituationVector&) { return std::array<double, 2>{}; };
         c.policy_name = "none";
       }},
      {"field", [](GameConfig& c) { c.SetField(FieldGeometry::Vss3v3()); }},
      {"world", [](GameConfig& c) { c.world.ball_restitution = 0.4; }},
      {"noise", [](GameConfig& c) { c.world.position_noise = 0.003; }},
      {"firmware", [](GameConfig& c) { c.world.firmware.turn_gain = 5.0; }},
      {"referee", [](GameConfig& c) { c.referee.stuck_time = 9.0; }},
      {"duration", [](GameConfig& c) { c.referee.duration = 200.0; }},
      {"notes", [](GameConfig& c) { c.notes = "x"; }},
  };
  std::set<std::string> seen = {uuid};
  for (const auto& [name, change] : changes) {
    GameConfig c = base;
    change(c);
    std::string why;
    ASSERT_TRUE(c.IsValid(&why)) << name << ": " << why;
    const std::string u = MakeLogHeader(c).uuid;
    EXPECT_NE(u, uuid) << name;
    EXPECT_TRUE(seen.insert(u).second) << name << " gives another group's UUID";
  }
  // Where the log goes is no setting of the game.
  GameConfig c = base;
  c.record_path = "/tmp/x.h5";
  c.keep_log = true;
  EXPECT_EQ(MakeLogHeader(c).uuid, uuid);
}

TEST(MakeLogHeader, DeterministicUuidNamedBySeedAndSettings) {
  GameConfig a, b;
  EXPECT_EQ(MakeLogHeader(a), MakeLogHeader(b));
  EXPECT_TRUE(MakeLogHeader(a).created_at.empty());
  EXPECT_EQ(MakeLogHeader(a).source, "sim");
  b.seed = 2;
  EXPECT_NE(MakeLogHeader(a).uuid, MakeLogHeader(b).uuid);
  b = a;
  b.teams[1].SetTopSpeed(0.4);
  EXPECT_NE(MakeLogHeader(a).uuid, MakeLogHeader(b).uuid);
  b = a;
  b.solo = true;
  EXPECT_NE(MakeLogHeader(a).uuid, MakeLogHeader(b).uuid);
  EXPECT_EQ(MakeLogHeader(b).num_robots(), 1);
  EXPECT_EQ(MakeLogHeader(a).num_robots(), 2);
  EXPECT_EQ(MakeLogHeader(a).team_sides[0], Side::kNegX);
  EXPECT_EQ(MakeLogHeader(a).team_sides[1], Side::kPosX);
}

TEST(RunGame, LogsEveryFrameActionAndEvent) {
  const GameConfig c = Short(20.0);
  const GameResult r = RunGame(c);
  ASSERT_TRUE(r.log);
  const io::GameLog& log = *r.log;
  EXPECT_EQ(r.frames, 1200);
  EXPECT_EQ(log.num_frames(), 1200);
  EXPECT_EQ(log.header, MakeLogHeader(c));
  EXPECT_EQ(r.uuid, log.header.uuid);
  EXPECT_EQ(log.robots.size(), 2400u);
  EXPECT_EQ(log.action.size(), 2400u);
  for (std::int64_t i = 0; i < log.num_frames(); ++i)
    ASSERT_DOUBLE_EQ(log.time[i], static_cast<double>(i) / 60.0);
  // Every action is one of the six (the ASM always selects one).
  for (std::int8_t a : log.action) ASSERT_TRUE(a >= 1 && a <= 6) << int{a};
  // Kick-off at frame 0 by R, the end at the last frame, goals matching the score.
  ASSERT_GE(log.events.size(), 2u);
  EXPECT_EQ(log.events.front(), (io::Event{0, io::EventKind::kKickoff, 0}));
  EXPECT_EQ(log.events.back(), (io::Event{1199, io::EventKind::kEnd, -1}));
  std::array<int, 2> goals{};
  for (std::size_t i = 0; i < log.events.size(); ++i) {
    const io::Event& e = log.events[i];
    if (i > 0) {
      EXPECT_GE(e.frame, log.events[i - 1].frame);
    }
    if (e.kind == io::EventKind::kGoal) ++goals[e.team];
  }
  EXPECT_EQ(goals, r.goals);
  EXPECT_EQ(r.events, log.events);
  // The robots moved, stayed inside the field and goal boxes.
  const FieldGeometry f;
  for (const Pose& p : log.robots) {
    ASSERT_LE(std::abs(p.position.x), f.HalfLength() + f.goal_depth);
    ASSERT_LE(std::abs(p.position.y), f.HalfWidth());
  }
  EXPECT_GT(r.teams[0].distance, 1.0);
  EXPECT_GT(r.teams[1].distance, 1.0);
  std::int64_t frames = 0;
  for (std::int64_t n : r.teams[0].action_frames) frames += n;
  EXPECT_EQ(frames, r.frames);
  EXPECT_EQ(r.teams[0].intervened_frames, 0);  // no model: no intervention
}

TEST(RunGame, SameSeedSameContentOtherSeedOtherGame) {
  const GameResult a = RunGame(Short(15.0, 11));
  const GameResult b = RunGame(Short(15.0, 11));
  const GameResult c = RunGame(Short(15.0, 12));
  EXPECT_EQ(ContentHash(*a.log), ContentHash(*b.log));
  EXPECT_EQ(a.log->robots, b.log->robots);
  EXPECT_NE(ContentHash(*a.log), ContentHash(*c.log));
}

TEST(RunGame, SwappedSidesAreTheMirrorImageOfTheSameGame) {
  // With no camera noise and no placement jitter, the swapped game is the same game rotated by
  // pi: team 0 defends +x and every position is negated.
  GameConfig a = Short(8.0, 5);
  a.referee.placement_jitter = 0.0;  // the jitter is drawn in the field frame: not mirrored
  a.referee.heading_jitter = 0.0;
  GameConfig b = a;
  b.SwapSides();
  const GameResult ra = RunGame(a), rb = RunGame(b);
  EXPECT_EQ(ra.log->header.team_sides[0], Side::kNegX);
  EXPECT_EQ(rb.log->header.team_sides[0], Side::kPosX);
  EXPECT_EQ(rb.log->header.team_sides[1], Side::kNegX);
  EXPECT_NE(ra.uuid, rb.uuid);
  ASSERT_EQ(ra.frames, rb.frames);
  // Box2D's solver is not exactly symmetric under the rotation: a robot's y drifts by the same
  // ~5e-5 m a second in both games instead of opposite ones, so compare the first second at
  // 1 mm, before the two games can drift apart.
  for (std::int64_t f = 0; f < 60; ++f) {
    EXPECT_NEAR(ra.log->ball[f].x, -rb.log->ball[f].x, 1e-3) << "frame " << f;
    for (int k = 0; k < 2; ++k) {
      const Pose& pa = ra.log->robots[2 * f + k];
      const Pose& pb = rb.log->robots[2 * f + k];
      EXPECT_NEAR(pa.position.x, -pb.position.x, 1e-3) << "frame " << f << " robot " << k;
      EXPECT_NEAR(pa.position.y, -pb.position.y, 1e-3) << "frame " << f << " robot " << k;
    }
  }
}

TEST(RunGame, APolicyInterveneForTeamZeroOnly) {
  GameConfig c = Short(20.0);
  c.policy = [](const Scene&, const SituationVector&) { return std::array<double, 2>{1.0, 0.0}; };
  c.policy_name = "always-sweep";
  const GameResult r = RunGame(c);
  EXPECT_GT(r.teams[0].intervened_frames, 0);
  EXPECT_GT(r.teams[0].action_frames[static_cast<int>(agent::ActionId::kSweepBall)], 0);
  EXPECT_EQ(r.teams[1].intervened_frames, 0);
  EXPECT_EQ(r.teams[1].action_frames[static_cast<int>(agent::ActionId::kSweepBall)], 0);
  EXPECT_NE(r.uuid, RunGame(Short(20.0)).uuid);
  EXPECT_NE(r.log->header.notes.find("intervention rule always-sweep"), std::string::npos);
}

TEST(RunGame, SoloPlaysOneRobot) {
  GameConfig c = Short(10.0);
  c.solo = true;
  const GameResult r = RunGame(c);
  EXPECT_EQ(r.log->header.num_robots(), 1);
  EXPECT_EQ(r.log->robots.size(), static_cast<std::size_t>(r.frames));
  EXPECT_GT(r.teams[0].distance, 0.5);
  EXPECT_EQ(r.teams[1].distance, 0.0);
  for (const io::Event& e : r.events)
    if (e.kind == io::EventKind::kKickoff) {
      EXPECT_EQ(e.team, 0);
    }
}

TEST(RunGame, RecordsTheSameLogToFileByteForByte) {
  const fs::path dir = TempDir("record");
  GameConfig c = Short(12.0, 5);
  c.record_path = (dir / "a.h5").string();
  const GameResult r = RunGame(c);
  const io::GameLog read = io::ReadGameLog(c.record_path);
  EXPECT_EQ(read.header, r.log->header);
  EXPECT_EQ(ContentHash(read), ContentHash(*r.log));
  EXPECT_EQ(read.events, r.events);
  // The same seed again, to another file: the same bytes.
  GameConfig c2 = c;
  c2.record_path = (dir / "b.h5").string();
  RunGame(c2);
  EXPECT_EQ(Bytes(c.record_path), Bytes(c2.record_path));
  // An existing file is never replaced without overwrite.
  const std::string before = Bytes(c.record_path);
  GameConfig c3 = c;
  c3.seed = 6;
  EXPECT_THROW(RunGame(c3), DataError);
  EXPECT_EQ(Bytes(c.record_path), before);
  c3.overwrite = true;
  RunGame(c3);
  EXPECT_NE(Bytes(c.record_path), before);
  fs::remove_all(dir);
}

TEST(RunGame, AppendsToACallersWriter) {
  const fs::path dir = TempDir("writer");
  GameConfig c = Short(5.0, 8);
  const std::string path = (dir / "w.h5").string();
  {
    io::GameLogWriter w(path, MakeLogHeader(c));
    c.writer = &w;
    RunGame(c);
    w.Close();
  }
  const io::GameLog read = io::ReadGameLog(path);
  EXPECT_EQ(read.num_frames(), 300);
  EXPECT_EQ(read.events.back().kind, io::EventKind::kEnd);
  fs::remove_all(dir);
}

TEST(TrainingGame, VariesTheOpponentFromGameToGame) {
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 8; ++i) {
    const GameConfig c = TrainingGame(FieldGeometry{}, 42, i, 60.0);
    std::string why;
    EXPECT_TRUE(c.IsValid(&why)) << why;
    EXPECT_EQ(c.seed, TrainingGameSeed(42, i));
    seeds.insert(c.seed);
    EXPECT_FALSE(c.model);
    EXPECT_DOUBLE_EQ(c.referee.duration, 60.0);
    // R stays the same; O alternates a fast and a slow team with its own style.
    EXPECT_DOUBLE_EQ(c.teams[0].robot.max_wheel_speed, GameConfig{}.teams[0].robot.max_wheel_speed);
    if (i % 2 == 0) {
      EXPECT_GE(c.teams[1].robot.max_wheel_speed, 0.75);
    } else {
      EXPECT_LE(c.teams[1].robot.max_wheel_speed, 0.45);
    }
    EXPECT_GE(c.teams[1].agent.aggression, 0.1);
    EXPECT_LE(c.teams[1].agent.aggression, 0.9);
  }
  EXPECT_EQ(seeds.size(), 8u);
  EXPECT_NE(TrainingGame(FieldGeometry{}, 42, 0, 60).teams[1].agent.aggression,
            TrainingGame(FieldGeometry{}, 43, 0, 60).teams[1].agent.aggression);
  EXPECT_EQ(TrainingGameSeed(1, 0), TrainingGameSeed(1, 0));
  EXPECT_NE(TrainingGameSeed(1, 0), TrainingGameSeed(2, 0));
}

TEST(RunGame, RealGamesScoreAndNobodyStaysStuck) {
  // Two minutes each of a fast and a slow opponent: goals get scored and every robot keeps
  // moving (no robot stands still for more than 20 s outside kick-off pauses).
  int goals = 0;
  for (int i = 0; i < 2; ++i) {
    GameConfig c = TrainingGame(FieldGeometry{}, 9, i, 120.0);
    c.keep_log = true;
    const GameResult r = RunGame(c);
    goals += r.goals[0] + r.goals[1];
    const io::GameLog& log = *r.log;
    for (int k = 0; k < 2; ++k) {
      std::int64_t still_since = 0;
      for (std::int64_t f = 1; f < log.num_frames(); ++f) {
        if (Distance(log.robot(f, k).position, log.robot(still_since, k).position) > 0.02)
          still_since = f;
        ASSERT_LT(f - still_since, 20 * 60) << "game " << i << " robot " << k << " frame " << f;
      }
    }
  }
  EXPECT_GT(goals, 0);
}

}  // namespace
}  // namespace soty::game

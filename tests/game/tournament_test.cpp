#include "soty/game/tournament.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/io/model_file.hpp"

namespace soty::game {
namespace {

// The paper's Table 1 kind of result: five games, R 9 : O 5.
const std::vector<GameScore> kFive{{2, 1}, {1, 1}, {3, 0}, {1, 2}, {2, 1}};

TEST(TournamentJson, HasTheFields) {
  TournamentInfo info;
  info.model_path = "models/a \"b\".h5";
  info.seed = 42;
  const std::string j = TournamentJson(kFive, ComputeStats(kFive), info);
  EXPECT_EQ(j.front(), '{');
  EXPECT_EQ(j.back(), '}');
  EXPECT_NE(j.find("\"games\": [{\"home\": 2, \"away\": 1}, {\"home\": 1, \"away\": 1}"),
            std::string::npos)
      << j;
  EXPECT_NE(j.find("\"mean_goal_difference\": 0.8"), std::string::npos) << j;
  EXPECT_NE(j.find("\"ci95\": [-1.04"), std::string::npos) << j;
  EXPECT_NE(j.find("\"model\": \"models/a \\\"b\\\".h5\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"seed\": 42"), std::string::npos) << j;
  EXPECT_NE(j.find("\"wins\": 3, \"draws\": 1, \"losses\": 1"), std::string::npos) << j;
  const std::vector<GameScore> one{{3, 1}};
  const std::string j1 = TournamentJson(one, ComputeStats(one), TournamentInfo{});
  EXPECT_NE(j1.find("\"ci95\": null"), std::string::npos) << j1;
  EXPECT_NE(j1.find("\"model\": null"), std::string::npos) << j1;
  // The whole line for one game. Numbers are nlohmann-json's: a double that holds a whole
  // number prints with ".0" (minutes, the mean); the hand-written emitter before it printed "5".
  EXPECT_EQ(j1,
            "{\"model\": null, \"policy\": null, \"seed\": 0, \"minutes\": 5.0, \"solo\": false, "
            "\"field\": \"mirosot96\", \"games\": [{\"home\": 3, \"away\": 1}], \"num_games\": 1, "
            "\"wins\": 1, \"draws\": 0, \"losses\": 0, \"goals_for\": 3, \"goals_against\": 1, "
            "\"mean_goal_difference\": 2.0, \"sd_goal_difference\": null, \"ci95\": null, "
            "\"ci95_defined\": false}");
  info.logs = {"d/game-000.h5", "d/game-001.h5"};
  EXPECT_NE(TournamentJson(kFive, ComputeStats(kFive), info)
                .find("\"logs\": [\"d/game-000.h5\", \"d/game-001.h5\"]}"),
            std::string::npos);
}

TEST(GameSeed, DistinctAndStable) {
  std::set<std::uint64_t> seeds;
  for (int i = 0; i < 1000; ++i) seeds.insert(GameSeed(7, i));
  EXPECT_EQ(seeds.size(), 1000u);
  EXPECT_EQ(GameSeed(7, 3), GameSeed(7, 3));
  EXPECT_NE(GameSeed(7, 3), GameSeed(8, 3));
}

// A fake game: the score is a function of the seed only.
GameScore FakeGame(int, std::uint64_t seed) {
  return {static_cast<int>(seed % 5), static_cast<int>((seed >> 8) % 4)};
}

TEST(RunGames, SameResultsWhateverTheThreads) {
  RunGamesOptions o;
  o.num_games = 37;
  o.seed = 11;
  o.threads = 1;
  const std::vector<GameScore> one = RunGames(o, FakeGame);
  o.threads = 2;
  const std::vector<GameScore> two = RunGames(o, FakeGame);
  o.threads = 5;
  const std::vector<GameScore> five = RunGames(o, FakeGame);
  ASSERT_EQ(one.size(), 37u);
  EXPECT_EQ(one, two);
  EXPECT_EQ(one, five);
  for (int i = 0; i < 37; ++i) EXPECT_EQ(one[i], FakeGame(i, GameSeed(11, i)));
}

TEST(RunGames, ReportsProgressPerGame) {
  std::vector<long long> done;
  SetProgressSink([&](const ProgressEvent& e) {
    EXPECT_EQ(e.total, 6);
    done.push_back(e.done);
  });
  RunGamesOptions o;
  o.num_games = 6;
  o.threads = 3;
  RunGames(o, FakeGame);
  SetProgressSink(nullptr);
  EXPECT_EQ(done, (std::vector<long long>{1, 2, 3, 4, 5, 6}));
}

TEST(RunGames, RethrowsTheLowestFailingGame) {
  RunGamesOptions o;
  o.num_games = 8;
  o.threads = 2;
  auto play = [](int i, std::uint64_t) -> GameScore {
    if (i == 3) throw DataError("game3.h5", "ball", "bad");
    return {};
  };
  EXPECT_THROW(RunGames(o, play), DataError);
}

TEST(RunGames, RejectsBadOptions) {
  RunGamesOptions o;
  std::string why;
  o.num_games = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`games`"), std::string::npos);
  EXPECT_THROW(RunGames(o, FakeGame), UsageError);
  o.num_games = 2;
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`threads`"), std::string::npos);
}

TEST(TournamentOptions, Validation) {
  TournamentOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.games = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`games`"), std::string::npos);
  o = {};
  o.minutes = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`minutes`"), std::string::npos);
  o = {};
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.field = "moon";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`field`"), std::string::npos);
  o = {};
  o.make_policy = [](const FieldGeometry&, Side) {
    return agent::InterventionPolicy(
        [](const Scene&, const SituationVector&) { return std::array<double, 2>{}; });
  };
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.model_path = "models/default.h5";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`teacher`"), std::string::npos);
  o = {};
  o.position_noise = -1;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.games = 0;
  EXPECT_THROW(RunTournament(o), UsageError);
}

TEST(TournamentGame, ConfigOfEachGame) {
  TournamentOptions o;
  o.games = 12;
  o.minutes = 2;
  o.seed = 99;
  o.record_dir = "out";
  o.field = "vss3v3";
  const GameConfig g0 = TournamentGame(o, std::nullopt, 0);
  const GameConfig g1 = TournamentGame(o, std::nullopt, 1);
  EXPECT_EQ(g0.seed, GameSeed(99, 0));
  EXPECT_EQ(g1.seed, GameSeed(99, 1));
  EXPECT_DOUBLE_EQ(g0.referee.duration, 120.0);
  EXPECT_EQ(g0.world.field.name, "vss3v3");
  // One log namer for soty-record and soty-play: RecordPath, from game-000.h5.
  EXPECT_EQ(g0.record_path, RecordPath("out", 0, 12));
  EXPECT_EQ(g0.record_path, (std::filesystem::path("out") / "game-000.h5").string());
  EXPECT_EQ(g1.record_path, (std::filesystem::path("out") / "game-001.h5").string());
  EXPECT_EQ(g0.referee.first_kickoff_team, 0);
  EXPECT_EQ(g1.referee.first_kickoff_team, 1);
  EXPECT_FALSE(g0.model.has_value());
  EXPECT_DOUBLE_EQ(g0.world.position_noise, o.position_noise);
  std::string why;
  EXPECT_TRUE(g0.IsValid(&why)) << why;
  EXPECT_EQ(RecordPath("d", 41, 1000), (std::filesystem::path("d") / "game-041.h5").string());
  EXPECT_EQ(RecordPath("d", 41, 1001), (std::filesystem::path("d") / "game-0041.h5").string());
}

// A rule given as make_policy is made for each game with that game's field and R's side
// (the teacher played live must judge the field it plays on, from R's own goal).
// Issue 13: Box2D favours the body created first (tests/sim/body_order_test.cpp), which gave
// the plain ASM on team 0 +0.86 goals a game over itself on team 1 under 5 mm camera noise.
// A tournament gives each team the first body in half the games, crossed with the first
// kick-off, so each block of four games has all four combinations.
TEST(TournamentGame, BodyOrderAndFirstKickoffAreBalanced) {
  TournamentOptions o;
  o.games = 8;
  int count[2][2] = {};
  for (int i = 0; i < o.games; ++i) {
    const GameConfig g = TournamentGame(o, std::nullopt, i);
    ASSERT_TRUE(g.first_body_team == 0 || g.first_body_team == 1);
    ++count[g.first_body_team][g.referee.first_kickoff_team];
  }
  for (int b = 0; b < 2; ++b)
    for (int k = 0; k < 2; ++k) EXPECT_EQ(count[b][k], 2) << "first body " << b << ", kick-off " << k;
  o.solo = true;  // alone, there is nothing to balance
  EXPECT_EQ(TournamentGame(o, std::nullopt, 2).first_body_team, 0);
}

// The order is part of the game (a new UUID), but the default keeps the old UUIDs.
TEST(TournamentGame, BodyOrderChangesTheGameOnlyWhenReversed) {
  GameConfig c;
  Hasher a, b, r;
  c.Hash(a);
  c.first_body_team = 0;
  c.Hash(b);
  EXPECT_EQ(a.value(), b.value());
  c.first_body_team = 1;
  c.Hash(r);
  EXPECT_NE(a.value(), r.value());
  std::string why;
  EXPECT_TRUE(c.IsValid(&why)) << why;
  c.first_body_team = 2;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("first_body_team"), std::string::npos);
}

TEST(TournamentGame, RuleIsMadeForTheGamesFieldAndRsSide) {
  TournamentOptions o;
  o.field = "vss3v3";
  std::vector<std::pair<std::string, Side>> made;
  o.make_policy = [&](const FieldGeometry& f, Side side) {
    made.emplace_back(f.name, side);
    return agent::InterventionPolicy(
        [](const Scene&, const SituationVector&) { return std::array<double, 2>{}; });
  };
  const GameConfig g0 = TournamentGame(o, std::nullopt, 0);
  const GameConfig g1 = TournamentGame(o, std::nullopt, 1);
  ASSERT_EQ(made.size(), 2u);
  EXPECT_EQ(made[0].first, "vss3v3");
  EXPECT_EQ(made[0].second, g0.teams[0].agent.side);
  EXPECT_EQ(made[1].second, g1.teams[0].agent.side);
  EXPECT_TRUE(static_cast<bool>(g0.policy));
}

class ModelFileTest : public ::testing::Test {
 protected:
  bool name_outputs_ = true;  // name a 2-output model's outputs sweep_ball and block
  std::string Write(const std::vector<int>& sizes) {
    nn::Model m;
    m.uuid = "00000000-0000-8000-8000-000000000002";
    m.net = nn::Mlp::Random(sizes, 1.0, 3);
    m.norm.mean.assign(sizes.front(), 0.0);
    m.norm.scale.assign(sizes.front(), 1.0);
    for (int i = 0; i < sizes.front(); ++i) m.feature_names.push_back("f" + std::to_string(i));
    for (int i = 0; i < sizes.back(); ++i) m.output_names.push_back("o" + std::to_string(i));
    if (sizes.back() == 2 && name_outputs_) m.output_names = {"sweep_ball", "block"};
    const std::string path = (dir_ / ("m" + std::to_string(sizes.front()) + "_" +
                                      std::to_string(sizes.back()) + ".h5"))
                                 .string();
    io::WriteModel(path, m);
    return path;
  }
  test::TempDir tmp_;
  const std::filesystem::path& dir_ = tmp_.dir();
};

TEST_F(ModelFileTest, LoadsTheRightShapeAndRefusesOthers) {
  // Outputs that do not say which is sweep_ball and which is block cannot drive the player.
  name_outputs_ = false;
  try {
    LoadInterventionModel(Write({10, 12, 6, 2}));
    ADD_FAILURE() << "accepted unnamed outputs";
  } catch (const DataError& e) {
    EXPECT_EQ(e.field(), "output_names");
  }
  name_outputs_ = true;
  const nn::Model ok = LoadInterventionModel(Write({10, 12, 6, 2}));
  EXPECT_EQ(ok.net.layer_sizes(), (std::vector<int>{10, 12, 6, 2}));
  EXPECT_EQ(LoadInterventionModel(Write({10, 4, 2})).net.num_inputs(), 10);
  // Three outputs are a class set of three, but o0, o1, o2 name no known class.
  try {
    LoadInterventionModel(Write({10, 12, 6, 3}));
    ADD_FAILURE() << "accepted outputs of unknown classes";
  } catch (const DataError& e) {
    EXPECT_EQ(e.field(), "output_names");
  }
  for (const std::vector<int>& bad : {std::vector<int>{9, 12, 6, 2}, {10, 12, 6, 6}}) {
    const std::string path = Write(bad);
    try {
      LoadInterventionModel(path);
      ADD_FAILURE() << "accepted " << path;
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), path);
      EXPECT_EQ(e.field(), "layer_sizes");
    }
  }
  try {
    LoadInterventionModel((dir_ / "none.h5").string());
    ADD_FAILURE() << "accepted a missing file";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no such file"), std::string::npos);
  }
  const std::string junk = (dir_ / "junk.h5").string();
  std::ofstream(junk) << "junk";
  EXPECT_THROW(LoadInterventionModel(junk), DataError);
  EXPECT_THROW(LoadInterventionModel(dir_.string()), DataError);
}

// Real games (short): the same results on 1 and 2 threads, and different seeds differ.
TEST(RunTournament, ThreadsDoNotChangeRealGames) {
  TournamentOptions o;
  o.games = 4;
  o.minutes = 0.5;
  o.seed = 21;
  o.threads = 1;
  const TournamentResult a = RunTournament(o);
  o.threads = 2;
  const TournamentResult b = RunTournament(o);
  EXPECT_EQ(a.games, b.games);
  EXPECT_EQ(a.stats.goals_for, b.stats.goals_for);
  EXPECT_DOUBLE_EQ(a.game_seconds, 4 * 30.0);
  for (int i = 0; i < 4; ++i) {
    const GameResult r = RunGame(TournamentGame(o, std::nullopt, i));
    EXPECT_EQ(a.games[i], (GameScore{r.goals[0], r.goals[1]})) << "game " << i;
  }
}

}  // namespace
}  // namespace soty::game

#include "soty/game/tournament.hpp"

#include <cmath>
#include <numbers>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/io/model_file.hpp"

namespace soty::game {
namespace {

void ExpectClose(double actual, double expected, double rel_tol) {
  EXPECT_NEAR(actual, expected, rel_tol * std::max(1.0, std::abs(expected)))
      << "expected " << expected;
}

// Reference values of t quantiles (tables / R's qt() to 7 significant digits).
TEST(StudentT, QuantileMatchesTables) {
  struct Case {
    double p, dof, t;
  };
  const Case cases[] = {
      {0.975, 1, 12.7062047}, {0.975, 2, 4.3026527},  {0.975, 4, 2.7764451},
      {0.975, 10, 2.2281389}, {0.975, 30, 2.0422725}, {0.975, 199, 1.9719565},
      {0.95, 5, 2.0150484},   {0.995, 3, 5.8409093},  {0.9, 20, 1.3253407},
      {0.999, 2, 22.3271248}, {0.6, 7, 0.2631669},    {0.975, 1000, 1.9623391},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE("p=" + std::to_string(c.p) + " dof=" + std::to_string(c.dof));
    ExpectClose(StudentTQuantile(c.p, c.dof), c.t, 2e-7);
  }
}

TEST(StudentT, QuantileMatchesClosedForms) {
  // dof 1 (Cauchy): tan(pi (p - 1/2)); dof 2: (2p - 1) / sqrt(2 p (1 - p)).
  for (double p : {0.51, 0.6, 0.75, 0.9, 0.975, 0.99, 0.9999}) {
    ExpectClose(StudentTQuantile(p, 1), std::tan(std::numbers::pi * (p - 0.5)), 1e-10);
    ExpectClose(StudentTQuantile(p, 2), (2 * p - 1) / std::sqrt(2 * p * (1 - p)), 1e-10);
  }
}

TEST(StudentT, QuantileIsSymmetricAndTendsToNormal) {
  EXPECT_EQ(StudentTQuantile(0.5, 9), 0.0);
  ExpectClose(StudentTQuantile(0.025, 4), -2.7764451, 2e-7);
  // Very many degrees of freedom: the normal quantile 1.959964.
  ExpectClose(StudentTQuantile(0.975, 1e7), 1.9599640, 1e-6);
}

TEST(StudentT, CdfInvertsQuantile) {
  for (double dof : {1.0, 2.5, 4.0, 17.0, 199.0}) {
    for (double p : {0.001, 0.05, 0.3, 0.7, 0.975, 0.999}) {
      ExpectClose(StudentTCdf(StudentTQuantile(p, dof), dof), p, 1e-10);
    }
  }
}

TEST(IncompleteBeta, KnownValues) {
  // I_x(1, 1) = x; I_x(a, 1) = x^a; I_x(1, b) = 1 - (1 - x)^b; I_0.5(a, a) = 0.5.
  for (double x : {0.1, 0.37, 0.5, 0.9}) {
    ExpectClose(RegularizedIncompleteBeta(x, 1, 1), x, 1e-13);
    ExpectClose(RegularizedIncompleteBeta(x, 3.5, 1), std::pow(x, 3.5), 1e-12);
    ExpectClose(RegularizedIncompleteBeta(x, 1, 2.5), 1 - std::pow(1 - x, 2.5), 1e-12);
  }
  ExpectClose(RegularizedIncompleteBeta(0.5, 7.3, 7.3), 0.5, 1e-12);
  EXPECT_EQ(RegularizedIncompleteBeta(0.0, 2, 3), 0.0);
  EXPECT_EQ(RegularizedIncompleteBeta(1.0, 2, 3), 1.0);
}

TEST(EstimateMean, HandWorkedInterval) {
  // Differences 1, -1, 3, 0, 2: mean 1, sd sqrt(2.5), se sqrt(0.5), t_{.975,4} = 2.7764451.
  const std::vector<double> d{1, -1, 3, 0, 2};
  const MeanEstimate e = EstimateMean(d);
  EXPECT_EQ(e.n, 5);
  ExpectClose(e.mean, 1.0, 1e-14);
  ExpectClose(e.stddev, std::sqrt(2.5), 1e-14);
  ExpectClose(e.std_error, std::sqrt(0.5), 1e-14);
  ASSERT_TRUE(e.ci.has_value());
  ExpectClose(e.ci->low, 1.0 - 2.7764451 * std::sqrt(0.5), 1e-7);
  ExpectClose(e.ci->high, 1.0 + 2.7764451 * std::sqrt(0.5), 1e-7);
}

TEST(EstimateMean, OneSampleHasNoInterval) {
  const std::vector<double> d{2};
  const MeanEstimate e = EstimateMean(d);
  EXPECT_EQ(e.mean, 2.0);
  EXPECT_FALSE(e.ci.has_value());
}

TEST(EstimateMean, ConstantSampleHasZeroWidth) {
  const std::vector<double> d{1, 1, 1};
  const MeanEstimate e = EstimateMean(d);
  ASSERT_TRUE(e.ci.has_value());
  EXPECT_EQ(e.ci->low, 1.0);
  EXPECT_EQ(e.ci->high, 1.0);
}

// The paper's Table 1 kind of result: five games, R 9 : O 5.
const std::vector<GameScore> kFive{{2, 1}, {1, 1}, {3, 0}, {1, 2}, {2, 1}};

TEST(ComputeStats, CountsAndGoals) {
  const TournamentStats s = ComputeStats(kFive);
  EXPECT_EQ(s.games, 5);
  EXPECT_EQ(s.wins, 3);
  EXPECT_EQ(s.draws, 1);
  EXPECT_EQ(s.losses, 1);
  EXPECT_EQ(s.goals_for, 9);
  EXPECT_EQ(s.goals_against, 5);
  // Differences 1, 0, 3, -1, 1: mean 0.8, sd sqrt(2.2).
  ExpectClose(s.goal_difference.mean, 0.8, 1e-14);
  ExpectClose(s.goal_difference.stddev, std::sqrt(2.2), 1e-14);
  ASSERT_TRUE(s.goal_difference.ci);
  const double half = 2.7764451 * std::sqrt(2.2 / 5);
  ExpectClose(s.goal_difference.ci->low, 0.8 - half, 1e-7);
  ExpectClose(s.goal_difference.ci->high, 0.8 + half, 1e-7);
}

TEST(FormatScoreTable, LaysOutLikeTable1) {
  const std::string t = FormatScoreTable(kFive);
  EXPECT_EQ(t,
            "Game | 1 2 3 4 5 | Total\n"
            "-----+-----------+------\n"
            "R    | 2 1 3 1 2 |     9\n"
            "O    | 1 1 0 2 1 |     5\n");
}

TEST(FormatScoreTable, ManyGamesShowsFirstColumnsAndTotal) {
  std::vector<GameScore> games;
  for (int i = 0; i < 25; ++i) games.push_back({i % 3, 1});
  const std::string t = FormatScoreTable(games, 10);
  // Header: games 1..10, an ellipsis, the total.
  EXPECT_NE(t.find("Game | 1 2 3 4 5 6 7 8 9 10 ... | Total"), std::string::npos) << t;
  EXPECT_EQ(t.find(" 11 "), std::string::npos) << t;
  // Totals over all 25 games: sum of i%3 = 8*(0+1+2) + (0) = 24, away 25.
  EXPECT_NE(t.find("R    | 0 1 2 0 1 2 0 1 2  0 ... |    24"), std::string::npos) << t;
  EXPECT_NE(t.find("O    | 1 1 1 1 1 1 1 1 1  1 ... |    25"), std::string::npos) << t;
  EXPECT_NE(t.find("first 10 of 25 games shown"), std::string::npos) << t;
}

TEST(FormatStats, MentionsEverything) {
  const std::string s = FormatStats(ComputeStats(kFive));
  EXPECT_NE(s.find("R won 3, drew 1, lost 1"), std::string::npos) << s;
  EXPECT_NE(s.find("R 9 : O 5"), std::string::npos) << s;
  EXPECT_NE(s.find("+0.800"), std::string::npos) << s;
  EXPECT_NE(s.find("95% CI [-1.042, +2.642]"), std::string::npos) << s;
  const std::vector<GameScore> one{{3, 1}};
  EXPECT_NE(FormatStats(ComputeStats(one)).find("undefined"), std::string::npos);
}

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
}

TEST(JsonString, Escapes) {
  EXPECT_EQ(JsonString("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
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
  EXPECT_NE(why.find("--games"), std::string::npos);
  EXPECT_THROW(RunGames(o, FakeGame), UsageError);
  o.num_games = 2;
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("--threads"), std::string::npos);
}

TEST(TournamentOptions, Validation) {
  TournamentOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.games = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("--games"), std::string::npos);
  o = {};
  o.minutes = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("--minutes"), std::string::npos);
  o = {};
  o.threads = 0;
  EXPECT_FALSE(o.IsValid(&why));
  o = {};
  o.field = "moon";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("--field"), std::string::npos);
  o = {};
  o.make_policy = [] {
    return agent::InterventionPolicy(
        [](const Scene&, const SituationVector&) { return std::array<double, 2>{}; });
  };
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.model_path = "models/default.h5";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("--teacher"), std::string::npos);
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
  EXPECT_EQ(g0.record_path, (std::filesystem::path("out") / "game-001.h5").string());
  EXPECT_EQ(g1.record_path, (std::filesystem::path("out") / "game-002.h5").string());
  EXPECT_EQ(g0.referee.first_kickoff_team, 0);
  EXPECT_EQ(g1.referee.first_kickoff_team, 1);
  EXPECT_FALSE(g0.model.has_value());
  EXPECT_DOUBLE_EQ(g0.world.position_noise, o.position_noise);
  std::string why;
  EXPECT_TRUE(g0.IsValid(&why)) << why;
  EXPECT_EQ(TournamentLogPath("d", 41, 1000), (std::filesystem::path("d") / "game-0042.h5").string());
}

class ModelFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("soty_tournament_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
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
  std::filesystem::path dir_;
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
  for (const std::vector<int>& bad : {std::vector<int>{9, 12, 6, 2}, {10, 12, 6, 3}}) {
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
    EXPECT_NE(std::string(e.what()).find("not found"), std::string::npos);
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

// The stats module: Student's t, the mean with its confidence interval, score statistics, the
// Table-1 score table and summary, and the JSON printer.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "soty/stats/json.hpp"
#include "soty/stats/scores.hpp"
#include "soty/stats/student_t.hpp"

namespace soty::stats {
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

TEST(JsonString, Escapes) {
  EXPECT_EQ(JsonString("a\"b\\c\n\x01"), "\"a\\\"b\\\\c\\n\\u0001\"");
}

TEST(JsonLine, OneLineWithSpacesInInsertionOrder) {
  Json j;
  j["b"] = 1;
  j["a"] = Json::array({1.5, "x", nullptr, true});
  j["o"] = {{"k", std::nan("")}};
  j["e"] = Json::object();
  EXPECT_EQ(JsonLine(j), "{\"b\": 1, \"a\": [1.5, \"x\", null, true], \"o\": {\"k\": null}, \"e\": {}}");
  EXPECT_EQ(JsonLine(Json::array()), "[]");
  // Doubles print in the shortest form that reads back exactly.
  EXPECT_EQ(JsonLine(Json(0.1)), "0.1");
  EXPECT_EQ(JsonLine(Json(1.0 / 3.0)), "0.3333333333333333");
}

}  // namespace
}  // namespace soty::stats

// Strategies, areas and the strategy database: the shipped files parse, areas hold the points
// they should on both presets and for both sides, bad files name the file and the field.
#include <gtest/gtest.h>

#include <string>

#include "common/test_util.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/strategy.hpp"

namespace soty::team {
namespace {

const char* kPath = "bad-strategies.json";

std::string OneStrategy(const std::string& robots) {
  return R"({"format": "soty-strategies-1", "strategies": [{"name": "x", "robots": [)" + robots +
         "]}]}";
}
const std::string kKeeper =
    R"({"role": "goal-keeper", "area": {"rects": [[-0.5, -0.3, -0.3, 0.3]], "home": [-0.45, 0]}})";
const std::string kStriker =
    R"({"role": "striker", "area": {"rects": [[-0.1, 0.5, -0.5, 0.5]], "home": [0.1, 0]}})";

TEST(Strategies, BuiltinHasThePapersThree) {
  const StrategyBook& book = BuiltinStrategies();
  ASSERT_EQ(book.strategies.size(), 3u);
  const Strategy* s300 = book.Find("3-0-0");
  const Strategy* s111 = book.Find("1-1-1");
  const Strategy* s021 = book.Find("0-2-1");
  ASSERT_TRUE(s300 && s111 && s021);
  for (const RobotRole& r : s300->robots) EXPECT_EQ(r.role, Role::kStriker);
  EXPECT_EQ(s300->GoalKeeper(), -1);
  // The goal-keeper is the last robot (id K-1: the referee places it in goal at restarts),
  // the striker the first (id 0: the referee's taker).
  EXPECT_EQ(s111->robots[2].role, Role::kGoalKeeper);
  EXPECT_EQ(s111->robots[1].role, Role::kDefender);
  EXPECT_EQ(s111->robots[0].role, Role::kStriker);
  EXPECT_EQ(s021->robots[0].role, Role::kDefender);
  EXPECT_EQ(s021->robots[1].role, Role::kDefender);
  EXPECT_EQ(s021->GoalKeeper(), 2);
  EXPECT_EQ(book.Find("2-1-0"), nullptr);
}

TEST(Strategies, EveryPointOfTheFieldIsInSomeAreaOf111And300) {
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    for (const char* name : {"1-1-1", "3-0-0"}) {
      const Strategy& s = *BuiltinStrategies().Find(name);
      for (Side side : {Side::kNegX, Side::kPosX}) {
        for (double u = -0.5; u <= 0.5; u += 0.05) {
          for (double v = -0.49; v <= 0.49; v += 0.07) {
            const Vec2 p = FromFractions(f, side, {u, v});
            bool any = false;
            for (const RobotRole& r : s.robots) any = any || InArea(f, side, r.area, p);
            EXPECT_TRUE(any) << name << " " << f.name << " u " << u << " v " << v;
          }
        }
      }
    }
  }
}

TEST(Areas, MembershipFollowsTheTeamsSide) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  const Strategy& s = *BuiltinStrategies().Find("1-1-1");
  const Area& keeper = s.robots[2].area;
  const Area& striker = s.robots[0].area;
  // In front of the -x goal: the goal-keeper's area of the team defending -x, not of the other.
  const Vec2 near_neg_goal{-0.6, 0.05};
  EXPECT_TRUE(InArea(f, Side::kNegX, keeper, near_neg_goal));
  EXPECT_FALSE(InArea(f, Side::kPosX, keeper, near_neg_goal));
  EXPECT_FALSE(InArea(f, Side::kNegX, striker, near_neg_goal));
  EXPECT_TRUE(InArea(f, Side::kPosX, striker, near_neg_goal));
  // Inside the own goal box (past the goal line): still the goal-keeper's area.
  EXPECT_TRUE(InArea(f, Side::kNegX, keeper, {-0.70, 0.0}));
  EXPECT_TRUE(InArea(f, Side::kPosX, keeper, {0.70, 0.0}));
  // Home spots are inside their areas and mirror with the side.
  for (const RobotRole& r : s.robots) {
    for (Side side : {Side::kNegX, Side::kPosX}) {
      EXPECT_TRUE(InArea(f, side, r.area, HomeSpot(f, side, r.area)));
    }
    const Vec2 a = HomeSpot(f, Side::kNegX, r.area);
    const Vec2 b = HomeSpot(f, Side::kPosX, r.area);
    EXPECT_NEAR(a.x, -b.x, 1e-12);
    EXPECT_NEAR(a.y, -b.y, 1e-12);
  }
  // Fractions scale with the preset.
  const FieldGeometry v = FieldGeometry::Vss3v3();
  EXPECT_NEAR(HomeSpot(v, Side::kNegX, keeper).x, -0.46 * v.length, 1e-12);
  const Vec2 uv = ToFractions(v, Side::kPosX, {0.3, -0.2});
  EXPECT_NEAR(uv.x, -0.3 / v.length, 1e-12);
  EXPECT_NEAR(uv.y, 0.2 / v.width, 1e-12);
}

TEST(Strategies, BadFilesNameTheFileAndTheField) {
  using test::ExpectDataError;
  auto parse = [](const std::string& text) { return [text] { ParseStrategies(text, kPath); }; };
  ExpectDataError(parse("{"), kPath, "/", "not valid JSON");
  ExpectDataError(parse(R"({"format": "x", "strategies": []})"), kPath, "/format");
  ExpectDataError(parse(R"({"format": "soty-strategies-1"})"), kPath, "/strategies", "missing");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kStriker)), kPath, "/strategies/0/robots",
                  "has 2 robots, the team has 3");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kStriker + "," +
                                    R"({"role": "libero", "area": {"rects": [[0, 0.5, 0, 0.5]], "home": [0.1, 0.1]}})")),
                  kPath, "/strategies/0/robots/2/role", "libero");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kStriker + "," +
                                    R"({"role": "striker", "area": {"rects": [[0, 0.7, 0, 0.5]], "home": [0.1, 0.1]}})")),
                  kPath, "/strategies/0/robots/2/area/rects/0", "[-0.5, 0.5]");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kStriker + "," +
                                    R"({"role": "striker", "area": {"rects": [[0, 0.5, 0, 0.5]], "home": [-0.1, 0.1]}})")),
                  kPath, "/strategies/0/robots/2/area/home", "outside its area");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kKeeper + "," + kStriker)), kPath,
                  "/strategies/0/robots", "more than one goal-keeper");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kStriker + "," +
                                    R"({"role": "striker", "arae": {}})")),
                  kPath, "/strategies/0/robots/2/arae", "not a known field");
  ExpectDataError(parse(OneStrategy(kKeeper + "," + kStriker + "," +
                                    R"({"role": "striker", "area": {"rects": [[0, "a", 0, 0.5]], "home": [0.1, 0.1]}})")),
                  kPath, "/strategies/0/robots/2/area/rects/0/1", "must be a number");
  // A good one parses.
  const StrategyBook ok = ParseStrategies(OneStrategy(kKeeper + "," + kStriker + "," + kStriker), kPath);
  EXPECT_EQ(ok.strategies.at(0).robots.size(), 3u);
  // A missing file.
  ExpectDataError([] { ReadStrategies("/nonexistent/strategies.json"); },
                  "/nonexistent/strategies.json", "", "cannot be opened");
}

TEST(StrategyDatabase, ChoosesByOpponentImportanceAndScore) {
  const StrategyDatabase& db = BuiltinStrategyDatabase();
  auto choose = [&](OpponentKind o, Importance i, int diff) {
    return db.Choose({o, i, diff}).strategy;
  };
  EXPECT_EQ(choose(OpponentKind::kWeak, Importance::kHigh, -3), "3-0-0");
  EXPECT_EQ(choose(OpponentKind::kWeak, Importance::kLow, 2), "3-0-0");
  EXPECT_EQ(choose(OpponentKind::kSlow, Importance::kHigh, 1), "0-2-1");
  EXPECT_EQ(choose(OpponentKind::kSlow, Importance::kHigh, 0), "1-1-1");
  EXPECT_EQ(choose(OpponentKind::kFast, Importance::kLow, 0), "0-2-1");
  EXPECT_EQ(choose(OpponentKind::kFast, Importance::kLow, -1), "1-1-1");
  EXPECT_EQ(choose(OpponentKind::kSlow, Importance::kLow, 5), "1-1-1");
}

TEST(StrategyDatabase, BadFilesNameTheFileAndTheField) {
  using test::ExpectDataError;
  const StrategyBook& book = BuiltinStrategies();
  const char* path = "bad-database.json";
  auto parse = [&](const std::string& rules) {
    return [&book, path, rules] {
      ParseStrategyDatabase(R"({"format": "soty-strategy-database-1", "rules": [)" + rules + "]}",
                            path, book);
    };
  };
  ExpectDataError(parse(R"({"when": {}, "strategy": "4-4-2"})"), path, "/rules/0/strategy",
                  "4-4-2");
  ExpectDataError(parse(R"({"when": {"opponent": ["strong"]}, "strategy": "1-1-1"}, {"when": {}, "strategy": "1-1-1"})"),
                  path, "/rules/0/when/opponent/0", "strong");
  ExpectDataError(parse(R"({"when": {"opponent": ["weak"]}, "strategy": "3-0-0"})"), path,
                  "/rules/0/when", "last rule must have no condition");
  ExpectDataError(parse(R"({"when": {"min_score_difference": 1.5}, "strategy": "1-1-1"}, {"when": {}, "strategy": "1-1-1"})"),
                  path, "/rules/0/when/min_score_difference", "integer");
  ExpectDataError(parse(R"({"when": {"importance": ["huge"]}, "strategy": "1-1-1"}, {"when": {}, "strategy": "1-1-1"})"),
                  path, "/rules/0/when/importance/0");
  ExpectDataError(parse(R"({"strategy": "1-1-1"})"), path, "/rules/0/when", "missing");
}

}  // namespace
}  // namespace soty::team

// Set plays: the shipped file parses with a play for every restart, rule selection (taker,
// then "any"), the robot each move belongs to, the points, and bad files.
#include <gtest/gtest.h>

#include <string>

#include "common/test_util.hpp"
#include "soty/team/set_plays.hpp"

namespace soty::team {
namespace {

TEST(SetPlays, BuiltinAnswersEveryRestart) {
  const SetPlayBook& book = BuiltinSetPlays();
  for (RestartKind r : {RestartKind::kKickoff, RestartKind::kPenaltyKick, RestartKind::kFreeKick, RestartKind::kFreeBall,
                    RestartKind::kGoalKick}) {
    for (Taker t : {Taker::kUs, Taker::kThem}) {
      EXPECT_NE(book.Select(r, t), nullptr) << RestartName(r) << " " << TakerName(t);
    }
  }
}

TEST(SetPlays, SelectionPrefersTheExactTaker) {
  const SetPlayBook& book = BuiltinSetPlays();
  const SetPlay* ours = book.Select(RestartKind::kPenaltyKick, Taker::kUs);
  const SetPlay* theirs = book.Select(RestartKind::kPenaltyKick, Taker::kThem);
  ASSERT_TRUE(ours && theirs);
  EXPECT_EQ(ours->taker, Taker::kUs);
  EXPECT_EQ(theirs->taker, Taker::kThem);
  // A free ball has no taker: both ask for it and get the "any" play.
  const SetPlay* free_us = book.Select(RestartKind::kFreeBall, Taker::kUs);
  ASSERT_NE(free_us, nullptr);
  EXPECT_EQ(free_us->taker, Taker::kAny);
  EXPECT_EQ(free_us, book.Select(RestartKind::kFreeBall, Taker::kThem));
  // The goal-keeper sweeps a penalty against us.
  const Strategy& s = *BuiltinStrategies().Find("1-1-1");
  const SetPlayMove* keeper = theirs->MoveFor(s, 2);
  ASSERT_NE(keeper, nullptr);
  EXPECT_EQ(keeper->then, Then::kSweepBall);
  EXPECT_EQ(ThenAction(keeper->then), agent::ActionId::kSweepBall);
  // The striker shoots ours.
  ASSERT_NE(ours->MoveFor(s, 0), nullptr);
  EXPECT_EQ(ours->MoveFor(s, 0)->then, Then::kShoot);
}

TEST(SetPlays, MovesGoToTheRobotOfTheirRoleAndRank) {
  const SetPlayBook book = ParseSetPlays(R"({"format": "soty-set-plays-1", "plays": [
      {"restart": "free-kick", "taker": "them", "seconds": 2,
       "moves": [{"role": "defender", "index": 1, "anchor": "field", "at": [0, 0], "then": "hold"},
                 {"role": "defender", "anchor": "own-goal", "at": [0.2, 0], "then": "block"}]}]})",
                                         "p.json");
  const SetPlay& play = book.plays.at(0);
  const Strategy& s021 = *BuiltinStrategies().Find("0-2-1");
  ASSERT_NE(play.MoveFor(s021, 0), nullptr);
  EXPECT_EQ(play.MoveFor(s021, 0)->then, Then::kBlock);  // the first defender
  ASSERT_NE(play.MoveFor(s021, 1), nullptr);
  EXPECT_EQ(play.MoveFor(s021, 1)->then, Then::kHold);   // the second
  EXPECT_EQ(play.MoveFor(s021, 2), nullptr);             // no move for the goal-keeper
  EXPECT_EQ(book.Select(RestartKind::kPenaltyKick, Taker::kThem), nullptr);
}

TEST(SetPlays, PointsAreInTheTeamsOwnFrame) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  SetPlayMove m;
  m.anchor = Anchor::kOwnGoal;
  m.at = {0.2, 0.0};
  EXPECT_NEAR(MovePoint(f, Side::kNegX, m, {}, 0.05).x, -0.65 + 0.26, 1e-12);
  EXPECT_NEAR(MovePoint(f, Side::kPosX, m, {}, 0.05).x, 0.65 - 0.26, 1e-12);
  m.anchor = Anchor::kBall;
  m.at = {-0.1, 0.0};  // behind the ball, seen from the opponent's goal
  EXPECT_NEAR(MovePoint(f, Side::kNegX, m, {0.2, 0.1}, 0.05).x, 0.2 - 0.13, 1e-12);
  EXPECT_NEAR(MovePoint(f, Side::kPosX, m, {0.2, 0.1}, 0.05).x, 0.2 + 0.13, 1e-12);
  m.anchor = Anchor::kField;
  m.at = {0.9, 0.9};  // clipped into the field
  const Vec2 p = MovePoint(f, Side::kNegX, m, {}, 0.05);
  EXPECT_LE(p.x, f.HalfLength() - 0.05 + 1e-12);
  EXPECT_LE(p.y, f.HalfWidth() - 0.05 + 1e-12);
}

TEST(SetPlays, TheMirrorImageIsPlayedWhenItKeepsTheRobotsApart) {
  // Our goal kick: the striker waits at v = +0.25, the defender at v = -0.25 (fractions, own
  // frame). As written the striker goes to v = -0.2 and the defender to v = +0.25: their ways
  // cross, so the team plays the mirror image; with the two the other way round, as written.
  const FieldGeometry f = FieldGeometry::Vss3v3();
  const Strategy& s = *BuiltinStrategies().Find("1-1-1");
  const SetPlay& play = *BuiltinSetPlays().Select(RestartKind::kGoalKick, Taker::kUs);
  for (Side side : {Side::kNegX, Side::kPosX}) {
    const Vec2 ball = FromFractions(f, side, {-0.43, 0.0});
    auto at = [&](double striker_v) {
      return std::vector<Pose>{{FromFractions(f, side, {-0.25, striker_v}), 0.0},
                               {FromFractions(f, side, {-0.25, -striker_v}), 0.0},
                               {FromFractions(f, side, {-0.47, 0.0}), 0.0}};
    };
    const std::vector<Pose> crossing = at(0.25), apart = at(-0.25);
    EXPECT_LT(SetPlayClearance(f, side, play, s, crossing, ball, 0.05, false), 0.25);
    EXPECT_GT(SetPlayClearance(f, side, play, s, crossing, ball, 0.05, true), 0.4);
    EXPECT_TRUE(MirrorSetPlay(f, side, play, s, crossing, ball, 0.05));
    EXPECT_FALSE(MirrorSetPlay(f, side, play, s, apart, ball, 0.05));
    // The scene's mirror image has the mirrored play's clearance, to the bit.
    EXPECT_EQ(SetPlayClearance(f, side, play, s, apart, ball, 0.05, false),
              SetPlayClearance(f, side, play, s, crossing, ball, 0.05, true));
    // The mirror image's points: v -> -v.
    const Vec2 p = MovePoint(f, side, play.moves[2], ball, 0.05, true);
    EXPECT_NEAR(ToFractions(f, side, p).y, 0.2, 1e-12);  // the striker's -0.2
  }
}

TEST(SetPlays, BadFilesNameTheFileAndTheField) {
  using test::ExpectDataError;
  const char* path = "bad-plays.json";
  auto parse = [&](const std::string& plays) {
    return [path, plays] {
      ParseSetPlays(R"({"format": "soty-set-plays-1", "plays": [)" + plays + "]}", path);
    };
  };
  const std::string hold = R"({"role": "striker", "anchor": "field", "at": [0, 0], "then": "hold"})";
  ExpectDataError(parse(R"({"restart": "corner", "taker": "us", "seconds": 1, "moves": [)" + hold + "]}"),
                  path, "/plays/0/restart", "corner");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "we", "seconds": 1, "moves": [)" + hold + "]}"),
                  path, "/plays/0/taker", "we");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 0, "moves": [)" + hold + "]}"),
                  path, "/plays/0/seconds", "(0, 60]");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [)" + hold + "]}," +
                        R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [)" + hold + "]}"),
                  path, "/plays/1", "a second play");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [)" + hold + "," + hold + "]}"),
                  path, "/plays/0/moves/1", "same robot");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [
      {"role": "striker", "anchor": "ball", "at": [0, 0], "then": "shoot"},
      {"role": "defender", "anchor": "ball", "at": [0, 0], "then": "intercept_ball"}]})"),
                  path, "/plays/0/moves", "more than one robot goes for the ball");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [
      {"role": "striker", "anchor": "moon", "at": [0, 0], "then": "shoot"}]})"),
                  path, "/plays/0/moves/0/anchor", "moon");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [
      {"role": "striker", "anchor": "ball", "at": [0, 0], "then": "dance"}]})"),
                  path, "/plays/0/moves/0/then", "dance");
  ExpectDataError(parse(R"({"restart": "penalty", "taker": "us", "seconds": 1, "moves": [
      {"role": "striker", "anchor": "ball", "at": [0], "then": "hold"}]})"),
                  path, "/plays/0/moves/0/at");
}

}  // namespace
}  // namespace soty::team

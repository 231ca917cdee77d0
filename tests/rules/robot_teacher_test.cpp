// Three a side's teacher (rules::TracksOf, rules::TeachRobotLabels, soty/rules/roles.hpp) on
// synthetic logs built in memory (60 Hz, mirosot96, team 0 = robots 0 to 2 defending -x, team
// 1 = robots 3 to 5): each home robot's O is, frame by frame, the opponent nearest to the
// ball; with one opponent the labels are TeachLabels' byte for byte; LivePolicy's copies
// judge their own robots.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "soty/core/error.hpp"
#include "soty/io/labels.hpp"
#include "soty/rules/roles.hpp"
#include "soty/rules/stoppages.hpp"
#include "soty/rules/teacher.hpp"

namespace soty::rules {
namespace {

constexpr double kHz = 60.0;

Pose Facing(Vec2 at, Vec2 target) {
  return Pose{at, (target - at).Angle()};
}

// The teacher test's block scene: the ball still at (0.1, 0.05), O coming at it along the line
// from R's goal centre (0.45 m away at 0.25 m/s, stopping 0.075 m short), R at (-0.45, -0.2).
constexpr Vec2 kBall{0.1, 0.05};
constexpr Vec2 kHome{-0.45, -0.2};
Pose Attacker(double t) {
  const Vec2 goal{-0.65, 0.0};
  const Vec2 dir = (kBall - goal) / (kBall - goal).Norm();
  return Facing(kBall + dir * std::max(0.075, 0.45 - 0.25 * t), kBall);
}

// Six robots: `at(t)` gives them in index order (shape = [6]); the ball at kBall.
io::GameLog MakeTeamLog(int frames, const std::function<std::vector<Pose>(double)>& at) {
  io::GameLog log;
  log.header.uuid = "robot-teacher-test-log";
  log.header.frame_period = 1.0 / kHz;
  log.header.team_sides = {Side::kNegX, Side::kPosX};
  log.header.robot_team = {0, 0, 0, 1, 1, 1};
  log.header.robot_id = {0, 1, 2, 0, 1, 2};
  for (int i = 0; i < frames; ++i) {
    const double t = i / kHz;
    log.time.push_back(t);
    log.ball.push_back(kBall);
    const std::vector<Pose> p = at(t);
    for (const Pose& q : p) {
      log.robots.push_back(q);
      log.action.push_back(-1);
    }
  }
  return log;
}

// Robot 3 attacks; 4 and 5 stand far off (0.7 m from the ball, robot 3 never farther than
// 0.45 m), so robot 3 is every frame's O. R's teammates stand by their goal and upfield.
std::vector<Pose> OneAttacker(double t) {
  return {Facing(kHome, kBall), Facing({-0.55, 0.3}, kBall), Facing({0.3, -0.35}, kBall),
          Attacker(t),          Facing({0.6, 0.55}, kBall),  Facing({0.6, -0.55}, kBall)};
}

// The defaults with a fixed edit time and the block rule widened as in teacher_test.cpp.
TeacherOptions Fixed() {
  TeacherOptions o;
  o.edited_at = 1.0e9;
  o.block_opponent_reach = 0.30;
  o.block_danger_distance = 0.80;
  return o;
}

TEST(RobotTeacher, NearestToBallPicksTheClosestAndTheLowestIndexOnATie) {
  EXPECT_EQ(NearestToBall({}, {0, 0}), -1);
  const std::vector<Pose> r = {{{0.5, 0.0}, 0.0}, {{0.1, 0.0}, 0.0}, {{-0.1, 0.0}, 0.0}};
  EXPECT_EQ(NearestToBall(r, {0.0, 0.0}), 1);
  EXPECT_EQ(NearestToBall(r, {0.45, 0.0}), 0);
  EXPECT_EQ(NearestToBall(r, {-0.2, 0.0}), 2);
}

TEST(RobotTeacher, EachFramesOpponentIsTheOneNearestTheBallAndASwitchRestartsVelocities) {
  // Robots 3 and 4 pass each other: 3 leaves the ball, 4 comes to it.
  const io::GameLog log = MakeTeamLog(120, [](double t) {
    std::vector<Pose> p = OneAttacker(0.0);
    p[3] = Facing({kBall.x + 0.1 + 0.3 * t, kBall.y}, kBall);
    p[4] = Facing({kBall.x, kBall.y + 0.6 - 0.3 * t}, kBall);
    return p;
  });
  const RobotTracks t = TracksOf(log, 1, "log.h5");
  ASSERT_EQ(t.opponent_robot.size(), 120u);
  std::vector<std::size_t> switches;
  for (std::size_t i = 0; i < 120; ++i) {
    const auto f = static_cast<std::int64_t>(i);
    const std::vector<Pose> opp = {log.robot(f, 3), log.robot(f, 4), log.robot(f, 5)};
    EXPECT_EQ(t.opponent_robot[i], 3 + NearestToBall(opp, log.ball[i])) << "frame " << i;
    EXPECT_EQ(t.opponent[i], log.robot(f, t.opponent_robot[i]));
    EXPECT_EQ(t.home[i], log.robot(f, 1));
    if (i > 0 && t.opponent_robot[i] != t.opponent_robot[i - 1]) switches.push_back(i);
  }
  ASSERT_EQ(switches.size(), 1u);  // 3 until the two are level (t = 5/6 s), then 4
  EXPECT_EQ(t.opponent_robot.front(), 3);
  EXPECT_EQ(t.opponent_robot.back(), 4);
  EXPECT_EQ(t.segment_starts, (std::vector<std::size_t>{0, switches[0]}));
  // A robot of the other team is R too, its O among team 0 (robot 2, 0.45 m from the ball).
  EXPECT_EQ(TracksOf(log, 4, "log.h5").opponent_robot[0], 2);
  EXPECT_THROW(TracksOf(log, 6, "log.h5"), UsageError);
}

TEST(RobotTeacher, WithOneOpponentTheLabelsAreTeachLabelsByteForByte) {
  io::GameLog log = MakeTeamLog(91, &OneAttacker);
  // Keep robots 0 and 3 only: a one-on-one log.
  io::GameLog one = log;
  one.header.robot_team = {0, 1};
  one.header.robot_id = {0, 0};
  one.robots.clear();
  one.action.clear();
  for (std::int64_t f = 0; f < log.num_frames(); ++f) {
    one.robots.push_back(log.robot(f, 0));
    one.robots.push_back(log.robot(f, 3));
    one.action.insert(one.action.end(), {-1, -1});
  }
  const io::LabelSet a = TeachLabels(one, 0, 1, Fixed());
  ASSERT_EQ(a.intervals.size(), 1u);  // the block
  EXPECT_EQ(TeachRobotLabels(one, 0, Fixed()), a);
  EXPECT_EQ(TraceRobotTeacher(one, 0, Fixed()).situation,
            TraceTeacher(one, 0, 1, Fixed()).situation);
}

TEST(RobotTeacher, EachHomeRobotIsLabelledAgainstItsFramesO) {
  // Robot 3 is every frame's O: each home robot's labels are TeachLabels against robot 3.
  const io::GameLog log = MakeTeamLog(91, &OneAttacker);
  int labelled = 0;
  for (int k : TeamRobots(log.header, 0)) {
    SCOPED_TRACE(k);
    const io::LabelSet mine = TeachRobotLabels(log, k, Fixed());
    const io::LabelSet fixed = TeachLabels(log, k, 3, Fixed());
    EXPECT_EQ(mine.intervals, fixed.intervals);
    EXPECT_NE(mine.uuid, fixed.uuid);  // named by its rule, not by one robot
    EXPECT_EQ(mine.log_uuid, log.header.uuid);
    labelled += !mine.intervals.empty();
  }
  EXPECT_EQ(TeachRobotLabels(log, 0, Fixed()).intervals.size(), 1u);  // R of the block scene
  EXPECT_GE(labelled, 1);
  // A second attacker nearer the ball from frame 0 takes O's place: robot 0's labels are then
  // TeachLabels against robot 4 (and not against robot 3).
  const io::GameLog two = MakeTeamLog(91, [](double t) {
    std::vector<Pose> p = OneAttacker(t);
    p[4] = Attacker(t + 0.2);  // 0.05 m nearer the ball, until both stop at 0.075 m
    p[4].position.y += 0.001;  // not quite on top of robot 3
    return p;
  });
  const RobotTracks tr = TracksOf(two, 0, "two.h5");
  const TeacherTrace trace = TraceRobotTeacher(two, 0, Fixed());
  std::size_t seg = 0;
  for (std::size_t i = 0; i < tr.home.size(); ++i) {
    while (seg + 1 < tr.segment_starts.size() && tr.segment_starts[seg + 1] <= i) ++seg;
    const Scene s = SceneFromTracks(two.time, two.ball, tr.home, tr.opponent, i, Fixed().situation,
                                    tr.segment_starts[seg]);
    EXPECT_EQ(trace.situation[i], ComputeSituation(two.header.field, Side::kNegX, s))
        << "frame " << i;
  }
  EXPECT_FALSE(trace.labels.intervals.empty());
}

TEST(RobotTeacher, LabelsFilesOfEachHomeRobot) {
  io::GameLogHeader h;
  h.robot_team = {0, 0, 0, 1, 1, 1};
  EXPECT_EQ(TeamRobots(h, 0), (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(TeamRobots(h, 1), (std::vector<int>{3, 4, 5}));
  EXPECT_EQ(RobotLabelsPath("d/game-000.h5", h, 0), io::LabelsPathFor("d/game-000.h5"));
  EXPECT_EQ(RobotLabelsPath("d/game-000.h5", h, 2), "d/game-000.robot2.labels.h5");
  EXPECT_EQ(RobotLabelsPath("d/game-000.h5", h, 3), "d/game-000.labels.h5");  // team 1's first
  EXPECT_EQ(RobotLabelsPath("d/game-000.h5", h, 5), "d/game-000.robot5.labels.h5");
  EXPECT_THROW(RobotLabelsPath("d/game-000.h5", h, 6), UsageError);
  EXPECT_EQ(LogPathOfLabels("d/game-000.labels.h5"), "d/game-000.h5");
  EXPECT_EQ(LogPathOfLabels("d/game-000.robot2.labels.h5"), "d/game-000.h5");
  EXPECT_EQ(LogPathOfLabels("d/game-000.robotx.labels.h5"), "d/game-000.robotx.h5");
  EXPECT_EQ(LogPathOfLabels("d/game-000.h5"), "");
}

TEST(RobotTeacher, EachCopyOfTheLivePolicyJudgesItsOwnRobot) {
  // Three robots of a team get copies of one policy (pipeline::Intervention::MakeAgent): a
  // class held by one copy must not hold for another. Frame 30 of the block scene lies in the
  // block rule's hysteresis band (O 0.325 m from the ball: beyond the reach 0.30, within
  // 0.30 * 1.2): a block that holds keeps holding there, a fresh judge says none.
  const FieldGeometry field;
  const TeacherOptions o = Fixed();
  auto scene_at = [](double t) {
    Scene s;
    s.ball = kBall;
    s.home = Facing(kHome, kBall);
    s.opponent = Attacker(t);
    return s;
  };
  const Scene band = scene_at(30 / kHz);
  const SituationVector bv = ComputeSituation(field, Side::kNegX, band, o.situation);
  ASSERT_EQ(JudgeFrame(field, Side::kNegX, band, bv, LabelClass::kBlock, o), LabelClass::kBlock);
  ASSERT_EQ(JudgeFrame(field, Side::kNegX, band, bv, LabelClass::kNone, o), LabelClass::kNone);
  auto first = LivePolicy(field, Side::kNegX, o);
  auto second = first;  // a teammate's copy, made before the game
  for (int f = 36; f <= 60; ++f) {
    const Scene s = scene_at(f / kHz);
    first(s, ComputeSituation(field, Side::kNegX, s, o.situation));
  }
  EXPECT_EQ(first(band, bv), (std::array<double, 2>{0.0, 1.0}));   // still blocking
  EXPECT_EQ(second(band, bv), (std::array<double, 2>{0.0, 0.0}));  // its own robot: nothing
}

}  // namespace
}  // namespace soty::rules

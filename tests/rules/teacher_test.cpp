// The rule-based teacher on synthetic game logs built in memory (60 Hz, mirosot96: R's goal
// line at x = -0.65, goal mouth |y| <= 0.20, so the block mouth limit is 0.20 + 0.04 = 0.24).
#include "soty/rules/teacher.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <numbers>
#include <string>

#include "soty/core/error.hpp"

namespace soty::rules {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kHz = 60.0;

struct Positions {
  Vec2 ball;
  Pose home;
  Pose opponent;
};

// A log of `frames` frames; robot 0 is team 0 (R), robot 1 team 1 (O); R defends home_side.
io::GameLog MakeLog(int frames, const std::function<Positions(double)>& at,
                    Side home_side = Side::kNegX) {
  io::GameLog log;
  log.header.uuid = "teacher-test-log";
  log.header.frame_period = 1.0 / kHz;
  log.header.team_sides = {home_side, Opposite(home_side)};
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  for (int i = 0; i < frames; ++i) {
    const double t = i / kHz;
    const Positions p = at(t);
    log.time.push_back(t);
    log.ball.push_back(p.ball);
    log.robots.push_back(p.home);
    log.robots.push_back(p.opponent);
    log.action.push_back(-1);
    log.action.push_back(-1);
  }
  return log;
}

Pose Facing(Vec2 at, Vec2 target) { return Pose{at, (target - at).Angle()}; }

// Block: the ball lies still at (0.1, 0.05); O comes at it along the line from R's goal
// centre through the ball (so that line runs through the middle of the mouth: D_IRG = 0),
// from 0.45 m away at 0.25 m/s, stopping 0.075 m short; R stands off the ball at
// (-0.45, -0.2), on the goal side: |R - G_R| = hypot(0.2, 0.2) = 0.28 <= D_BRG - 0.05, and its
// way to the block point G_R + 0.16 (B - G_R) / |B - G_R| = (-0.490, 0.011) passes 0.55 m
// from the ball. D_BR = |(0.55, 0.25)| = 0.60 and D_BRG = |(0.75, 0.05)| = 0.752 <= 0.80,
// theta_BO = 0. O is within block_opponent_reach (0.30) once 0.45 - 0.25 t <= 0.30: t >= 0.6
// s, frame 36.
constexpr Vec2 kBlockHome{-0.45, -0.2};
Positions BlockScene(double t) {
  const Vec2 ball{0.1, 0.05};
  const Vec2 goal{-0.65, 0.0};
  const Vec2 dir = (ball - goal) / (ball - goal).Norm();
  const double s = std::max(0.075, 0.45 - 0.25 * t);
  const Vec2 o = ball + dir * s;
  return {ball, Facing(kBlockHome, ball), Facing(o, ball)};
}

// Sweep: the ball still at (-0.3, 0.1) in R's half, D_BRG = |(0.35, 0.1)| = 0.36; R goal-side
// of it at (-0.38, 0.08) (D_BR = |(0.08, 0.02)| = 0.0825), lined up: R -> B = (0.08, 0.02) and
// G_R -> B = (0.35, 0.1) differ by 0.2 degrees; O comes along y = 0.1 from 0.45 m at 0.25 m/s
// to 0.10 m (reached at t = 1.4 s; it stays there). Block fails: O is not nearer the ball (D_BO >= 0.10 > D_BR - 0.02). O presses (D_BO <= sweep_opponent_reach 0.15) from
// 0.45 - 0.25 t <= 0.15: t >= 1.2 s, frame 72.
Positions SweepScene(double t) {
  const Vec2 ball{-0.3, 0.1};
  const double s = std::max(0.10, 0.45 - 0.25 * t);
  return {ball, Facing({-0.38, 0.08}, ball), Facing({-0.3 + s, 0.1}, ball)};
}

// Quiet: the ball in O's half at (0.3, 0), O at (0.5, 0.2), R at (0, 0): O's line through the
// ball meets x = -0.65 at |y| = 0.95 and the ball is 0.95 m from R's goal: no danger.
Positions QuietScene(double) {
  const Vec2 ball{0.3, 0.0};
  return {ball, Facing({0.0, 0.0}, ball), Facing({0.5, 0.2}, ball)};
}

// The defaults, with a fixed edit time, and the block rule widened to O within 0.30 m of a
// ball up to 0.80 m from R's goal (the defaults, 0.15 m and 0.60 m, are tuned for the
// simulated games; the hand-worked block scenes below were laid out for these wider limits).
TeacherOptions Fixed() {
  TeacherOptions o;
  o.edited_at = 1.0e9;
  o.block_opponent_reach = 0.30;
  o.block_danger_distance = 0.80;
  return o;
}

TEST(Teacher, BlockWhenOpponentAttacksTheGoal) {
  const io::GameLog log = MakeLog(91, &BlockScene);
  const io::LabelSet labels = TeachLabels(log, 0, 1, Fixed());
  ASSERT_EQ(labels.intervals.size(), 1u);
  const io::LabelInterval& iv = labels.intervals[0];
  EXPECT_EQ(iv.cls, LabelClass::kBlock);
  EXPECT_GE(iv.start_frame, 36);  // 0.45 - 0.25 t <= 0.30 from t = 0.6 s (rounding: 36 or 37)
  EXPECT_LE(iv.start_frame, 37);
  EXPECT_EQ(iv.end_frame, 90);
  EXPECT_EQ(iv.annotator, "teacher");
  EXPECT_EQ(iv.edited_at, 1.0e9);
  EXPECT_EQ(labels.log_uuid, "teacher-test-log");
  EXPECT_EQ(labels.log_num_frames, 91);
  EXPECT_FALSE(labels.uuid.empty());
  // With the default limits the ball (0.752 m from R's goal) is too far out to block for.
  EXPECT_TRUE(TeachLabels(log, 0, 1).intervals.empty());
  // Moved 0.2 m nearer R's goal (D_BRG = |(0.55, 0.05)| = 0.552 <= 0.60), it is blocked for
  // once O is within 0.15 m: 0.45 - 0.25 t <= 0.15 from t = 1.2 s, frame 72.
  const io::GameLog nearer = MakeLog(91, [](double t) {
    const Vec2 ball{-0.1, 0.05};
    const Vec2 goal{-0.65, 0.0};
    const Vec2 dir = (ball - goal) / (ball - goal).Norm();
    const double s = std::max(0.075, 0.45 - 0.25 * t);
    return Positions{ball, Facing(kBlockHome, ball), Facing(ball + dir * s, ball)};
  });
  TeacherOptions defaults;
  defaults.edited_at = 1.0e9;
  const io::LabelSet d = TeachLabels(nearer, 0, 1, defaults);
  ASSERT_EQ(d.intervals.size(), 1u);
  EXPECT_EQ(d.intervals[0].cls, LabelClass::kBlock);
  EXPECT_GE(d.intervals[0].start_frame, 72);
  EXPECT_LE(d.intervals[0].start_frame, 73);
  EXPECT_EQ(d.intervals[0].end_frame, 90);
}

TEST(Teacher, SweepWhenOpponentPressesInOwnHalf) {
  const io::GameLog log = MakeLog(121, &SweepScene);
  const io::LabelSet labels = TeachLabels(log, 0, 1, Fixed());
  ASSERT_EQ(labels.intervals.size(), 1u);
  EXPECT_EQ(labels.intervals[0].cls, LabelClass::kSweepBall);
  EXPECT_GE(labels.intervals[0].start_frame, 72);  // 0.45 - 0.25 t <= 0.15 from t = 1.2 s
  EXPECT_LE(labels.intervals[0].start_frame, 73);
  EXPECT_EQ(labels.intervals[0].end_frame, 120);
}

TEST(Teacher, NothingWithoutDanger) {
  const io::GameLog log = MakeLog(120, &QuietScene);
  EXPECT_TRUE(TeachLabels(log, 0, 1, Fixed()).intervals.empty());
  // The sweep scene with the ball moved into O's half (x = +0.05 > sweep_ball_x + nothing):
  const io::GameLog far = MakeLog(121, [](double t) {
    Positions p = SweepScene(t);
    const Vec2 shift{0.35, 0.0};
    p.ball += shift;
    p.home.position += shift;
    p.opponent.position += shift;
    return p;
  });
  EXPECT_TRUE(TeachLabels(far, 0, 1, Fixed()).intervals.empty());
  // The sweep scene with R on the wrong side of the ball (x = -0.22 > -0.3 + 0.03): sweeping
  // from there would push the ball at its own goal, and O is not nearer: nothing.
  const io::GameLog wrong = MakeLog(121, [](double t) {
    Positions p = SweepScene(t);
    p.home = Facing({-0.22, 0.12}, p.ball);
    return p;
  });
  TeacherOptions ready = Fixed();
  ready.check_readiness = true;
  EXPECT_TRUE(TeachLabels(wrong, 0, 1, ready).intervals.empty());
  // Without the readiness check the danger alone counts: the scene is marked (the ASM then
  // refuses to sweep from the wrong side, see tests/agent/modules_test.cpp).
  EXPECT_EQ(TeachLabels(wrong, 0, 1, Fixed()).intervals.size(), 1u);
  // R goal-side by x but off to the side at (-0.32, -0.05): R -> B = (0.02, 0.15) is 74
  // degrees off G_R -> B, more than sweep_ready_angle (0.8 rad = 46 degrees): the sweep would
  // first have to go round the ball, so nothing.
  const io::GameLog side = MakeLog(121, [](double t) {
    Positions p = SweepScene(t);
    p.home = Facing({-0.32, -0.05}, p.ball);
    return p;
  });
  EXPECT_TRUE(TeachLabels(side, 0, 1, ready).intervals.empty());
  EXPECT_EQ(TeachLabels(side, 0, 1, Fixed()).intervals.size(), 1u);
  TeacherOptions wide = ready;
  wide.readiness.sweep_ready_angle = 1.4;
  wide.readiness.sweep_keep_angle = 1.4;
  EXPECT_EQ(TeachLabels(side, 0, 1, wide).intervals.size(), 1u);
  // The sweep scene with the ball farther from R's goal than sweep_danger_distance.
  TeacherOptions near = Fixed();
  near.sweep_danger_distance = 0.3;  // D_BRG = 0.36
  EXPECT_TRUE(TeachLabels(MakeLog(121, &SweepScene), 0, 1, near).intervals.empty());
}

TEST(Teacher, LivePolicyFollowsJudgeFrameWithItsHysteresis) {
  const FieldGeometry field;
  TeacherOptions o = Fixed();
  auto scene_at = [](Positions p) {
    Scene s;
    s.ball = p.ball;
    s.home = p.home;
    s.opponent = p.opponent;
    return s;
  };
  auto policy = LivePolicy(field, Side::kNegX, o);
  LabelClass current = LabelClass::kNone;
  int sweeps = 0;
  for (int f = 0; f < 121; ++f) {
    const Scene s = scene_at(SweepScene(f / 60.0));
    const SituationVector v = ComputeSituation(field, Side::kNegX, s, o.situation);
    current = JudgeFrame(field, Side::kNegX, s, v, current, o);
    const std::array<double, 2> out = policy(s, v);
    EXPECT_EQ(out[0], current == LabelClass::kSweepBall ? 1.0 : 0.0) << "frame " << f;
    EXPECT_EQ(out[1], current == LabelClass::kBlock ? 1.0 : 0.0) << "frame " << f;
    sweeps += out[0] > 0.5;
  }
  EXPECT_GT(sweeps, 10);
  // A quiet scene: nothing; a fresh policy forgets the held class.
  const Scene quiet = scene_at(QuietScene(0.0));
  const SituationVector qv = ComputeSituation(field, Side::kNegX, quiet, o.situation);
  EXPECT_EQ(policy(quiet, qv), (std::array<double, 2>{0.0, 0.0}));
  TeacherOptions bad = o;
  bad.hysteresis = -1.0;
  EXPECT_THROW(LivePolicy(field, Side::kNegX, bad), UsageError);
}

TEST(Teacher, NoBlockWhenTheWayBackRunsThroughTheBall) {
  // R behind the ball (farther from its goal than the ball): driving back to the block
  // point would push the ball at its own goal. |R - G_R| = |(1.05, 0.3)| = 1.09 > D_BRG - 0.05.
  const io::GameLog behind = MakeLog(91, [](double t) {
    Positions p = BlockScene(t);
    p.home = Facing({0.4, 0.3}, p.ball);
    return p;
  });
  TeacherOptions ready = Fixed();
  ready.check_readiness = true;
  EXPECT_TRUE(TeachLabels(behind, 0, 1, ready).intervals.empty());
  EXPECT_FALSE(TeachLabels(behind, 0, 1, Fixed()).intervals.empty());  // the danger alone
  // R with the ball between it and the block point: ball (-0.35, -0.005), block point
  // G_R + 0.16 (B - G_R) / |B - G_R| = (-0.490, -0.003), R at (-0.2, 0.08). R's way there passes
  // the ball at 0.041 m (< block_clearance 0.08). D_BR = |(-0.15, -0.085)| = 0.172, so O (on
  // the goal-ball line) is nearer the ball than R once s <= 0.152: t >= 1.19 s, frames 72-90.
  const io::GameLog through = MakeLog(91, [](double t) {
    const Vec2 ball{-0.35, -0.005};
    const Vec2 goal{-0.65, 0.0};
    const Vec2 dir = (ball - goal) / (ball - goal).Norm();
    const double s = std::max(0.075, 0.45 - 0.25 * t);
    return Positions{ball, Facing({-0.2, 0.08}, ball), Facing(ball + dir * s, ball)};
  });
  // |R - G_R| = |(0.45, 0.08)| = 0.457 > D_BRG - 0.05 = 0.25: not goal-side either.
  EXPECT_TRUE(TeachLabels(through, 0, 1, ready).intervals.empty());
  TeacherOptions loose = ready;
  loose.readiness.block_goal_side = -1.0;  // switch the goal-side test off: the clearance test remains
  EXPECT_TRUE(TeachLabels(through, 0, 1, loose).intervals.empty());
  loose.readiness.block_clearance = 0.0;
  EXPECT_FALSE(TeachLabels(through, 0, 1, loose).intervals.empty());
}

TEST(Teacher, HomeRobotDefendingPositiveX) {
  // The block scene rotated by pi about the centre, with R (team 0) defending +x: the same
  // situation from R's point of view, so the same labels.
  const io::GameLog neg = MakeLog(91, &BlockScene);
  const io::GameLog pos = MakeLog(
      91,
      [](double t) {
        Positions p = BlockScene(t);
        auto rot = [](Pose q) { return Pose{-q.position, WrapAngle(q.heading + kPi)}; };
        return Positions{-p.ball, rot(p.home), rot(p.opponent)};
      },
      Side::kPosX);
  const io::LabelSet a = TeachLabels(neg, 0, 1, Fixed());
  const io::LabelSet b = TeachLabels(pos, 0, 1, Fixed());
  ASSERT_EQ(a.intervals.size(), 1u);
  EXPECT_EQ(a.intervals, b.intervals);
  // Unrotated but with R defending +x, the attack is on the other goal: nothing.
  io::GameLog swapped = neg;
  swapped.header.team_sides = {Side::kPosX, Side::kNegX};
  EXPECT_TRUE(TeachLabels(swapped, 0, 1, Fixed()).intervals.empty());
}

TEST(Teacher, ReflectingYGivesTheSameLabels) {
  const io::GameLog a = MakeLog(121, &SweepScene);
  const io::GameLog b = MakeLog(121, [](double t) {
    Positions p = SweepScene(t);
    auto ref = [](Pose q) { return Pose{{q.position.x, -q.position.y}, -q.heading}; };
    return Positions{{p.ball.x, -p.ball.y}, ref(p.home), ref(p.opponent)};
  });
  const io::LabelSet la = TeachLabels(a, 0, 1, Fixed());
  ASSERT_EQ(la.intervals.size(), 1u);
  EXPECT_EQ(la.intervals, TeachLabels(b, 0, 1, Fixed()).intervals);
}

TEST(Teacher, RobotOrderAndPerspective) {
  // Robots stored in the other order (O first): the same labels with the indices swapped.
  io::GameLog log = MakeLog(91, &BlockScene);
  io::GameLog swapped = log;
  swapped.header.robot_team = {1, 0};
  for (std::size_t i = 0; i + 1 < swapped.robots.size(); i += 2)
    std::swap(swapped.robots[i], swapped.robots[i + 1]);
  EXPECT_EQ(TeachLabels(log, 0, 1, Fixed()).intervals,
            TeachLabels(swapped, 1, 0, Fixed()).intervals);
  // From O's point of view (O defends +x) the block scene is O attacking: nothing to defend.
  EXPECT_TRUE(TeachLabels(log, 1, 0, Fixed()).intervals.empty());
}

TEST(Teacher, StoppagesAreNotLabelled) {
  // The block scene for 2 s with a goal at frame 60 and the kick-off at frame 80: no labels
  // from 60 until 0.3 s (18 frames) after the kick-off, i.e. live again from frame 98.
  io::GameLog log = MakeLog(121, &BlockScene);
  log.events = {{0, io::EventKind::kKickoff, 0},
                {60, io::EventKind::kGoal, 1},
                {80, io::EventKind::kKickoff, 0}};
  const io::LabelSet labels = TeachLabels(log, 0, 1, Fixed());
  ASSERT_EQ(labels.intervals.size(), 2u);
  EXPECT_EQ(labels.intervals[0].cls, LabelClass::kBlock);
  EXPECT_GE(labels.intervals[0].start_frame, 36);
  EXPECT_EQ(labels.intervals[0].end_frame, 59);
  EXPECT_EQ(labels.intervals[1].start_frame, 98);
  EXPECT_EQ(labels.intervals[1].end_frame, 120);
}

// The one stoppage mask (rules::PlayableFrames), as the teacher applies it.
TEST(Teacher, PlayableFrames) {
  io::GameLog log = MakeLog(100, &QuietScene);
  log.events = {{0, io::EventKind::kKickoff, 0},  {30, io::EventKind::kGoal, 0},
                {40, io::EventKind::kKickoff, 1}, {60, io::EventKind::kFreeBall, -1},
                {90, io::EventKind::kEnd, -1}};
  // restart_seconds 0.1 s = 6 frames at 60 Hz.
  const std::vector<bool> live = PlayableFrames(log, {0.1});
  ASSERT_EQ(live.size(), 100u);
  for (int i = 0; i < 100; ++i) {
    const bool expected = !(i < 6 || (i >= 30 && i < 46) || (i >= 60 && i < 66) || i >= 90);
    EXPECT_EQ(live[i], expected) << "frame " << i;
  }
}

TEST(Teacher, UnobservedFramesAreNotLive) {
  io::GameLog log = MakeLog(50, &QuietScene);
  log.ball_observed.assign(50, 1);
  log.robots_observed.assign(100, 1);
  log.ball_observed[10] = 0;
  log.robots_observed[2 * 20 + 1] = 0;  // robot 1 in frame 20
  const std::vector<bool> live = PlayableFrames(log, {0.0});
  for (int i = 0; i < 50; ++i) EXPECT_EQ(live[i], i != 10 && i != 20) << "frame " << i;
}

TEST(Teacher, FramesToIntervals) {
  constexpr LabelClass N = LabelClass::kNone, S = LabelClass::kSweepBall,
                       B = LabelClass::kBlock;
  //                             0  1  2  3  4  5  6  7  8  9 10 11 12 13 14 15
  const std::vector<LabelClass> f = {S, S, S, N, S, S, N, N, N, B, B, N, B, B, B, S};
  std::vector<bool> live(f.size(), true);
  // No merging, no minimum: every run.
  auto r = FramesToIntervals(f, live, 1, 0);
  ASSERT_EQ(r.size(), 5u);
  EXPECT_EQ(r[0].start_frame, 0);
  EXPECT_EQ(r[0].end_frame, 2);
  EXPECT_EQ(r[4].cls, S);
  EXPECT_EQ(r[4].start_frame, 15);
  // Gap of 1 merged: S [0,5], B [9,14], S [15,15]; then length >= 3 drops the last.
  r = FramesToIntervals(f, live, 3, 1);
  ASSERT_EQ(r.size(), 2u);
  EXPECT_EQ(r[0].cls, S);
  EXPECT_EQ(r[0].start_frame, 0);
  EXPECT_EQ(r[0].end_frame, 5);
  EXPECT_EQ(r[1].cls, B);
  EXPECT_EQ(r[1].start_frame, 9);
  EXPECT_EQ(r[1].end_frame, 14);
  // A gap of 3 (frames 6-8) between S and B is never filled: different classes.
  r = FramesToIntervals(f, live, 1, 5);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_EQ(r[1].start_frame, 9);
  // A dead frame in the gap stops the merge.
  live[3] = false;
  r = FramesToIntervals(f, live, 1, 1);
  EXPECT_EQ(r[0].end_frame, 2);
  EXPECT_EQ(r[1].start_frame, 4);
}

TEST(Teacher, JudgeFrameHysteresis) {
  // The block scene frozen with O 0.33 m from the ball: above block_opponent_reach (0.30),
  // but within the relaxed 0.30 * 1.2 = 0.36 while block already holds.
  const FieldGeometry field;
  const Vec2 ball{0.1, 0.05};
  const Vec2 dir = (ball - Vec2{-0.65, 0.0}) / (ball - Vec2{-0.65, 0.0}).Norm();
  Scene s;
  s.ball = ball;
  s.home = Facing(kBlockHome, ball);
  s.opponent = Facing(ball + dir * 0.33, ball);
  const TeacherOptions o = Fixed();
  const SituationVector v = ComputeSituation(field, Side::kNegX, s, o.situation);
  EXPECT_NEAR(v[kDBO], 0.33, 1e-12);
  EXPECT_NEAR(v[kDIRG], 0.0, 1e-12);
  EXPECT_EQ(JudgeFrame(field, Side::kNegX, s, v, LabelClass::kNone, o), LabelClass::kNone);
  EXPECT_EQ(JudgeFrame(field, Side::kNegX, s, v, LabelClass::kBlock, o), LabelClass::kBlock);
  TeacherOptions no_hyst = o;
  no_hyst.hysteresis = 0.0;
  EXPECT_EQ(JudgeFrame(field, Side::kNegX, s, v, LabelClass::kBlock, no_hyst),
            LabelClass::kNone);
  // At 0.37 even the relaxed rule fails.
  s.opponent = Facing(ball + dir * 0.37, ball);
  const SituationVector w = ComputeSituation(field, Side::kNegX, s, o.situation);
  EXPECT_EQ(JudgeFrame(field, Side::kNegX, s, w, LabelClass::kBlock, o), LabelClass::kNone);
  // O turned away from the ball (theta_BO = pi/2 > 1.0 rad) does not threaten.
  s.opponent = Pose{ball + dir * 0.2, dir.Angle() + kPi / 2};
  const SituationVector u = ComputeSituation(field, Side::kNegX, s, o.situation);
  EXPECT_EQ(JudgeFrame(field, Side::kNegX, s, u, LabelClass::kNone, o), LabelClass::kNone);
}

TEST(Teacher, FlickerAtABoundaryGivesOneInterval) {
  // O stands still, facing the ball, 0.30 m from the ball's rest point on the goal line; the
  // ball jitters along that line so that D_BO alternates 0.29 / 0.31 every 3 frames: without
  // hysteresis and merging the raw frames flicker; with the defaults one interval results.
  const io::GameLog log = MakeLog(120, [](double t) {
    Positions p = BlockScene(0.0);
    const Vec2 ball = p.ball;
    const Vec2 dir = (ball - Vec2{-0.65, 0.0}) / (ball - Vec2{-0.65, 0.0}).Norm();
    p.opponent = Facing(ball + dir * 0.30, ball);
    const int k = static_cast<int>(std::floor(t * kHz / 3.0 + 1e-9));
    p.ball = ball + dir * (k % 2 == 0 ? 0.01 : -0.01);
    return p;
  });
  const TeacherTrace trace = TraceTeacher(log, 0, 1, Fixed());
  ASSERT_EQ(trace.labels.intervals.size(), 1u);
  EXPECT_EQ(trace.labels.intervals[0].start_frame, 0);
  EXPECT_EQ(trace.labels.intervals[0].end_frame, 119);
  TeacherOptions raw = Fixed();
  raw.hysteresis = 0.0;
  raw.hysteresis_distance = 0.0;
  raw.merge_gap = 0.0;
  raw.min_interval = 0.0;
  EXPECT_GT(TeachLabels(log, 0, 1, raw).intervals.size(), 10u);
}

TEST(Teacher, ShortBlipsAreDropped) {
  // O comes within reach for 6 frames (0.1 s < min_interval 0.25 s) only.
  const io::GameLog log = MakeLog(120, [](double t) {
    Positions p = BlockScene(0.0);
    const Vec2 ball = p.ball;
    const Vec2 dir = (ball - Vec2{-0.65, 0.0}) / (ball - Vec2{-0.65, 0.0}).Norm();
    const int i = static_cast<int>(std::lround(t * kHz));
    p.opponent = Facing(ball + dir * ((i >= 50 && i < 56) ? 0.2 : 0.5), ball);
    return p;
  });
  const TeacherTrace trace = TraceTeacher(log, 0, 1, Fixed());
  EXPECT_EQ(trace.per_frame[52], LabelClass::kBlock);
  EXPECT_TRUE(trace.labels.intervals.empty());
}

TEST(Teacher, TraceHasEverythingAndIsDeterministic) {
  const io::GameLog log = MakeLog(91, &BlockScene);
  const TeacherTrace a = TraceTeacher(log, 0, 1, Fixed());
  const TeacherTrace b = TraceTeacher(log, 0, 1, Fixed());
  ASSERT_EQ(a.situation.size(), 91u);
  ASSERT_EQ(a.per_frame.size(), 91u);
  ASSERT_EQ(a.live.size(), 91u);
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_EQ(a.labels, TeachLabels(log, 0, 1, Fixed()));
  // Other options, other labels file UUID.
  TeacherOptions o = Fixed();
  o.block_opponent_reach = 0.2;
  EXPECT_NE(TeachLabels(log, 0, 1, o).uuid, a.labels.uuid);
  // Without edited_at, the clock is used.
  TeacherOptions now = Fixed();
  now.edited_at.reset();
  const io::LabelSet c = TeachLabels(log, 0, 1, now);
  ASSERT_FALSE(c.intervals.empty());
  EXPECT_GT(c.intervals[0].edited_at, 1.7e9);
}

TEST(Teacher, Errors) {
  io::GameLog log = MakeLog(30, &QuietScene);
  EXPECT_THROW(TeachLabels(log, 0, 2), UsageError);
  EXPECT_THROW(TeachLabels(log, -1, 1), UsageError);
  EXPECT_THROW(TeachLabels(log, 0, 0), UsageError);  // same team
  TeacherOptions bad;
  bad.sweep_reach = -1.0;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("sweep_reach"), std::string::npos);
  EXPECT_THROW(TeachLabels(log, 0, 1, bad), UsageError);
  bad = {};
  bad.hysteresis = 2.0;
  EXPECT_FALSE(bad.IsValid(nullptr));
  bad = {};
  bad.situation.velocity_window = 0.0;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("situation"), std::string::npos);
  bad = {};
  bad.annotator = "";
  EXPECT_FALSE(bad.IsValid(nullptr));
  EXPECT_TRUE(TeacherOptions{}.IsValid(nullptr));

  io::GameLog broken = log;
  broken.ball.pop_back();
  try {
    TeachLabels(broken, 0, 1);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.field(), "/ball");
  }
  broken = log;
  broken.time[5] = broken.time[4];
  try {
    TeachLabels(broken, 0, 1);
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.field(), "/time");
  }
  broken = log;
  broken.robots[7].position.x = std::nan("");
  EXPECT_THROW(TeachLabels(broken, 0, 1), DataError);
  broken = log;
  broken.events = {{31, io::EventKind::kGoal, 0}};
  EXPECT_THROW(TeachLabels(broken, 0, 1), DataError);
  broken = log;
  broken.header.frame_period = 0.0;
  EXPECT_THROW(TeachLabels(broken, 0, 1), DataError);
}

}  // namespace
}  // namespace soty::rules

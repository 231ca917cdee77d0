// The ten situation variables on hand-worked positions, their edge cases, symmetry properties
// over random scenes, and the frame-rate independence of the velocity estimates.
// Field: mirosot96, length 1.30 m, so the goal lines are x = -0.65 and x = +0.65 and the goal
// centres (-0.65, 0) and (0.65, 0).
#include "soty/features/situation.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "soty/core/random.hpp"

namespace soty {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kTol = 1e-12;

const FieldGeometry& Field() {
  static const FieldGeometry f = FieldGeometry::Mirosot96();
  return f;
}

void ExpectVectorNear(const SituationVector& a, const SituationVector& b, double tol) {
  for (int k = 0; k < kNumSituationVariables; ++k) {
    EXPECT_NEAR(a[k], b[k], tol) << kSituationNames[k];
  }
}

// R at (-0.3, 0) heading 0 moving (0.2, 0); ball at (0, 0.3) moving (0.3, -0.4);
// O at (0.4, 0.6) moving (-0.3, -0.4). R defends -x.
Scene BasicScene() {
  Scene s;
  s.ball = {0.0, 0.3};
  s.ball_velocity = {0.3, -0.4};
  s.home = Pose{{-0.3, 0.0}, 0.0};
  s.home_velocity = {0.2, 0.0};
  s.opponent = Pose{{0.4, 0.6}, 0.0};
  s.opponent_velocity = {-0.3, -0.4};
  return s;
}

TEST(Situation, HandWorkedBasicScene) {
  const SituationVector v = ComputeSituation(Field(), Side::kNegX, BasicScene());
  // theta_BR: moving direction (1, 0); R->ball = (0.3, 0.3): 45 degrees.
  EXPECT_NEAR(v[kThetaBR], kPi / 4, kTol);
  // theta_BO: moving direction (-0.6, -0.8); O->ball = (-0.4, -0.3), unit (-0.8, -0.6);
  // cos = 0.48 + 0.48 = 0.96.
  EXPECT_NEAR(v[kThetaBO], std::acos(0.96), 1e-9);
  // D_BR = |(0.3, 0.3)| = 0.3 sqrt(2).
  EXPECT_NEAR(v[kDBR], 0.3 * std::sqrt(2.0), kTol);
  // D_BO = |(-0.4, -0.3)| = 0.5.
  EXPECT_NEAR(v[kDBO], 0.5, kTol);
  // D_BRG = |(0 + 0.65, 0.3)| = sqrt(0.4225 + 0.09) = sqrt(0.5125).
  EXPECT_NEAR(v[kDBRG], std::sqrt(0.5125), kTol);
  // D_IRG: d = B - O = (-0.4, -0.3); from B to x = -0.65: s = -0.65 / -0.4 = 1.625;
  // I.y = 0.3 + 1.625 * -0.3 = -0.1875.
  EXPECT_NEAR(v[kDIRG], 0.1875, kTol);
  // D_BOG = |(0 - 0.65, 0.3)| = sqrt(0.5125).
  EXPECT_NEAR(v[kDBOG], std::sqrt(0.5125), kTol);
  // D_IOG: d = B - R = (0.3, 0.3); s = 0.65 / 0.3; I.y = 0.3 + 0.65 = 0.95 (< cap 1.0).
  EXPECT_NEAR(v[kDIOG], 0.95, kTol);
  // V_B = |(0.3, -0.4)| = 0.5, V_O = |(-0.3, -0.4)| = 0.5.
  EXPECT_NEAR(v[kVB], 0.5, kTol);
  EXPECT_NEAR(v[kVO], 0.5, kTol);
}

TEST(Situation, HomeRobotDefendingPositiveX) {
  // R defends +x, stands still at (0.4, 0.1) with heading +pi/2; ball at (0.2, 0.15);
  // O at (-0.1, -0.2) heading 0, still. In R's frame (rotated by pi): R (-0.4, -0.1) heading
  // -pi/2 (unit (0, -1)), ball (-0.2, -0.15), O (0.1, 0.2) heading pi (unit (-1, 0)).
  Scene s;
  s.ball = {0.2, 0.15};
  s.home = Pose{{0.4, 0.1}, kPi / 2};
  s.opponent = Pose{{-0.1, -0.2}, 0.0};
  const SituationVector v = ComputeSituation(Field(), Side::kPosX, s);
  // theta_BR: R->ball (0.2, -0.05), heading (0, -1): atan2(|cross|, dot) = atan2(0.2, 0.05).
  EXPECT_NEAR(v[kThetaBR], std::atan2(0.2, 0.05), kTol);
  // theta_BO: O->ball (-0.3, -0.35), heading (-1, 0): atan2(0.35, 0.3).
  EXPECT_NEAR(v[kThetaBO], std::atan2(0.35, 0.3), kTol);
  EXPECT_NEAR(v[kDBR], std::hypot(0.2, 0.05), kTol);
  EXPECT_NEAR(v[kDBO], std::hypot(0.3, 0.35), kTol);
  // D_BRG: R's own goal is the field's +x goal: |(0.2 - 0.65, 0.15)| = hypot(0.45, 0.15).
  EXPECT_NEAR(v[kDBRG], std::hypot(0.45, 0.15), kTol);
  // D_BOG: the field's -x goal: |(0.2 + 0.65, 0.15)| = hypot(0.85, 0.15).
  EXPECT_NEAR(v[kDBOG], std::hypot(0.85, 0.15), kTol);
  // D_IOG (R frame): d = (0.2, -0.05); s = (0.65 + 0.2) / 0.2 = 4.25;
  // I.y = -0.15 + 4.25 * -0.05 = -0.3625.
  EXPECT_NEAR(v[kDIOG], 0.3625, kTol);
  // D_IRG (R frame): d = B - O = (-0.3, -0.35); s = (-0.65 + 0.2) / -0.3 = 1.5;
  // I.y = -0.15 + 1.5 * -0.35 = -0.675 -> 0.675.
  EXPECT_NEAR(v[kDIRG], 0.675, kTol);
  EXPECT_NEAR(v[kVB], 0.0, kTol);
  EXPECT_NEAR(v[kVO], 0.0, kTol);
}

TEST(Situation, StillRobotUsesHeading) {
  Scene s;
  s.ball = {0.0, 0.2};
  s.home = Pose{{0.0, 0.0}, 0.0};  // heading +x; ball straight to the left: 90 degrees
  s.opponent = Pose{{0.3, 0.2}, kPi};  // heading -x, ball straight ahead
  // Below still_speed (0.02 m/s): the velocity is ignored, the heading counts.
  s.home_velocity = {0.0, 0.015};  // would give 0 degrees if used
  s.opponent_velocity = {0.0, -0.019};  // would give 90 degrees if used
  SituationVector v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_NEAR(v[kThetaBR], kPi / 2, kTol);
  EXPECT_NEAR(v[kThetaBO], 0.0, kTol);
  // At or above still_speed the velocity direction counts.
  s.home_velocity = {0.0, 0.02};
  s.opponent_velocity = {0.0, -0.5};
  v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_NEAR(v[kThetaBR], 0.0, kTol);
  EXPECT_NEAR(v[kThetaBO], kPi / 2, kTol);
  // Moving backwards (velocity opposite to the heading) away from the ball: pi.
  s.home_velocity = {0.0, -0.3};
  v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_NEAR(v[kThetaBR], kPi, kTol);
  // A zero velocity with still_speed 0 also falls back to the heading.
  SituationParams p;
  p.still_speed = 0.0;
  s.home_velocity = {0.0, 0.0};
  v = ComputeSituation(Field(), Side::kNegX, s, p);
  EXPECT_NEAR(v[kThetaBR], kPi / 2, kTol);
}

TEST(Situation, BallOnTheRobotGivesZeroAngle) {
  Scene s;
  s.ball = {0.1, 0.1};
  s.home = Pose{{0.1, 0.1}, 1.0};
  s.opponent = Pose{{0.1, 0.1}, -2.0};
  const SituationVector v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_EQ(v[kThetaBR], 0.0);
  EXPECT_EQ(v[kThetaBO], 0.0);
  EXPECT_EQ(v[kDBR], 0.0);
  // O on the ball: no line at all, so D_IRG is capped (as is D_IOG).
  EXPECT_EQ(v[kDIRG], 1.0);
  EXPECT_EQ(v[kDIOG], 1.0);
}

TEST(Situation, LineParallelToGoalLineIsCapped) {
  Scene s;
  s.home = Pose{{-0.2, -0.3}, 0.0};
  // O (0, -0.2) -> ball (0, 0.1): d = (0, 0.3), parallel to the goal lines.
  s.ball = {0.0, 0.1};
  s.opponent = Pose{{0.0, -0.2}, 0.0};
  s.home = Pose{{0.0, -0.3}, 0.0};  // R -> ball parallel too
  SituationVector v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_EQ(v[kDIRG], 1.0);
  EXPECT_EQ(v[kDIOG], 1.0);
  // Nearly parallel: d = (-0.001, 0.3); I.y = 0.1 + (-0.65)(0.3)/(-0.001) = 195.1 -> cap.
  s.opponent = Pose{{0.001, -0.2}, 0.0};
  v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_EQ(v[kDIRG], 1.0);
  // The cap is a parameter.
  SituationParams p;
  p.max_intercept_distance = 1000.0;
  v = ComputeSituation(Field(), Side::kNegX, s, p);
  EXPECT_NEAR(v[kDIRG], 195.1, 1e-9);
}

TEST(Situation, RayPointingAwayFromGoalIsCapped) {
  Scene s;
  // O (-0.3, 0) -> ball (0, 0.1): d.x = +0.3 heads towards +x, away from R's goal. The line
  // extended backwards would meet x = -0.65 at y = 0.1 - 0.65 * 0.1 / 0.3 = -0.1167, inside
  // the mouth, but O is not pushing the ball that way: cap.
  s.ball = {0.0, 0.1};
  s.opponent = Pose{{-0.3, 0.0}, 0.0};
  // R (0.3, 0) -> ball: d.x = -0.3, away from the opponent goal: cap.
  s.home = Pose{{0.3, 0.0}, 0.0};
  const SituationVector v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_EQ(v[kDIRG], 1.0);
  EXPECT_EQ(v[kDIOG], 1.0);
}

TEST(Situation, InterceptBeyondCapIsCapped) {
  Scene s;
  // O (0.1, 0) -> ball (0, 0.2): d = (-0.1, 0.2); I.y = 0.2 + (-0.65)(0.2)/(-0.1) = 1.5.
  s.ball = {0.0, 0.2};
  s.opponent = Pose{{0.1, 0.0}, 0.0};
  s.home = Pose{{-0.5, 0.0}, 0.0};
  SituationVector v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_EQ(v[kDIRG], 1.0);
  SituationParams p;
  p.max_intercept_distance = 2.0;
  v = ComputeSituation(Field(), Side::kNegX, s, p);
  EXPECT_NEAR(v[kDIRG], 1.5, kTol);
  // D_IOG: R (-0.5, 0) -> ball (0, 0.2): d = (0.5, 0.2); I.y = 0.2 + 0.65 * 0.2 / 0.5 = 0.46.
  EXPECT_NEAR(v[kDIOG], 0.46, kTol);
}

TEST(Situation, BallOnGoalLine) {
  Scene s;
  // Ball on R's goal line at y = 0.1: I is the ball itself whatever the (goal-ward) line.
  s.ball = {-0.65, 0.1};
  s.opponent = Pose{{-0.3, 0.3}, 0.0};  // d = (-0.35, -0.2)
  s.home = Pose{{-0.6, -0.2}, 0.0};
  SituationVector v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_NEAR(v[kDIRG], 0.1, kTol);
  EXPECT_NEAR(v[kDBRG], 0.1, kTol);
  // D_BOG = |(-1.3, 0.1)|.
  EXPECT_NEAR(v[kDBOG], std::hypot(1.3, 0.1), kTol);
  // R (-0.6, -0.2) -> ball: d = (-0.05, 0.3), away from the opponent goal: cap.
  EXPECT_EQ(v[kDIOG], 1.0);
  // Ball on the opponent's goal line, R pushing it from (0.3, -0.1): d = (0.35, 0.15); I = B.
  s.ball = {0.65, 0.05};
  s.home = Pose{{0.3, -0.1}, 0.0};
  v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_NEAR(v[kDIOG], 0.05, kTol);
  EXPECT_NEAR(v[kDBOG], 0.05, kTol);
  // Ball already past R's goal line (in the goal box) at (-0.7, 0); O (-0.3, 0.2) ->
  // d = (-0.4, -0.2): the line crossed x = -0.65 at y = 0 + 0.05 * -0.2 / -0.4 = 0.025.
  s.ball = {-0.7, 0.0};
  s.opponent = Pose{{-0.3, 0.2}, 0.0};
  v = ComputeSituation(Field(), Side::kNegX, s);
  EXPECT_NEAR(v[kDIRG], 0.025, kTol);
}

TEST(Situation, VssField) {
  // vss3v3: length 1.50, goal lines x = +-0.75.
  const FieldGeometry vss = FieldGeometry::Vss3v3();
  Scene s;
  s.ball = {0.0, 0.0};
  s.opponent = Pose{{0.3, 0.1}, 0.0};  // d = (-0.3, -0.1); I.y = -0.75 * -0.1 / -0.3 = -0.25
  s.home = Pose{{-0.3, 0.1}, 0.0};     // d = (0.3, -0.1); I.y = 0.75 * -0.1 / 0.3 = -0.25
  const SituationVector v = ComputeSituation(vss, Side::kNegX, s);
  EXPECT_NEAR(v[kDBRG], 0.75, kTol);
  EXPECT_NEAR(v[kDBOG], 0.75, kTol);
  EXPECT_NEAR(v[kDIRG], 0.25, kTol);
  EXPECT_NEAR(v[kDIOG], 0.25, kTol);
}

Scene RandomScene(Rng& rng) {
  const FieldGeometry& f = Field();
  auto pos = [&] {
    return Vec2{Uniform(rng, -f.HalfLength(), f.HalfLength()),
                Uniform(rng, -f.HalfWidth(), f.HalfWidth())};
  };
  auto vel = [&](double max_speed) {
    const double r = Uniform01(rng);
    if (r < 0.15) return Vec2{};                                         // standing
    if (r < 0.3) return FromPolar(Uniform(rng, 0.0, 0.02), Uniform(rng, -kPi, kPi));  // creeping
    return FromPolar(Uniform(rng, 0.0, max_speed), Uniform(rng, -kPi, kPi));
  };
  Scene s;
  s.ball = pos();
  s.ball_velocity = vel(2.0);
  s.home = Pose{pos(), Uniform(rng, -kPi, kPi)};
  s.home_velocity = vel(1.0);
  s.opponent = Pose{pos(), Uniform(rng, -kPi, kPi)};
  s.opponent_velocity = vel(1.0);
  // Now and then put the ball on a goal line or a robot on the ball's x.
  const double r = Uniform01(rng);
  if (r < 0.05) s.ball.x = -f.HalfLength();
  else if (r < 0.1) s.opponent.position.x = s.ball.x;
  else if (r < 0.15) s.home.position.x = s.ball.x;
  return s;
}

Scene ReflectY(const Scene& s) {
  auto r = [](Vec2 v) { return Vec2{v.x, -v.y}; };
  Scene m = s;
  m.ball = r(s.ball);
  m.ball_velocity = r(s.ball_velocity);
  m.home = Pose{r(s.home.position), WrapAngle(-s.home.heading)};
  m.home_velocity = r(s.home_velocity);
  m.opponent = Pose{r(s.opponent.position), WrapAngle(-s.opponent.heading)};
  m.opponent_velocity = r(s.opponent_velocity);
  return m;
}

TEST(Situation, MirroringAndSwappingSidesGivesTheSameVector) {
  Rng rng(20261214);
  for (int n = 0; n < 20000; ++n) {
    const Scene s = RandomScene(rng);
    for (Side side : {Side::kNegX, Side::kPosX}) {
      const SituationVector a = ComputeSituation(Field(), side, s);
      const SituationVector b = ComputeSituation(Field(), Opposite(side), MirrorScene(s));
      ExpectVectorNear(a, b, kTol);
      if (HasFailure()) {
        ADD_FAILURE() << "scene " << n;
        return;
      }
    }
  }
}

TEST(Situation, ReflectingYKeepsEveryVariable) {
  // Distances are unchanged by the reflection and the angles are unsigned, so the whole
  // vector is unchanged.
  Rng rng(7);
  for (int n = 0; n < 20000; ++n) {
    const Scene s = RandomScene(rng);
    for (Side side : {Side::kNegX, Side::kPosX}) {
      ExpectVectorNear(ComputeSituation(Field(), side, s),
                       ComputeSituation(Field(), side, ReflectY(s)), kTol);
      if (HasFailure()) {
        ADD_FAILURE() << "scene " << n;
        return;
      }
    }
  }
}

TEST(Situation, RangesHoldOverRandomScenes) {
  Rng rng(99);
  const SituationParams p;
  for (int n = 0; n < 20000; ++n) {
    const Scene s = RandomScene(rng);
    const SituationVector v = ComputeSituation(Field(), Side::kNegX, s, p);
    for (double x : v) ASSERT_TRUE(std::isfinite(x));
    ASSERT_GE(v[kThetaBR], 0.0);
    ASSERT_LE(v[kThetaBR], kPi);
    ASSERT_GE(v[kThetaBO], 0.0);
    ASSERT_LE(v[kThetaBO], kPi);
    ASSERT_GE(v[kDIRG], 0.0);
    ASSERT_LE(v[kDIRG], p.max_intercept_distance);
    ASSERT_GE(v[kDIOG], 0.0);
    ASSERT_LE(v[kDIOG], p.max_intercept_distance);
    for (int k : {kDBR, kDBO, kDBRG, kDBOG, kVB, kVO}) ASSERT_GE(v[k], 0.0);
  }
}

TEST(Situation, MirrorSceneTwiceIsIdentity) {
  Rng rng(3);
  for (int n = 0; n < 100; ++n) {
    const Scene s = RandomScene(rng);
    const Scene m = MirrorScene(MirrorScene(s));
    EXPECT_EQ(m.ball, s.ball);
    EXPECT_EQ(m.home.position, s.home.position);
    EXPECT_NEAR(WrapAngle(m.home.heading - s.home.heading), 0.0, 1e-15);
    EXPECT_NEAR(WrapAngle(m.opponent.heading - s.opponent.heading), 0.0, 1e-15);
  }
}

TEST(SituationParams, Validation) {
  std::string why;
  EXPECT_TRUE(SituationParams{}.IsValid(&why));
  SituationParams p;
  p.still_speed = -1.0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("still_speed"), std::string::npos);
  p = {};
  p.max_intercept_distance = 0.0;
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("max_intercept_distance"), std::string::npos);
  p = {};
  p.velocity_window = std::nan("");
  EXPECT_FALSE(p.IsValid(&why));
  EXPECT_NE(why.find("velocity_window"), std::string::npos);
  p.velocity_window = 0.0;
  EXPECT_FALSE(p.IsValid(nullptr));
}

// ---- velocities -----------------------------------------------------------------------

Vec2 Curve(double t) { return {0.3 * t + 0.2 * std::sin(2.0 * t), 0.1 * std::cos(3.0 * t)}; }

struct Track {
  std::vector<double> t;
  std::vector<Vec2> p;
};
Track Sample(double hz, double duration, Vec2 (*f)(double)) {
  Track tr;
  const int n = static_cast<int>(std::lround(duration * hz));
  for (int k = 0; k <= n; ++k) {
    const double t = k / hz;
    tr.t.push_back(t);
    tr.p.push_back(f(t));
  }
  return tr;
}

TEST(Velocity, ConstantVelocityIsExactAtAnyRate) {
  auto line = [](double t) { return Vec2{0.1 + 0.4 * t, -0.2 - 0.3 * t}; };
  for (double hz : {30.0, 45.0, 60.0, 120.0}) {
    const Track tr = Sample(hz, 2.0, +line);
    for (std::size_t i = 1; i < tr.t.size(); ++i) {
      const Vec2 v = EstimateVelocity(tr.t, tr.p, i, 0.1);
      ASSERT_NEAR(v.x, 0.4, 1e-9) << hz << " Hz, frame " << i;
      ASSERT_NEAR(v.y, -0.3, 1e-9) << hz << " Hz, frame " << i;
    }
  }
}

TEST(Velocity, IndependentOfFrameRate) {
  // The same smooth motion at 30 Hz and 120 Hz (and 45 Hz, where t - window falls between
  // samples): at common times past the first window the estimates agree with each other and
  // with the exact window quotient (p(t) - p(t - 0.1)) / 0.1. The only difference is the
  // linear interpolation of p(t - w) at 45 Hz: at most h^2/8 |p''| / w ~ 1e-3 m/s.
  const double w = 0.1;
  const Track a = Sample(30.0, 3.0, &Curve);
  const Track b = Sample(120.0, 3.0, &Curve);
  const Track c = Sample(45.0, 3.0, &Curve);
  for (std::size_t i = 3; i < a.t.size(); ++i) {
    const std::size_t j = 4 * i;  // the same instant at 120 Hz
    ASSERT_NEAR(a.t[i], b.t[j], 1e-12);
    const Vec2 va = EstimateVelocity(a.t, a.p, i, w);
    const Vec2 vb = EstimateVelocity(b.t, b.p, j, w);
    const Vec2 exact = (Curve(a.t[i]) - Curve(a.t[i] - w)) / w;
    EXPECT_NEAR(va.x, vb.x, 1e-9);
    EXPECT_NEAR(va.y, vb.y, 1e-9);
    EXPECT_NEAR(va.x, exact.x, 1e-9);
    EXPECT_NEAR(va.y, exact.y, 1e-9);
    if (i % 2 == 0) {
      const std::size_t k = i * 3 / 2;  // the same instant at 45 Hz
      const Vec2 vc = EstimateVelocity(c.t, c.p, k, w);
      EXPECT_NEAR(vc.x, va.x, 1.5e-3);
      EXPECT_NEAR(vc.y, va.y, 1.5e-3);
    }
  }
}

TEST(Velocity, EarlyTrackUsesOldestSample) {
  const std::vector<double> t = {0.0, 0.02, 0.04};
  const std::vector<Vec2> p = {{0.0, 0.0}, {0.01, 0.0}, {0.03, 0.01}};
  EXPECT_EQ(EstimateVelocity(t, p, 0, 0.1), Vec2());
  // (0.01 - 0) / 0.02 = 0.5
  EXPECT_NEAR(EstimateVelocity(t, p, 1, 0.1).x, 0.5, kTol);
  // (0.03, 0.01) / 0.04 = (0.75, 0.25)
  EXPECT_NEAR(EstimateVelocity(t, p, 2, 0.1).x, 0.75, kTol);
  EXPECT_NEAR(EstimateVelocity(t, p, 2, 0.1).y, 0.25, kTol);
}

TEST(Velocity, InterpolatesTheWindowStart) {
  // Samples at 0, 0.04, 0.08, 0.12; window 0.1 at t = 0.12 starts at 0.02, halfway between
  // the first two: p(0.02) = (0.5 * 0 + 0.5 * 0.04, 0) = (0.02, 0); v = (0.2 - 0.02) / 0.1.
  const std::vector<double> t = {0.0, 0.04, 0.08, 0.12};
  const std::vector<Vec2> p = {{0.0, 0.0}, {0.04, 0.0}, {0.1, 0.0}, {0.2, 0.0}};
  EXPECT_NEAR(EstimateVelocity(t, p, 3, 0.1).x, 1.8, 1e-12);
}

TEST(Velocity, TrackerMatchesOfflineEstimate) {
  // Irregular frame times, as from a camera with jitter.
  Rng rng(5);
  std::vector<double> t;
  std::vector<Vec2> p;
  double now = 0.0;
  for (int k = 0; k < 600; ++k) {
    t.push_back(now);
    p.push_back(Curve(now) + Vec2{Normal(rng, 0.0, 0.001), Normal(rng, 0.0, 0.001)});
    now += Uniform(rng, 0.005, 0.03);
  }
  for (double w : {0.05, 0.1, 0.25}) {
    VelocityTracker tracker(w);
    EXPECT_EQ(tracker.Velocity(), Vec2());
    for (std::size_t i = 0; i < t.size(); ++i) {
      tracker.Push(t[i], p[i]);
      const Vec2 online = tracker.Velocity();
      const Vec2 offline = EstimateVelocity(t, p, i, w);
      ASSERT_NEAR(online.x, offline.x, 1e-12) << "frame " << i;
      ASSERT_NEAR(online.y, offline.y, 1e-12) << "frame " << i;
      // It keeps only what the window needs: never more than window / min_dt + 2 samples.
      ASSERT_LE(tracker.size(), static_cast<std::size_t>(w / 0.005) + 2);
    }
    tracker.Reset();
    EXPECT_EQ(tracker.size(), 0u);
    EXPECT_EQ(tracker.Velocity(), Vec2());
  }
}

// ---- scenes from tracks ---------------------------------------------------------------

TEST(SceneFromTracks, VelocitiesStayInsideTheSegment) {
  // 60 Hz; everything moves at constant velocity, then at frame 30 the referee places the
  // robots and the ball elsewhere (a kick-off) and they move on at other velocities.
  std::vector<double> t;
  std::vector<Vec2> ball;
  std::vector<Pose> home, opp;
  for (int k = 0; k < 60; ++k) {
    const double tk = k / 60.0;
    t.push_back(tk);
    if (k < 30) {
      ball.push_back(Vec2{0.5 * tk, 0.0});
      home.push_back(Pose{{-0.3, 0.2 * tk}, 0.5});
      opp.push_back(Pose{{0.3 - 0.1 * tk, 0.0}, 1.0});
    } else {
      const double u = tk - 0.5;
      ball.push_back(Vec2{0.0, -0.4 * u});
      home.push_back(Pose{{-0.5 + 0.3 * u, 0.0}, 0.0});
      opp.push_back(Pose{{0.5, 0.1 * u}, kPi});
    }
  }
  // Frame 20: inside the first segment.
  Scene s = SceneFromTracks(t, ball, home, opp, 20);
  EXPECT_NEAR(s.ball_velocity.x, 0.5, 1e-9);
  EXPECT_NEAR(s.home_velocity.y, 0.2, 1e-9);
  EXPECT_NEAR(s.opponent_velocity.x, -0.1, 1e-9);
  EXPECT_EQ(s.home, home[20]);
  // Frame 33 with first_frame 30: only frames 30..33 count, so the teleport is not seen.
  s = SceneFromTracks(t, ball, home, opp, 33, {}, 30);
  EXPECT_NEAR(s.ball_velocity.y, -0.4, 1e-9);
  EXPECT_NEAR(s.ball_velocity.x, 0.0, 1e-9);
  EXPECT_NEAR(s.home_velocity.x, 0.3, 1e-9);
  EXPECT_NEAR(s.opponent_velocity.y, 0.1, 1e-9);
  // At the segment start itself, velocities are zero.
  s = SceneFromTracks(t, ball, home, opp, 30, {}, 30);
  EXPECT_EQ(s.ball_velocity, Vec2());
  // Without first_frame the jump shows up as a huge speed.
  s = SceneFromTracks(t, ball, home, opp, 33);
  EXPECT_GT(s.ball_velocity.Norm(), 1.0);

  // The whole-track helper agrees frame by frame.
  const std::vector<std::size_t> starts = {30};
  const auto track = ComputeSituationTrack(Field(), Side::kPosX, t, ball, home, opp, starts);
  ASSERT_EQ(track.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Scene si = SceneFromTracks(t, ball, home, opp, i, {}, i < 30 ? 0 : 30);
    ExpectVectorNear(track[i], ComputeSituation(Field(), Side::kPosX, si), 0.0);
  }
}

}  // namespace
}  // namespace soty

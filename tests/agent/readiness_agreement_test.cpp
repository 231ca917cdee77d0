// The teacher (rules/teacher) and the ASM's intervention module (agent/modules) judge R's
// readiness with the same rules: over the same random scenes, with the danger rules opened
// wide, the teacher marks sweep_ball (block) exactly where the intervention module lets a
// sweep_ball (block) output fire, both when the action starts and while it runs.
#include <gtest/gtest.h>

#include <array>
#include <numbers>

#include "soty/agent/modules.hpp"
#include "soty/core/random.hpp"
#include "soty/rules/teacher.hpp"

namespace soty::agent {
namespace {

Scene RandomScene(Rng& rng, const FieldGeometry& f) {
  auto point = [&] {
    return Vec2{Uniform(rng, -f.HalfLength() + 0.05, f.HalfLength() - 0.05),
                Uniform(rng, -f.HalfWidth() + 0.05, f.HalfWidth() - 0.05)};
  };
  auto velocity = [&] { return Vec2{Uniform(rng, -0.6, 0.6), Uniform(rng, -0.6, 0.6)}; };
  Scene s;
  s.ball = point();
  s.ball_velocity = velocity();
  s.home = {point(), Uniform(rng, -3.14, 3.14)};
  s.home_velocity = velocity();
  s.opponent = {point(), Uniform(rng, -3.14, 3.14)};
  s.opponent_velocity = velocity();
  return s;
}

// A scene near `s` (R and the ball moved a little), as the next frames of a run.
Scene Nudge(Rng& rng, Scene s) {
  s.ball += Vec2{Uniform(rng, -0.03, 0.03), Uniform(rng, -0.03, 0.03)};
  s.home.position += Vec2{Uniform(rng, -0.03, 0.03), Uniform(rng, -0.03, 0.03)};
  return s;
}

// Teacher options whose danger rules for `action` always hold and never for the other.
rules::TeacherOptions OnlyReadiness(LabelClass action) {
  rules::TeacherOptions t;
  t.check_readiness = true;
  const bool sweep = action == LabelClass::kSweepBall;
  t.sweep_ball_x = sweep ? 10.0 : -10.0;
  t.sweep_danger_distance = t.sweep_opponent_reach = t.sweep_reach = 10.0;
  t.sweep_lead = 10.0;
  t.block_mouth_margin = t.block_opponent_reach = t.block_danger_distance = 10.0;
  t.block_lead = sweep ? 10.0 : -10.0;  // D_BO <= D_BR - lead: never (sweep) / always (block)
  t.block_opponent_angle = std::numbers::pi;
  t.hysteresis = 0.0;
  t.hysteresis_distance = 0.0;
  return t;
}

void ExpectAgreement(LabelClass action, Side side) {
  AgentConfig config;
  config.side = side;
  const FieldGeometry& f = config.field;
  const rules::TeacherOptions teacher = OnlyReadiness(action);
  const std::array<double, 2> fire =
      action == LabelClass::kSweepBall ? std::array<double, 2>{1.0, 0.0} : std::array<double, 2>{0.0, 1.0};
  const ActionId id = action == LabelClass::kSweepBall ? ActionId::kSweepBall : ActionId::kBlock;
  Rng rng(action == LabelClass::kSweepBall ? 11 : 12);
  int agreed_on_fire = 0, agreed_on_hold = 0;
  for (int i = 0; i < 4000; ++i) {
    Intervention module(config, [fire](const Scene&, const SituationVector&) { return fire; });
    LabelClass current = LabelClass::kNone;
    Scene s = RandomScene(rng, f);
    for (int step = 0; step < 3; ++step) {  // the start, then two frames of the run
      const SituationVector v = ComputeSituation(f, side, s, teacher.situation);
      current = rules::JudgeFrame(f, side, s, v, current, teacher);
      const InterventionOutput out = module.Step(s);
      ASSERT_EQ(current == action, out.action == id)
          << "scene " << i << " step " << step << ": teacher " << LabelClassName(current)
          << ", intervention " << static_cast<int>(out.action);
      if (current == action) ++(step == 0 ? agreed_on_fire : agreed_on_hold);
      s = Nudge(rng, s);
    }
  }
  // Both outcomes occur often enough for the agreement to mean something.
  EXPECT_GT(agreed_on_fire, 200);
  EXPECT_LT(agreed_on_fire, 3800);
  EXPECT_GT(agreed_on_hold, 200);
}

TEST(ReadinessAgreement, SweepBall) {
  ExpectAgreement(LabelClass::kSweepBall, Side::kNegX);
  ExpectAgreement(LabelClass::kSweepBall, Side::kPosX);
}

TEST(ReadinessAgreement, Block) {
  ExpectAgreement(LabelClass::kBlock, Side::kNegX);
  ExpectAgreement(LabelClass::kBlock, Side::kPosX);
}

}  // namespace
}  // namespace soty::agent

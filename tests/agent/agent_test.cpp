// The Agent: modules wired together, frame by frame.
#include "soty/agent/agent.hpp"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "soty/core/error.hpp"

namespace soty::agent {
namespace {

constexpr double kDt = 1.0 / 60.0;

Observation Obs(double t, Vec2 robot, Vec2 ball, PlayState state = PlayState::kPlay) {
  Observation o;
  o.time = t;
  o.state = state;
  o.ball = ball;
  o.self = {robot, 0.0};
  o.has_opponent = false;
  return o;
}

nn::Model ConstantModel(double sweep_bias, double block_bias) {
  nn::Model m;
  m.net = nn::Mlp({10, 2}, 1.0);
  Eigen::VectorXd b(2);
  b << sweep_bias, block_bias;
  m.net.SetBias(0, b);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  m.output_names = {"sweep_ball", "block"};
  m.threshold = 0.5;
  return m;
}

TEST(AgentConfig, DefaultsAreValidAndBadValuesAreNamed) {
  std::string why;
  EXPECT_TRUE(AgentConfig{}.IsValid(&why)) << why;
  AgentConfig c;
  c.aggression = 1.5;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("aggression"), std::string::npos);
  c = {};
  c.min_hold_frames = -1;
  EXPECT_FALSE(c.IsValid(&why));
  c = {};
  c.max_speed = 0.0;
  EXPECT_FALSE(c.IsValid(&why));
  c = {};
  c.intervention_threshold = 1.5;
  EXPECT_FALSE(c.IsValid(&why));
  c = {};
  c.field.goal_width = -1.0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("field"), std::string::npos);
  c = {};
  c.actions.block_level = 9;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("actions"), std::string::npos);
  c = {};
  c.supervisor.backoff_time = 0.0;
  EXPECT_FALSE(c.IsValid(&why));
  EXPECT_NE(why.find("supervisor"), std::string::npos);
  c = {};
  c.aggression = -0.1;
  EXPECT_THROW(Agent{c}, UsageError);
}

TEST(Agent, HoldsAtKickoffThenGoesAtOnce) {
  Agent a(AgentConfig{});
  EXPECT_FALSE(a.has_intervention());
  for (int f = 0; f < 10; ++f) {
    const Decision d = a.Step(Obs(f * kDt, {-0.08, 0.0}, {0.0, 0.0}, PlayState::kKickoff));
    EXPECT_EQ(d.action, ActionId::kStop);
    EXPECT_TRUE(d.supervised);
    EXPECT_EQ(d.command.velocity_level, 0);
  }
  const Decision go = a.Step(Obs(10 * kDt, {-0.08, 0.0}, {0.0, 0.0}));
  EXPECT_EQ(go.action, ActionId::kShoot);
  EXPECT_FALSE(go.supervised);
  EXPECT_FALSE(go.command.exit_action);  // exit_on_switch is off by default
  EXPECT_EQ(go.command.velocity_level, 7);
  const Decision next = a.Step(Obs(11 * kDt, {-0.075, 0.0}, {0.0, 0.0}));
  EXPECT_EQ(next.action, ActionId::kShoot);
  EXPECT_FALSE(next.command.exit_action);
}

TEST(Agent, ExitBitOnTheFirstFrameOfANewActionWhenAskedFor) {
  AgentConfig c;
  c.actions.exit_on_switch = true;
  Agent a(c);
  a.Step(Obs(0.0, {-0.08, 0.0}, {0.0, 0.0}, PlayState::kKickoff));
  EXPECT_TRUE(a.Step(Obs(kDt, {-0.08, 0.0}, {0.0, 0.0})).command.exit_action);
  EXPECT_FALSE(a.Step(Obs(2 * kDt, {-0.075, 0.0}, {0.0, 0.0})).command.exit_action);
}

TEST(Agent, DefendingPlusXShootsTowardsMinusX) {
  AgentConfig c;
  c.side = Side::kPosX;
  Agent a(c);
  Observation o = Obs(0.0, {0.08, 0.0}, {0.0, 0.0});
  o.self.heading = std::numbers::pi;
  const Decision d = a.Step(o);
  EXPECT_EQ(d.action, ActionId::kShoot);
  EXPECT_LT(d.command.destination.x, -0.65);
  EXPECT_FALSE(d.command.backwards);
}

// The ball sits alternately at 38 and 43 degrees off +x as seen from the robot, across the
// boundary of the intercept cone (0.70 rad = 40.1 degrees): the internal motive would flip
// between intercept_ball and position_to_shoot every frame; the final selection may not.
int CountSwitches(const AgentConfig& c) {
  Agent a(c);
  int switches = 0;
  ActionId last = ActionId::kUnknown;
  for (int f = 0; f < 240; ++f) {
    const double angle = (f % 2 == 0 ? 38.0 : 43.0) * std::numbers::pi / 180.0;
    const Vec2 robot{-0.3, 0.0};
    const Vec2 ball = robot + FromPolar(0.3, -angle);
    const Decision d = a.Step(Obs(f * kDt, robot, ball));
    if (d.action != last) ++switches;
    last = d.action;
  }
  return switches;
}

TEST(Agent, NoChatteringAtABoundary) {
  EXPECT_LE(CountSwitches(AgentConfig{}), 3);
  // Control: with no hysteresis and no hold it does chatter (so the test can fail).
  AgentConfig bare;
  bare.min_hold_frames = 0;
  bare.actions.intercept_cone_keep = 0.0;
  EXPECT_GT(CountSwitches(bare), 60);
  // The hold alone bounds it to one switch per min_hold_frames.
  AgentConfig hold_only = bare;
  hold_only.min_hold_frames = 6;
  EXPECT_LE(CountSwitches(hold_only), 1 + 240 / 6);
}

TEST(Agent, SameInputsSameDecisions) {
  auto run = [] {
    Agent a(AgentConfig{});
    std::vector<Decision> out;
    for (int f = 0; f < 300; ++f) {
      const double t = f * kDt;
      const Vec2 ball{0.3 * std::sin(0.7 * t), 0.2 * std::cos(1.3 * t)};
      const Vec2 robot{-0.4 + 0.1 * std::sin(0.5 * t), 0.1 * std::cos(0.9 * t)};
      out.push_back(a.Step(Obs(t, robot, ball)));
    }
    return out;
  };
  const auto a = run(), b = run();
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].action, b[i].action);
    EXPECT_EQ(a[i].command, b[i].command);
  }
}

TEST(Agent, InterventionOverridesTheMotive) {
  Agent a(AgentConfig{}, ConstantModel(-4.0, 4.0));  // block at 0.982
  EXPECT_TRUE(a.has_intervention());
  Observation o = Obs(0.0, {-0.2, 0.0}, {0.0, 0.0});
  o.has_opponent = true;
  o.opponent = {{0.2, 0.0}, std::numbers::pi};
  const Decision d = a.Step(o);
  EXPECT_EQ(d.internal_motive, ActionId::kShoot);
  EXPECT_EQ(d.action, ActionId::kBlock);
  EXPECT_TRUE(d.intervened);
  EXPECT_EQ(d.intervention, ActionId::kBlock);
  EXPECT_NEAR(d.disturbance, 1.0 / (1.0 + std::exp(-4.0)), 1e-12);
  // Block: the robot stands on the ball - goal line, goal-side, 0.2 m from the ball (within
  // block_engage_distance) and facing it: it drives straight through the ball.
  EXPECT_NEAR(d.command.destination.x, -0.2 + 0.2 + 0.2, 1e-12);
  EXPECT_NEAR(d.command.destination.y, 0.0, 1e-12);
  EXPECT_EQ(d.command.velocity_level, 7);
  // In solo play the module has no opponent to judge and never fires.
  Agent solo(AgentConfig{}, ConstantModel(-4.0, 4.0));
  const Decision s = solo.Step(Obs(0.0, {-0.2, 0.0}, {0.0, 0.0}));
  EXPECT_EQ(s.action, ActionId::kShoot);
  EXPECT_FALSE(s.intervened);
  EXPECT_EQ(s.disturbance, 0.0);
}

TEST(Agent, SupervisorBeatsIntervention) {
  Agent a(AgentConfig{}, ConstantModel(4.0, -4.0));
  Observation o = Obs(0.0, {-0.2, 0.0}, {0.0, 0.0}, PlayState::kFreeBall);
  o.has_opponent = true;
  o.opponent = {{0.2, 0.0}, std::numbers::pi};
  const Decision d = a.Step(o);
  EXPECT_EQ(d.action, ActionId::kStop);
  EXPECT_TRUE(d.supervised);
  EXPECT_FALSE(d.intervened);
}

TEST(Agent, RejectsAModelOfTheWrongShape) {
  nn::Model m;
  m.net = nn::Mlp({10, 12, 6, 3}, 1.0);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  EXPECT_THROW(Agent(AgentConfig{}, m), DataError);
}

TEST(Agent, StuckRobotBacksOffAndResetForgetsIt) {
  Agent a(AgentConfig{});
  // Robot behind the ball, told to shoot, never moving (a jammed ball): after stuck_time the
  // supervisor backs it off.
  bool stuck = false;
  int f = 0;
  for (; f < 120 && !stuck; ++f) stuck = a.Step(Obs(f * kDt, {-0.2, 0.0}, {0.0, 0.0})).stuck;
  EXPECT_TRUE(stuck);
  EXPECT_NEAR(f * kDt, AgentConfig{}.supervisor.stuck_time, 3 * kDt);
  a.Reset();
  EXPECT_FALSE(a.Step(Obs(f * kDt, {-0.2, 0.0}, {0.0, 0.0})).stuck);
}

TEST(Agent, TimeGoingBackwardsRestartsTheEstimates) {
  Agent a(AgentConfig{});
  a.Step(Obs(1.0, {-0.2, 0.0}, {0.0, 0.0}));
  // A new game without Reset: no assertion, no crash, a sane decision.
  const Decision d = a.Step(Obs(0.0, {-0.2, 0.0}, {0.0, 0.0}));
  EXPECT_EQ(d.action, ActionId::kShoot);
}

}  // namespace
}  // namespace soty::agent

namespace soty::agent {
namespace {

// The agent's tracking rule, shared with the labs (agent::SceneTracker): velocities over the
// window, restarted by a teleport and by held play; a held camera frame adds nothing.
TEST(SceneTracker, RestartsAtTeleportsAndHeldPlay) {
  SceneTracker t(0.1, 0.1);
  Observation o;
  o.has_opponent = true;
  for (int i = 0; i <= 12; ++i) {
    o.time = i / 60.0;
    o.ball = {0.01 * i, 0.0};  // 0.6 m/s
    o.self.position = {-0.5, 0.0};
    o.opponent.position = {0.5, 0.0};
    const Scene s = t.Step(o);
    if (i >= 6) {
      EXPECT_NEAR(s.ball_velocity.x, 0.6, 1e-9) << i;
    }
  }
  EXPECT_NEAR(t.Step(o).ball_velocity.x, 0.6, 1e-9);  // the same frame again: unchanged
  o.time += 1.0 / 60.0;
  o.ball = {0.5, 0.3};  // a placement: 0.3+ m in one frame
  EXPECT_EQ(t.Step(o).ball_velocity, (Vec2{0.0, 0.0}));
  o.time += 1.0 / 60.0;
  o.ball.x += 0.01;
  EXPECT_NEAR(t.Step(o).ball_velocity.x, 0.6, 1e-9);
  o.state = PlayState::kKickoff;
  o.time += 1.0 / 60.0;
  EXPECT_EQ(t.Step(o).ball_velocity, (Vec2{0.0, 0.0}));
}

}  // namespace
}  // namespace soty::agent

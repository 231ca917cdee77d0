// The supervisor, internal motive, intervention and final selection modules, each on its own.
#include "soty/agent/modules.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "agent_test_util.hpp"

#include "soty/agent/defence.hpp"
#include "soty/core/error.hpp"

namespace soty::agent {
namespace {

using test::Config;
using test::World;

// --- internal motive ----------------------------------------------------------------------

TEST(InternalMotive, ShootWhenTheShootConditionHolds) {
  EXPECT_EQ(ChooseInternalMotive(Config(), World({-0.2, 0.0}, {0.0, 0.0}), ActionId::kUnknown),
            ActionId::kShoot);
}

TEST(InternalMotive, InterceptWhenTheWayPushesTheBallForwards) {
  // Way (0.3, -0.2): 33.7 degrees, inside the 0.70 rad cone; the line misses the mouth.
  EXPECT_EQ(ChooseInternalMotive(Config(), World({-0.3, 0.2}, {0.0, 0.0}), ActionId::kUnknown),
            ActionId::kInterceptBall);
  // A ball rolling towards the robot from the front.
  EXPECT_EQ(ChooseInternalMotive(Config(), World({-0.5, 0.3}, {0.1, 0.0}, {-0.4, 0.1}),
                                 ActionId::kUnknown),
            ActionId::kInterceptBall);
}

TEST(InternalMotive, PositionToShootFromTheWrongSide) {
  EXPECT_EQ(ChooseInternalMotive(Config(), World({0.3, 0.0}, {0.0, 0.0}), ActionId::kUnknown),
            ActionId::kPositionToShoot);
  // 45 degrees off: outside the cone.
  EXPECT_EQ(ChooseInternalMotive(Config(), World({-0.3, 0.3}, {0.0, 0.0}), ActionId::kUnknown),
            ActionId::kPositionToShoot);
  // Mirrored: defending +x, the robot at -0.3 is on the wrong side.
  EXPECT_EQ(ChooseInternalMotive(Config(Side::kPosX), World({-0.3, 0.0}, {0.0, 0.0}),
                                 ActionId::kUnknown),
            ActionId::kPositionToShoot);
}

TEST(InternalMotive, StopWithTheBallOutOfPlay) {
  // Outside the field (a bad observation): nothing to play.
  EXPECT_EQ(ChooseInternalMotive(Config(), World({0.3, 0.0}, {0.0, 0.6}), ActionId::kUnknown),
            ActionId::kStop);
}

TEST(InternalMotive, PushesABallInTheGoalMouthOverTheLine) {
  // Ball at x = 0.66: past the goal line but not wholly (no goal until x > 0.67135).
  const Scene w = World({0.5, 0.0}, {0.66, 0.0});
  EXPECT_EQ(ChooseInternalMotive(Config(), w, ActionId::kUnknown), ActionId::kInterceptBall);
  const auto cmd = ActionCommand(ActionId::kInterceptBall, Config(), w);
  EXPECT_GT(cmd.destination.x, 0.66);  // into the goal box, through the ball
}

TEST(InternalMotive, NoInterceptIntoTheEndWallBesideTheGoal) {
  // Ball at (0.52, -0.226), just outside the post, robot behind it: a push along +x only
  // jams it against the end wall; position_to_shoot instead.
  EXPECT_EQ(ChooseInternalMotive(Config(), World({0.45, -0.225}, {0.52, -0.226}),
                                 ActionId::kUnknown),
            ActionId::kPositionToShoot);
}

TEST(InternalMotive, KeepsARunningShootOrInterceptUnderTheWiderMargins) {
  // Just outside the fresh shoot condition but inside the keep margin (see actions_test).
  const Scene w = World({-0.3, -0.078}, {0.0, 0.0});
  EXPECT_NE(ChooseInternalMotive(Config(), w, ActionId::kUnknown), ActionId::kShoot);
  EXPECT_EQ(ChooseInternalMotive(Config(), w, ActionId::kShoot), ActionId::kShoot);
  // 45 degrees: outside the 0.70 rad cone, inside 0.70 + 0.25.
  const Scene v = World({-0.3, 0.3}, {0.0, 0.0});
  EXPECT_EQ(ChooseInternalMotive(Config(), v, ActionId::kPositionToShoot),
            ActionId::kPositionToShoot);
  EXPECT_EQ(ChooseInternalMotive(Config(), v, ActionId::kInterceptBall),
            ActionId::kInterceptBall);
}

TEST(InternalMotive, IgnoresTheOpponent) {
  Scene w = World({0.3, 0.0}, {0.0, 0.0});
  const ActionId alone = ChooseInternalMotive(Config(), w, ActionId::kUnknown);
  w.has_opponent = true;
  w.opponent = {{0.05, 0.0}, 3.0};
  w.opponent_velocity = {-0.5, 0.0};
  EXPECT_EQ(ChooseInternalMotive(Config(), w, ActionId::kUnknown), alone);
}

// --- supervisor ---------------------------------------------------------------------------

TEST(Supervisor, HoldsAtKickoffAndFreeBallUntilPlay) {
  Supervisor s(Config());
  const Scene w = World({-0.3, 0.0}, {0.0, 0.0});
  for (PlayState state : {PlayState::kKickoff, PlayState::kFreeBall}) {
    const auto out = s.Step(0.0, state, w, nullptr);
    ASSERT_TRUE(out);
    ASSERT_TRUE(out->enforce);
    EXPECT_EQ(*out->enforce, ActionId::kStop);
    EXPECT_EQ(out->command.velocity_level, 0);
  }
  EXPECT_FALSE(s.Step(0.1, PlayState::kPlay, w, nullptr));
}

link::RobotCommand Go(Vec2 destination, bool backwards = false) {
  link::RobotCommand c;
  c.destination = destination;
  c.velocity_level = 7;
  c.backwards = backwards;
  return c;
}

TEST(Supervisor, BacksOffWhenPushingWithoutMoving) {
  const AgentConfig cfg = Config();
  Supervisor s(cfg);
  const Scene w = World({0.0, 0.0}, {0.3, 0.3}, {}, 0.0);  // heading +x
  const link::RobotCommand go = Go({0.5, 0.0});
  const double dt = 1.0 / 60.0;
  int frame = 0;
  std::optional<SupervisorOutput> out;
  for (; frame < 120; ++frame) {
    out = s.Step(frame * dt, PlayState::kPlay, w, &go);
    if (out) break;
  }
  ASSERT_TRUE(out);
  // Stuck after stuck_time (0.8 s) of not moving: frame 48 or 49 after the anchor at frame 0.
  EXPECT_NEAR(frame * dt, cfg.supervisor.stuck_time, 2 * dt);
  EXPECT_TRUE(out->stuck);
  EXPECT_FALSE(out->enforce);
  // Backs away from the blocked front face, driving backwards: 0.12 m back, 0.6 rad off the
  // straight line (both sides have room here; the tie goes to the first, -y).
  const double d = cfg.supervisor.backoff_distance, a = cfg.supervisor.backoff_angle;
  EXPECT_TRUE(out->command.backwards);
  EXPECT_NEAR(out->command.destination.x, -d * std::cos(a), 1e-12);
  EXPECT_NEAR(out->command.destination.y, -d * std::sin(a), 1e-12);
  EXPECT_GT(out->command.velocity_level, 0);
  EXPECT_TRUE(out->command.exit_action);
  // The manoeuvre lasts backoff_time, then the supervisor lets go.
  const double start = frame * dt;
  int backing = 0;
  for (++frame; frame < 400; ++frame) {
    const auto o = s.Step(frame * dt, PlayState::kPlay, w, &go);
    if (!o) break;
    EXPECT_TRUE(o->stuck);
    ++backing;
  }
  EXPECT_NEAR(frame * dt - start, cfg.supervisor.backoff_time, 2 * dt);
  EXPECT_GT(backing, 0);
}

TEST(Supervisor, BacksOffForwardsWhenTheBackFaceIsBlocked) {
  const AgentConfig cfg = Config();
  Supervisor s(cfg);
  const Scene w = World({0.0, 0.0}, {0.3, 0.3}, {}, 0.0);
  const link::RobotCommand go = Go({-0.5, 0.0}, /*backwards=*/true);
  std::optional<SupervisorOutput> out;
  for (int frame = 0; frame < 120 && !out; ++frame)
    out = s.Step(frame / 60.0, PlayState::kPlay, w, &go);
  ASSERT_TRUE(out);
  EXPECT_FALSE(out->command.backwards);
  EXPECT_NEAR(out->command.destination.x,
              cfg.supervisor.backoff_distance * std::cos(cfg.supervisor.backoff_angle), 1e-12);
}

TEST(Supervisor, BacksOffTowardsTheRoomierSide) {
  const AgentConfig cfg = Config();
  Supervisor s(cfg);
  // Pushing +x along the bottom wall (y = -0.40): backing off to -y would hit the wall.
  const Scene w = World({0.0, -0.40}, {0.3, 0.3}, {}, 0.0);
  const link::RobotCommand go = Go({0.5, -0.40});
  std::optional<SupervisorOutput> out;
  for (int frame = 0; frame < 120 && !out; ++frame)
    out = s.Step(frame / 60.0, PlayState::kPlay, w, &go);
  ASSERT_TRUE(out);
  EXPECT_GT(out->command.destination.y, -0.40);
}

TEST(Supervisor, StuckWhenBarelyProgressingInAShovingMatch) {
  const AgentConfig cfg = Config();
  Supervisor s(cfg);
  const link::RobotCommand go = Go({0.6, 0.0});  // level 7: 0.6 m/s
  const double dt = 1.0 / 60.0;
  bool stuck = false;
  // Pushed back at 0.05 m/s against its command: less than 0.2 * 0.6 m/s of progress.
  for (int f = 0; f < 120 && !stuck; ++f)
    stuck = s.Step(f * dt, PlayState::kPlay, World({-0.05 * f * dt, 0.0}, {}), &go).has_value();
  EXPECT_TRUE(stuck);
}

TEST(Supervisor, NoBackOffWhileHoldingTheBallOffTheOwnGoal) {
  const AgentConfig cfg = Config();
  // Ball 0.25 m from the own goal centre (-0.65, 0), the robot goal-side of it, pushing
  // without progress (a shoving match in front of the goal): it keeps pushing.
  Supervisor s(cfg);
  const link::RobotCommand go = Go({-0.2, 0.0});
  for (int f = 0; f < 200; ++f)
    EXPECT_FALSE(s.Step(f / 60.0, PlayState::kPlay, World({-0.5, 0.0}, {-0.4, 0.0}), &go));
  // The same jam away from the goal does back off.
  Supervisor t(cfg);
  bool stuck = false;
  for (int f = 0; f < 200 && !stuck; ++f)
    stuck = t.Step(f / 60.0, PlayState::kPlay, World({0.1, 0.0}, {0.2, 0.0}), &go).has_value();
  EXPECT_TRUE(stuck);
}

TEST(Supervisor, NotStuckWhenMovingTurningArrivedOrStopped) {
  const AgentConfig cfg = Config();
  const double dt = 1.0 / 60.0;
  {  // moving at 0.3 m/s, half the commanded speed (accelerating, braking, steering)
    Supervisor s(cfg);
    const link::RobotCommand go = Go({0.6, 0.0});
    for (int f = 0; f < 100; ++f)
      EXPECT_FALSE(s.Step(f * dt, PlayState::kPlay, World({-0.4 + 0.3 * f * dt, 0.0}, {}), &go));
  }
  {  // moving slowly at a slow level: 0.05 m/s at level 1 (0.086 m/s) is enough progress
    Supervisor s(cfg);
    link::RobotCommand slow = Go({0.6, 0.0});
    slow.velocity_level = 1;
    for (int f = 0; f < 200; ++f)
      EXPECT_FALSE(s.Step(f * dt, PlayState::kPlay, World({0.05 * f * dt, 0.0}, {}), &slow));
  }
  {  // turning on the spot at 1 rad/s
    Supervisor s(cfg);
    const link::RobotCommand go = Go({0.0, 0.5});
    for (int f = 0; f < 200; ++f)
      EXPECT_FALSE(s.Step(f * dt, PlayState::kPlay, World({0.0, 0.0}, {}, {}, f * dt), &go));
  }
  {  // its destination is 3 cm away: it has arrived (or passed it), not stuck
    Supervisor s(cfg);
    const link::RobotCommand go = Go({0.03, 0.0});
    for (int f = 0; f < 200; ++f)
      EXPECT_FALSE(s.Step(f * dt, PlayState::kPlay, World({0.0, 0.0}, {}), &go));
  }
  {  // told to stop
    Supervisor s(cfg);
    link::RobotCommand stop = Go({0.5, 0.0});
    stop.velocity_level = 0;
    for (int f = 0; f < 200; ++f)
      EXPECT_FALSE(s.Step(f * dt, PlayState::kPlay, World({0.0, 0.0}, {}), &stop));
  }
}

// --- intervention -------------------------------------------------------------------------

// A hand-built 10-2 model on identity normalisation: output k = sigmoid(b_k + w_k . x).
nn::Model HandModel(const Eigen::MatrixXd& w, const Eigen::VectorXd& b, double threshold = 0.5) {
  nn::Model m;
  m.net = nn::Mlp({10, 2}, 1.0);
  m.net.SetWeights(0, w);
  m.net.SetBias(0, b);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  m.output_names = {"sweep_ball", "block"};
  m.threshold = threshold;
  return m;
}

// R goal-side of the ball and lined up behind it (seen from its own goal at (-0.65, 0)), so
// that both actions' preconditions hold.
Scene Duel(Vec2 opponent, Vec2 robot = {-0.45, 0.0}) {
  Scene w = World(robot, {-0.2, 0.0});
  w.has_opponent = true;
  w.opponent = {opponent, 0.0};
  return w;
}

TEST(Intervention, NeverFiresWithoutAModel) {
  Intervention iv(Config(), std::nullopt);
  EXPECT_FALSE(iv.enabled());
  const auto out = iv.Step(Duel({-0.25, 0.0}));
  EXPECT_EQ(out.action, ActionId::kUnknown);
  EXPECT_EQ(out.disturbance, 0.0);
}

TEST(Intervention, FiresOnTheLargestOutputAboveThreshold) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  b << -4.0, 4.0;  // block 0.982, sweep 0.018
  Intervention iv(Config(), HandModel(w, b));
  const auto out = iv.Step(Duel({-0.25, 0.0}));
  EXPECT_EQ(out.action, ActionId::kBlock);
  EXPECT_NEAR(out.disturbance, 1.0 / (1.0 + std::exp(-4.0)), 1e-12);
  b << 4.0, -4.0;
  Intervention sweep(Config(), HandModel(w, b));
  EXPECT_EQ(sweep.Step(Duel({-0.25, 0.0})).action, ActionId::kSweepBall);
}

TEST(Intervention, DoesNotFireBelowThreshold) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  b << -4.0, 0.2;  // block 0.55
  Intervention iv(Config(), HandModel(w, b, /*threshold=*/0.7));
  const auto out = iv.Step(Duel({-0.25, 0.0}));
  EXPECT_EQ(out.action, ActionId::kUnknown);
  EXPECT_NEAR(out.disturbance, 1.0 / (1.0 + std::exp(-0.2)), 1e-12);
  // The config's threshold overrides the model's.
  AgentConfig c = Config();
  c.intervention_threshold = 0.5;
  Intervention lower(c, HandModel(w, b, 0.7));
  EXPECT_EQ(lower.Step(Duel({-0.25, 0.0})).action, ActionId::kBlock);
}

TEST(Intervention, ReadsTheSituationVariables) {
  // sweep_ball = sigmoid(5 - 50 D_BO): fires when the opponent is within 0.1 m of the ball.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  w(0, 3) = -50.0;
  Eigen::VectorXd b(2);
  b << 5.0, -10.0;
  Intervention iv(Config(), HandModel(w, b));
  const auto near = iv.Step(Duel({-0.25, 0.0}));  // D_BO = 0.05
  EXPECT_NEAR(near.situation[3], 0.05, 1e-12);
  EXPECT_EQ(near.action, ActionId::kSweepBall);
  iv.Reset();
  const auto far = iv.Step(Duel({0.3, 0.3}));  // D_BO = 0.583
  EXPECT_EQ(far.action, ActionId::kUnknown);
  // No opponent (solo play): no disturbance at all.
  Scene solo = Duel({-0.25, 0.0});
  solo.has_opponent = false;
  EXPECT_EQ(iv.Step(solo).action, ActionId::kUnknown);
}

TEST(Intervention, HysteresisKeepsFiringJustBelowThreshold) {
  // sweep_ball = sigmoid(10 (0.2 - D_BO)): 0.5 at D_BO = 0.2; threshold 0.5, hysteresis 0.1,
  // so once firing it keeps on down to 0.4, i.e. D_BO < 0.2 + ln(1.5) / 10 = 0.2405.
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  w(0, 3) = -10.0;
  Eigen::VectorXd b(2);
  b << 2.0, -10.0;
  Intervention iv(Config(), HandModel(w, b));
  // Ball at -0.2: opponent at -0.41 gives D_BO = 0.21 (0.475: below 0.5, not firing yet).
  EXPECT_EQ(iv.Step(Duel({-0.41, 0.0})).action, ActionId::kUnknown);
  EXPECT_EQ(iv.Step(Duel({-0.39, 0.0})).action, ActionId::kSweepBall);  // 0.19: 0.525
  EXPECT_EQ(iv.Step(Duel({-0.43, 0.0})).action, ActionId::kSweepBall);  // 0.23: 0.426
  EXPECT_EQ(iv.Step(Duel({-0.45, 0.0})).action, ActionId::kUnknown);    // 0.25: 0.378
}

TEST(Intervention, RejectsAModelOfTheWrongShape) {
  nn::Model m;
  m.net = nn::Mlp({8, 4, 2}, 1.0);
  m.norm.mean.assign(8, 0.0);
  m.norm.scale.assign(8, 1.0);
  EXPECT_THROW(Intervention(Config(), m), DataError);
  nn::Model three;
  three.net = nn::Mlp({10, 3}, 1.0);
  three.norm.mean.assign(10, 0.0);
  three.norm.scale.assign(10, 1.0);
  EXPECT_THROW(Intervention(Config(), three), DataError);
  nn::Model bad_norm;
  bad_norm.net = nn::Mlp({10, 2}, 1.0);
  EXPECT_THROW(Intervention(Config(), bad_norm), DataError);
}

TEST(Intervention, OutputNamesFixTheOrder) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  b << 4.0, -4.0;
  nn::Model m = HandModel(w, b);
  m.output_names = {"block", "sweep_ball"};
  Intervention iv(Config(), m);
  EXPECT_EQ(iv.Step(Duel({-0.25, 0.0})).action, ActionId::kBlock);
}

// A class set of three, {sweep_ball, block, keeper_out}: a 10-3 model whose keeper_out output
// is the largest runs agent::DefenceMove::kKeeperOut (action 8).
TEST(Intervention, AClassSetOfThreeRunsItsDefenceMove) {
  nn::Model m;
  m.net = nn::Mlp({10, 3}, 1.0);
  Eigen::VectorXd b(3);
  b << -4.0, 1.0, 4.0;
  m.net.SetBias(0, b);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  m.output_names = {"sweep_ball", "block", "keeper_out"};
  Intervention iv(Config(), m);
  EXPECT_EQ(iv.classes().names(), m.output_names);
  const auto out = iv.Step(Duel({-0.25, 0.0}));
  EXPECT_EQ(out.action, ActionId::kKeeperOut);
  EXPECT_EQ(out.cls, static_cast<LabelClass>(3));
  ASSERT_EQ(out.outputs.size(), 3);
  EXPECT_NEAR(out.outputs[2], 1.0 / (1.0 + std::exp(-4.0)), 1e-12);
  EXPECT_NEAR(out.disturbance, out.outputs[2], 0.0);
  // An unknown name or a repeated one is refused, naming output_names.
  m.output_names = {"sweep_ball", "block", "teleport"};
  EXPECT_THROW(Intervention(Config(), m), DataError);
  m.output_names = {"block", "block", "keeper_out"};
  EXPECT_THROW(Intervention(Config(), m), DataError);
}

// Among k classes the module fires the strongest, keeps it under the hysteresis and switches
// only on a clear margin (hysteresis 0.1, threshold 0.5); the defence moves are always ready.
TEST(Intervention, SwitchesAmongKClassesOnlyOnAClearMargin) {
  ClassOutputs next(3);
  std::string why;
  const ClassSet moves = *ClassSet::Parse("guard,keeper_out,clear_wing", &why);
  Intervention iv(Config(),
                  InterventionPolicy([&](const Scene&, const SituationVector&) { return next; }),
                  moves);
  auto step = [&](double g, double k, double c) {
    next[0] = g;
    next[1] = k;
    next[2] = c;
    return iv.Step(Duel({-0.25, 0.0})).action;
  };
  EXPECT_EQ(step(0.9, 0.0, 0.0), ActionId::kGuard);
  EXPECT_EQ(step(0.8, 0.85, 0.0), ActionId::kGuard);      // not 0.1 above the running one
  EXPECT_EQ(step(0.8, 0.95, 0.0), ActionId::kKeeperOut);  // 0.15 above: switch
  EXPECT_EQ(step(0.3, 0.3, 0.45), ActionId::kClearWing);  // 0.45 >= 0.4 and 0.15 above
  EXPECT_EQ(step(0.3, 0.3, 0.35), ActionId::kUnknown);    // below threshold - hysteresis
  EXPECT_EQ(step(0.6, 0.6, 0.0), ActionId::kGuard);       // a tie: the first in the set
  // Each defence move's command is agent::DefenceCommand's.
  const Scene w = Duel({-0.25, 0.0});
  Observation o;
  o.ball = w.ball;
  o.self = w.home;
  o.opponent = w.opponent;
  for (auto [id, move] : {std::pair{ActionId::kGuard, DefenceMove::kGuard},
                          {ActionId::kKeeperOut, DefenceMove::kKeeperOut},
                          {ActionId::kClearWing, DefenceMove::kClearWing}}) {
    const link::RobotCommand a = ActionCommand(id, Config(), w);
    const link::RobotCommand d = DefenceCommand(move, Config(), o);
    EXPECT_EQ(a.destination.x, d.destination.x) << ActionName(id);
    EXPECT_EQ(a.destination.y, d.destination.y) << ActionName(id);
    EXPECT_EQ(a.velocity_level, d.velocity_level) << ActionName(id);
    EXPECT_EQ(ClassAction(ActionName(id)), id);
  }
}

TEST(Intervention, SweepOnlyWhenLinedUpBehindTheBall) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  b << 4.0, -4.0;  // sweep 0.982
  Intervention iv(Config(), HandModel(w, b));
  EXPECT_EQ(iv.Step(Duel({-0.25, 0.0})).action, ActionId::kSweepBall);
  // R upfield of the ball at (0.3, 0): the sweep would go round the ball in front of its own
  // goal. The output is still reported; the module does not fire.
  iv.Reset();
  const auto wrong = iv.Step(Duel({-0.25, 0.0}, {0.3, 0.0}));
  EXPECT_EQ(wrong.action, ActionId::kUnknown);
  EXPECT_NEAR(wrong.disturbance, 1.0 / (1.0 + std::exp(-4.0)), 1e-12);
  // R beside the ball at (-0.2, -0.2): R -> B is 90 degrees off G_R -> B (> 0.8 rad).
  EXPECT_EQ(iv.Step(Duel({-0.25, 0.0}, {-0.2, -0.2})).action, ActionId::kUnknown);
  // At (-0.4, -0.2): R -> B = (0.2, 0.2) is 45 degrees (0.785 rad) off: ready.
  EXPECT_EQ(iv.Step(Duel({-0.25, 0.0}, {-0.4, -0.2})).action, ActionId::kSweepBall);
  // Once sweeping, the keep angle (1.1 rad) applies: (-0.32, -0.2) is 59 degrees off.
  EXPECT_EQ(iv.Step(Duel({-0.25, 0.0}, {-0.32, -0.2})).action, ActionId::kSweepBall);
  iv.Reset();
  EXPECT_EQ(iv.Step(Duel({-0.25, 0.0}, {-0.32, -0.2})).action, ActionId::kUnknown);
  // Switched off (pi, and no goal-side limit): the output alone decides.
  AgentConfig any = Config();
  any.intervention.readiness.sweep_ready_angle = std::numbers::pi;
  any.intervention.readiness.sweep_keep_angle = std::numbers::pi;
  any.intervention.readiness.sweep_goal_side = 10.0;
  Intervention free_iv(any, HandModel(w, b));
  EXPECT_EQ(free_iv.Step(Duel({-0.25, 0.0}, {0.3, 0.0})).action, ActionId::kSweepBall);
}

TEST(Intervention, SweepPreconditionIsMirroredForTheOtherSide) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  b << 4.0, -4.0;
  Intervention iv(Config(Side::kPosX), HandModel(w, b));
  // The lined-up duel rotated by pi: R at (0.45, 0), ball (0.2, 0), own goal at +x.
  Scene d = Duel({0.25, 0.0}, {0.45, 0.0});
  d.ball = {0.2, 0.0};
  EXPECT_EQ(iv.Step(d).action, ActionId::kSweepBall);
  iv.Reset();
  d.home.position = {-0.3, 0.0};  // upfield of the ball for a team defending +x
  EXPECT_EQ(iv.Step(d).action, ActionId::kUnknown);
}

TEST(Intervention, BlockOnlyWithAClearWayBack) {
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  b << -4.0, 4.0;  // block 0.982
  Intervention iv(Config(), HandModel(w, b));
  EXPECT_EQ(iv.Step(Duel({-0.1, 0.0})).action, ActionId::kBlock);
  // R farther from its goal than the ball: its way back runs through the ball.
  iv.Reset();
  EXPECT_EQ(iv.Step(Duel({-0.1, 0.0}, {0.0, 0.05})).action, ActionId::kUnknown);
  // R goal-side (|R - G_R| = 0.38 <= 0.45 - 0.05) but at (-0.27, 0), 0.07 m in front of the
  // ball: its way to the block point (-0.49, 0) starts nearer the ball than block_clearance.
  EXPECT_EQ(iv.Step(Duel({-0.1, 0.0}, {-0.27, 0.0})).action, ActionId::kUnknown);
  // Once blocking, both limits loosen by keep_margin (0.03 m): the same spot keeps it.
  EXPECT_EQ(iv.Step(Duel({-0.1, 0.0})).action, ActionId::kBlock);
  EXPECT_EQ(iv.Step(Duel({-0.1, 0.0}, {-0.27, 0.0})).action, ActionId::kBlock);
  AgentConfig any = Config();
  any.intervention.readiness.block_goal_side = -10.0;
  any.intervention.readiness.block_clearance = 0.0;
  Intervention free_iv(any, HandModel(w, b));
  EXPECT_EQ(free_iv.Step(Duel({-0.1, 0.0}, {0.0, 0.05})).action, ActionId::kBlock);
}

TEST(Intervention, PolicyInPlaceOfAModel) {
  int calls = 0;
  Intervention iv(Config(), [&calls](const Scene& scene, const SituationVector& v) {
    ++calls;
    EXPECT_NEAR(v[kDBO], Distance(scene.ball, scene.opponent.position), 1e-12);
    return std::array<double, 2>{0.0, v[kDBO] < 0.2 ? 1.0 : 0.0};
  });
  EXPECT_TRUE(iv.enabled());
  EXPECT_EQ(iv.Step(Duel({-0.1, 0.0})).action, ActionId::kBlock);
  EXPECT_EQ(iv.Step(Duel({0.3, 0.3})).action, ActionId::kUnknown);
  EXPECT_EQ(calls, 2);
  Intervention empty(Config(), InterventionPolicy{});
  EXPECT_FALSE(empty.enabled());
  EXPECT_EQ(empty.Step(Duel({-0.1, 0.0})).action, ActionId::kUnknown);
}

// --- final selection ----------------------------------------------------------------------

TEST(FinalSelection, PrecedenceSupervisorThenInterventionThenMotive) {
  FinalSelection s(0);
  EXPECT_EQ(s.Select(ActionId::kStop, ActionId::kBlock, ActionId::kShoot), ActionId::kStop);
  EXPECT_EQ(s.source(), SelectionSource::kSupervisor);
  EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kBlock, ActionId::kShoot), ActionId::kBlock);
  EXPECT_EQ(s.source(), SelectionSource::kIntervention);
  EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kUnknown, ActionId::kPositionToShoot),
            ActionId::kPositionToShoot);
  EXPECT_EQ(s.source(), SelectionSource::kMotive);
}

TEST(FinalSelection, SupervisorWinsAtOnceAndReleasesAtOnce) {
  FinalSelection s(6);
  s.Select(ActionId::kUnknown, ActionId::kUnknown, ActionId::kPositionToShoot);
  EXPECT_EQ(s.Select(ActionId::kStop, ActionId::kUnknown, ActionId::kPositionToShoot),
            ActionId::kStop);
  EXPECT_TRUE(s.changed());
  EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kUnknown, ActionId::kInterceptBall),
            ActionId::kInterceptBall);
}

TEST(FinalSelection, HoldsAnActionForMinHoldFrames) {
  FinalSelection s(6);
  EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kUnknown, ActionId::kPositionToShoot),
            ActionId::kPositionToShoot);
  EXPECT_TRUE(s.changed());
  // The intervention fires: the running action still has 5 frames to go.
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kBlock, ActionId::kPositionToShoot),
              ActionId::kPositionToShoot);
    EXPECT_FALSE(s.changed());
  }
  EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kBlock, ActionId::kPositionToShoot),
            ActionId::kBlock);
  EXPECT_TRUE(s.changed());
  EXPECT_EQ(s.source(), SelectionSource::kIntervention);
}

TEST(FinalSelection, ShootMayStartAtOnce) {
  FinalSelection s(6);
  s.Select(ActionId::kUnknown, ActionId::kUnknown, ActionId::kPositionToShoot);
  EXPECT_EQ(s.Select(ActionId::kUnknown, ActionId::kUnknown, ActionId::kShoot), ActionId::kShoot);
  EXPECT_TRUE(s.changed());
}

TEST(FinalSelection, ABoundaryOscillationDoesNotSwitchEveryFrame) {
  FinalSelection s(6);
  int switches = 0;
  for (int f = 0; f < 120; ++f) {
    const ActionId motive = f % 2 == 0 ? ActionId::kInterceptBall : ActionId::kPositionToShoot;
    s.Select(ActionId::kUnknown, ActionId::kUnknown, motive);
    if (s.changed()) ++switches;
  }
  // At most one switch per 6 frames (plus the first choice), against 120 without hold.
  EXPECT_LE(switches, 1 + 120 / 6);
  EXPECT_GE(switches, 2);
}

}  // namespace
}  // namespace soty::agent

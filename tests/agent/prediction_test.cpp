// The agent's forward prediction (AgentConfig::predict): with late frames it decides closer to
// what it would decide on frames that are not late.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "soty/agent/agent.hpp"
#include "soty/core/random.hpp"

namespace soty::agent {
namespace {

constexpr double kDt = 1.0 / 60.0;

struct Moving {
  Vec2 ball, ball_velocity, robot, robot_velocity, opponent, opponent_velocity;
  double heading = 0.0;
  Observation At(double t) const {
    Observation o;
    o.time = t;
    o.ball = ball + ball_velocity * t;
    o.self = {robot + robot_velocity * t, heading};
    o.opponent = {opponent + opponent_velocity * t, heading + 3.0};
    return o;
  }
};

Moving RandomScene(Rng& rng) {
  Moving m;
  auto point = [&] { return Vec2{Uniform(rng, -0.35, 0.35), Uniform(rng, -0.25, 0.25)}; };
  auto velocity = [&](double max) {
    const double a = Uniform(rng, -3.14159, 3.14159), s = Uniform(rng, 0.1, max);
    return Vec2{s * std::cos(a), s * std::sin(a)};
  };
  m.ball = point();
  m.robot = point();
  m.opponent = point();
  m.ball_velocity = velocity(0.6);
  m.robot_velocity = velocity(0.4);
  m.opponent_velocity = velocity(0.4);
  m.heading = Uniform(rng, -3.14159, 3.14159);
  return m;
}

struct Score {
  int same_action = 0;
  double destination_error = 0.0;  // metres, summed
};

TEST(Prediction, LateFramesWithPredictionDecideLikeFramesOnTime) {
  constexpr int kTrials = 300, kFrames = 30, kLate = 6;  // 0.1 s late
  Rng rng(1997);
  Score late, predicted;
  for (int trial = 0; trial < kTrials; ++trial) {
    const Moving m = RandomScene(rng);
    AgentConfig on_time_config;
    AgentConfig predict_config;
    predict_config.predict = true;
    Agent on_time(on_time_config), blind(on_time_config), predicting(predict_config);
    Decision a, b, c;
    for (int i = 0; i <= kFrames; ++i) {
      const double t = i * kDt;
      a = on_time.Step(m.At(t));
      Observation old = m.At(std::max(0, i - kLate) * kDt);
      old.age = std::min(i, kLate) * kDt;
      b = blind.Step(old);
      c = predicting.Step(old);
    }
    late.same_action += b.action == a.action;
    predicted.same_action += c.action == a.action;
    late.destination_error += Distance(b.command.destination, a.command.destination);
    predicted.destination_error += Distance(c.command.destination, a.command.destination);
  }
  std::printf("same action: late %d, predicted %d of %d; mean destination error: late %.4f m, "
              "predicted %.4f m\n",
              late.same_action, predicted.same_action, kTrials,
              late.destination_error / kTrials, predicted.destination_error / kTrials);
  EXPECT_GE(predicted.same_action, late.same_action);
  EXPECT_LT(predicted.destination_error, 0.7 * late.destination_error);
}

TEST(Prediction, OffOrNoLatencyChangesNothing) {
  Rng rng(5);
  const Moving m = RandomScene(rng);
  AgentConfig plain, predict;
  predict.predict = true;
  Agent a(plain), b(predict);
  for (int i = 0; i <= 30; ++i) {
    const Observation o = m.At(i * kDt);  // age 0, no link latency: nothing to predict
    const Decision da = a.Step(o), db = b.Step(o);
    EXPECT_EQ(da.command, db.command) << i;
  }
  AgentConfig bad;
  bad.link_latency = -0.1;
  std::string why;
  EXPECT_FALSE(bad.IsValid(&why));
  EXPECT_NE(why.find("link_latency"), std::string::npos);
}

TEST(Prediction, AHeldFrameKeepsTheVelocityEstimate) {
  // The same camera frame shown again (same time) must not zero the velocities: with
  // prediction on, the destination moves on as the frame ages.
  AgentConfig c;
  c.predict = true;
  Agent agent(c);
  Moving m;
  m.ball = {-0.2, 0.0};
  m.ball_velocity = {0.4, 0.0};
  m.robot = {-0.5, -0.2};
  Decision d;
  for (int i = 0; i <= 12; ++i) d = agent.Step(m.At(i * kDt));
  Observation held = m.At(12 * kDt);
  held.age = 0.1;
  const Decision later = agent.Step(held);
  held.age = 0.2;
  const Decision later2 = agent.Step(held);
  EXPECT_NE(later.command.destination.x, later2.command.destination.x);
}

}  // namespace
}  // namespace soty::agent

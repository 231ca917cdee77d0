// Golden hashes: one seed, one fixed scene, one hash, the same in every build type
// (RelWithDebInfo, Debug, ASan). If a deliberate change of behaviour moves a hash, run this
// test, check the new behaviour (tests/game/match_test.cpp, a look at a replay) and paste the
// printed value here, saying why in the commit.
#include <gtest/gtest.h>

#include <cstdio>

#include "soty/game/match.hpp"
#include "soty/game/world_rules.hpp"
#include "soty/rules/referee.hpp"
#include "soty/sim/world.hpp"

namespace soty::game {
namespace {

// The simulator alone (world, firmware, link, referee), with scripted hosts: independent of
// the ASM. R chases the ball with avoidance on, O drives a square around the centre.
std::uint64_t SimOnlyHash() {
  sim::WorldDef wd;
  wd.position_noise = 0.002;
  wd.heading_noise = 0.01;
  wd.seed = 77;
  sim::RobotSpec r, o;
  o.team = 1;
  o.def.max_wheel_speed = 0.8;
  sim::World world(wd, {r, o});
  rules::RefereeDef rd;
  rd.duration = 40.0;
  rd.stuck_time = 4.0;
  rd.seed = 78;
  rules::Referee referee(rd, PitchOf(wd), {Side::kNegX, Side::kPosX});
  WorldHands hands(world);
  rules::PitchState pitch;
  io::GameLog log;
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  sim::Snapshot s;
  while (!referee.finished()) {
    const std::size_t n = referee.events().size();
    referee.Update(ReadPitch(world, &pitch), hands);
    for (std::size_t i = n; i < referee.events().size(); ++i) {
      const Event& e = referee.events()[i];
      log.events.push_back({e.frame, static_cast<io::EventKind>(e.kind), e.team});
    }
    world.Observe(&s);
    link::RobotCommand a;
    a.velocity_level = 7;
    a.destination = s.ball + (s.ball - Vec2{0.65, 0.0}) * (0.05 / Distance(s.ball, {0.65, 0.0}));
    a.avoid_obstacles = true;
    world.Send(0, link::Encode(wd.field, a));
    link::RobotCommand b;
    b.velocity_level = 5;
    const int corner = static_cast<int>(world.frame() / 90) % 4;
    b.destination = {corner == 0 || corner == 3 ? 0.3 : -0.3, corner < 2 ? 0.25 : -0.25};
    b.backwards = corner == 2;
    world.Send(1, link::Encode(wd.field, b));
    log.time.push_back(s.time);
    log.ball.push_back(s.ball);
    log.robots.insert(log.robots.end(), s.robots.begin(), s.robots.end());
    log.action.insert(log.action.end(), {-1, -1});
    if (referee.finished()) break;
    world.StepFrame();
  }
  return ContentHash(log);
}

std::uint64_t GameHash() {
  GameConfig c = TrainingGame(FieldGeometry{}, 2026, 0, 30.0);
  c.keep_log = true;
  c.world.position_noise = 0.001;
  return ContentHash(*RunGame(c).log);
}

TEST(Golden, SimulatorAlone) {
  const std::uint64_t h = SimOnlyHash();
  std::printf("sim-only content hash: 0x%016llxULL\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, SimOnlyHash());
  EXPECT_EQ(h, 0xcd558c3332b83348ULL);
}

// Depends on the ASM (lib agent) too: a change in the agents' behaviour moves it.
TEST(Golden, WholeGame) {
  const std::uint64_t h = GameHash();
  std::printf("game content hash: 0x%016llxULL\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, GameHash());
  EXPECT_EQ(h, 0xb754c64a938324b6ULL);
}

// R plays with an intervention model: a fixed random 10-12-6-2 net (seeded, made here so the
// hash does not move when the shipped model is retrained), so the intervention module, the
// readiness rules and the block point are in the hash too.
std::uint64_t ModelGameHash() {
  nn::Model m;
  m.uuid = "00000000-0000-8000-8000-00000000beef";
  m.net = nn::Mlp::Random({10, 12, 6, 2}, 1.0, 7);
  // Situation variables are metres, radians and m/s of order 0.1-1: centre them roughly.
  m.norm.mean = {1.0, 1.0, 0.3, 0.3, 0.5, 0.3, 0.8, 0.3, 0.2, 0.2};
  m.norm.scale.assign(10, 0.25);
  for (int i = 0; i < 10; ++i) m.feature_names.push_back("f" + std::to_string(i));
  m.output_names = {"sweep_ball", "block"};
  m.threshold = 0.5;
  GameConfig c = TrainingGame(FieldGeometry{}, 2026, 1, 30.0);
  c.model = m;
  c.keep_log = true;
  c.world.position_noise = 0.001;
  const GameResult r = RunGame(c);
  // The model must actually intervene, or the hash would not cover the intervention.
  EXPECT_GT(r.teams[0].intervened_frames, 0);
  return ContentHash(*r.log);
}

TEST(Golden, GameWithAModel) {
  const std::uint64_t h = ModelGameHash();
  std::printf("model game content hash: 0x%016llxULL\n", static_cast<unsigned long long>(h));
  EXPECT_EQ(h, ModelGameHash());
  EXPECT_EQ(h, 0x91b1ee275e33cbe1ULL);
}

}  // namespace
}  // namespace soty::game

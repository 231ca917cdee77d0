// The configuration UUIDs of logs (GameConfig::Hash) come from the options tables since issue
// 27. The hashes below were measured with the hand-written Hash functions of c99129d (before
// the tables) on the same configurations: the shipped data (datasets/, models/) and every log
// made before keep their UUIDs only while these hold.
#include <array>
#include <cstdint>
#include <vector>

#include <gtest/gtest.h>

#include "soty/core/hash.hpp"
#include "soty/game/match.hpp"

namespace soty::game {
namespace {

std::uint64_t HashOf(const GameConfig& c) {
  Hasher h;
  c.Hash(h);
  return h.value();
}

TEST(ConfigHash, TheTablesHashAsTheHandWrittenFunctionsDid) {
  const GameConfig c;
  std::vector<GameConfig> cs = {c};
  {  // vss3v3
    GameConfig d = c;
    d.SetField(*FieldGeometry::FromName("vss3v3"));
    cs.push_back(d);
  }
  {  // three_a_side
    GameConfig d = c;
    d.SetTeamSize(3);
    d.controller_name = "x";
    cs.push_back(d);
  }
  {  // sensing
    GameConfig d = c;
    d.world.sensing.camera_period = 0.15;
    d.world.sensing.vision_latency = 0.15;
    d.world.sensing.control_on_frames = true;
    d.world.sensing.track_odometry = true;
    cs.push_back(d);
  }
  {  // prediction
    GameConfig d = c;
    d.SetPrediction(true);
    d.teams[0].agent.link_latency = 0.03;
    cs.push_back(d);
  }
  {  // motor
    GameConfig d = c;
    d.teams[1].robot.max_wheel_deceleration = 7.0;
    d.teams[0].robot.wheel_linear_speed = 0.5;
    cs.push_back(d);
  }
  {  // fouls_body_order_encoders
    GameConfig d = c;
    d.referee.fouls = true;
    d.first_body_team = 1;
    d.world.encoder_pose = true;
    d.world.encoder_mismatch = 0.01;
    cs.push_back(d);
  }
  {  // firmware_delay_noise
    GameConfig d = c;
    d.world.firmware.finish_moves = true;
    d.world.command_delay = 0.033;
    d.teams[0].agent.intervention.readiness.position_noise = 0.004;
    cs.push_back(d);
  }
  {  // solo_threshold_policy_notes
    GameConfig d = c;
    d.solo = true;
    d.teams[0].agent.intervention_threshold = 0.7;
    d.policy = [](const Scene&, const SituationVector&) { return std::array<double, 2>{0, 0}; };
    d.policy_name = "teacher";
    d.notes = "n";
    cs.push_back(d);
  }
  {  // areas_exit_name_seed
    GameConfig d = c;
    d.world.field.goal_area_width = 0.6;
    d.teams[0].agent.actions.exit_on_switch = true;
    d.teams[0].name = "Q";
    d.seed = 99;
    cs.push_back(d);
  }
  const std::uint64_t expected[] = {
      0xd907c21bce300074ULL, 0x2ab9e2dd5899bcf3ULL, 0x3cb4d30305eaee74ULL, 0x443391e715159626ULL,
      0x8e41fa2cb95f2ee2ULL, 0x076fe77d445e2b7dULL, 0xf2624195cbfa7084ULL, 0xbfa83f68b44dd882ULL,
      0xab1dfbc6ff129a08ULL, 0xa4c004f693b2235aULL,
  };
  ASSERT_EQ(cs.size(), std::size(expected));
  for (std::size_t i = 0; i < cs.size(); ++i)
    EXPECT_EQ(HashOf(cs[i]), expected[i]) << "configuration " << i;
}

}  // namespace
}  // namespace soty::game

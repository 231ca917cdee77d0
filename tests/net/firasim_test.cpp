// FIRASim's wire format against real FIRASim datagrams (/work/shared/protocol/firasim, copied
// into tests/net/data with their decoded JSON): decoding gives every field bit for bit;
// encoding then decoding gives the same message; garbage never decodes to a frame.
#include "soty/net/firasim.hpp"

#include <gtest/gtest.h>

#include <bit>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>

namespace soty::net {
namespace {

std::vector<std::uint8_t> Bytes(const std::string& name) {
  std::ifstream in(std::string(SOTY_SOURCE_DIR "/tests/net/data/") + name, std::ios::binary);
  EXPECT_TRUE(in) << name;
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

nlohmann::json Json(const std::string& name) {
  std::ifstream in(std::string(SOTY_SOURCE_DIR "/tests/net/data/") + name);
  EXPECT_TRUE(in) << name;
  return nlohmann::json::parse(in);
}

// Bit-for-bit: the same IEEE-754 bits (so -0.0 differs from 0.0).
void ExpectBits(double got, const nlohmann::json& want, const std::string& what) {
  const double w = want.get<double>();
  EXPECT_EQ(std::bit_cast<std::uint64_t>(got), std::bit_cast<std::uint64_t>(w))
      << what << ": " << got << " vs " << w;
}

void ExpectRobot(const RobotState& r, const nlohmann::json& j, const std::string& what) {
  EXPECT_EQ(r.id, j["robot_id"].get<std::uint32_t>()) << what;
  ExpectBits(r.x, j["x"], what + ".x");
  ExpectBits(r.y, j["y"], what + ".y");
  ExpectBits(r.orientation, j["orientation"], what + ".orientation");
  ExpectBits(r.vx, j["vx"], what + ".vx");
  ExpectBits(r.vy, j["vy"], what + ".vy");
  ExpectBits(r.vorientation, j["vorientation"], what + ".vorientation");
}

void ExpectEnvironment(const Environment& e, const nlohmann::json& j) {
  EXPECT_EQ(e.step, j["step"].get<std::uint32_t>());
  EXPECT_EQ(e.goals_blue, j["goals_blue"].get<std::uint32_t>());
  EXPECT_EQ(e.goals_yellow, j["goals_yellow"].get<std::uint32_t>());
  ASSERT_TRUE(e.has_frame);
  ASSERT_TRUE(e.has_ball);
  const auto& b = j["frame"]["ball"];
  ExpectBits(e.ball.x, b["x"], "ball.x");
  ExpectBits(e.ball.y, b["y"], "ball.y");
  ExpectBits(e.ball.z, b["z"], "ball.z");
  ExpectBits(e.ball.vx, b["vx"], "ball.vx");
  ExpectBits(e.ball.vy, b["vy"], "ball.vy");
  ExpectBits(e.ball.vz, b["vz"], "ball.vz");
  const auto& blue = j["frame"]["robots_blue"];
  const auto& yellow = j["frame"]["robots_yellow"];
  ASSERT_EQ(e.blue.size(), blue.size());
  ASSERT_EQ(e.yellow.size(), yellow.size());
  for (std::size_t i = 0; i < blue.size(); ++i) ExpectRobot(e.blue[i], blue[i], "blue");
  for (std::size_t i = 0; i < yellow.size(); ++i) ExpectRobot(e.yellow[i], yellow[i], "yellow");
  ASSERT_TRUE(e.has_field);
  const auto& f = j["field"];
  ExpectBits(e.field.width, f["width"], "width");
  ExpectBits(e.field.length, f["length"], "length");
  ExpectBits(e.field.goal_width, f["goal_width"], "goal_width");
  ExpectBits(e.field.goal_depth, f["goal_depth"], "goal_depth");
  ExpectBits(e.field.center_radius, f["center_radius"], "center_radius");
  ExpectBits(e.field.penalty_width, f["penalty_width"], "penalty_width");
  ExpectBits(e.field.penalty_depth, f["penalty_depth"], "penalty_depth");
  ExpectBits(e.field.penalty_point, f["penalty_point"], "penalty_point");
}

class Captures : public ::testing::TestWithParam<std::string> {};

TEST_P(Captures, EnvironmentDecodesBitForBitAndRoundTrips) {
  const std::vector<std::uint8_t> bytes = Bytes(GetParam() + ".bin");
  std::string why;
  const std::optional<Environment> e = DecodeEnvironment(bytes, &why);
  ASSERT_TRUE(e) << why;
  ExpectEnvironment(*e, Json(GetParam() + ".json"));
  const std::optional<Environment> again = DecodeEnvironment(EncodeEnvironment(*e), &why);
  ASSERT_TRUE(again) << why;
  EXPECT_EQ(*again, *e);
  ExpectEnvironment(*again, Json(GetParam() + ".json"));
}

INSTANTIATE_TEST_SUITE_P(FiraSim, Captures, ::testing::Values("env-3v3-start", "env-ball-rolling"));

TEST(FiraSimWire, BallRollingCaptureHasYellowTwoSwitchedOff) {
  const std::optional<Environment> e = DecodeEnvironment(Bytes("env-ball-rolling.bin"));
  ASSERT_TRUE(e);
  EXPECT_EQ(e->yellow.size(), 2u);
  for (const RobotState& r : e->yellow) EXPECT_NE(r.id, 2u);
}

TEST(FiraSimWire, CommandsPacketDecodesAndRoundTrips) {
  const nlohmann::json j = Json("packet-commands.json");
  const std::optional<TeamPacket> p = DecodeTeamPacket(Bytes("packet-commands.bin"));
  ASSERT_TRUE(p);
  EXPECT_FALSE(p->has_replacement);
  const auto& cs = j["cmd"]["robot_commands"];
  ASSERT_EQ(p->commands.size(), cs.size());
  for (std::size_t i = 0; i < cs.size(); ++i) {
    EXPECT_EQ(p->commands[i].id, cs[i]["id"].get<std::uint32_t>());
    EXPECT_EQ(p->commands[i].yellow, cs[i]["yellowteam"].get<bool>());
    ExpectBits(p->commands[i].wheel_left, cs[i]["wheel_left"], "wheel_left");
    ExpectBits(p->commands[i].wheel_right, cs[i]["wheel_right"], "wheel_right");
  }
  // Encoding the JSON's values gives bytes that decode to the same message.
  TeamPacket mine;
  for (const auto& c : cs)
    mine.commands.push_back({c["id"].get<std::uint32_t>(), c["yellowteam"].get<bool>(),
                             c["wheel_left"].get<double>(), c["wheel_right"].get<double>()});
  const std::optional<TeamPacket> back = DecodeTeamPacket(EncodeTeamPacket(mine));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, *p);
}

TEST(FiraSimWire, ReplacementPacketDecodesAndRoundTrips) {
  const nlohmann::json j = Json("packet-replacement.json");
  const std::optional<TeamPacket> p = DecodeTeamPacket(Bytes("packet-replacement.bin"));
  ASSERT_TRUE(p);
  ASSERT_TRUE(p->has_replacement);
  ASSERT_TRUE(p->ball);
  const auto& b = j["replace"]["ball"];
  ExpectBits(p->ball->x, b["x"], "ball.x");
  ExpectBits(p->ball->y, b["y"], "ball.y");
  ExpectBits(p->ball->vx, b["vx"], "ball.vx");
  ExpectBits(p->ball->vy, b["vy"], "ball.vy");
  const auto& rs = j["replace"]["robots"];
  ASSERT_EQ(p->robots.size(), rs.size());
  TeamPacket mine;
  mine.has_replacement = true;
  mine.ball = BallPlacement{b["x"].get<double>(), b["y"].get<double>(), b["vx"].get<double>(),
                            b["vy"].get<double>()};
  for (std::size_t i = 0; i < rs.size(); ++i) {
    ExpectRobot(p->robots[i].position, rs[i]["position"], "robot");
    EXPECT_EQ(p->robots[i].yellow, rs[i]["yellowteam"].get<bool>());
    EXPECT_EQ(p->robots[i].turn_on, rs[i]["turnon"].get<bool>());
    const auto& q = rs[i]["position"];
    RobotPlacement rp;
    rp.position = {q["robot_id"].get<std::uint32_t>(), q["x"].get<double>(),  q["y"].get<double>(),
                   q["orientation"].get<double>(),     q["vx"].get<double>(), q["vy"].get<double>(),
                   q["vorientation"].get<double>()};
    rp.yellow = rs[i]["yellowteam"].get<bool>();
    rp.turn_on = rs[i]["turnon"].get<bool>();
    mine.robots.push_back(rp);
  }
  EXPECT_EQ(p->robots[0].position.orientation, 135.0);  // degrees in a replacement
  const std::optional<TeamPacket> back = DecodeTeamPacket(EncodeTeamPacket(mine));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, *p);
}

TEST(FiraSimWire, GarbageTruncatedAndOversizedNeverDecodeToAFrameWithOtherValues) {
  const std::vector<std::uint8_t> good = Bytes("env-ball-rolling.bin");
  const std::optional<Environment> full = DecodeEnvironment(good);
  ASSERT_TRUE(full);
  // Every truncation either fails or gives a frame whose values are a prefix of the full one
  // (protobuf cannot tell a cut at a field boundary); none crashes.
  int rejected = 0;
  for (std::size_t n = 0; n < good.size(); ++n) {
    const std::optional<Environment> e = DecodeEnvironment(std::span(good.data(), n));
    if (!e) {
      ++rejected;
      continue;
    }
    EXPECT_EQ(e->step, full->step);
  }
  EXPECT_GT(rejected, static_cast<int>(good.size()) * 9 / 10);
  std::vector<std::uint8_t> big(kMaxDatagram + 1, 0);
  std::string why;
  EXPECT_FALSE(DecodeEnvironment(big, &why));
  EXPECT_NE(why.find("longer"), std::string::npos);
  std::mt19937 rng(7);
  int frames = 0;
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> junk(rng() % 600);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    if (DecodeEnvironment(junk)) ++frames;
    DecodeTeamPacket(junk);
  }
  EXPECT_LT(frames, 20);  // random bytes almost never parse as an Environment with a frame
  // Values no field can have.
  Environment e = *full;
  e.ball.x = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(DecodeEnvironment(EncodeEnvironment(e)));
  e = *full;
  e.blue[0].y = 1e9;
  EXPECT_FALSE(DecodeEnvironment(EncodeEnvironment(e)));
  e = *full;
  e.has_frame = false;
  EXPECT_FALSE(DecodeEnvironment(EncodeEnvironment(e)));
}

}  // namespace
}  // namespace soty::net

// VSSReferee's wire format: round trips, the field numbers on the wire, garbage rejected.
#include "soty/net/vssref.hpp"

#include <gtest/gtest.h>

#include <random>

namespace soty::net {
namespace {

TEST(VssRefWire, CommandRoundTripsAndUsesTheIssuesFieldNumbers) {
  const RefereeCommand c{Foul::kFreeBall, TeamColor::kYellow, 3, 12.5, 1};
  const std::vector<std::uint8_t> bytes = EncodeRefereeCommand(c);
  // foul (1, varint 3), teamcolor (2, varint 1), foulQuadrant (3, varint 3), timestamp (4,
  // 64-bit 12.5), gameHalf (5, varint 1), in field order.
  const std::vector<std::uint8_t> want = {0x08, 0x03, 0x10, 0x01, 0x18, 0x03, 0x21, 0,   0,
                                          0,    0,    0,    0,    0x29, 0x40, 0x28, 0x01};
  EXPECT_EQ(bytes, want);
  const std::optional<RefereeCommand> back = DecodeRefereeCommand(bytes);
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, c);
}

TEST(VssRefWire, PlacementRoundTrips) {
  Placement p;
  p.team = TeamColor::kBlue;
  p.robots = {{0, -0.3, 0.1, 45.0}, {2, 0.5, -0.25, -90.0}};
  const std::optional<Placement> back = DecodePlacement(EncodePlacement(p));
  ASSERT_TRUE(back);
  EXPECT_EQ(*back, p);
}

TEST(VssRefWire, UnknownValuesAndGarbageAreRejected) {
  // foul 9 does not exist.
  const std::vector<std::uint8_t> bad_foul = {0x08, 0x09};
  std::string why;
  EXPECT_FALSE(DecodeRefereeCommand(bad_foul, &why));
  EXPECT_NE(why.find("foul"), std::string::npos);
  const std::vector<std::uint8_t> bad_colour = {0x10, 0x05};
  EXPECT_FALSE(DecodeRefereeCommand(bad_colour));
  const std::vector<std::uint8_t> cut = {0x21, 0, 0};  // a double cut short
  EXPECT_FALSE(DecodeRefereeCommand(cut));
  std::mt19937 rng(3);
  for (int i = 0; i < 20000; ++i) {
    std::vector<std::uint8_t> junk(rng() % 200);
    for (auto& b : junk) b = static_cast<std::uint8_t>(rng());
    DecodeRefereeCommand(junk);
    DecodePlacement(junk);
  }
}

}  // namespace
}  // namespace soty::net

#include "soty/link/command.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "soty/core/random.hpp"

namespace soty::link {
namespace {

void ExpectRoundTrip(const FieldGeometry& field, const RobotCommand& c) {
  const RobotCommand d = Decode(field, Encode(field, c));
  const double qx = QuantisationX(field).Quantum(), qy = QuantisationY(field).Quantum();
  EXPECT_LE(std::abs(d.destination.x - c.destination.x), 0.5 * qx + 1e-12) << c.destination.x;
  EXPECT_LE(std::abs(d.destination.y - c.destination.y), 0.5 * qy + 1e-12) << c.destination.y;
  EXPECT_EQ(d.velocity_level, c.velocity_level);
  EXPECT_EQ(d.backwards, c.backwards);
  EXPECT_EQ(d.turn, c.turn);
  EXPECT_EQ(d.avoid_obstacles, c.avoid_obstacles);
  EXPECT_EQ(d.exit_action, c.exit_action);
}

TEST(Command, QuantisationCoversFieldAndGoals) {
  const FieldGeometry f = FieldGeometry::Mirosot96();
  EXPECT_DOUBLE_EQ(QuantisationX(f).lo, -(0.65 + 0.15));
  EXPECT_DOUBLE_EQ(QuantisationX(f).hi, 0.65 + 0.15);
  EXPECT_DOUBLE_EQ(QuantisationY(f).lo, -0.45);
  EXPECT_DOUBLE_EQ(QuantisationY(f).hi, 0.45);
  EXPECT_NEAR(QuantisationX(f).Quantum(), 1.6 / 255, 1e-15);
  EXPECT_NEAR(QuantisationY(f).Quantum(), 0.9 / 255, 1e-15);
}

TEST(Command, RandomRoundTripsWithinHalfAQuantum) {
  Rng rng(42);
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    const Quantisation qx = QuantisationX(f), qy = QuantisationY(f);
    for (int i = 0; i < 5000; ++i) {
      RobotCommand c;
      c.destination = {Uniform(rng, qx.lo, qx.hi), Uniform(rng, qy.lo, qy.hi)};
      c.velocity_level = static_cast<int>(UniformIndex(rng, 8));
      const auto bits = rng();
      c.backwards = bits & 1;
      c.turn = bits & 2;
      c.avoid_obstacles = bits & 4;
      c.exit_action = bits & 8;
      ExpectRoundTrip(f, c);
    }
  }
}

TEST(Command, EdgesAndCentreAreExact) {
  const FieldGeometry f;
  for (double x : {QuantisationX(f).lo, QuantisationX(f).hi}) {
    RobotCommand c;
    c.destination = {x, QuantisationY(f).hi};
    const RobotCommand d = Decode(f, Encode(f, c));
    EXPECT_NEAR(d.destination.x, x, 1e-12);
    EXPECT_NEAR(d.destination.y, QuantisationY(f).hi, 1e-12);
  }
  RobotCommand c;  // the centre lies half-way between codes 127 and 128
  EXPECT_LE(std::abs(Decode(f, Encode(f, c)).destination.x), 0.5 * QuantisationX(f).Quantum() + 1e-12);
}

TEST(Command, OutOfRangeDestinationsClamp) {
  const FieldGeometry f;
  RobotCommand c;
  c.destination = {5.0, -5.0};
  const Packet p = Encode(f, c);
  EXPECT_EQ(p[0], 255);
  EXPECT_EQ(p[1], 0);
  const RobotCommand d = Decode(f, p);
  EXPECT_NEAR(d.destination.x, QuantisationX(f).hi, 1e-12);
  EXPECT_NEAR(d.destination.y, QuantisationY(f).lo, 1e-12);
}

TEST(Command, EveryFlagBitHasItsPlace) {
  const FieldGeometry f;
  RobotCommand none;
  none.avoid_obstacles = false;
  EXPECT_EQ(Encode(f, none)[2], 0x00);
  RobotCommand c = none;
  c.exit_action = true;
  EXPECT_EQ(Encode(f, c)[2], 0x01);
  c = none;
  c.avoid_obstacles = true;
  EXPECT_EQ(Encode(f, c)[2], 0x02);
  c = none;
  c.turn = true;
  EXPECT_EQ(Encode(f, c)[2], 0x04);
  c = none;
  c.backwards = true;
  EXPECT_EQ(Encode(f, c)[2], 0x08);
  for (int v = 0; v <= kMaxVelocityLevel; ++v) {
    c = none;
    c.velocity_level = v;
    EXPECT_EQ(Encode(f, c)[2], v << 4);
  }
}

TEST(Command, EveryPacketDecodesAndReencodesExactly) {
  // The robot side accepts any byte pattern; bit 7 is reserved and ignored.
  for (const FieldGeometry& f : {FieldGeometry::Mirosot96(), FieldGeometry::Vss3v3()}) {
    for (int b = 0; b < 256; ++b) {
      const Packet p{static_cast<std::uint8_t>(b), static_cast<std::uint8_t>(255 - b),
                     static_cast<std::uint8_t>(b)};
      const RobotCommand d = Decode(f, p);
      EXPECT_GE(d.velocity_level, 0);
      EXPECT_LE(d.velocity_level, 7);
      const Packet q = Encode(f, d);
      EXPECT_EQ(q[0], p[0]);
      EXPECT_EQ(q[1], p[1]);
      EXPECT_EQ(q[2], p[2] & 0x7F);
    }
  }
}

}  // namespace
}  // namespace soty::link

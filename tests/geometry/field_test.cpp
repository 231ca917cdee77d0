#include "soty/geometry/field.hpp"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace soty {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(WrapAngle, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(WrapAngle(0.0), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);  // -pi is outside (-pi, pi]
  EXPECT_NEAR(WrapAngle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(2 * kPi + 0.25), 0.25, 1e-12);
  EXPECT_NEAR(WrapAngle(-2 * kPi - 0.25), -0.25, 1e-12);
  for (double a = -20.0; a < 20.0; a += 0.37) {
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-9);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-9);
  }
}

TEST(Vec2, Arithmetic) {
  const Vec2 a{3, 4}, b{-1, 2};
  EXPECT_DOUBLE_EQ(a.Norm(), 5.0);
  EXPECT_EQ(a + b, Vec2(2, 6));
  EXPECT_EQ(a - b, Vec2(4, 2));
  EXPECT_DOUBLE_EQ(Dot(a, b), 5.0);
  EXPECT_DOUBLE_EQ(Cross(a, b), 10.0);
  const Vec2 r = Rotate({1, 0}, kPi / 2);
  EXPECT_NEAR(r.x, 0.0, 1e-15);
  EXPECT_NEAR(r.y, 1.0, 1e-15);
}

TEST(FieldGeometry, PresetsAreValid) {
  for (const char* name : {"mirosot96", "vss3v3"}) {
    auto f = FieldGeometry::FromName(name);
    ASSERT_TRUE(f.has_value()) << name;
    std::string why;
    EXPECT_TRUE(f->IsValid(&why)) << name << ": " << why;
    EXPECT_EQ(f->name, name);
  }
  EXPECT_FALSE(FieldGeometry::FromName("robocup").has_value());
  const auto m = FieldGeometry::Mirosot96();
  EXPECT_DOUBLE_EQ(m.length, 1.30);
  EXPECT_DOUBLE_EQ(m.width, 0.90);
  EXPECT_DOUBLE_EQ(m.goal_width, 0.40);
  const auto v = FieldGeometry::Vss3v3();
  EXPECT_DOUBLE_EQ(v.length, 1.50);
  EXPECT_DOUBLE_EQ(v.width, 1.30);
}

TEST(FieldGeometry, InvalidValuesAreNamed) {
  auto f = FieldGeometry::Mirosot96();
  f.goal_width = 2.0;
  std::string why;
  EXPECT_FALSE(f.IsValid(&why));
  EXPECT_NE(why.find("goal_width"), std::string::npos);
}

TEST(FieldGeometry, GoalsAndPlayingArea) {
  const auto f = FieldGeometry::Mirosot96();
  EXPECT_EQ(f.GoalCentre(Side::kNegX), Vec2(-0.65, 0.0));
  EXPECT_EQ(f.GoalCentre(Side::kPosX), Vec2(0.65, 0.0));
  EXPECT_TRUE(f.InPlayingArea({0, 0}));
  EXPECT_TRUE(f.InPlayingArea({0.64, 0.44 - 0.07}));
  EXPECT_FALSE(f.InPlayingArea({0.64, 0.44}));  // inside the corner block
  EXPECT_FALSE(f.InPlayingArea({0.70, 0.0}));   // in the goal box
}

TEST(FieldGeometry, OutlineIsClosedCounterClockwiseWithGoalBoxes) {
  const auto f = FieldGeometry::Mirosot96();
  const auto poly = f.Outline();
  ASSERT_EQ(poly.size(), 16u);
  double area2 = 0;
  double max_x = 0;
  for (size_t i = 0; i < poly.size(); ++i) {
    area2 += Cross(poly[i], poly[(i + 1) % poly.size()]);
    max_x = std::max(max_x, poly[i].x);
  }
  const double corners = 4 * 0.5 * f.corner * f.corner;
  const double goals = 2 * f.goal_width * f.goal_depth;
  EXPECT_NEAR(0.5 * area2, f.length * f.width - corners + goals, 1e-12);
  EXPECT_NEAR(max_x, f.HalfLength() + f.goal_depth, 1e-12);
}

TEST(Vec2, SegmentDistance) {
  const Vec2 a{0.0, 0.0}, b{1.0, 0.0};
  EXPECT_NEAR(SegmentDistance({0.5, 0.3}, a, b), 0.3, 1e-15);   // beside the middle
  EXPECT_NEAR(SegmentDistance({-0.3, 0.4}, a, b), 0.5, 1e-15);  // before a: to a
  EXPECT_NEAR(SegmentDistance({1.3, -0.4}, a, b), 0.5, 1e-15);  // past b: to b
  EXPECT_NEAR(SegmentDistance({0.3, 0.4}, a, a), 0.5, 1e-15);   // a point segment
  EXPECT_NEAR(SegmentDistance({0.5, 0.0}, a, b), 0.0, 1e-15);   // on it
}

}  // namespace
}  // namespace soty

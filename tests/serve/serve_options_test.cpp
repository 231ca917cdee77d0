// ServeOptions' table (issue 27): IsValid's ranges come from it; the rules between fields stay.
#include <gtest/gtest.h>

#include <string>

#include "soty/core/options.hpp"
#include "soty/serve/serve.hpp"

namespace soty::serve {
namespace {

TEST(ServeOptionsTable, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(ServeOptions{}.IsValid(&why)) << why;
}

TEST(ServeOptionsTable, RangesNameTheOptionTheBoundAndTheValue) {
  ServeOptions o;
  o.frame_rate = 1e30;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`frame_rate` must be in [1, 1000] Hz, not 1e+30");
  o = {};
  o.blue_robots = 4;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`blue_robots` must be in [0, 3], not 4");
}

TEST(ServeOptionsTable, EveryNumberOutsideItsRangeIsRefused) {
  int numbers = 0;
  opt::ForEachEntry<ServeOptions>([&](const opt::Entry<ServeOptions>& e) {
    if (e.kind != opt::Kind::kReal && e.kind != opt::Kind::kInt) return;
    ++numbers;
    // Whole numbers: +-1e9 (an int holds them); real numbers: +-1e30.
    const double big = e.kind == opt::Kind::kInt ? 1e9 : 1e30;
    for (const double bad : {-big, big}) {
      ServeOptions o;
      ASSERT_TRUE(opt::SetNumber(o, e.name, bad));
      std::string why;
      EXPECT_FALSE(o.IsValid(&why)) << e.name << " = " << bad;
      EXPECT_NE(why.find(opt::Quote(e.name)), std::string::npos) << why;
    }
  });
  EXPECT_EQ(numbers, 7);
}

TEST(ServeOptionsTable, RulesBetweenFieldsStay) {
  ServeOptions o;
  o.blue_robots = 0;
  o.yellow_robots = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`blue_robots` and `yellow_robots`: at least one robot in all");
  o = {};
  o.vision.clear();
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`vision`: at least one destination");
}

}  // namespace
}  // namespace soty::serve

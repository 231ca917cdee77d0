// HostOptions' table (issue 27): IsValid's ranges come from it, with the option, the bound
// and the bad value in the message; the rules between fields stay.
#include <gtest/gtest.h>

#include <string>

#include "soty/core/options.hpp"
#include "soty/host/host.hpp"

namespace soty::host {
namespace {

TEST(HostOptionsTable, DefaultsAreValid) {
  std::string why;
  EXPECT_TRUE(HostOptions{}.IsValid(&why)) << why;
}

TEST(HostOptionsTable, RangesNameTheOptionTheBoundAndTheValue) {
  HostOptions o;
  o.late_ms = 1e30;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`late_ms` must be in (0, 1000] ms, not 1e+30");
  o = {};
  o.stale_ms = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`stale_ms` must be in (0, 10000] ms, not 0");
  o = {};
  o.baud = 10;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`baud` must be in [50, 4000000] bit/s, not 10");
  o = {};
  o.max_acceleration = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`max_acceleration` must be in (0, 100] m/s^2, not -1");
}

TEST(HostOptionsTable, EveryNumberOutsideItsRangeIsRefused) {
  int numbers = 0;
  opt::ForEachEntry<HostOptions>([&](const opt::Entry<HostOptions>& e) {
    if (e.kind != opt::Kind::kReal && e.kind != opt::Kind::kInt) return;
    if (!e.checked) return;
    ++numbers;
    // Whole numbers: +-1e9 (an int holds them); real numbers: +-1e30.
    const double big = e.kind == opt::Kind::kInt ? 1e9 : 1e30;
    for (const double bad : {-big, big}) {
      HostOptions o;
      ASSERT_TRUE(opt::SetNumber(o, e.name, bad));
      std::string why;
      EXPECT_FALSE(o.IsValid(&why)) << e.name << " = " << bad;
      EXPECT_NE(why.find(opt::Quote(e.name)), std::string::npos) << why;
    }
  });
  EXPECT_EQ(numbers, 12);
}

TEST(HostOptionsTable, RulesBetweenFieldsStay) {
  HostOptions o;
  o.team_size = 2;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`team_size` must be 1 or 3 (got 2)");
  o = {};
  o.calibration = "cal.yaml";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`calibration` needs `camera` or `video`");
  o = {};
  o.field.length = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why.rfind("field: ", 0), 0u) << why;
}

}  // namespace
}  // namespace soty::host

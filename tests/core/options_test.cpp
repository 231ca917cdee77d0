// soty/core/options.hpp: a table gives an options struct's checks, hash and setters (issue 27).
#include "soty/core/options.hpp"

#include <cmath>
#include <limits>
#include <optional>
#include <string>

#include <gtest/gtest.h>

namespace soty {
namespace {

struct Inner {
  double gap = 0.1;  ///< metres
  bool IsValid(std::string* why) const { return opt::CheckAll(*this, why); }
  void Hash(Hasher& h) const { opt::HashAll(*this, h); }
};

struct Outer {
  double distance = 1.0;  ///< metres
  int level = 7;
  bool fast = false;
  double noise = 0.0;  ///< metres, hashed only when set
  bool extra = false;  ///< with `extra_value`: a hash group
  double extra_value = 0.5;
  Inner inner;
  std::string name = "x";
  std::optional<double> threshold;
  bool IsValid(std::string* why) const { return opt::CheckAll(*this, why); }
  void Hash(Hasher& h) const { opt::HashAll(*this, h); }
};

}  // namespace

template <>
struct opt::Table<Inner> {
  using S = Inner;
  static constexpr std::array kEntries = {
      opt::Real(&S::gap, "gap", "m", opt::AtLeast(0), "A gap"),
  };
};

template <>
struct opt::Table<Outer> {
  using S = Outer;
  static constexpr bool Extra(const S& s) { return s.extra; }
  static constexpr std::array kEntries = {
      opt::Real(&S::distance, "distance", "m", opt::OpenLo(0, 10), "A distance"),
      opt::Int(&S::level, "level", "", opt::Level(), "A velocity level"),
      opt::Bool(&S::fast, "fast", "Fast").WhenSet("fast"),
      opt::Real(&S::noise, "noise", "m", opt::Closed(0, 0.05), "Noise").WhenSet("noise"),
      opt::Group<S>("extra", &Extra, 2),
      opt::Bool(&S::extra, "extra", "Extra").NoHash(),
      opt::Real(&S::extra_value, "extra_value", "", opt::AnyFinite(), "Extra value"),
      opt::Sub<&S::inner>("inner", "Nested"),
      opt::Text(&S::name, "name", "A name"),
      opt::Custom<S>("threshold", "Optional",
                     [](const S& s, Hasher& h) { h.Bool(s.threshold.has_value()); }),
  };
};

namespace {

// The field count is the aggregate's, whatever the layout: a bool that would hide in padding
// counts as one more field.
struct WithPadding {
  double a = 0;
  bool b = false;
};
struct WithPaddingAndOneMore {
  double a = 0;
  bool b = false;
  bool c = false;
};
static_assert(sizeof(WithPadding) == sizeof(WithPaddingAndOneMore));
static_assert(opt::FieldCount<WithPadding>() == 2);
static_assert(opt::FieldCount<WithPaddingAndOneMore>() == 3);
static_assert(opt::FieldCount<Outer>() == 9);
static_assert(opt::Covers<Outer>());
static_assert(opt::Covers<Inner>());

TEST(Options, RangesSayTheirEndsAndRefuseNanAndInfinities) {
  EXPECT_EQ(opt::Closed(0, 1).Text(), "in [0, 1]");
  EXPECT_EQ(opt::OpenLo(0, 1440).Text(), "in (0, 1440]");
  EXPECT_EQ(opt::OpenHi(0, 1).Text(), "in [0, 1)");
  EXPECT_EQ(opt::AtLeast(0).Text(), ">= 0");
  EXPECT_EQ(opt::Above(0).Text(), "> 0");
  EXPECT_EQ(opt::AnyFinite().Text(), "any finite number");
  EXPECT_EQ(opt::Closed(1, 1000000).Text(), "in [1, 1000000]");  // whole numbers in full
  EXPECT_EQ(opt::Num(0.033), "0.033");
  EXPECT_EQ(opt::Num(-1e30), "-1e+30");
  EXPECT_TRUE(opt::Closed(0, 1).Contains(1));
  EXPECT_FALSE(opt::OpenHi(0, 1).Contains(1));
  EXPECT_FALSE(opt::OpenLo(0, 1).Contains(0));
  EXPECT_FALSE(opt::AnyFinite().Contains(std::nan("")));
  EXPECT_FALSE(opt::AnyFinite().Contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(opt::AtLeast(0).Contains(1e308 * 10));
}

TEST(Options, CheckAllNamesTheOptionTheBoundAndTheValue) {
  Outer o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.distance = 1e30;
  ASSERT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`distance` must be in (0, 10] m, not 1e+30");
  o = Outer{};
  o.level = 8;
  ASSERT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "`level` must be in [0, 7], not 8");
  o = Outer{};
  o.inner.gap = -1;
  ASSERT_FALSE(o.IsValid(&why));
  EXPECT_EQ(why, "inner: `gap` must be >= 0 m, not -1");
}

TEST(Options, HashFollowsTheTableOrderLabelsAndGroups) {
  auto hash = [](const Outer& o) {
    Hasher h;
    o.Hash(h);
    return h.value();
  };
  // The defaults: the always-hashed fields in order, nothing of the WhenSet fields or the group.
  Hasher expected;
  expected.F64(1.0).I64(7).F64(0.1).Str("x").Bool(false);
  EXPECT_EQ(hash(Outer{}), expected.value());
  Outer o;
  o.noise = 0.01;
  o.fast = true;
  o.extra = true;
  Hasher set;
  set.F64(1.0).I64(7).Str("fast").Str("noise").F64(0.01).Str("extra").F64(0.5);
  set.F64(0.1).Str("x").Bool(false);
  EXPECT_EQ(hash(o), set.value());
}

TEST(Options, SetNumberFindsAnOptionByNameOrPath) {
  Outer o;
  EXPECT_TRUE(opt::SetNumber(o, "distance", 2.5));
  EXPECT_EQ(o.distance, 2.5);
  EXPECT_TRUE(opt::SetNumber(o, "level", 3));
  EXPECT_EQ(o.level, 3);
  EXPECT_TRUE(opt::SetNumber(o, "fast", 1));
  EXPECT_TRUE(o.fast);
  EXPECT_TRUE(opt::SetNumber(o, "gap", 0.2));  // the nested struct's, by its own name
  EXPECT_EQ(o.inner.gap, 0.2);
  EXPECT_TRUE(opt::SetNumber(o, "inner.gap", 0.3));
  EXPECT_EQ(o.inner.gap, 0.3);
  EXPECT_FALSE(opt::SetNumber(o, "no_such", 1));
  EXPECT_FALSE(opt::SetNumber(o, "inner.distance", 1));
  EXPECT_FALSE(opt::SetNumber(o, "name", 1));  // text: no number
}

}  // namespace
}  // namespace soty

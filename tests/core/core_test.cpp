#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/core/random.hpp"

namespace soty {
namespace {

TEST(Hash, Fnv1aKnownValues) {
  // Published FNV-1a 64 test vectors.
  EXPECT_EQ(Fnv1a64(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(Fnv1a64("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(Fnv1a64("foobar"), 0x85944171f73967e8ULL);
}

TEST(Hash, NameUuidIsStableAndWellFormed) {
  const std::string a = NameUuid("sim/seed=1/game=0");
  EXPECT_EQ(a, NameUuid("sim/seed=1/game=0"));
  EXPECT_NE(a, NameUuid("sim/seed=1/game=1"));
  ASSERT_EQ(a.size(), 36u);
  EXPECT_EQ(a[8], '-');
  EXPECT_EQ(a[14], '8');  // version 8
  EXPECT_TRUE(a[19] == '8' || a[19] == '9' || a[19] == 'a' || a[19] == 'b');  // variant
  EXPECT_NE(RandomUuid(), RandomUuid());
}

TEST(Random, SameSeedSameStream) {
  Rng a(42), b(42), c(43);
  for (int i = 0; i < 100; ++i) {
    const double x = Uniform01(a);
    EXPECT_EQ(x, Uniform01(b));
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_NE(Uniform01(a), Uniform01(c));
}

TEST(Random, UniformIndexCoversRangeWithoutBias) {
  Rng rng(7);
  std::vector<int> counts(6, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) ++counts[UniformIndex(rng, 6)];
  for (int c : counts) EXPECT_NEAR(c, n / 6, 400);  // ~5 sigma
}

TEST(Random, NormalMoments) {
  Rng rng(9);
  const int n = 50000;
  double s = 0, s2 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = Normal(rng, 1.0, 2.0);
    s += x;
    s2 += x * x;
  }
  const double mean = s / n, var = s2 / n - mean * mean;
  EXPECT_NEAR(mean, 1.0, 0.05);
  EXPECT_NEAR(var, 4.0, 0.15);
}

TEST(Log, SinkReceivesMessagesAndProgress) {
  std::vector<std::string> got;
  long long last_done = -1;
  SetLogSink([&](LogLevel, std::string_view m) { got.emplace_back(m); });
  SetProgressSink([&](const ProgressEvent& e) { last_done = e.done; });
  LogInfo("hello");
  LogWarn("careful");
  ReportProgress({"games", 3, 10, ""});
  SetLogSink(nullptr);
  SetProgressSink(nullptr);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0], "hello");
  EXPECT_EQ(last_done, 3);
}

TEST(Error, DataErrorNamesFileAndField) {
  const DataError e("game.h5", "/ball", "expected shape [N, 2]");
  EXPECT_STREQ(e.what(), "game.h5: /ball: expected shape [N, 2]");
  EXPECT_EQ(e.file(), "game.h5");
  EXPECT_EQ(e.field(), "/ball");
}

}  // namespace
}  // namespace soty

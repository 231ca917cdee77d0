// The operator's strategy key in the replay window (soty-play match --team-size 3 --strategy S
// --view): under Xvfb (headless), scripted keys (--keys) press `s` at given frames and R's
// zone controller switches strategy then, the next of the strategies file each time; the
// game plays on to its end. Bad --keys uses exit 2.
#include <gtest/gtest.h>

#include <string>

#include "common/test_util.hpp"

namespace {

using soty::test::RunResult;

bool HaveXvfbRun() {
  return soty::test::Run("command -v xvfb-run").code == 0;
}

TEST(TeamView, TheStrategyKeySwitchesRsStrategyDuringTheGame) {
  if (!HaveXvfbRun()) GTEST_SKIP() << "xvfb-run is not installed (scripts/install-deps.sh)";
  const soty::test::TempDir tmp;
  const std::string keys = tmp.Path("keys.txt");
  soty::test::WriteFile(keys, "# frame key\n120 s\n\n300 s\n300 x\n");
  const RunResult r = soty::test::RunApp(
      "soty-play",
      "match --team-size 3 --strategy 1-1-1 --games 1 --minutes 0.15 --seed 3 --view --speed 100 "
      "--scale 200 --keys '" + keys + "'",
      "xvfb-run -a -s '-screen 0 640x480x24'");
  ASSERT_EQ(r.code, 0) << r.all();
  // 1-1-1 -> 0-2-1 at frame 120, -> 3-0-0 at frame 300 (the strategies file's order); x is no key.
  EXPECT_NE(r.err.find("key s at frame 120 (t = 2.0"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("R plays 0-2-1 (was 1-1-1)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("key s at frame 300"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("R plays 3-0-0 (was 0-2-1)"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("2 strategy switch(es), R ends with 3-0-0"), std::string::npos) << r.err;
}

TEST(TeamView, BadKeysExit2) {
  const soty::test::TempDir tmp;
  const std::string keys = tmp.Path("keys.txt");
  soty::test::WriteFile(keys, "120 s\n60 s\n");  // out of order
  const std::string env = "env -u DISPLAY -u WAYLAND_DISPLAY";
  // --keys without the live view (no --view, one on one, no strategy).
  for (const std::string& args :
       {"match --games 1 --minutes 0.05 --keys '" + keys + "'",
        "match --team-size 3 --games 1 --minutes 0.05 --keys '" + keys + "'"}) {
    const RunResult r = soty::test::RunApp("soty-play", args, env);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.all();
    EXPECT_NE(r.err.find("--keys"), std::string::npos) << r.err;
  }
  if (!HaveXvfbRun()) return;
  const RunResult r = soty::test::RunApp(
      "soty-play",
      "match --team-size 3 --strategy 1-1-1 --games 1 --minutes 0.05 --view --speed 100 "
      "--scale 200 --keys '" + keys + "'",
      "xvfb-run -a -s '-screen 0 640x480x24'");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("line 2"), std::string::npos) << r.err;  // names the file's line
}

}  // namespace

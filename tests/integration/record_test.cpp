// soty-record sim end to end: files, determinism across processes, refusing to overwrite,
// exit codes, and the logs read back by the library and by h5py.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "common/test_util.hpp"
#include "soty/game/match.hpp"
#include "soty/io/gamelog.hpp"

namespace {

namespace fs = std::filesystem;

using AppRun = soty::test::RunResult;
using soty::test::ReadFile;

AppRun Record(const std::string& args) { return soty::test::RunApp("soty-record", args); }

class RecordSim : public ::testing::Test {
 protected:
  soty::test::TempDir tmp_;
  const fs::path& dir_ = tmp_.dir();
};

TEST_F(RecordSim, WritesOneLogPerGameAndRefusesToOverwrite) {
  const fs::path out = dir_ / "logs";
  const std::string args = "sim --games 3 --minutes 0.25 --seed 9 --out " + out.string();
  AppRun r = Record(args);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("game 1/3"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("game 3/3"), std::string::npos) << r.err;
  EXPECT_NE(r.out.find("recorded 3 games"), std::string::npos) << r.out;
  int fast = 0, slow = 0;
  for (int i = 0; i < 3; ++i) {
    const fs::path p = out / ("game-00" + std::to_string(i) + ".h5");
    ASSERT_TRUE(fs::exists(p)) << p;
    const soty::io::GameLog log = soty::io::ReadGameLog(p.string());
    EXPECT_EQ(log.num_frames(), 900);  // 15 s at 60 frames per second
    EXPECT_EQ(log.header.seed, soty::game::TrainingGameSeed(9, i));
    EXPECT_EQ(log.header.source, "sim");
    EXPECT_TRUE(log.header.created_at.empty());
    EXPECT_EQ(log.header.num_robots(), 2);
    for (std::int8_t a : log.action) ASSERT_TRUE(a >= 1 && a <= 6);
    EXPECT_EQ(log.events.front().kind, soty::io::EventKind::kKickoff);
    EXPECT_EQ(log.events.back().kind, soty::io::EventKind::kEnd);
    (log.header.notes.find("fast") != std::string::npos ? fast : slow) += 1;
  }
  EXPECT_EQ(fast, 2);  // games 0 and 2
  EXPECT_EQ(slow, 1);
  const std::string first = ReadFile(out / "game-000.h5");

  // Again without --overwrite: refused before playing, nothing touched.
  r = Record(args);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("game-000.h5 exists"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(out / "game-000.h5"), first);

  // With --overwrite: the same seed gives the same bytes; so does another process elsewhere.
  r = Record(args + " --overwrite");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadFile(out / "game-000.h5"), first);
  const fs::path other = dir_ / "other";
  r = Record("sim --games 1 --minutes 0.25 --seed 9 --out " + other.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(ReadFile(other / "game-000.h5"), first);
  // Another seed, another game.
  r = Record("sim --games 1 --minutes 0.25 --seed 10 --overwrite --out " + other.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(ReadFile(other / "game-000.h5"), first);
}

TEST_F(RecordSim, LogsAreReadableByH5py) {
  const fs::path out = dir_ / "logs";
  ASSERT_EQ(Record("sim --games 1 --minutes 0.1 --field vss3v3 --out " + out.string()).code,
            0);
  const AppRun py = soty::test::RunPython("import h5py, numpy, sys\n"
                           "f = h5py.File(sys.argv[1], 'r')\n"
                           "n = f['time'].shape[0]\n"
                           "assert n == 360, n\n"
                           "assert f['robots'].shape == (n, 2, 3), f['robots'].shape\n"
                           "assert f['action'].shape == (n, 2)\n"
                           "a = numpy.asarray(f['action'])\n"
                           "assert ((a >= 1) & (a <= 6)).all()\n"
                           "x = numpy.asarray(f['robots'])[:, :, 0]\n"
                           "assert (abs(x) <= 0.75 + 0.10).all()\n"
                           "print('ok')\n",
                           (out / "game-000.h5").string());
  EXPECT_EQ(py.code, 0) << py.all();
  EXPECT_EQ(py.out, "ok\n");
}

TEST_F(RecordSim, BadArgumentsExitTwoWithAMessage) {
  const std::string out = " --out " + (dir_ / "bad").string();
  for (const std::string& args :
       {"sim --games 0" + out, "sim --games -3" + out, "sim --minutes 0" + out,
        "sim --minutes abc" + out, "sim --field moon" + out, "sim --games 1 --bogus" + out,
        std::string("sim --games 1"), std::string("")}) {
    const AppRun r = Record(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  const AppRun help = Record("sim --help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--overwrite"), std::string::npos);
  EXPECT_NE(help.out.find("--minutes"), std::string::npos);
}

}  // namespace

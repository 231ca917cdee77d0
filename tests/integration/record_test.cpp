// soty-record sim end to end: files, determinism across processes, refusing to overwrite,
// exit codes, and the logs read back by the library and by h5py.
#include <gtest/gtest.h>

#include <cmath>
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

// --position-noise/--heading-noise: the log holds what the camera saw (truth plus seeded
// noise), repeatably; the noise-free log of the same seed starts from the same placements.
TEST_F(RecordSim, CameraNoiseIsInTheLogAndRepeatable) {
  const std::string base = "sim --games 1 --minutes 0.05 --seed 4 --out ";
  const fs::path clean = dir_ / "clean", noisy = dir_ / "noisy", again = dir_ / "again";
  ASSERT_EQ(Record(base + clean.string()).code, 0);
  const std::string noise = " --position-noise 0.005 --heading-noise 0.05";
  AppRun r = Record(base + noisy.string() + noise);
  ASSERT_EQ(r.code, 0) << r.err;
  ASSERT_EQ(Record(base + again.string() + noise).code, 0);
  const std::string name = "game-000.h5";
  EXPECT_EQ(ReadFile(noisy / name), ReadFile(again / name));
  const soty::io::GameLog a = soty::io::ReadGameLog((clean / name).string());
  const soty::io::GameLog b = soty::io::ReadGameLog((noisy / name).string());
  ASSERT_FALSE(a.time.empty());
  ASSERT_FALSE(b.time.empty());
  // Frame 0: the same kick-off placement seen exactly and through the noisy camera.
  const double db = (a.ball[0] - b.ball[0]).Norm();
  EXPECT_GT(db, 0.0);
  EXPECT_LT(db, 0.035);  // 5 sigma of a 2D offset at 5 mm
  for (int k = 0; k < a.header.num_robots(); ++k) {
    const soty::Pose pa = a.robot(0, k), pb = b.robot(0, k);
    EXPECT_GT((pa.position - pb.position).Norm(), 0.0) << k;
    EXPECT_LT((pa.position - pb.position).Norm(), 0.035) << k;
    const double dh = std::abs(std::remainder(pa.heading - pb.heading, 2.0 * M_PI));
    EXPECT_GT(dh, 0.0) << k;
    EXPECT_LT(dh, 0.25) << k;
  }
  for (const std::string bad : {" --position-noise 0.2", " --position-noise -0.001",
                                 " --heading-noise 1", " --heading-noise nan"}) {
    const AppRun e = Record(base + (dir_ / "bad").string() + bad);
    EXPECT_EQ(e.code, 2) << bad;
    EXPECT_NE(e.err.find(bad.substr(1, bad.find(' ', 1) - 1)), std::string::npos) << e.err;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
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

// soty-record sim end to end: files, determinism across processes, refusing to overwrite,
// exit codes, and the logs read back by the library and by h5py.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <sys/wait.h>

#include "soty/game/match.hpp"
#include "soty/io/gamelog.hpp"

namespace {

namespace fs = std::filesystem;

struct AppRun {
  int code = -1;
  std::string err;
  std::string out;
};

AppRun Record(const std::string& args, const fs::path& dir) {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = std::string(SOTY_BIN_DIR "/soty-record ") + args + " >" + out.string() +
                          " 2>" + err.string();
  const int status = std::system(cmd.c_str());
  AppRun r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  auto slurp = [](const fs::path& p) {
    std::ifstream in(p);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

std::string Bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class RecordSim : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soty_record_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

TEST_F(RecordSim, WritesOneLogPerGameAndRefusesToOverwrite) {
  const fs::path out = dir_ / "logs";
  const std::string args = "sim --games 3 --minutes 0.25 --seed 9 --out " + out.string();
  AppRun r = Record(args, dir_);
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
  const std::string first = Bytes(out / "game-000.h5");

  // Again without --overwrite: refused before playing, nothing touched.
  r = Record(args, dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("game-000.h5 exists"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(Bytes(out / "game-000.h5"), first);

  // With --overwrite: the same seed gives the same bytes; so does another process elsewhere.
  r = Record(args + " --overwrite", dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Bytes(out / "game-000.h5"), first);
  const fs::path other = dir_ / "other";
  r = Record("sim --games 1 --minutes 0.25 --seed 9 --out " + other.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(Bytes(other / "game-000.h5"), first);
  // Another seed, another game.
  r = Record("sim --games 1 --minutes 0.25 --seed 10 --overwrite --out " + other.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(Bytes(other / "game-000.h5"), first);
}

TEST_F(RecordSim, LogsAreReadableByH5py) {
  const fs::path out = dir_ / "logs";
  ASSERT_EQ(Record("sim --games 1 --minutes 0.1 --field vss3v3 --out " + out.string(), dir_).code,
            0);
  const fs::path script = dir_ / "check.py";
  std::ofstream(script) << "import h5py, numpy, sys\n"
                           "f = h5py.File(sys.argv[1], 'r')\n"
                           "n = f['time'].shape[0]\n"
                           "assert n == 360, n\n"
                           "assert f['robots'].shape == (n, 2, 3), f['robots'].shape\n"
                           "assert f['action'].shape == (n, 2)\n"
                           "a = numpy.asarray(f['action'])\n"
                           "assert ((a >= 1) & (a <= 6)).all()\n"
                           "x = numpy.asarray(f['robots'])[:, :, 0]\n"
                           "assert (abs(x) <= 0.75 + 0.10).all()\n"
                           "print('ok')\n";
  const std::string cmd = std::string(SOTY_PYTHON " ") + script.string() + " " +
                          (out / "game-000.h5").string() + " >" + (dir_ / "py.txt").string() +
                          " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(dir_ / "py.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
}

TEST_F(RecordSim, BadArgumentsExitTwoWithAMessage) {
  const std::string out = " --out " + (dir_ / "bad").string();
  for (const std::string& args :
       {"sim --games 0" + out, "sim --games -3" + out, "sim --minutes 0" + out,
        "sim --minutes abc" + out, "sim --field moon" + out, "sim --games 1 --bogus" + out,
        std::string("sim --games 1"), std::string("")}) {
    const AppRun r = Record(args, dir_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_FALSE(r.err.empty()) << args;
  }
  EXPECT_FALSE(fs::exists(dir_ / "bad"));
  const AppRun help = Record("sim --help", dir_);
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("--overwrite"), std::string::npos);
  EXPECT_NE(help.out.find("--minutes"), std::string::npos);
}

}  // namespace

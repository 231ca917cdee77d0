// A recorder killed with SIGKILL (issue 10): its log opens in every soty tool, which say it was
// cut and still use its frames; after `soty-record repair` plain h5py and h5dump open it too;
// nothing flushed before the kill is lost.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>

#include <gtest/gtest.h>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/io/gamelog.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr
};

// soty::test::Run with both streams in one, in the order written.
Result Shell(const std::string& cmd) {
  const soty::test::RunResult r = soty::test::Run(cmd + " 2>&1");
  return {r.code, r.out + r.err};
}

std::string App(const std::string& name) { return std::string(SOTY_BIN_DIR) + "/" + name; }

// Frames a SWMR reader sees in the live file now (0 while it cannot be read yet).
std::int64_t VisibleFrames(const std::string& path) {
  try {
    return soty::io::ReadGameLog(path).num_frames();
  } catch (const soty::Error&) {
    return 0;
  }
}

TEST(CutRecording, KilledRecorderLeavesALogEveryToolReads) {
  const std::string dir =
      (fs::temp_directory_path() / ("soty_cut_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  const std::string log = dir + "/logs/game-000.h5";

  // A 24-hour game (the longest soty-record takes): far longer than the test waits (the
  // recorder plays about 3,000 game seconds a wall second), so the kill always cuts it.
  const std::string bin = App("soty-record");
  const std::string out = dir + "/logs";
  const char* argv[] = {bin.c_str(), "-q", "sim", "--games", "1", "--minutes", "1440",
                        "--seed", "5", "--out", out.c_str(), nullptr};
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, bin.c_str(), nullptr, nullptr, const_cast<char**>(argv), environ), 0);
  // Wait (bounded) until frames have been flushed, then a little more: at least one more
  // flush interval (0.5 s) passes before the kill.
  std::int64_t seen = 0;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (seen == 0 && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (fs::exists(log)) seen = VisibleFrames(log);
  }
  ASSERT_GT(seen, 0) << "the recorder flushed nothing within 60 s";
  std::this_thread::sleep_for(std::chrono::milliseconds(1200));
  ASSERT_EQ(::kill(pid, SIGKILL), 0);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << "the game ended first";

  // soty reads it as of the last flush: everything seen before the kill is still there.
  const soty::io::GameLog cut = soty::io::ReadGameLog(log);
  EXPECT_TRUE(cut.cut);
  EXPECT_GE(cut.num_frames(), seen);

  // Plain HDF5 tools refuse it before the repair ("file is already open for write")...
  const std::string py = std::string(SOTY_PYTHON) + " -c \"import h5py; f = h5py.File('" + log +
                         "', 'r'); print(f['time'].shape[0])\"";
  EXPECT_NE(Shell(py).code, 0);
  // ... every soty tool opens it, says it was cut and uses its frames.
  for (const std::string& cmd :
       {App("soty-play") + " figures " + log + " --out-dir " + dir + "/fig",
        App("soty-label") + " auto " + log,
        App("soty-train") + " dataset " + log + " --out " + dir + "/ds.h5",
        App("soty-label") + " export " + log + " --csv " + dir + "/labels.csv"}) {
    const Result r = Shell(cmd);
    EXPECT_EQ(r.code, 0) << cmd << "\n" << r.out;
    EXPECT_NE(r.out.find("the recording was cut (no end event"), std::string::npos)
        << cmd << "\n" << r.out;
  }

  // One documented command, and h5py and h5dump open it; the frames are the same.
  const Result repair = Shell(App("soty-record") + " repair " + log);
  EXPECT_EQ(repair.code, 0) << repair.out;
  EXPECT_NE(repair.out.find("(cut: no end event)"), std::string::npos) << repair.out;
  const Result h5py = Shell(py);
  EXPECT_EQ(h5py.code, 0) << h5py.out;
  EXPECT_EQ(h5py.out, std::to_string(cut.num_frames()) + "\n");
  const Result dump = Shell("h5dump -H " + log + " >/dev/null");
  EXPECT_EQ(dump.code, 0) << dump.out;
  const soty::io::GameLog repaired = soty::io::ReadGameLog(log);
  EXPECT_EQ(repaired.num_frames(), cut.num_frames());
  EXPECT_EQ(repaired.time, cut.time);
  fs::remove_all(dir);
}

}  // namespace

// soty-record runs `sim` and `repair` without OpenCV and hands the subcommands that need it to
// soty-record-full (apps/record/main.cpp): what each program loads, that the hand-over keeps
// the arguments and the exit codes, and what happens when soty-record-full is missing.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/test_util.hpp"

namespace {

namespace fs = std::filesystem;
using soty::test::RunApp;
using soty::test::RunResult;
using soty::test::TempDir;

// The shared libraries the dynamic loader loads for the app (ldd's list, nothing run).
std::string LoadedLibraries(const std::string& app) {
  const RunResult r = RunApp(app, "", "env LD_TRACE_LOADED_OBJECTS=1");
  EXPECT_EQ(r.code, 0) << r.all();
  return r.out;
}

TEST(RecordExec, SimRecorderLoadsNoOpenCv) {
  const std::string light = LoadedLibraries("soty-record");
  EXPECT_NE(light.find("libhdf5"), std::string::npos) << light;
  EXPECT_NE(light.find("libbox2d"), std::string::npos) << light;
  EXPECT_EQ(light.find("libopencv"), std::string::npos) << light;
  const std::string full = LoadedLibraries("soty-record-full");
  EXPECT_NE(full.find("libopencv_videoio"), std::string::npos) << full;
}

TEST(RecordExec, SimGivesTheSameLogInBothPrograms) {
  const TempDir dir;
  for (const char* app : {"soty-record", "soty-record-full"}) {
    const RunResult r =
        RunApp(app, "-q sim --games 1 --minutes 0.2 --seed 3 --out '" + dir.Path(app) + "'");
    ASSERT_EQ(r.code, 0) << app << "\n" << r.all();
  }
  const std::string a = soty::test::ReadFile(dir.Path("soty-record") + "/game-000.h5");
  EXPECT_GT(a.size(), 1000u);
  EXPECT_EQ(a, soty::test::ReadFile(dir.Path("soty-record-full") + "/game-000.h5"));
}

TEST(RecordExec, OpenCvSubcommandsRunInTheFullProgram) {
  const TempDir dir;
  const std::string truth = dir.Path("truth.h5"), measured = dir.Path("measured.h5");
  // Parsed by soty-record itself: its help and its flag errors.
  const RunResult help = RunApp("soty-record", "compare --help");
  EXPECT_EQ(help.code, 0) << help.all();
  EXPECT_NE(help.out.find("TRUTH MEASURED"), std::string::npos) << help.out;
  const RunResult bad = RunApp("soty-record", "compare '" + truth + "'");
  EXPECT_EQ(bad.code, 2) << bad.all();
  // Run by soty-record-full with the same arguments: its bad-input exit and message.
  const RunResult r = RunApp("soty-record", "compare '" + truth + "' '" + measured + "'");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("no such file"), std::string::npos) << r.all();
  EXPECT_NE(r.err.find(dir.dir().string()), std::string::npos) << r.all();
}

TEST(RecordExec, WithoutTheFullProgramBesideItExitsTwoNamingIt) {
  const TempDir dir;
  const fs::path lonely = dir.dir() / "soty-record";
  fs::copy_file(fs::path(SOTY_BIN_DIR) / "soty-record", lonely);
  const RunResult r = soty::test::Run("'" + lonely.string() + "' compare a.h5 b.h5");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find((dir.dir() / "soty-record-full").string() + ": cannot run it"),
            std::string::npos)
      << r.all();
  // sim needs nothing beside it.
  const RunResult sim =
      soty::test::Run("'" + lonely.string() + "' -q sim --games 1 --minutes 0.05 --seed 1 --out '" +
                      dir.Path("logs") + "'");
  EXPECT_EQ(sim.code, 0) << sim.all();
  EXPECT_TRUE(fs::exists(dir.Path("logs") + "/game-000.h5"));
}

}  // namespace

#pragma once
// Shared by tests/integration/vision_*_test.cpp: running soty-record, and a fixture with one
// short simulated game (the truth every video is rendered from).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>
#include <thread>

#include "common/test_util.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/vision/calibrate.hpp"
#include "soty/vision/calibration.hpp"
#include "soty/vision/record.hpp"

namespace vision_test {

namespace fs = std::filesystem;
using soty::io::GameLog;
using soty::io::ReadGameLog;

struct AppRun {
  int code = -1;
  std::string out, err;
};

// soty::test::RunApp (tests/common) with its result as AppRun; `dir` is not used (kept for
// the callers' shape).
inline AppRun RunApp(const std::string& app, const std::string& args, const fs::path& /*dir*/,
                     const std::string& env = "") {
  const soty::test::RunResult r = soty::test::RunApp(app, args, env);
  return AppRun{r.code, r.out, r.err};
}

class Vision : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("soty_vision_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // One short simulated game (6 s): the truth every video is rendered from.
    const AppRun r = RunApp("soty-record", "sim --games 1 --minutes 0.1 --seed 5 --out " +
                                            (dir_ / "sim").string(),
                         dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    game_ = (dir_ / "sim" / "game-000.h5").string();
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  // Renders `flags`, reads the video back, returns the measured report.
  static soty::vision::AccuracyReport RenderAndRead(const std::string& name,
                                                    const std::string& flags) {
    const fs::path v = dir_ / (name + ".avi"), cal = dir_ / (name + ".yaml"),
                   truth = dir_ / (name + ".truth.h5"), out = dir_ / (name + ".h5");
    AppRun r = RunApp("soty-record",
                   "render " + game_ + " --out " + v.string() + " --calibration-out " +
                       cal.string() + " --truth-out " + truth.string() + " " + flags,
                   dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    r = RunApp("soty-record", "video " + v.string() + " --calibration " + cal.string() + " --out " +
                               out.string(),
            dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    const GameLog t = ReadGameLog(truth.string());
    const GameLog m = ReadGameLog(out.string());
    EXPECT_EQ(m.header.source, "video");
    EXPECT_EQ(m.num_frames(), t.num_frames());
    // Times from the video's own timestamps: the frame period of the log it was made from.
    for (std::int64_t i = 1; i < m.num_frames(); ++i)
      EXPECT_NEAR(m.time[i] - m.time[i - 1], t.time[i] - t.time[i - 1], 1e-3) << i;
    return soty::vision::CompareToTruth(t, m);
  }

  static void ExpectMeetsTheNumbers(const soty::vision::AccuracyReport& a) {
    constexpr double kDeg = std::numbers::pi / 180.0;
    EXPECT_GT(a.frames, 100);
    EXPECT_LE(a.position_median, 0.003);
    EXPECT_LE(a.position_p99, 0.010);
    EXPECT_LE(a.heading_median, 1.0 * kDeg);
    EXPECT_LE(a.heading_p99, 3.0 * kDeg);
    EXPECT_GE(a.found_ratio(), 0.995) << a.found << " of " << a.visible;
    EXPECT_EQ(a.swaps, 0);
    std::printf("position median %.2f mm p99 %.2f mm, heading median %.3f p99 %.3f deg, "
                "found %lld/%lld, false %lld\n",
                1e3 * a.position_median, 1e3 * a.position_p99, a.heading_median / kDeg,
                a.heading_p99 / kDeg, static_cast<long long>(a.found),
                static_cast<long long>(a.visible), static_cast<long long>(a.false_found));
  }

  static inline fs::path dir_;
  static inline std::string game_;
};


}  // namespace vision_test

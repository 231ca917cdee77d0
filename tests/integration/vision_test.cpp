// soty-record render / video / compare / calibrate end to end: a simulated game rendered to
// overhead video under lighting and noise variants, read back, and measured against its truth
// (the accuracy numbers); bad input; the calibration window driven by a clicks file
// under Xvfb.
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

#include "soty/io/gamelog.hpp"
#include "soty/vision/calibrate.hpp"
#include "soty/vision/calibration.hpp"
#include "soty/vision/record.hpp"

namespace {

namespace fs = std::filesystem;
using soty::io::GameLog;
using soty::io::ReadGameLog;

struct AppRun {
  int code = -1;
  std::string out, err;
};

AppRun Run(const std::string& app, const std::string& args, const fs::path& dir,
           const std::string& env = "") {
  const fs::path out = dir / "stdout.txt", err = dir / "stderr.txt";
  const std::string cmd = env + std::string(SOTY_BIN_DIR "/") + app + " " + args + " >" +
                          out.string() + " 2>" + err.string();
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

class Vision : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("soty_vision_test_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    // One short simulated game (6 s): the truth every video is rendered from.
    const AppRun r = Run("soty-record", "sim --games 1 --minutes 0.1 --seed 5 --out " +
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
    AppRun r = Run("soty-record",
                   "render " + game_ + " --out " + v.string() + " --calibration-out " +
                       cal.string() + " --truth-out " + truth.string() + " " + flags,
                   dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    r = Run("soty-record", "video " + v.string() + " --calibration " + cal.string() + " --out " +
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

  static fs::path dir_;
  static std::string game_;
};

fs::path Vision::dir_;
std::string Vision::game_;

TEST_F(Vision, CleanLosslessVideoMeetsTheNumbers) {
  ExpectMeetsTheNumbers(RenderAndRead("clean", "--codec ffv1 --duration 3"));
}

TEST_F(Vision, UnevenLightNoiseBlurAndJpegMeetTheNumbers) {
  ExpectMeetsTheNumbers(RenderAndRead(
      "harsh", "--vignetting 0.4 --gradient 0.2 --flicker 0.15 --noise 4 --exposure 0.008 "
               "--quality 80 --seed 3 --start 2 --duration 3"));
}

TEST_F(Vision, TiltedCameraWithLensDistortionMeetsTheNumbers) {
  ExpectMeetsTheNumbers(RenderAndRead(
      "tilted", "--tilt 20 --camera-height 1.8 --k1 -0.12 --k2 0.02 --noise 2 --duration 3"));
}

TEST_F(Vision, VideoErrorsNameTheFileAndExit2) {
  const fs::path cal = dir_ / "e.yaml", v = dir_ / "e.avi";
  ASSERT_EQ(Run("soty-record",
                "render " + game_ + " --out " + v.string() + " --calibration-out " + cal.string() +
                    " --duration 0.5 --width 320 --height 240",
                dir_)
                .code,
            0);
  // A video that cannot be opened.
  std::ofstream(dir_ / "junk.avi") << "not a video";
  AppRun r = Run("soty-record", "video " + (dir_ / "junk.avi").string() + " --calibration " +
                                    cal.string() + " --out " + (dir_ / "x.h5").string(),
                 dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("junk.avi"), std::string::npos) << r.err;
  // A calibration for another resolution.
  const fs::path cal640 = dir_ / "e640.yaml";
  ASSERT_EQ(Run("soty-record", "render " + game_ + " --out " + (dir_ / "e640.avi").string() +
                                   " --calibration-out " + cal640.string() + " --duration 0.2",
                dir_)
                .code,
            0);
  r = Run("soty-record", "video " + v.string() + " --calibration " + cal640.string() + " --out " +
                             (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("camera.image_width"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("e640.yaml"), std::string::npos) << r.err;
  // A corrupt YAML.
  std::ofstream(dir_ / "bad.yaml") << "format: [unclosed\n  : : :\n";
  r = Run("soty-record", "video " + v.string() + " --calibration " + (dir_ / "bad.yaml").string() +
                             " --out " + (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  // A missing colour class: the layout's ball colour removed from the classes.
  {
    std::string text;
    {
      std::ifstream in(cal);
      text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t at = text.find("name: orange");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 12, "name: brown");
    std::ofstream(dir_ / "noball.yaml") << text;
  }
  r = Run("soty-record", "video " + v.string() + " --calibration " +
                             (dir_ / "noball.yaml").string() + " --out " + (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("layout.ball_colour"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("orange"), std::string::npos) << r.err;
  // A camera that cannot be opened.
  r = Run("soty-record", "video --camera 97 --calibration " + cal.string() + " --out " +
                             (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("camera 97"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
}

TEST_F(Vision, FramesWithNothingFoundAreWarningsAndNotObserved) {
  // A video of an empty, dark field: every frame is a warning, the log says not observed.
  const fs::path cal = dir_ / "dark.yaml", v = dir_ / "dark.avi", out = dir_ / "dark.h5";
  ASSERT_EQ(Run("soty-record", "render " + game_ + " --out " + v.string() +
                                   " --calibration-out " + cal.string() + " --duration 0.3",
                dir_)
                .code,
            0);
  // Every class needs more light than a frame can have.
  std::string text;
  {
    std::ifstream in(cal);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (std::size_t at = 0; (at = text.find("min_brightness: ", at)) != std::string::npos;) {
    const std::size_t end = text.find('\n', at);
    text.replace(at, end - at, "min_brightness: 254.");
    at += 10;
  }
  std::ofstream(cal) << text;
  const AppRun r = Run("soty-record", "video " + v.string() + " --calibration " + cal.string() +
                                          " --out " + out.string(),
                       dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: "), std::string::npos);
  EXPECT_NE(r.err.find("nothing found"), std::string::npos) << r.err;
  const GameLog m = ReadGameLog(out.string());
  ASSERT_GT(m.num_frames(), 0);
  for (std::int64_t i = 0; i < m.num_frames(); ++i) {
    EXPECT_FALSE(m.BallObserved(i));
    EXPECT_FALSE(m.RobotObserved(i, 0));
  }
}

// Starts Xvfb on a free display for the test; stops it after.
class Xvfb {
 public:
  Xvfb() {
    for (int d = 90; d < 140 && pid_ < 0; ++d) {
      if (fs::exists("/tmp/.X" + std::to_string(d) + "-lock")) continue;
      const pid_t p = fork();
      if (p == 0) {
        const std::string disp = ":" + std::to_string(d);
        std::freopen("/dev/null", "w", stderr);
        execlp("Xvfb", "Xvfb", disp.c_str(), "-screen", "0", "1024x768x24", "-nolisten", "tcp",
               static_cast<char*>(nullptr));
        _exit(127);
      }
      for (int i = 0; i < 100; ++i) {
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
        if (fs::exists("/tmp/.X11-unix/X" + std::to_string(d))) {
          pid_ = p;
          display_ = ":" + std::to_string(d);
          break;
        }
        int status = 0;
        if (waitpid(p, &status, WNOHANG) == p) break;  // that display was taken: try the next
      }
      if (pid_ < 0) {
        kill(p, SIGTERM);
        waitpid(p, nullptr, 0);
      }
    }
  }
  ~Xvfb() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
  }
  const std::string& display() const { return display_; }

 private:
  pid_t pid_ = -1;
  std::string display_;
};

TEST_F(Vision, CalibrationWindowDrivenByAClicksFileUnderXvfb) {
  // A rendered frame with known truth: click where the true camera shows each mark and patch.
  const fs::path v = dir_ / "cal.avi", truth_cal = dir_ / "cal-truth.yaml",
                 truth = dir_ / "cal.truth.h5";
  ASSERT_EQ(Run("soty-record", "render " + game_ + " --out " + v.string() + " --calibration-out " +
                                   truth_cal.string() + " --truth-out " + truth.string() +
                                   " --codec ffv1 --tilt 10 --duration 0.2",
                dir_)
                .code,
            0);
  const soty::vision::Calibration tc = soty::vision::ReadCalibration(truth_cal.string());
  const GameLog t = ReadGameLog(truth.string());
  std::ofstream clicks(dir_ / "clicks.txt");
  clicks << "# field marks, in the window's order\n";
  for (const auto& m : soty::vision::CalibrationMarks(tc.field)) {
    soty::Vec2 px;
    ASSERT_TRUE(tc.camera.Project({m.at.x, m.at.y, 0.0}, &px));
    clicks << px.x << " " << px.y << "  # " << m.name << "\n";
  }
  // Colour samples: the ball, team 0's patch, team 1's patch, the id patch of id 0.
  auto patch = [&](int k, soty::Vec2 offset) {
    const soty::Pose& p = t.robot(0, k);
    const soty::Vec2 c = p.position + soty::Rotate(offset, p.heading);
    soty::Vec2 px;
    tc.camera.Project({c.x, c.y, tc.layout.robot_height}, &px);
    return px;
  };
  soty::Vec2 ball;
  tc.camera.Project({t.ball[0].x, t.ball[0].y, tc.layout.ball_radius}, &ball);
  const int k0 = t.RobotIndex(0, 0), k1 = t.RobotIndex(1, 0);
  for (soty::Vec2 px : {ball, patch(k0, tc.layout.team_offset), patch(k1, tc.layout.team_offset),
                        patch(k0, tc.layout.id_offset)})
    clicks << px.x << " " << px.y << "\n";
  clicks.close();

  Xvfb x;
  ASSERT_FALSE(x.display().empty()) << "no free display for Xvfb";
  const fs::path cal = dir_ / "clicked.yaml", shot = dir_ / "calibrate.png";
  const double f = tc.camera.fx;
  AppRun r = Run("soty-record",
                 "calibrate " + v.string() + " --out " + cal.string() + " --clicks " +
                     (dir_ / "clicks.txt").string() + " --screenshot " + shot.string() +
                     " --focal " + std::to_string(f),
                 dir_, "DISPLAY=" + x.display() + " ");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("11 field marks"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(shot));
  // The clicked calibration puts the field where the true one does, to a fraction of a pixel.
  const soty::vision::Calibration cc = soty::vision::ReadCalibration(cal.string());
  for (double xx : {-0.6, 0.0, 0.6})
    for (double yy : {-0.4, 0.0, 0.4}) {
      soty::Vec2 a, b;
      tc.camera.BackProject({320 + xx * 400, 240 + yy * 400}, 0.075, &a);
      cc.camera.BackProject({320 + xx * 400, 240 + yy * 400}, 0.075, &b);
      EXPECT_LT(soty::Distance(a, b), 0.003) << xx << " " << yy;
    }
  EXPECT_EQ(cc.classes.size(), 4u);
  // And it reads the video as well as the exact calibration does.
  r = Run("soty-record", "video " + v.string() + " --calibration " + cal.string() + " --out " +
                             (dir_ / "clicked.h5").string(),
          dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = soty::vision::CompareToTruth(t, ReadGameLog((dir_ / "clicked.h5").string()));
  EXPECT_GE(a.found_ratio(), 0.995);
  EXPECT_LE(a.position_median, 0.003);
  // A clicks file that stops early is an error naming it.
  std::ofstream(dir_ / "short.txt") << "10 10\nskip\n";
  r = Run("soty-record",
          "calibrate " + v.string() + " --out " + (dir_ / "short.yaml").string() + " --clicks " +
              (dir_ / "short.txt").string(),
          dir_, "DISPLAY=" + x.display() + " ");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("short.txt"), std::string::npos) << r.err;
}

}  // namespace

// soty-record calibrate: the window driven by a clicks file under Xvfb (headless), the
// clicked calibration against the renderer's exact one.
#include "vision_test_util.hpp"

#include <algorithm>
#include <csignal>

namespace vision_test {
namespace {

// True when an Xvfb program is on PATH (scripts/install-deps.sh installs it; CI has it).
bool HaveXvfb() {
  const char* path = std::getenv("PATH");
  std::string dirs = path ? path : "";
  for (std::size_t start = 0; start <= dirs.size();) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const fs::path p = fs::path(dirs.substr(start, end - start)) / "Xvfb";
    if (::access(p.c_str(), X_OK) == 0) return true;
    start = end + 1;
  }
  return false;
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
  // Skipped only where Xvfb is not installed; one that is installed and fails to start fails.
  if (!HaveXvfb()) GTEST_SKIP() << "Xvfb is not installed (scripts/install-deps.sh installs it)";
  // A rendered frame with known truth: click where the true camera shows each mark and patch.
  const fs::path v = dir_ / "cal.avi", truth_cal = dir_ / "cal-truth.yaml",
                 truth = dir_ / "cal.truth.h5";
  ASSERT_EQ(RunApp("soty-record",
                   "render " + game_ + " --out " + v.string() + " --calibration-out " +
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
  AppRun r = RunApp("soty-record",
                    "calibrate " + v.string() + " --out " + cal.string() + " --clicks " +
                        (dir_ / "clicks.txt").string() + " --screenshot " + shot.string() +
                        " --focal " + std::to_string(f),
                    dir_, "DISPLAY=" + x.display() + " ");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("11 field marks"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::exists(shot));
  // docs/img/calibrate-window.png is this screenshot:
  // SOTY_VISION_SCREENSHOT=docs/img/calibrate-window.png build/bin/test_vision_calibrate_test
  if (const char* keep = std::getenv("SOTY_VISION_SCREENSHOT"))
    fs::copy_file(shot, keep, fs::copy_options::overwrite_existing);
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
  r = RunApp("soty-record",
             "video " + v.string() + " --calibration " + cal.string() + " --out " +
                 (dir_ / "clicked.h5").string(),
             dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto a = soty::vision::CompareToTruth(t, ReadGameLog((dir_ / "clicked.h5").string()));
  EXPECT_GE(a.found_ratio(), 0.995);
  EXPECT_LE(a.position_median, 0.003);
  // The same clicks fitted as another field's marks: refused, exit 2, naming the error and
  // the field preset that fits; nothing written.
  r = RunApp("soty-record",
             "calibrate " + v.string() + " --out " + (dir_ / "wrong.yaml").string() + " --clicks " +
                 (dir_ / "clicks.txt").string() + " --field vss3v3 --focal " + std::to_string(f),
             dir_, "DISPLAY=" + x.display() + " ");
  EXPECT_EQ(r.code, 2) << r.out;
  EXPECT_NE(r.err.find("do not fit a vss3v3 field: reprojection error"), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("--field mirosot96"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "wrong.yaml"));
  // A clicks file that stops early is an error naming it.
  std::ofstream(dir_ / "short.txt") << "10 10\nskip\n";
  r = RunApp("soty-record",
             "calibrate " + v.string() + " --out " + (dir_ / "short.yaml").string() + " --clicks " +
                 (dir_ / "short.txt").string(),
             dir_, "DISPLAY=" + x.display() + " ");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("short.txt"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vision_test

// soty-play host with an overhead camera as its vision (the paper's vision-based scheme,
// camera to commands on one machine), headless: a simulated game rendered to a short video,
// the video as a stand-in camera (--video, paced at its frame rate), R's 3-byte command frames
// caught on --rf-udp, the live log against the renderer's truth.
#include <algorithm>
#include <cmath>
#include <vector>

#include "common/test_util.hpp"
#include "host_fixture.hpp"

namespace {

using soty::test::RunApp;

// The frame of `truth` (index) whose time from the truth's start is nearest `t`, or -1 when
// none is within 1 ms.
std::int64_t FrameAt(const soty::io::GameLog& truth, double t) {
  const double want = truth.time[0] + t;
  const auto it = std::lower_bound(truth.time.begin(), truth.time.end(), want - 1e-3);
  if (it == truth.time.end() || std::abs(*it - want) > 1e-3) return -1;
  return it - truth.time.begin();
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

class HostCamera : public Host {
 protected:
  // A 6 s simulated game and `seconds` of it rendered at 640x480 (mild noise, JPEG).
  void Render(double seconds) {
    soty::test::RunResult r = RunApp(
        "soty-record", "sim --games 1 --minutes 0.1 --seed 5 --out " + (dir_ / "sim").string());
    ASSERT_EQ(r.code, 0) << r.all();
    r = RunApp("soty-record", "render " + (dir_ / "sim" / "game-000.h5").string() + " --out " +
                                  video_ + " --calibration-out " + cal_ + " --truth-out " +
                                  truth_ + " --noise 2 --duration " + std::to_string(seconds));
    ASSERT_EQ(r.code, 0) << r.all();
  }
  void SetUp() override {
    Host::SetUp();
    video_ = (dir_ / "game.avi").string();
    cal_ = (dir_ / "cal.yaml").string();
    truth_ = (dir_ / "truth.h5").string();
  }
  std::string video_, cal_, truth_;
};

TEST_F(HostCamera, VideoToCommandsPacedAtItsFrameRate) {
  ASSERT_NO_FATAL_FAILURE(Render(3.0));
  const soty::io::GameLog truth = soty::io::ReadGameLog(truth_);
  const std::int64_t n = truth.num_frames();
  ASSERT_GT(n, 100);

  soty::net::UdpSocket rf_rx = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  const fs::path live = dir_ / "live.h5", stats = dir_ / "stats.json";
  // R is the blue robot 0 (team 0 of the simulated log), O the yellow robot 0.
  Process host({kPlay, "host", "--video", video_, "--calibration", cal_, "--team", "blue",
                "--defend", "-x", "--robot", "0", "--opponent", "0", "--rf-udp",
                Local(rf_rx.local_port()), "--record", live.string(), "--stats-json",
                stats.string()},
               dir_ / "host.txt");
  // Catch R's command frames while the host plays the video (3 s of it, paced).
  soty::host::SerialFrameParser parser;
  std::vector<soty::host::ReceivedFrame> frames;
  std::vector<std::uint8_t> buf(64);
  const auto end = std::chrono::steady_clock::now() + 60s;
  while (std::chrono::steady_clock::now() < end && !fs::exists(stats)) {
    if (auto d = rf_rx.Receive(buf, 20ms))
      for (std::size_t i = 0; i < d->size; ++i)
        if (auto f = parser.Push(buf[i])) frames.push_back(*f);
  }
  ASSERT_EQ(host.Wait(30s), 0) << Slurp(dir_ / "host.txt");
  while (auto d = rf_rx.Receive(buf, 1ms))
    for (std::size_t i = 0; i < d->size; ++i)
      if (auto f = parser.Push(buf[i])) frames.push_back(*f);
  const std::string out = Slurp(dir_ / "host.txt");
  EXPECT_NE(out.find("game.avi ended after " + std::to_string(n) + " frames"), std::string::npos)
      << out;

  const nlohmann::json s = ReadJson(stats);
  // Every video frame was one frame of vision; R and the ball are in nearly all of them.
  EXPECT_EQ(s["datagrams"].get<long long>(), n);
  const long long decided = s["frames"].get<long long>();
  EXPECT_GE(decided, n * 99 / 100) << s.dump();
  EXPECT_EQ(decided + s["no_robot"].get<long long>() + s["no_ball"].get<long long>(), n);
  EXPECT_EQ(s["malformed"].get<long long>(), 0);
  // Paced as a camera would deliver the frames: not faster than the video's own clock.
  const double video_seconds = truth.time[static_cast<std::size_t>(n - 1)] - truth.time[0];
  EXPECT_GE(s["wall_seconds"].get<double>(), 0.95 * video_seconds) << s.dump();

  // A command frame for R every decided frame (and the stops at the end), none malformed.
  EXPECT_EQ(parser.bad_frames(), 0);
  EXPECT_GE(static_cast<long long>(frames.size()), decided);
  int moving = 0;
  for (const soty::host::ReceivedFrame& f : frames) {
    EXPECT_EQ(f.robot_id, 0);
    if (soty::link::Decode(truth.header.field, f.packet).velocity_level > 0) ++moving;
  }
  EXPECT_GT(moving, decided / 2) << "R should be driving most of the time";

  // The live log: source video, the video's own times, the poses the camera saw.
  const soty::io::GameLog log = soty::io::ReadGameLog(live.string());
  EXPECT_EQ(log.header.source, "video");
  EXPECT_EQ(log.header.field.name, "mirosot96");  // the calibration's field, not --field's
  ASSERT_EQ(log.num_frames(), decided);
  ASSERT_EQ(log.header.num_robots(), 2);
  std::vector<double> errors;
  std::int64_t matched = 0;
  for (std::int64_t j = 0; j < log.num_frames(); ++j) {
    const auto u = static_cast<std::size_t>(j);
    EXPECT_GE(log.action[2 * u], 1) << "R's action at frame " << j;
    const std::int64_t i = FrameAt(truth, log.time[u]);
    if (i < 0) continue;
    ++matched;
    errors.push_back(soty::Distance(log.ball[u], truth.ball[static_cast<std::size_t>(i)]));
    errors.push_back(soty::Distance(log.robot(j, 0).position, truth.robot(i, 0).position));
    if (log.RobotObserved(j, 1))
      errors.push_back(soty::Distance(log.robot(j, 1).position, truth.robot(i, 1).position));
  }
  EXPECT_GE(matched, log.num_frames() * 99 / 100);
  EXPECT_LE(Quantile(errors, 0.5), 0.003);
  EXPECT_LE(Quantile(errors, 0.99), 0.010);
}

TEST_F(HostCamera, BadVideoOrCalibrationExit2NamingTheFile) {
  ASSERT_NO_FATAL_FAILURE(Render(0.2));
  const std::string common = " --team blue --defend -x --duration 5";
  // No such video.
  soty::test::RunResult r =
      RunApp("soty-play", "host --video " + (dir_ / "nope.avi").string() + " --calibration " +
                              cal_ + common);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("nope.avi"), std::string::npos) << r.err;
  // Not a video.
  soty::test::WriteFile(dir_ / "junk.avi", "not a video");
  r = RunApp("soty-play",
             "host --video " + (dir_ / "junk.avi").string() + " --calibration " + cal_ + common);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("junk.avi"), std::string::npos) << r.err;
  // A calibration for another resolution.
  const std::string small = (dir_ / "small.yaml").string();
  r = RunApp("soty-record", "render " + (dir_ / "sim" / "game-000.h5").string() + " --out " +
                                (dir_ / "small.avi").string() + " --calibration-out " + small +
                                " --duration 0.1 --width 320 --height 240");
  ASSERT_EQ(r.code, 0) << r.all();
  r = RunApp("soty-play", "host --video " + video_ + " --calibration " + small + common);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("small.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("camera.image_width"), std::string::npos) << r.err;
  // A team colour the host cannot tell R's team by.
  {
    std::string text = soty::test::ReadFile(cal_);
    const std::size_t at = text.find("yellow");
    ASSERT_NE(at, std::string::npos);
    // Rename the class and every mention of it (the layout's team colour).
    for (std::size_t p = text.find("yellow"); p != std::string::npos; p = text.find("yellow", p))
      text.replace(p, 6, "golden");
    soty::test::WriteFile(dir_ / "golden.yaml", text);
  }
  r = RunApp("soty-play", "host --video " + video_ + " --calibration " +
                              (dir_ / "golden.yaml").string() + common);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("golden.yaml"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("layout.team_colours"), std::string::npos) << r.err;
  // A field other than the calibration's.
  r = RunApp("soty-play",
             "host --video " + video_ + " --calibration " + cal_ + " --field vss3v3" + common);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("field.name"), std::string::npos) << r.err;
  // Usage: --calibration without a camera.
  r = RunApp("soty-play", "host --calibration " + cal_ + common);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("--camera or --video"), std::string::npos) << r.err;
}

}  // namespace

// The match host end to end over loopback UDP (127.0.0.1 only; nothing leaves the machine):
// `soty-play serve` as the simulator, `soty-play host` playing against it. Every process has
// a --duration and is killed if it overruns, so the tests stop by themselves. No speed is
// asserted (the latency figures go in bench/ and docs/host.md).
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "soty/host/serial.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/link/command.hpp"
#include "soty/net/firasim.hpp"
#include "soty/net/udp.hpp"
#include "soty/net/vssref.hpp"

#include "host_fixture.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// R against soty-play serve, O standing still off the ball's way (the test places it with a
// Replacement; no host drives it): R goes to the ball and puts it into O's goal; its live log
// goes through soty-label auto and soty-train dataset unchanged.
TEST_F(Host, ScoresAgainstServeAndItsLogFeedsThePipeline) {
  const std::uint16_t vision = FreePort(), commands = FreePort();
  soty::net::UdpSocket watch = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  Process serve({kPlay, "serve", "--vision", Local(vision), "--vision", Local(watch.local_port()),
                 "--commands", Local(commands), "--blue", "1", "--yellow", "1", "--duration", "60"},
                dir_ / "serve.txt");
  {
    // Place O until the test's own copy of the vision shows it there.
    soty::net::TeamPacket p;
    p.has_replacement = true;
    soty::net::RobotPlacement o;
    o.position = {0, 0.35, 0.5, -90.0, 0, 0, 0};  // degrees
    o.yellow = true;
    p.robots.push_back(o);
    soty::net::UdpSocket tx;
    std::vector<std::uint8_t> buf(soty::net::kMaxDatagram + 1);
    bool placed = false;
    for (int i = 0; i < 300 && !placed; ++i) {
      tx.SendTo({"127.0.0.1", commands}, soty::net::EncodeTeamPacket(p));
      if (auto d = watch.Receive(buf, 100ms))
        if (auto e = soty::net::DecodeEnvironment(std::span(buf.data(), d->size)))
          placed = !e->yellow.empty() && std::abs(e->yellow[0].y - 0.5) < 1e-3;
    }
    ASSERT_TRUE(placed) << Slurp(dir_ / "serve.txt");
  }
  const fs::path log = dir_ / "live.h5", stats = dir_ / "stats.json";
  Process host(
      {kPlay, "host", "--vision", Local(vision), "--commands", Local(commands), "--team", "blue",
       "--defend=-x", "--record", log.string(), "--duration", "25", "--stats-json", stats.string()},
      dir_ / "host.txt");
  // Stop as soon as the log shows a goal (it is readable while written), at the latest 25 s.
  const soty::FieldGeometry field = soty::FieldGeometry::Vss3v3();
  bool scored = false;
  for (int t = 0; t < 240 && !scored; ++t) {
    std::this_thread::sleep_for(100ms);
    if (!fs::exists(log)) continue;
    try {
      const soty::io::GameLog g = soty::io::ReadGameLog(log.string());
      for (const soty::Vec2& b : g.ball)
        if (b.x > field.HalfLength() + 0.0215 && std::abs(b.y) < 0.5 * field.goal_width)
          scored = true;
    } catch (const std::exception&) {
      // not flushed yet
    }
  }
  host.Signal(SIGINT);
  ASSERT_EQ(host.Wait(20s), 0) << Slurp(dir_ / "host.txt");
  serve.Signal(SIGTERM);
  ASSERT_EQ(serve.Wait(10s), 0) << Slurp(dir_ / "serve.txt");
  EXPECT_TRUE(scored) << Slurp(dir_ / "host.txt");

  const soty::io::GameLog g = soty::io::ReadGameLog(log.string());
  EXPECT_EQ(g.header.source, "udp");
  EXPECT_EQ(g.header.num_robots(), 2);
  EXPECT_NEAR(g.robot(0, 1).position.y, 0.5, 0.01);  // serve applied the replacement
  EXPECT_NEAR(g.robot(0, 1).heading, -0.5 * 3.14159265358979, 0.01);
  EXPECT_GT(g.num_frames(), 60);
  const nlohmann::json s = ReadJson(stats);
  EXPECT_EQ(s["frames"].get<long long>(), g.num_frames());
  EXPECT_EQ(s["latency_us"]["frames"].get<long long>(), g.num_frames());
  EXPECT_GT(s["latency_us"]["p50"].get<double>(), 0.0);
  EXPECT_EQ(s["malformed"].get<long long>(), 0);

  // The pipeline takes the live log as it takes a simulated one.
  const std::string label = std::string(SOTY_BIN_DIR "/soty-label auto ") + log.string() + " >" +
                            (dir_ / "label.txt").string() + " 2>&1";
  ASSERT_EQ(std::system(label.c_str()), 0) << Slurp(dir_ / "label.txt");
  const fs::path dataset = dir_ / "dataset.h5";
  const std::string train = std::string(SOTY_BIN_DIR "/soty-train dataset ") + log.string() +
                            " --out " + dataset.string() + " >" + (dir_ / "train.txt").string() +
                            " 2>&1";
  // A short live game may hold no intervention for the teacher to label; a dataset of no
  // rows is refused (issue 10) with that reason, after the log and its labels were read.
  const int train_status = std::system(train.c_str());
  const std::string train_out = Slurp(dir_ / "train.txt");
  if (train_status == 0) {
    EXPECT_TRUE(fs::exists(dataset));
  } else {
    EXPECT_NE(train_out.find("no rows: the labels hold no sweep_ball, block or none intervals"),
              std::string::npos)
        << train_out;
    EXPECT_FALSE(fs::exists(dataset));
  }
}

// The test is the simulator: it sends vision (with garbage between), watches the commands,
// goes silent, and stops the host with SIGTERM.
TEST_F(Host, FailSafesGarbageAndSignals) {
  soty::net::UdpSocket cmd_rx = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  soty::net::UdpSocket rf_rx = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  const std::uint16_t vision = FreePort();
  const fs::path log = dir_ / "live.h5", stats = dir_ / "stats.json";
  Process host({kPlay,         "host",
                "--vision",    Local(vision),
                "--commands",  Local(cmd_rx.local_port()),
                "--rf-udp",    Local(rf_rx.local_port()),
                "--team",      "yellow",
                "--defend=+x", "--robot",
                "1",           "--record",
                log.string(),  "--duration",
                "20",          "--stale-ms",
                "100",         "--stats-json",
                stats.string()},
               dir_ / "host.txt");
  soty::net::UdpSocket tx;
  const soty::net::Endpoint to{"127.0.0.1", vision};
  std::vector<std::uint8_t> buf(soty::net::kMaxDatagram + 1);
  std::mt19937 rng(5);
  long long junk = 0, oversized = 0;
  auto frame = [](int i) {
    soty::net::Environment e;
    e.step = static_cast<std::uint32_t>(16 * i);
    e.has_frame = true;
    e.has_ball = true;
    e.ball = {-0.2, 0.1, 0.0215, 0, 0, 0};
    e.yellow.push_back({1, 0.3, 0.0, 3.1, 0, 0, 0});
    e.blue.push_back({0, -0.5, 0.3, 0.0, 0, 0, 0});
    return soty::net::EncodeEnvironment(e);
  };
  // Drains the commands socket; returns the wheel commands seen.
  auto drain = [&](std::chrono::milliseconds for_how_long) {
    std::vector<soty::net::WheelCommand> got;
    const auto end = std::chrono::steady_clock::now() + for_how_long;
    while (std::chrono::steady_clock::now() < end) {
      if (auto d = cmd_rx.Receive(buf, 5ms)) {
        if (auto p = soty::net::DecodeTeamPacket(std::span(buf.data(), d->size)))
          for (const auto& c : p->commands) got.push_back(c);
      }
    }
    return got;
  };
  // Wait for the host to listen: before vision it already sends stops (stale).
  std::vector<soty::net::WheelCommand> early;
  for (int k = 0; k < 100 && early.empty(); ++k) early = drain(100ms);  // up to 10 s to start
  ASSERT_FALSE(early.empty()) << Slurp(dir_ / "host.txt");
  for (const auto& c : early) {
    EXPECT_EQ(c.wheel_left, 0.0);
    EXPECT_EQ(c.wheel_right, 0.0);
  }
  // One second of vision at 60 Hz, garbage in between.
  int i = 1;
  std::vector<soty::net::WheelCommand> playing;
  for (; i <= 60; ++i) {
    const std::vector<std::uint8_t> w = frame(i);
    tx.SendTo(to, w);
    std::vector<std::uint8_t> g(1 + rng() % 200);
    for (auto& b : g) b = static_cast<std::uint8_t>(rng());
    tx.SendTo(to, g);
    ++junk;
    tx.SendTo(to, std::span(w.data(), w.size() / 2));  // truncated
    ++junk;
    if (i % 10 == 0) {
      tx.SendTo(to, std::vector<std::uint8_t>(soty::net::kMaxDatagram + 100, 0x0a));
      ++oversized;
    }
    for (const auto& c : drain(16ms)) playing.push_back(c);
  }
  bool moved = false;
  for (const auto& c : playing) {
    EXPECT_TRUE(c.yellow);
    EXPECT_EQ(c.id, 1u);
    moved = moved || c.wheel_left != 0.0 || c.wheel_right != 0.0;
  }
  EXPECT_TRUE(moved) << "R never moved";
  // Silence: after stale-ms only stops go out.
  drain(150ms);
  const std::vector<soty::net::WheelCommand> silent = drain(400ms);
  ASSERT_FALSE(silent.empty());
  for (const auto& c : silent) {
    EXPECT_EQ(c.wheel_left, 0.0);
    EXPECT_EQ(c.wheel_right, 0.0);
  }
  // The RF bridge got valid frames for robot 1.
  soty::host::SerialFrameParser parser;
  int rf_frames = 0;
  while (auto d = rf_rx.Receive(buf, 1ms)) {
    EXPECT_EQ(d->size, static_cast<std::size_t>(soty::host::kSerialFrameSize));
    for (std::size_t k = 0; k < d->size; ++k)
      if (auto f = parser.Push(buf[k])) {
        EXPECT_EQ(f->robot_id, 1);
        ++rf_frames;
      }
  }
  EXPECT_GT(rf_frames, 30);
  EXPECT_EQ(parser.bad_frames(), 0);
  // SIGTERM: a stop goes out and the log closes.
  host.Signal(SIGTERM);
  const std::vector<soty::net::WheelCommand> last = drain(300ms);
  ASSERT_EQ(host.Wait(10s), 0) << Slurp(dir_ / "host.txt");
  ASSERT_FALSE(last.empty());
  EXPECT_EQ(last.back().wheel_left, 0.0);
  EXPECT_EQ(last.back().wheel_right, 0.0);
  const soty::io::GameLog g = soty::io::ReadGameLog(log.string());
  EXPECT_EQ(g.header.num_robots(), 2);
  const nlohmann::json s = ReadJson(stats);
  EXPECT_EQ(s["oversized"].get<long long>(), oversized);
  // Loopback does not lose datagrams here; a truncated copy may rarely still parse (then it
  // is a duplicate of its frame's step and counted `old`).
  EXPECT_EQ(s["malformed"].get<long long>() + s["old"].get<long long>(), junk);
  EXPECT_EQ(s["frames"].get<long long>(), 60);
  EXPECT_EQ(g.num_frames(), 60);
  EXPECT_GE(s["stale_periods"].get<long long>(), 2);
}

// --rf: the host writes serial frames to a pseudo-terminal; the test reads them back from the
// master side as a robot's radio would.
TEST_F(Host, SerialFramesFromTheHostThroughAPseudoTerminal) {
  const int master = posix_openpt(O_RDWR | O_NOCTTY);
  ASSERT_GE(master, 0);
  ASSERT_EQ(grantpt(master), 0);
  ASSERT_EQ(unlockpt(master), 0);
  const std::string slave = ptsname(master);
  const std::uint16_t vision = FreePort();
  Process host({kPlay, "host", "--vision", Local(vision), "--no-commands", "--rf", slave, "--baud",
                "57600", "--team", "blue", "--defend=-x", "--robot", "2", "--duration", "20"},
               dir_ / "host.txt");
  soty::net::UdpSocket tx;
  soty::host::SerialFrameParser parser;
  std::vector<soty::host::ReceivedFrame> frames;
  for (int i = 1; i <= 600 && frames.size() < 40; ++i) {
    soty::net::Environment e;
    e.step = static_cast<std::uint32_t>(16 * i);
    e.has_frame = true;
    e.has_ball = true;
    e.ball = {0.2, -0.1, 0.0215, 0, 0, 0};
    e.blue.push_back({2, -0.4, 0.2, 0.0, 0, 0, 0});
    tx.SendTo({"127.0.0.1", vision}, soty::net::EncodeEnvironment(e));
    pollfd pf{master, POLLIN, 0};
    while (poll(&pf, 1, 16) > 0) {
      std::uint8_t buf[256];
      const ssize_t n = read(master, buf, sizeof buf);
      if (n <= 0) break;
      for (ssize_t k = 0; k < n; ++k)
        if (auto f = parser.Push(buf[k])) frames.push_back(*f);
    }
  }
  host.Signal(SIGTERM);
  ASSERT_EQ(host.Wait(10s), 0) << Slurp(dir_ / "host.txt");
  close(master);
  ASSERT_GE(frames.size(), 40u) << Slurp(dir_ / "host.txt");
  EXPECT_EQ(parser.bad_frames(), 0);
  bool moving = false;
  for (const auto& f : frames) {
    EXPECT_EQ(f.robot_id, 2);
    const soty::link::RobotCommand c = soty::link::Decode(soty::FieldGeometry::Vss3v3(), f.packet);
    moving = moving || c.velocity_level > 0;
  }
  EXPECT_TRUE(moving);  // R was sent towards the ball, not only stops
}

TEST_F(Host, BadFlagsExitTwoNamingTheFlag) {
  auto run = [&](const std::string& args) {
    const std::string cmd = kPlay + " " + args + " >" + (dir_ / "out.txt").string() + " 2>&1";
    const int status = std::system(cmd.c_str());
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  };
  EXPECT_EQ(run("host --team red --defend=-x"), 2);
  EXPECT_EQ(run("host --team blue --defend=+y --duration 1"), 2);
  EXPECT_NE(Slurp(dir_ / "out.txt").find("--defend"), std::string::npos);
  EXPECT_EQ(run("host --team blue --defend=-x --vision nowhere:12"), 2);
  EXPECT_NE(Slurp(dir_ / "out.txt").find("--vision"), std::string::npos);
  EXPECT_EQ(run("host --team blue --defend=-x --vision 127.0.0.1:" + std::to_string(FreePort()) +
                " --rf /nonexistent/tty --duration 1"),
            2);
  EXPECT_NE(Slurp(dir_ / "out.txt").find("/nonexistent/tty"), std::string::npos);
  EXPECT_EQ(run("host --team blue --defend=-x --stale-ms 0"), 2);
  EXPECT_NE(Slurp(dir_ / "out.txt").find("--stale-ms"), std::string::npos);
  EXPECT_EQ(run("serve --blue 0 --yellow 0"), 2);
  // A port already taken: exit 2 naming the flag.
  soty::net::UdpSocket taken = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  EXPECT_EQ(run("host --team blue --defend=-x --duration 1 --vision " + Local(taken.local_port())),
            2);
  EXPECT_NE(Slurp(dir_ / "out.txt").find("--vision"), std::string::npos);
}

// soty-record udp: a vision feed recorded without playing.
TEST_F(Host, RecordUdpRecordsAFeedWithoutPlaying) {
  const std::uint16_t vision = FreePort(), commands = FreePort();
  soty::net::UdpSocket watch = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  Process serve({kPlay, "serve", "--vision", Local(vision), "--vision", Local(watch.local_port()),
                 "--commands", Local(commands), "--blue", "1", "--yellow", "1", "--duration", "30"},
                dir_ / "serve.txt");
  std::vector<std::uint8_t> buf(soty::net::kMaxDatagram + 1);
  ASSERT_TRUE(watch.Receive(buf, 20s)) << Slurp(dir_ / "serve.txt");  // serve is sending
  const fs::path log = dir_ / "feed.h5";
  Process rec({SOTY_BIN_DIR "/soty-record", "udp", "--vision", Local(vision), "--out", log.string(),
               "--duration", "3"},
              dir_ / "rec.txt");
  ASSERT_EQ(rec.Wait(20s), 0) << Slurp(dir_ / "rec.txt");
  serve.Signal(SIGTERM);
  ASSERT_EQ(serve.Wait(10s), 0);
  const soty::io::GameLog g = soty::io::ReadGameLog(log.string());
  EXPECT_EQ(g.header.source, "udp");
  EXPECT_EQ(g.header.num_robots(), 2);
  EXPECT_GT(g.num_frames(), 30);                    // about 180 at 60 Hz; fewer on a loaded machine
  for (std::int8_t a : g.action) EXPECT_EQ(a, -1);  // nobody's actions are known
  // serve's start: blue 0 at -0.25, yellow 0 at +0.25, still (nobody sends commands).
  EXPECT_NEAR(g.robot(g.num_frames() - 1, 0).position.x, -0.25, 1e-6);
  EXPECT_NEAR(g.robot(g.num_frames() - 1, 1).position.x, 0.25, 1e-6);
  EXPECT_NE(Slurp(dir_ / "rec.txt").find("recorded"), std::string::npos);
}

}  // namespace

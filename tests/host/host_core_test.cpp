// HostCore without sockets or clocks: garbage changes nothing, fail-safes, time from the
// packets' step, the referee's states and placements, the self-referee, the live log, frames
// from a camera (OnFrame) deciding as datagrams do.
#include <gtest/gtest.h>

#include "soty/rules/placement.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include "soty/core/error.hpp"
#include "soty/host/host.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/net/firasim.hpp"
#include "soty/net/vssref.hpp"

namespace soty::host {
namespace {

namespace fs = std::filesystem;

// Frame i of a scripted scene: R (blue 0) at -0.3 drifting, O (yellow 0) at +0.3, the ball
// rolling slowly; step 16 ms a frame as FIRASim.
net::Environment Scene(int i, bool with_r = true, bool with_ball = true) {
  net::Environment e;
  e.step = static_cast<std::uint32_t>(1000 + 16 * i);
  e.has_frame = true;
  e.has_ball = with_ball;
  e.ball = {0.1 + 0.002 * i, 0.05 - 0.001 * i, 0.0215, 0.12, -0.06, 0};
  if (with_r) e.blue.push_back({0, -0.3 + 0.001 * i, 0.1, 0.2, 0, 0, 0});
  e.blue.push_back({1, -0.6, -0.4, 0, 0, 0, 0});
  e.yellow.push_back({0, 0.3, -0.05 * std::sin(0.05 * i), 3.0, 0, 0, 0});
  return e;
}

std::vector<std::uint8_t> Wire(const net::Environment& e) {
  return net::EncodeEnvironment(e);
}

HostOptions Options() {
  HostOptions o;
  o.yellow = false;
  o.defend = Side::kNegX;
  o.robot = 0;
  o.opponent = 0;
  return o;
}

double Now(int i) {
  return 5000.0 + i / 60.0;
}

TEST(HostCore, GarbageTruncatedOversizedAndDuplicatesChangeNothing) {
  HostCore clean(Options()), noisy(Options());
  std::mt19937 rng(11);
  HostOutput a, b;
  long long junk_sent = 0;
  for (int i = 0; i < 240; ++i) {
    const std::vector<std::uint8_t> w = Wire(Scene(i));
    ASSERT_EQ(clean.OnVision(w, w.size(), Now(i), &a), Verdict::kFrame);
    // Before the frame: random bytes and an oversized datagram.
    std::vector<std::uint8_t> junk(1 + rng() % 300);
    for (auto& x : junk) x = static_cast<std::uint8_t>(rng());
    noisy.OnVision(junk, junk.size(), Now(i) - 0.001, &b);
    std::vector<std::uint8_t> big(net::kMaxDatagram, 0x12);
    EXPECT_EQ(noisy.OnVision(big, net::kMaxDatagram + 500, Now(i) - 0.0005, &b),
              Verdict::kOversized);
    junk_sent += 2;
    ASSERT_EQ(noisy.OnVision(w, w.size(), Now(i), &b), Verdict::kFrame);
    EXPECT_EQ(a.packet, b.packet) << "frame " << i;
    EXPECT_EQ(a.wheels, b.wheels) << "frame " << i;
    EXPECT_EQ(a.decision.action, b.decision.action) << "frame " << i;
    // After it: every truncation of it, and the frame again (a duplicate).
    for (std::size_t n = 0; n < w.size(); n += 7) {
      const Verdict v = noisy.OnVision(std::span(w.data(), n), n, Now(i) + 0.001, &b);
      EXPECT_TRUE(v == Verdict::kMalformed || v == Verdict::kOld) << n;
      ++junk_sent;
    }
    EXPECT_EQ(noisy.OnVision(w, w.size(), Now(i) + 0.002, &b), Verdict::kOld);
    ++junk_sent;
  }
  const HostCounters& c = noisy.counters();
  EXPECT_EQ(c.frames, 240);
  EXPECT_EQ(c.malformed + c.oversized + c.old, junk_sent);
  EXPECT_EQ(c.oversized, 240);
  EXPECT_GT(c.malformed, 240);
  EXPECT_GE(c.old, 240);  // the duplicates, and any truncation that still parsed
  EXPECT_EQ(clean.counters().malformed, 0);
}

TEST(HostCore, MissingRobotOrBallStopsTheRobot) {
  HostCore core(Options());
  HostOutput out;
  const auto w0 = Wire(Scene(0));
  ASSERT_EQ(core.OnVision(w0, w0.size(), Now(0), &out), Verdict::kFrame);
  const auto w1 = Wire(Scene(1, /*with_r=*/false));
  EXPECT_EQ(core.OnVision(w1, w1.size(), Now(1), &out), Verdict::kNoRobot);
  EXPECT_TRUE(out.stop);
  EXPECT_EQ(out.wheels.wheel_left, 0.0);
  EXPECT_EQ(out.wheels.wheel_right, 0.0);
  EXPECT_EQ(out.command.velocity_level, 0);
  const auto w2 = Wire(Scene(2, true, /*with_ball=*/false));
  EXPECT_EQ(core.OnVision(w2, w2.size(), Now(2), &out), Verdict::kNoBall);
  EXPECT_TRUE(out.stop);
  EXPECT_EQ(core.counters().stops, 2);
  const HostOutput s = core.Stop();
  EXPECT_TRUE(s.stop);
  EXPECT_EQ(s.wheels.wheel_left, 0.0);
  EXPECT_EQ(link::Decode(Options().field, s.packet).velocity_level, 0);
}

TEST(HostCore, TheRobotDrivesAtTheBallWithWheelSpeedsInRadiansPerSecond) {
  HostCore core(Options());
  HostOutput out;
  double fastest = 0;
  for (int i = 0; i < 60; ++i) {
    const auto w = Wire(Scene(i));
    ASSERT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
    fastest =
        std::max({fastest, std::abs(out.wheels.wheel_left), std::abs(out.wheels.wheel_right)});
  }
  EXPECT_GT(out.command.velocity_level, 0);
  EXPECT_GT(fastest, 1.0);                                // rad/s: it moves
  EXPECT_LE(fastest, Options().max_speed / 0.02 + 1e-9);  // never above level 7
}

TEST(HostCore, DeterministicAndLatencyCompensationLooksAhead) {
  HostOptions ahead = Options();
  ahead.latency_ms = 150;
  HostCore a(Options()), b(Options()), c(ahead);
  HostOutput oa, ob, oc;
  int differ = 0;
  for (int i = 0; i < 120; ++i) {
    net::Environment e = Scene(i);
    e.ball.x = -0.2 + 0.01 * i;  // 0.6 m/s along x
    const auto w = Wire(e);
    a.OnVision(w, w.size(), Now(i), &oa);
    b.OnVision(w, w.size(), Now(i) + 0.3, &ob);  // the receive clock does not matter
    c.OnVision(w, w.size(), Now(i), &oc);
    EXPECT_EQ(oa.packet, ob.packet);
    EXPECT_EQ(oa.wheels, ob.wheels);
    if (oa.packet != oc.packet) ++differ;
  }
  EXPECT_GT(differ, 10);  // aiming 150 ms ahead of a ball moving 0.6 m/s changes the commands
}

TEST(HostCore, AnswersTheLeagueRefereesFoulsWithSotysPlacement) {
  HostOptions o = Options();
  o.referee = net::Endpoint{"127.0.0.1", 10003};
  o.referee_def.placement_jitter = 0;
  o.referee_def.heading_jitter = 0;
  HostCore core(o);
  HostOutput out;
  const auto w = Wire(Scene(0));
  ASSERT_EQ(core.OnVision(w, w.size(), Now(0), &out), Verdict::kFrame);
  auto send = [&](net::Foul f, net::TeamColor c) {
    EXPECT_TRUE(core.OnReferee(net::EncodeRefereeCommand({f, c, 0, 1.0, 1}), &out));
    return out;
  };
  const rules::PlacementGeometry g;
  const FieldGeometry& f = o.field;
  // R (blue, defends -x) takes a penalty kick: just behind O's penalty mark (+x).
  HostOutput p = send(net::Foul::kPenaltyKick, net::TeamColor::kBlue);
  ASSERT_TRUE(p.placement);
  ASSERT_EQ(p.placement->robots.size(), 1u);
  EXPECT_NEAR(p.placement->robots[0].x, f.HalfLength() - f.penalty_mark - g.kickoff_distance, 1e-6);  // float on the wire
  EXPECT_NEAR(p.placement->robots[0].y, 0.0, 1e-6);
  // O's goal kick: R waits outside O's penalty area, not at its own goal.
  HostOutput k = send(net::Foul::kGoalKick, net::TeamColor::kYellow);
  ASSERT_TRUE(k.placement);
  EXPECT_GT(k.placement->robots[0].x, 0.0);
  EXPECT_FALSE(f.InPenaltyArea(Side::kPosX, {k.placement->robots[0].x, k.placement->robots[0].y}));
  // R's own free kick: behind the ball outside O's penalty area.
  HostOutput fk = send(net::Foul::kFreeKick, net::TeamColor::kBlue);
  ASSERT_TRUE(fk.placement);
  EXPECT_NEAR(fk.placement->robots[0].x,
              f.HalfLength() - f.penalty_area_depth - 0.1 - g.kickoff_distance, 1e-6);
  EXPECT_EQ(core.counters().placements, 3);
}

TEST(HostCore, VssRefereeStatesAndPlacements) {
  HostOptions o = Options();
  o.referee = net::Endpoint{"127.0.0.1", 10003};
  HostCore core(o);
  HostOutput out;
  auto frame = [&](int i) {
    const auto w = Wire(Scene(i));
    EXPECT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
    return out;
  };
  EXPECT_TRUE(frame(0).stop);  // no GAME_ON yet: R holds
  auto send = [&](net::Foul f, net::TeamColor c, int q = 0) {
    const auto bytes = net::EncodeRefereeCommand({f, c, q, 1.0, 1});
    EXPECT_TRUE(core.OnReferee(bytes, &out));
    return out;
  };
  HostOutput k = send(net::Foul::kKickoff, net::TeamColor::kBlue);
  ASSERT_TRUE(k.placement);
  EXPECT_EQ(k.placement->team, net::TeamColor::kBlue);
  ASSERT_EQ(k.placement->robots.size(), 1u);
  EXPECT_EQ(k.placement->robots[0].id, 0u);
  EXPECT_LT(k.placement->robots[0].x, 0.0);  // in R's half (R defends -x)
  EXPECT_TRUE(frame(1).stop);
  send(net::Foul::kGameOn, net::TeamColor::kNone);
  EXPECT_FALSE(frame(2).stop);
  send(net::Foul::kStop, net::TeamColor::kNone);
  EXPECT_TRUE(frame(3).stop);
  HostOutput fb = send(net::Foul::kFreeBall, net::TeamColor::kNone, 1);
  ASSERT_TRUE(fb.placement);
  EXPECT_GT(fb.placement->robots[0].y,
            0.0);  // quadrant 1 is +y; R on its own (-x) side of the spot
  EXPECT_TRUE(frame(4).stop);
  send(net::Foul::kGameOn, net::TeamColor::kNone);
  EXPECT_FALSE(frame(5).stop);
  const std::vector<std::uint8_t> junk = {0x08, 0x63};
  EXPECT_FALSE(core.OnReferee(junk, &out));
  EXPECT_FALSE(frame(6).stop);  // garbage from the referee changes nothing
  EXPECT_EQ(core.counters().referee_malformed, 1);
  EXPECT_EQ(core.counters().referee_commands, 5);
}

TEST(HostCore, SelfRefereePlacesKickoffsAndCountsGoals) {
  HostOptions o = Options();
  o.self_referee = true;
  o.referee_out = net::Endpoint{"127.0.0.1", 10003};
  HostCore core(o);
  HostOutput out;
  auto w = Wire(Scene(0));
  ASSERT_EQ(core.OnVision(w, w.size(), Now(0), &out), Verdict::kFrame);
  ASSERT_TRUE(out.replacement);  // the first kick-off
  ASSERT_TRUE(out.replacement->ball);
  EXPECT_NEAR(out.replacement->ball->x, 0.0, 1e-9);
  ASSERT_EQ(out.replacement->robots.size(), 2u);
  EXPECT_FALSE(out.replacement->robots[0].yellow);
  EXPECT_TRUE(out.replacement->robots[1].yellow);
  EXPECT_LT(out.replacement->robots[0].position.x, 0.0);
  EXPECT_GT(out.replacement->robots[1].position.x, 0.0);
  ASSERT_TRUE(out.referee_out);
  EXPECT_EQ(out.referee_out->foul, net::Foul::kKickoff);
  EXPECT_TRUE(out.stop);  // held after the placement
  int i = 1;
  bool game_on = false;
  for (; i < 60 && !game_on; ++i) {
    w = Wire(Scene(i));
    core.OnVision(w, w.size(), Now(i), &out);
    game_on = out.referee_out && out.referee_out->foul == net::Foul::kGameOn;
  }
  ASSERT_TRUE(game_on);
  EXPECT_FALSE(out.stop);
  // The ball in O's goal (+x): R scores, and the next frame places a kick-off for O.
  net::Environment g = Scene(i);
  g.ball.x = o.field.HalfLength() + 0.05;
  g.ball.y = 0.0;
  w = Wire(g);
  core.OnVision(w, w.size(), Now(i), &out);
  EXPECT_EQ(core.score()[0], 1);
  EXPECT_EQ(core.score()[1], 0);
  w = Wire(Scene(i + 1));
  core.OnVision(w, w.size(), Now(i + 1), &out);
  ASSERT_TRUE(out.replacement);
  ASSERT_TRUE(out.referee_out);
  EXPECT_EQ(out.referee_out->foul, net::Foul::kKickoff);
  EXPECT_EQ(out.referee_out->team, net::TeamColor::kYellow);  // the conceding team kicks off
}

TEST(HostCore, LiveLogIsAStandardGameLog) {
  const fs::path path =
      fs::temp_directory_path() / ("soty_host_core_" + std::to_string(::getpid()) + ".h5");
  fs::remove(path);
  {
    HostOptions o = Options();
    o.record_path = path.string();
    HostCore core(o);
    HostOutput out;
    for (int i = 0; i < 100; ++i) {
      const auto w = Wire(Scene(i));
      if (core.OnVision(w, w.size(), Now(i), &out) == Verdict::kFrame) core.RecordFrame();
      const auto dup = Wire(Scene(i));
      core.OnVision(dup, dup.size(), Now(i), &out);  // dropped, never logged
      core.RecordFrame();
    }
    core.CloseLog();
  }
  const io::GameLog log = io::ReadGameLog(path.string());
  EXPECT_EQ(log.header.source, "udp");
  EXPECT_EQ(log.num_frames(), 100);
  EXPECT_EQ(log.header.num_robots(), 2);
  EXPECT_DOUBLE_EQ(log.time[0], 0.0);
  EXPECT_NEAR(log.time[99], 99 * 0.016, 1e-9);  // from the packets' step, not frame counts
  EXPECT_NEAR(log.robot(10, 0).position.x, -0.29, 1e-12);
  EXPECT_NEAR(log.robot(10, 1).position.x, 0.3, 1e-12);
  for (std::int64_t i = 0; i < log.num_frames(); ++i) {
    EXPECT_GE(log.action[static_cast<std::size_t>(2 * i)], 1);
    EXPECT_EQ(log.action[static_cast<std::size_t>(2 * i + 1)], -1);
  }
  // Closed by the host, so not a cut recording: it ends with an `end` event.
  EXPECT_FALSE(log.cut);
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.back().kind, EventKind::kEnd);
  EXPECT_EQ(log.events.back().frame, 99);
  fs::remove(path);
}

// Issue 10: the live log and the statistics follow every command's output rule, checked when
// the host starts (before any socket), not at the first frame or the end of the run.
TEST(HostCore, OutputsAreCheckedBeforeTheRun) {
  const fs::path dir =
      fs::temp_directory_path() / ("soty_host_outputs_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "folder");
  const std::string existing = (dir / "existing.h5").string();
  std::ofstream(existing) << "a file the host must not replace\n";
  auto refused = [](const HostOptions& o) -> std::string {
    try {
      HostCore core(o);
    } catch (const UsageError& e) {
      return e.what();
    }
    return "";
  };
  HostOptions o = Options();
  o.record_path = existing;
  EXPECT_NE(refused(o).find("`record` " + existing + ": already exists; add `overwrite`"),
            std::string::npos)
      << refused(o);
  o.record_path = (dir / "folder").string();
  EXPECT_NE(refused(o).find("is a folder"), std::string::npos) << refused(o);
  o.record_path = (dir / "missing" / "g.h5").string();
  EXPECT_NE(refused(o).find("does not exist"), std::string::npos) << refused(o);
  o.record_path = (dir / "g.h5").string();
  o.stats_json = existing;
  EXPECT_NE(refused(o).find("`stats_json` " + existing + ": already exists"), std::string::npos)
      << refused(o);
  o.stats_json = (dir / "g.h5").string();
  EXPECT_NE(refused(o).find("is the `record` file too"), std::string::npos) << refused(o);
  // The model file is an input: never written over, --overwrite or not.
  o.stats_json.clear();
  o.model_path = existing;
  o.record_path = (dir / "." / "existing.h5").string();
  o.overwrite = true;
  EXPECT_NE(refused(o).find("never writes over its own input"), std::string::npos) << refused(o);
  // With --overwrite an existing non-input file may be replaced; nothing is written yet.
  o.model_path.clear();
  EXPECT_EQ(refused(o), "");
  std::ifstream f(existing);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(f), {}),
            "a file the host must not replace\n");
  fs::remove_all(dir);
}

// A frame far off the field (vision garbage that still decoded: 50 m away) is not logged and
// does not stop the log; the frames around it are.
TEST(HostCore, FarOffFieldFramesAreLeftOutOfTheLog) {
  const fs::path path =
      fs::temp_directory_path() / ("soty_host_far_" + std::to_string(::getpid()) + ".h5");
  fs::remove(path);
  {
    HostOptions o = Options();
    o.record_path = path.string();
    HostCore core(o);
    HostOutput out;
    for (int i = 0; i < 60; ++i) {
      net::Environment e = Scene(i);
      if (i == 30) e.ball.x = 50.0;
      const auto w = Wire(e);
      if (core.OnVision(w, w.size(), Now(i), &out) == Verdict::kFrame) core.RecordFrame();
    }
    core.CloseLog();
  }
  const io::GameLog log = io::ReadGameLog(path.string());
  EXPECT_EQ(log.num_frames(), 59);
  EXPECT_FALSE(log.cut);
  fs::remove(path);
}

TEST(HostCore, CameraFramesDecideAsTheSameDatagramsDo) {
  // A camera's frames (OnFrame, their own times) and the same frames as datagrams (OnVision,
  // the same times as steps): the same commands, wheel speeds and actions, frame by frame.
  HostCore net_core(Options()), camera_core(Options());
  HostOutput a, b;
  for (int i = 0; i < 240; ++i) {
    const net::Environment e = Scene(i, /*with_r=*/i % 50 != 7, /*with_ball=*/i % 60 != 9);
    const auto w = Wire(e);
    const Verdict va = net_core.OnVision(w, w.size(), Now(i), &a);
    const Verdict vb = camera_core.OnFrame(e, 1e-3 * (e.step - 1000), Now(i), &b);
    ASSERT_EQ(va, vb) << "frame " << i;
    EXPECT_EQ(a.packet, b.packet) << "frame " << i;
    EXPECT_EQ(a.wheels, b.wheels) << "frame " << i;
    EXPECT_EQ(a.decision.action, b.decision.action) << "frame " << i;
  }
  EXPECT_EQ(camera_core.counters().frames, net_core.counters().frames);
  EXPECT_EQ(camera_core.counters().no_robot, 5);
  EXPECT_EQ(camera_core.counters().no_ball, 4);
  // A frame whose time is not after the last one's is dropped.
  EXPECT_EQ(camera_core.OnFrame(Scene(240), 1.0, Now(240), &b), Verdict::kOld);
  EXPECT_EQ(camera_core.counters().old, 1);
}

TEST(HostCore, CameraOptionsNeedACalibration) {
  std::string why;
  HostOptions o = Options();
  o.video = "game.avi";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`calibration`"), std::string::npos) << why;
  o.calibration = "cal.yaml";
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.camera = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("not both"), std::string::npos) << why;
  o = Options();
  o.calibration = "cal.yaml";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`camera` or `video`"), std::string::npos) << why;
  EXPECT_THROW(HostCore{o}, UsageError);
}

TEST(HostCore, LiveLogMarksAnAbsentOpponentNotObserved) {
  const fs::path path =
      fs::temp_directory_path() / ("soty_host_core_o_" + std::to_string(::getpid()) + ".h5");
  fs::remove(path);
  {
    HostOptions o = Options();
    o.record_path = path.string();
    HostCore core(o);
    HostOutput out;
    for (int i = 0; i < 30; ++i) {
      net::Environment e = Scene(i);
      if (i >= 10 && i < 15) e.yellow.clear();  // O out of sight for five frames
      if (core.OnFrame(e, i / 30.0, Now(i), &out) == Verdict::kFrame) core.RecordFrame();
    }
    core.CloseLog();
  }
  const io::GameLog log = io::ReadGameLog(path.string());
  EXPECT_EQ(log.header.source, "udp");  // not a camera: the options name no video or camera
  ASSERT_EQ(log.num_frames(), 30);
  EXPECT_NEAR(log.time[29], 29 / 30.0, 1e-12);  // OnFrame's own times
  for (std::int64_t i = 0; i < 30; ++i) {
    EXPECT_TRUE(log.BallObserved(i));
    EXPECT_TRUE(log.RobotObserved(i, 0));
    EXPECT_EQ(log.RobotObserved(i, 1), i < 10 || i >= 15) << i;
  }
  // The placeholder is O's last observed pose, never a made-up one.
  EXPECT_EQ(log.robot(12, 1).position, log.robot(9, 1).position);
  fs::remove(path);
}

// Three a side: blue 0..2 (the host's team, defending -x) and yellow 0..2, the ball rolling.
net::Environment TeamScene(int i, bool with_robot_2 = true) {
  net::Environment e;
  e.step = static_cast<std::uint32_t>(1000 + 16 * i);
  e.has_frame = true;
  e.has_ball = true;
  e.ball = {0.1 + 0.002 * i, 0.05 - 0.001 * i, 0.0215, 0.12, -0.06, 0};
  e.blue.push_back({0, -0.2 + 0.001 * i, 0.1, 0.2, 0, 0, 0});
  e.blue.push_back({1, -0.4, -0.3, 0, 0, 0, 0});
  if (with_robot_2) e.blue.push_back({2, -0.65, 0.0, 0, 0, 0, 0});
  e.yellow.push_back({2, 0.65, 0.0, 3.1, 0, 0, 0});  // out of id order on the wire
  e.yellow.push_back({0, 0.3, -0.05, 3.0, 0, 0, 0});
  e.yellow.push_back({1, 0.4, 0.3, 3.0, 0, 0, 0});
  return e;
}

HostOptions TeamOptions(const std::string& strategy = "1-1-1") {
  HostOptions o = Options();
  o.team_size = 3;
  o.team_play.strategy = strategy;
  return o;
}

TEST(HostCore, ATeamOfThreeDrivesEveryRobotInOnePacket) {
  HostCore core(TeamOptions());
  HostOutput out;
  bool moved[3] = {false, false, false};
  for (int i = 0; i < 120; ++i) {
    const auto w = Wire(TeamScene(i));
    ASSERT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
    ASSERT_EQ(out.team_wheels.size(), 3u);
    ASSERT_EQ(out.team_packets.size(), 3u);
    for (std::uint32_t k = 0; k < 3; ++k) {
      EXPECT_EQ(out.team_wheels[k].id, k);
      EXPECT_FALSE(out.team_wheels[k].yellow);
      moved[k] = moved[k] || out.team_wheels[k].wheel_left != 0.0 || out.team_wheels[k].wheel_right != 0.0;
    }
    EXPECT_EQ(out.wheels, out.team_wheels[0]);
  }
  EXPECT_GE(moved[0] + moved[1] + moved[2], 2);
  EXPECT_EQ(core.strategy_name(), "1-1-1");
  // A robot missing from a frame is stopped, the others play on.
  const auto w = Wire(TeamScene(120, /*with_robot_2=*/false));
  ASSERT_EQ(core.OnVision(w, w.size(), Now(120), &out), Verdict::kFrame);
  ASSERT_EQ(out.team_wheels.size(), 3u);
  EXPECT_EQ(out.team_wheels[2].wheel_left, 0.0);
  EXPECT_EQ(out.team_wheels[2].wheel_right, 0.0);
  EXPECT_EQ(core.counters().no_robot, 1);
  // A stop stops all three.
  const HostOutput s = core.Stop();
  ASSERT_EQ(s.team_wheels.size(), 3u);
  for (const net::WheelCommand& c : s.team_wheels) EXPECT_EQ(c.wheel_left, 0.0);
}

TEST(HostCore, ATeamAnswersEveryFoulWithAPlacementOfAllItsRobots) {
  HostOptions o = TeamOptions();
  o.referee = net::Endpoint{"127.0.0.1", 10003};
  HostCore core(o);
  HostOutput out;
  auto frame = [&](int i) {
    const auto w = Wire(TeamScene(i));
    EXPECT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
    return out;
  };
  frame(0);
  const rules::PlacementGeometry g;  // the referee's defaults, as the host's shadow referee
  std::vector<rules::RobotSlot> slots = {{0, 0}, {0, 1}, {0, 2}};
  int placements = 0;
  for (const net::Foul foul : {net::Foul::kKickoff, net::Foul::kPenaltyKick, net::Foul::kFreeKick,
                               net::Foul::kGoalKick, net::Foul::kFreeBall}) {
    for (const net::TeamColor colour : {net::TeamColor::kBlue, net::TeamColor::kYellow}) {
      const int quadrant = foul == net::Foul::kFreeBall ? 3 : 0;
      ASSERT_TRUE(core.OnReferee(net::EncodeRefereeCommand({foul, colour, quadrant, 1.0, 0}), &out));
      ++placements;
      ASSERT_TRUE(out.placement);
      EXPECT_EQ(out.placement->team, net::TeamColor::kBlue);
      ASSERT_EQ(out.placement->robots.size(), 3u);
      const RestartKind kind = foul == net::Foul::kKickoff       ? RestartKind::kKickoff
                               : foul == net::Foul::kPenaltyKick ? RestartKind::kPenaltyKick
                               : foul == net::Foul::kFreeKick    ? RestartKind::kFreeKick
                               : foul == net::Foul::kGoalKick    ? RestartKind::kGoalKick
                                                                 : RestartKind::kFreeBall;
      const int team = kind == RestartKind::kFreeBall ? -1
                       : colour == net::TeamColor::kBlue ? 0
                                                         : 1;
      const Vec2 where = rules::FreeBallSpots(o.field)[0];  // quadrant 3 is (-x, -y)
      const rules::Placement want = rules::PlaceRestart(o.field, {Side::kNegX, Side::kPosX}, slots,
                                                    {kind, team}, where, g);
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(out.placement->robots[k].id, k);
        EXPECT_NEAR(out.placement->robots[k].x, want.robots[k].position.x, 1e-9);
        EXPECT_NEAR(out.placement->robots[k].y, want.robots[k].position.y, 1e-9);
        EXPECT_NEAR(out.placement->robots[k].orientation,
                    net::DegreesFromRadians(want.robots[k].heading), 1e-9);
      }
      // Every robot is held until GAME_ON.
      const HostOutput held = frame(placements);
      ASSERT_EQ(held.team_wheels.size(), 3u);
      for (const net::WheelCommand& c : held.team_wheels) EXPECT_EQ(c.wheel_left, 0.0);
    }
  }
  EXPECT_EQ(core.counters().placements, placements);
  // The goal-keeper (id 2 of 1-1-1) defends in its own goal area at the opponent's penalty.
  ASSERT_TRUE(core.OnReferee(
      net::EncodeRefereeCommand({net::Foul::kPenaltyKick, net::TeamColor::kYellow, 0, 1.0, 0}), &out));
  EXPECT_LT(out.placement->robots[2].x, -0.6);
  ASSERT_TRUE(core.OnReferee(
      net::EncodeRefereeCommand({net::Foul::kGameOn, net::TeamColor::kNone, 0, 1.0, 0}), &out));
  EXPECT_FALSE(out.placement);
  bool moving = false;
  for (int i = 100; i < 130; ++i) {
    const HostOutput f = frame(i);
    EXPECT_FALSE(f.stop);
    for (const net::WheelCommand& c : f.team_wheels) moving = moving || c.wheel_left != 0.0;
  }
  EXPECT_TRUE(moving);
}

TEST(HostCore, TheOperatorSwitchesStrategyAndZoneAtRunTime) {
  HostCore core(TeamOptions("1-1-1"));
  HostOutput out;
  for (int i = 0; i < 30; ++i) {
    const auto w = Wire(TeamScene(i));
    ASSERT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
  }
  EXPECT_EQ(core.OnOperator("strategy 0-2-1\n"), "");
  EXPECT_EQ(core.strategy_name(), "0-2-1");
  EXPECT_EQ(core.OnOperator("zone plain"), "");
  EXPECT_NE(core.OnOperator("strategy 9-9-9"), "");  // not in the strategies file
  EXPECT_NE(core.OnOperator("zone diagonal"), "");
  EXPECT_NE(core.OnOperator("formation 3-0-0"), "");
  EXPECT_NE(core.OnOperator("strategy"), "");
  EXPECT_EQ(core.strategy_name(), "0-2-1");
  EXPECT_EQ(core.counters().operator_commands, 2);
  EXPECT_EQ(core.counters().operator_refused, 4);
  for (int i = 30; i < 60; ++i) {
    const auto w = Wire(TeamScene(i));
    ASSERT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
    ASSERT_EQ(out.team_wheels.size(), 3u);
  }
  // The switch changes what the team does: the same frames under 3-0-0 and 0-2-1 differ.
  // Switched before the first frame, a team plays exactly as one started with the strategy.
  HostCore a(TeamOptions("3-0-0")), b(TeamOptions("1-1-1")), c(TeamOptions("1-1-1"));
  EXPECT_EQ(b.OnOperator("strategy 3-0-0"), "");
  HostOutput oa, ob, oc;
  int differ = 0;
  for (int i = 0; i < 60; ++i) {
    const auto w = Wire(TeamScene(i));
    a.OnVision(w, w.size(), Now(i), &oa);
    b.OnVision(w, w.size(), Now(i), &ob);
    c.OnVision(w, w.size(), Now(i), &oc);
    EXPECT_EQ(oa.team_wheels, ob.team_wheels) << "frame " << i;
    differ += oa.team_wheels != oc.team_wheels;
  }
  EXPECT_GT(differ, 0);  // and 3-0-0 is not 1-1-1
  // One robot (or a team without a strategy) refuses the operator.
  HostCore one(Options());
  EXPECT_NE(one.OnOperator("strategy 0-2-1"), "");
  HostCore independent(TeamOptions(""));
  EXPECT_NE(independent.OnOperator("zone plain"), "");
  EXPECT_EQ(independent.strategy_name(), "");
}

// Three a side under soty's referee: the kick-off places all six robots (the team's ids 0-2,
// the other team's by their own ids), the team holds until play starts, then drives; a goal
// is counted and the next kick-off placed.
TEST(HostCore, ATeamOfThreeTakesTheSelfReferee) {
  HostOptions o = TeamOptions();
  o.self_referee = true;
  HostCore core(o);
  HostOutput out;
  auto w = Wire(TeamScene(0));
  ASSERT_EQ(core.OnVision(w, w.size(), Now(0), &out), Verdict::kFrame);
  ASSERT_TRUE(out.replacement);
  ASSERT_EQ(out.replacement->robots.size(), 6u);
  for (std::size_t k = 0; k < 6; ++k) {
    const net::RobotPlacement& p = out.replacement->robots[k];
    EXPECT_EQ(p.yellow, k >= 3) << k;
    EXPECT_EQ(p.position.id, static_cast<std::uint32_t>(k % 3)) << k;
    // Each team in its own half (blue defends -x).
    if (k < 3)
      EXPECT_LT(p.position.x, 0.0) << k;
    else
      EXPECT_GT(p.position.x, 0.0) << k;
  }
  EXPECT_TRUE(out.stop);
  ASSERT_EQ(out.team_wheels.size(), 3u);
  int i = 1;
  bool moving = false;
  for (; i < 240 && !moving; ++i) {
    w = Wire(TeamScene(i));
    ASSERT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
    for (const net::WheelCommand& c : out.team_wheels)
      moving = moving || c.wheel_left != 0.0 || c.wheel_right != 0.0;
  }
  EXPECT_TRUE(moving) << "the team never played after the kick-off";
  net::Environment g = TeamScene(i);
  g.ball.x = o.field.HalfLength() + 0.05;
  g.ball.y = 0.0;
  w = Wire(g);
  core.OnVision(w, w.size(), Now(i), &out);
  EXPECT_EQ(core.score()[0], 1);
  w = Wire(TeamScene(i + 1));
  core.OnVision(w, w.size(), Now(i + 1), &out);
  ASSERT_TRUE(out.replacement);
  EXPECT_EQ(out.replacement->robots.size(), 6u);
}

TEST(HostCore, TeamOptionsAreChecked) {
  std::string why;
  HostOptions o = TeamOptions();
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o.team_size = 2;
  EXPECT_FALSE(o.IsValid(&why));
  o = TeamOptions();
  o.self_referee = true;  // three a side under soty's referee too
  EXPECT_TRUE(o.IsValid(&why)) << why;
  o = TeamOptions();
  o.robot = 1;
  EXPECT_FALSE(o.IsValid(&why));
  o = Options();
  o.team_play.strategy = "1-1-1";
  EXPECT_FALSE(o.IsValid(&why));  // a strategy needs three robots
  o = TeamOptions("4-4-2");
  EXPECT_THROW(HostCore core(o), UsageError);
}

TEST(HostCore, TheHostsSizesAndDriveAreTheLeaguesHardware) {
  // The simulator builds the same hardware (tests/sim/vss3v3_test.cpp checks its presets).
  const HostOptions d;
  const link::LeagueHardware v = link::HardwareOf(FieldGeometry::Vss3v3());
  EXPECT_EQ(d.wheel_track, v.wheel_track);
  EXPECT_EQ(d.robot_size, v.robot_size);
  EXPECT_EQ(d.ball_radius, v.ball_radius);
  EXPECT_EQ(d.max_acceleration, v.max_wheel_deceleration);
  HostOptions m;
  m.UsePreset(FieldGeometry::Mirosot96());
  EXPECT_EQ(m.field.name, "mirosot96");
  EXPECT_EQ(m.wheel_track, link::HardwareOf(FieldGeometry::Mirosot96()).wheel_track);
  EXPECT_EQ(m.ball_radius, link::HardwareOf(FieldGeometry::Mirosot96()).ball_radius);
  EXPECT_NE(m.ball_radius, d.ball_radius);
}

TEST(HostCore, ATeamsLiveLogHoldsBothTeams) {
  const fs::path dir = fs::temp_directory_path() / ("soty_host_team_log_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  HostOptions o = TeamOptions();
  o.record_path = (dir / "team.h5").string();
  {
    HostCore core(o);
    HostOutput out;
    for (int i = 0; i < 40; ++i) {
      const auto w = Wire(TeamScene(i, /*with_robot_2=*/i != 20));
      ASSERT_EQ(core.OnVision(w, w.size(), Now(i), &out), Verdict::kFrame);
      core.RecordFrame();
    }
    core.CloseLog();
  }
  const io::GameLog g = io::ReadGameLog(o.record_path);
  ASSERT_EQ(g.header.num_robots(), 6);
  EXPECT_EQ(g.header.robot_team, (std::vector<std::int32_t>{0, 0, 0, 1, 1, 1}));
  EXPECT_EQ(g.header.robot_id, (std::vector<std::int32_t>{0, 1, 2, 0, 1, 2}));
  EXPECT_EQ(g.num_frames(), 40);
  EXPECT_NEAR(g.robot(0, 3).position.x, 0.3, 1e-6);  // yellow 0, sorted by id
  ASSERT_FALSE(g.robots_observed.empty());
  EXPECT_EQ(g.robots_observed[20 * 6 + 2], 0);  // blue 2 missing in frame 20
  EXPECT_EQ(g.robots_observed[21 * 6 + 2], 1);
  for (int k = 0; k < 3; ++k) EXPECT_GE(g.action[static_cast<std::size_t>(5 * 6 + k)], 0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace soty::host

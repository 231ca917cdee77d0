// soty-play serve for outside clients, over loopback UDP (127.0.0.1 only), every process
// bounded: a FIRASim-protocol client written outside soty (tests/integration/
// firasim_client.py, protobuf's wire format by hand), started after serve and silent until
// its first frame as the league's team codes are, plays `--speed max --lockstep` and gets
// the same frames again with the same seed whatever the clients' start order; two `soty-play host`s
// play through serve's built-in referee; a series writes its logs and its score table; bad flags
// exit 2. Behaviour only: speeds are measured by scripts/serve-bench.sh (docs/serve.md).
#include <algorithm>
#include <optional>

#include "host_fixture.hpp"

namespace {

const std::string kPython = SOTY_PYTHON;
const std::string kClient = SOTY_SOURCE_DIR "/tests/integration/firasim_client.py";

class Serve : public Host {
 protected:
  // One lockstep game between two Python clients, each started `*_delay` after serve (they
  // send nothing before their first frame); returns the blue client's frames.
  std::vector<std::string> PlayPython(const std::string& tag, const std::string& seed,
                                      nlohmann::json* summary,
                                      std::chrono::milliseconds blue_delay = 1000ms,
                                      std::chrono::milliseconds yellow_delay = 1300ms) {
    const std::uint16_t vb = FreePort(), vy = FreePort(), commands = FreePort(),
                        ref = FreePort(), placement = FreePort();
    const fs::path out = dir_ / (tag + "_serve.txt");
    Process serve({kPlay, "serve", "--vision", Local(vb), "--vision", Local(vy), "--commands",
                   Local(commands), "--blue", "1", "--yellow", "1", "--speed", "max",
                   "--lockstep", "--clients", "blue,yellow", "--referee", "--referee-to",
                   Local(ref), "--placement", Local(placement), "--minutes", "0.25",
                   "--placement-time", "0.5", "--stop-time", "0.5", "--position-noise",
                   "0.002", "--seed", seed, "--duration", "60"},
                  out);
    // serve sends its first frame at once (right after this line of its log), to ports nobody
    // has bound yet, then again every 50 ms until both clients answered it. The delays count
    // from that line: on a loaded machine serve itself may take a second to start.
    bool first_frame = false;
    for (int i = 0; i < 3000 && !first_frame; ++i) {
      first_frame = Slurp(out).find("lockstep: the first frame goes out") != std::string::npos;
      if (!first_frame) std::this_thread::sleep_for(10ms);
    }
    EXPECT_TRUE(first_frame) << Slurp(out);
    const fs::path fb = dir_ / (tag + "_blue.txt"), fy = dir_ / (tag + "_yellow.txt");
    const std::vector<std::string> blue_args{kPython,      kClient,
                                             "--vision",   std::to_string(vb),
                                             "--commands", std::to_string(commands),
                                             "--team",     "blue",
                                             "--out",      fb.string(),
                                             "--idle",     "1",
                                             "--max-wall", "60"};
    const std::vector<std::string> yellow_args{kPython,      kClient,
                                               "--vision",   std::to_string(vy),
                                               "--commands", std::to_string(commands),
                                               "--team",     "yellow",
                                               "--out",      fy.string(),
                                               "--idle",     "1",
                                               "--max-wall", "60"};
    const bool blue_first = blue_delay <= yellow_delay;
    std::optional<Process> blue, yellow;
    std::this_thread::sleep_for(std::min(blue_delay, yellow_delay));
    if (blue_first)
      blue.emplace(blue_args, dir_ / (tag + "_blue.log"));
    else
      yellow.emplace(yellow_args, dir_ / (tag + "_yellow.log"));
    std::this_thread::sleep_for(std::max(blue_delay, yellow_delay) -
                                std::min(blue_delay, yellow_delay));
    if (blue_first)
      yellow.emplace(yellow_args, dir_ / (tag + "_yellow.log"));
    else
      blue.emplace(blue_args, dir_ / (tag + "_blue.log"));
    EXPECT_EQ(serve.Wait(70s), 0) << Slurp(out);
    EXPECT_EQ(blue->Wait(20s), 0) << Slurp(dir_ / (tag + "_blue.log"));
    EXPECT_EQ(yellow->Wait(20s), 0) << Slurp(dir_ / (tag + "_yellow.log"));
    *summary = LastJson(out);
    // Both clients saw the same frames.
    EXPECT_EQ(Lines(fb), Lines(fy));
    return Lines(fb);
  }
};

// The bar (26): outside clients that wait for vision, started after `serve --speed max
// --lockstep --clients blue,yellow`, play the game; the same seed gives the same frames again,
// the other client started first this time.
TEST_F(Serve, OutsideClientInLockstepGetsTheSameFramesAgain) {
  nlohmann::json s1, s2, s3;
  const std::vector<std::string> a = PlayPython("a", "7", &s1, 1000ms, 1300ms);
  const std::vector<std::string> b = PlayPython("b", "7", &s2, 600ms, 200ms);
  const std::vector<std::string> c = PlayPython("c", "8", &s3, 300ms, 300ms);
  ASSERT_GE(a.size(), 900u);  // a 15-second game, 60 frames a second (the issue asks 600)
  // The first frame went out again while the clients were not up (every 50 ms; how many
  // copies depends on how fast the clients start).
  EXPECT_GE(s1["repeats"].get<long long>(), 1) << s1;
  EXPECT_GT(s1["startup_seconds"].get<double>(), 0.0) << s1;
  EXPECT_EQ(s1["lockstep_timeouts"].get<long long>(), 0);
  EXPECT_EQ(s2["lockstep_timeouts"].get<long long>(), 0);
  EXPECT_EQ(s1["malformed"].get<long long>(), 0);
  ASSERT_EQ(s1["games"].size(), 1u);
  EXPECT_EQ(static_cast<std::size_t>(s1["frames"].get<long long>()), a.size());
  EXPECT_EQ(a, b);  // the same seed: every frame the same, bit for bit
  EXPECT_EQ(s1["games"], s2["games"]);
  EXPECT_NE(a, c);  // another seed: another game
  // step is the simulated time in milliseconds, increasing.
  long long last = -1;
  for (const std::string& line : a) {
    const long long step = std::stoll(line.substr(0, line.find(' ')));
    ASSERT_GT(step, last);
    last = step;
  }
  EXPECT_NEAR(static_cast<double>(last), 1000.0 * static_cast<double>(a.size()) / 60.0, 1.0);
  // The chasers moved their robots (their commands were applied).
  EXPECT_NE(a[100].substr(a[100].find("blue")), a[400].substr(a[400].find("blue")));
}

// soty-play host (R, the shipped model) against soty-play host (O) through serve's referee at
// ten times real time: both answer the kick-offs with placements, serve places their robots,
// STOP and GAME_ON release them; the game ends and the table is printed.
TEST_F(Serve, TwoHostsPlayThroughServesReferee) {
  const std::uint16_t vr = FreePort(), vo = FreePort(), commands = FreePort(), rr = FreePort(),
                      ro = FreePort(), placement = FreePort();
  const fs::path rlog = dir_ / "r.h5", rstats = dir_ / "r.json", ostats = dir_ / "o.json",
                 record = dir_ / "series";
  Process r({kPlay, "host", "--vision", Local(vr), "--commands", Local(commands), "--team",
             "blue", "--defend=-x", "--model", SOTY_SOURCE_DIR "/models/default.h5",
             "--referee", Local(rr), "--placement", Local(placement), "--record",
             rlog.string(), "--duration", "60", "--stats-json", rstats.string()},
            dir_ / "r.txt");
  Process o({kPlay, "host", "--vision", Local(vo), "--commands", Local(commands), "--team",
             "yellow", "--defend=+x", "--referee", Local(ro), "--placement", Local(placement),
             "--duration", "60", "--stats-json", ostats.string()},
            dir_ / "o.txt");
  std::this_thread::sleep_for(300ms);  // the hosts listen before the first kick-off
  Process serve({kPlay, "serve", "--vision", Local(vr), "--vision", Local(vo), "--commands",
                 Local(commands), "--blue", "1", "--yellow", "1", "--speed", "10", "--referee",
                 "--referee-to", Local(rr), "--referee-to", Local(ro), "--placement",
                 Local(placement), "--minutes", "1", "--placement-time", "1", "--stop-time",
                 "1", "--record", record.string(), "--seed", "3", "--duration", "40"},
                dir_ / "serve.txt");
  ASSERT_EQ(serve.Wait(50s), 0) << Slurp(dir_ / "serve.txt");
  r.Signal(SIGTERM);
  o.Signal(SIGTERM);
  ASSERT_EQ(r.Wait(10s), 0) << Slurp(dir_ / "r.txt");
  ASSERT_EQ(o.Wait(10s), 0) << Slurp(dir_ / "o.txt");
  const std::string text = Slurp(dir_ / "serve.txt");
  const nlohmann::json s = LastJson(dir_ / "serve.txt");
  ASSERT_EQ(s["games"].size(), 1u) << text;  // the game ended (not the --duration bound)
  EXPECT_NE(text.find("Game"), std::string::npos) << text;  // the score table
  EXPECT_NE(text.find("blue"), std::string::npos);
  // Both hosts answered the first kick-off; serve placed their robots.
  EXPECT_GE(s["placements"].get<long long>(), 2) << text;
  EXPECT_GE(s["robots_placed"].get<long long>(), 2) << text;
  EXPECT_EQ(s["robots_refused"].get<long long>(), 0);
  const nlohmann::json rs = ReadJson(rstats), os = ReadJson(ostats);
  EXPECT_GE(rs["referee_commands"].get<long long>(), 3);  // KICKOFF, STOP, GAME_ON at least
  EXPECT_GE(os["referee_commands"].get<long long>(), 3);
  EXPECT_GE(rs["placements"].get<long long>(), 1);
  EXPECT_GT(rs["frames"].get<long long>(), 3000);  // a minute of game time, R deciding
  EXPECT_LT(rs["held"].get<long long>(), rs["frames"].get<long long>());  // played, not held
  EXPECT_EQ(rs["malformed"].get<long long>(), 0);
  // Serve's log of the game: both robots, the referee's kick-offs and end; R's own live log.
  const soty::io::GameLog g = soty::io::ReadGameLog((record / "game-000.h5").string());
  EXPECT_EQ(g.header.num_robots(), 2);
  EXPECT_EQ(g.header.team_names[0], "blue");
  EXPECT_EQ(g.num_frames(), s["games"][0]["frames"].get<long long>());
  ASSERT_FALSE(g.events.empty());
  EXPECT_EQ(g.events.front().kind, soty::io::EventKind::kKickoff);
  EXPECT_EQ(g.events.back().kind, soty::io::EventKind::kEnd);
  // Both teams' wheel commands, as their hosts sent them.
  ASSERT_TRUE(g.header.has_wheels);
  ASSERT_EQ(g.wheels.size(), 2 * g.time.size());
  bool blue_moved = false, yellow_moved = false;
  for (std::size_t i = 0; i < g.time.size(); ++i) {
    blue_moved = blue_moved || g.wheels[2 * i][0] != 0.0;
    yellow_moved = yellow_moved || g.wheels[2 * i + 1][0] != 0.0;
  }
  EXPECT_TRUE(blue_moved);
  EXPECT_TRUE(yellow_moved);
  int goals = 0;
  for (const auto& e : g.events) goals += e.kind == soty::io::EventKind::kGoal;
  EXPECT_EQ(goals, s["games"][0]["blue"].get<int>() + s["games"][0]["yellow"].get<int>());
  const soty::io::GameLog rl = soty::io::ReadGameLog(rlog.string());
  EXPECT_GT(rl.num_frames(), 3000);
}

// A series: N games one after the other, seeded, each a log, the table with its CI.
TEST_F(Serve, SeriesWritesEveryGameAndTheTable) {
  const std::uint16_t vb = FreePort(), vy = FreePort(), commands = FreePort(),
                      ref = FreePort(), placement = FreePort();
  const fs::path record = dir_ / "series";
  Process serve({kPlay, "serve", "--vision", Local(vb), "--vision", Local(vy), "--commands",
                 Local(commands), "--speed", "max", "--lockstep", "--referee", "--referee-to",
                 Local(ref), "--placement", Local(placement), "--minutes", "0.1",
                 "--placement-time", "0", "--stop-time", "0", "--games", "3", "--record",
                 record.string(), "--duration", "60"},
                dir_ / "serve.txt");
  std::this_thread::sleep_for(200ms);
  Process blue({kPython, kClient, "--vision", std::to_string(vb), "--commands",
                std::to_string(commands), "--team", "blue", "--out",
                (dir_ / "blue.txt").string(), "--idle", "1"},
               dir_ / "blue.log");
  Process yellow({kPython, kClient, "--vision", std::to_string(vy), "--commands",
                  std::to_string(commands), "--team", "yellow", "--out",
                  (dir_ / "yellow.txt").string(), "--idle", "1"},
                 dir_ / "yellow.log");
  ASSERT_EQ(serve.Wait(70s), 0) << Slurp(dir_ / "serve.txt");
  EXPECT_EQ(blue.Wait(20s), 0);
  EXPECT_EQ(yellow.Wait(20s), 0);
  const std::string text = Slurp(dir_ / "serve.txt");
  const nlohmann::json s = LastJson(dir_ / "serve.txt");
  ASSERT_EQ(s["games"].size(), 3u) << text;
  EXPECT_NE(text.find("mean goal difference"), std::string::npos) << text;
  for (int i = 0; i < 3; ++i) {
    const soty::io::GameLog g =
        soty::io::ReadGameLog((record / ("game-00" + std::to_string(i) + ".h5")).string());
    EXPECT_EQ(g.header.seed, 1u + i);
    EXPECT_EQ(g.num_frames(), s["games"][i]["frames"].get<long long>());
    EXPECT_EQ(g.events.back().kind, soty::io::EventKind::kEnd);
  }
  // The steps go on across the games (a client's clock never goes back).
  long long last = -1;
  for (const std::string& line : Lines(dir_ / "blue.txt")) {
    const long long step = std::stoll(line.substr(0, line.find(' ')));
    ASSERT_GT(step, last);
    last = step;
  }
  // Without --overwrite a second series refuses the logs before playing (exit 2).
  Process again({kPlay, "serve", "--vision", Local(vb), "--commands", Local(commands),
                 "--referee", "--referee-to", Local(ref), "--placement", Local(placement),
                 "--games", "3", "--record", record.string(), "--duration", "5"},
                dir_ / "again.txt");
  EXPECT_EQ(again.Wait(10s), 2) << Slurp(dir_ / "again.txt");
  EXPECT_NE(Slurp(dir_ / "again.txt").find("game-000.h5"), std::string::npos);
}

TEST_F(Serve, BadFlagsExit2) {
  const std::vector<std::vector<std::string>> bad = {
      {"--speed", "max"},  // no --lockstep
      {"--speed", "fast"},
      {"--lockstep", "--clients", "red"},
      {"--games", "2"},  // no --referee
      {"--lockstep", "--yellow", "0"},  // waits for yellow, which has no robot
  };
  for (const std::vector<std::string>& flags : bad) {
    std::vector<std::string> args{kPlay, "serve", "--vision", Local(FreePort()), "--commands",
                                  Local(FreePort()), "--duration", "2"};
    args.insert(args.end(), flags.begin(), flags.end());
    Process p(args, dir_ / "bad.txt");
    EXPECT_EQ(p.Wait(10s), 2) << flags[0] << ": " << Slurp(dir_ / "bad.txt");
  }
}

}  // namespace

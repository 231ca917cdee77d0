// Three a side through the league's protocol, over loopback UDP (127.0.0.1 only), every
// process bounded: two `soty-play host --team-size 3` (blue 1-1-1 with the shipped model,
// yellow 0-2-1 plain zone) play `soty-play serve --blue 3 --yellow 3` under serve's built-in
// referee; the operator switches blue's strategy and zone during the game; bad team flags
// exit 2. Behaviour only (who moves, placements, goals, the logs and stats agree), never
// wall-clock speed. serve plays in lockstep (a frame waits for both hosts' commands), so a
// loaded machine slows the game down instead of making the hosts miss frames.
#include "host_fixture.hpp"

namespace {

int Count(const std::vector<soty::io::Event>& events, soty::io::EventKind kind) {
  int n = 0;
  for (const auto& e : events) n += e.kind == kind;
  return n;
}

using Team = Host;

TEST_F(Team, ThreeAgainstThreeThroughServesReferee) {
  const std::uint16_t vb = FreePort(), vy = FreePort(), commands = FreePort(), rb = FreePort(),
                      ry = FreePort(), placement = FreePort(), op = FreePort();
  const fs::path blog = dir_ / "blue.h5", bstats = dir_ / "blue.json", ystats = dir_ / "yellow.json",
                 record = dir_ / "series";
  Process blue({kPlay, "host", "--vision", Local(vb), "--commands", Local(commands), "--team",
                "blue", "--defend=-x", "--team-size", "3", "--strategy", "1-1-1", "--model",
                SOTY_SOURCE_DIR "/models/default.h5", "--referee", Local(rb), "--placement",
                Local(placement), "--operator", Local(op), "--record", blog.string(),
                "--duration", "100", "--stats-json", bstats.string()},
               dir_ / "blue.txt");
  Process yellow({kPlay, "host", "--vision", Local(vy), "--commands", Local(commands), "--team",
                  "yellow", "--defend=+x", "--team-size", "3", "--strategy", "0-2-1", "--zone",
                  "plain", "--referee", Local(ry), "--placement", Local(placement),
                  "--duration", "100", "--stats-json", ystats.string()},
                 dir_ / "yellow.txt");
  std::this_thread::sleep_for(300ms);  // the hosts listen before the first kick-off
  Process serve({kPlay, "serve", "--vision", Local(vb), "--vision", Local(vy), "--commands",
                 Local(commands), "--blue", "3", "--yellow", "3", "--speed", "10", "--lockstep",
                 "--clients", "blue,yellow", "--referee",
                 "--referee-to", Local(rb), "--referee-to", Local(ry), "--placement",
                 Local(placement), "--minutes", "2", "--placement-time", "1", "--stop-time",
                 "1", "--record", record.string(), "--seed", "4", "--duration", "90"},
                dir_ / "serve.txt");
  // The operator, a few seconds into the game: two switches and one command it refuses.
  std::this_thread::sleep_for(3s);
  soty::net::UdpSocket operator_socket;
  for (const std::string line : {"strategy 3-0-0", "zone modified", "strategy 4-4-2"}) {
    ASSERT_TRUE(operator_socket.SendTo({"127.0.0.1", op},
                                       std::span(reinterpret_cast<const std::uint8_t*>(line.data()),
                                                 line.size())));
    std::this_thread::sleep_for(100ms);
  }
  ASSERT_EQ(serve.Wait(100s), 0) << Slurp(dir_ / "serve.txt");
  blue.Signal(SIGTERM);
  yellow.Signal(SIGTERM);
  ASSERT_EQ(blue.Wait(10s), 0) << Slurp(dir_ / "blue.txt");
  ASSERT_EQ(yellow.Wait(10s), 0) << Slurp(dir_ / "yellow.txt");

  const std::string text = Slurp(dir_ / "serve.txt");
  const nlohmann::json s = LastJson(dir_ / "serve.txt");
  ASSERT_EQ(s["games"].size(), 1u) << text;  // the game ended (not the --duration bound)
  const nlohmann::json bs = ReadJson(bstats), ys = ReadJson(ystats);
  const soty::io::GameLog g = soty::io::ReadGameLog((record / "game-000.h5").string());
  ASSERT_EQ(g.header.num_robots(), 6);
  ASSERT_EQ(g.num_frames(), s["games"][0]["frames"].get<long long>());

  // The referee's fouls got placements of all three robots from both hosts; serve took them.
  const int kickoffs = Count(g.events, soty::io::EventKind::kKickoff);
  const int fouls = Count(g.events, soty::io::EventKind::kPenaltyKick) +
                    Count(g.events, soty::io::EventKind::kFreeKick) +
                    Count(g.events, soty::io::EventKind::kGoalKick) +
                    Count(g.events, soty::io::EventKind::kFreeBall);
  const int restarts = kickoffs + fouls;
  ASSERT_GE(kickoffs, 1);
  // A restart called in the game's last seconds may end with the game before its command
  // reaches the hosts or their answer reaches serve (a frame waits for the hosts' commands,
  // not for their placements): every restart called at least `kSettle` game seconds (placement 1 s + stop 1 s + margin) before
  // the end must have been answered by both hosts and taken; a later one may or may not.
  constexpr double kSettle = 4.0;
  int settled = 0;
  for (const auto& e : g.events)
    if (e.kind != soty::io::EventKind::kGoal && e.kind != soty::io::EventKind::kEnd &&
        g.time[static_cast<std::size_t>(e.frame)] <= g.time.back() - kSettle)
      ++settled;
  ASSERT_GE(settled, 1);
  for (const auto& [h, log] : {std::pair{&bs, "blue.txt"}, std::pair{&ys, "yellow.txt"}}) {
    EXPECT_GE((*h)["placements"].get<int>(), settled) << Slurp(dir_ / log);
    EXPECT_LE((*h)["placements"].get<int>(), restarts) << Slurp(dir_ / log);
  }
  EXPECT_GE(s["placements"].get<int>(), 2 * settled) << text;  // one answer a team a foul
  EXPECT_LE(s["placements"].get<int>(), 2 * restarts) << text;
  EXPECT_EQ(s["robots_placed"].get<int>(), 3 * s["placements"].get<int>()) << text;
  EXPECT_EQ(s["robots_refused"].get<int>(), 0);

  // Both teams' three robots moved, driven by their host's wheel commands.
  ASSERT_TRUE(g.header.has_wheels);
  for (int k = 0; k < 6; ++k) {
    double path = 0;
    bool commanded = false;
    for (std::int64_t i = 1; i < g.num_frames(); ++i) {
      path += soty::Distance(g.robot(i, k).position, g.robot(i - 1, k).position);
      commanded = commanded || g.wheels[static_cast<std::size_t>(i * 6 + k)][0] != 0.0;
    }
    EXPECT_GT(path, 1.0) << "robot " << k << " (team " << g.header.robot_team[k] << ", id "
                         << g.header.robot_id[k] << ")";
    EXPECT_TRUE(commanded) << "robot " << k;
  }

  // Goals are scored and counted: serve's table, its log's goals and the kick-offs after them.
  const int goals = Count(g.events, soty::io::EventKind::kGoal);
  // No floor on the number: a real-time two-minute game may end 0:0 (it did, once in a loaded
  // CI run); what must hold is that serve's table, its log and the kick-offs agree.
  EXPECT_EQ(goals, s["games"][0]["blue"].get<int>() + s["games"][0]["yellow"].get<int>());
  // The first kick-off and one after each goal (but a goal in the very last frames may end
  // the game before its kick-off).
  EXPECT_GE(kickoffs, goals);
  EXPECT_LE(kickoffs, goals + 1);

  // The hosts' statistics and the blue host's live log agree with serve's game.
  for (const nlohmann::json* h : {&bs, &ys}) {
    EXPECT_EQ((*h)["team_size"].get<int>(), 3);
    EXPECT_GE((*h)["referee_commands"].get<int>(), 3 * settled);  // foul, STOP, GAME_ON each
    EXPECT_GT((*h)["frames"].get<long long>(), 6000);              // two minutes of game time
    EXPECT_LT((*h)["held"].get<long long>(), (*h)["frames"].get<long long>());  // played
    EXPECT_EQ((*h)["malformed"].get<long long>(), 0);
  }
  EXPECT_EQ(bs["operator_commands"].get<int>(), 2) << Slurp(dir_ / "blue.txt");
  EXPECT_EQ(bs["operator_refused"].get<int>(), 1);
  EXPECT_EQ(bs["strategy"].get<std::string>(), "3-0-0");
  EXPECT_EQ(ys["strategy"].get<std::string>(), "0-2-1");
  EXPECT_EQ(ys["operator_commands"].get<int>(), 0);
  const std::string blue_text = Slurp(dir_ / "blue.txt");
  EXPECT_NE(blue_text.find("operator: strategy 3-0-0"), std::string::npos) << blue_text;
  const soty::io::GameLog live = soty::io::ReadGameLog(blog.string());
  ASSERT_EQ(live.header.num_robots(), 6);
  EXPECT_EQ(live.header.robot_team, (std::vector<std::int32_t>{0, 0, 0, 1, 1, 1}));
  EXPECT_GT(live.num_frames(), 6000);
  int live_restarts = 0;
  for (const auto& e : live.events)
    live_restarts += e.kind != soty::io::EventKind::kGoal && e.kind != soty::io::EventKind::kEnd;
  EXPECT_GE(live_restarts, settled);
  EXPECT_LE(live_restarts, restarts);
  EXPECT_EQ(live.events.back().kind, soty::io::EventKind::kEnd);
  // Every robot of the host's team has its actions logged.
  for (int k = 0; k < 3; ++k) {
    int decided = 0;
    for (std::int64_t i = 0; i < live.num_frames(); ++i)
      decided += live.action[static_cast<std::size_t>(i * 6 + k)] >= 0;
    EXPECT_GT(decided, live.num_frames() / 2) << "robot " << k;
  }
}

TEST_F(Team, BadTeamFlagsExit2) {
  const std::vector<std::vector<std::string>> bad = {
      {"--team-size", "2"},
      {"--strategy", "1-1-1"},                              // needs --team-size 3
      {"--team-size", "3", "--strategy", "4-4-2"},          // not a strategy
      {"--team-size", "3", "--robot", "1"},
      {"--team-size", "3", "--zone", "diagonal"},
      {"--team-size", "3", "--strategy", "1-1-1", "--strategies", "/nonexistent/s.json"},
  };
  for (const auto& extra : bad) {
    std::vector<std::string> args = {kPlay,    "host",       "--vision", Local(FreePort()),
                                     "--team", "blue",       "--defend=-x",
                                     "--duration", "0.2"};
    args.insert(args.end(), extra.begin(), extra.end());
    Process p(args, dir_ / "bad.txt");
    std::string joined;
    for (const auto& a : extra) joined += a + " ";
    EXPECT_EQ(p.Wait(20s), 2) << joined << Slurp(dir_ / "bad.txt");
  }
}

}  // namespace

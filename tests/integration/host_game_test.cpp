// A game of two match hosts through `soty-play serve` over loopback UDP (127.0.0.1 only),
// bounded by --duration. The 5-minute game is run by hand: scripts/host-game.sh, docs/host.md.
#include "host_fixture.hpp"

namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

// Two hosts play one another through soty-play serve: R (blue, the shipped model) runs soty's
// referee on live vision and places the robots; O (yellow, no model) follows R's referee
// decisions as VSSReferee commands. A short game; the 5-minute one is in docs/host.md.
TEST_F(Host, TwoHostsPlayAGameWithTheSelfReferee) {
  const std::uint16_t v1 = FreePort(), v2 = FreePort(), commands = FreePort(), ref = FreePort();
  soty::net::UdpSocket placements = soty::net::UdpSocket::Listen({"127.0.0.1", 0});
  const std::uint16_t placement = placements.local_port();
  Process serve({kPlay, "serve", "--vision", Local(v1), "--vision", Local(v2), "--commands",
                 Local(commands), "--blue", "1", "--yellow", "1", "--duration", "60"},
                dir_ / "serve.txt");
  const fs::path log = dir_ / "r.h5", rstats = dir_ / "r.json", ostats = dir_ / "o.json",
                 olog = dir_ / "o.h5";
  Process o({kPlay, "host", "--vision", Local(v2), "--commands", Local(commands), "--team",
             "yellow", "--defend=+x", "--referee", Local(ref), "--placement", Local(placement),
             "--record", olog.string(), "--duration", "60", "--stats-json", ostats.string()},
            dir_ / "o.txt");
  // O's log appears at its first frame: then O is listening to the referee too, and hears R's
  // first kick-off.
  for (int i = 0; i < 300 && !fs::exists(olog); ++i) std::this_thread::sleep_for(100ms);
  ASSERT_TRUE(fs::exists(olog)) << Slurp(dir_ / "o.txt") << Slurp(dir_ / "serve.txt");
  Process r({kPlay,
             "host",
             "--vision",
             Local(v1),
             "--commands",
             Local(commands),
             "--team",
             "blue",
             "--defend=-x",
             "--model",
             SOTY_SOURCE_DIR "/models/default.h5",
             "--self-referee",
             "--minutes",
             "0.33",
             "--referee-out",
             Local(ref),
             "--record",
             log.string(),
             "--duration",
             "50",
             "--stats-json",
             rstats.string()},
            dir_ / "r.txt");
  ASSERT_EQ(r.Wait(60s), 0) << Slurp(dir_ / "r.txt");  // ends with the referee's game
  o.Signal(SIGTERM);
  ASSERT_EQ(o.Wait(10s), 0) << Slurp(dir_ / "o.txt");
  serve.Signal(SIGTERM);
  ASSERT_EQ(serve.Wait(10s), 0) << Slurp(dir_ / "serve.txt");
  const soty::io::GameLog g = soty::io::ReadGameLog(log.string());
  EXPECT_EQ(g.header.num_robots(), 2);
  ASSERT_FALSE(g.events.empty());
  EXPECT_EQ(g.events.front().kind, soty::io::EventKind::kKickoff);
  EXPECT_EQ(g.events.back().kind, soty::io::EventKind::kEnd);
  const nlohmann::json rs = ReadJson(rstats), os = ReadJson(ostats);
  EXPECT_GE(rs["placements"].get<long long>(), 1);
  EXPECT_GE(os["referee_commands"].get<long long>(), 2);  // at least KICKOFF and GAME_ON
  EXPECT_GT(os["frames"].get<long long>(), 300);
  EXPECT_EQ(rs["malformed"].get<long long>(), 0);
  // O answered the referee's kick-offs with VSSRef_Placement datagrams for yellow 0.
  std::vector<std::uint8_t> buf(soty::net::kMaxDatagram + 1);
  int answered = 0;
  while (auto d = placements.Receive(buf, 1ms)) {
    const auto p = soty::net::DecodePlacement(std::span(buf.data(), d->size));
    ASSERT_TRUE(p);
    EXPECT_EQ(p->team, soty::net::TeamColor::kYellow);
    ASSERT_EQ(p->robots.size(), 1u);
    EXPECT_GT(p->robots[0].x, 0.0);  // in O's half (+x)
    ++answered;
  }
  EXPECT_GE(answered, 1);
  EXPECT_EQ(answered, os["placements"].get<long long>());
  // O's log has the kick-offs VSSReferee (here: R's referee) called.
  const soty::io::GameLog og = soty::io::ReadGameLog(olog.string());
  int kickoffs = 0;
  for (const auto& e : og.events) kickoffs += e.kind == soty::io::EventKind::kKickoff;
  EXPECT_EQ(kickoffs, answered);
}

}  // namespace

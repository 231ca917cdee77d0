// Issue 15's "Done when": scripts/firasim_probe.py (the FIRASim protocol only) measures
// `soty-play serve --field vss3v3` on 127.0.0.1 and every row of the table holds within 15%
// of FIRASim's figure (restitution 0.1, delay one frame). Both processes are bounded (serve by
// --duration, the probe by --timeout) and killed if they overrun. The probe's figures depend on
// simulated time (the datagrams' step) only, never on how fast the machine is; the delay row
// needs the probe's command to reach serve within the frame it answers (a loaded machine can
// make it one frame late), so a run that misses only that row is tried once more.
#include <gtest/gtest.h>

#include "host_fixture.hpp"

namespace {

const std::string kProbe = SOTY_SOURCE_DIR "/scripts/firasim_probe.py";

nlohmann::json ProbeServe(const fs::path& dir, const std::string& tag, int* probe_code) {
  const std::uint16_t vision = FreePort(), commands = FreePort();
  Process serve({kPlay, "serve", "--field", "vss3v3", "--vision", Local(vision), "--commands",
                 Local(commands), "--blue", "1", "--yellow", "0", "--duration", "40"},
                dir / ("serve-" + tag + ".log"));
  std::this_thread::sleep_for(300ms);
  const fs::path json = dir / ("probe-" + tag + ".json");
  Process probe({SOTY_PYTHON, kProbe, "--vision", Local(vision), "--commands", Local(commands),
                 "--timeout", "35", "--json", json.string()},
                dir / ("probe-" + tag + ".log"));
  *probe_code = probe.Wait(40s);
  serve.Signal(SIGTERM);
  serve.Wait(5s);
  if (*probe_code != 0 || !fs::exists(json)) return {};
  return ReadJson(json);
}

TEST_F(Host, FirasimProbeMeasuresServeWithinTheIssuesTolerances) {
  int code = 0;
  nlohmann::json j = ProbeServe(dir_, "1", &code);
  ASSERT_EQ(code, 0) << Slurp(dir_ / "probe-1.log") << Slurp(dir_ / "serve-1.log");
  if (!j["all_within"].get<bool>()) {
    bool only_delay = true;
    for (const auto& [name, row] : j["rows"].items())
      if (row.contains("within") && !row["within"].get<bool>() && name != "delay")
        only_delay = false;
    if (only_delay) {
      j = ProbeServe(dir_, "2", &code);
      ASSERT_EQ(code, 0) << Slurp(dir_ / "probe-2.log");
    }
  }
  for (const char* name :
       {"top_speed_40", "peak_speed_60", "t90_from_rest", "ramp", "braking_to_10pc", "turn_rate",
        "ball_at_100ms", "ball_rolling_deceleration", "wall_restitution", "push_ball_speed",
        "delay"}) {
    const auto& row = j["rows"][name];
    ASSERT_TRUE(row.is_object()) << name;
    ASSERT_TRUE(row["measured"].is_number()) << name << " was not measured";
    EXPECT_TRUE(row["within"].get<bool>())
        << name << ": " << row["measured"] << " against FIRASim's " << row["firasim"];
  }
  // The probe's wall bounce came in at about the issue's 0.75 m/s.
  EXPECT_NEAR(j["rows"]["wall_speed_in"]["measured"].get<double>(), 0.75, 0.06);
  EXPECT_TRUE(j["all_within"].get<bool>());
}

// The probe refuses to hang: with nothing sending vision it gives up (exit 3) by itself.
TEST_F(Host, FirasimProbeGivesUpWithoutVision) {
  const std::uint16_t vision = FreePort(), commands = FreePort();
  Process probe({SOTY_PYTHON, kProbe, "--vision", Local(vision), "--commands", Local(commands),
                 "--timeout", "5"},
                dir_ / "probe.log");
  EXPECT_EQ(probe.Wait(20s), 3) << Slurp(dir_ / "probe.log");
}

}  // namespace

// The sensing flags and the paper preset on soty-record sim and soty-play match: bad values
// exit 2 naming the flag; logs recorded with a slow, late, lossy camera label, make a dataset
// and train; the preset plays.
#include <gtest/gtest.h>

#include <string>

#include "common/test_util.hpp"
#include "soty/io/gamelog.hpp"

namespace {

using soty::test::RunApp;
using soty::test::TempDir;

TEST(SensingCli, BadValuesExit2NamingTheFlag) {
  const TempDir dir("sensing_cli");
  const std::string out = " --out " + dir.Path("logs");
  struct Case {
    std::string app, args, flag;
  };
  const Case cases[] = {
      {"soty-record", "sim --games 1 --camera-period -1" + out, "--camera-period"},
      {"soty-record", "sim --games 1 --vision-latency 5" + out, "--vision-latency"},
      {"soty-record", "sim --games 1 --frame-drop 0.95" + out, "--frame-drop"},
      {"soty-record", "sim --games 1 --rf-latency 3" + out, "--rf-latency"},
      {"soty-record", "sim --games 1 --preset paper2000" + out, "--preset"},
      {"soty-record", "sim --games 1 --preset paper1997 --field vss3v3" + out, "--preset"},
      {"soty-play", "match --games 1 --camera-period 2", "--camera-period"},
      {"soty-play", "match --games 1 --vision-latency -0.1", "--vision-latency"},
      {"soty-play", "match --games 1 --frame-drop 1", "--frame-drop"},
      {"soty-play", "match --games 1 --rf-latency -1", "--rf-latency"},
      {"soty-play", "match --games 1 --preset paper1997 --vision-latency 0.1", "--preset"},
      {"soty-play", "match --games 1 --preset paper1997 --field vss3v3", "--preset"},
  };
  for (const Case& c : cases) {
    const soty::test::RunResult r = RunApp(c.app, c.args);
    EXPECT_EQ(r.code, 2) << c.app << " " << c.args << "\n" << r.all();
    EXPECT_NE(r.all().find(c.flag), std::string::npos) << c.app << " " << c.args << "\n"
                                                        << r.all();
  }
}

TEST(SensingCli, LogsOfASlowLateLossyCameraLabelAndTrain) {
  const TempDir dir("sensing_cli");
  const std::string logs = dir.Path("logs");
  const std::string sensing =
      " --camera-period 0.05 --vision-latency 0.05 --frame-drop 0.1 --rf-latency 0.02 --predict";
  soty::test::RunOk(std::string(SOTY_BIN_DIR) + "/soty-record -q sim --games 2 --minutes 0.5 "
                    "--seed 4 --out " + logs + sensing);
  // Same seed, same bytes.
  soty::test::RunOk(std::string(SOTY_BIN_DIR) + "/soty-record -q sim --games 1 --minutes 0.5 "
                    "--seed 4 --out " + dir.Path("again") + sensing);
  EXPECT_EQ(soty::test::ReadFile(logs + "/game-000.h5"),
            soty::test::ReadFile(dir.Path("again") + "/game-000.h5"));
  const soty::io::GameLog log = soty::io::ReadGameLog(logs + "/game-000.h5");
  int unobserved = 0;
  for (std::int64_t i = 0; i < log.num_frames(); ++i) unobserved += !log.BallObserved(i);
  // A camera frame every third frame, a tenth of them lost: those are unobserved.
  EXPECT_GT(unobserved, log.num_frames() / 60);
  EXPECT_LT(unobserved, log.num_frames() / 15);
  EXPECT_NE(log.header.notes.find("vision latency 0.05"), std::string::npos) << log.header.notes;
  for (const char* g : {"/game-000.h5", "/game-001.h5"})
    soty::test::RunOk(std::string(SOTY_BIN_DIR) + "/soty-label -q auto " + logs + g);
  soty::test::RunOk(std::string(SOTY_BIN_DIR) + "/soty-train -q dataset " + logs +
                    "/game-000.h5 " + logs + "/game-001.h5 --out " + dir.Path("ds.h5"));
  soty::test::RunOk(std::string(SOTY_BIN_DIR) + "/soty-train -q fit " + dir.Path("ds.h5") +
                    " --out " + dir.Path("model.h5") + " --epochs 2");
}

int GoalsFor(const std::string& json) {
  const std::size_t at = json.find("\"goals_for\": ");
  EXPECT_NE(at, std::string::npos) << json;
  return at == std::string::npos ? -1 : std::stoi(json.substr(at + 13));
}

double MeanGoals(const std::string& json, int games) {
  const std::size_t at = json.find("\"goals_against\": ");
  EXPECT_NE(at, std::string::npos) << json;
  if (at == std::string::npos) return -1;
  return (GoalsFor(json) + std::stoi(json.substr(at + 17))) / static_cast<double>(games);
}

TEST(SensingCli, ThePaperPresetScoresAtThePapersRates) {
  // Calibrated (docs/paper-preset.md, "The paper preset"): a solo R about 4.4 goals in 5 minutes
  // (the paper: 3 to 5; 18.8 before the host at the camera's rate, the firmware finishing its
  // moves and the restarts by hand; 8.2 with the hosts tracking the dead reckoning and 15 s
  // restarts; 34 without the preset), a one-on-one game about 2.9 (Table 1: 2.8; 4.7 with 15 s
  // restarts). Bands a regression to either old rate would leave.
  const std::string run = std::string(SOTY_BIN_DIR) +
                          "/soty-play -q match --minutes 5 --seed 1997 --threads 2 --json "
                          "--preset paper1997";
  const double solo = MeanGoals(soty::test::RunOk(run + " --solo --games 20"), 20);
  EXPECT_GE(solo, 3.0);
  EXPECT_LE(solo, 6.5);
  const double duel = MeanGoals(soty::test::RunOk(run + " --games 12"), 12);
  EXPECT_GE(duel, 1.8);
  EXPECT_LE(duel, 4.0);
  const std::string plain = soty::test::RunOk(
      std::string(SOTY_BIN_DIR) +
      "/soty-play -q match --solo --games 4 --minutes 5 --seed 1997 --threads 2 --json");
  EXPECT_GT(MeanGoals(plain, 4), 3 * solo);
}

}  // namespace

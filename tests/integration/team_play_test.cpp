// soty-play match --team-size 3 and soty-play areas: a short three-a-side game with the team
// statistics in the JSON, the areas figures, and bad input (exit 2 naming file and field or
// the option).
#include <gtest/gtest.h>

#include <filesystem>

#include <nlohmann/json.hpp>

#include "common/test_util.hpp"

namespace soty {
namespace {

using test::RunApp;
using test::TempDir;

TEST(TeamPlay, AShortThreeASideMatchReportsTheTeamStatistics) {
  const auto r = RunApp("soty-play", "match --team-size 3 --strategy 1-1-1 --zone modified "
                                     "--opponent-strategy 0-2-1 --opponent-zone plain --games 2 "
                                     "--minutes 0.5 --json -q");
  ASSERT_EQ(r.code, 0) << r.all();
  const nlohmann::json j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("team")) << r.out;
  for (const char* k : {"stalls", "teammate_collisions", "conceded_after_foul", "fouls_for"}) {
    EXPECT_TRUE(j["team"][k]["R"].contains("mean")) << k;
    EXPECT_TRUE(j["team"][k]["O"].contains("mean")) << k;
  }
  EXPECT_EQ(j["team_games"].size(), 2u);
  // The text summary names both teams' play.
  const auto t = RunApp("soty-play", "match --team-size 3 --strategy 3-0-0 --games 1 "
                                     "--minutes 0.2 --no-set-plays -q");
  ASSERT_EQ(t.code, 0) << t.all();
  EXPECT_NE(t.out.find("R 3-0-0, modified zone; O independent ASMs"), std::string::npos) << t.out;
  EXPECT_NE(t.out.find("teammate collisions"), std::string::npos) << t.out;
}

TEST(TeamPlay, BadInputExitsTwoNamingTheFileAndField) {
  const TempDir dir;
  const std::string bad = dir.Path("strategies.json");
  test::WriteFile(bad, R"({"format": "soty-strategies-1", "strategies": [{"name": "x",
      "robots": [{"role": "keeper", "area": {"rects": [[-0.5, 0, -0.5, 0.5]], "home": [-0.2, 0]}}]}]})");
  auto r = RunApp("soty-play", "match --team-size 3 --strategy x --games 1 --minutes 0.1 "
                               "--strategies '" + bad + "'");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find(bad), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/strategies/0/robots"), std::string::npos) << r.err;
  const std::string plays = dir.Path("plays.json");
  test::WriteFile(plays, R"({"format": "soty-set-plays-1", "plays": [{"restart": "corner",
      "taker": "us", "seconds": 1, "moves": []}]})");
  r = RunApp("soty-play", "match --team-size 3 --strategy 1-1-1 --games 1 --minutes 0.1 "
                          "--set-plays '" + plays + "'");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find(plays), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/plays/0/restart"), std::string::npos) << r.err;
  r = RunApp("soty-play", "match --team-size 3 --strategy 4-4-2 --games 1 --minutes 0.1");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("--strategy"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("1-1-1"), std::string::npos) << r.err;
  r = RunApp("soty-play", "match --strategy 1-1-1 --games 1 --minutes 0.1");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("--team-size 3"), std::string::npos) << r.err;
  r = RunApp("soty-play", "match --team-size 2 --games 1 --minutes 0.1");
  EXPECT_EQ(r.code, 2) << r.all();
}

TEST(TeamPlay, AreasWritesAFigurePerStrategy) {
  const TempDir dir;
  const auto r = RunApp("soty-play", "areas --field vss3v3 --out-dir '" + dir.Path("img") + "'");
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* s : {"3-0-0", "1-1-1", "0-2-1"}) {
    EXPECT_TRUE(std::filesystem::exists(dir.Path(std::string("img/areas-") + s + ".png"))) << s;
  }
  // A second run refuses the existing pictures (exit 2, naming one), as `figures`; nothing is
  // touched; --overwrite replaces them.
  const auto before = std::filesystem::last_write_time(dir.Path("img/areas-3-0-0.png"));
  const auto again =
      RunApp("soty-play", "areas --field vss3v3 --out-dir '" + dir.Path("img") + "'");
  EXPECT_EQ(again.code, 2) << again.all();
  EXPECT_NE(again.err.find("areas-3-0-0.png"), std::string::npos) << again.err;
  EXPECT_NE(again.err.find("--overwrite"), std::string::npos) << again.err;
  EXPECT_EQ(std::filesystem::last_write_time(dir.Path("img/areas-3-0-0.png")), before);
  const auto forced =
      RunApp("soty-play", "areas --field vss3v3 --overwrite --out-dir '" + dir.Path("img") + "'");
  EXPECT_EQ(forced.code, 0) << forced.all();
}

}  // namespace
}  // namespace soty

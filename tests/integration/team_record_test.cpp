// Three a side end to end: soty-record sim --team-size 3 writes 3v3 logs (with fouls), the
// teacher labels them (soty-label auto: each robot of team 0 an R, its O the opponent
// nearest to the ball; tests/integration/team_labels_test.cpp) and soty-train
// dataset builds rows from them; soty-play match --team-size 3 reports restarts by kind.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "common/test_util.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"

namespace {

namespace fs = std::filesystem;
using soty::test::RunApp;

TEST(TeamRecord, ThreeASideLogsLabelAndMakeADataset) {
  soty::test::TempDir tmp;
  const fs::path out = tmp.dir() / "logs";
  for (const char* field : {"mirosot96", "vss3v3"}) {
    SCOPED_TRACE(field);
    fs::remove_all(out);
    auto r = RunApp("soty-record", "sim --team-size 3 --games 2 --minutes 1 --seed 4 --field " +
                                       std::string(field) + " --out " + out.string());
    ASSERT_EQ(r.code, 0) << r.all();
    bool foul = false;
    for (int i = 0; i < 2; ++i) {
      const soty::io::GameLog log =
          soty::io::ReadGameLog((out / ("game-00" + std::to_string(i) + ".h5")).string());
      ASSERT_EQ(log.header.num_robots(), 6);
      EXPECT_EQ(log.header.field.name, field);
      EXPECT_EQ(log.header.field, *soty::FieldGeometry::FromName(field));
      for (const soty::io::Event& e : log.events)
        foul = foul || e.kind == soty::EventKind::kPenaltyKick ||
               e.kind == soty::EventKind::kFreeKick || e.kind == soty::EventKind::kGoalKick;
    }
    EXPECT_TRUE(foul) << "two minutes of three a side without a foul";
    const std::string logs = (out / "game-000.h5").string() + " " + (out / "game-001.h5").string();
    r = RunApp("soty-label", "auto " + logs);
    ASSERT_EQ(r.code, 0) << r.all();
    const soty::io::LabelSet labels =
        soty::io::ReadLabels((out / "game-000.labels.h5").string());
    EXPECT_EQ(labels.log_num_frames, 3600);
    const fs::path ds = tmp.dir() / "ds.h5";
    r = RunApp("soty-train", "dataset " + logs + " --overwrite --out " + ds.string());
    ASSERT_EQ(r.code, 0) << r.all();
    EXPECT_TRUE(fs::exists(ds));
    EXPECT_NE(r.all().find("none"), std::string::npos) << r.all();
  }
}

TEST(TeamRecord, MatchReportsRestartsByKind) {
  const auto r = RunApp("soty-play", "match --team-size 3 --games 2 --minutes 1 --json");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("\"team_size\": 3"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"free_kick\""), std::string::npos) << r.out;
  const auto bad = RunApp("soty-play", "match --team-size 2 --games 1");
  EXPECT_EQ(bad.code, 2) << bad.all();
  EXPECT_NE(bad.err.find("--team-size"), std::string::npos) << bad.err;
}

}  // namespace

// Three a side's learning end to end (issue 29): two short vss3v3 games of the 1-1-1 zone
// teams (soty-play match --team-size 3 --record), the teacher labels each home robot
// (soty-label auto: GAME.labels.h5 for robot 0, GAME.robotK.labels.h5 for robots 1 and 2,
// each as rules::TeachRobotLabels gives it), soty-train dataset takes rows from all three,
// fit trains a model, and soty-play match --team-size 3 --model plays with it, the same seed
// giving the same games and the model changing them. A one-on-one log keeps its one labels
// file, TeachLabels' own.
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "common/test_util.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/rules/roles.hpp"
#include "soty/rules/teacher.hpp"

namespace {

namespace fs = std::filesystem;
using soty::test::ReadFile;
using soty::test::RunApp;

const std::string kTeams =
    "-q match --team-size 3 --strategy 1-1-1 --opponent-strategy 1-1-1 --field vss3v3 "
    "--minutes 1 --games 2 ";

// The intervals without their edit times (the app stamps "now").
std::vector<soty::io::LabelInterval> Untimed(std::vector<soty::io::LabelInterval> v) {
  for (auto& l : v) l.edited_at = 0.0;
  return v;
}

TEST(TeamLabels, EachHomeRobotLabelledTrainedAndPlayed) {
  soty::test::TempDir tmp;
  const fs::path rec = tmp.dir() / "rec";
  auto r = RunApp("soty-play", kTeams + "--seed 1 --record " + rec.string());
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string g0 = (rec / "game-000.h5").string(), g1 = (rec / "game-001.h5").string();
  r = RunApp("soty-label", "auto " + g0 + " " + g1);
  ASSERT_EQ(r.code, 0) << r.all();
  std::set<int> robots_with_labels;
  for (const std::string& g : {g0, g1}) {
    const soty::io::GameLog log = soty::io::ReadGameLog(g);
    ASSERT_EQ(log.header.num_robots(), 6);
    for (int k = 0; k < 3; ++k) {
      SCOPED_TRACE(g + " robot " + std::to_string(k));
      const std::string path = soty::rules::RobotLabelsPath(g, log.header, k);
      EXPECT_EQ(path, k == 0 ? soty::io::LabelsPathFor(g)
                             : (rec / (fs::path(g).stem().string() + ".robot" + std::to_string(k) +
                                       ".labels.h5"))
                                   .string());
      EXPECT_NE(r.out.find("-> " + path), std::string::npos) << r.out;
      const soty::io::LabelSet labels = soty::io::ReadLabels(path, log.header.uuid);
      const soty::io::LabelSet teacher = soty::rules::TeachRobotLabels(log, k);
      EXPECT_EQ(labels.uuid, teacher.uuid);
      EXPECT_EQ(Untimed(labels.intervals), Untimed(teacher.intervals));
      if (!labels.intervals.empty()) robots_with_labels.insert(k);
    }
    EXPECT_FALSE(fs::exists(rec / (fs::path(g).stem().string() + ".robot0.labels.h5")));
  }
  EXPECT_EQ(robots_with_labels.size(), 3u);

  // The dataset, from a glob that also names the labels files.
  std::string all;
  for (const auto& e : fs::directory_iterator(rec))
    if (e.path().extension() == ".h5") all += " " + e.path().string();
  const fs::path ds = tmp.dir() / "team.h5";
  r = RunApp("soty-train", "dataset" + all + " --out " + ds.string() + " --none-ratio 1");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("from 2 logs (6 labelled home robots)"), std::string::npos) << r.out;
  // A robot's labels file is an input: never the --out, --overwrite or not.
  const std::string robot1 = (rec / "game-000.robot1.labels.h5").string();
  const std::string before = ReadFile(robot1);
  const auto bad = RunApp("soty-train", "dataset " + g0 + " --overwrite --out " + robot1);
  EXPECT_EQ(bad.code, 2) << bad.all();
  EXPECT_NE(bad.err.find("--out"), std::string::npos) << bad.err;
  EXPECT_EQ(ReadFile(robot1), before);
  const soty::io::Dataset d = soty::io::ReadDataset(ds.string());
  ASSERT_EQ(d.sources.size(), 6u);
  std::vector<int> rows(6, 0);
  for (std::int32_t s : d.source) ++rows[static_cast<std::size_t>(s)];
  for (int s = 0; s < 6; ++s) EXPECT_GT(rows[static_cast<std::size_t>(s)], 0) << "source " << s;

  const fs::path model = tmp.dir() / "team-model.h5";
  r = RunApp("soty-train", "-q fit " + ds.string() + " --out " + model.string() + " --seed 1");
  ASSERT_EQ(r.code, 0) << r.all();

  // The team plays with it; the same seed gives the same games; the model changes them.
  std::vector<soty::io::GameLog> games[3];
  std::string outs[3];
  const std::string runs[3] = {"--model " + model.string(), "--model " + model.string(), ""};
  for (int i = 0; i < 3; ++i) {
    const fs::path dir = tmp.dir() / ("play" + std::to_string(i));
    r = RunApp("soty-play", kTeams + "--seed 5 --json " + runs[i] + " --record " + dir.string());
    ASSERT_EQ(r.code, 0) << r.all();
    outs[i] = r.out;
    for (const char* g : {"game-000.h5", "game-001.h5"})
      games[i].push_back(soty::io::ReadGameLog((dir / g).string()));
  }
  // The same, but for the record folders the JSON names.
  std::string second = outs[1];
  for (std::size_t at; (at = second.find("/play1/")) != std::string::npos;)
    second.replace(at, 7, "/play0/");
  EXPECT_EQ(outs[0], second);
  EXPECT_NE(outs[0].find("\"team_size\": 3"), std::string::npos) << outs[0];
  EXPECT_NE(outs[0].find(model.string()), std::string::npos) << outs[0];
  for (int g = 0; g < 2; ++g) {
    EXPECT_EQ(games[0][static_cast<std::size_t>(g)].robots,
              games[1][static_cast<std::size_t>(g)].robots);
    EXPECT_EQ(ReadFile(tmp.dir() / "play0" / ("game-00" + std::to_string(g) + ".h5")),
              ReadFile(tmp.dir() / "play1" / ("game-00" + std::to_string(g) + ".h5")));
  }
  EXPECT_TRUE(games[0][0].robots != games[2][0].robots || games[0][1].robots != games[2][1].robots)
      << "the model never changed the play";
}

TEST(TeamLabels, OneOnOneKeepsItsOneLabelsFile) {
  soty::test::TempDir tmp;
  const fs::path rec = tmp.dir() / "rec";
  auto r = RunApp("soty-record", "-q sim --games 1 --minutes 1 --seed 3 --out " + rec.string());
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string g = (rec / "game-000.h5").string();
  r = RunApp("soty-label", "auto " + g);
  ASSERT_EQ(r.code, 0) << r.all();
  int files = 0;
  for (const auto& e : fs::directory_iterator(rec)) files += e.path().extension() == ".h5";
  EXPECT_EQ(files, 2);  // the log and GAME.labels.h5
  const soty::io::GameLog log = soty::io::ReadGameLog(g);
  const soty::io::LabelSet labels = soty::io::ReadLabels(soty::io::LabelsPathFor(g));
  const soty::io::LabelSet teacher = soty::rules::TeachLabels(log, 0, 1);
  EXPECT_EQ(labels.uuid, teacher.uuid);
  EXPECT_EQ(Untimed(labels.intervals), Untimed(teacher.intervals));
  EXPECT_FALSE(labels.intervals.empty());
}

}  // namespace

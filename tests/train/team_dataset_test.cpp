// Datasets of three a side (docs/training.md): rows from each labelled home robot, each
// against the opponent nearest to the ball (RobotSituationTrack, rules::TracksOf), the same
// stoppage mask and none sampling; labels files found per robot (rules::RobotLabelsPath);
// one-on-one logs read as before.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <set>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/rules/roles.hpp"
#include "soty/train/dataset.hpp"

namespace soty::train {
namespace {

namespace fs = std::filesystem;

constexpr double kDt = 1.0 / 60.0;

// Six robots (team 0: 0 to 2, defending -x; team 1: 3 to 5) on smooth curves; the ball
// wanders, so the opponent nearest to it changes now and then.
io::GameLog MakeTeamLog(const std::string& uuid, std::int64_t n) {
  io::GameLog log;
  log.header.uuid = uuid;
  log.header.frame_period = kDt;
  log.header.robot_team = {0, 0, 0, 1, 1, 1};
  log.header.robot_id = {0, 1, 2, 0, 1, 2};
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    log.time.push_back(t);
    log.ball.push_back({0.5 * std::sin(0.9 * t), 0.3 * std::cos(1.3 * t)});
    for (int k = 0; k < 6; ++k) {
      const double s = k < 3 ? -1.0 : 1.0, a = 0.8 * k;
      log.robots.push_back({{s * (0.15 + 0.1 * (k % 3)) + 0.15 * std::sin(t + a),
                             -0.3 + 0.3 * (k % 3) + 0.1 * std::cos(0.7 * t + a)},
                            WrapAngle(0.3 * t + a)});
      log.action.push_back(-1);
    }
  }
  return log;
}

io::LabelInterval Interval(std::int64_t a, std::int64_t b, LabelClass c) {
  io::LabelInterval l;
  l.start_frame = a;
  l.end_frame = b;
  l.cls = c;
  l.annotator = "test";
  return l;
}

LabelledLog Robot(const io::GameLog& log, int k, std::vector<io::LabelInterval> iv) {
  LabelledLog l;
  l.path = log.header.uuid + ".h5";
  l.log = log;
  l.labels.uuid = "labels-" + std::to_string(k);
  l.labels.log_uuid = log.header.uuid;
  l.labels.log_num_frames = log.num_frames();
  l.labels.intervals = std::move(iv);
  l.home_robot = k;
  return l;
}

TEST(TeamDataset, RowsFromEveryLabelledHomeRobotAgainstItsFramesO) {
  const io::GameLog log = MakeTeamLog("team-log", 600);
  // The ball's nearest opponent changes in these 10 s (else the test would not tell O apart).
  const rules::RobotTracks t0 = rules::TracksOf(log, 0, "team-log.h5");
  std::set<int> os(t0.opponent_robot.begin(), t0.opponent_robot.end());
  ASSERT_GE(os.size(), 2u);
  const std::vector<LabelledLog> logs = {
      Robot(log, 0, {Interval(100, 149, LabelClass::kSweepBall)}),
      Robot(log, 1, {Interval(200, 239, LabelClass::kBlock)}),
      Robot(log, 2,
            {Interval(300, 309, LabelClass::kSweepBall), Interval(400, 419, LabelClass::kNone)})};
  DatasetOptions o;
  o.seed = 5;
  const io::Dataset ds = BuildDataset(logs, o);
  ASSERT_EQ(ds.sources, (std::vector<std::string>{"team-log", "team-log", "team-log"}));
  // Positives and explicit none rows of each robot, and none_ratio 1 sampled rows per positive.
  std::vector<std::int64_t> per_source(3, 0);
  for (std::size_t i = 0; i < ds.size(); ++i) ++per_source[static_cast<std::size_t>(ds.source[i])];
  EXPECT_EQ(per_source, (std::vector<std::int64_t>{100, 80, 40}));
  EXPECT_EQ(CountClasses(ds.y), (ClassCounts{50 + 40 + 30, 60, 40}));
  for (int k = 0; k < 3; ++k) {
    const std::vector<SituationVector> track =
        RobotSituationTrack(log, k, o.situation, "team-log.h5");
    for (std::size_t i = 0; i < ds.size(); ++i)
      if (ds.source[i] == k) {
        ASSERT_EQ(ds.X[i], track[static_cast<std::size_t>(ds.frame[i])]) << k << " row " << i;
      }
  }
  // SituationTrack is R of HomeAndOpponent (robot 0) by the same rule; against robot 3 alone
  // the rows differ where O is another robot.
  const std::vector<SituationVector> nearest = RobotSituationTrack(log, 0, o.situation, "a");
  EXPECT_EQ(nearest, SituationTrack(log, 0, o.situation, "a"));
  std::vector<Pose> home, three;
  for (std::int64_t f = 0; f < log.num_frames(); ++f) {
    home.push_back(log.robot(f, 0));
    three.push_back(log.robot(f, 3));
  }
  const std::vector<SituationVector> against_3 = ComputeSituationTrack(
      log.header.field, Side::kNegX, log.time, log.ball, home, three, {}, o.situation);
  std::size_t differ = 0;
  for (std::size_t f = 0; f < nearest.size(); ++f)
    if (t0.opponent_robot[f] != 3) differ += nearest[f] != against_3[f];
  EXPECT_GT(differ, 0u);
  // The none draw is seeded per robot: the same labels for two robots draw other frames.
  std::vector<LabelledLog> same = {Robot(log, 0, {Interval(100, 149, LabelClass::kSweepBall)}),
                                   Robot(log, 1, {Interval(100, 149, LabelClass::kSweepBall)})};
  o.none_ratio = 1.0;
  const io::Dataset d2 = BuildDataset(same, o);
  std::set<std::int64_t> a, b;
  for (std::size_t i = 0; i < d2.size(); ++i)
    if (d2.y[i] == LabelClass::kNone) (d2.source[i] == 0 ? a : b).insert(d2.frame[i]);
  EXPECT_EQ(a.size(), 50u);
  EXPECT_NE(a, b);
  // A robot once only; a robot of the other team is refused.
  std::vector<LabelledLog> twice = {logs[0], logs[0]};
  EXPECT_THROW(BuildDataset(twice, o), DataError);
  std::vector<LabelledLog> theirs = {Robot(log, 4, {Interval(100, 149, LabelClass::kBlock)})};
  EXPECT_THROW(BuildDataset(theirs, o), DataError);
}

TEST(TeamDataset, OneOpponentRowsAreSituationTracksRows) {
  io::GameLog log = MakeTeamLog("one", 300);
  io::GameLog one = log;
  one.header.robot_team = {0, 1};
  one.header.robot_id = {0, 0};
  one.robots.clear();
  one.action.clear();
  for (std::int64_t f = 0; f < log.num_frames(); ++f) {
    one.robots.push_back(log.robot(f, 1));
    one.robots.push_back(log.robot(f, 4));
    one.action.insert(one.action.end(), {-1, -1});
  }
  const SituationParams p;
  EXPECT_EQ(RobotSituationTrack(one, 0, p, "one.h5"), SituationTrack(one, 0, p, "one.h5"));
  EXPECT_EQ(RobotSituationTrack(one, 1, p, "one.h5"), SituationTrack(one, 1, p, "one.h5"));
}

TEST(TeamDataset, FromFilesTakesEachHomeRobotsLabelsFile) {
  const test::TempDir tmp;
  const io::GameLog log = MakeTeamLog("file-team", 300);
  const std::string path = (tmp.dir() / "g.h5").string();
  {
    io::GameLogWriter w(path, log.header, true);
    for (std::int64_t i = 0; i < 300; ++i) {
      io::FrameRecord f;
      f.time = log.time[static_cast<std::size_t>(i)];
      f.ball = log.ball[static_cast<std::size_t>(i)];
      for (int k = 0; k < 6; ++k) f.robots.push_back(log.robot(i, k));
      f.action.assign(6, -1);
      w.Append(f);
    }
    w.Close();
  }
  const io::GameLog read = io::ReadGameLog(path);
  DatasetOptions o;
  const std::vector<std::string> paths = {path};
  try {
    BuildDatasetFromFiles(paths, o);
    FAIL() << "a team log without labels was accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("labels"), std::string::npos) << e.what();
  }
  // Robots 0 and 2 labelled, robot 1 not: their rows, robot 1's left out.
  LabelledLog r0 = Robot(read, 0, {Interval(40, 99, LabelClass::kSweepBall)});
  LabelledLog r2 = Robot(read, 2, {Interval(150, 169, LabelClass::kBlock)});
  r0.path = r2.path = path;
  io::WriteLabels(rules::RobotLabelsPath(path, read.header, 0), r0.labels);
  io::WriteLabels(rules::RobotLabelsPath(path, read.header, 2), r2.labels);
  EXPECT_TRUE(fs::exists(tmp.dir() / "g.labels.h5"));
  EXPECT_TRUE(fs::exists(tmp.dir() / "g.robot2.labels.h5"));
  // A glob of the folder names the labels files too: they are skipped.
  const std::vector<std::string> glob = {path, (tmp.dir() / "g.labels.h5").string(),
                                         (tmp.dir() / "g.robot2.labels.h5").string()};
  const io::Dataset from_files = BuildDatasetFromFiles(glob, o);
  const std::vector<LabelledLog> in_memory = {r0, r2};
  EXPECT_EQ(from_files, BuildDataset(in_memory, o));
  EXPECT_EQ(from_files.sources.size(), 2u);
  EXPECT_EQ(CountClasses(from_files.y), (ClassCounts{80, 60, 20}));
}

}  // namespace
}  // namespace soty::train

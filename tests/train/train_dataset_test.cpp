// Dataset building from in-memory logs and labels: rows, classes, sampling ratio, seeded
// determinism, stoppages, target encoding.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <numbers>
#include <set>

#include <gtest/gtest.h>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/features/situation.hpp"
#include "soty/train/dataset.hpp"

namespace soty::train {
namespace {

namespace fs = std::filesystem;

constexpr double kDt = 1.0 / 60.0;

// Two robots, team 0 defends -x, team 1 defends +x; everyone moves on smooth curves.
io::GameLog MakeLog(const std::string& uuid, std::int64_t n) {
  io::GameLog log;
  log.header.uuid = uuid;
  log.header.frame_period = kDt;
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) * kDt;
    log.time.push_back(t);
    log.ball.push_back({0.4 * std::sin(0.7 * t), 0.3 * std::cos(1.1 * t)});
    log.robots.push_back({{-0.3 + 0.1 * std::sin(t), 0.2 * std::cos(0.5 * t)}, WrapAngle(0.3 * t)});
    log.robots.push_back(
        {{0.3 + 0.1 * std::cos(t), -0.2 * std::sin(0.9 * t)}, WrapAngle(2.0 - 0.2 * t)});
    log.action.push_back(-1);
    log.action.push_back(-1);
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

LabelledLog Make(const std::string& uuid, std::int64_t n, std::vector<io::LabelInterval> iv) {
  LabelledLog l;
  l.path = uuid + ".h5";
  l.log = MakeLog(uuid, n);
  l.labels.uuid = "labels-" + uuid;
  l.labels.log_uuid = uuid;
  l.labels.log_num_frames = n;
  l.labels.intervals = std::move(iv);
  return l;
}

TEST(TrainDataset, PositivesOnlyGivesExactlyTheLabelledFramesWithTheirVariables) {
  std::vector<LabelledLog> logs = {
      Make("log-a", 600,
           {Interval(100, 149, LabelClass::kSweepBall), Interval(300, 319, LabelClass::kBlock)})};
  DatasetOptions o;
  o.none_ratio = 0.0;
  const io::Dataset ds = BuildDataset(logs, o);
  ASSERT_EQ(ds.size(), 70u);
  EXPECT_EQ(CountClasses(ds.y), (ClassCounts{0, 50, 20}));
  ASSERT_EQ(ds.sources, std::vector<std::string>{"log-a"});
  EXPECT_EQ(ds.feature_names.size(), 10u);
  EXPECT_EQ(ds.feature_names[0], "theta_BR");
  const auto track = SituationTrack(logs[0].log, 0, o.situation, "log-a.h5");
  for (std::size_t i = 0; i < ds.size(); ++i) {
    const std::int64_t f = ds.frame[i];
    EXPECT_EQ(ds.source[i], 0);
    EXPECT_EQ(ds.y[i], f < 200 ? LabelClass::kSweepBall : LabelClass::kBlock);
    EXPECT_TRUE((f >= 100 && f <= 149) || (f >= 300 && f <= 319)) << f;
    EXPECT_EQ(ds.X[i], track[static_cast<std::size_t>(f)]);
  }
  EXPECT_TRUE(std::is_sorted(ds.frame.begin(), ds.frame.end()));
}

TEST(TrainDataset, SituationTrackMatchesTheFeaturesFromR_sPointOfView) {
  const LabelledLog l = Make("log-v", 200, {});
  SituationParams p;
  const auto track = SituationTrack(l.log, 0, p, l.path);
  ASSERT_EQ(track.size(), 200u);
  // Frame 120: velocities over the 0.1 s window from the recorded positions.
  const std::size_t i = 120;
  std::vector<Vec2> home, opp;
  for (std::size_t k = 0; k < 200; ++k) {
    home.push_back(l.log.robot(static_cast<std::int64_t>(k), 0).position);
    opp.push_back(l.log.robot(static_cast<std::int64_t>(k), 1).position);
  }
  Scene s;
  s.ball = l.log.ball[i];
  s.ball_velocity = EstimateVelocity(l.log.time, l.log.ball, i, p.velocity_window);
  s.home = l.log.robot(static_cast<std::int64_t>(i), 0);
  s.home_velocity = EstimateVelocity(l.log.time, home, i, p.velocity_window);
  s.opponent = l.log.robot(static_cast<std::int64_t>(i), 1);
  s.opponent_velocity = EstimateVelocity(l.log.time, opp, i, p.velocity_window);
  const SituationVector want = ComputeSituation(l.log.header.field, Side::kNegX, s, p);
  for (int k = 0; k < kNumSituationVariables; ++k)
    EXPECT_NEAR(track[i][static_cast<std::size_t>(k)], want[static_cast<std::size_t>(k)], 1e-12)
        << kSituationNames[static_cast<std::size_t>(k)];

  // Home team 1: R is robot 1, defending +x; its D_BR is the ball's distance to robot 1.
  const auto other = SituationTrack(l.log, 1, p, l.path);
  const double d = (l.log.ball[i] - l.log.robot(static_cast<std::int64_t>(i), 1).position).Norm();
  EXPECT_NEAR(other[i][kDBR], d, 1e-12);
  EXPECT_NEAR(other[i][kDBO], track[i][kDBR], 1e-12);
}

TEST(TrainDataset, NoneRatioSamplesUnlabelledFramesOnly) {
  std::vector<LabelledLog> logs = {
      Make("log-a", 1000,
           {Interval(100, 199, LabelClass::kSweepBall), Interval(500, 539, LabelClass::kBlock)})};
  for (double ratio : {0.5, 1.0, 2.5}) {
    DatasetOptions o;
    o.none_ratio = ratio;
    const io::Dataset ds = BuildDataset(logs, o);
    const auto c = CountClasses(ds.y);
    EXPECT_EQ(c[LabelClass::kSweepBall], 100);
    EXPECT_EQ(c[LabelClass::kBlock], 40);
    EXPECT_EQ(c[LabelClass::kNone], std::llround(ratio * 140.0)) << ratio;
    std::set<std::int64_t> frames(ds.frame.begin(), ds.frame.end());
    EXPECT_EQ(frames.size(), ds.size()) << "a frame was sampled twice";
    for (std::size_t i = 0; i < ds.size(); ++i) {
      if (ds.y[i] != LabelClass::kNone) continue;
      const std::int64_t f = ds.frame[i];
      EXPECT_FALSE((f >= 100 && f <= 199) || (f >= 500 && f <= 539)) << f;
    }
  }
}

TEST(TrainDataset, ExplicitNoneIntervalsAreNoneRowsAndAreNotSampledAgain) {
  std::vector<LabelledLog> logs = {Make(
      "log-a", 400, {Interval(10, 29, LabelClass::kNone), Interval(50, 59, LabelClass::kBlock)})};
  DatasetOptions o;
  o.none_ratio = 0.0;
  io::Dataset ds = BuildDataset(logs, o);
  EXPECT_EQ(CountClasses(ds.y), (ClassCounts{20, 0, 10}));
  o.none_ratio = 3.0;
  ds = BuildDataset(logs, o);
  EXPECT_EQ(CountClasses(ds.y), (ClassCounts{20 + 30, 0, 10}));
  std::set<std::int64_t> frames(ds.frame.begin(), ds.frame.end());
  EXPECT_EQ(frames.size(), ds.size());
}

TEST(TrainDataset, SamplingIsSeededAndDeterministic) {
  std::vector<LabelledLog> logs = {Make("log-a", 800, {Interval(100, 199, LabelClass::kSweepBall)}),
                                   Make("log-b", 800, {Interval(300, 349, LabelClass::kBlock)})};
  DatasetOptions o;
  o.none_ratio = 1.0;
  o.seed = 7;
  const io::Dataset a = BuildDataset(logs, o);
  const io::Dataset b = BuildDataset(logs, o);
  EXPECT_EQ(a, b);
  EXPECT_EQ(a.sources, (std::vector<std::string>{"log-a", "log-b"}));
  o.seed = 8;
  const io::Dataset c = BuildDataset(logs, o);
  EXPECT_NE(a.frame, c.frame);
  EXPECT_NE(a.uuid, c.uuid);
  EXPECT_EQ(CountClasses(a.y), CountClasses(c.y));
  // A log's sample does not depend on the other logs given with it.
  o.seed = 7;
  const io::Dataset only_b = BuildDataset(std::span(logs).subspan(1), o);
  std::vector<std::int64_t> b_frames;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (a.source[i] == 1) b_frames.push_back(a.frame[i]);
  EXPECT_EQ(only_b.frame, b_frames);
}

TEST(TrainDataset, UnobservedFramesAreNeverRows) {
  LabelledLog l = Make("log-u", 100, {Interval(0, 99, LabelClass::kSweepBall)});
  const std::size_t k = l.log.header.robot_team.size();
  l.log.ball_observed.assign(100, 1);
  l.log.robots_observed.assign(100 * k, 1);
  for (int f = 40; f < 45; ++f) l.log.ball_observed[f] = 0;
  l.log.robots_observed[70 * k] = 0;
  const std::vector<bool> playable = rules::PlayableFrames(l.log, {0.0});
  for (int f = 0; f < 100; ++f) EXPECT_EQ(playable[f], !(f >= 40 && f < 45) && f != 70) << f;
  std::vector<LabelledLog> logs = {l};
  for (bool skip : {true, false}) {
    DatasetOptions o;
    o.none_ratio = 0.0;
    o.skip_stoppages = skip;
    const io::Dataset ds = BuildDataset(logs, o);
    EXPECT_EQ(ds.size(), 94u);
    for (std::int64_t f : ds.frame) EXPECT_TRUE(playable[static_cast<std::size_t>(f)]) << f;
  }
}

TEST(TrainDataset, StoppagesAreLeftOut) {
  LabelledLog l = Make("log-s", 600, {Interval(0, 599, LabelClass::kSweepBall)});
  l.log.events = {{0, io::EventKind::kKickoff, 0},
                  {200, io::EventKind::kGoal, 1},
                  {230, io::EventKind::kKickoff, 0},
                  {400, io::EventKind::kFreeBall, -1},
                  {550, io::EventKind::kEnd, -1}};
  const std::vector<bool> playable = rules::PlayableFrames(l.log, {0.25});
  // 0.25 s at 60 fps: frames 0..14 after a placement are held (t - t0 < 0.25).
  auto expect_playable = [&](std::int64_t f) {
    const bool held = (f < 15) || (f >= 200 && f <= 230 + 14) || (f >= 400 && f < 415) || f >= 550;
    return !held;
  };
  for (std::int64_t f = 0; f < 600; ++f)
    EXPECT_EQ(playable[static_cast<std::size_t>(f)], expect_playable(f)) << f;

  std::vector<LabelledLog> logs = {l};
  DatasetOptions o;
  o.none_ratio = 0.0;
  o.stoppage.restart_seconds = 0.25;
  const io::Dataset ds = BuildDataset(logs, o);
  std::int64_t want = 0;
  for (std::int64_t f = 0; f < 600; ++f) want += expect_playable(f) ? 1 : 0;
  EXPECT_EQ(static_cast<std::int64_t>(ds.size()), want);
  for (std::int64_t f : ds.frame) EXPECT_TRUE(expect_playable(f)) << f;
  o.skip_stoppages = false;
  EXPECT_EQ(BuildDataset(logs, o).size(), 600u);
}

TEST(TrainDataset, BadInputsAreDataOrUsageErrors) {
  std::vector<LabelledLog> logs = {Make("log-a", 100, {Interval(10, 19, LabelClass::kBlock)})};
  DatasetOptions o;
  o.none_ratio = -1.0;
  EXPECT_THROW(BuildDataset(logs, o), UsageError);
  o = {};
  o.home_team = 2;
  EXPECT_THROW(BuildDataset(logs, o), UsageError);
  o = {};
  EXPECT_THROW(BuildDataset(std::span<const LabelledLog>(), o), UsageError);

  std::vector<LabelledLog> twice = {logs[0], logs[0]};
  EXPECT_THROW(BuildDataset(twice, o), DataError);

  std::vector<LabelledLog> wrong = logs;
  wrong[0].labels.log_uuid = "some-other-log";
  try {
    BuildDataset(wrong, o);
    FAIL() << "labels of another log accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "log-a.h5");
    EXPECT_NE(std::string(e.what()).find("some-other-log"), std::string::npos);
  }

  std::vector<LabelledLog> solo = logs;
  solo[0].log.header.robot_team = {0, 0};
  EXPECT_THROW(BuildDataset(solo, o), DataError);

  const std::string missing = "/nonexistent/dir/game.h5";
  EXPECT_THROW(BuildDatasetFromFiles(std::vector<std::string>{missing}, o), DataError);
}

TEST(TrainDataset, FromFilesNeedsALabelsFileAndMatchesTheInMemoryBuild) {
  const test::TempDir tmp;
  const fs::path& dir = tmp.dir();
  LabelledLog l =
      Make("file-log", 300,
           {Interval(40, 99, LabelClass::kSweepBall), Interval(150, 159, LabelClass::kNone)});
  l.log.events = {{0, io::EventKind::kKickoff, 0}};
  const std::string path = (dir / "g.h5").string();
  {
    io::GameLogWriter w(path, l.log.header, true);
    for (std::int64_t i = 0; i < 300; ++i) {
      io::FrameRecord f;
      f.time = l.log.time[static_cast<std::size_t>(i)];
      f.ball = l.log.ball[static_cast<std::size_t>(i)];
      f.robots = {l.log.robot(i, 0), l.log.robot(i, 1)};
      f.action = {-1, -1};
      w.Append(f);
    }
    w.AddEvent(l.log.events[0]);
    w.Close();
  }
  DatasetOptions o;
  o.seed = 3;
  const std::vector<std::string> paths = {path};
  try {
    BuildDatasetFromFiles(paths, o);
    FAIL() << "a log without labels was accepted";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_NE(std::string(e.what()).find("labels"), std::string::npos) << e.what();
  }
  io::WriteLabels(io::LabelsPathFor(path), l.labels);
  const io::Dataset from_files = BuildDatasetFromFiles(paths, o);
  l.path = path;
  l.log = io::ReadGameLog(path);
  const std::vector<LabelledLog> in_memory = {l};
  EXPECT_EQ(from_files, BuildDataset(in_memory, o));
  EXPECT_EQ(CountClasses(from_files.y), (ClassCounts{10 + 60, 60, 0}));
}

TEST(TrainDataset, RatioBeyondThePoolUsesEveryUnlabelledFrame) {
  std::vector<LabelledLog> logs = {Make("log-a", 100, {Interval(0, 79, LabelClass::kBlock)})};
  DatasetOptions o;
  o.none_ratio = 5.0;
  o.skip_stoppages = false;
  const io::Dataset ds = BuildDataset(logs, o);
  EXPECT_EQ(CountClasses(ds.y), (ClassCounts{20, 0, 80}));
}

TEST(TrainTargets, OneForTheLabelledActionZeroForTheOtherNoneBothZero) {
  EXPECT_EQ(rules::EncodeTarget(LabelClass::kSweepBall), (std::array<double, 2>{1.0, 0.0}));
  EXPECT_EQ(rules::EncodeTarget(LabelClass::kBlock), (std::array<double, 2>{0.0, 1.0}));
  EXPECT_EQ(rules::EncodeTarget(LabelClass::kNone), (std::array<double, 2>{0.0, 0.0}));
  const std::vector<LabelClass> y = {LabelClass::kNone, LabelClass::kBlock, LabelClass::kSweepBall};
  const nn::RowMatrix t = EncodeTargets(y);
  ASSERT_EQ(t.rows(), 3);
  ASSERT_EQ(t.cols(), 2);
  EXPECT_EQ(t(0, 0), 0.0);
  EXPECT_EQ(t(0, 1), 0.0);
  EXPECT_EQ(t(1, 0), 0.0);
  EXPECT_EQ(t(1, 1), 1.0);
  EXPECT_EQ(t(2, 0), 1.0);
  EXPECT_EQ(t(2, 1), 0.0);
  EXPECT_EQ(kOutputNames[0], LabelClassName(LabelClass::kSweepBall));
  EXPECT_EQ(kOutputNames[1], LabelClassName(LabelClass::kBlock));
  const rules::OutputMap m;  // the order of kOutputNames
  EXPECT_EQ(m.ClassOfDecision(-1), LabelClass::kNone);
  EXPECT_EQ(m.ClassOfDecision(0), LabelClass::kSweepBall);
  EXPECT_EQ(m.ClassOfDecision(1), LabelClass::kBlock);
}

}  // namespace
}  // namespace soty::train

// Evaluation: three-class metrics at the threshold, table and JSON output, the replay check
// and its plot.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "soty/core/error.hpp"
#include "soty/train/dataset.hpp"
#include "soty/train/evaluate.hpp"

namespace soty::train {
namespace {

namespace fs = std::filesystem;
using C = LabelClass;

// A one-layer model: sweep_ball when D_BR < 0.2 m, block when D_BO < 0.2 m (steep sigmoids,
// so the decision at threshold 0.5 is exactly these rules), the larger output wins.
nn::Model RuleModel(std::array<std::string, 2> outputs = {"sweep_ball", "block"}) {
  nn::Model m;
  m.uuid = "rule-model";
  m.net = nn::Mlp({10, 2}, 1.0);
  Eigen::MatrixXd w = Eigen::MatrixXd::Zero(2, 10);
  Eigen::VectorXd b(2);
  w(0, kDBR) = -50.0;
  b(0) = 50.0 * 0.2;
  w(1, kDBO) = -50.0;
  b(1) = 50.0 * 0.2;
  m.net.SetWeights(0, w);
  m.net.SetBias(0, b);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  m.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  m.output_names = {outputs[0], outputs[1]};
  m.threshold = 0.5;
  return m;
}

SituationVector Row(double d_br, double d_bo) {
  SituationVector x{};
  x.fill(0.5);
  x[kDBR] = d_br;
  x[kDBO] = d_bo;
  return x;
}

std::string Shell(const std::string& cmd) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  std::size_t got;
  while ((got = std::fread(buf, 1, sizeof buf, p)) > 0) out.append(buf, got);
  EXPECT_EQ(pclose(p), 0) << cmd << "\n" << out;
  return out;
}

TEST(TrainEvaluate, ScoreDecisionsByHand) {
  const std::vector<C> truth = {C::kNone,      C::kNone,  C::kNone,  C::kSweepBall,
                                C::kSweepBall, C::kBlock, C::kBlock, C::kBlock};
  const std::vector<C> decided = {C::kNone, C::kNone,  C::kBlock, C::kSweepBall,
                                  C::kNone, C::kBlock, C::kBlock, C::kSweepBall};
  const Evaluation e = ScoreDecisions(truth, decided, 0.4);
  EXPECT_EQ(e.rows, 8);
  EXPECT_DOUBLE_EQ(e.threshold, 0.4);
  EXPECT_DOUBLE_EQ(e.accuracy, 5.0 / 8.0);
  const std::array<std::array<std::int64_t, 3>, 3> want = {{{2, 0, 1}, {1, 1, 0}, {0, 1, 2}}};
  EXPECT_EQ(e.confusion, want);
  // none: P = 2/3, R = 2/3; sweep: P = 1/2, R = 1/2; block: P = 2/3, R = 2/3.
  EXPECT_NEAR(e.classes[0].precision, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.classes[0].recall, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(e.classes[1].f1, 0.5, 1e-12);
  EXPECT_NEAR(e.classes[2].f1, 2.0 / 3.0, 1e-12);
  EXPECT_EQ(e.classes[2].support, 3);
  EXPECT_NEAR(e.macro_f1, (2.0 / 3.0 + 0.5 + 2.0 / 3.0) / 3.0, 1e-12);
}

TEST(TrainEvaluate, ModelOnADatasetFollowsTheDecisionRule) {
  io::Dataset ds;
  ds.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  auto add = [&](SituationVector x, C y) {
    ds.X.push_back(x);
    ds.y.push_back(y);
    ds.source.push_back(0);
    ds.frame.push_back(static_cast<std::int64_t>(ds.frame.size()));
  };
  add(Row(0.1, 0.9), C::kSweepBall);  // -> sweep
  add(Row(0.1, 0.9), C::kSweepBall);  // -> sweep
  add(Row(0.9, 0.1), C::kBlock);      // -> block
  add(Row(0.9, 0.9), C::kBlock);      // -> none (missed)
  add(Row(0.9, 0.9), C::kNone);       // -> none
  add(Row(0.05, 0.15), C::kNone);     // -> sweep (D_BR smaller: larger output)
  ds.sources = {"log"};
  const Evaluation e = Evaluate(RuleModel(), ds, "rule.h5");
  EXPECT_EQ(e.rows, 6);
  EXPECT_DOUBLE_EQ(e.accuracy, 4.0 / 6.0);
  EXPECT_EQ(e.confusion[1][1], 2);
  EXPECT_EQ(e.confusion[2][2], 1);
  EXPECT_EQ(e.confusion[2][0], 1);
  EXPECT_EQ(e.confusion[0][0], 1);
  EXPECT_EQ(e.confusion[0][1], 1);

  // Output names in the other order: decisions follow the names, not the positions.
  const Evaluation swapped = Evaluate(RuleModel({"block", "sweep_ball"}), ds, "swapped.h5");
  EXPECT_EQ(swapped.confusion[1][2], 2);
  EXPECT_EQ(swapped.confusion[2][1], 1);

  // A stricter threshold: nothing reaches 0.9999999.
  nn::Model strict = RuleModel();
  strict.threshold = 1.0 - 1e-7;
  const Evaluation s = Evaluate(strict, ds, "");
  EXPECT_EQ(s.confusion[1][0] + s.confusion[2][0] + s.confusion[0][0], 6);

  nn::Model wrong = RuleModel({"sweep_ball", "shoot"});
  EXPECT_THROW(Evaluate(wrong, ds, "wrong.h5"), DataError);
  io::Dataset other = ds;
  other.feature_names[0] = "something_else";
  EXPECT_THROW(Evaluate(RuleModel(), other, "rule.h5"), DataError);
}

TEST(TrainEvaluate, TableNamesEveryClassAndTheConfusionMatrix) {
  const std::vector<C> truth = {C::kNone, C::kSweepBall, C::kBlock, C::kBlock};
  const std::vector<C> decided = {C::kNone, C::kSweepBall, C::kBlock, C::kNone};
  const std::string t = FormatEvaluation(ScoreDecisions(truth, decided, 0.5));
  for (const char* s : {"accuracy 0.7500", "precision", "recall", "F1", "support", "none",
                        "sweep_ball", "block", "confusion"})
    EXPECT_NE(t.find(s), std::string::npos) << s << "\n" << t;
}

TEST(TrainEvaluate, JsonHasAccuracyClassesAndConfusion) {
  const std::vector<C> truth = {C::kNone, C::kSweepBall, C::kBlock, C::kBlock, C::kNone};
  const std::vector<C> decided = {C::kNone, C::kSweepBall, C::kSweepBall, C::kBlock, C::kNone};
  const std::string json = EvaluationToJson(ScoreDecisions(truth, decided, 0.5));
  const fs::path f =
      fs::temp_directory_path() / ("soty_eval_" + std::to_string(::getpid()) + ".json");
  std::ofstream(f) << json;
  const std::string check =
      "import json,sys\n"
      "d = json.load(open(sys.argv[1]))\n"
      "assert abs(d['accuracy'] - 0.8) < 1e-12, d\n"
      "assert set(d['classes']) == {'none', 'sweep_ball', 'block'}, d\n"
      "for c in d['classes'].values(): assert set(c) >= {'precision', 'recall', 'f1', 'support'}\n"
      "assert d['classes']['block']['support'] == 2\n"
      "assert abs(d['classes']['block']['recall'] - 0.5) < 1e-12\n"
      "assert d['confusion']['labels'] == ['none', 'sweep_ball', 'block']\n"
      "assert d['confusion']['matrix'] == [[2, 0, 0], [0, 1, 0], [0, 1, 1]], d\n"
      "print('ok')\n";
  const fs::path py = f.string() + ".py";
  std::ofstream(py) << check;
  EXPECT_EQ(Shell(std::string(SOTY_PYTHON) + " " + py.string() + " " + f.string() + " 2>&1"),
            "ok\n");
  fs::remove(f);
  fs::remove(py);
}

io::GameLog StraightLog(std::int64_t n) {
  io::GameLog log;
  log.header.uuid = "replay-log";
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 60.0;
    log.time.push_back(t);
    // The ball passes R (at x = -0.4) at t = 1 s and O (at x = 0.4) at t = 5 s.
    const double bx = -0.6 + 0.2 * t;
    log.ball.push_back({bx, 0.0});
    log.robots.push_back({{-0.4, 0.05}, 0.0});
    log.robots.push_back({{0.4, -0.05}, 3.0});
    log.action.push_back(-1);
    log.action.push_back(-1);
  }
  log.events = {{0, io::EventKind::kKickoff, 0}};
  return log;
}

TEST(TrainEvaluate, ReplayCheckAppliesTheModelToEveryFrameAndPlots) {
  const std::int64_t n = 480;  // 8 s
  const io::GameLog log = StraightLog(n);
  io::LabelSet labels;
  labels.uuid = "labels";
  labels.log_uuid = log.header.uuid;
  labels.log_num_frames = n;
  io::LabelInterval sweep;
  sweep.start_frame = 30;
  sweep.end_frame = 89;
  sweep.cls = C::kSweepBall;
  io::LabelInterval none = sweep;
  none.start_frame = 150;
  none.end_frame = 209;
  none.cls = C::kNone;
  labels.intervals = {sweep, none};

  const nn::Model model = RuleModel();
  const LogEvaluation e = EvaluateLog(model, log, &labels, {}, "replay.h5");
  ASSERT_EQ(e.time.size(), static_cast<std::size_t>(n));
  ASSERT_EQ(e.output.size(), static_cast<std::size_t>(n));
  EXPECT_TRUE(e.has_labels);
  // Frame 60 (t = 1 s): the ball is on R: the sweep output is high, block low.
  EXPECT_GT(e.output[60][0], 0.99);
  EXPECT_LT(e.output[60][1], 0.01);
  EXPECT_EQ(e.decided[60], C::kSweepBall);
  // Frame 300 (t = 5 s): the ball is on O; frame 180 (t = 3 s): far from both.
  EXPECT_EQ(e.decided[300], C::kBlock);
  EXPECT_EQ(e.decided[180], C::kNone);
  // Frames held after the kick-off (rules::StoppageParams: 0.3 s, 18 frames) are not scored.
  EXPECT_FALSE(e.playable[0]);
  EXPECT_TRUE(e.playable[20]);
  EXPECT_EQ(e.frames.rows, n - 18);
  EXPECT_EQ(e.label[50], C::kSweepBall);
  EXPECT_TRUE(e.labelled[160]);
  EXPECT_FALSE(e.labelled[100]);

  const fs::path png =
      fs::temp_directory_path() / ("soty_replay_" + std::to_string(::getpid()) + ".png");
  WriteLogPlot(png.string(), e, "replay");
  const cv::Mat img = cv::imread(png.string());
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.rows, 420);
  EXPECT_GE(img.cols, 1200);
  // Not a blank canvas: lines and bands in several colours.
  EXPECT_GT(cv::norm(img, cv::Mat(img.size(), img.type(), cv::Scalar(255, 255, 255)), cv::NORM_L1),
            1e5);
  fs::remove(png);

  // JSON of the replay check: counts, and the metrics when labels exist.
  {
    const fs::path jf =
        fs::temp_directory_path() / ("soty_replay_" + std::to_string(::getpid()) + ".json");
    std::ofstream(jf) << LogEvaluationToJson(e);
    const std::string py = std::string(SOTY_PYTHON) +
                           " -c \"import json,sys; d=json.load(open(sys.argv[1])); "
                           "assert d['frames'] == 480 and d['playable_frames'] == 462, d; "
                           "assert sum(d['decided'].values()) == 462; "
                           "assert d['has_labels'] and d['rows'] == 462 and 'confusion' in d; "
                           "print('ok')\" " +
                           jf.string() + " 2>&1";
    EXPECT_EQ(Shell(py), "ok\n");
    fs::remove(jf);
  }

  // Without labels the check still runs.
  const LogEvaluation bare = EvaluateLog(model, log, nullptr, {}, "replay.h5");
  EXPECT_FALSE(bare.has_labels);
  EXPECT_EQ(bare.decided, e.decided);
  EXPECT_EQ(LogEvaluationToJson(bare).find("confusion"), std::string::npos);
  EXPECT_NE(LogEvaluationToJson(bare).find("\"has_labels\": false"), std::string::npos);

  io::LabelSet foreign = labels;
  foreign.log_uuid = "another-log";
  EXPECT_THROW(EvaluateLog(model, log, &foreign, {}, "replay.h5"), DataError);
  EXPECT_THROW(WriteLogPlot("/nonexistent/dir/plot.png", e, "x"), DataError);
}

}  // namespace
}  // namespace soty::train

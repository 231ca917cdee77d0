// soty-train end to end on small synthetic logs and labels written here: dataset -> fit ->
// evaluate (table, --json, --log --plot) -> export; and the error cases that must exit 2.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/test_util.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"

namespace {

namespace fs = std::filesystem;
using soty::LabelClass;

using Result = soty::test::RunResult;

Result Train(const std::string& args) { return soty::test::RunApp("soty-train", args); }

// A 40 s game at 60 fps: the ball wanders, O chases it, R sits in front of its goal (-x).
// Labels follow a rule on the scene: block while O is close to the ball in R's half,
// sweep_ball while the ball is near R's goal otherwise; one explicit none stretch.
void WriteGame(const std::string& path, const std::string& uuid, double phase) {
  soty::io::GameLogHeader h;
  h.uuid = uuid;
  h.robot_team = {0, 1};
  h.robot_id = {0, 0};
  const int n = 2400;
  std::vector<LabelClass> cls(n, LabelClass::kNone);
  {
    soty::io::GameLogWriter w(path, h, true);
    w.AddEvent({0, soty::io::EventKind::kKickoff, 0});
    for (int i = 0; i < n; ++i) {
      const double t = i / 60.0;
      soty::io::FrameRecord f;
      f.time = t;
      const soty::Vec2 ball{0.5 * std::sin(0.31 * t + phase), 0.3 * std::sin(0.53 * t + 2 * phase)};
      const soty::Vec2 o = ball + soty::Vec2{0.12 + 0.1 * std::sin(0.7 * t), 0.06 * std::cos(t)};
      const soty::Vec2 r{-0.5 + 0.05 * std::sin(0.4 * t), 0.5 * ball.y};
      f.ball = ball;
      f.robots = {{r, 0.0}, {o, std::atan2(ball.y - o.y, ball.x - o.x)}};
      f.action = {-1, -1};
      w.Append(f);
      const double d_bo = (ball - o).Norm();
      const double d_goal = (ball - soty::Vec2{-0.65, 0.0}).Norm();
      if (ball.x < 0.0 && d_bo < 0.17)
        cls[static_cast<std::size_t>(i)] = LabelClass::kBlock;
      else if (d_goal < 0.45)
        cls[static_cast<std::size_t>(i)] = LabelClass::kSweepBall;
    }
    w.AddEvent({n - 1, soty::io::EventKind::kEnd, -1});
    w.Close();
  }
  soty::io::LabelSet labels;
  labels.uuid = uuid + "-labels";
  labels.log_uuid = uuid;
  labels.log_num_frames = n;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && cls[static_cast<std::size_t>(j + 1)] == cls[static_cast<std::size_t>(i)])
      ++j;
    if (cls[static_cast<std::size_t>(i)] != LabelClass::kNone)
      labels.intervals.push_back({i, j, cls[static_cast<std::size_t>(i)], "rule", 0.0});
    i = j + 1;
  }
  // An explicit "no intervention" stretch where nothing else is labelled.
  for (int i = 600; i < n - 30; ++i) {
    bool free = true;
    for (int k = i; k < i + 30; ++k)
      free = free && cls[static_cast<std::size_t>(k)] == LabelClass::kNone;
    if (!free) continue;
    labels.intervals.push_back({i, i + 29, LabelClass::kNone, "rule", 0.0});
    break;
  }
  std::sort(labels.intervals.begin(), labels.intervals.end(),
            [](const auto& a, const auto& b) { return a.start_frame < b.start_frame; });
  soty::io::WriteLabels(soty::io::LabelsPathFor(path), labels);
}

class TrainApp : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new soty::test::TempDir("TrainApp");
    WriteGame(P("a.h5"), "game-a", 0.0);
    WriteGame(P("b.h5"), "game-b", 1.3);
    WriteGame(P("c.h5"), "game-c", 2.1);
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static std::string P(const std::string& name) { return tmp_->Path(name); }
  static soty::test::TempDir* tmp_;
};
soty::test::TempDir* TrainApp::tmp_ = nullptr;

TEST_F(TrainApp, DatasetFitEvaluateExport) {
  Result r = Train("dataset " + P("a.h5") + " " + P("b.h5") + " --out " + P("train.h5") +
                   " --none-ratio 1 --seed 5");
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* s : {"none", "sweep_ball", "block"})
    EXPECT_NE(r.out.find(s), std::string::npos) << r.out;
  const soty::io::Dataset train = soty::io::ReadDataset(P("train.h5"));
  EXPECT_EQ(train.sources, (std::vector<std::string>{"game-a", "game-b"}));
  EXPECT_GT(train.size(), 1000u);
  // The counts printed are the counts stored.
  long long none = 0;
  for (auto y : train.y) none += y == LabelClass::kNone;
  EXPECT_NE(r.out.find(std::to_string(none)), std::string::npos) << r.out;
  // Seeded: the same command gives the same dataset.
  ASSERT_EQ(Train("dataset " + P("a.h5") + " " + P("b.h5") + " --out " + P("train2.h5") +
                  " --none-ratio 1 --seed 5 -q")
                .code,
            0);
  soty::io::Dataset again = soty::io::ReadDataset(P("train2.h5"));
  again.notes = train.notes;  // paths differ
  EXPECT_EQ(again, train);

  r = Train("dataset " + P("c.h5") + " --out " + P("test.h5") + " --none-ratio 1 -q");
  ASSERT_EQ(r.code, 0) << r.all();

  r = Train("fit " + P("train.h5") + " --out " + P("model.h5") +
            " --epochs 60 --lr 0.05 --patience 15 --seed 2");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.all().find("train"), std::string::npos);
  EXPECT_NE(r.all().find("val_acc"), std::string::npos) << "no progress with validation accuracy";
  const soty::nn::Model model = soty::io::ReadModel(P("model.h5"));
  EXPECT_EQ(model.net.layer_sizes(), (std::vector<int>{10, 12, 6, 2}));
  EXPECT_EQ(model.training.dataset_uuid, train.uuid);
  EXPECT_TRUE(fs::exists(P("model.curve.csv")));
  EXPECT_FALSE(cv::imread(P("model.curve.png")).empty());

  r = Train("evaluate " + P("model.h5") + " " + P("test.h5"));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("accuracy"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("confusion"), std::string::npos) << r.out;

  r = Train("evaluate " + P("model.h5") + " " + P("test.h5") + " --json");
  ASSERT_EQ(r.code, 0) << r.all();
  {
    soty::test::WriteFile(P("eval.json"), r.out);
    const Result py = soty::test::RunPython("import json, sys\n"
                                            "d = json.load(open(sys.argv[1]))\n"
                                            "assert set(d) >= {'accuracy','classes','confusion'}\n"
                                            "assert len(d['confusion']['matrix']) == 3\n"
                                            "print(d['accuracy'])\n",
                                            P("eval.json"));
    ASSERT_EQ(py.code, 0) << py.all() << r.out;
    // Held out, on a game it never saw: the rule is learnable from the ten variables.
    EXPECT_GT(std::stod(py.out), 0.75) << r.out;
  }

  r = Train("evaluate " + P("model.h5") + " --log " + P("c.h5") + " --plot " + P("c.png"));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("2400 frames"), std::string::npos) << r.out;
  EXPECT_FALSE(cv::imread(P("c.png")).empty());

  r = Train("export " + P("model.h5") + " --header " + P("bot.h") + " --name bot");
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string text = soty::test::ReadFile(P("bot.h"));
  EXPECT_NE(text.find("static BOT_UNUSED void bot_predict(const double in[10], double out[2])"),
            std::string::npos);
  EXPECT_NE(text.find("bot_decide"), std::string::npos);
  // It compiles on its own as C89.
  const Result cc =
      soty::test::Run("gcc -std=c89 -pedantic -Wall -Wextra -Werror -fsyntax-only -x c " + P("bot.h"));
  EXPECT_EQ(cc.code, 0) << cc.all();
}

TEST_F(TrainApp, ErrorsExit2WithAMessageNamingTheFileOrFlag) {
  // A log without labels.
  fs::copy_file(P("a.h5"), P("nolabels.h5"), fs::copy_options::overwrite_existing);
  Result r = Train("dataset " + P("a.h5") + " " + P("nolabels.h5") + " --out " + P("x.h5"));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.all().find("nolabels.h5"), std::string::npos) << r.all();
  EXPECT_NE(r.all().find("labels"), std::string::npos) << r.all();
  EXPECT_FALSE(fs::exists(P("x.h5")));

  r = Train("dataset " + P("missing.h5") + " --out " + P("x.h5"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.all().find("missing.h5"), std::string::npos) << r.all();
  r = Train("dataset " + P("a.h5") + " --out " + P("x.h5") + " --none-ratio -1");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.all().find("--none-ratio"), std::string::npos) << r.all();
  EXPECT_EQ(Train("dataset " + P("a.h5") + " --out " + P("x.h5") + " --home-team 3").code, 2);

  ASSERT_EQ(Train("dataset " + P("a.h5") + " --out " + P("d.h5") + " -q").code, 0);
  for (const auto& [flags, needle] :
       std::vector<std::pair<std::string, std::string>>{{"--layers 9,12,6,2", "--layers"},
                                                        {"--layers 10,12,6,3", "--layers"},
                                                        {"--layers 10,a,2", "--layers"},
                                                        {"--layers 10", "--layers"},
                                                        {"--layers 10,-1,2", "--layers"},
                                                        {"--layers 10,0,2", "--layers"},
                                                        {"--layers '10;2'", "--layers"},
                                                        {"--layers 1.5,2", "--layers"},
                                                        {"--epochs 0", "--epochs"},
                                                        {"--lr 0", "--lr"},
                                                        {"--lr -1", "--lr"},
                                                        {"--momentum 1.5", "--momentum"},
                                                        {"--loss hinge", "--loss"},
                                                        {"--val-split 1", "--val-split"},
                                                        {"--threshold 0", "--threshold"},
                                                        {"--batch 0", "--batch"}}) {
    r = Train("fit " + P("d.h5") + " --out " + P("m.h5") + " " + flags);
    EXPECT_EQ(r.code, 2) << flags << "\n" << r.all();
    EXPECT_NE(r.all().find(needle), std::string::npos) << flags << "\n" << r.all();
    EXPECT_FALSE(fs::exists(P("m.h5"))) << flags;
  }
  r = Train("fit " + P("nothere.h5") + " --out " + P("m.h5"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.all().find("nothere.h5"), std::string::npos) << r.all();
  // Wrong kinds of file: a game log as a dataset, a dataset as a model.
  r = Train("fit " + P("a.h5") + " --out " + P("m.h5"));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.all().find("a.h5"), std::string::npos) << r.all();
  r = Train("evaluate " + P("d.h5") + " " + P("d.h5"));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.all().find("d.h5"), std::string::npos) << r.all();
  r = Train("export " + P("d.h5") + " --header " + P("x.h"));
  EXPECT_EQ(r.code, 2) << r.all();
  r = Train("export " + P("d.h5") + " --header " + P("x.h") + " --name 1bad");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(Train("evaluate " + P("nomodel.h5") + " " + P("d.h5")).code, 2);
  EXPECT_EQ(Train("evaluate " + P("d.h5")).code, 2);  // neither dataset nor --log
  EXPECT_EQ(Train("evaluate " + P("d.h5") + " " + P("d.h5") + " --plot " + P("p.png")).code, 2);
  r = Train("evaluate " + P("d.h5") + " --log " + P("a.h5") + " --plot " + P("p.jpg"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.all().find("--plot"), std::string::npos) << r.all();
  EXPECT_EQ(Train("fit " + P("d.h5") + " --out " + P("m.h5") + " --no-such-flag").code, 2);
  EXPECT_EQ(Train("").code, 2);  // a subcommand is required
}

}  // namespace

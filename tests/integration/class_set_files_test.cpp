// Class sets end to end: a labels file of {sweep_ball, block, keeper_out} -> soty-train dataset
// -> fit (10-12-6-3) -> evaluate -> model file -> export -> soty-play match --model, where the
// keeper_out output runs the keeper_out action (id 8 in the game log); files written before
// class sets read as the paper's two classes; an unknown class name and labels files of two
// sets exit 2 naming them; soty-label --classes and its keys.
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_util.hpp"
#include "soty/agent/action.hpp"
#include "soty/features/labels.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"
#include "soty/rules/outputs.hpp"

namespace {

namespace fs = std::filesystem;
using soty::ClassSet;
using soty::LabelClass;
using Result = soty::test::RunResult;

Result Train(const std::string& args) {
  return soty::test::RunApp("soty-train", args);
}

ClassSet Three() {
  std::string why;
  return *ClassSet::Parse("sweep_ball,block,keeper_out", &why);
}

// A 40 s game at 60 fps (the ball wanders, O chases it, R sits in front of its goal at -x)
// with labels of `classes` by a rule on the scene: block while O is close to the ball in R's
// half, sweep_ball while the ball is near R's goal, keeper_out (when the set has it) while the
// ball is in R's half with O far from it.
void WriteGame(const std::string& path, const std::string& uuid, double phase,
               const ClassSet& classes) {
  soty::io::GameLogHeader h;
  h.uuid = uuid;
  h.robot_team = {0, 1};
  h.robot_id = {0, 0};
  const int n = 2400;
  const auto keeper = classes.Find("keeper_out");
  std::vector<LabelClass> cls(n, LabelClass::kNone);
  {
    soty::io::GameLogWriter w(path, h, true);
    w.AddEvent({0, soty::io::EventKind::kKickoff, 0});
    for (int i = 0; i < n; ++i) {
      const double t = i / 60.0;
      soty::io::FrameRecord f;
      f.time = t;
      const soty::Vec2 ball{0.5 * std::sin(0.31 * t + phase), 0.3 * std::sin(0.53 * t + 2 * phase)};
      const soty::Vec2 o = ball + soty::Vec2{0.12 + 0.3 * std::sin(0.7 * t), 0.06 * std::cos(t)};
      const soty::Vec2 r{-0.5 + 0.05 * std::sin(0.4 * t), 0.5 * ball.y};
      f.ball = ball;
      f.robots = {{r, 0.0}, {o, std::atan2(ball.y - o.y, ball.x - o.x)}};
      f.action = {-1, -1};
      w.Append(f);
      const double d_bo = (ball - o).Norm();
      const double d_goal = (ball - soty::Vec2{-0.65, 0.0}).Norm();
      auto& c = cls[static_cast<std::size_t>(i)];
      if (ball.x < 0.0 && d_bo < 0.17)
        c = *classes.Find("block");
      else if (d_goal < 0.35)
        c = *classes.Find("sweep_ball");
      else if (keeper && ball.x < 0.0 && d_bo > 0.3)
        c = *keeper;
    }
    w.AddEvent({n - 1, soty::io::EventKind::kEnd, -1});
    w.Close();
  }
  soty::io::LabelSet labels;
  labels.uuid = uuid + "-labels";
  labels.log_uuid = uuid;
  labels.log_num_frames = n;
  labels.classes = classes;
  for (int i = 0; i < n;) {
    int j = i;
    while (j + 1 < n && cls[static_cast<std::size_t>(j + 1)] == cls[static_cast<std::size_t>(i)])
      ++j;
    if (cls[static_cast<std::size_t>(i)] != LabelClass::kNone)
      labels.intervals.push_back({i, j, cls[static_cast<std::size_t>(i)], "rule", 0.0});
    i = j + 1;
  }
  soty::io::WriteLabels(soty::io::LabelsPathFor(path), labels);
}

// A 10-12-6-3 model whose keeper_out output is always ~1 and the others ~0 (zero weights,
// the last layer's biases): it fires keeper_out whenever the module runs.
soty::nn::Model KeeperModel(std::vector<std::string> names) {
  soty::nn::Model m;
  m.net = soty::nn::Mlp({10, 12, 6, 3}, 1.0);
  Eigen::VectorXd b(3);
  b << -8.0, -8.0, 8.0;
  m.net.SetBias(2, b);
  m.norm.mean.assign(10, 0.0);
  m.norm.scale.assign(10, 1.0);
  m.feature_names.assign(soty::kSituationNames.begin(), soty::kSituationNames.end());
  m.output_names = std::move(names);
  m.threshold = 0.5;
  m.training.loss = "mse";
  m.training.dataset_uuid = "hand-made";
  m.training.soty_version = "test";
  return m;
}

class ClassSets : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    tmp_ = new soty::test::TempDir("ClassSets");
    WriteGame(P("a.h5"), "game-a", 0.0, Three());
    WriteGame(P("b.h5"), "game-b", 1.3, Three());
    WriteGame(P("paper.h5"), "game-p", 2.1, ClassSet::Paper());
  }
  static void TearDownTestSuite() {
    delete tmp_;
    tmp_ = nullptr;
  }
  static std::string P(const std::string& name) { return tmp_->Path(name); }
  static soty::test::TempDir* tmp_;
};
soty::test::TempDir* ClassSets::tmp_ = nullptr;

TEST_F(ClassSets, ThreeClassesRoundTripToAGameThatRunsKeeperOut) {
  // Labels -> dataset: the set comes from the labels files and is stored with the rows.
  Result r = Train("dataset " + P("a.h5") + " " + P("b.h5") + " --out " + P("ds3.h5") +
                   " --none-ratio 0.5 --seed 3");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("keeper_out"), std::string::npos) << r.out;
  const soty::io::Dataset ds = soty::io::ReadDataset(P("ds3.h5"));
  EXPECT_EQ(ds.classes, Three());
  long long keeper = 0;
  for (LabelClass y : ds.y) keeper += y == static_cast<LabelClass>(3);
  EXPECT_GT(keeper, 100);

  // fit: the output layer follows the set (10-12-6-3) without --layers.
  r = Train("fit " + P("ds3.h5") + " --out " + P("m3.h5") + " --epochs 20 --seed 2 -q");
  ASSERT_EQ(r.code, 0) << r.all();
  const soty::nn::Model m3 = soty::io::ReadModel(P("m3.h5"));
  EXPECT_EQ(m3.net.layer_sizes(), (std::vector<int>{10, 12, 6, 3}));
  EXPECT_EQ(m3.output_names, Three().names());
  // A --layers that ends otherwise is refused, naming the flag and the set.
  r = Train("fit " + P("ds3.h5") + " --out " + P("m3b.h5") + " --layers 10,12,6,2 --epochs 1");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("--layers"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sweep_ball,block,keeper_out"), std::string::npos) << r.err;

  // evaluate reports per class of the set.
  r = Train("evaluate " + P("m3.h5") + " " + P("ds3.h5") + " --json");
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("\"keeper_out\": {"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"labels\": [\"none\", \"sweep_ball\", \"block\", \"keeper_out\"]"),
            std::string::npos)
      << r.out;
  r = Train("evaluate " + P("m3.h5") + " --log " + P("a.h5"));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(r.out.find("keeper_out"), std::string::npos) << r.out;

  // export: three outputs and the class names.
  r = Train("export " + P("m3.h5") + " --header " + P("m3.h") + " --name m3");
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string header = soty::test::ReadFile(P("m3.h"));
  EXPECT_NE(header.find("#define M3_NUM_OUTPUTS 3"), std::string::npos) << header;
  EXPECT_NE(header.find("keeper_out"), std::string::npos);

  // The trained model plays.
  r = soty::test::RunApp("soty-play",
                         "match --model " + P("m3.h5") + " --games 1 --minutes 0.1 --seed 4");
  ASSERT_EQ(r.code, 0) << r.all();

  // A model whose keeper_out output fires: R runs keeper_out (action 8) in the game's log.
  soty::io::WriteModel(P("keeper.h5"), KeeperModel(Three().names()));
  r = soty::test::RunApp("soty-play", "match --model " + P("keeper.h5") +
                                          " --games 1 --minutes 0.2 --seed 4 --record " +
                                          P("games"));
  ASSERT_EQ(r.code, 0) << r.all();
  const soty::io::GameLog log = soty::io::ReadGameLog(P("games/game-000.h5"));
  long long keeper_frames = 0, other_r_frames = 0;
  for (std::int64_t f = 0; f < log.num_frames(); ++f)
    for (int k = 0; k < log.header.num_robots(); ++k) {
      if (log.header.robot_team[static_cast<std::size_t>(k)] != 0) continue;
      const auto a = log.action[static_cast<std::size_t>(f * log.header.num_robots() + k)];
      (a == static_cast<std::int8_t>(soty::agent::ActionId::kKeeperOut) ? keeper_frames
                                                                        : other_r_frames) += 1;
    }
  EXPECT_GT(keeper_frames, log.num_frames() / 2)
      << "R ran keeper_out in " << keeper_frames << " of " << log.num_frames() << " frames";
  // Without the model the same game never does.
  r = soty::test::RunApp("soty-play",
                         "match --games 1 --minutes 0.2 --seed 4 --record " + P("plain"));
  ASSERT_EQ(r.code, 0) << r.all();
  const soty::io::GameLog plain = soty::io::ReadGameLog(P("plain/game-000.h5"));
  for (std::int8_t a : plain.action) EXPECT_NE(a, 8);
}

TEST_F(ClassSets, FilesWrittenBeforeReadAsThePapersTwoClasses) {
  // The shipped model and datasets have no class attribute of their own.
  const soty::nn::Model m = soty::io::ReadModel(SOTY_SOURCE_DIR "/models/default.h5");
  EXPECT_EQ(soty::rules::CheckInterventionModel(m, "default.h5").classes, ClassSet::Paper());
  for (const char* d : {"/datasets/train.h5", "/datasets/heldout.h5"})
    EXPECT_EQ(soty::io::ReadDataset(std::string(SOTY_SOURCE_DIR) + d).classes, ClassSet::Paper());
  // A labels file of the paper's set is written without /@classes (the bytes of before) and
  // reads back as the paper's set; another set writes it.
  const Result py = soty::test::RunPython(
      "import h5py, sys\n"
      "for p in sys.argv[1:]:\n"
      "    with h5py.File(p, 'r') as f:\n"
      "        c = f.attrs.get('classes')\n"
      "        print(p.split('/')[-1], 'none' if c is None else ','.join(x.decode() if "
      "isinstance(x, bytes) else x for x in c),\n"
      "              f['class'].attrs['description'])\n",
      P("paper.labels.h5") + " " + P("a.labels.h5"));
  ASSERT_EQ(py.code, 0) << py.all();
  EXPECT_NE(py.out.find("paper.labels.h5 none 0 none, 1 sweep_ball, 2 block\n"), std::string::npos)
      << py.out;
  EXPECT_NE(py.out.find("a.labels.h5 sweep_ball,block,keeper_out 0 none, 1 sweep_ball, 2 block, "
                        "3 keeper_out\n"),
            std::string::npos)
      << py.out;
  EXPECT_EQ(soty::io::ReadLabels(P("paper.labels.h5")).classes, ClassSet::Paper());
  // A paper's-set dataset has no /@classes either.
  ASSERT_EQ(Train("dataset " + P("paper.h5") + " --out " + P("ds2.h5") + " -q").code, 0);
  const Result py2 = soty::test::RunPython(
      "import h5py, sys\nprint('classes' in h5py.File(sys.argv[1], 'r').attrs)\n", P("ds2.h5"));
  EXPECT_EQ(py2.out, "False\n") << py2.all();
}

// The Python package (build/python) reads the sets as soty does.
TEST_F(ClassSets, ThePythonPackageReadsTheSets) {
  soty::io::WriteModel(P("keeper-py.h5"), KeeperModel(Three().names()));
  soty::test::WriteFile(P("sets.py"),
                        "import sys, numpy as np, soty\n"
                        "a, paper, model = sys.argv[1:4]\n"
                        "assert soty.open_labels(a).classes == ('sweep_ball', 'block', "
                        "'keeper_out')\n"
                        "assert soty.open_labels(paper).classes == soty.PAPER_CLASSES\n"
                        "m = soty.open_model(model)\n"
                        "assert m.classes == ('sweep_ball', 'block', 'keeper_out')\n"
                        "assert list(m.classify(np.zeros((2, 10)))) == [3, 3]\n"
                        "print('ok')\n");
  const Result r = soty::test::Run("PYTHONPATH='" + std::string(SOTY_BIN_DIR) + "/../python' " +
                                   SOTY_PYTHON + " '" + P("sets.py") + "' " + P("a.labels.h5") +
                                   " " + P("paper.labels.h5") + " " + P("keeper-py.h5"));
  EXPECT_EQ(r.out, "ok\n") << r.all();
}

TEST_F(ClassSets, AnUnknownClassNameExits2NamingIt) {
  // In a model file (output_names).
  soty::io::WriteModel(P("teleport.h5"), KeeperModel({"sweep_ball", "block", "teleport"}));
  Result r = soty::test::RunApp("soty-play",
                                "match --model " + P("teleport.h5") + " --games 1 --minutes 0.05");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("teleport"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("output_names"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(P("teleport.h5")), std::string::npos) << r.err;
  r = Train("export " + P("teleport.h5") + " --header " + P("teleport.h"));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("teleport"), std::string::npos) << r.err;

  // In a labels file (/@classes, rewritten by h5py).
  fs::copy_file(P("a.h5"), P("odd.h5"));
  fs::copy_file(P("a.labels.h5"), P("odd.labels.h5"));
  const Result py = soty::test::RunPython(
      "import h5py, sys\n"
      "with h5py.File(sys.argv[1], 'r+') as f:\n"
      "    f.attrs.create('classes', ['sweep_ball', 'block', 'teleport'],\n"
      "                   dtype=h5py.string_dtype('utf-8'))\n",
      P("odd.labels.h5"));
  ASSERT_EQ(py.code, 0) << py.all();
  soty::test::ExpectDataError([&] { soty::io::ReadLabels(P("odd.labels.h5")); }, P("odd.labels.h5"),
                              "/@classes", "'teleport'");
  r = Train("dataset " + P("odd.h5") + " --out " + P("odd-ds.h5"));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("teleport"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/@classes"), std::string::npos) << r.err;

  // On soty-label's command line.
  r = soty::test::RunApp("soty-label",
                         P("a.h5") + " --classes sweep_ball,teleport --keys " + P("none.keys"));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("teleport"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--classes"), std::string::npos) << r.err;
}

TEST_F(ClassSets, LabelsOfTwoSetsInOneDatasetExit2NamingBoth) {
  const Result r = Train("dataset " + P("a.h5") + " " + P("paper.h5") + " --out " + P("mix.h5"));
  EXPECT_EQ(r.code, 2) << r.all();
  for (const std::string& s :
       {P("a.labels.h5"), P("paper.labels.h5"), std::string("sweep_ball,block,keeper_out"),
        std::string("(sweep_ball,block)")})
    EXPECT_NE(r.err.find(s), std::string::npos) << s << " in " << r.err;
  EXPECT_FALSE(fs::exists(P("mix.h5")));
  // A model of three classes does not evaluate on a dataset of two.
  soty::io::WriteModel(P("keeper2.h5"), KeeperModel(Three().names()));
  ASSERT_EQ(Train("dataset " + P("paper.h5") + " --out " + P("ds-p.h5") + " -q").code, 0);
  const Result e = Train("evaluate " + P("keeper2.h5") + " " + P("ds-p.h5"));
  EXPECT_EQ(e.code, 2) << e.all();
  EXPECT_NE(e.err.find("output_names"), std::string::npos) << e.err;
}

TEST_F(ClassSets, TheLabelToolDeclaresTheSetAndItsKeysFollowIt) {
  // A new labels file of three classes: 4 opens and closes keeper_out, 1 sweep_ball; 3 (guard)
  // is not in the set and does nothing.
  fs::copy_file(P("paper.h5"), P("manual.h5"));
  soty::test::WriteFile(P("manual.keys"),
                        "4\nright\nright\nright\n4\n.\n3\n.\n1\nright\n1\nh\nq\n");
  Result r = soty::test::RunApp("soty-label",
                                P("manual.h5") + " --classes sweep_ball,block,keeper_out --keys " +
                                    P("manual.keys") + " --trace --render " + P("frames"),
                                "env -u DISPLAY");
  ASSERT_EQ(r.code, 0) << r.all();
  const soty::io::LabelSet l = soty::io::ReadLabels(P("manual.labels.h5"));
  EXPECT_EQ(l.classes, Three());
  ASSERT_EQ(l.intervals.size(), 2u);
  EXPECT_EQ(l.intervals[0].cls, static_cast<LabelClass>(3));  // keeper_out
  EXPECT_EQ(l.intervals[0].start_frame, 0);
  EXPECT_EQ(l.intervals[0].end_frame, 3);
  EXPECT_EQ(l.intervals[1].cls, LabelClass::kSweepBall);
  EXPECT_NE(r.out.find("keeper_out"), std::string::npos) << r.out;
  // The same file with another --classes is refused, naming both sets.
  soty::test::WriteFile(P("q.keys"), "q\n");
  r = soty::test::RunApp("soty-label",
                         P("manual.h5") + " --classes sweep_ball,block --keys " + P("q.keys"),
                         "env -u DISPLAY");
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find("sweep_ball,block,keeper_out"), std::string::npos) << r.err;
  // The file is kept, and without --classes its own set is used.
  r = soty::test::RunApp("soty-label", P("manual.h5") + " --keys " + P("q.keys"), "env -u DISPLAY");
  EXPECT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(soty::io::ReadLabels(P("manual.labels.h5")).intervals.size(), 2u);
  // soty-label export names the classes by the file's set.
  r = soty::test::RunApp("soty-label", "export " + P("manual.h5") + " --csv " + P("m.csv"));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_NE(soty::test::ReadFile(P("m.csv")).find("keeper_out,0,3,"), std::string::npos);
  // The help lists the keys of every known class.
  r = soty::test::RunApp("soty-label", "--help");
  EXPECT_NE(r.out.find("4 keeper_out"), std::string::npos) << r.out;
}

}  // namespace

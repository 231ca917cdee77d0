// soty-play end to end: match (table, JSON, threads, solo, record, model, render), figures, and
// every error case exiting 2.

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "common/test_util.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/model_file.hpp"
#include "soty/nn/model.hpp"

namespace fs = std::filesystem;

namespace {

using soty::test::RunResult;

class PlayTest : public ::testing::Test {
 protected:
  // Runs soty-play with `args` (a shell fragment), with `env` prefixed (e.g. "env -u DISPLAY").
  RunResult Play(const std::string& args, const std::string& env = "") const {
    return soty::test::RunApp("soty-play", args, env);
  }

  // Feeds `json` to a Python check; returns its exit code (0 = all assertions held).
  int CheckJson(const std::string& json, const std::string& python) const {
    const std::string in = tmp_.Path("in.json");
    soty::test::WriteFile(in, json);
    return soty::test::RunPython("import json, sys\nd = json.load(open(sys.argv[1]))\n" + python,
                                 "'" + in + "'")
        .code;
  }

  std::string WriteModel(const std::vector<int>& sizes) const {
    soty::nn::Model m;
    m.uuid = "00000000-0000-8000-8000-000000000001";
    m.net = soty::nn::Mlp::Random(sizes, 1.0, 5);
    m.norm.mean.assign(sizes.front(), 0.0);
    m.norm.scale.assign(sizes.front(), 1.0);
    for (int i = 0; i < sizes.front(); ++i)
      m.feature_names.push_back(i < soty::kNumSituationVariables
                                    ? std::string(soty::kSituationNames[i])
                                    : "x" + std::to_string(i));
    for (int i = 0; i < sizes.back(); ++i)
      m.output_names.push_back(i == 0 ? "sweep_ball" : i == 1 ? "block" : "o" + std::to_string(i));
    m.threshold = 0.5;
    std::string name = "model";
    for (int s : sizes) name += "_" + std::to_string(s);
    const std::string path = (dir_ / (name + ".h5")).string();
    soty::io::WriteModel(path, m);
    return path;
  }

  soty::test::TempDir tmp_;
  const fs::path& dir_ = tmp_.dir();
};

TEST_F(PlayTest, TableAndStatistics) {
  const RunResult r = Play("match --games 3 --minutes 0.5 --seed 7");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Game | 1 2 3 | Total"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nR    |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\nO    |"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("mean goal difference (R - O)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("95% CI ["), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("won"), std::string::npos) << r.out;
}

TEST_F(PlayTest, TeacherPlaysLive) {
  const RunResult r = Play("match --teacher --games 2 --minutes 0.5 --seed 7 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CheckJson(r.out, "assert d['policy'] == 'teacher', d\n"
                             "assert d['model'] is None\n"
                             "assert len(d['games']) == 2"),
            0)
      << r.out;
  const RunResult t = Play("match --teacher --games 1 --minutes 0.2 --seed 7");
  ASSERT_EQ(t.code, 0) << t.err;
  EXPECT_NE(t.out.find("R: the ASM with the teacher's rules"), std::string::npos) << t.out;
  // Without --teacher, no policy.
  const RunResult plain = Play("match --games 1 --minutes 0.2 --seed 7 --json");
  EXPECT_EQ(CheckJson(plain.out, "assert d['policy'] is None"), 0) << plain.out;
}

TEST_F(PlayTest, ManyGamesTableShowsFirstColumns) {
  const RunResult r = Play("match --games 12 --minutes 0.05 --columns 4 --threads 2");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("Game | 1 2 3 4 ... | Total"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("first 4 of 12 games shown"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("games 12:"), std::string::npos) << r.out;
}

TEST_F(PlayTest, JsonParsesAndThreadsDoNotChangeResults) {
  const RunResult one = Play("match --games 4 --minutes 0.5 --seed 11 --json --threads 1");
  ASSERT_EQ(one.code, 0) << one.err;
  const RunResult two = Play("match --games 4 --minutes 0.5 --seed 11 --json --threads 2");
  ASSERT_EQ(two.code, 0) << two.err;
  EXPECT_EQ(one.out, two.out);
  EXPECT_EQ(CheckJson(one.out, R"(
g = d["games"]
assert len(g) == 4, g
assert all(set(x) >= {"home", "away"} for x in g)
diffs = [x["home"] - x["away"] for x in g]
assert abs(d["mean_goal_difference"] - sum(diffs) / 4) < 1e-9
lo, hi = d["ci95"]
assert lo <= d["mean_goal_difference"] <= hi
assert d["wins"] + d["draws"] + d["losses"] == 4
assert d["wins"] == sum(1 for x in diffs if x > 0)
assert d["goals_for"] == sum(x["home"] for x in g)
assert d["goals_against"] == sum(x["away"] for x in g)
assert d["model"] is None and d["seed"] == 11 and d["solo"] is False
)"),
            0)
      << one.out;
  // A different seed plays different games (the seed is used).
  const RunResult other = Play("match --games 4 --minutes 0.5 --seed 12 --json");
  ASSERT_EQ(other.code, 0) << other.err;
  EXPECT_NE(one.out, other.out);
}

TEST_F(PlayTest, OneGameHasNoInterval) {
  const RunResult r = Play("match --games 1 --minutes 0.25 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CheckJson(r.out, "assert d['ci95'] is None and d['ci95_defined'] is False"), 0)
      << r.out;
  const RunResult t = Play("match --games 1 --minutes 0.25");
  EXPECT_NE(t.out.find("undefined"), std::string::npos) << t.out;
}

TEST_F(PlayTest, SoloScores) {
  const RunResult r = Play("match --solo --games 2 --minutes 1 --seed 3 --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CheckJson(r.out, "assert d['solo'] is True\n"
                             "assert sum(x['home'] for x in d['games']) >= 1, d"),
            0)
      << r.out;
}

TEST_F(PlayTest, WithModelRecordAndFigures) {
  const std::string model = WriteModel({10, 12, 6, 2});
  const fs::path logs = dir_ / "logs";
  const RunResult r = Play("match --model " + model + " --games 2 --minutes 0.25 --seed 5 --record " +
                           logs.string() + " --json");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(CheckJson(r.out, "assert d['model'].endswith('model_10_12_6_2.h5')\n"
                             "assert len(d['logs']) == 2"),
            0)
      << r.out;
  // Numbered from 0, as soty-record's (game::RecordPath).
  ASSERT_TRUE(fs::exists(logs / "game-000.h5"));
  ASSERT_TRUE(fs::exists(logs / "game-001.h5"));
  EXPECT_FALSE(fs::exists(logs / "game-002.h5"));
  // Recording again into the same folder refuses to overwrite, unless asked to.
  const std::string again = "match --games 2 --minutes 0.25 --seed 5 --record " + logs.string();
  EXPECT_EQ(Play(again).code, 2);
  EXPECT_EQ(Play(again + " --overwrite").code, 0);

  const fs::path figs = dir_ / "figs";
  const RunResult f = Play("figures " + (logs / "game-000.h5").string() +
                           " --from 2 --to 8 --out-dir " + figs.string());
  ASSERT_EQ(f.code, 0) << f.err;
  const cv::Mat a = cv::imread((figs / "game-000_fig22_tracks.png").string());
  const cv::Mat b = cv::imread((figs / "game-000_fig23_actions.png").string());
  ASSERT_FALSE(a.empty());
  ASSERT_FALSE(b.empty());
  EXPECT_GT(a.cols, 800);
  EXPECT_EQ(b.cols, 1000);
  // An interval outside the game, and a missing log.
  const RunResult late = Play("figures " + (logs / "game-000.h5").string() +
                              " --from 100 --out-dir " + (dir_ / "figs-late").string());
  EXPECT_EQ(late.code, 2);
  EXPECT_NE(late.err.find("fewer than two frames"), std::string::npos) << late.err;
  const RunResult missing = Play("figures " + (dir_ / "nope.h5").string());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("nope.h5"), std::string::npos) << missing.err;
}

TEST_F(PlayTest, RenderWritesFramesWithoutDisplay) {
  const fs::path frames = dir_ / "frames";
  const RunResult r = Play("match --games 1 --minutes 0.1 --render " + frames.string() +
                               " --render-every 60",
                           "env -u DISPLAY -u WAYLAND_DISPLAY");
  ASSERT_EQ(r.code, 0) << r.err;
  int n = 0;
  for (const auto& e : fs::directory_iterator(frames)) n += e.path().extension() == ".png";
  EXPECT_EQ(n, 6);  // 6 s at 60 frames/s = 360 frames: 0, 60, ..., 300
  const cv::Mat img = cv::imread((frames / "frame_000060.png").string());
  ASSERT_FALSE(img.empty());
}

TEST_F(PlayTest, ErrorsExitTwo) {
  struct Case {
    std::string args, message;
  };
  const std::string bad_model = WriteModel({8, 12, 6, 2});
  const std::string bad_out = WriteModel({10, 12, 6, 3});
  const Case cases[] = {
      {"match --games 0", "--games"},
      {"match --minutes 0", "--minutes"},
      {"match --minutes -3", "--minutes"},
      {"match --threads 0", "--threads"},
      {"match --games 2 --replay-game 3 --render x", "--replay-game"},
      {"match --model " + (dir_ / "missing.h5").string(), "missing.h5"},
      {"match --model " + bad_model, "layer_sizes"},
      {"match --model " + bad_out, "output_names: unknown class"},
      {"match --field moon", "--field"},
      {"match --teacher --model " + bad_model, "excludes"},
      {"match --bogus", "bogus"},
      {"match --games two", "--games"},
      {"figures", "log"},
      {"", "subcommand"},
  };
  for (const Case& c : cases) {
    const RunResult r = Play(c.args);
    EXPECT_EQ(r.code, 2) << c.args << "\n" << r.err;
    EXPECT_NE((r.err + r.out).find(c.message), std::string::npos) << c.args << "\n" << r.err;
  }
  // A model file that is not HDF5 at all.
  const fs::path junk = dir_ / "junk.h5";
  std::ofstream(junk) << "not a model";
  EXPECT_EQ(Play("match --model " + junk.string()).code, 2);
  // --view without a display: exit 2 with a message, before any game is played.
  const RunResult v = Play("match --view --games 1", "env -u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(v.code, 2);
  EXPECT_NE(v.err.find("display"), std::string::npos) << v.err;
}

}  // namespace

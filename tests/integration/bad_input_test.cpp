// Issue 10's tables as one table: every command that used to destroy a file, take a bad value
// or say something unclear, run against real files made by the apps. Each case must exit with
// its code and say its words, and no input file may change a byte.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_util.hpp"
#include "soty/core/hash.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/model_file.hpp"
#include "soty/nn/mlp.hpp"

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;  // stdout and stderr
};

// soty::test::Run with both streams in one, in the order written.
Result Shell(const std::string& cmd) {
  const soty::test::RunResult r = soty::test::Run(cmd + " 2>&1");
  return {r.code, r.out + r.err};
}

std::string App(const std::string& name) { return std::string(SOTY_BIN_DIR) + "/" + name; }

using soty::test::ReadFile;

class BadInput : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("soty_bad_input_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    const std::string d = dir_;
    Must(App("soty-record") + " -q sim --games 1 --minutes 0.5 --seed 3 --out " + d + "/logs");
    Must(App("soty-label") + " -q auto " + d + "/logs/game-000.h5");
    Must(App("soty-train") + " -q dataset " + d + "/logs/game-000.h5 --out " + d + "/dataset.h5");
    Must(App("soty-train") + " -q fit " + d + "/dataset.h5 --out " + d +
         "/model.h5 --epochs 3");
    std::ofstream(d + "/notes.txt") << "not a soty file\n";
    fs::create_directories(d + "/folder");
    std::ofstream(d + "/keys.txt") << "q\n";
    fs::create_symlink(d + "/logs/game-000.h5", d + "/link.h5");
    // A log with no frames (a recording cut before its first flush reads so too).
    {
      soty::io::GameLogHeader h;
      h.robot_team = {0, 1};
      h.robot_id = {0, 0};
      soty::io::GameLogWriter w(d + "/empty.h5", h, true);
      w.Close();
    }
    // Datasets with no rows and with none rows only.
    soty::io::Dataset ds = soty::io::ReadDataset(d + "/dataset.h5");
    soty::io::Dataset none = ds;
    for (auto& c : none.y) c = soty::LabelClass::kNone;
    none.uuid.clear();
    soty::io::WriteDataset(d + "/none-only.h5", none);
    soty::io::Dataset empty = ds;
    empty.X.clear();
    empty.y.clear();
    empty.source.clear();
    empty.frame.clear();
    empty.uuid.clear();
    soty::io::WriteDataset(d + "/no-rows.h5", empty);
    // Models the player cannot use: 9 inputs, 3 outputs of no known class.
    for (const auto& [name, sizes] : std::map<std::string, std::vector<int>>{
             {"nine-inputs.h5", {9, 12, 6, 2}}, {"three-outputs.h5", {10, 12, 6, 3}}}) {
      soty::nn::Model m;
      m.uuid = soty::NameUuid(name);
      m.net = soty::nn::Mlp::Random(sizes, 1.0, 1);
      m.norm.mean.assign(static_cast<std::size_t>(sizes.front()), 0.0);
      m.norm.scale.assign(static_cast<std::size_t>(sizes.front()), 1.0);
      for (int i = 0; i < sizes.front(); ++i) m.feature_names.push_back("x" + std::to_string(i));
      for (int k = 0; k < sizes.back(); ++k) m.output_names.push_back("y" + std::to_string(k));
      soty::io::WriteModel(d + "/" + name, m);
    }
    // A log whose ball is 1 km off the field at frame 10 (written past the library's checks).
    fs::copy_file(d + "/logs/game-000.h5", d + "/far.h5");
    Must(std::string(SOTY_PYTHON) + " -c \"import h5py; f = h5py.File('" + d +
         "/far.h5', 'r+'); f['ball'][10] = (1000.0, 0.0); f.close()\"");
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static void Must(const std::string& cmd) {
    const Result r = Shell(cmd);
    ASSERT_EQ(r.code, 0) << cmd << "\n" << r.out;
  }

  static std::string dir_;
};
std::string BadInput::dir_;

struct Case {
  std::string command;   // {D} is the test folder, {record} etc. the apps
  int code;              // expected exit code
  std::string says;      // the message must contain this
  std::string not_says;  // ... and not this
};

std::string Expand(std::string s, const std::string& d) {
  const std::map<std::string, std::string> vars = {{"{D}", d},
                                                  {"{G}", d + "/logs/game-000.h5"},
                                                  {"{L}", d + "/logs/game-000.labels.h5"},
                                                  {"{record}", App("soty-record")},
                                                  {"{label}", App("soty-label")},
                                                  {"{train}", App("soty-train")},
                                                  {"{play}", App("soty-play")}};
  for (const auto& [k, v] : vars) {
    for (std::size_t at; (at = s.find(k)) != std::string::npos;) s.replace(at, k.size(), v);
  }
  return s;
}

TEST_F(BadInput, EveryCaseExitsWithItsMessageAndNoInputChanges) {
  const std::string d = dir_;
  const std::vector<std::string> inputs = {
      "logs/game-000.h5", "logs/game-000.labels.h5", "dataset.h5", "model.h5", "model.curve.csv",
      "notes.txt", "keys.txt", "empty.h5", "none-only.h5", "no-rows.h5", "nine-inputs.h5",
      "three-outputs.h5", "far.h5"};
  std::map<std::string, std::string> before;
  for (const auto& f : inputs) before[f] = ReadFile(d + "/" + f);

  const std::vector<Case> cases = {
      // Commands that destroyed a file.
      {"{label} export {G} --csv {G}", 2, "never writes over its own input", ""},
      {"{label} export {G} --csv {L}", 2, "never writes over its own input", ""},
      {"{train} dataset {G} --out {L}", 2, "never writes over its own input", ""},
      {"{train} dataset {G} --out {D}/logs/./game-000.h5", 2, "never writes over", ""},
      {"{train} dataset {G} --out {D}/link.h5", 2, "never writes over", ""},
      {"{train} fit {D}/dataset.h5 --out {D}/./dataset.h5", 2, "never writes over", ""},
      {"{train} export {D}/model.h5 --header {D}/model.h5", 2, "never writes over", ""},
      {"{train} export {D}/model.h5 --header {D}/model.h5 --overwrite", 2, "never writes over", ""},
      // Replacing an existing file needs --overwrite, in every app.
      {"{train} dataset {G} --out {D}/notes.txt", 2, "add --overwrite", ""},
      {"{train} fit {D}/dataset.h5 --out {D}/model.h5", 2, "add --overwrite", ""},
      {"{label} export {G} --csv {D}/notes.txt", 2, "add --overwrite", ""},
      {"{train} export {D}/model.h5 --header {D}/notes.txt", 2, "add --overwrite", ""},
      {"{play} figures {G} --out-dir {D}/folder", 0, "", ""},
      {"{play} figures {G} --out-dir {D}/folder", 2, "add --overwrite", ""},
      // Bad values.
      {"{record} sim --games 1 --minutes 0.01 --seed -1 --out {D}/x", 2, "--seed", "18446744073709551615"},
      {"{train} dataset {G} --out {D}/x.h5 --seed -1", 2, "whole number >= 0", ""},
      {"{play} match --games 1 --minutes 0.01 --seed -1", 2, "whole number >= 0", ""},
      {"{label} {G} --keys {D}/folder", 2, "is a folder", "ended without q"},
      {"{label} auto {D}/empty.h5", 2, "no frames", ""},
      {"{label} export {D}/empty.h5 --csv {D}/x.csv", 2, "no frames", ""},
      {"{train} dataset {D}/empty.h5 --out {D}/x.h5", 2, "no frames", ""},
      {"{train} evaluate {D}/model.h5 --log {D}/empty.h5", 2, "no frames", ""},
      {"{play} figures {D}/empty.h5 --out-dir {D}/fig", 2, "empty.h5: /time: the log has no frames", ""},
      {"{train} fit {D}/no-rows.h5 --out {D}/x.h5", 2, "no-rows.h5: /y: the dataset has no rows", ""},
      {"{train} evaluate {D}/model.h5 {D}/no-rows.h5", 2, "no-rows.h5: /y: the dataset has no rows", ""},
      {"{train} fit {D}/none-only.h5 --out {D}/x.h5", 2, "every row is none", ""},
      {"{train} fit {D}/dataset.h5 --out {D}/x.h5 --lr 1e6 --epochs 30", 2, "lower the learning rate (--lr)", ""},
      {"{play} figures {D}/far.h5 --out-dir {D}/fig", 2, "far.h5: /ball: frame 10", ""},
      {"{train} export {D}/nine-inputs.h5 --header {D}/x.h", 2, "needs 10 inputs", ""},
      {"{train} export {D}/three-outputs.h5 --header {D}/x.h", 2, "unknown class 'y0'", ""},
      {"{label} {G} --frame 99999999 --keys {D}/keys.txt --labels {D}/x.labels.h5", 0,
       "past the log's last frame", ""},
      // Messages in the user's words.
      {"{record} film", 2, "unknown subcommand 'film'", ""},
      {"{label} {G} --frame -5", 2, "--frame", "1797693"},
      {"{label} {G} --scale nan", 2, "[100, 3000]", "pixels_per_metre"},
      {"{label} agree {L} {L} --min-iou 0", 2, "(0, 1]", ""},
      {"{train} dataset {D}/notes.txt --out {D}/x.h5", 2, "not an HDF5 file", "labels"},
      {"{train} dataset {L} --out {D}/x.h5", 2, "is a labels file", "has no labels file"},
      {"{train} dataset {D}/model.h5 --out {D}/x.h5", 2, "is a model", "has no labels file"},
      {"{train} dataset {D}/folder --out {D}/x.h5", 2, "is a folder", ""},
      {"{train} dataset {G} {L} --out {D}/glob.h5", 0, "a labels file, skipped", ""},
      {"{play} match --games 2 --minutes 0.05 --render {D}/notes.txt", 2,
       "--render " + d + "/notes.txt: exists and is not a folder", "played"},
      {"{label} export {G} --csv {D}/folder", 2, "is a folder", ""},
      // The match host, the FIRASim-protocol server and the UDP recorder (main's net and host
      // modules): the same output rule, checked before any socket opens; no negative ids
      // or seeds. None of these binds a socket (they stop before).
      {"{play} host --team blue --defend=-x --record {G}", 2,
       "--record {G}: already exists; add --overwrite", ""},
      {"{play} host --team blue --defend=-x --model {D}/model.h5 --record {D}/./model.h5 "
       "--overwrite", 2, "never writes over its own input", ""},
      {"{play} host --team blue --defend=-x --stats-json {D}/notes.txt", 2,
       "--stats-json {D}/notes.txt: already exists; add --overwrite", ""},
      {"{play} host --team blue --defend=-x --record {D}/folder", 2, "is a folder", ""},
      {"{play} host --team blue --defend=-x --record {D}/missing/g.h5", 2, "does not exist", ""},
      {"{play} host --team blue --defend=-x --seed -1", 2, "whole number >= 0", ""},
      {"{play} host --team blue --defend=-x --robot -1", 2, "whole number >= 0", "4294967295"},
      {"{play} serve --seed -1", 2, "whole number >= 0", "18446744073709551615"},
      {"{record} udp --out {G}", 2, "--out {G}: already exists; add --overwrite", ""},
      {"{record} udp --out {D}/folder", 2, "is a folder", ""},
      {"{record} udp --out {D}/x.h5 --opponent -1", 2, "whole number >= 0", ""},
  };
  for (const Case& c : cases) {
    const std::string cmd = Expand(c.command, d);
    const Result r = Shell(cmd);
    EXPECT_EQ(r.code, c.code) << cmd << "\n" << r.out;
    if (!c.says.empty()) {
      EXPECT_NE(r.out.find(Expand(c.says, d)), std::string::npos) << cmd << "\n" << r.out;
    }
    if (!c.not_says.empty()) {
      EXPECT_EQ(r.out.find(c.not_says), std::string::npos) << cmd << "\n" << r.out;
    }
    EXPECT_EQ(r.out.find("HDF5-DIAG"), std::string::npos) << cmd << "\n" << r.out;
    EXPECT_LT(r.out.size(), 2000u) << cmd << "\n" << r.out;
  }
  for (const auto& f : inputs) EXPECT_EQ(ReadFile(d + "/" + f), before[f]) << f << " changed";
  // Nothing half-written is left behind.
  for (const auto& e : fs::recursive_directory_iterator(d)) {
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  }
}

// Viewing needs no write access; an unprivileged user stands for a read-only folder (root
// writes everywhere), through setpriv when the test runs as root.
TEST_F(BadInput, LabelToolViewsALogInAReadOnlyFolder) {
  const std::string ro = dir_ + "/readonly";
  fs::create_directories(ro);
  fs::copy_file(dir_ + "/logs/game-000.h5", ro + "/game.h5");
  std::ofstream(ro + "/keys.txt") << "right\n1\nright\n1\nq\n";
  ::chmod((ro + "/game.h5").c_str(), 0644);
  ::chmod((ro + "/keys.txt").c_str(), 0644);
  ::chmod(ro.c_str(), 0555);
  ::chmod(dir_.c_str(), 0755);
  std::string prefix;
  if (::geteuid() == 0) {
    if (Shell("command -v setpriv").code != 0) GTEST_SKIP() << "needs setpriv to drop root";
    prefix = "setpriv --reuid=65534 --regid=65534 --clear-groups ";
  }
  const std::string before = ReadFile(ro + "/game.h5");
  const Result r = Shell(prefix + App("soty-label") + " " + ro + "/game.h5 --keys " + ro + "/keys.txt");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("viewing only"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--labels FILE"), std::string::npos) << r.out;
  EXPECT_EQ(ReadFile(ro + "/game.h5"), before);
  EXPECT_FALSE(fs::exists(ro + "/game.labels.h5"));
  // Writing a file there fails with the OS reason in one line and no HDF5 dump.
  const Result w = Shell(prefix + App("soty-train") + " dataset " + dir_ + "/logs/game-000.h5 --out " + ro + "/ds.h5");
  EXPECT_EQ(w.code, 2) << w.out;
  EXPECT_NE(w.out.find("Permission denied"), std::string::npos) << w.out;
  EXPECT_EQ(w.out.find("HDF5-DIAG"), std::string::npos) << w.out;
  ::chmod(ro.c_str(), 0755);
}

}  // namespace

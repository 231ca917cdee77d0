// soty-label end to end: every key of the map through --keys, saved intervals, kill -9 in the
// middle of a scripted session, rendered frames, refusals (another log's labels, no display,
// a labels file in use), auto / export / agree.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/label/session.hpp"
#include "soty/label/window.hpp"
#include "label/window_layout.hpp"
#include "soty/view/render.hpp"

extern char** environ;

namespace soty {
namespace {

namespace fs = std::filesystem;
const std::string kBin = SOTY_BIN_DIR "/soty-label";

class LabelToolTest : public ::testing::Test {
 protected:

  // A log of n frames at 60 Hz: R (team 0) and O (team 1) and the ball moving smoothly.
  std::string MakeLog(const std::string& name, std::int64_t n) {
    const std::string path = (dir_ / name).string();
    io::GameLogHeader h;
    h.uuid = NameUuid("label-test/" + name + "/" + std::to_string(n));
    h.frame_period = 1.0 / 60.0;
    h.robot_team = {0, 1};
    h.robot_id = {0, 0};
    io::GameLogWriter w(path, h);
    for (std::int64_t i = 0; i < n; ++i) {
      const double t = static_cast<double>(i) / 60.0;
      io::FrameRecord f;
      f.time = t;
      f.ball = {0.4 * std::sin(0.3 * t), 0.25 * std::sin(0.7 * t)};
      f.robots = {{{-0.4 + 0.2 * std::sin(0.2 * t), 0.1}, WrapAngle(0.4 * t)},
                  {{0.3, 0.2 * std::cos(0.5 * t)}, WrapAngle(3.0 - 0.3 * t)}};
      f.action = {4, 6};
      w.Append(f);
    }
    w.AddEvent({0, io::EventKind::kKickoff, 0});
    w.Close();
    return path;
  }

  std::string WriteKeys(const std::string& name, const std::vector<std::string>& keys) {
    const std::string path = (dir_ / name).string();
    std::ofstream out(path);
    for (const auto& k : keys) out << k << '\n';
    return path;
  }

  using Run = test::RunResult;
  // Runs soty-label with `args` (shell words, already quoted where needed), `env` settings
  // before it (e.g. "-u DISPLAY").
  Run Label(const std::string& args, const std::string& env = "") {
    return test::RunApp("soty-label", args, "env " + env);
  }

  test::TempDir tmp_{"", /*keep_on_failure=*/true};
  const fs::path& dir_ = tmp_.dir();
};

using Span = std::tuple<std::int64_t, std::int64_t, LabelClass>;
std::vector<Span> Spans(const io::LabelSet& s) {
  std::vector<Span> v;
  for (const auto& l : s.intervals) v.emplace_back(l.start_frame, l.end_frame, l.cls);
  return v;
}

std::vector<std::string> Lines(const std::string& s) {
  std::vector<std::string> v;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);) v.push_back(line);
  return v;
}

// "g" digits "enter"
std::vector<std::string> GotoKeys(std::int64_t frame) {
  std::vector<std::string> v{"g"};
  for (char c : std::to_string(frame)) v.emplace_back(1, c);
  v.emplace_back("enter");
  return v;
}

// One line of the script and what its trace line must contain.
struct Step {
  std::string key;
  std::vector<std::string> expect;
};

TEST_F(LabelToolTest, EveryKeyOfTheMapThroughKeysFile) {
  const std::string log = MakeLog("game.h5", 1200);
  std::vector<Step> steps = {
      {"right", {"frame 1/1199", "paused"}},
      {"right", {"frame 2/"}},
      {"left", {"frame 1/"}},
      {".", {"frame 11/"}},
      {",", {"frame 1/"}},
      {"pagedown", {"frame 301/"}},
      {"pageup", {"frame 1/"}},
      {"end", {"frame 1199/"}},
      {"home", {"frame 0/"}},
      // Each line is one display tick: playing at x1 shows one 60 Hz frame per tick.
      {"space", {"frame 1/", "x1 playing"}},
      {"wait", {"frame 2/"}},
      {"=", {"frame 4/", "x2 playing"}},
      {"wait", {"frame 6/"}},
      {"-", {"frame 7/", "x1 playing"}},
      {"-", {"frame 7/", "x1/2 playing"}},
      {"wait", {"frame 8/"}},
      {"=", {"frame 9/", "x1 playing"}},
      {"space", {"frame 9/", "paused"}},
      // Go to a frame, with backspace.
      {"g", {"goto ''"}},
      {"1", {"goto '1'"}},
      {"0", {"goto '10'"}},
      {"0", {"goto '100'"}},
      {"backspace", {"goto '10'"}},
      {"0", {"goto '100'"}},
      {"enter", {"frame 100/", "goto -"}},
      // 1: open at 100, go back to 50, close: swapped to 50..100.
      {"1", {"drawing sweep_ball 100..100", "0 labels"}},
  };
  auto add_goto = [&](std::int64_t frame) {
    for (const auto& k : GotoKeys(frame)) steps.push_back({k, {}});
    steps.back().expect = {"frame " + std::to_string(frame) + "/"};
  };
  add_goto(50);
  steps.back().expect.push_back("drawing sweep_ball 50..100");
  steps.push_back({"1", {"1 labels", "undo 1", "saved"}});
  add_goto(300);
  steps.push_back({"2", {"drawing block 300..300"}});
  steps.push_back({".", {"drawing block 300..310"}});
  steps.push_back({".", {"drawing block 300..320"}});
  steps.push_back({"2", {"2 labels"}});
  add_goto(600);
  steps.push_back({"0", {"drawing none 600..600"}});
  steps.push_back({".", {}});
  steps.push_back({"0", {"3 labels"}});
  add_goto(400);
  steps.push_back({"1", {"drawing sweep_ball"}});
  steps.push_back({"esc", {"3 labels", "cancelled"}});
  add_goto(310);
  steps.push_back({"[", {"start moved: 310..320 block"}});
  add_goto(315);
  steps.push_back({"]", {"end moved: 310..315 block"}});
  steps.push_back({"home", {"frame 0/"}});
  steps.push_back({"n", {"frame 50/"}});
  steps.push_back({"n", {"frame 310/"}});
  steps.push_back({"b", {"frame 50/"}});
  steps.push_back({"f", {"frame 101/"}});
  add_goto(605);
  steps.push_back({"delete", {"2 labels", "deleted 600..610 none"}});
  steps.push_back({"u", {"3 labels", "redo 1"}});
  steps.push_back({"y", {"2 labels", "redo 0"}});
  steps.push_back({"u", {"3 labels"}});
  steps.push_back({"t", {"trails 1"}});
  steps.push_back({"v", {"velocities 1"}});
  steps.push_back({"h", {"help 1"}});
  steps.push_back({"esc", {"help 0", "trails 1"}});
  steps.push_back({"t", {"trails 0"}});
  steps.push_back({"v", {"velocities 0"}});
  steps.push_back({"h", {"help 1"}});
  steps.push_back({"h", {"help 0"}});
  steps.push_back({"q", {"saved"}});
  steps.push_back({"right", {}});  // after q: never applied

  std::vector<std::string> keys;
  for (const auto& s : steps) keys.push_back(s.key);
  const std::string key_file = WriteKeys("keys.txt", keys);
  const Run r = Label(log + " --keys " + key_file + " --trace --annotator tester");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto lines = Lines(r.out);
  // One line for the first frame, one per key up to and including q.
  ASSERT_EQ(lines.size(), steps.size()) << r.out;
  EXPECT_NE(lines[0].find("frame 0/1199"), std::string::npos) << lines[0];
  for (std::size_t i = 0; i + 1 < steps.size(); ++i) {
    const std::string& line = lines[i + 1];
    EXPECT_NE(line.find(" key " + steps[i].key + " "), std::string::npos) << line;
    for (const auto& e : steps[i].expect)
      EXPECT_NE(line.find(e), std::string::npos) << "step " << i << " key " << steps[i].key
                                                  << ": wanted '" << e << "' in\n" << line;
  }
  // Every key of the map was pressed (wait is not a key).
  for (const label::Key k : label::AllKeys()) {
    bool used = false;
    for (const auto& s : steps) used = used || label::KeyFromName(s.key) == k;
    const std::string name = label::KeyName(k);
    if (name.size() == 1 && name[0] >= '3' && name[0] <= '9') continue;  // digits: in goto
    EXPECT_TRUE(used) << name;
  }
  const io::LabelSet saved = io::ReadLabels(io::LabelsPathFor(log));
  EXPECT_EQ(Spans(saved), (std::vector<Span>{{50, 100, LabelClass::kSweepBall},
                                             {310, 315, LabelClass::kBlock},
                                             {600, 610, LabelClass::kNone}}));
  for (const auto& l : saved.intervals) {
    EXPECT_EQ(l.annotator, "tester");
    EXPECT_GT(l.edited_at, 1.6e9);  // the system clock
  }
  EXPECT_EQ(saved.log_num_frames, 1200);
  EXPECT_EQ(saved.log_uuid, io::ReadGameLogHeader(log).uuid);
  EXPECT_TRUE(fs::exists(io::LabelsPathFor(log) + ".bak"));

  // A second session reopens the labels and continues: the keys act on the saved set.
  const Run r2 = Label(log + " --keys " + WriteKeys("keys2.txt", {"n", "delete", "q"}) +
                       " --annotator tester");
  ASSERT_EQ(r2.code, 0) << r2.err;
  EXPECT_EQ(Spans(io::ReadLabels(io::LabelsPathFor(log))),
            (std::vector<Span>{{310, 315, LabelClass::kBlock}, {600, 610, LabelClass::kNone}}));
}

TEST_F(LabelToolTest, ScriptedSessionMatchesTheSessionClass) {
  // The binary applies keys exactly as label::Session does (the window uses the same class).
  const std::string log = MakeLog("game.h5", 900);
  std::vector<std::string> keys;
  for (int i = 0; i < 12; ++i) {
    for (const auto& k : GotoKeys(37 * i + 5)) keys.push_back(k);
    keys.push_back(i % 3 == 0 ? "1" : i % 3 == 1 ? "2" : "0");
    keys.push_back(i % 2 ? "pagedown" : ".");
    keys.push_back(i % 3 == 0 ? "1" : i % 3 == 1 ? "2" : "0");
    if (i % 4 == 3) keys.push_back("u");
    if (i % 5 == 4) keys.push_back("[");
  }
  keys.push_back("q");
  const Run r = Label(log + " --keys " + WriteKeys("k.txt", keys));
  ASSERT_EQ(r.code, 0) << r.err;
  io::LabelSet empty;
  empty.uuid = "u";
  empty.log_uuid = "l";
  empty.log_num_frames = 900;
  label::Session s(900, 1.0 / 60.0, empty);
  for (const auto& k : keys) s.Apply(*label::KeyFromName(k));
  EXPECT_EQ(Spans(io::ReadLabels(io::LabelsPathFor(log))), Spans(s.labels()));
  EXPECT_FALSE(s.labels().intervals.empty());
}

TEST_F(LabelToolTest, RenderedFramesShowBallAndRobotsAtTheirPixels) {
  const std::string log_path = MakeLog("game.h5", 300);
  const std::string out = (dir_ / "frames").string();
  const Run r = Label(log_path + " --keys " +
                          WriteKeys("k.txt", {"pagedown", "t", "1", ",", "h", "q"}) + " --render " +
                          out,
                      "-u DISPLAY");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<std::string> pngs;
  for (const auto& e : fs::directory_iterator(out)) pngs.push_back(e.path().filename().string());
  std::sort(pngs.begin(), pngs.end());
  ASSERT_EQ(pngs.size(), 7u);  // the first frame and one per key
  EXPECT_EQ(pngs.front(), "frame_000000.png");
  const io::GameLog log = io::ReadGameLog(log_path);
  const label::WindowOptions wo;
  const label::WindowLayout layout = label::LayoutFor(log.header.field, wo);
  const view::FieldTransform tf = view::TransformFor(log.header.field, wo.view);
  for (const auto& [file, frame] : {std::pair{"frame_000000.png", 0}, {"frame_000001.png", 299}}) {
    const cv::Mat img = cv::imread(out + "/" + file);
    ASSERT_FALSE(img.empty()) << file;
    EXPECT_EQ(img.size(), layout.size);
    auto near = [&](Vec2 p, const cv::Scalar& want) {
      const cv::Point2d px = tf.ToPixel(p);
      const cv::Vec3b v = img.at<cv::Vec3b>(static_cast<int>(std::lround(px.y)) + layout.field.y,
                                            static_cast<int>(std::lround(px.x)) + layout.field.x);
      for (int c = 0; c < 3; ++c)
        if (std::abs(v[c] - want[c]) > 12) return false;
      return true;
    };
    const Vec2 ball = log.ball[static_cast<std::size_t>(frame)];
    EXPECT_TRUE(near(ball, view::kBallColour)) << file;
    for (int k = 0; k < 2; ++k) {
      const Pose p = log.robot(frame, k);
      EXPECT_TRUE(near(p.position + Rotate({-0.028, 0.028}, p.heading), view::RobotColour(k)))
          << file << " robot " << k;
      EXPECT_TRUE(near(p.position + Rotate({0.030, 0.0}, p.heading), view::kHeadingColour))
          << file << " robot " << k;
    }
  }
  // The open interval 289..299 is drawn hatched on the overview strip while it is open.
  const cv::Mat before = cv::imread(out + "/frame_000002.png");  // after t: nothing open
  const cv::Mat open = cv::imread(out + "/frame_000004.png");    // after 1 and ','
  const cv::Rect bar(label::OverviewX(layout.overview, 289, 300) + 1, layout.overview.y + 8,
                     label::OverviewX(layout.overview, 299, 300) -
                         label::OverviewX(layout.overview, 289, 300) - 3,
                     layout.overview.height - 10);
  auto class_pixels = [&](const cv::Mat& img) {
    cv::Mat mask;
    const cv::Scalar c = label::ClassColour(LabelClass::kSweepBall);
    cv::inRange(img(bar), c - cv::Scalar::all(8), c + cv::Scalar::all(8), mask);
    return cv::countNonZero(mask);
  };
  EXPECT_EQ(class_pixels(before), 0);
  EXPECT_GT(class_pixels(open), bar.area() / 5);
  // The help overlay darkens the field.
  const cv::Mat help = cv::imread(out + "/frame_000005.png");
  EXPECT_LT(cv::mean(help(layout.field))[1], cv::mean(open(layout.field))[1] - 10.0);
}

TEST_F(LabelToolTest, KillNineLosesNoCompletedEdit) {
  const std::int64_t n = 4000;
  const std::string log = MakeLog("game.h5", n);
  const std::string labels_path = io::LabelsPathFor(log);
  // 80 edits: labels, some undone, some deleted, some moved.
  std::vector<std::string> keys;
  for (int i = 0; i < 80; ++i) {
    for (const auto& k : GotoKeys(45 * i + 3)) keys.push_back(k);
    const std::string c = i % 3 == 0 ? "1" : i % 3 == 1 ? "2" : "0";
    keys.insert(keys.end(), {c, ".", "right", c});
    if (i % 7 == 6) keys.push_back("u");
    if (i % 11 == 10) keys.insert(keys.end(), {"left", "delete"});
    if (i % 5 == 4) keys.insert(keys.end(), {"left", "left", "]"});
  }
  const std::string key_file = WriteKeys("keys.txt", keys);
  // Every state the labels pass through, from the Session class itself.
  std::vector<std::vector<Span>> states{{}};
  {
    io::LabelSet empty;
    empty.uuid = "u";
    empty.log_uuid = "l";
    empty.log_num_frames = n;
    label::Session s(n, 1.0 / 60.0, empty);
    for (const auto& k : keys)
      if (s.Apply(*label::KeyFromName(k)).labels_changed) states.push_back(Spans(s.labels()));
  }
  ASSERT_GT(states.size(), 80u);

  const std::string err_path = (dir_ / "stderr.txt").string();
  for (int round = 0; round < 4; ++round) {
    fs::remove(labels_path);
    fs::remove(labels_path + ".bak");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, 1, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    std::vector<std::string> args = {kBin, log, "--keys", key_file, "--key-delay", "0.002",
                                     "--verbose"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    ASSERT_EQ(posix_spawn(&pid, kBin.c_str(), &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    // Kill it at a different point of the session each round: once it has reported
    // 2, 9, 16, 23 saves (and whatever it is doing right then: a key, a save, a rename).
    const std::string mark = "saved " + labels_path + " (";
    auto count_saves = [&] {
      const std::string err = test::ReadFile(err_path);
      std::size_t c = 0;
      for (std::size_t p = err.find(mark); p != std::string::npos; p = err.find(mark, p + 1)) ++c;
      return c;
    };
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (count_saves() < 2u + 7u * static_cast<unsigned>(round) &&
           std::chrono::steady_clock::now() < deadline)
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    ASSERT_EQ(::kill(pid, SIGKILL), 0);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the session ended before the kill; slow it down";

    // Edits the tool reported saved before it died (it logs each save after WriteLabels).
    const std::size_t reported = count_saves();
    ASSERT_GE(reported, 2u) << "killed before the second save\n" << test::ReadFile(err_path);
    ASSERT_LT(reported + 1, states.size()) << "finished every edit; kill sooner";
    // The file is readable and holds the state after the last reported save, or after the one
    // that was done but not yet reported when the kill came.
    io::LabelSet on_disk;
    ASSERT_NO_THROW(on_disk = io::ReadLabels(labels_path, io::ReadGameLogHeader(log).uuid));
    const auto disk = Spans(on_disk);
    EXPECT_TRUE(disk == states[reported] || disk == states[reported + 1])
        << "round " << round << ": " << reported << " edits reported saved";
    // The backup is readable too and one save behind.
    io::LabelSet bak;
    ASSERT_NO_THROW(bak = io::ReadLabels(labels_path + ".bak"));
    const auto b = Spans(bak);
    EXPECT_TRUE(b == states[reported - 1] || b == states[reported]) << "round " << round;
  }
}

TEST_F(LabelToolTest, EditsAreOnDiskWhileTheSessionRuns) {
  // Keys through a FIFO: after each completed edit the file holds it, before any q.
  const std::string log = MakeLog("game.h5", 600);
  const std::string labels_path = io::LabelsPathFor(log);
  const std::string fifo = (dir_ / "keys.fifo").string();
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  std::vector<std::string> args = {kBin, log, "--keys", fifo, "-q"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawn(&pid, kBin.c_str(), nullptr, nullptr, argv.data(), environ), 0);
  const int fd = ::open(fifo.c_str(), O_WRONLY);  // blocks until soty-label opens it
  ASSERT_GE(fd, 0);
  auto send = [&](const std::string& keys) {
    ASSERT_EQ(::write(fd, keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
  };
  auto wait_for = [&](std::size_t count) {
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    while (std::chrono::steady_clock::now() < deadline) {
      try {
        if (fs::exists(labels_path) && io::ReadLabels(labels_path).intervals.size() == count)
          return true;
      } catch (const DataError&) {
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    return false;
  };
  send("1\n.\n1\n");
  EXPECT_TRUE(wait_for(1));
  send("pagedown\n2\n.\n.\n2\n");
  EXPECT_TRUE(wait_for(2));
  send("n\ndelete\n");  // at frame 330 no label follows: n stays, delete takes 310..330
  EXPECT_TRUE(wait_for(1));
  EXPECT_EQ(Spans(io::ReadLabels(labels_path)), (std::vector<Span>{{0, 10, LabelClass::kSweepBall}}));
  send("q\n");
  ::close(fd);
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
}

TEST_F(LabelToolTest, RefusesLabelsOfAnotherLog) {
  const std::string a = MakeLog("a.h5", 500);
  const std::string b = MakeLog("b.h5", 500);
  ASSERT_EQ(Label(a + " --keys " + WriteKeys("k.txt", {"1", ".", "1", "q"})).code, 0);
  fs::copy_file(io::LabelsPathFor(a), io::LabelsPathFor(b));
  const std::string before = test::ReadFile(io::LabelsPathFor(b));
  const Run r = Label(b + " --keys " + WriteKeys("k2.txt", {"delete", "q"}));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(io::LabelsPathFor(b)), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("labels were made for log"), std::string::npos) << r.err;
  EXPECT_EQ(test::ReadFile(io::LabelsPathFor(b)), before);  // untouched
  // Export refuses them too.
  EXPECT_EQ(Label("export " + b + " --csv " + (dir_ / "b.csv").string()).code, 2);
}

TEST_F(LabelToolTest, NoDisplayAndNoKeysExitsTwo) {
  const std::string log = MakeLog("game.h5", 60);
  const Run r = Label(log, "-u DISPLAY -u WAYLAND_DISPLAY");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("DISPLAY"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--keys"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(io::LabelsPathFor(log)));
}

TEST_F(LabelToolTest, BadKeyFileAndUsage) {
  const std::string log = MakeLog("game.h5", 60);
  const std::string keys = WriteKeys("k.txt", {"right", "# a comment", "jump", "q"});
  Run r = Label(log + " --keys " + keys);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(keys + ": line 3: unknown key 'jump'"), std::string::npos) << r.err;
  r = Label(log + " --keys " + (dir_ / "missing.txt").string());
  EXPECT_EQ(r.code, 2);
  r = Label((dir_ / "missing.h5").string() + " --keys " + keys);
  EXPECT_EQ(r.code, 2);
  r = Label(log + " --no-such-flag");
  EXPECT_EQ(r.code, 2);
  r = Label("--help");
  EXPECT_EQ(r.code, 0);
  for (const char* k : {"pageup / pagedown", "g digits enter", "u / y", "delete", "--keys"})
    EXPECT_NE(r.out.find(k), std::string::npos) << k;
  // A log that is not a game log.
  std::ofstream(dir_ / "junk.h5") << "not hdf5";
  r = Label((dir_ / "junk.h5").string() + " --keys " + keys);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("junk.h5"), std::string::npos) << r.err;
}

TEST_F(LabelToolTest, LogIsOnlyReadAndLabelsAreLocked) {
  const std::string log = MakeLog("game.h5", 200);
  const std::string bytes = test::ReadFile(log);
  ::chmod(log.c_str(), 0444);
  ASSERT_EQ(Label(log + " --keys " + WriteKeys("k.txt", {"1", ".", "1", "u", "y", "q"})).code, 0);
  EXPECT_EQ(test::ReadFile(log), bytes);
  EXPECT_EQ(Spans(io::ReadLabels(io::LabelsPathFor(log))),
            (std::vector<Span>{{0, 10, LabelClass::kSweepBall}}));
  // A second editor of the same labels is refused while the first holds the lock.
  const std::string lock = io::LabelsPathFor(log) + ".lock";
  const int fd = ::open(lock.c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  const Run r = Label(log + " --keys " + WriteKeys("k2.txt", {"n", "delete", "q"}));
  ::close(fd);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("another soty-label"), std::string::npos) << r.err;
  EXPECT_EQ(io::ReadLabels(io::LabelsPathFor(log)).intervals.size(), 1u);
}

TEST_F(LabelToolTest, AutoExportAgree) {
  const std::string log = MakeLog("game.h5", 1800);
  const std::string labels = io::LabelsPathFor(log);
  Run r = Label("auto " + log);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find(labels), std::string::npos) << r.out;
  io::LabelSet teacher = io::ReadLabels(labels, io::ReadGameLogHeader(log).uuid);
  for (const auto& l : teacher.intervals) EXPECT_EQ(l.annotator, "teacher");
  // Teacher-only labels may be replaced by the teacher again.
  ASSERT_EQ(Label("auto " + log).code, 0);
  EXPECT_EQ(Spans(io::ReadLabels(labels)), Spans(teacher));
  const std::string teacher_copy = (dir_ / "teacher.labels.h5").string();
  fs::copy_file(labels, teacher_copy);

  // A person adds a label: auto now refuses, --force replaces.
  ASSERT_EQ(Label(log + " --keys " +
                  WriteKeys("k.txt", {"end", "2", ",", "2", "q"}) + " --annotator alice")
                .code,
            0);
  const io::LabelSet person = io::ReadLabels(labels);
  ASSERT_EQ(person.intervals.back().annotator, "alice");
  r = Label("auto " + log);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("alice"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--force"), std::string::npos) << r.err;
  EXPECT_EQ(io::ReadLabels(labels), person);

  // Export: one row per interval, or per frame.
  const std::string csv = (dir_ / "labels.csv").string();
  r = Label("export " + log + " --csv " + csv);
  ASSERT_EQ(r.code, 0) << r.err;
  auto rows = Lines(test::ReadFile(csv));
  ASSERT_EQ(rows.size(), person.intervals.size() + 1);
  EXPECT_EQ(rows[0].rfind("class,start_frame,end_frame", 0), 0u) << rows[0];
  EXPECT_EQ(rows.back().rfind("block,1789,1799,", 0), 0u) << rows.back();
  EXPECT_NE(rows.back().find(",alice,"), std::string::npos) << rows.back();
  r = Label("export " + log + " --csv " + csv + " --per-frame");
  ASSERT_EQ(r.code, 0) << r.err;
  rows = Lines(test::ReadFile(csv));
  ASSERT_EQ(rows.size(), 1801u);
  EXPECT_EQ(rows[0], "frame,time,class,labelled");
  EXPECT_EQ(rows[1790].rfind("1789,", 0), 0u);
  EXPECT_NE(rows[1790].find(",block,1"), std::string::npos) << rows[1790];

  // Agree: the person's file against the teacher's.
  r = Label("agree " + teacher_copy + " " + labels);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("kappa"), std::string::npos) << r.out;
  r = Label("agree " + labels + " " + labels);
  ASSERT_EQ(r.code, 0) << r.err;
  // Identical sets: kappa 1.
  EXPECT_TRUE(std::regex_search(r.out, std::regex("kappa[^0-9-]*1(\\.0+)?\\b"))) << r.out;

  ASSERT_EQ(Label("auto --force " + log).code, 0);
  EXPECT_EQ(Spans(io::ReadLabels(labels)), Spans(teacher));

  // --check-readiness: the old, stricter labels (readiness only ever removes frames) under
  // another labels UUID.
  ASSERT_EQ(Label("auto --check-readiness " + log).code, 0);
  const io::LabelSet ready = io::ReadLabels(labels);
  EXPECT_NE(ready.uuid, teacher.uuid);
  auto frames = [](const io::LabelSet& set) {
    std::int64_t n = 0;
    for (const auto& l : set.intervals) n += l.end_frame - l.start_frame + 1;
    return n;
  };
  EXPECT_LE(frames(ready), frames(teacher));
}

}  // namespace
}  // namespace soty

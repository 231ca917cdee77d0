// soty-label outcomes (docs/labelling.md "Did my labels matter?"): one CSV row per labelled
// interval, the same bytes on every run, and exit 2 naming the file for a log that cannot be
// rebuilt (a network or camera log, a game whose config the notes do not give back).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "common/test_util.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"

namespace soty {
namespace {

using test::RunApp;
using test::TempDir;

std::vector<std::string> Lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A 30-second training game with the teacher's labels beside it.
std::string RecordLabelledGame(const TempDir& dir, const std::string& extra = "") {
  const auto rec = RunApp("soty-record", "sim --games 1 --minutes 0.5 --seed 4 --out " +
                                             dir.Path("games") + " " + extra);
  EXPECT_EQ(rec.code, 0) << rec.all();
  const std::string log = dir.Path("games/game-000.h5");
  const auto lab = RunApp("soty-label", "auto " + log);
  EXPECT_EQ(lab.code, 0) << lab.all();
  return log;
}

TEST(LabelOutcomes, OneRowPerIntervalSameBytesTwice) {
  const TempDir dir;
  const std::string log = RecordLabelledGame(dir, "--position-noise 0.002 --heading-noise 0.02");
  const io::LabelSet labels = io::ReadLabels(io::LabelsPathFor(log));
  ASSERT_GE(labels.intervals.size(), 2u) << "the test game needs some labels";

  const auto a = RunApp("soty-label", "outcomes " + log + " --out " + dir.Path("a.csv"));
  ASSERT_EQ(a.code, 0) << a.all();
  const auto b = RunApp("soty-label", "-q outcomes " + log + " --threads 2 --window 4");
  ASSERT_EQ(b.code, 0) << b.all();
  EXPECT_EQ(test::ReadFile(dir.Path("a.csv")), b.out) << "another run gave other bytes";

  const std::vector<std::string> rows = Lines(b.out);
  ASSERT_EQ(rows.size(), labels.intervals.size() + 1);
  EXPECT_EQ(rows[0].rfind("start_frame,end_frame,class,annotator,window_end,own_for,", 0), 0u);
  for (std::size_t i = 0; i < labels.intervals.size(); ++i) {
    const io::LabelInterval& l = labels.intervals[i];
    const std::string prefix = std::to_string(l.start_frame) + "," + std::to_string(l.end_frame) +
                               "," + std::string(LabelClassName(l.cls)) + ",teacher,";
    EXPECT_EQ(rows[i + 1].rfind(prefix, 0), 0u) << rows[i + 1];
  }
  // The summary counts as many labels as there are rows.
  EXPECT_NE(a.err.find(std::to_string(labels.intervals.size()) + " labels; within 4 s"),
            std::string::npos)
      << a.err;
  EXPECT_NE(a.err.find("the placebo changed it at"), std::string::npos) << a.err;

  // --out refuses to replace a file without --overwrite, and never the labels.
  const auto again = RunApp("soty-label", "outcomes " + log + " --out " + dir.Path("a.csv"));
  EXPECT_EQ(again.code, 2) << again.all();
  const auto over =
      RunApp("soty-label", "outcomes " + log + " --overwrite --out " + io::LabelsPathFor(log));
  EXPECT_EQ(over.code, 2) << over.all();
  EXPECT_NO_THROW(io::ReadLabels(io::LabelsPathFor(log)));
}

TEST(LabelOutcomes, ExplicitLabelsPath) {
  const TempDir dir;
  const std::string log = RecordLabelledGame(dir);
  const std::string moved = dir.Path("elsewhere.labels.h5");
  std::filesystem::rename(io::LabelsPathFor(log), moved);
  const auto missing = RunApp("soty-label", "outcomes " + log);
  EXPECT_EQ(missing.code, 2) << missing.all();
  EXPECT_NE(missing.err.find("game-000.labels.h5"), std::string::npos) << missing.err;
  const auto found = RunApp("soty-label", "-q outcomes " + log + " --labels " + moved);
  EXPECT_EQ(found.code, 0) << found.all();
  EXPECT_EQ(Lines(found.out).size(), io::ReadLabels(moved).intervals.size() + 1);
}

// The same frames and labels under another header: source udp, or notes naming another game.
// With `nudge`, the ball of frame 100 is moved by 1 cm. An empty header.uuid gets a new one.
void CopyWithHeader(const std::string& from, const io::GameLogHeader& header,
                    const std::string& path, bool nudge = false) {
  const io::GameLog log = io::ReadGameLog(from);
  io::GameLogWriter w(path, header);
  const int k = log.header.num_robots();
  std::size_t next_event = 0;
  for (std::int64_t f = 0; f < log.num_frames(); ++f) {
    io::FrameRecord r;
    r.time = log.time[static_cast<std::size_t>(f)];
    r.ball = log.ball[static_cast<std::size_t>(f)];
    if (nudge && f == 100) r.ball.x += 0.01;
    for (int i = 0; i < k; ++i) {
      r.robots.push_back(log.robot(f, i));
      r.action.push_back(log.action[static_cast<std::size_t>(f * k + i)]);
    }
    w.Append(r);
    while (next_event < log.events.size() && log.events[next_event].frame == f)
      w.AddEvent(log.events[next_event++]);
  }
  w.Close();
  io::LabelSet labels = io::ReadLabels(io::LabelsPathFor(from));
  labels.log_uuid = w.uuid();
  io::WriteLabels(io::LabelsPathFor(path), labels);
}

TEST(LabelOutcomes, UdpLogExitsTwoNamingTheFile) {
  const TempDir dir;
  const std::string log = RecordLabelledGame(dir);
  io::GameLogHeader header = io::ReadGameLogHeader(log);
  header.source = "udp";
  header.uuid.clear();
  const std::string udp = dir.Path("live.h5");
  CopyWithHeader(log, header, udp);
  const auto r = RunApp("soty-label", "outcomes " + udp);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find(udp), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("source udp"), std::string::npos) << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
}

TEST(LabelOutcomes, GameThisBuildCannotRebuildExitsTwo) {
  const TempDir dir;
  const std::string log = RecordLabelledGame(dir);
  const io::GameLogHeader original = io::ReadGameLogHeader(log);
  // The notes name another training game than the one played: its UUID does not match.
  io::GameLogHeader header = original;
  header.uuid.clear();
  const std::size_t at = header.notes.find("training game 0 of seed 4");
  ASSERT_NE(at, std::string::npos) << header.notes;
  header.notes.replace(at, 25, "training game 1 of seed 4");
  const std::string other = dir.Path("other.h5");
  CopyWithHeader(log, header, other);
  const auto r = RunApp("soty-label", "outcomes " + other);
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_NE(r.err.find(other), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("/@uuid"), std::string::npos) << r.err;
  // No training game named at all (soty-play match's games, say).
  header.notes = "noise 0 m, 0 rad";
  const std::string unnamed = dir.Path("unnamed.h5");
  CopyWithHeader(log, header, unnamed);
  const auto u = RunApp("soty-label", "outcomes " + unnamed);
  EXPECT_EQ(u.code, 2) << u.all();
  EXPECT_NE(u.err.find("not a soty-record sim training game"), std::string::npos) << u.err;
  // The log's own header over frames that are not the game's: the content hash catches it.
  const std::string shifted = dir.Path("shifted.h5");
  CopyWithHeader(log, original, shifted, /*nudge=*/true);
  const auto s = RunApp("soty-label", "outcomes " + shifted);
  EXPECT_EQ(s.code, 2) << s.all();
  EXPECT_NE(s.err.find("differs from the log's frames"), std::string::npos) << s.err;
}

}  // namespace
}  // namespace soty

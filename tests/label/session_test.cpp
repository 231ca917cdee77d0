// Session: every key of the map, driven directly (the integration test drives the same keys
// through soty-label --keys).
#include "soty/label/session.hpp"

#include <initializer_list>
#include <tuple>

#include <gtest/gtest.h>

namespace soty::label {
namespace {

constexpr std::int64_t kFrames = 1000;
constexpr double kPeriod = 1.0 / 60.0;

io::LabelInterval L(std::int64_t a, std::int64_t b, LabelClass c, std::string who = "ann") {
  io::LabelInterval l;
  l.start_frame = a;
  l.end_frame = b;
  l.cls = c;
  l.annotator = std::move(who);
  l.edited_at = 42.0;
  return l;
}

using Span = std::tuple<std::int64_t, std::int64_t, LabelClass>;
std::vector<Span> Spans(const Session& s) {
  std::vector<Span> v;
  for (const auto& l : s.labels().intervals) v.emplace_back(l.start_frame, l.end_frame, l.cls);
  return v;
}

Session Make(std::vector<io::LabelInterval> intervals = {}) {
  io::LabelSet set;
  set.uuid = "labels-uuid";
  set.log_uuid = "log-uuid";
  set.log_num_frames = kFrames;
  set.intervals = std::move(intervals);
  SessionOptions o;
  o.annotator = "ann";
  o.clock = [] { return 1234.5; };
  return Session(kFrames, kPeriod, std::move(set), o);
}

// Applies keys; returns how many reported a completed edit.
int Press(Session* s, std::initializer_list<Key> keys) {
  int edits = 0;
  for (Key k : keys) edits += s->Apply(k).labels_changed ? 1 : 0;
  return edits;
}

void Goto(Session* s, std::int64_t frame) {
  s->Apply(Key::kG);
  for (char c : std::to_string(frame)) s->Apply(*KeyFromName(std::string(1, c)));
  s->Apply(Key::kEnter);
}

constexpr auto kSweep = LabelClass::kSweepBall;
constexpr auto kBlock = LabelClass::kBlock;
constexpr auto kNone = LabelClass::kNone;

TEST(SessionTest, OpensPausedAtFrameZero) {
  Session s = Make();
  EXPECT_EQ(s.playhead(), 0);
  EXPECT_FALSE(s.playing());
  EXPECT_DOUBLE_EQ(s.speed(), 1.0);
  EXPECT_TRUE(s.saved());
  EXPECT_FALSE(s.open_interval());
  EXPECT_FALSE(s.help() || s.trails() || s.velocities());
}

TEST(SessionTest, NavigationKeys) {
  Session s = Make();
  Press(&s, {Key::kRight});
  EXPECT_EQ(s.playhead(), 1);
  Press(&s, {Key::kLeft, Key::kLeft});
  EXPECT_EQ(s.playhead(), 0);  // clamped
  Press(&s, {Key::kPeriod});
  EXPECT_EQ(s.playhead(), 10);
  Press(&s, {Key::kComma});
  EXPECT_EQ(s.playhead(), 0);
  Press(&s, {Key::kPageDown});
  EXPECT_EQ(s.playhead(), 300);  // 5 s at 60 frames/s
  Press(&s, {Key::kPageDown, Key::kPageUp});
  EXPECT_EQ(s.playhead(), 300);
  Press(&s, {Key::kEnd});
  EXPECT_EQ(s.playhead(), kFrames - 1);
  Press(&s, {Key::kPeriod});
  EXPECT_EQ(s.playhead(), kFrames - 1);
  Press(&s, {Key::kHome});
  EXPECT_EQ(s.playhead(), 0);
}

TEST(SessionTest, PlaybackAndSpeed) {
  Session s = Make();
  Press(&s, {Key::kSpace});
  EXPECT_TRUE(s.playing());
  s.Advance(1.0);  // one second at x1: 60 frames
  EXPECT_EQ(s.playhead(), 60);
  Press(&s, {Key::kEqual});
  EXPECT_DOUBLE_EQ(s.speed(), 2.0);
  s.Advance(0.5);
  EXPECT_EQ(s.playhead(), 120);
  Press(&s, {Key::kMinus, Key::kMinus, Key::kMinus});
  EXPECT_DOUBLE_EQ(s.speed(), 0.25);
  for (int i = 0; i < 8; ++i) s.Advance(kPeriod);  // 8 ticks at x1/4: 2 frames
  EXPECT_EQ(s.playhead(), 122);
  Press(&s, {Key::kSpace});
  EXPECT_FALSE(s.playing());
  s.Advance(10.0);
  EXPECT_EQ(s.playhead(), 122);
  // Speed limits x1/16 .. x16.
  for (int i = 0; i < 10; ++i) s.Apply(Key::kMinus);
  EXPECT_DOUBLE_EQ(s.speed(), 1.0 / 16.0);
  for (int i = 0; i < 20; ++i) s.Apply(Key::kEqual);
  EXPECT_DOUBLE_EQ(s.speed(), 16.0);
  // Playing stops at the last frame; space there does nothing.
  Press(&s, {Key::kSpace});
  s.Advance(100.0);
  EXPECT_EQ(s.playhead(), kFrames - 1);
  EXPECT_FALSE(s.playing());
  Press(&s, {Key::kSpace});
  EXPECT_FALSE(s.playing());
}

TEST(SessionTest, GotoFrame) {
  Session s = Make();
  Goto(&s, 345);
  EXPECT_EQ(s.playhead(), 345);
  EXPECT_FALSE(s.goto_entry());
  // Backspace edits, esc cancels, enter with nothing does nothing.
  Press(&s, {Key::kG, Key::kDigit1, Key::kDigit9, Key::kBackspace});
  EXPECT_EQ(*s.goto_entry(), "1");
  Press(&s, {Key::kEscape});
  EXPECT_FALSE(s.goto_entry());
  EXPECT_EQ(s.playhead(), 345);
  Press(&s, {Key::kG, Key::kEnter});
  EXPECT_EQ(s.playhead(), 345);
  // Past the end: the last frame.
  Goto(&s, 99999);
  EXPECT_EQ(s.playhead(), kFrames - 1);
  // Digits inside the entry never label; another key closes the entry and does its job.
  Press(&s, {Key::kG, Key::kDigit1, Key::kRight});
  EXPECT_FALSE(s.goto_entry());
  EXPECT_FALSE(s.open_interval());
  EXPECT_EQ(s.playhead(), kFrames - 1);
  Press(&s, {Key::kG, Key::kDigit2, Key::kHome});
  EXPECT_EQ(s.playhead(), 0);
}

TEST(SessionTest, OpenAndCloseEachClass) {
  Session s = Make();
  Goto(&s, 100);
  EXPECT_EQ(Press(&s, {Key::kDigit1}), 0);
  ASSERT_TRUE(s.open_interval());
  EXPECT_EQ(s.open_interval()->start, 100);
  EXPECT_EQ(s.open_interval()->cls, kSweep);
  Goto(&s, 150);
  EXPECT_EQ(Press(&s, {Key::kDigit1}), 1);
  EXPECT_FALSE(s.open_interval());
  EXPECT_FALSE(s.saved());
  s.MarkSaved();
  Goto(&s, 300);
  Press(&s, {Key::kDigit2});
  Goto(&s, 320);
  Press(&s, {Key::kDigit2});
  Goto(&s, 500);
  Press(&s, {Key::kDigit0});
  Goto(&s, 510);
  Press(&s, {Key::kDigit0});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{100, 150, kSweep}, {300, 320, kBlock}, {500, 510, kNone}}));
  for (const auto& l : s.labels().intervals) {
    EXPECT_EQ(l.annotator, "ann");
    EXPECT_DOUBLE_EQ(l.edited_at, 1234.5);
  }
}

TEST(SessionTest, ClosingBeforeTheStartSwaps) {
  Session s = Make();
  Goto(&s, 200);
  Press(&s, {Key::kDigit2});
  Goto(&s, 180);
  Press(&s, {Key::kDigit2});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{180, 200, kBlock}}));
  // A one-frame label: open and close on the same frame.
  Goto(&s, 50);
  Press(&s, {Key::kDigit1, Key::kDigit1});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{50, 50, kSweep}, {180, 200, kBlock}}));
}

TEST(SessionTest, SecondClassKeyChangesTheOpenClass) {
  Session s = Make();
  Goto(&s, 10);
  Press(&s, {Key::kDigit1});
  Goto(&s, 20);
  EXPECT_EQ(Press(&s, {Key::kDigit2}), 0);
  EXPECT_EQ(s.open_interval()->cls, kBlock);
  EXPECT_EQ(s.open_interval()->start, 10);
  EXPECT_EQ(Press(&s, {Key::kDigit2}), 1);
  EXPECT_EQ(Spans(s), (std::vector<Span>{{10, 20, kBlock}}));
}

TEST(SessionTest, EscapeCancelsInOrder) {
  Session s = Make();
  Press(&s, {Key::kDigit1, Key::kH, Key::kG});
  Press(&s, {Key::kEscape});  // the go-to entry
  EXPECT_FALSE(s.goto_entry());
  EXPECT_TRUE(s.help());
  EXPECT_TRUE(s.open_interval());
  Press(&s, {Key::kEscape});  // the help
  EXPECT_FALSE(s.help());
  EXPECT_TRUE(s.open_interval());
  Press(&s, {Key::kEscape});  // the open interval
  EXPECT_FALSE(s.open_interval());
  EXPECT_TRUE(s.labels().intervals.empty());
  EXPECT_TRUE(s.saved());
}

TEST(SessionTest, OverlapOtherClassTrimsSameClassMerges) {
  Session s = Make({L(100, 200, kSweep), L(300, 400, kBlock, "teacher"), L(600, 700, kSweep)});
  // Block inside a sweep: splits it in two.
  Goto(&s, 140);
  Press(&s, {Key::kDigit2});
  Goto(&s, 160);
  Press(&s, {Key::kDigit2});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{100, 139, kSweep},
                                         {140, 160, kBlock},
                                         {161, 200, kSweep},
                                         {300, 400, kBlock},
                                         {600, 700, kSweep}}));
  // A sweep over the end of a block and the start of a sweep: trims the block, merges the sweep.
  Goto(&s, 350);
  Press(&s, {Key::kDigit1});
  Goto(&s, 650);
  Press(&s, {Key::kDigit1});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{100, 139, kSweep},
                                         {140, 160, kBlock},
                                         {161, 200, kSweep},
                                         {300, 349, kBlock},
                                         {350, 700, kSweep}}));
  // A none label that covers labels removes them.
  Goto(&s, 90);
  Press(&s, {Key::kDigit0});
  Goto(&s, 210);
  Press(&s, {Key::kDigit0});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{90, 210, kNone}, {300, 349, kBlock}, {350, 700, kSweep}}));
  // Trimmed neighbours keep their annotator and edit time.
  EXPECT_EQ(s.labels().intervals[1].annotator, "teacher");
  EXPECT_DOUBLE_EQ(s.labels().intervals[1].edited_at, 42.0);
  EXPECT_EQ(s.labels().intervals[2].annotator, "ann");
}

TEST(SessionTest, InsertIntervalKeepsLabelsDisjoint) {
  // Every pair of a small universe of intervals: the result is sorted and disjoint and the
  // added interval's frames all carry its class.
  const std::vector<io::LabelInterval> base = {L(10, 19, kSweep), L(30, 39, kBlock),
                                               L(40, 45, kNone)};
  for (std::int64_t a = 0; a < 50; a += 3) {
    for (std::int64_t b = a; b < 50; b += 4) {
      for (LabelClass c : {kSweep, kBlock, kNone}) {
        const auto out = InsertInterval(base, L(a, b, c, "new"));
        for (std::size_t i = 1; i < out.size(); ++i)
          ASSERT_LT(out[i - 1].end_frame, out[i].start_frame);
        for (std::int64_t f = a; f <= b; ++f) {
          int covering = 0;
          for (const auto& l : out) {
            if (l.start_frame <= f && f <= l.end_frame) {
              ++covering;
              EXPECT_EQ(l.cls, c);
            }
          }
          EXPECT_EQ(covering, 1);
        }
        // Frames outside the new interval keep their old class.
        for (std::int64_t f = 0; f < 50; ++f) {
          if (f >= a && f <= b) continue;
          int before = -1, after = -1;
          for (const auto& l : base)
            if (l.start_frame <= f && f <= l.end_frame) before = static_cast<int>(l.cls);
          for (const auto& l : out)
            if (l.start_frame <= f && f <= l.end_frame) after = static_cast<int>(l.cls);
          EXPECT_EQ(before, after) << a << " " << b << " " << f;
        }
      }
    }
  }
}

TEST(SessionTest, MoveStartAndEnd) {
  Session s = Make({L(100, 200, kSweep), L(300, 400, kBlock)});
  // Inside a label: '[' and ']' trim it to the playhead.
  Goto(&s, 120);
  EXPECT_EQ(Press(&s, {Key::kBracketLeft}), 1);
  Goto(&s, 180);
  EXPECT_EQ(Press(&s, {Key::kBracketRight}), 1);
  EXPECT_EQ(Spans(s), (std::vector<Span>{{120, 180, kSweep}, {300, 400, kBlock}}));
  // Outside: '[' stretches the next label left, ']' the previous one right.
  Goto(&s, 250);
  Press(&s, {Key::kBracketLeft});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{120, 180, kSweep}, {250, 400, kBlock}}));
  Goto(&s, 240);
  Press(&s, {Key::kBracketRight});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{120, 240, kSweep}, {250, 400, kBlock}}));
  // The label to the right is the nearest one, so a stretch never crosses another label.
  Goto(&s, 100);
  Press(&s, {Key::kBracketLeft});
  Goto(&s, 260);
  EXPECT_EQ(s.LabelAt(260), 1);
  Goto(&s, 245);
  Press(&s, {Key::kBracketRight});  // between labels: moves the end of the sweep to 245
  EXPECT_EQ(Spans(s), (std::vector<Span>{{100, 245, kSweep}, {250, 400, kBlock}}));
  // Nothing to move: no edit.
  Goto(&s, 500);
  EXPECT_EQ(Press(&s, {Key::kBracketLeft}), 0);
  EXPECT_FALSE(s.message().empty());
  Goto(&s, 10);
  EXPECT_EQ(Press(&s, {Key::kBracketRight}), 0);
  Goto(&s, 100);
  EXPECT_EQ(Press(&s, {Key::kBracketLeft}), 0);  // already starts here
  // The edited label takes this session's annotator.
  EXPECT_EQ(s.labels().intervals[0].annotator, "ann");
}

TEST(SessionTest, DeleteRemovesTheLabelUnderThePlayhead) {
  Session s = Make({L(100, 200, kSweep, "teacher"), L(300, 400, kBlock)});
  Goto(&s, 250);
  EXPECT_EQ(Press(&s, {Key::kDelete}), 0);
  Goto(&s, 150);
  EXPECT_EQ(Press(&s, {Key::kDelete}), 1);
  EXPECT_EQ(Spans(s), (std::vector<Span>{{300, 400, kBlock}}));
}

TEST(SessionTest, NextPreviousAndUnlabelled) {
  Session s = Make({L(0, 99, kSweep), L(100, 200, kBlock), L(300, 400, kNone), L(600, 999, kSweep)});
  Press(&s, {Key::kN});
  EXPECT_EQ(s.playhead(), 100);
  Press(&s, {Key::kN});
  EXPECT_EQ(s.playhead(), 300);
  Press(&s, {Key::kN, Key::kN});
  EXPECT_EQ(s.playhead(), 600);  // no label after the last: stays
  Press(&s, {Key::kB});
  EXPECT_EQ(s.playhead(), 300);
  Goto(&s, 350);
  Press(&s, {Key::kB});  // inside a label: its previous one
  EXPECT_EQ(s.playhead(), 300);
  Press(&s, {Key::kB, Key::kB, Key::kB});
  EXPECT_EQ(s.playhead(), 0);
  // f: first unlabelled frame after the playhead that follows a label.
  Press(&s, {Key::kF});
  EXPECT_EQ(s.playhead(), 201);  // 0..99 and 100..200 touch: the first gap is 201
  Press(&s, {Key::kF});
  EXPECT_EQ(s.playhead(), 401);
  Press(&s, {Key::kF});
  EXPECT_EQ(s.playhead(), 401);  // the last label runs to the end: no stretch after it
  EXPECT_FALSE(s.message().empty());
}

TEST(SessionTest, UndoRedo) {
  Session s = Make({L(100, 200, kSweep)});
  EXPECT_EQ(Press(&s, {Key::kU}), 0);  // nothing to undo
  Goto(&s, 150);
  Press(&s, {Key::kDelete});
  Goto(&s, 10);
  Press(&s, {Key::kDigit2});
  Goto(&s, 20);
  Press(&s, {Key::kDigit2});
  EXPECT_EQ(Spans(s), (std::vector<Span>{{10, 20, kBlock}}));
  EXPECT_EQ(Press(&s, {Key::kU}), 1);
  EXPECT_TRUE(Spans(s).empty());
  EXPECT_EQ(Press(&s, {Key::kU}), 1);
  EXPECT_EQ(Spans(s), (std::vector<Span>{{100, 200, kSweep}}));
  EXPECT_EQ(Press(&s, {Key::kY}), 1);
  EXPECT_TRUE(Spans(s).empty());
  // A new edit clears the redo stack.
  Press(&s, {Key::kDigit0, Key::kDigit0});
  EXPECT_EQ(s.redo_depth(), 0u);
  EXPECT_EQ(Press(&s, {Key::kY}), 0);
  EXPECT_EQ(Spans(s), (std::vector<Span>{{20, 20, kNone}}));
  // Undo does not touch the playhead or an open interval.
  Goto(&s, 700);
  Press(&s, {Key::kDigit1, Key::kU});
  EXPECT_EQ(s.playhead(), 700);
  EXPECT_TRUE(s.open_interval());
}

TEST(SessionTest, TogglesAndQuit) {
  Session s = Make();
  Press(&s, {Key::kT, Key::kV, Key::kH});
  EXPECT_TRUE(s.trails() && s.velocities() && s.help());
  Press(&s, {Key::kT, Key::kV, Key::kH});
  EXPECT_FALSE(s.trails() || s.velocities() || s.help());
  Press(&s, {Key::kSpace, Key::kDigit1});
  const Outcome q = s.Apply(Key::kQ);
  EXPECT_TRUE(q.quit);
  EXPECT_FALSE(q.labels_changed);
  EXPECT_FALSE(s.open_interval());  // discarded
  EXPECT_FALSE(s.playing());
  EXPECT_TRUE(s.labels().intervals.empty());
}

TEST(SessionTest, UnusedDigitsAndEnterDoNothing) {
  Session s = Make();
  Press(&s, {Key::kDigit3, Key::kDigit4, Key::kDigit5, Key::kDigit6, Key::kDigit7, Key::kDigit8,
             Key::kDigit9, Key::kEnter, Key::kBackspace});
  EXPECT_EQ(s.playhead(), 0);
  EXPECT_FALSE(s.open_interval());
  EXPECT_TRUE(s.labels().intervals.empty());
}

TEST(SessionTest, OptionsValidate) {
  SessionOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.annotator = "";
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("annotator"), std::string::npos);
  o = {};
  o.step_frames = 0;
  EXPECT_FALSE(o.IsValid(&why));
}

}  // namespace
}  // namespace soty::label

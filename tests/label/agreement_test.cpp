// Frame-level Cohen's kappa and interval F1 on hand-computed cases.
#include "soty/label/agreement.hpp"

#include <gtest/gtest.h>

#include <string>

#include "soty/core/error.hpp"

namespace soty::label {
namespace {

io::LabelInterval Iv(std::int64_t s, std::int64_t e, LabelClass c) {
  io::LabelInterval iv;
  iv.start_frame = s;
  iv.end_frame = e;
  iv.cls = c;
  iv.annotator = "x";
  return iv;
}

io::LabelSet Set(std::int64_t frames, std::vector<io::LabelInterval> ivs) {
  io::LabelSet s;
  s.uuid = "labels";
  s.log_uuid = "log-1";
  s.log_num_frames = frames;
  s.intervals = std::move(ivs);
  return s;
}

constexpr LabelClass N = LabelClass::kNone;
constexpr LabelClass S = LabelClass::kSweepBall;
constexpr LabelClass B = LabelClass::kBlock;

TEST(Agreement, HandComputedKappaAndF1) {
  // 10 frames.  A: S S S S . . B B . .   (sweep [0,3], block [6,7])
  //             B: . S S S . . B B B .   (sweep [1,3], block [6,8])
  const io::LabelSet a = Set(10, {Iv(0, 3, S), Iv(6, 7, B)});
  const io::LabelSet b = Set(10, {Iv(1, 3, S), Iv(6, 8, B)});
  const Agreement g = CompareLabels(a, b);
  EXPECT_EQ(g.num_frames, 10);
  // Confusion (rows A): A=none frames 4,5,8,9 -> B none,none,block,none;
  // A=sweep frames 0-3 -> B none,sweep,sweep,sweep; A=block frames 6,7 -> block,block.
  EXPECT_EQ(g.confusion[0][0], 3);
  EXPECT_EQ(g.confusion[0][1], 0);
  EXPECT_EQ(g.confusion[0][2], 1);
  EXPECT_EQ(g.confusion[1][0], 1);
  EXPECT_EQ(g.confusion[1][1], 3);
  EXPECT_EQ(g.confusion[1][2], 0);
  EXPECT_EQ(g.confusion[2][0], 0);
  EXPECT_EQ(g.confusion[2][1], 0);
  EXPECT_EQ(g.confusion[2][2], 2);
  // p_o = 8/10; rows (A) none 4, sweep 4, block 2; columns (B) none 4, sweep 3, block 3;
  // p_e = 0.4*0.4 + 0.4*0.3 + 0.2*0.3 = 0.34; kappa = (0.8 - 0.34) / 0.66 = 0.69697.
  EXPECT_NEAR(g.observed, 0.8, 1e-12);
  EXPECT_NEAR(g.expected, 0.34, 1e-12);
  EXPECT_NEAR(g.kappa, 0.46 / 0.66, 1e-12);
  // Intervals: sweep IoU = 3/4, block IoU = 2/3, both >= 0.5: P = R = F1 = 1.
  EXPECT_EQ(g.intervals.matched, 2);
  EXPECT_EQ(g.intervals.intervals_a, 2);
  EXPECT_EQ(g.intervals.intervals_b, 2);
  EXPECT_DOUBLE_EQ(g.intervals.f1, 1.0);
  EXPECT_EQ(g.per_class[1].matched, 1);
  EXPECT_EQ(g.per_class[2].matched, 1);
  // Symmetric in kappa.
  EXPECT_NEAR(CompareLabels(b, a).kappa, g.kappa, 1e-12);
}

TEST(Agreement, IouThresholdAndClasses) {
  // A sweep [0,9]; B sweep [0,3]: IoU 4/10 < 0.5: no match. B block [6,9] is another class.
  const io::LabelSet a = Set(20, {Iv(0, 9, S)});
  const io::LabelSet b = Set(20, {Iv(0, 3, S), Iv(6, 9, B)});
  Agreement g = CompareLabels(a, b);
  EXPECT_EQ(g.intervals.matched, 0);
  EXPECT_EQ(g.intervals.intervals_a, 1);
  EXPECT_EQ(g.intervals.intervals_b, 2);
  EXPECT_EQ(g.intervals.precision, 0.0);
  EXPECT_EQ(g.intervals.recall, 0.0);
  EXPECT_EQ(g.intervals.f1, 0.0);
  // With min_iou 0.4 the sweep pair matches: P = 1/2, R = 1/1, F1 = 2/3.
  AgreementOptions o;
  o.min_iou = 0.4;
  g = CompareLabels(a, b, o);
  EXPECT_EQ(g.intervals.matched, 1);
  EXPECT_NEAR(g.intervals.precision, 0.5, 1e-12);
  EXPECT_NEAR(g.intervals.recall, 1.0, 1e-12);
  EXPECT_NEAR(g.intervals.f1, 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(g.per_class[2].precision, 0.0, 1e-12);  // B's block has no partner
  // IoU exactly 0.5 counts: A [0,1] and B [0,3]: 2/4.
  g = CompareLabels(Set(20, {Iv(0, 1, S)}), Set(20, {Iv(0, 3, S)}));
  EXPECT_EQ(g.intervals.matched, 1);
}

TEST(Agreement, GreedyOneToOneByDecreasingIou) {
  // A1 [0,9], A2 [0,3]; B1 [0,5], B2 [0,9] (all sweep; overlapping sets are allowed here).
  // IoU: A1-B1 6/10 = 0.6, A1-B2 1.0, A2-B1 4/6 = 0.667, A2-B2 4/10 = 0.4.
  // Greedy by IoU takes A1-B2 (1.0), then A2-B1 (0.667): two matches. (First-fit in A's
  // order would pair A1-B1 and leave A2 unmatched.)
  const Agreement g = CompareLabels(Set(10, {Iv(0, 9, S), Iv(0, 3, S)}),
                                    Set(10, {Iv(0, 5, S), Iv(0, 9, S)}));
  EXPECT_EQ(g.intervals.matched, 2);
  EXPECT_DOUBLE_EQ(g.intervals.f1, 1.0);
  // One B interval may match only one A interval: A [0,1], [2,3]; B [0,3]: IoU 0.5 each,
  // the tie goes to A's earlier interval. P = 1/1, R = 1/2, F1 = 2/3.
  const Agreement h = CompareLabels(Set(10, {Iv(0, 1, B), Iv(2, 3, B)}), Set(10, {Iv(0, 3, B)}));
  EXPECT_EQ(h.intervals.matched, 1);
  EXPECT_NEAR(h.intervals.precision, 1.0, 1e-12);
  EXPECT_NEAR(h.intervals.recall, 0.5, 1e-12);
  EXPECT_NEAR(h.intervals.f1, 2.0 / 3.0, 1e-12);
}

TEST(Agreement, ExplicitNoneIntervals) {
  // An explicit none interval agrees with no label at frame level.
  const io::LabelSet a = Set(10, {Iv(0, 4, N), Iv(5, 9, S)});
  const io::LabelSet b = Set(10, {Iv(5, 9, S)});
  Agreement g = CompareLabels(a, b);
  EXPECT_DOUBLE_EQ(g.observed, 1.0);
  EXPECT_DOUBLE_EQ(g.kappa, 1.0);
  EXPECT_EQ(g.intervals.intervals_a, 1);  // the none interval does not take part
  EXPECT_DOUBLE_EQ(g.intervals.f1, 1.0);
  AgreementOptions o;
  o.include_none_intervals = true;
  g = CompareLabels(a, b, o);
  EXPECT_EQ(g.intervals.intervals_a, 2);
  EXPECT_EQ(g.intervals.intervals_b, 1);
  EXPECT_EQ(g.per_class[0].intervals_a, 1);
  EXPECT_EQ(g.per_class[0].recall, 0.0);
  // P = 1/1, R = 1/2.
  EXPECT_NEAR(g.intervals.f1, 2.0 / 3.0, 1e-12);
}

TEST(Agreement, KappaEdgeCases) {
  // Both empty: every frame none on both sides, p_e = 1: kappa defined as 1; no intervals:
  // P = R = F1 = 1.
  Agreement g = CompareLabels(Set(10, {}), Set(10, {}));
  EXPECT_DOUBLE_EQ(g.kappa, 1.0);
  EXPECT_DOUBLE_EQ(g.intervals.f1, 1.0);
  // A all sweep, B nothing: p_o = 0, p_e = 1*0 + 0*1 = 0: kappa 0.
  g = CompareLabels(Set(10, {Iv(0, 9, S)}), Set(10, {}));
  EXPECT_DOUBLE_EQ(g.kappa, 0.0);
  EXPECT_DOUBLE_EQ(g.intervals.f1, 0.0);
  // Perfectly opposite halves: p_o = 0, p_e = 0.5: kappa -1.
  g = CompareLabels(Set(10, {Iv(0, 4, S)}), Set(10, {Iv(5, 9, S)}));
  EXPECT_DOUBLE_EQ(g.kappa, -1.0);
  // CohenKappa on a matrix directly: [[20, 5], [10, 15]] as a 2-class case in 3x3:
  // p_o = 35/50 = 0.7; p_e = 0.5*0.6 + 0.5*0.4 = 0.5; kappa = 0.4.
  ConfusionMatrix m(3, std::vector<std::int64_t>(3, 0));
  m[0][0] = 20;
  m[0][1] = 5;
  m[1][0] = 10;
  m[1][1] = 15;
  EXPECT_NEAR(CohenKappa(m), 0.4, 1e-12);
}

TEST(Agreement, IntervalIou) {
  EXPECT_DOUBLE_EQ(IntervalIou(Iv(0, 9, S), Iv(0, 9, B)), 1.0);
  EXPECT_DOUBLE_EQ(IntervalIou(Iv(0, 9, S), Iv(10, 19, S)), 0.0);
  EXPECT_DOUBLE_EQ(IntervalIou(Iv(0, 9, S), Iv(5, 14, S)), 5.0 / 15.0);
  EXPECT_DOUBLE_EQ(IntervalIou(Iv(3, 3, S), Iv(3, 3, S)), 1.0);
}

TEST(Agreement, UnknownLengthUsesLastInterval) {
  io::LabelSet a = Set(0, {Iv(0, 3, S)});
  io::LabelSet b = Set(0, {Iv(2, 7, S)});
  const Agreement g = CompareLabels(a, b);
  EXPECT_EQ(g.num_frames, 8);
}

TEST(Agreement, Errors) {
  io::LabelSet a = Set(10, {Iv(0, 3, S)});
  io::LabelSet b = Set(10, {});
  b.log_uuid = "log-2";
  try {
    CompareLabels(a, b, {}, "a.labels.h5", "b.labels.h5");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "b.labels.h5");
    EXPECT_EQ(e.field(), "log_uuid");
    EXPECT_NE(std::string(e.what()).find("log-2"), std::string::npos);
  }
  b.log_uuid = "log-1";
  b.log_num_frames = 11;
  EXPECT_THROW(CompareLabels(a, b), DataError);
  b.log_num_frames = 10;
  b.intervals = {Iv(5, 10, B)};  // end past the last frame
  try {
    CompareLabels(a, b, {}, "a", "b");
    FAIL() << "expected DataError";
  } catch (const DataError& e) {
    EXPECT_EQ(e.field(), "intervals");
  }
  b.intervals = {Iv(5, 4, B)};  // end before start
  EXPECT_THROW(CompareLabels(a, b), DataError);
  AgreementOptions o;
  o.min_iou = 0.0;
  EXPECT_FALSE(o.IsValid(nullptr));
  EXPECT_THROW(CompareLabels(a, a, o), UsageError);
}

TEST(Agreement, Report) {
  const Agreement g = CompareLabels(Set(10, {Iv(0, 3, S), Iv(6, 7, B)}),
                                    Set(10, {Iv(1, 3, S), Iv(6, 8, B)}));
  const std::string r = FormatAgreement(g, "alice", "bob");
  EXPECT_NE(r.find("kappa: 0.6970"), std::string::npos) << r;
  EXPECT_NE(r.find("rows alice, columns bob"), std::string::npos) << r;
  EXPECT_NE(r.find("sweep_ball"), std::string::npos);
  EXPECT_NE(r.find("all"), std::string::npos);
}

}  // namespace
}  // namespace soty::label

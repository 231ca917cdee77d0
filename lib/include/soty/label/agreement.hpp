#pragma once
// Agreement between two annotators' labels of the same game log (`soty-label agree`):
// frame-level Cohen's kappa over none and the labels' classes (none / sweep_ball / block for
// the paper's set), and interval F1. Both files must declare the same class set.
// Definitions in docs/teacher.md.
//
//  - Frame level: every frame of the log gets one class from each label set; frames with no
//    interval count as none (so an explicit `none` interval and no label agree). Cohen's
//    kappa = (p_o - p_e) / (1 - p_e), p_o the fraction of frames on which A and B agree, p_e
//    the agreement expected by chance from the two class distributions. When p_e = 1 (both
//    sets put every frame in the same single class) kappa is 1.
//  - Interval level: an interval of A matches one of B when both have the same class and
//    their intersection over union (in frames, ends inclusive) is >= min_iou. Matching is
//    greedy one-to-one: candidate pairs in order of decreasing IoU (ties: A's earlier
//    interval, then B's earlier interval) are taken when neither side is matched yet.
//    Precision = matches / intervals of B, recall = matches / intervals of A (A is the
//    reference), F1 their harmonic mean. With no intervals on either side all three are 1;
//    with none on one side only, they are 0. Explicit `none` intervals take part only with
//    include_none_intervals (they carry no intervention, so by default only the classes'
//    intervals are compared).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "soty/features/labels.hpp"
#include "soty/io/labels.hpp"

namespace soty::label {

/// Counts, [class of A][class of B], shape = [1 + k, 1 + k] (LabelClass values).
using ConfusionMatrix = std::vector<std::vector<std::int64_t>>;

struct AgreementOptions {
  double min_iou = 0.5;                 ///< IoU an interval match needs, in (0, 1]
  bool include_none_intervals = false;  ///< also match explicit `none` intervals
  bool IsValid(std::string* why) const;
};

/// Precision, recall and F1 of interval matching, for one class or all together.
struct IntervalScores {
  std::int64_t intervals_a = 0;  ///< intervals of A that take part, count
  std::int64_t intervals_b = 0;  ///< intervals of B that take part, count
  std::int64_t matched = 0;      ///< matched pairs, count
  double precision = 0.0;        ///< matched / intervals_b, in [0, 1]
  double recall = 0.0;           ///< matched / intervals_a, in [0, 1]
  double f1 = 0.0;               ///< harmonic mean of precision and recall, in [0, 1]
};

struct Agreement {
  std::int64_t num_frames = 0;  ///< frames compared, count
  ClassSet classes;             ///< the two label sets' classes
  /// confusion[a][b]: frames A put in class a and B in class b (LabelClass values), counts.
  ConfusionMatrix confusion;
  double observed = 0.0;  ///< p_o, fraction of frames on which A and B agree
  double expected = 0.0;  ///< p_e, agreement expected by chance
  double kappa = 0.0;     ///< Cohen's kappa, in [-1, 1]
  IntervalScores intervals;  ///< over all compared classes together
  /// Per class (index = LabelClass value; [0] is filled only with include_none_intervals),
  /// shape = [1 + k].
  std::vector<IntervalScores> per_class;
};

/// Compares A (the reference) with B. Both must belong to the same log: equal log_uuid and
/// log_num_frames, and the same class set, else DataError (field "log_uuid" /
/// "log_num_frames" / "/@classes", naming B). Frames compared:
/// log_num_frames, or, when that is 0, one past the last interval end of either set.
/// Intervals must lie in [0, num_frames) with start <= end (else DataError, field
/// "intervals"); where intervals of one set overlap, the later one in the list wins per frame.
/// `name_a` / `name_b` name the sets in error messages (e.g. their file paths).
Agreement CompareLabels(const io::LabelSet& a, const io::LabelSet& b,
                        const AgreementOptions& options = {}, const std::string& name_a = "A",
                        const std::string& name_b = "B");

/// Cohen's kappa of a confusion matrix (counts, rows = A, columns = B), as above.
double CohenKappa(const ConfusionMatrix& confusion);

/// Intersection over union of two frame intervals [start, end], ends inclusive, in [0, 1].
double IntervalIou(const io::LabelInterval& x, const io::LabelInterval& y);

/// A human-readable report: frames, kappa, p_o, p_e, the confusion matrix, and interval
/// precision / recall / F1 overall and per class. Lines end with '\n'.
std::string FormatAgreement(const Agreement& agreement, const std::string& name_a = "A",
                            const std::string& name_b = "B");

}  // namespace soty::label

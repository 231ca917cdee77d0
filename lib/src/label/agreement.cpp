#include "soty/label/agreement.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>
#include <vector>

#include "soty/core/error.hpp"

namespace soty::label {
namespace {

std::size_t Value(LabelClass c) {
  return static_cast<std::size_t>(c);
}

void CheckIntervals(const io::LabelSet& s, std::int64_t num_frames, const std::string& name) {
  for (std::size_t i = 0; i < s.intervals.size(); ++i) {
    const io::LabelInterval& iv = s.intervals[i];
    if (iv.start_frame < 0 || iv.end_frame < iv.start_frame || iv.end_frame >= num_frames)
      throw DataError(name, "intervals",
                      "interval " + std::to_string(i) + " [" + std::to_string(iv.start_frame) +
                          ", " + std::to_string(iv.end_frame) + "] is not inside frames [0, " +
                          std::to_string(num_frames) + ")");
    if (!s.classes.Contains(iv.cls))
      throw DataError(name, "intervals",
                      "interval " + std::to_string(i) + " has class " +
                          std::to_string(static_cast<int>(iv.cls)) + ", not one of " +
                          s.classes.Description());
  }
}

std::vector<LabelClass> PerFrame(const io::LabelSet& s, std::int64_t num_frames) {
  std::vector<LabelClass> out(static_cast<std::size_t>(num_frames), LabelClass::kNone);
  for (const io::LabelInterval& iv : s.intervals)
    std::fill(out.begin() + iv.start_frame, out.begin() + iv.end_frame + 1, iv.cls);
  return out;
}

void FinishScores(IntervalScores* s) {
  if (s->intervals_a == 0 && s->intervals_b == 0) {
    s->precision = s->recall = s->f1 = 1.0;
    return;
  }
  const double m = static_cast<double>(s->matched);
  s->precision = s->intervals_b > 0 ? m / static_cast<double>(s->intervals_b) : 0.0;
  s->recall = s->intervals_a > 0 ? m / static_cast<double>(s->intervals_a) : 0.0;
  s->f1 = s->precision + s->recall > 0.0
              ? 2.0 * s->precision * s->recall / (s->precision + s->recall)
              : 0.0;
}

}  // namespace

bool AgreementOptions::IsValid(std::string* why) const {
  if (!(min_iou > 0.0 && min_iou <= 1.0)) {
    if (why != nullptr) *why = "min_iou must be in (0, 1]";
    return false;
  }
  return true;
}

double IntervalIou(const io::LabelInterval& x, const io::LabelInterval& y) {
  const std::int64_t inter =
      std::max<std::int64_t>(0, std::min(x.end_frame, y.end_frame) -
                                    std::max(x.start_frame, y.start_frame) + 1);
  const std::int64_t len_x = x.end_frame - x.start_frame + 1;
  const std::int64_t len_y = y.end_frame - y.start_frame + 1;
  const std::int64_t uni = len_x + len_y - inter;
  return uni > 0 ? static_cast<double>(inter) / static_cast<double>(uni) : 0.0;
}

double CohenKappa(const ConfusionMatrix& m) {
  const std::size_t c = m.size();
  std::int64_t n = 0, agree = 0;
  std::vector<std::int64_t> rows(c, 0), cols(c, 0);
  for (std::size_t i = 0; i < c; ++i) {
    for (std::size_t j = 0; j < c; ++j) {
      n += m[i][j];
      rows[i] += m[i][j];
      cols[j] += m[i][j];
    }
    agree += m[i][i];
  }
  if (n == 0) return 1.0;  // nothing to disagree on
  const double nd = static_cast<double>(n);
  const double po = static_cast<double>(agree) / nd;
  double pe = 0.0;
  for (std::size_t k = 0; k < c; ++k)
    pe += (static_cast<double>(rows[k]) / nd) * (static_cast<double>(cols[k]) / nd);
  if (pe >= 1.0) return 1.0;  // both all one class: then p_o = 1 as well
  return (po - pe) / (1.0 - pe);
}

Agreement CompareLabels(const io::LabelSet& a, const io::LabelSet& b,
                        const AgreementOptions& options, const std::string& name_a,
                        const std::string& name_b) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError("agreement options: " + why);
  if (a.log_uuid != b.log_uuid)
    throw DataError(name_b, "log_uuid",
                    "labels were made for log " + b.log_uuid + ", but " + name_a +
                        " for log " + a.log_uuid + ": they cannot be compared");
  if (a.log_num_frames != b.log_num_frames)
    throw DataError(name_b, "log_num_frames",
                    std::to_string(b.log_num_frames) + " frames, but " + name_a + " has " +
                        std::to_string(a.log_num_frames));
  std::int64_t n = a.log_num_frames;
  if (n <= 0) {
    n = 0;
    for (const io::LabelSet* s : {&a, &b})
      for (const io::LabelInterval& iv : s->intervals) n = std::max(n, iv.end_frame + 1);
  }
  if (a.classes != b.classes)
    throw DataError(name_b, "/@classes",
                    "its classes (" + b.classes.Joined() + ") are not those of " + name_a + " (" +
                        a.classes.Joined() + "): they cannot be compared");
  CheckIntervals(a, n, name_a);
  CheckIntervals(b, n, name_b);

  Agreement out;
  out.num_frames = n;
  out.classes = a.classes;
  const std::size_t c = static_cast<std::size_t>(a.classes.size()) + 1;
  out.confusion.assign(c, std::vector<std::int64_t>(c, 0));
  out.per_class.assign(c, IntervalScores{});
  const std::vector<LabelClass> fa = PerFrame(a, n), fb = PerFrame(b, n);
  for (std::int64_t i = 0; i < n; ++i) ++out.confusion[Value(fa[i])][Value(fb[i])];
  std::int64_t agree = 0;
  for (std::size_t k = 0; k < c; ++k) agree += out.confusion[k][k];
  out.observed = n > 0 ? static_cast<double>(agree) / static_cast<double>(n) : 1.0;
  if (n > 0) {
    std::vector<double> pa(c, 0.0), pb(c, 0.0);
    for (std::size_t i = 0; i < c; ++i)
      for (std::size_t j = 0; j < c; ++j) {
        pa[i] += static_cast<double>(out.confusion[i][j]) / static_cast<double>(n);
        pb[j] += static_cast<double>(out.confusion[i][j]) / static_cast<double>(n);
      }
    for (std::size_t k = 0; k < c; ++k) out.expected += pa[k] * pb[k];
  } else {
    out.expected = 1.0;
  }
  out.kappa = CohenKappa(out.confusion);

  // Interval matching: same class, IoU >= min_iou, greedy by decreasing IoU.
  auto takes_part = [&](const io::LabelInterval& iv) {
    return options.include_none_intervals || iv.cls != LabelClass::kNone;
  };
  struct Pair {
    double iou;
    std::size_t ia, ib;
  };
  std::vector<Pair> pairs;
  for (std::size_t i = 0; i < a.intervals.size(); ++i) {
    if (!takes_part(a.intervals[i])) continue;
    for (std::size_t j = 0; j < b.intervals.size(); ++j) {
      if (b.intervals[j].cls != a.intervals[i].cls) continue;
      const double iou = IntervalIou(a.intervals[i], b.intervals[j]);
      if (iou >= options.min_iou) pairs.push_back({iou, i, j});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& x, const Pair& y) {
    return std::tie(y.iou, x.ia, x.ib) < std::tie(x.iou, y.ia, y.ib);
  });
  std::vector<bool> used_a(a.intervals.size(), false), used_b(b.intervals.size(), false);
  for (const Pair& p : pairs) {
    if (used_a[p.ia] || used_b[p.ib]) continue;
    used_a[p.ia] = used_b[p.ib] = true;
    ++out.per_class[Value(a.intervals[p.ia].cls)].matched;
  }
  for (const io::LabelInterval& iv : a.intervals)
    if (takes_part(iv)) ++out.per_class[Value(iv.cls)].intervals_a;
  for (const io::LabelInterval& iv : b.intervals)
    if (takes_part(iv)) ++out.per_class[Value(iv.cls)].intervals_b;
  for (std::size_t k = 0; k < c; ++k) {
    out.intervals.intervals_a += out.per_class[k].intervals_a;
    out.intervals.intervals_b += out.per_class[k].intervals_b;
    out.intervals.matched += out.per_class[k].matched;
    FinishScores(&out.per_class[k]);
  }
  FinishScores(&out.intervals);
  return out;
}

std::string FormatAgreement(const Agreement& g, const std::string& name_a,
                            const std::string& name_b) {
  std::string s;
  char line[256];
  std::snprintf(line, sizeof line, "frames compared: %lld\n", static_cast<long long>(g.num_frames));
  s += line;
  std::snprintf(line, sizeof line,
                "frame-level Cohen's kappa: %.4f (observed agreement %.4f, by chance %.4f)\n",
                g.kappa, g.observed, g.expected);
  s += line;
  s += "confusion (rows " + name_a + ", columns " + name_b + "):\n";
  const std::size_t c = g.confusion.size();
  std::snprintf(line, sizeof line, "  %-12s", "");
  s += line;
  for (std::size_t j = 0; j < c; ++j) {
    const std::string_view nm = g.classes.Name(static_cast<LabelClass>(j));
    std::snprintf(line, sizeof line, " %12.*s", static_cast<int>(nm.size()), nm.data());
    s += line;
  }
  s += "\n";
  for (std::size_t i = 0; i < c; ++i) {
    const std::string_view nm = g.classes.Name(static_cast<LabelClass>(i));
    std::snprintf(line, sizeof line, "  %-12.*s", static_cast<int>(nm.size()), nm.data());
    s += line;
    for (std::size_t j = 0; j < c; ++j) {
      std::snprintf(line, sizeof line, " %12lld", static_cast<long long>(g.confusion[i][j]));
      s += line;
    }
    s += "\n";
  }
  s += "interval matching (same class, IoU >= threshold; " + name_a + " is the reference):\n";
  std::snprintf(line, sizeof line, "  %-12s %8s %8s %8s %10s %8s %8s\n", "class",
                ("n_" + name_a.substr(0, 6)).c_str(), ("n_" + name_b.substr(0, 6)).c_str(),
                "matched", "precision", "recall", "F1");
  s += line;
  auto row = [&](std::string_view nm, const IntervalScores& r) {
    std::snprintf(line, sizeof line, "  %-12.*s %8lld %8lld %8lld %10.4f %8.4f %8.4f\n",
                  static_cast<int>(nm.size()), nm.data(), static_cast<long long>(r.intervals_a),
                  static_cast<long long>(r.intervals_b), static_cast<long long>(r.matched),
                  r.precision, r.recall, r.f1);
    s += line;
  };
  for (std::size_t k = 0; k < g.per_class.size(); ++k) {
    const IntervalScores& r = g.per_class[k];
    if (k == 0 && r.intervals_a == 0 && r.intervals_b == 0) continue;
    row(g.classes.Name(static_cast<LabelClass>(k)), r);
  }
  row("all", g.intervals);
  return s;
}

}  // namespace soty::label

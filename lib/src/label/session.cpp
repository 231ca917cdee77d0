#include "soty/label/session.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

#include "soty/core/check.hpp"

namespace soty::label {
namespace {

bool Overlap(const io::LabelInterval& a, const io::LabelInterval& b) {
  return a.start_frame <= b.end_frame && b.start_frame <= a.end_frame;
}

void SortIntervals(std::vector<io::LabelInterval>* v) {
  std::sort(v->begin(), v->end(), [](const io::LabelInterval& a, const io::LabelInterval& b) {
    return a.start_frame < b.start_frame;
  });
}

std::string Span(std::int64_t a, std::int64_t b) {
  return std::to_string(a) + ".." + std::to_string(b);
}

}  // namespace

std::vector<io::LabelInterval> InsertInterval(const std::vector<io::LabelInterval>& intervals,
                                              const io::LabelInterval& added) {
  SOTY_CHECK(added.start_frame <= added.end_frame, "an interval ends before it starts");
  io::LabelInterval merged = added;
  std::vector<io::LabelInterval> out;
  out.reserve(intervals.size() + 2);
  for (const io::LabelInterval& j : intervals) {
    if (!Overlap(j, added)) {
      out.push_back(j);
    } else if (j.cls == added.cls) {
      merged.start_frame = std::min(merged.start_frame, j.start_frame);
      merged.end_frame = std::max(merged.end_frame, j.end_frame);
    } else {
      if (j.start_frame < added.start_frame) {
        io::LabelInterval left = j;
        left.end_frame = added.start_frame - 1;
        out.push_back(left);
      }
      if (j.end_frame > added.end_frame) {
        io::LabelInterval right = j;
        right.start_frame = added.end_frame + 1;
        out.push_back(right);
      }
    }
  }
  out.push_back(merged);
  SortIntervals(&out);
  return out;
}

bool SessionOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (annotator.empty()) return fail("annotator must not be empty");
  if (step_frames < 1) return fail("step_frames must be >= 1");
  if (!(jump_seconds > 0.0 && std::isfinite(jump_seconds))) return fail("jump_seconds must be > 0");
  if (!(min_speed > 0.0 && min_speed <= 1.0)) return fail("min_speed must be in (0, 1]");
  if (!(max_speed >= 1.0 && std::isfinite(max_speed))) return fail("max_speed must be >= 1");
  if (max_undo < 1) return fail("max_undo must be >= 1");
  return true;
}

Session::Session(std::int64_t num_frames, double frame_period, io::LabelSet labels,
                 SessionOptions options)
    : num_frames_(num_frames),
      frame_period_(frame_period),
      labels_(std::move(labels)),
      options_(std::move(options)) {
  SOTY_CHECK(num_frames_ >= 1, "a session needs a log with frames");
  SOTY_CHECK(frame_period_ > 0.0, "frame_period must be positive");
  SOTY_CHECK(options_.IsValid(nullptr), "invalid SessionOptions");
  SortIntervals(&labels_.intervals);
  for (const io::LabelInterval& l : labels_.intervals) {
    SOTY_CHECK(l.start_frame >= 0 && l.start_frame <= l.end_frame && l.end_frame < num_frames_,
               "a label lies outside the log");
  }
}

double Session::Now() const {
  if (options_.clock) return options_.clock();
  using namespace std::chrono;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

int Session::LabelAt(std::int64_t frame) const {
  for (std::size_t i = 0; i < labels_.intervals.size(); ++i) {
    const io::LabelInterval& l = labels_.intervals[i];
    if (l.start_frame <= frame && frame <= l.end_frame) return static_cast<int>(i);
  }
  return -1;
}

void Session::Seek(std::int64_t frame) {
  playhead_ = std::clamp<std::int64_t>(frame, 0, num_frames_ - 1);
  carry_ = 0.0;
}

void Session::Move(std::int64_t delta) { Seek(playhead_ + delta); }

void Session::Advance(double seconds) {
  if (!playing_) return;
  carry_ += seconds * speed_ / frame_period_;
  // The epsilon keeps exact fractions (4 ticks at x1/4) from losing a frame to rounding.
  const double whole = std::floor(carry_ + 1e-9);
  carry_ -= whole;
  const std::int64_t last = num_frames_ - 1;
  const double target = static_cast<double>(playhead_) + whole;
  if (target >= static_cast<double>(last)) {
    playhead_ = last;
    playing_ = false;
    carry_ = 0.0;
    message_ = "end of the log";
  } else {
    playhead_ = static_cast<std::int64_t>(target);
  }
}

Outcome Session::Commit(std::vector<io::LabelInterval> next, std::string message) {
  undo_.push_back(labels_.intervals);
  if (undo_.size() > options_.max_undo) undo_.erase(undo_.begin());
  redo_.clear();
  labels_.intervals = std::move(next);
  saved_ = false;
  message_ = std::move(message);
  return {.labels_changed = true};
}

Outcome Session::ClassKey(LabelClass cls) {
  const std::string name(labels_.classes.Name(cls));
  if (!open_) {
    open_ = OpenInterval{cls, playhead_};
    message_ = "opened " + name + " at " + std::to_string(playhead_);
    return {};
  }
  if (open_->cls != cls) {
    message_ = "open interval is now " + name;
    open_->cls = cls;
    return {};
  }
  io::LabelInterval added;
  added.start_frame = std::min(open_->start, playhead_);
  added.end_frame = std::max(open_->start, playhead_);
  added.cls = cls;
  added.annotator = options_.annotator;
  added.edited_at = Now();
  open_.reset();
  return Commit(InsertInterval(labels_.intervals, added),
                "labelled " + Span(added.start_frame, added.end_frame) + " " + name);
}

Outcome Session::MoveEdge(bool start) {
  const auto& v = labels_.intervals;
  int target = LabelAt(playhead_);
  if (target < 0) {
    // No label here: '[' stretches the next label left, ']' the previous one right.
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (start && v[i].start_frame > playhead_) {
        target = static_cast<int>(i);
        break;
      }
      if (!start && v[i].end_frame < playhead_) target = static_cast<int>(i);
    }
  }
  if (target < 0) {
    message_ = start ? "no label here or to the right" : "no label here or to the left";
    return {};
  }
  io::LabelInterval moved = v[static_cast<std::size_t>(target)];
  if ((start ? moved.start_frame : moved.end_frame) == playhead_) {
    message_ = start ? "the label already starts here" : "the label already ends here";
    return {};
  }
  (start ? moved.start_frame : moved.end_frame) = playhead_;
  moved.annotator = options_.annotator;
  moved.edited_at = Now();
  std::vector<io::LabelInterval> rest = v;
  rest.erase(rest.begin() + target);
  return Commit(InsertInterval(rest, moved), std::string(start ? "start" : "end") + " moved: " +
                                                 Span(moved.start_frame, moved.end_frame) + " " +
                                                 std::string(labels_.classes.Name(moved.cls)));
}

Outcome Session::ApplyGoto(Key key, bool* consumed) {
  *consumed = true;
  std::string& entry = *goto_;
  if (key >= Key::kDigit0 && key <= Key::kDigit9) {
    if (entry.size() < 12) entry.push_back(static_cast<char>('0' + (static_cast<int>(key) -
                                                                    static_cast<int>(Key::kDigit0))));
    return {};
  }
  switch (key) {
    case Key::kBackspace:
      if (!entry.empty()) entry.pop_back();
      return {};
    case Key::kEscape:
      goto_.reset();
      message_ = "go to: cancelled";
      return {};
    case Key::kEnter: {
      if (entry.empty()) {
        message_ = "go to: no frame given";
      } else {
        const long long want = std::stoll(entry);
        Seek(want);
        message_ = want > playhead_ ? "go to: the log ends at frame " + std::to_string(playhead_)
                                    : "";
      }
      goto_.reset();
      return {};
    }
    case Key::kG:
      entry.clear();
      return {};
    default:
      goto_.reset();
      *consumed = false;
      return {};
  }
}

Outcome Session::Apply(Key key) {
  message_.clear();
  if (goto_) {
    bool consumed = false;
    Outcome o = ApplyGoto(key, &consumed);
    if (consumed) return o;
  }
  const auto& v = labels_.intervals;
  switch (key) {
    case Key::kSpace:
      if (!playing_ && playhead_ == num_frames_ - 1) {
        message_ = "at the last frame";
      } else {
        playing_ = !playing_;
        carry_ = 0.0;
      }
      return {};
    case Key::kLeft: Move(-1); return {};
    case Key::kRight: Move(+1); return {};
    case Key::kComma: Move(-options_.step_frames); return {};
    case Key::kPeriod: Move(+options_.step_frames); return {};
    case Key::kPageUp:
    case Key::kPageDown: {
      const auto jump = std::max<std::int64_t>(
          1, std::llround(options_.jump_seconds / frame_period_));
      Move(key == Key::kPageUp ? -jump : jump);
      return {};
    }
    case Key::kHome: Seek(0); return {};
    case Key::kEnd: Seek(num_frames_ - 1); return {};
    case Key::kEqual:
    case Key::kMinus: {
      const double next = key == Key::kEqual ? speed_ * 2.0 : speed_ / 2.0;
      if (next > options_.max_speed * (1 + 1e-9) || next < options_.min_speed * (1 - 1e-9))
        message_ = "speed limit reached";
      else
        speed_ = next;
      return {};
    }
    case Key::kG:
      goto_ = std::string();
      return {};
    case Key::kDigit0: return ClassKey(LabelClass::kNone);
    case Key::kDigit1:
    case Key::kDigit2:
    case Key::kDigit3:
    case Key::kDigit4:
    case Key::kDigit5:
    case Key::kDigit6:
    case Key::kDigit7:
    case Key::kDigit8:
    case Key::kDigit9: {
      // Each known class has its own digit (soty::ClassKeyDigit): 1 sweep_ball, 2 block, ...
      const int digit = static_cast<int>(key) - static_cast<int>(Key::kDigit0);
      if (digit <= kMaxClasses) {
        const std::string_view name = kKnownClassNames[static_cast<std::size_t>(digit - 1)];
        if (const auto cls = labels_.classes.Find(name)) return ClassKey(*cls);
        message_ = std::to_string(digit) + " is " + std::string(name) +
                   ", not one of this file's classes (" + labels_.classes.Joined(", ") + ")";
        return {};
      }
      message_ = "digits other than 0 and the classes' keys need g first (go to a frame)";
      return {};
    }
    case Key::kEnter:
    case Key::kBackspace:
      return {};
    case Key::kEscape:
      if (help_) {
        help_ = false;
      } else if (open_) {
        message_ = "cancelled the open " + std::string(labels_.classes.Name(open_->cls));
        open_.reset();
      }
      return {};
    case Key::kBracketLeft: return MoveEdge(true);
    case Key::kBracketRight: return MoveEdge(false);
    case Key::kDelete: {
      const int at = LabelAt(playhead_);
      if (at < 0) {
        message_ = "no label under the playhead";
        return {};
      }
      std::vector<io::LabelInterval> next = v;
      const io::LabelInterval gone = next[static_cast<std::size_t>(at)];
      next.erase(next.begin() + at);
      return Commit(std::move(next), "deleted " + Span(gone.start_frame, gone.end_frame) + " " +
                                         std::string(labels_.classes.Name(gone.cls)));
    }
    case Key::kN:
      for (const io::LabelInterval& l : v) {
        if (l.start_frame > playhead_) {
          Seek(l.start_frame);
          return {};
        }
      }
      message_ = "no label after the playhead";
      return {};
    case Key::kB:
      for (auto it = v.rbegin(); it != v.rend(); ++it) {
        if (it->start_frame < playhead_) {
          Seek(it->start_frame);
          return {};
        }
      }
      message_ = "no label before the playhead";
      return {};
    case Key::kF:
      // Labels are sorted and disjoint: the candidates are the frames just after each label.
      for (const io::LabelInterval& l : v) {
        const std::int64_t f = l.end_frame + 1;
        if (f > playhead_ && f < num_frames_ && LabelAt(f) < 0) {
          Seek(f);
          return {};
        }
      }
      message_ = "no unlabelled stretch after the playhead";
      return {};
    case Key::kU:
      if (undo_.empty()) {
        message_ = "nothing to undo";
        return {};
      }
      redo_.push_back(labels_.intervals);
      labels_.intervals = std::move(undo_.back());
      undo_.pop_back();
      saved_ = false;
      message_ = "undone";
      return {.labels_changed = true};
    case Key::kY:
      if (redo_.empty()) {
        message_ = "nothing to redo";
        return {};
      }
      undo_.push_back(labels_.intervals);
      labels_.intervals = std::move(redo_.back());
      redo_.pop_back();
      saved_ = false;
      message_ = "redone";
      return {.labels_changed = true};
    case Key::kT: trails_ = !trails_; return {};
    case Key::kV: velocities_ = !velocities_; return {};
    case Key::kH: help_ = !help_; return {};
    case Key::kQ:
      if (open_) {
        message_ = "discarded the open " + std::string(labels_.classes.Name(open_->cls));
        open_.reset();
      }
      playing_ = false;
      return {.quit = true};
  }
  return {};
}

}  // namespace soty::label

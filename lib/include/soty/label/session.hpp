#pragma once
// The state of one labelling session and its pure key handler.
//
// Session does no I/O: Apply() changes the state and says whether the labels changed, and the
// caller (RunLabelTool, or a test) saves them. The window and the scripted --keys mode drive
// the very same Session, so a test of one is a test of the other.
//
// Decisions on edge cases (also in docs/labelling.md):
//  - Intervals are closed: [start, end], both inclusive. Closing before the start swaps them.
//  - A new or moved label wins: labels of another class that it overlaps are trimmed (split in
//    two when it lies inside one; removed when it covers them); labels of its own class that
//    it overlaps are merged into it. So labels never overlap.
//  - A second class key while an interval is open changes the open interval's class; the next
//    press of that key closes it.
//  - '[' and ']' act on the label under the playhead; with none there, '[' takes the next
//    label to the right (so it can be stretched left) and ']' the previous one to the left.
//  - delete removes the label under the playhead; n / b jump to the start of the next /
//    previous label; f jumps to the first unlabelled frame after the playhead that follows a
//    labelled one (the start of the next unlabelled stretch).
//  - esc closes, in this order, the first of: the go-to entry, the help overlay, the open
//    interval.
//  - While the go-to entry is open, digits, backspace, enter and esc edit it; any other key
//    closes it and then does its own job. Enter goes to min(number, last frame).
//  - Undo / redo step through completed label edits only (not playhead moves or toggles);
//    a new edit clears the redo stack. An undo is itself saved like any edit.
//  - q with an open interval discards it (it was never completed).
//  - Playing stops at the last frame; space at the last frame does nothing.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "soty/io/labels.hpp"
#include "soty/label/keys.hpp"

namespace soty::label {

struct SessionOptions {
  std::string annotator = "anonymous";  ///< written into every label this session edits
  int step_frames = 10;                 ///< frames per ',' / '.'
  double jump_seconds = 5.0;            ///< seconds per pageup / pagedown
  double min_speed = 1.0 / 16.0;        ///< slowest playback, times real time
  double max_speed = 16.0;              ///< fastest playback, times real time
  std::size_t max_undo = 1000;          ///< undo steps kept
  /// Seconds since the Unix epoch for edited_at; empty: the system clock.
  std::function<double()> clock;
  bool IsValid(std::string* why) const;
};

/// An interval being drawn: opened at `start`, not yet closed.
struct OpenInterval {
  LabelClass cls = LabelClass::kNone;
  std::int64_t start = 0;  ///< frame
};

/// What one key did.
struct Outcome {
  bool labels_changed = false;  ///< a completed edit: save now
  bool quit = false;            ///< q: save and quit
};

class Session {
 public:
  /// `labels` must belong to a log of num_frames frames (asserted), frame_period in seconds.
  Session(std::int64_t num_frames, double frame_period, io::LabelSet labels,
          SessionOptions options = {});

  Outcome Apply(Key key);
  /// Lets wall time pass while playing: moves the playhead by speed * seconds / frame_period
  /// (fractions carry over). Stops at the last frame.
  void Advance(double seconds);
  /// Call after the labels were saved.
  void MarkSaved() { saved_ = true; }
  /// Moves the playhead (clamped), e.g. to open the tool at a given frame.
  void Seek(std::int64_t frame);

  std::int64_t playhead() const { return playhead_; }
  std::int64_t num_frames() const { return num_frames_; }
  double frame_period() const { return frame_period_; }
  bool playing() const { return playing_; }
  double speed() const { return speed_; }
  const std::optional<OpenInterval>& open_interval() const { return open_; }
  const io::LabelSet& labels() const { return labels_; }
  bool saved() const { return saved_; }
  bool trails() const { return trails_; }
  bool velocities() const { return velocities_; }
  bool help() const { return help_; }
  /// The digits typed after g, while the go-to entry is open.
  const std::optional<std::string>& goto_entry() const { return goto_; }
  /// A short note on what the last key did or why it did nothing ("" when all went well).
  const std::string& message() const { return message_; }
  std::size_t undo_depth() const { return undo_.size(); }
  std::size_t redo_depth() const { return redo_.size(); }
  const SessionOptions& options() const { return options_; }
  /// Index of the label covering `frame`, or -1.
  int LabelAt(std::int64_t frame) const;

 private:
  Outcome ApplyGoto(Key key, bool* consumed);
  Outcome ClassKey(LabelClass cls);
  Outcome MoveEdge(bool start);
  Outcome Commit(std::vector<io::LabelInterval> next, std::string message);
  void Move(std::int64_t delta);
  double Now() const;

  std::int64_t num_frames_;
  double frame_period_;
  io::LabelSet labels_;
  SessionOptions options_;
  std::int64_t playhead_ = 0;
  bool playing_ = false;
  double speed_ = 1.0;
  double carry_ = 0.0;  // fraction of a frame of playback not yet shown
  std::optional<OpenInterval> open_;
  std::optional<std::string> goto_;
  bool saved_ = true;
  bool trails_ = false;
  bool velocities_ = false;
  bool help_ = false;
  std::string message_;
  std::vector<std::vector<io::LabelInterval>> undo_;
  std::vector<std::vector<io::LabelInterval>> redo_;
};

/// Inserts `added` into `intervals` (sorted, disjoint) by the rule above: other classes are
/// trimmed, the same class is merged. Returns the new sorted, disjoint list.
std::vector<io::LabelInterval> InsertInterval(const std::vector<io::LabelInterval>& intervals,
                                              const io::LabelInterval& added);

}  // namespace soty::label

#pragma once
// What soty-label does, as library calls: the replay-and-label session (a window, or a
// scripted key file), pre-labelling with the teacher, CSV export.
//
// Data safety (docs/labelling.md):
//  - the game log is only read (io::ReadGameLog); labels go to io::LabelsPathFor(log);
//  - every completed edit is saved at once with io::WriteLabels (temporary file, fsync,
//    rename; the previous version kept as .bak), so killing the process loses no completed
//    edit; if a save fails the session goes on, shows UNSAVED and retries at the next edit
//    and at q (and q refuses to lose them: it throws after a last failed try);
//  - a labels file made for another log (UUID or frame count) is refused with a DataError;
//  - one process at a time edits a labels file: an advisory lock (flock on PATH.lock, freed
//    by the kernel even after kill -9) refuses a second one.
#include <cstdint>
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include "soty/io/labels.hpp"
#include "soty/rules/teacher.hpp"
#include "soty/label/window.hpp"

namespace soty::label {

struct LabelToolOptions {
  std::string log_path;              ///< GAME.h5
  /// Labels file to load and save; "" = io::LabelsPathFor(log_path), beside the log.
  std::string labels_path;
  /// Show the log but save nothing (no lock either). RunLabelTool sets it itself, with a
  /// warning, when the default labels folder is not writable.
  bool view_only = false;
  std::string annotator = "anonymous";  ///< written into every label edited in this session
  /// The labels file's class set: a new file gets it (unset: the paper's sweep_ball, block);
  /// an existing file must already have it (DataError otherwise).
  std::optional<ClassSet> classes;
  /// Key file, one key name a line (KeyFromName; also "wait": one display tick, no key; "#..."
  /// lines of more than one character are comments). Empty: the interactive window, which
  /// needs $DISPLAY.
  std::string keys_path;
  std::string render_dir;            ///< write every displayed frame as PNG here; "" = none
  double key_delay = 0.0;            ///< seconds of wall time to wait after each scripted key
  std::int64_t start_frame = 0;      ///< frame the playhead starts at (clamped to the log)
  double fps = 60.0;                 ///< display ticks per second; each scripted line is one
  /// Scripted mode: one line per displayed frame (tick, key, StatusText and toggles).
  std::ostream* trace = nullptr;
  WindowOptions window;
  bool IsValid(std::string* why) const;
};

struct LabelToolResult {
  std::string labels_path;
  io::LabelSet labels;         ///< as saved at the end
  std::int64_t keys = 0;       ///< keys applied
  std::int64_t frames_shown = 0;  ///< displayed frames (window refreshes or scripted ticks)
  int saves = 0;               ///< successful saves
  double mean_draw_ms = 0.0;   ///< mean time to draw one window image, milliseconds
};

/// Runs one session until q, the window is closed, or the key file ends. Throws UsageError
/// (bad options, no display without a key file, an unknown key name: the file and line) or
/// DataError (unreadable log, labels for another log, a labels file in use, a failed save).
LabelToolResult RunLabelTool(const LabelToolOptions& options);

/// Loads the labels of a log for editing: the file at `labels_path` (default
/// LabelsPathFor(log_path)) checked against the log (UUID and frame count) and, when given,
/// against `classes` (DataError naming /@classes and both sets); or a new empty set of
/// `classes` (default the paper's) when there is none.
io::LabelSet LoadLabelsFor(const std::string& log_path, const io::GameLog& log,
                           const std::string& labels_path = "",
                           const std::optional<ClassSet>& classes = std::nullopt);

struct AutoLabelOptions {
  std::vector<std::string> log_paths;  ///< GAME.h5 files
  int home_team = 0;                   ///< the team whose robot is R (0 or 1; all three a side)
  bool force = false;                  ///< replace labels a person made
  rules::TeacherOptions teacher;              ///< annotator "teacher" by default
  bool IsValid(std::string* why) const;
};

struct AutoLabelResult {
  std::string log_path;
  int home_robot = 0;       ///< robot index k of the labelled R in the log
  std::string labels_path;  ///< rules::RobotLabelsPath: GAME.labels.h5, GAME.robotK.labels.h5
  std::int64_t num_frames = 0;
  /// Count per class of the teacher's (the paper's) set: none, sweep_ball, block.
  std::int64_t intervals[3] = {0, 0, 0};
  std::int64_t frames[3] = {0, 0, 0};     ///< labelled frames per class
};

/// Pre-labels every log with the teacher and saves the labels beside it: one result and one
/// labels file (rules::RobotLabelsPath) per robot of the home team, in index order. One on
/// one R's O is the opponent (rules::TeachLabels); three a side each robot's O is the
/// opponent nearest to the ball, frame by frame (rules::TeachRobotLabels, the teams' rule).
/// Refuses (DataError, before writing that labels file) to replace a labels file that holds
/// any interval by another annotator than the teacher's, or that cannot be read, unless
/// `force`.
std::vector<AutoLabelResult> AutoLabel(const AutoLabelOptions& options);

struct ExportOptions {
  std::string log_path;   ///< GAME.h5 (its labels file is read)
  std::string csv_path;   ///< output
  bool per_frame = false;  ///< one row per frame instead of one per interval
  bool overwrite = false;  ///< replace an existing csv_path (never the log or its labels)
  bool IsValid(std::string* why) const;
};

/// Writes the labels of a log as CSV. Intervals: header
/// class,start_frame,end_frame,start_time,end_time,annotator,edited_at (times in seconds of
/// game time, edited_at in seconds since the Unix epoch). Per frame: frame,time,class,labelled
/// (class "none" and labelled 0 where no interval covers the frame). Returns the rows
/// written. Checks csv_path first (io::CheckOutputFile: never the log or its labels, an
/// existing file only with `overwrite`); writes it atomically. Throws UsageError for a refused
/// csv_path, DataError (no labels file, labels for another log, write failure).
std::int64_t ExportLabelsCsv(const ExportOptions& options);

}  // namespace soty::label

#pragma once
// Interval labels (GAME.labels.h5), see docs/formats.md. Only soty-label writes them.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "soty/features/labels.hpp"

namespace soty::io {

inline constexpr const char* kLabelsFormat = "soty.labels";
inline constexpr int kLabelsVersion = 1;

struct LabelInterval {
  std::int64_t start_frame = 0;  ///< first frame, inclusive
  std::int64_t end_frame = 0;    ///< last frame, inclusive; >= start_frame
  LabelClass cls = LabelClass::kNone;
  std::string annotator;         ///< e.g. a person's name, or "teacher"
  double edited_at = 0.0;        ///< seconds since the Unix epoch (UTC) of the last edit
  bool operator==(const LabelInterval&) const = default;
};

struct LabelSet {
  std::string uuid;      ///< this labels file's own UUID
  std::string log_uuid;  ///< UUID of the game log these labels belong to
  std::int64_t log_num_frames = 0;  ///< frames in that log; every interval lies inside it
  std::vector<LabelInterval> intervals;  ///< sorted by start_frame; may not overlap
  /// The classes the intervals' values name (the file's /@classes; the paper's when absent,
  /// and then not written, so a file of the paper's set keeps the bytes it always had).
  ClassSet classes;
  bool operator==(const LabelSet&) const = default;
};

/// GAME.h5 -> GAME.labels.h5 (same folder).
std::string LabelsPathFor(const std::string& log_path);

/// Atomic save: writes PATH.tmp, fsyncs it, keeps the old file as PATH.bak, renames over PATH,
/// fsyncs the folder. Throws DataError; on failure PATH is untouched.
void WriteLabels(const std::string& path, const LabelSet& labels);
/// Reads and validates. If expected_log_uuid is non-empty and differs, throws DataError
/// ("labels were made for log X, not Y").
LabelSet ReadLabels(const std::string& path, const std::string& expected_log_uuid = "");
/// ReadLabels of the bytes of a whole labels file held in memory; `name` names it in messages.
LabelSet ReadLabelsImage(std::span<const std::uint8_t> image, const std::string& name,
                         const std::string& expected_log_uuid = "");

/// Per-frame class: shape = [num_frames], kNone where no interval covers a frame; second output
/// `labelled` marks frames covered by any interval (including explicit none).
void LabelsPerFrame(const LabelSet& labels, std::int64_t num_frames,
                    std::vector<LabelClass>* cls, std::vector<bool>* labelled);

}  // namespace soty::io

#pragma once
// A video file or a live camera, frame by frame through the Detector: the one reader behind
// `soty-record video` (frames to a game log) and `soty-play host --camera / --video` (frames
// to R's commands). It opens the input, checks it against the calibration, times every frame
// (the video's own timestamps; a camera's: the clock at the grab) and warns of frames where
// nothing is found.
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>

#include "soty/vision/calibration.hpp"
#include "soty/vision/detector.hpp"

namespace soty::vision {

/// What to read.
struct SourceOptions {
  std::string video;        ///< a video file, or "" to use `camera`
  int camera = -1;          ///< camera index (cv::VideoCapture), used when video is ""
  std::string calibration;  ///< CAL.yaml
  DetectorOptions detector;
  /// Flag names for messages: a library caller's field names, an app's flags.
  std::string video_flag = "VIDEO", camera_flag = "`camera`", calibration_flag = "`calibration`";
  bool IsValid(std::string* why) const;
};

class ObservationSource {
 public:
  /// Reads the calibration and opens the input. Throws UsageError for bad options, DataError
  /// naming the file and the field for a video or camera that cannot be opened, a calibration
  /// that cannot be read or is for another resolution (field `camera.image_width`).
  explicit ObservationSource(const SourceOptions& options);
  ~ObservationSource();
  ObservationSource(const ObservationSource&) = delete;
  ObservationSource& operator=(const ObservationSource&) = delete;

  /// Grabs, times and detects the next frame into *out. False at the end of the video (or
  /// when a camera gives no more frames). Throws DataError for a frame that cannot be decoded.
  /// A frame where nothing is found is a warning through soty/core/log.hpp (the first ten,
  /// then a count at the end).
  bool Next(FrameObservation* out);

  const Calibration& calibration() const;
  /// The input's name for messages: the video's path or "camera N".
  const std::string& name() const;
  bool live() const;               ///< a camera (times from the clock), not a file
  double frame_period() const;     ///< seconds, from the input's frame rate (30 fps if unknown)
  std::int64_t total_frames() const;  ///< frames the file says it holds; 0 = unknown (camera)
  std::int64_t frames() const;        ///< frames read so far
  std::int64_t empty_frames() const;  ///< of those, frames where nothing was found
  double cpu_seconds() const;         ///< detection so far, CPU time of this thread
  /// The steady clock right after the last frame was grabbed (before detection).
  std::chrono::steady_clock::time_point grabbed() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace soty::vision

#pragma once
// A video (or a camera) to a game log, and a measured log against its truth.
#include <cstdint>
#include <string>
#include <vector>

#include "soty/io/gamelog.hpp"
#include "soty/vision/detector.hpp"
#include "soty/vision/source.hpp"

namespace soty::vision {

struct VideoRecordOptions {
  std::string video;            ///< a video file, or "" to use `camera`
  int camera = -1;              ///< camera index (cv::VideoCapture), used when video is ""
  std::string calibration;      ///< CAL.yaml
  std::string out;              ///< GAME.h5
  bool overwrite = false;       ///< replace an existing GAME.h5
  std::int64_t max_frames = 0;  ///< stop after this many frames; 0 = to the end of the video
  DetectorOptions detector;
  SourceOptions Source() const;  ///< what to read: video, camera, calibration, detector
  bool IsValid(std::string* why) const;
};

struct VideoRecordSummary {
  std::int64_t frames = 0;                 ///< frames read and written
  std::int64_t empty_frames = 0;           ///< frames where nothing was found
  std::int64_t ball_missed = 0;            ///< frames without the ball
  std::vector<std::int64_t> robot_missed;  ///< shape = [K], frames without robot k
  double cpu_seconds_per_frame = 0.0;      ///< detection only, CPU time of this thread
  std::string uuid;                        ///< the log's
};

/// Reads every frame, detects, writes a game log with source `video`, times from the video's
/// own timestamps (a camera's: the clock at each grab), objects not found marked not observed.
/// Throws DataError naming the file and field (unopenable video, calibration for another
/// resolution, ...), UsageError for bad options. A frame where nothing is found is a warning.
VideoRecordSummary RecordVideo(const VideoRecordOptions& options);

/// A measured log against the truth of the same frames (index i to index i).
struct AccuracyReport {
  std::int64_t frames = 0;
  std::vector<double> position_errors;  ///< metres, every observed object in every frame
  std::vector<double> heading_errors;   ///< radians, absolute, every observed robot
  std::int64_t visible = 0;             ///< object-frames visible in the truth
  std::int64_t found = 0;               ///< of those, observed in the measured log
  std::int64_t false_found = 0;         ///< observed in the measured log but not visible
  std::int64_t swaps = 0;               ///< robot observations nearer another robot's truth
  double position_median = 0.0, position_p99 = 0.0;  ///< metres
  double heading_median = 0.0, heading_p99 = 0.0;    ///< radians
  /// The same split by kind: the robots' position errors and the ball's (metres), and the
  /// object-frames each kind is visible and found in.
  std::vector<double> robot_errors, ball_errors;  ///< metres
  std::int64_t robots_visible = 0, robots_found = 0, ball_visible = 0, ball_found = 0;
  double robot_median = 0.0, robot_p99 = 0.0;  ///< metres
  double ball_median = 0.0, ball_p99 = 0.0;    ///< metres
  double found_ratio() const {
    return visible ? static_cast<double>(found) / static_cast<double>(visible) : 1.0;
  }
  double robots_found_ratio() const {
    return robots_visible ? static_cast<double>(robots_found) / static_cast<double>(robots_visible)
                          : 1.0;
  }
  double ball_found_ratio() const {
    return ball_visible ? static_cast<double>(ball_found) / static_cast<double>(ball_visible) : 1.0;
  }
};

/// Compares frame by frame (the shorter length). Robots are matched by (team, id).
AccuracyReport CompareToTruth(const io::GameLog& truth, const io::GameLog& measured);

}  // namespace soty::vision

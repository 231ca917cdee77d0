#pragma once
// Synthetic overhead video of a logged game, with known truth: the camera's height, tilt and
// lens, the resolution, uneven lighting and vignetting, flicker, sensor noise, motion blur and
// video compression are each set by an option, so the detector's accuracy is measured against
// the log it was rendered from (docs/vision.md).
#include <cstdint>
#include <string>

#include "soty/io/gamelog.hpp"
#include "soty/vision/calibration.hpp"

namespace soty::vision {

struct RenderOptions {
  int width = 640;                 ///< pixels
  int height = 480;                ///< pixels
  double camera_height = 2.0;      ///< metres above the carpet
  double tilt_deg = 0.0;           ///< degrees from straight down, the camera moved towards -y
  double focal = 0.0;              ///< pixels; 0 = the largest that shows the whole field
  double margin = 0.04;            ///< dimensionless: border left around the field when fitting
  double k1 = 0.0, k2 = 0.0;       ///< radial lens distortion (OpenCV's k1, k2), dimensionless
  double vignetting = 0.0;         ///< dimensionless: light lost in the image corners, [0, 0.9]
  double gradient = 0.0;           ///< dimensionless: light falls by this much from left to right
  double flicker = 0.0;            ///< dimensionless: amplitude of the light's flicker, [0, 0.5]
  double flicker_hz = 7.0;         ///< hertz, the flicker's apparent frequency in the video
  double noise = 0.0;              ///< grey levels, standard deviation of the sensor noise
  double exposure = 0.0;           ///< seconds the shutter is open (motion blur); 0 = none
  int blur_samples = 5;            ///< sub-frames averaged over the exposure, >= 1
  std::string codec = "mjpg";      ///< mjpg (lossy, .avi) or ffv1 (lossless, .avi or .mkv)
  int quality = 90;                ///< JPEG quality for mjpg, [1, 100]
  std::uint64_t seed = 1;          ///< seed of the noise and the flicker's phase
  double start = 0.0;              ///< seconds into the log where the video starts
  double duration = 0.0;           ///< seconds of video; 0 = to the end of the log
  bool overwrite = false;          ///< replace existing output files
  bool IsValid(std::string* why) const;
};

struct RenderSummary {
  std::int64_t frames = 0;          ///< frames written
  std::int64_t first_log_frame = 0; ///< log frame shown in video frame 0
  double seconds = 0.0;             ///< wall time
  Calibration calibration;          ///< the exact camera model and classes used
};

/// The camera and classes RenderOptions describe for a field (used by RenderVideo).
Calibration RenderCalibration(const io::GameLogHeader& header, const RenderOptions& options);

/// Renders frames [start, start + duration) of `log` to `video_path`. If `truth_path` is not
/// empty, writes there the game log of exactly the rendered frames (time from 0 at the first,
/// the observed flags saying which objects the camera can see: the ball is hidden when less
/// than 60% of it shows past the robots). If `calibration_path` is not empty, writes the exact
/// calibration there. Throws UsageError for bad options, DataError for files.
RenderSummary RenderVideo(const io::GameLog& log, const std::string& video_path,
                          const RenderOptions& options, const std::string& truth_path = "",
                          const std::string& calibration_path = "");

}  // namespace soty::vision

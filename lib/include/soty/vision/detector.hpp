#pragma once
// Frames to poses, on one core: pixel classes by a lookup table, run-length connected
// components, per-object area and shape filters, patches to robot poses (with the parallax of
// the robot's top and of the ball's centre corrected), and a tracker that gates detections by
// its prediction and keeps ids. See docs/vision.md.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "soty/geometry/vec2.hpp"
#include "soty/vision/calibration.hpp"

namespace cv {
class Mat;
}

namespace soty::vision {

/// RGB with 6 bits per channel -> class index (0 = none, c + 1 = calibration class c).
class ColourLut {
 public:
  static constexpr int kBits = 6;
  explicit ColourLut(const std::vector<ColourClass>& classes);
  /// The class of a BGR pixel (OpenCV's channel order), 0 = none.
  std::uint8_t Classify(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
    return table_[(static_cast<unsigned>(r >> (8 - kBits)) << (2 * kBits)) |
                  (static_cast<unsigned>(g >> (8 - kBits)) << kBits) |
                  static_cast<unsigned>(b >> (8 - kBits))];
  }
  /// The rule the table holds, for one colour (R, G, B in [0, 255]): 0 or class + 1.
  static std::uint8_t ClassOf(const std::vector<ColourClass>& classes, double r, double g,
                              double b);

 private:
  std::vector<std::uint8_t> table_;  // shape = [64 * 64 * 64]
};

/// One connected component of one class (4-connected).
struct Blob {
  int colour = 0;                      ///< class index into Calibration::classes
  int area = 0;                        ///< pixels
  Vec2 centroid;                       ///< pixels
  double elongation = 1.0;             ///< sqrt of the ratio of the covariance's eigenvalues, >= 1
  int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  ///< bounding box, pixels, inclusive
};

/// Finds the blobs of every class in a BGR frame (8-bit, 3 channels) with at least
/// `min_area` pixels. Reuses its buffers from frame to frame.
class BlobFinder {
 public:
  explicit BlobFinder(const std::vector<ColourClass>& classes);
  ~BlobFinder();
  BlobFinder(const BlobFinder&) = delete;
  BlobFinder& operator=(const BlobFinder&) = delete;
  /// `frame`: 8UC3 BGR. Blobs in scan order of their first run.
  const std::vector<Blob>& Find(const cv::Mat& frame, int min_area);
  const ColourLut& lut() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// A blob's centroid to a fraction of a pixel: every pixel of its box (grown by 2) that is of
/// its class or of none weighs by its saturation (max - min channel) against the blob's mean,
/// so the pixels the patch's edge covers in part count in part (mixing a colour with a grey
/// background scales its saturation by the covered fraction).
/// `*weight` (if not null) gets the summed weights: the blob's area counting partial pixels.
Vec2 RefineCentroid(const cv::Mat& frame, const Blob& blob, const ColourLut& lut,
                    double* weight = nullptr);

/// Where a disc's centre is when only part of it shows because a straight edge hides the
/// rest: `visible_centroid` and `visible_fraction` (of the disc's area, in (0, 1]) of what
/// shows, `radius` (metres), `towards_edge` the unit direction from the disc to the hiding
/// edge. (A circular segment's centroid, the chord found from the area by bisection.)
Vec2 OccludedDiscCentre(Vec2 visible_centroid, double visible_fraction, double radius,
                        Vec2 towards_edge);

/// What one frame gave.
struct FrameObservation {
  double time = 0.0;  ///< seconds
  Vec2 ball;          ///< metres (placeholder when !ball_observed)
  bool ball_observed = false;
  std::vector<Pose> robots;                   ///< shape = [K], Calibration robot order
  std::vector<std::uint8_t> robots_observed;  ///< shape = [K], 1 = found
  int blobs = 0;                              ///< blobs that passed the pixel-area floor
  /// Objects not found although candidates of theirs were in the frame: the tracker's gate
  /// rejected all of them (more than one, each too far from the object's track).
  int gated = 0;
  /// Objects found outside the gate and their track started again there: the only candidate
  /// of its kind in the frame (a placement by the referee moves objects further than the
  /// gate allows).
  int reseeded = 0;
};

struct DetectorOptions {
  int min_blob_pixels = 6;       ///< pixels; smaller blobs are noise
  double min_area_ratio = 0.35;  ///< dimensionless: blob area / expected area, lower bound
  double max_area_ratio = 2.5;   ///< dimensionless, upper bound
  double max_elongation = 3.0;   ///< dimensionless, patches and ball
  double pair_tolerance = 0.35;  ///< dimensionless: |separation - expected| / expected
  double gate_radius = 0.10;     ///< metres around the prediction, plus max_speed * gap
  double ball_max_speed = 4.0;   ///< metres per second, widens the ball's gate while unseen
  double robot_max_speed = 2.0;  ///< metres per second, the same for robots
  double lost_after = 0.5;       ///< seconds unseen after which an object may reappear anywhere
  // (An object whose only candidate in the frame lies outside the gate is taken at once and
  // its track restarted there: FrameObservation::reseeded.)
  /// A ball showing less than this share of its area next to a robot is taken as partly
  /// hidden by it, and its centre corrected (OccludedDiscCentre); dimensionless.
  double occluded_below = 0.93;
  bool IsValid(std::string* why) const;
};

/// Turns frames into observations; keeps one track per object. Frames must come in time order.
class Detector {
 public:
  /// Throws DataError if the calibration is not valid (file named `calibration_file`).
  Detector(const Calibration& calibration, const DetectorOptions& options = {},
           const std::string& calibration_file = "");
  ~Detector();
  Detector(const Detector&) = delete;
  Detector& operator=(const Detector&) = delete;
  /// One BGR frame (8UC3, the calibration's size, asserted) taken at `time` seconds.
  FrameObservation Process(const cv::Mat& frame, double time);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace soty::vision

#pragma once
// The calibration window (OpenCV highgui): a person clicks the field marks it asks for and a
// patch of each colour class; the camera model comes from the marks by cv::calibrateCamera
// (one planar view: the pose, the focal length unless given, k1 if asked), the classes from
// the clicked colours. Scriptable: a clicks file replays the same events (docs/vision.md).
#include <memory>
#include <string>
#include <vector>

#include "soty/geometry/vec2.hpp"
#include "soty/vision/calibration.hpp"

namespace cv {
class Mat;
}

namespace soty::vision {

struct CalibrateOptions {
  std::string video;       ///< video file, or "" for `camera`
  int camera = -1;         ///< camera index when video is ""
  std::string out;         ///< CAL.yaml
  int frame = 0;           ///< frame of the video shown (>= 0)
  std::string clicks;      ///< replay file, "" = interactive
  std::string screenshot;  ///< PNG of the final window image, "" = none
  std::string field_name = "mirosot96";  ///< field preset
  int robots = 1;          ///< robots per team (ids 0 .. robots - 1), [1, 3]
  double focal = 0.0;      ///< pixels: fixed focal length; 0 = estimate it starting from the width
  bool distortion = false; ///< estimate radial distortion k1 too
  bool overwrite = false;  ///< replace an existing CAL.yaml
  bool IsValid(std::string* why) const;
};

/// A field mark to click: its name and where it is (field metres, on the carpet).
struct FieldMark {
  std::string name;
  Vec2 at;
};

/// The marks the window asks for, in order: the four goal posts, the centre, both ends of the
/// centre line, the four points where the corner blocks meet the side walls.
std::vector<FieldMark> CalibrationMarks(const FieldGeometry& field);

/// The colour classes the window asks for, in order, for `robots` robots per team.
std::vector<std::string> SampledClasses(const PatchLayout& layout, int robots);

/// One step of the clicking, kept so that a person and a script drive the same code.
class CalibrationSession {
 public:
  CalibrationSession(const FieldGeometry& field, const PatchLayout& layout, int robots,
                     const cv::Mat& image);
  ~CalibrationSession();
  /// A click at `pixel`: the next mark, or a colour sample (the mean of a 5x5 patch).
  void Click(Vec2 pixel);
  void Skip();  ///< leaves out the current mark (not a colour)
  void Undo();
  bool Done() const;
  /// What to click next, for the prompt.
  std::string Prompt() const;
  /// The frame with the clicks, the prompt and (when done) the fitted field drawn on it.
  void Draw(cv::Mat* out) const;
  /// Fits the camera and returns the calibration (Done() must hold). Throws UsageError if
  /// fewer than 6 marks were clicked or the fit fails. `*rms` gets the reprojection error.
  Calibration Solve(const CalibrateOptions& options, double* rms);
  int marks_clicked() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct CalibrateSummary {
  int marks = 0;                    ///< marks clicked
  double reprojection_error = 0.0;  ///< pixels, RMS
  int classes = 0;                  ///< colour classes sampled
};

/// Opens the source, shows the window, takes the clicks (from the person or the file), writes
/// the calibration. Throws DataError (unopenable video, bad clicks file), UsageError.
CalibrateSummary RunCalibration(const CalibrateOptions& options);

}  // namespace soty::vision

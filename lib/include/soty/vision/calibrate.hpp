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
  std::string video;                     ///< video file, or "" for `camera`
  int camera = -1;                       ///< camera index when video is ""
  std::string out;                       ///< CAL.yaml
  int frame = 0;                         ///< frame of the video shown (>= 0)
  std::string clicks;                    ///< replay file, "" = interactive
  std::string screenshot;                ///< PNG of the final window image, "" = none
  std::string field_name = "mirosot96";  ///< field preset
  int robots = 1;                        ///< robots per team (ids 0 .. robots - 1), [1, 3]
  double focal = 0.0;  ///< pixels: the focal length, held fixed; 0 = estimate it (from the width)
  bool distortion = false;  ///< estimate radial distortion k1 too
  bool overwrite = false;   ///< replace an existing CAL.yaml
  /// YAML file whose `layout` map (CAL.yaml's keys) gives the robots' patch layout; a CAL.yaml
  /// will do. "" = the default layout (PatchLayout{}).
  std::string layout;
  bool refine = true;  ///< refine the clicked marks on the image's edges before the fit
  /// pixels, RMS: a fit whose reprojection error exceeds this is refused (wrong --field, or
  /// clicks on the wrong marks)
  double max_reprojection_error = 3.0;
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

/// A clicked mark moved onto the image's own edges: the marks are corners of the carpet's
/// outline (where it meets the white walls) and the ends of the white centre line. Along each
/// field line through the mark, `rough` (a camera fitted to the clicks) says where to look;
/// the edge (the carpet's, at half its contrast) or the line's centre is found to a fraction
/// of a pixel at points 1.5 to 12 cm from the mark within `search` pixels of where `rough`
/// puts it, a straight line fitted to them, and the lines intersected (the centre spot, on
/// one line only, is moved onto it). Returns false (and leaves *refined alone) when an edge
/// is not found clearly enough. `mark` indexes CalibrationMarks(field).
bool RefineMark(const cv::Mat& image, const CameraModel& rough, const FieldGeometry& field,
                int mark, double search, Vec2* refined);

/// The positional uncertainty a fit's reprojection residuals imply: the camera's parameters'
/// covariance (residual variance times (J^T J)^-1) carried to positions on the plane at
/// `height` metres, over a grid of the field. Metres, the RMS of the 2-D error.
struct PositionUncertainty {
  double median = 0.0;  ///< metres, over the grid
  double max = 0.0;     ///< metres
};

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
  /// Fits the camera and returns the calibration (Done() must hold): a first fit to the clicks,
  /// then (options.refine) every mark refined on the image (RefineMark) and the fit again.
  /// Throws UsageError if fewer than 6 marks were clicked or the fit fails; DataError (the
  /// clicks file, or the video) if its reprojection error exceeds
  /// options.max_reprojection_error, naming it and the other field presets.
  /// `*rms` gets the final fit's reprojection error.
  Calibration Solve(const CalibrateOptions& options, double* rms);
  int marks_clicked() const;
  int marks_refined() const;                 ///< of those, refined by the last Solve
  double clicks_reprojection_error() const;  ///< pixels, RMS, the fit to the raw clicks
  /// The last Solve's positional uncertainty at the robots' top (layout.robot_height).
  PositionUncertainty uncertainty() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct CalibrateSummary {
  int marks = 0;                    ///< marks clicked
  int refined = 0;                  ///< of those, refined on the image
  double reprojection_error = 0.0;  ///< pixels, RMS, the final fit
  double clicks_error = 0.0;        ///< pixels, RMS, the fit to the clicks as clicked
  PositionUncertainty uncertainty;  ///< what the fit's residuals leave uncertain, metres
  int classes = 0;                  ///< colour classes sampled
};

/// Opens the source, shows the window, takes the clicks (from the person or the file), writes
/// the calibration. Throws DataError (unopenable video, bad clicks file), UsageError.
CalibrateSummary RunCalibration(const CalibrateOptions& options);

}  // namespace soty::vision

#pragma once
// Drawing a game frame with OpenCV: shared by soty-label (replay) and soty-play (--view,
// --render).
//
// The picture is to scale: the playing area, the walls (ViewOptions cannot change their
// thickness: FieldGeometry::wall_thickness), the 45-degree corner blocks, the goal boxes with
// their depth, the halfway line, centre circle and spot, the ball (its real diameter) and each
// robot as a rotated square of its real size in its team colour, with a white heading bar
// from its centre to its front edge and its id in black. The goal box of each team is tinted
// with that team's colour. The same inputs always give the same pixels.
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "soty/io/gamelog.hpp"

namespace soty::view {

struct ViewOptions {
  double pixels_per_metre = 700.0;  ///< px/m; the mirosot96 field is then ~1050 px wide
  bool trails = false;              ///< draw the last trail_seconds of ball and robot tracks
  double trail_seconds = 2.0;       ///< seconds
  bool velocities = false;          ///< draw velocity arrows
  double velocity_arrow_seconds = 0.5;  ///< arrow length = velocity * this, seconds
  double velocity_window = 0.1;     ///< seconds over which a drawn velocity is estimated
  double margin = 0.03;             ///< metres of background around the outer walls
  double robot_size = 0.075;        ///< metres, side of the square robot
  double ball_radius = 0.02135;     ///< metres
  bool ids = true;                  ///< write each robot's id on it
  /// Checks every value (positive scale and sizes, non-negative durations); fills *why.
  bool IsValid(std::string* why) const;
};

/// Maps field coordinates (metres, y up) to image pixels (y down).
struct FieldTransform {
  double pixels_per_metre = 700.0;  ///< px/m
  cv::Point2d origin_px;             ///< pixel of the field centre
  cv::Point2d ToPixel(Vec2 p) const {
    return {origin_px.x + p.x * pixels_per_metre, origin_px.y - p.y * pixels_per_metre};
  }
  /// Inverse of ToPixel: pixel -> metres.
  Vec2 ToField(cv::Point2d px) const {
    return {(px.x - origin_px.x) / pixels_per_metre, (origin_px.y - px.y) / pixels_per_metre};
  }
};

/// The transform RenderFrame uses for this field and options (so tests can find pixels).
FieldTransform TransformFor(const FieldGeometry& field, const ViewOptions& options);
/// Size of the image RenderFrame makes for this field and options (pixels).
cv::Size ImageSizeFor(const FieldGeometry& field, const ViewOptions& options);

/// Colours (BGR) used by the drawing, so that legends and tests agree with it.
/// Team colour of the robots in frames (MiroSot patches): team 0 yellow, team 1 blue, others
/// grey. (Figures use their own palette, view/figures.hpp, made for a white page.)
cv::Scalar RobotColour(int team);
inline const cv::Scalar kBallColour{0, 128, 255};      ///< orange golf ball
inline const cv::Scalar kFieldColour{38, 92, 38};      ///< playing surface
inline const cv::Scalar kWallColour{150, 150, 150};    ///< walls and corner blocks
inline const cv::Scalar kBackgroundColour{30, 30, 30};  ///< outside the walls
inline const cv::Scalar kLineColour{235, 235, 235};    ///< field lines
inline const cv::Scalar kHeadingColour{255, 255, 255};  ///< robot heading bar

/// Draws field, goals, walls, ball, robots (heading, id, team colour) of `frame` of `log`
/// into a new BGR image sized for the field. Trails and velocity arrows per options.
/// Asserts 0 <= frame < log.num_frames(); throws UsageError on invalid options.
/// Writes `image` as PNG at `path` through io::WriteFileAtomically (zlib level
/// `compression`, 0-9; `sync` as AtomicWriteOptions::sync). Throws DataError naming the path.
void WritePng(const std::string& path, const cv::Mat& image, int compression = 3,
              bool sync = true);

cv::Mat RenderFrame(const io::GameLog& log, std::int64_t frame, const ViewOptions& options);

/// The same drawing into `image` (CV_8UC3 of ImageSizeFor(...); reallocated if it is not),
/// so that a caller can draw into part of a larger picture (a view of it) without copying.
void DrawFrame(const io::GameLog& log, std::int64_t frame, const ViewOptions& options,
               cv::Mat* image);

/// Velocity of robot k (or of the ball when k < 0) at `frame`, estimated from positions over
/// options.velocity_window as drawn by the arrows (m/s).
Vec2 DrawnVelocity(const io::GameLog& log, std::int64_t frame, int k, double window);

}  // namespace soty::view

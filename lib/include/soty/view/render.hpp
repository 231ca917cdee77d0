#pragma once
// Drawing a game frame with OpenCV: shared by soty-label (replay) and soty-play (--view,
// --render). OWNER: view module.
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
};

/// Maps field coordinates (metres, y up) to image pixels (y down).
struct FieldTransform {
  double pixels_per_metre = 700.0;  ///< px/m
  cv::Point2d origin_px;             ///< pixel of the field centre
  cv::Point2d ToPixel(Vec2 p) const {
    return {origin_px.x + p.x * pixels_per_metre, origin_px.y - p.y * pixels_per_metre};
  }
};

/// The transform RenderFrame uses for this field and options (so tests can find pixels).
FieldTransform TransformFor(const FieldGeometry& field, const ViewOptions& options);

/// Draws field, goals, walls, ball, robots (heading, id, team colour) of `frame` of `log`
/// into a new BGR image sized for the field. Trails and velocity arrows per options.
cv::Mat RenderFrame(const io::GameLog& log, std::int64_t frame, const ViewOptions& options);

}  // namespace soty::view

#pragma once
// Where Fig. 23 puts things (private to view; its tests find pixels by it).
#include <opencv2/core.hpp>

#include "soty/io/gamelog.hpp"
#include "soty/view/figures.hpp"

namespace soty::view {

/// Fig. 23's axes: time and action to pixels.
struct ActionPlotLayout {
  double t0 = 0.0;           ///< seconds at the left end of the time axis
  double t1 = 1.0;           ///< seconds at the right end
  int left = 0, right = 0;   ///< px, x of the time axis ends
  int panel_top0 = 0;        ///< px, top of the first panel's plotting area
  int panel_pitch = 0;       ///< px between the tops of consecutive panels
  int plot_height = 0;       ///< px, height of each plotting area
  cv::Point2d ToPixel(int panel, double time, int action_id) const;
};
ActionPlotLayout ActionLayout(const io::GameLog& log, const FigureOptions& options);

/// The field of Fig. 22 (and of the team figures) on a white page: playing area, goal lines,
/// centre line and circle, outline.
void DrawFigureField(cv::Mat& img, const FieldGeometry& field, const FieldTransform& tf);

}  // namespace soty::view

#pragma once
// The picture of the soty-label window: the field (view::DrawFrame) with, under it, two
// timeline strips (the whole log, and ten seconds around the playhead) showing the labels as
// coloured bars, the interval being drawn, the log's events and the playhead, then a status
// line; the help overlay on top when it is on.
#include <string>

#include <opencv2/core.hpp>

#include "soty/features/labels.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/label/session.hpp"
#include "soty/view/render.hpp"

namespace soty::label {

struct WindowOptions {
  view::ViewOptions view;            ///< field drawing; trails / velocities follow the session
  int strip_height = 26;             ///< pixels, each timeline strip
  double detail_seconds = 10.0;      ///< seconds shown by the detail strip
  std::string title;                 ///< shown in the status line, e.g. the log's file name
  bool IsValid(std::string* why) const;
};

/// Colour (BGR) of a class's bars in the timeline.
/// The colour of a class of `classes` in the strips and the legend (by name: the same in
/// every set); grey for none.
cv::Scalar ClassColour(LabelClass cls, const ClassSet& classes = {});

/// x pixel (within `strip`) of `frame` on the overview strip of a log of num_frames frames.
int OverviewX(const cv::Rect& strip, std::int64_t frame, std::int64_t num_frames);

/// The status line's text: frame, game time, speed, playing, the label being drawn, the
/// label count and saved / UNSAVED.
std::string StatusText(const Session& session, const io::GameLog& log);

/// Draws the whole window for the session's current state into *image (reallocated to
/// LayoutFor(...).size if needed). Throws UsageError on invalid options.
void DrawWindow(const Session& session, const io::GameLog& log, const WindowOptions& options,
                cv::Mat* image);

}  // namespace soty::label

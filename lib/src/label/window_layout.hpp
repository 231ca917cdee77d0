#pragma once
// Where the soty-label window puts its parts (private to label; its tests find pixels by it).
#include <opencv2/core.hpp>

#include "soty/label/window.hpp"

namespace soty::label {

/// Layout of the window image, so tests can find its parts.
struct WindowLayout {
  cv::Rect field;     ///< the field picture
  cv::Rect overview;  ///< timeline of the whole log
  cv::Rect detail;    ///< timeline of detail_seconds around the playhead
  cv::Rect status;    ///< status lines
  cv::Size size;      ///< whole image
};
WindowLayout LayoutFor(const FieldGeometry& field, const WindowOptions& options);

}  // namespace soty::label

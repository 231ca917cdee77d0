#pragma once
// The project's one chart painter, on OpenCV primitives: axes with ticks and labels, bands,
// lines, markers, a legend. Used for the training curve and the replay check (soty-train) and
// for Fig. 23's panels (view/figures). Images are BGR, CV_8UC3.
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace soty::view {

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

/// "Nice" tick positions (steps of 1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target_count);

class Chart {
 public:
  /// A chart of its own: a white width x height px image, the plot area inside margins, the
  /// title centred on top.
  Chart(int width, int height, const std::string& title);
  /// A chart drawn into `canvas` (which shares its pixels with the caller's image) with the
  /// plot area `plot` (px, inside canvas); no title. For several panels in one figure.
  Chart(cv::Mat canvas, cv::Rect plot);

  /// The x axis: its range, its label (below the axis; none when empty) and about how many
  /// ticks it gets (NiceTicks).
  void SetX(Range r, const std::string& label, int target_ticks = 8);
  void SetY(Range r, const std::string& label, cv::Scalar colour = {0, 0, 0});
  /// Ticks of the left y axis at given values with given texts (categories), in place of
  /// NiceTicks numbers.
  void SetYTicks(std::vector<std::pair<double, std::string>> ticks);
  /// A second y axis on the right.
  void SetY2(Range r, const std::string& label, cv::Scalar colour);

  /// Plot-area pixel of a data point (right = use the second y axis).
  cv::Point2d ToPixel(double x, double y, bool right = false) const;

  /// Light grey grid lines at the x and left y ticks, across the plot area. Call it after the
  /// axes are set and before drawing data, which it would otherwise cover.
  void Grid();
  /// A vertical band from x0 to x1 over the whole plot height, blended with `alpha`.
  void Band(double x0, double x1, cv::Scalar colour, double alpha);
  /// A polyline through (xs[i], ys[i]); shapes = [n] each. A point with a non-finite
  /// coordinate breaks the line there (a gap).
  void Line(std::span<const double> xs, std::span<const double> ys, cv::Scalar colour,
            int thickness, bool right = false);
  void Markers(std::span<const double> xs, std::span<const double> ys, cv::Scalar colour,
               bool right = false);
  void DashedHorizontal(double y, cv::Scalar colour, bool right = false);
  /// Legend entries drawn at the top right of the plot area.
  void AddLegend(const std::string& text, cv::Scalar colour, bool filled_box = false);

  /// Draws frame, ticks, labels, title and legend; returns the image (the canvas).
  const cv::Mat& Finish();

 private:
  struct LegendEntry {
    std::string text;
    cv::Scalar colour;
    bool box;
  };
  std::vector<double> XTicks() const;
  std::vector<std::pair<double, std::string>> YTicks() const;

  cv::Rect plot_;
  cv::Mat image_;
  std::string title_;
  Range x_, y_, y2_;
  int x_target_ticks_ = 8;
  std::vector<std::pair<double, std::string>> y_ticks_;
  std::string x_label_, y_label_, y2_label_;
  cv::Scalar y_colour_{0, 0, 0}, y2_colour_{0, 0, 0};
  bool has_y2_ = false;
  std::vector<LegendEntry> legend_;
};

/// Writes `image` as a PNG file: cv::imwrite, with errors as DataError(path, "", ...). The
/// project's one PNG writer (charts, figures, replay and label frames). `compression` is
/// zlib's level 0..9 (1 = fastest, for frame sequences); nullopt keeps OpenCV's default.
/// Written through io::WriteFileAtomically (a temporary file in the same folder, renamed);
/// `sync` as AtomicWriteOptions::sync (off for frame sequences).
void WritePng(const std::string& path, const cv::Mat& image,
              std::optional<int> compression = std::nullopt, bool sync = true);

}  // namespace soty::view

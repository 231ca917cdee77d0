#pragma once
// A small line-chart painter on OpenCV primitives, for the training curve and the replay check.
// Private to the train module.
#include <span>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace soty::train::detail {

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

/// "Nice" tick positions (steps of 1, 2 or 5 times a power of ten) covering [lo, hi].
std::vector<double> NiceTicks(double lo, double hi, int target_count);

class Chart {
 public:
  Chart(int width, int height, const std::string& title);

  void SetX(Range r, const std::string& label);
  void SetY(Range r, const std::string& label, cv::Scalar colour = {0, 0, 0});
  /// A second y axis on the right.
  void SetY2(Range r, const std::string& label, cv::Scalar colour);

  /// Plot-area pixel of a data point (right = use the second y axis).
  cv::Point2d ToPixel(double x, double y, bool right = false) const;

  /// A vertical band from x0 to x1 over the whole plot height, blended with `alpha`.
  void Band(double x0, double x1, cv::Scalar colour, double alpha);
  /// A polyline through (xs[i], ys[i]); shapes = [n] each.
  void Line(std::span<const double> xs, std::span<const double> ys, cv::Scalar colour,
            int thickness, bool right = false);
  void Markers(std::span<const double> xs, std::span<const double> ys, cv::Scalar colour,
               bool right = false);
  void DashedHorizontal(double y, cv::Scalar colour, bool right = false);
  /// Legend entries drawn at the top right of the plot area.
  void AddLegend(const std::string& text, cv::Scalar colour, bool filled_box = false);

  /// Draws frame, grid, ticks, labels, title and legend; returns the image.
  const cv::Mat& Finish();

 private:
  struct LegendEntry {
    std::string text;
    cv::Scalar colour;
    bool box;
  };
  cv::Rect plot_;
  cv::Mat image_;
  std::string title_;
  Range x_, y_, y2_;
  std::string x_label_, y_label_, y2_label_;
  cv::Scalar y_colour_{0, 0, 0}, y2_colour_{0, 0, 0};
  bool has_y2_ = false;
  std::vector<LegendEntry> legend_;
};

/// cv::imwrite with errors as DataError(path, "", ...).
void WritePng(const std::string& path, const cv::Mat& image);

}  // namespace soty::train::detail

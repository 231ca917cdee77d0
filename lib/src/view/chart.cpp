#include "soty/view/chart.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <utility>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/io/files.hpp"

namespace soty::view {
namespace {

constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;
const cv::Scalar kBlack{0, 0, 0};
const cv::Scalar kGrid{225, 225, 225};

std::string TickText(double v, double step) {
  char buf[32];
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  std::snprintf(buf, sizeof buf, "%.*f", std::clamp(decimals, 0, 6), std::abs(v) < 1e-12 ? 0.0 : v);
  return buf;
}

cv::Size TextSize(const std::string& s, double scale = kFontScale) {
  int baseline = 0;
  return cv::getTextSize(s, kFont, scale, 1, &baseline);
}

Range Sanitise(Range r) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return {0.0, 1.0};
  if (r.hi - r.lo <= 1e-12 * std::max(1.0, std::abs(r.lo))) return {r.lo - 0.5, r.lo + 0.5};
  return r;
}

}  // namespace

std::vector<double> NiceTicks(double lo, double hi, int target_count) {
  assert(target_count >= 2);
  std::vector<double> ticks;
  if (!(hi > lo)) return {lo};
  const double raw = (hi - lo) / target_count;
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  double step = mag;
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * mag;
    if (step >= raw) break;
  }
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + 1e-9 * step; t += step) ticks.push_back(t);
  return ticks;
}

Chart::Chart(int width, int height, const std::string& title)
    : image_(height, width, CV_8UC3, cv::Scalar(255, 255, 255)), title_(title) {
  plot_ = cv::Rect(70, 62, width - 70 - 75, height - 62 - 55);
}

Chart::Chart(cv::Mat canvas, cv::Rect plot) : plot_(plot), image_(std::move(canvas)) {
  assert(image_.type() == CV_8UC3);
  assert((plot_ & cv::Rect(0, 0, image_.cols, image_.rows)) == plot_);
}

void Chart::SetX(Range r, const std::string& label, int target_ticks) {
  assert(target_ticks >= 2);
  x_ = Sanitise(r);
  x_label_ = label;
  x_target_ticks_ = target_ticks;
}

void Chart::SetYTicks(std::vector<std::pair<double, std::string>> ticks) {
  y_ticks_ = std::move(ticks);
}

std::vector<double> Chart::XTicks() const { return NiceTicks(x_.lo, x_.hi, x_target_ticks_); }

std::vector<std::pair<double, std::string>> Chart::YTicks() const {
  if (!y_ticks_.empty()) return y_ticks_;
  std::vector<std::pair<double, std::string>> out;
  const auto yt = NiceTicks(y_.lo, y_.hi, 6);
  const double step = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (double t : yt) out.emplace_back(t, TickText(t, step));
  return out;
}

void Chart::Grid() {
  for (double t : XTicks()) {
    const int px = static_cast<int>(std::lround(ToPixel(t, y_.lo).x));
    cv::line(image_, {px, plot_.y}, {px, plot_.y + plot_.height}, kGrid, 1);
  }
  for (const auto& [t, text] : YTicks()) {
    const int py = static_cast<int>(std::lround(ToPixel(x_.lo, t).y));
    cv::line(image_, {plot_.x, py}, {plot_.x + plot_.width, py}, kGrid, 1);
  }
}
void Chart::SetY(Range r, const std::string& label, cv::Scalar colour) {
  y_ = Sanitise(r);
  y_label_ = label;
  y_colour_ = colour;
}
void Chart::SetY2(Range r, const std::string& label, cv::Scalar colour) {
  y2_ = Sanitise(r);
  y2_label_ = label;
  y2_colour_ = colour;
  has_y2_ = true;
}

cv::Point2d Chart::ToPixel(double x, double y, bool right) const {
  const Range& yr = right ? y2_ : y_;
  const double u = (x - x_.lo) / (x_.hi - x_.lo);
  const double v = (y - yr.lo) / (yr.hi - yr.lo);
  return {plot_.x + u * plot_.width, plot_.y + (1.0 - v) * plot_.height};
}

void Chart::Band(double x0, double x1, cv::Scalar colour, double alpha) {
  const double a = ToPixel(x0, 0).x, b = ToPixel(x1, 0).x;
  int left = static_cast<int>(std::floor(std::min(a, b)));
  int right = static_cast<int>(std::ceil(std::max(a, b)));
  left = std::clamp(left, plot_.x, plot_.x + plot_.width);
  right = std::clamp(right, plot_.x, plot_.x + plot_.width);
  if (right <= left) right = std::min(left + 1, plot_.x + plot_.width);
  if (right <= left) return;
  cv::Mat roi = image_(cv::Rect(left, plot_.y, right - left, plot_.height));
  cv::Mat fill(roi.size(), roi.type(), colour);
  cv::addWeighted(fill, alpha, roi, 1.0 - alpha, 0.0, roi);
}

void Chart::Line(std::span<const double> xs, std::span<const double> ys, cv::Scalar colour,
                 int thickness, bool right) {
  assert(xs.size() == ys.size());
  cv::Mat clip = image_(plot_);
  std::vector<cv::Point> pts;
  auto flush = [&] {
    if (pts.size() == 1) pts.push_back(pts[0]);
    if (!pts.empty()) cv::polylines(clip, pts, false, colour, thickness, cv::LINE_AA, 2);
    pts.clear();
  };
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) {
      flush();
      continue;
    }
    const cv::Point2d p = ToPixel(xs[i], ys[i], right);
    // Fixed-point coordinates (2 fractional bits) relative to the plot area keep sub-pixel
    // detail; duplicates are skipped so long logs stay cheap.
    const cv::Point q(static_cast<int>(std::lround((p.x - plot_.x) * 4)),
                      static_cast<int>(std::lround((p.y - plot_.y) * 4)));
    if (!pts.empty() && q == pts.back()) continue;
    pts.push_back(q);
  }
  flush();
}

void Chart::Markers(std::span<const double> xs, std::span<const double> ys, cv::Scalar colour,
                    bool right) {
  assert(xs.size() == ys.size());
  for (std::size_t i = 0; i < xs.size(); ++i) {
    if (!std::isfinite(xs[i]) || !std::isfinite(ys[i])) continue;
    const cv::Point2d p = ToPixel(xs[i], ys[i], right);
    cv::circle(image_,
               cv::Point(static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))), 3,
               colour, cv::FILLED, cv::LINE_AA);
  }
}

void Chart::DashedHorizontal(double y, cv::Scalar colour, bool right) {
  const int py = static_cast<int>(std::lround(ToPixel(x_.lo, y, right).y));
  if (py < plot_.y || py > plot_.y + plot_.height) return;
  for (int x = plot_.x; x < plot_.x + plot_.width; x += 12)
    cv::line(image_, {x, py}, {std::min(x + 7, plot_.x + plot_.width), py}, colour, 1, cv::LINE_AA);
}

void Chart::AddLegend(const std::string& text, cv::Scalar colour, bool filled_box) {
  legend_.push_back({text, colour, filled_box});
}

const cv::Mat& Chart::Finish() {
  // Ticks.
  const auto xt = XTicks();
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  for (double t : xt) {
    const int px = static_cast<int>(std::lround(ToPixel(t, y_.lo).x));
    cv::line(image_, {px, plot_.y + plot_.height}, {px, plot_.y + plot_.height + 5}, kBlack, 1);
    const std::string s = TickText(t, xstep);
    const cv::Size sz = TextSize(s);
    cv::putText(image_, s, {px - sz.width / 2, plot_.y + plot_.height + 8 + sz.height}, kFont,
                kFontScale, kBlack, 1, cv::LINE_AA);
  }
  auto y_ticks = [&](const Range& r, bool right, cv::Scalar colour) {
    std::vector<std::pair<double, std::string>> yt;
    if (right) {
      const auto ticks = NiceTicks(r.lo, r.hi, 6);
      const double step = ticks.size() > 1 ? ticks[1] - ticks[0] : 1.0;
      for (double t : ticks) yt.emplace_back(t, TickText(t, step));
    } else {
      yt = YTicks();
    }
    for (const auto& [t, s] : yt) {
      const int py = static_cast<int>(std::lround(ToPixel(x_.lo, t, right).y));
      const cv::Size sz = TextSize(s);
      if (right) {
        const int x0 = plot_.x + plot_.width;
        cv::line(image_, {x0, py}, {x0 + 5, py}, colour, 1);
        cv::putText(image_, s, {x0 + 8, py + sz.height / 2}, kFont, kFontScale, colour, 1,
                    cv::LINE_AA);
      } else {
        cv::line(image_, {plot_.x - 5, py}, {plot_.x, py}, colour, 1);
        cv::putText(image_, s, {plot_.x - 8 - sz.width, py + sz.height / 2}, kFont, kFontScale,
                    colour, 1, cv::LINE_AA);
      }
    }
  };
  y_ticks(y_, false, y_colour_);
  if (has_y2_) y_ticks(y2_, true, y2_colour_);
  cv::rectangle(image_, plot_, kBlack, 1);

  // Axis labels and title.
  if (!x_label_.empty()) {
    const cv::Size sz = TextSize(x_label_);
    cv::putText(image_, x_label_,
                {plot_.x + plot_.width / 2 - sz.width / 2, plot_.y + plot_.height + 43}, kFont,
                kFontScale, kBlack, 1, cv::LINE_AA);
  }
  auto vertical_label = [&](const std::string& text, int centre_x, cv::Scalar colour) {
    if (text.empty()) return;
    const cv::Size sz = TextSize(text);
    cv::Mat tmp(sz.height + 8, sz.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(tmp, text, {2, sz.height + 2}, kFont, kFontScale, colour, 1, cv::LINE_AA);
    cv::Mat rot;
    cv::rotate(tmp, rot, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int x = std::clamp(centre_x - rot.cols / 2, 0, image_.cols - rot.cols);
    const int y = std::clamp(plot_.y + plot_.height / 2 - rot.rows / 2, 0, image_.rows - rot.rows);
    rot.copyTo(image_(cv::Rect(x, y, rot.cols, rot.rows)));
  };
  vertical_label(y_label_, 14, y_colour_);
  if (has_y2_) vertical_label(y2_label_, image_.cols - 14, y2_colour_);
  if (!title_.empty()) {
    const cv::Size sz = TextSize(title_, 0.6);
    cv::putText(image_, title_, {image_.cols / 2 - sz.width / 2, 26}, kFont, 0.6, kBlack, 1,
                cv::LINE_AA);
  }

  // Legend: one row in the top margin, between the title and the plot, right-aligned, so it
  // never hides data.
  int total = 0;
  for (const auto& e : legend_) total += 30 + TextSize(e.text).width + 16;
  int x = std::max(plot_.x, plot_.x + plot_.width - total);
  const int y = plot_.y - 20;
  for (const auto& e : legend_) {
    if (e.box)
      cv::rectangle(image_, {x, y + 2}, {x + 22, y + 12}, e.colour, cv::FILLED);
    else
      cv::line(image_, {x, y + 7}, {x + 22, y + 7}, e.colour, 2, cv::LINE_AA);
    cv::putText(image_, e.text, {x + 28, y + 12}, kFont, kFontScale, kBlack, 1, cv::LINE_AA);
    x += 30 + TextSize(e.text).width + 16;
  }
  return image_;
}

void WritePng(const std::string& path, const cv::Mat& image, std::optional<int> compression,
              bool sync) {
  SOTY_CHECK(!compression || (*compression >= 0 && *compression <= 9),
             "PNG compression " + std::to_string(*compression) + " outside 0..9");
  std::vector<int> params;
  if (compression) params = {cv::IMWRITE_PNG_COMPRESSION, *compression};
  io::WriteFileAtomically(
      path,
      [&](const std::string& tmp) {
        bool ok = false;
        try {
          ok = cv::imwrite(tmp, image, params);
        } catch (const cv::Exception& e) {
          throw DataError(path, "", std::string("cannot write the PNG: ") + e.what());
        }
        if (!ok) throw DataError(path, "", "cannot write the PNG (is it a .png name?)");
      },
      {.sync = sync});
}

}  // namespace soty::view

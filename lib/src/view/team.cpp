#include "soty/view/team.hpp"

#include <cmath>
#include <filesystem>
#include <system_error>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/view/figures.hpp"
#include "view/figures_layout.hpp"

namespace soty::view {
namespace {

constexpr int kMargin = 30;        // px around the field
constexpr int kTitleBand = 64;     // px above it (title)
constexpr int kLegendBand = 40;    // px below it (legend)

cv::Point Px(cv::Point2d p) {
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

}  // namespace

cv::Scalar AreaColour(int index) {
  static const cv::Scalar kColours[] = {{40, 160, 40}, {200, 120, 30}, {40, 60, 220},
                                        {160, 40, 160}, {30, 170, 200}};
  return kColours[static_cast<std::size_t>(index) % std::size(kColours)];
}

cv::Mat DrawAreasFigure(const FieldGeometry& field, const team::Strategy& strategy,
                        double ppm) {
  SOTY_CHECK(ppm > 0.0, "pixels_per_metre must be > 0");
  const double half_w = field.HalfLength() + field.goal_depth + field.wall_thickness;
  const double half_h = field.HalfWidth() + field.wall_thickness;
  FieldTransform tf;
  tf.pixels_per_metre = ppm;
  tf.origin_px = {kMargin + half_w * ppm, kTitleBand + kMargin + half_h * ppm};
  const int w = static_cast<int>(std::lround(2 * (kMargin + half_w * ppm)));
  const int h = static_cast<int>(std::lround(kTitleBand + kLegendBand + 2 * (kMargin + half_h * ppm)));
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  DrawFigureField(img, field, tf);
  const Side side = Side::kNegX;
  // Each area tinted: the goal boxes belong to a rectangle at that goal line.
  auto rect_corners = [&](const team::Rect& r) {
    const double x0 = r.u_min <= -0.5 ? -field.HalfLength() - field.goal_depth : r.u_min * field.length;
    const double x1 = r.u_max >= 0.5 ? field.HalfLength() + field.goal_depth : r.u_max * field.length;
    std::vector<cv::Point> c;
    for (Vec2 p : {Vec2{x0, r.v_min * field.width}, Vec2{x1, r.v_min * field.width},
                   Vec2{x1, r.v_max * field.width}, Vec2{x0, r.v_max * field.width}}) {
      c.push_back(Px(tf.ToPixel(p)));
    }
    return c;
  };
  // The field's own shape clips the tint (the corner blocks and what lies outside the goals).
  cv::Mat field_mask(img.size(), CV_8UC1, cv::Scalar(0));
  {
    std::vector<cv::Point> poly;
    for (Vec2 p : field.Outline()) poly.push_back(Px(tf.ToPixel(p)));
    cv::fillPoly(field_mask, std::vector<std::vector<cv::Point>>{poly}, cv::Scalar(255));
  }
  for (std::size_t i = 0; i < strategy.robots.size(); ++i) {
    cv::Mat mask(img.size(), CV_8UC1, cv::Scalar(0));
    for (const team::Rect& r : strategy.robots[i].area.rects) {
      cv::fillConvexPoly(mask, rect_corners(r), cv::Scalar(255));
    }
    cv::bitwise_and(mask, field_mask, mask);
    cv::Mat tinted;
    cv::addWeighted(img, 0.72, cv::Mat(img.size(), CV_8UC3, AreaColour(static_cast<int>(i))), 0.28,
                    0.0, tinted);
    tinted.copyTo(img, mask);
  }
  // Area outlines, clipped to the field like the tint; then the field's outline again on top.
  cv::Mat lines = img.clone();
  for (std::size_t i = 0; i < strategy.robots.size(); ++i) {
    for (const team::Rect& r : strategy.robots[i].area.rects) {
      cv::polylines(lines, std::vector<std::vector<cv::Point>>{rect_corners(r)}, true,
                    AreaColour(static_cast<int>(i)) * 0.8, 2, cv::LINE_AA);
    }
  }
  lines.copyTo(img, field_mask);
  {
    std::vector<cv::Point> poly;
    for (Vec2 p : field.Outline()) poly.push_back(Px(tf.ToPixel(p)));
    cv::polylines(img, std::vector<std::vector<cv::Point>>{poly}, true, cv::Scalar(0, 0, 0), 2,
                  cv::LINE_AA);
  }
  for (std::size_t i = 0; i < strategy.robots.size(); ++i) {
    const cv::Scalar c = AreaColour(static_cast<int>(i));
    const Vec2 home = team::HomeSpot(field, side, strategy.robots[i].area);
    const cv::Point p = Px(tf.ToPixel(home));
    const int half = static_cast<int>(std::lround(0.0375 * ppm));
    cv::rectangle(img, p - cv::Point(half, half), p + cv::Point(half, half), c, cv::FILLED,
                  cv::LINE_AA);
    cv::rectangle(img, p - cv::Point(half, half), p + cv::Point(half, half), cv::Scalar(0, 0, 0),
                  1, cv::LINE_AA);
    cv::putText(img, std::to_string(i + 1), p + cv::Point(-6, 6), cv::FONT_HERSHEY_SIMPLEX, 0.55,
                cv::Scalar(255, 255, 255), 2, cv::LINE_AA);
  }
  const std::string title = "Strategy " + strategy.name + " on " + field.name +
                            ": areas and home spots (own goal at left, attacking right)";
  cv::putText(img, title, {kMargin, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1,
              cv::LINE_AA);
  cv::putText(img, strategy.description, {kMargin, 52}, cv::FONT_HERSHEY_SIMPLEX, 0.45,
              cv::Scalar(60, 60, 60), 1, cv::LINE_AA);
  int x = kMargin;
  const int y = h - kLegendBand / 2;
  for (std::size_t i = 0; i < strategy.robots.size(); ++i) {
    const std::string label =
        std::to_string(i + 1) + " " + std::string(team::RoleName(strategy.robots[i].role));
    cv::rectangle(img, {x, y - 10}, {x + 16, y + 6}, AreaColour(static_cast<int>(i)), cv::FILLED);
    cv::putText(img, label, {x + 22, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1,
                cv::LINE_AA);
    x += 40 + 11 * static_cast<int>(label.size());
  }
  return img;
}

std::vector<std::string> WriteAreasFigures(const FieldGeometry& field,
                                           const team::StrategyBook& book,
                                           const std::string& out_dir, double ppm) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw DataError(out_dir, "", "cannot create the folder: " + ec.message());
  std::vector<std::string> paths;
  for (const team::Strategy& s : book.strategies) {
    const std::string path = (std::filesystem::path(out_dir) / ("areas-" + s.name + ".png")).string();
    bool ok = false;
    try {
      ok = cv::imwrite(path, DrawAreasFigure(field, s, ppm));
    } catch (const cv::Exception& e) {
      throw DataError(path, "", std::string("cannot be written: ") + e.what());
    }
    if (!ok) throw DataError(path, "", "cannot be written");
    paths.push_back(path);
  }
  return paths;
}

}  // namespace soty::view

#pragma once
// The overhead camera: a pinhole with OpenCV's lens model (k1, k2, p1, p2, k3; the same
// formula as cv::projectPoints, so a model from cv::calibrateCamera drops in), placed by a
// rotation and translation from the field frame (origin at the field's centre, x along the
// length, y across, z up, metres) to the camera frame. Pixel coordinates: OpenCV's, the centre
// of the top-left pixel at (0, 0).
#include <array>
#include <string>

#include "soty/geometry/vec2.hpp"

namespace soty::vision {

struct Vec3 {
  double x = 0.0, y = 0.0, z = 0.0;  ///< metres (or a direction)
};

struct CameraModel {
  int width = 640;   ///< pixels
  int height = 480;  ///< pixels
  double fx = 600.0, fy = 600.0;  ///< focal lengths, pixels
  double cx = 319.5, cy = 239.5;  ///< principal point, pixels
  std::array<double, 5> dist{};   ///< k1, k2, p1, p2, k3 (dimensionless), OpenCV's order
  /// Rotation field -> camera, row-major 3x3 (dimensionless); p_cam = R p_field + t.
  std::array<double, 9> rotation{1, 0, 0, 0, -1, 0, 0, 0, -1};
  std::array<double, 3> translation{0, 0, 2};  ///< t, metres

  /// The camera's centre in the field frame, metres.
  Vec3 Centre() const;
  /// Pixel of a field point (with distortion). Returns false if it lies behind the camera.
  bool Project(const Vec3& p, Vec2* pixel) const;
  /// The undistorted normalised image point of a pixel (inverse of the lens model, iterated).
  Vec2 Undistort(Vec2 pixel) const;
  /// Where the ray through `pixel` meets the horizontal plane z = `height` (metres), in field
  /// metres. Returns false if the ray does not reach it (points away or is parallel).
  bool BackProject(Vec2 pixel, double plane_height, Vec2* field) const;
  /// The homography from undistorted pixels to the field plane z = 0 (row-major 3x3): what a
  /// camera model without lens distortion reduces to.
  std::array<double, 9> GroundHomography() const;
  bool IsValid(std::string* why) const;
};

/// A camera at `centre` looking at `target` (field metres), image x along the field's +x as
/// far as the view allows; fx = fy = `focal` pixels, principal point at the image centre.
CameraModel LookAt(int width, int height, double focal, const Vec3& centre, const Vec3& target);

}  // namespace soty::vision

#include "soty/vision/camera.hpp"

#include <cmath>

namespace soty::vision {
namespace {

Vec3 Sub(const Vec3& a, const Vec3& b) { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
Vec3 CrossV(const Vec3& a, const Vec3& b) {
  return {a.y * b.z - a.z * b.y, a.z * b.x - a.x * b.z, a.x * b.y - a.y * b.x};
}
Vec3 Normalised(const Vec3& a) {
  const double n = std::sqrt(a.x * a.x + a.y * a.y + a.z * a.z);
  return {a.x / n, a.y / n, a.z / n};
}

}  // namespace

Vec3 CameraModel::Centre() const {
  // C = -R^T t
  const auto& r = rotation;
  const auto& t = translation;
  return {-(r[0] * t[0] + r[3] * t[1] + r[6] * t[2]), -(r[1] * t[0] + r[4] * t[1] + r[7] * t[2]),
          -(r[2] * t[0] + r[5] * t[1] + r[8] * t[2])};
}

bool CameraModel::Project(const Vec3& p, Vec2* pixel) const {
  const auto& r = rotation;
  const double xc = r[0] * p.x + r[1] * p.y + r[2] * p.z + translation[0];
  const double yc = r[3] * p.x + r[4] * p.y + r[5] * p.z + translation[1];
  const double zc = r[6] * p.x + r[7] * p.y + r[8] * p.z + translation[2];
  if (zc <= 1e-9) return false;
  const double x = xc / zc, y = yc / zc;
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]));
  const double xd = x * radial + 2.0 * dist[2] * x * y + dist[3] * (r2 + 2.0 * x * x);
  const double yd = y * radial + dist[2] * (r2 + 2.0 * y * y) + 2.0 * dist[3] * x * y;
  *pixel = {fx * xd + cx, fy * yd + cy};
  return true;
}

Vec2 CameraModel::Undistort(Vec2 pixel) const {
  const double xd = (pixel.x - cx) / fx, yd = (pixel.y - cy) / fy;
  double x = xd, y = yd;
  // Fixed-point iteration of the forward model (as cv::undistortPoints), enough iterations
  // for the distortions of ordinary lenses to converge far below a thousandth of a pixel.
  for (int it = 0; it < 30; ++it) {
    const double r2 = x * x + y * y;
    const double radial = 1.0 + r2 * (dist[0] + r2 * (dist[1] + r2 * dist[4]));
    const double dx = 2.0 * dist[2] * x * y + dist[3] * (r2 + 2.0 * x * x);
    const double dy = dist[2] * (r2 + 2.0 * y * y) + 2.0 * dist[3] * x * y;
    x = (xd - dx) / radial;
    y = (yd - dy) / radial;
  }
  return {x, y};
}

bool CameraModel::BackProject(Vec2 pixel, double plane_height, Vec2* field) const {
  const Vec2 n = Undistort(pixel);
  const auto& r = rotation;
  // Ray direction in the field frame: R^T (x, y, 1).
  const Vec3 d{r[0] * n.x + r[3] * n.y + r[6], r[1] * n.x + r[4] * n.y + r[7],
               r[2] * n.x + r[5] * n.y + r[8]};
  const Vec3 c = Centre();
  if (std::abs(d.z) < 1e-12) return false;
  const double lambda = (plane_height - c.z) / d.z;
  if (lambda <= 0.0) return false;
  *field = {c.x + lambda * d.x, c.y + lambda * d.y};
  return true;
}

std::array<double, 9> CameraModel::GroundHomography() const {
  // Field (x, y, 1) -> pixel: K [r1 r2 t]; inverted.
  const auto& r = rotation;
  const double m[9] = {fx * r[0] + cx * r[6], fx * r[1] + cx * r[7], fx * translation[0] + cx * translation[2],
                       fy * r[3] + cy * r[6], fy * r[4] + cy * r[7], fy * translation[1] + cy * translation[2],
                       r[6],                  r[7],                  translation[2]};
  const double det = m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) +
                     m[2] * (m[3] * m[7] - m[4] * m[6]);
  std::array<double, 9> inv{
      (m[4] * m[8] - m[5] * m[7]) / det, (m[2] * m[7] - m[1] * m[8]) / det,
      (m[1] * m[5] - m[2] * m[4]) / det, (m[5] * m[6] - m[3] * m[8]) / det,
      (m[0] * m[8] - m[2] * m[6]) / det, (m[2] * m[3] - m[0] * m[5]) / det,
      (m[3] * m[7] - m[4] * m[6]) / det, (m[1] * m[6] - m[0] * m[7]) / det,
      (m[0] * m[4] - m[1] * m[3]) / det};
  for (double& v : inv) v /= inv[8];
  return inv;
}

bool CameraModel::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (width < 16 || height < 16 || width > 16384 || height > 16384)
    return fail("image_width and image_height must be in [16, 16384] pixels");
  for (double v : {fx, fy, cx, cy})
    if (!std::isfinite(v)) return fail("camera_matrix: not finite");
  if (fx <= 0.0 || fy <= 0.0) return fail("camera_matrix: focal lengths must be > 0");
  for (double v : dist)
    if (!std::isfinite(v)) return fail("dist_coeffs: not finite");
  for (double v : rotation)
    if (!std::isfinite(v)) return fail("rotation: not finite");
  for (double v : translation)
    if (!std::isfinite(v)) return fail("translation: not finite");
  // R must be a rotation: rows of unit length, orthogonal, determinant +1.
  const auto& r = rotation;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double dot = r[3 * i] * r[3 * j] + r[3 * i + 1] * r[3 * j + 1] + r[3 * i + 2] * r[3 * j + 2];
      if (std::abs(dot - (i == j ? 1.0 : 0.0)) > 1e-6) return fail("rotation: not a rotation matrix");
    }
  }
  if (Centre().z <= 0.0) return fail("translation: the camera is not above the field");
  return true;
}

CameraModel LookAt(int width, int height, double focal, const Vec3& centre, const Vec3& target) {
  CameraModel m;
  m.width = width;
  m.height = height;
  m.fx = m.fy = focal;
  m.cx = 0.5 * (width - 1);
  m.cy = 0.5 * (height - 1);
  const Vec3 z = Normalised(Sub(target, centre));
  // Image x as near the field's +x as the view allows; image y = z x x (down in the image).
  Vec3 x = Normalised(Vec3{1.0 - z.x * z.x, -z.x * z.y, -z.x * z.z});
  const Vec3 y = CrossV(z, x);
  x = CrossV(y, z);
  m.rotation = {x.x, x.y, x.z, y.x, y.y, y.z, z.x, z.y, z.z};
  for (int i = 0; i < 3; ++i) {
    m.translation[i] = -(m.rotation[3 * i] * centre.x + m.rotation[3 * i + 1] * centre.y +
                         m.rotation[3 * i + 2] * centre.z);
  }
  return m;
}

}  // namespace soty::vision

#include "soty/vision/detector.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <numbers>

#include <opencv2/core.hpp>

#include "soty/core/error.hpp"

namespace soty::vision {

// ---------------------------------------------------------------------------------------------
// Colour classes

std::uint8_t ColourLut::ClassOf(const std::vector<ColourClass>& classes, double r, double g,
                                double b) {
  const double sum = r + g + b;
  if (sum <= 0.0) return 0;
  const double brightness = sum / 3.0;
  const double cr = r / sum, cg = g / sum;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < classes.size(); ++i) {
    const ColourClass& c = classes[i];
    if (brightness < c.min_brightness || brightness > c.max_brightness) continue;
    const double s = c.rgb[0] + c.rgb[1] + c.rgb[2];
    const double dr = cr - c.rgb[0] / s, dg = cg - c.rgb[1] / s;
    const double d = std::sqrt(dr * dr + dg * dg);
    if (d <= c.chroma_radius && d < best_d) {
      best = static_cast<int>(i);
      best_d = d;
    }
  }
  return static_cast<std::uint8_t>(best + 1);
}

ColourLut::ColourLut(const std::vector<ColourClass>& classes)
    : table_(std::size_t{1} << (3 * kBits)) {
  assert(classes.size() < 255);
  constexpr int n = 1 << kBits;
  constexpr double step = 256.0 / n;
  for (int r = 0; r < n; ++r)
    for (int g = 0; g < n; ++g)
      for (int b = 0; b < n; ++b)
        table_[(static_cast<std::size_t>(r) << (2 * kBits)) | (g << kBits) | b] =
            ClassOf(classes, (r + 0.5) * step, (g + 0.5) * step, (b + 0.5) * step);
}

// ---------------------------------------------------------------------------------------------
// Connected components over runs

namespace {

struct Run {
  int y, x0, x1;  // inclusive
  int colour;
  int parent;
};

int FindRoot(std::vector<Run>& runs, int i) {
  while (runs[i].parent != i) {
    runs[i].parent = runs[runs[i].parent].parent;
    i = runs[i].parent;
  }
  return i;
}

struct Moments {
  double n = 0, sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0;
  int x0 = std::numeric_limits<int>::max(), y0 = std::numeric_limits<int>::max(), x1 = -1, y1 = -1;
};

}  // namespace

struct BlobFinder::Impl {
  ColourLut lut;
  std::vector<Run> runs;
  std::vector<int> root_to_blob;
  std::vector<Moments> moments;
  std::vector<Blob> blobs;
  explicit Impl(const std::vector<ColourClass>& classes) : lut(classes) {}
};

BlobFinder::BlobFinder(const std::vector<ColourClass>& classes)
    : impl_(std::make_unique<Impl>(classes)) {}
BlobFinder::~BlobFinder() = default;
const ColourLut& BlobFinder::lut() const {
  return impl_->lut;
}

Vec2 OccludedDiscCentre(Vec2 visible_centroid, double f, double r, Vec2 u) {
  if (!(f < 1.0) || f <= 0.0) return visible_centroid;
  // Hidden: the segment beyond the chord at distance d from the centre (towards u).
  auto hidden = [r](double d) { return r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d); };
  const double disc = std::numbers::pi * r * r;
  const double want = (1.0 - f) * disc;
  double lo = -r, hi = r;  // hidden(lo) = disc, hidden(hi) = 0
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (hidden(mid) > want ? lo : hi) = mid;
  }
  const double d = 0.5 * (lo + hi);
  const double ah = hidden(d), av = disc - ah;
  if (ah <= 0.0 || av <= 0.0) return visible_centroid;
  const double xh = (2.0 / 3.0) * std::pow(r * r - d * d, 1.5) / ah;
  return visible_centroid + u * (ah * xh / av);
}

Vec2 RefineCentroid(const cv::Mat& frame, const Blob& b, const ColourLut& lut, double* weight) {
  const int x0 = std::max(0, b.x0 - 2), x1 = std::min(frame.cols - 1, b.x1 + 2);
  const int y0 = std::max(0, b.y0 - 2), y1 = std::min(frame.rows - 1, b.y1 + 2);
  const auto own = static_cast<std::uint8_t>(b.colour + 1);
  auto saturation = [](const std::uint8_t* p) {
    return static_cast<double>(std::max({p[0], p[1], p[2]}) - std::min({p[0], p[1], p[2]}));
  };
  // The blob's full saturation: the upper quartile of its own pixels (its edge pixels, only
  // partly covered, pull the mean down).
  std::vector<double> sats;
  sats.reserve(static_cast<std::size_t>(b.area));
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* row = frame.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const std::uint8_t* p = row + 3 * x;
      if (lut.Classify(p[0], p[1], p[2]) == own) sats.push_back(saturation(p));
    }
  }
  if (sats.empty()) return b.centroid;
  const auto q = sats.begin() + static_cast<std::ptrdiff_t>(3 * sats.size() / 4);
  std::nth_element(sats.begin(), q, sats.end());
  const double s_ref = *q;
  const double s_floor = 0.15 * s_ref;  // below it: noise on a grey background
  if (s_ref - s_floor <= 1.0) return b.centroid;
  double w_sum = 0.0, wx = 0.0, wy = 0.0;
  for (int y = y0; y <= y1; ++y) {
    const std::uint8_t* row = frame.ptr<std::uint8_t>(y);
    for (int x = x0; x <= x1; ++x) {
      const std::uint8_t* p = row + 3 * x;
      const std::uint8_t c = lut.Classify(p[0], p[1], p[2]);
      if (c != own && c != 0) continue;
      const double w = std::clamp((saturation(p) - s_floor) / (s_ref - s_floor), 0.0, 1.0);
      w_sum += w;
      wx += w * x;
      wy += w * y;
    }
  }
  if (w_sum < 0.5 * b.area) return b.centroid;
  if (weight) *weight = w_sum;
  return {wx / w_sum, wy / w_sum};
}

const std::vector<Blob>& BlobFinder::Find(const cv::Mat& frame, int min_area) {
  assert(frame.type() == CV_8UC3);
  Impl& m = *impl_;
  m.runs.clear();
  int prev_begin = 0, prev_end = 0;  // runs of the previous row: [prev_begin, prev_end)
  for (int y = 0; y < frame.rows; ++y) {
    const std::uint8_t* p = frame.ptr<std::uint8_t>(y);
    const int row_begin = static_cast<int>(m.runs.size());
    int x = 0;
    const int w = frame.cols;
    while (x < w) {
      const std::uint8_t c = m.lut.Classify(p[3 * x], p[3 * x + 1], p[3 * x + 2]);
      if (c == 0) {
        ++x;
        continue;
      }
      const int x0 = x;
      ++x;
      while (x < w && m.lut.Classify(p[3 * x], p[3 * x + 1], p[3 * x + 2]) == c) ++x;
      const int id = static_cast<int>(m.runs.size());
      m.runs.push_back({y, x0, x - 1, c - 1, id});
    }
    // Merge with overlapping runs of the same class in the previous row (4-connectivity).
    int j = prev_begin;
    for (int i = row_begin; i < static_cast<int>(m.runs.size()); ++i) {
      const Run cur = m.runs[i];
      while (j < prev_end && m.runs[j].x1 < cur.x0) ++j;
      for (int k = j; k < prev_end && m.runs[k].x0 <= cur.x1; ++k) {
        if (m.runs[k].colour != cur.colour) continue;
        const int a = FindRoot(m.runs, i), b = FindRoot(m.runs, k);
        if (a != b) m.runs[std::max(a, b)].parent = std::min(a, b);
      }
    }
    prev_begin = row_begin;
    prev_end = static_cast<int>(m.runs.size());
  }
  // Accumulate moments per root.
  const int n = static_cast<int>(m.runs.size());
  m.root_to_blob.assign(static_cast<std::size_t>(n), -1);
  m.moments.clear();
  std::vector<int> colours;
  for (int i = 0; i < n; ++i) {
    const int r = FindRoot(m.runs, i);
    int& b = m.root_to_blob[r];
    if (b < 0) {
      b = static_cast<int>(m.moments.size());
      m.moments.emplace_back();
      colours.push_back(m.runs[r].colour);
    }
    const Run& run = m.runs[i];
    Moments& mo = m.moments[b];
    const double len = run.x1 - run.x0 + 1;
    // Sums over x = x0..x1 of 1, x, x^2 in closed form.
    const double a = run.x0, e = run.x1;
    const double sx = 0.5 * (a + e) * len;
    const double sxx = (e * (e + 1) * (2 * e + 1) - (a - 1) * a * (2 * a - 1)) / 6.0;
    mo.n += len;
    mo.sx += sx;
    mo.sy += len * run.y;
    mo.sxx += sxx;
    mo.syy += len * run.y * run.y;
    mo.sxy += sx * run.y;
    mo.x0 = std::min(mo.x0, run.x0);
    mo.x1 = std::max(mo.x1, run.x1);
    mo.y0 = std::min(mo.y0, run.y);
    mo.y1 = std::max(mo.y1, run.y);
  }
  m.blobs.clear();
  for (std::size_t b = 0; b < m.moments.size(); ++b) {
    const Moments& mo = m.moments[b];
    if (mo.n < min_area) continue;
    Blob blob;
    blob.colour = colours[b];
    blob.area = static_cast<int>(mo.n);
    const double mx = mo.sx / mo.n, my = mo.sy / mo.n;
    blob.centroid = {mx, my};
    const double cxx = mo.sxx / mo.n - mx * mx + 1.0 / 12.0;
    const double cyy = mo.syy / mo.n - my * my + 1.0 / 12.0;
    const double cxy = mo.sxy / mo.n - mx * my;
    const double tr = 0.5 * (cxx + cyy);
    const double det = std::sqrt(std::max(0.0, 0.25 * (cxx - cyy) * (cxx - cyy) + cxy * cxy));
    const double l1 = tr + det, l2 = std::max(tr - det, 1e-9);
    blob.elongation = std::sqrt(l1 / l2);
    blob.x0 = mo.x0;
    blob.y0 = mo.y0;
    blob.x1 = mo.x1;
    blob.y1 = mo.y1;
    m.blobs.push_back(blob);
  }
  return m.blobs;
}

// ---------------------------------------------------------------------------------------------
// Detector

bool DetectorOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (min_blob_pixels < 1) return fail("min_blob_pixels must be >= 1");
  if (!(min_area_ratio > 0.0 && min_area_ratio < max_area_ratio))
    return fail("need 0 < min_area_ratio < max_area_ratio");
  if (!(max_elongation >= 1.0)) return fail("max_elongation must be >= 1");
  if (!(pair_tolerance > 0.0 && pair_tolerance < 1.0)) return fail("pair_tolerance in (0, 1)");
  if (!(occluded_below > 0.0 && occluded_below <= 1.0)) return fail("occluded_below in (0, 1]");
  for (double v : {gate_radius, ball_max_speed, robot_max_speed, lost_after})
    if (!(v > 0.0 && std::isfinite(v))) return fail("gates and speeds must be > 0");
  return true;
}

namespace {

// One object's track: where it was last seen and how fast it went.
struct Track {
  bool seen = false;  // ever
  double time = 0.0;  // seconds, last seen
  Vec2 position;
  Vec2 velocity;
  double heading = 0.0;

  Vec2 Predict(double t) const { return position + velocity * (t - time); }
  // Whether `p` at time `t` passes the gate; `max_speed` widens it while unseen.
  bool Gate(Vec2 p, double t, double radius, double max_speed, double lost_after) const {
    if (!seen || t - time > lost_after) return true;
    return Distance(p, Predict(t)) <= radius + max_speed * (t - time);
  }
  void Update(Vec2 p, double t, double heading_now) {
    if (seen && t > time) {
      const Vec2 v = (p - position) / (t - time);
      velocity = t - time < 0.2 ? v : Vec2{};
    } else {
      velocity = {};
    }
    position = p;
    time = t;
    heading = heading_now;
    seen = true;
  }
  // Starts the track again at `p` (a placement moved the object): no velocity from the jump.
  void Reseed(Vec2 p, double t, double heading_now) {
    position = p;
    velocity = {};
    time = t;
    heading = heading_now;
    seen = true;
  }
};

// A blob on the field: its position on its plane and its area there.
struct Spot {
  int blob;
  int colour;
  Vec2 at;            // metres
  double area = 0.0;  // square metres
};

}  // namespace

struct Detector::Impl {
  Calibration cal;
  DetectorOptions options;
  BlobFinder finder;
  int ball_class;
  std::array<int, 2> team_class;
  std::vector<int> id_class;  // per robot k
  std::vector<Track> robot_tracks;
  Track ball_track;
  std::vector<Spot> spots;
  std::vector<double> plane_of_class;  // metres: the height each class is seen at

  Impl(const Calibration& c, const DetectorOptions& o) : cal(c), options(o), finder(c.classes) {
    ball_class = cal.ClassIndex(cal.layout.ball_colour);
    for (int t = 0; t < 2; ++t) team_class[t] = cal.ClassIndex(cal.layout.team_colours[t]);
    for (std::size_t k = 0; k < cal.robot_team.size(); ++k)
      id_class.push_back(cal.ClassIndex(cal.layout.id_colours[cal.robot_id[k]]));
    robot_tracks.resize(cal.robot_team.size());
    plane_of_class.assign(cal.classes.size(), -1.0);
    for (int t = 0; t < 2; ++t) plane_of_class[team_class[t]] = cal.layout.robot_height;
    for (int ic : id_class) plane_of_class[ic] = cal.layout.robot_height;
    plane_of_class[ball_class] = cal.layout.ball_radius;
  }
};

Detector::Detector(const Calibration& calibration, const DetectorOptions& options,
                   const std::string& calibration_file) {
  std::string why;
  if (!calibration.IsValid(&why)) {
    const std::size_t colon = why.find(": ");
    throw DataError(calibration_file, why.substr(0, colon), why.substr(colon + 2));
  }
  if (!options.IsValid(&why)) throw UsageError("detector options: " + why);
  impl_ = std::make_unique<Impl>(calibration, options);
}

Detector::~Detector() = default;

FrameObservation Detector::Process(const cv::Mat& frame, double time) {
  Impl& m = *impl_;
  const CameraModel& cam = m.cal.camera;
  const PatchLayout& lay = m.cal.layout;
  const DetectorOptions& o = m.options;
  assert(frame.cols == cam.width && frame.rows == cam.height);
  const std::vector<Blob>& blobs = m.finder.Find(frame, o.min_blob_pixels);

  FrameObservation out;
  out.time = time;
  const std::size_t k = m.cal.robot_team.size();
  out.robots.resize(k);
  out.robots_observed.assign(k, 0);

  // Blobs to field spots on their class's plane, with their area there.
  m.spots.clear();
  const double patch_area = lay.patch_size * lay.patch_size;
  const double ball_area = std::numbers::pi * lay.ball_radius * lay.ball_radius;
  for (std::size_t i = 0; i < blobs.size(); ++i) {
    const Blob& b = blobs[i];
    const double h = m.plane_of_class[b.colour];
    if (h < 0.0 || b.elongation > o.max_elongation) continue;
    Spot s{static_cast<int>(i), b.colour, {}, 0.0};
    Vec2 px, py;
    double weight = b.area;
    const Vec2 centre = RefineCentroid(frame, b, m.finder.lut(), &weight);
    if (!cam.BackProject(centre, h, &s.at) || !cam.BackProject(centre + Vec2{1.0, 0.0}, h, &px) ||
        !cam.BackProject(centre + Vec2{0.0, 1.0}, h, &py))
      continue;
    s.area = weight * std::abs(Cross(px - s.at, py - s.at));
    const double expected = b.colour == m.ball_class ? ball_area : patch_area;
    if (s.area < o.min_area_ratio * expected || s.area > o.max_area_ratio * expected) continue;
    m.spots.push_back(s);
  }
  out.blobs = static_cast<int>(m.spots.size());

  // Robots: each (team patch, id patch) pair whose separation fits the layout; the robot's
  // identity is the pair's two colours, so the tracker can only gate, never swap.
  const Vec2 w = lay.id_offset - lay.team_offset;
  const double sep = w.Norm();
  const double w_angle = std::atan2(w.y, w.x);
  std::vector<bool> used(m.spots.size(), false);
  for (std::size_t r = 0; r < k; ++r) {
    const int tc = m.team_class[m.cal.robot_team[r]];
    const int ic = m.id_class[r];
    const Track& tr = m.robot_tracks[r];
    const bool tracking = tr.seen && time - tr.time <= o.lost_after;
    double best_cost = std::numeric_limits<double>::infinity();
    Pose best_pose, only_pose;
    int bt = -1, bi = -1, ot = -1, oi = -1;
    int candidates = 0;  // pairs of this robot's colours at the layout's separation, gate or not
    for (std::size_t a = 0; a < m.spots.size(); ++a) {
      if (m.spots[a].colour != tc || used[a]) continue;
      for (std::size_t b = 0; b < m.spots.size(); ++b) {
        if (m.spots[b].colour != ic || used[b]) continue;
        const Vec2 v = m.spots[b].at - m.spots[a].at;
        const double d = v.Norm();
        if (std::abs(d - sep) > o.pair_tolerance * sep) continue;
        Pose p;
        p.heading = WrapAngle(std::atan2(v.y, v.x) - w_angle);
        // The midpoint of the two patches averages both centroids' errors.
        p.position = (m.spots[a].at + m.spots[b].at) * 0.5 -
                     Rotate((lay.team_offset + lay.id_offset) * 0.5, p.heading);
        ++candidates;
        only_pose = p;
        ot = static_cast<int>(a);
        oi = static_cast<int>(b);
        if (!tr.Gate(p.position, time, o.gate_radius, o.robot_max_speed, o.lost_after)) continue;
        const double cost =
            std::abs(d - sep) / sep +
            (tracking ? Distance(p.position, tr.Predict(time)) / o.gate_radius : 0.0);
        if (cost < best_cost) {
          best_cost = cost;
          best_pose = p;
          bt = static_cast<int>(a);
          bi = static_cast<int>(b);
        }
      }
    }
    if (bt >= 0) {
      used[bt] = used[bi] = true;
      out.robots[r] = best_pose;
      out.robots_observed[r] = 1;
      m.robot_tracks[r].Update(best_pose.position, time, best_pose.heading);
    } else if (candidates == 1) {
      // Unambiguous (the robot's two colours, one pair of them in the frame) but outside the
      // gate: a placement moved it. Take it and start the track there.
      used[ot] = used[oi] = true;
      out.robots[r] = only_pose;
      out.robots_observed[r] = 1;
      m.robot_tracks[r].Reseed(only_pose.position, time, only_pose.heading);
      ++out.reseeded;
    } else {
      if (candidates > 0) ++out.gated;
      out.robots[r] = {m.robot_tracks[r].position, m.robot_tracks[r].heading};
    }
  }
  // Ball: the orange spot nearest the prediction inside the gate (largest if no track).
  {
    int best = -1, only = -1, candidates = 0;
    double best_cost = std::numeric_limits<double>::infinity();
    const Track& tr = m.ball_track;
    const bool tracking = tr.seen && time - tr.time <= o.lost_after;
    for (std::size_t i = 0; i < m.spots.size(); ++i) {
      const Spot& s = m.spots[i];
      if (s.colour != m.ball_class) continue;
      ++candidates;
      only = static_cast<int>(i);
      if (!tr.Gate(s.at, time, o.gate_radius, o.ball_max_speed, o.lost_after)) continue;
      const double cost = tracking ? Distance(s.at, tr.Predict(time)) : -s.area;
      if (cost < best_cost) {
        best_cost = cost;
        best = static_cast<int>(i);
      }
    }
    // One ball-coloured spot in the whole frame, outside the gate: the ball was placed.
    const bool reseed = best < 0 && candidates == 1;
    if (reseed) best = only;
    if (best < 0 && candidates > 0) ++out.gated;
    if (best >= 0) {
      out.ball = m.spots[best].at;
      // Partly hidden by a robot nearer the camera: the centre of the whole ball.
      const double f = m.spots[best].area / ball_area;
      if (f < o.occluded_below) {
        const double reach = 0.5 * std::sqrt(2.0) * lay.robot_size + lay.ball_radius + 0.01;
        for (std::size_t r = 0; r < k; ++r) {
          if (!out.robots_observed[r]) continue;
          const Vec2 to = out.robots[r].position - out.ball;
          if (to.Norm() > reach || to.Norm() <= 0.0) continue;
          out.ball = OccludedDiscCentre(out.ball, f, lay.ball_radius, to / to.Norm());
          break;
        }
      }
      out.ball_observed = true;
      if (reseed) {
        m.ball_track.Reseed(out.ball, time, 0.0);
        ++out.reseeded;
      } else {
        m.ball_track.Update(out.ball, time, 0.0);
      }
    } else {
      out.ball = m.ball_track.position;
    }
  }

  return out;
}

}  // namespace soty::vision

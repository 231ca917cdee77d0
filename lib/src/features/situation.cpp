#include "soty/features/situation.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numbers>

namespace soty {
namespace {

// Unsigned angle in [0, pi] between `direction` and the vector from `from` to `target`.
// atan2(|cross|, dot) needs no normalisation and is accurate near 0 and pi. A target on the
// robot gives 0: there is no angle to speak of (and atan2(0, -0) would give pi).
double UnsignedAngle(Vec2 direction, Vec2 from, Vec2 target) {
  const Vec2 u = target - from;
  if (u.x == 0.0 && u.y == 0.0) return 0.0;
  return std::atan2(std::abs(Cross(direction, u)), Dot(direction, u));
}

// Moving direction of a robot in R's frame: its velocity when it moves at least
// still_speed (and at all), else its heading. `heading_dir` is the unit heading vector.
Vec2 MovingDirection(Vec2 velocity, Vec2 heading_dir, double still_speed) {
  const double speed = velocity.Norm();
  if (speed > 0.0 && speed >= still_speed) return velocity;
  return heading_dir;
}

// |I - goal centre| where I is the point where the line from `from` through `ball` meets the
// goal line x = goal_x, taken only when the line heads from `from` through the ball towards
// that goal line (towards -x when towards_sign < 0, +x when > 0). The goal centre is
// (goal_x, 0), so the distance is |I.y|. Capped at `cap`, and equal to it when the line is
// parallel to the goal line or heads away from it (this also covers from == ball).
// |I.y| = |b.y + (goal_x - b.x) d.y / d.x| = |b.y d.x + (goal_x - b.x) d.y| / |d.x|; comparing
// the numerator with cap * |d.x| avoids dividing by a tiny d.x.
double InterceptDistance(Vec2 from, Vec2 ball, double goal_x, double towards_sign, double cap) {
  const Vec2 d = ball - from;
  if (!(d.x * towards_sign > 0.0)) return cap;
  const double num = std::abs(ball.y * d.x + (goal_x - ball.x) * d.y);
  const double den = std::abs(d.x);
  if (num >= cap * den) return cap;
  return num / den;
}

// The estimate of EstimateVelocity on samples first..i of a track given by accessors, so the
// offline and the online estimates share one formula and round identically.
template <typename TimeAt, typename PosAt>
Vec2 WindowVelocity(std::size_t first, std::size_t i, double window, TimeAt time_at,
                    PosAt pos_at) {
  assert(first <= i);
  assert(window > 0.0);
  if (i == first) return {};
  const double ti = time_at(i);
  const double target = ti - window;
  const Vec2 pi = pos_at(i);
  if (time_at(first) > target) {
    // The track is younger than the window: use its oldest sample.
    const double dt = ti - time_at(first);
    assert(dt > 0.0);
    return (pi - pos_at(first)) / dt;
  }
  // j: the latest sample with time <= target (binary search; times increase).
  std::size_t lo = first, hi = i;  // time_at(lo) <= target < time_at(hi)
  while (hi - lo > 1) {
    const std::size_t mid = lo + (hi - lo) / 2;
    if (time_at(mid) <= target) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const double tj = time_at(lo), tk = time_at(lo + 1);
  assert(tk > tj);
  const double a = (target - tj) / (tk - tj);
  const Vec2 pj = pos_at(lo), pk = pos_at(lo + 1);
  const Vec2 p_target = pj + (pk - pj) * a;
  return (pi - p_target) / window;
}

}  // namespace

bool SituationParams::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

Scene MirrorScene(const Scene& s) {
  Scene m;
  m.ball = -s.ball;
  m.ball_velocity = -s.ball_velocity;
  m.home = Pose{-s.home.position, WrapAngle(s.home.heading + std::numbers::pi)};
  m.home_velocity = -s.home_velocity;
  m.opponent = Pose{-s.opponent.position, WrapAngle(s.opponent.heading + std::numbers::pi)};
  m.opponent_velocity = -s.opponent_velocity;
  return m;
}

SituationVector ComputeSituation(const FieldGeometry& field, Side home_side, const Scene& scene,
                                 const SituationParams& params) {
  assert(params.IsValid(nullptr));
  // R's frame: home goal at -x. Rotating by pi negates every position and velocity exactly;
  // headings become unit vectors first, so the rotation is a negation there too.
  const double m = home_side == Side::kPosX ? -1.0 : 1.0;
  const Vec2 b = scene.ball * m;
  const Vec2 r = scene.home.position * m;
  const Vec2 o = scene.opponent.position * m;
  const Vec2 vb = scene.ball_velocity * m;
  const Vec2 vr = scene.home_velocity * m;
  const Vec2 vo = scene.opponent_velocity * m;
  const Vec2 hr = FromPolar(1.0, scene.home.heading) * m;
  const Vec2 ho = FromPolar(1.0, scene.opponent.heading) * m;

  const double half = field.HalfLength();
  const Vec2 home_goal{-half, 0.0};
  const Vec2 opp_goal{half, 0.0};
  const double cap = params.max_intercept_distance;

  SituationVector v{};
  v[kThetaBR] = UnsignedAngle(MovingDirection(vr, hr, params.still_speed), r, b);
  v[kThetaBO] = UnsignedAngle(MovingDirection(vo, ho, params.still_speed), o, b);
  v[kDBR] = Distance(b, r);
  v[kDBO] = Distance(b, o);
  v[kDBRG] = Distance(b, home_goal);
  v[kDIRG] = InterceptDistance(o, b, -half, -1.0, cap);
  v[kDBOG] = Distance(b, opp_goal);
  v[kDIOG] = InterceptDistance(r, b, half, +1.0, cap);
  v[kVB] = vb.Norm();
  v[kVO] = vo.Norm();
  return v;
}

Vec2 EstimateVelocity(std::span<const double> times, std::span<const Vec2> positions,
                      std::size_t i, double window) {
  assert(times.size() == positions.size());
  assert(i < times.size());
  return WindowVelocity(
      0, i, window, [&](std::size_t k) { return times[k]; },
      [&](std::size_t k) { return positions[k]; });
}

VelocityTracker::VelocityTracker(double window) : window_(window) { assert(window > 0.0); }

void VelocityTracker::Push(double time, Vec2 position) {
  assert(size() == 0 || time > samples_.back().first);
  samples_.emplace_back(time, position);
  // The window's start only moves forward, so a sample is no longer needed once the next one
  // is at or before the window's start.
  const double target = time - window_;
  while (samples_.size() - first_ >= 2 && samples_[first_ + 1].first <= target) ++first_;
  if (first_ >= 32 && 2 * first_ >= samples_.size()) {
    samples_.erase(samples_.begin(), samples_.begin() + static_cast<std::ptrdiff_t>(first_));
    first_ = 0;
  }
}

Vec2 VelocityTracker::Velocity() const {
  if (size() == 0) return {};
  const std::pair<double, Vec2>* s = samples_.data() + first_;
  return WindowVelocity(
      0, size() - 1, window_, [&](std::size_t k) { return s[k].first; },
      [&](std::size_t k) { return s[k].second; });
}

void VelocityTracker::Reset() {
  samples_.clear();
  first_ = 0;
}

Scene SceneFromTracks(std::span<const double> times, std::span<const Vec2> ball,
                      std::span<const Pose> home_poses, std::span<const Pose> opponent_poses,
                      std::size_t i, const SituationParams& params, std::size_t first_frame) {
  assert(ball.size() == times.size());
  assert(home_poses.size() == times.size());
  assert(opponent_poses.size() == times.size());
  assert(first_frame <= i && i < times.size());
  assert(params.IsValid(nullptr));
  const double w = params.velocity_window;
  auto time_at = [&](std::size_t k) { return times[k]; };
  Scene s;
  s.ball = ball[i];
  s.home = home_poses[i];
  s.opponent = opponent_poses[i];
  s.ball_velocity = WindowVelocity(first_frame, i, w, time_at, [&](std::size_t k) {
    return ball[k];
  });
  s.home_velocity = WindowVelocity(first_frame, i, w, time_at, [&](std::size_t k) {
    return home_poses[k].position;
  });
  s.opponent_velocity = WindowVelocity(first_frame, i, w, time_at, [&](std::size_t k) {
    return opponent_poses[k].position;
  });
  return s;
}

std::vector<SituationVector> ComputeSituationTrack(
    const FieldGeometry& field, Side home_side, std::span<const double> times,
    std::span<const Vec2> ball, std::span<const Pose> home_poses,
    std::span<const Pose> opponent_poses, std::span<const std::size_t> segment_starts,
    const SituationParams& params) {
  const std::size_t n = times.size();
  std::vector<std::size_t> starts(segment_starts.begin(), segment_starts.end());
  starts.push_back(0);
  std::sort(starts.begin(), starts.end());
  starts.erase(std::unique(starts.begin(), starts.end()), starts.end());
  std::vector<SituationVector> out;
  out.reserve(n);
  std::size_t seg = 0;  // index into starts of the latest start <= i
  for (std::size_t i = 0; i < n; ++i) {
    while (seg + 1 < starts.size() && starts[seg + 1] <= i) ++seg;
    const Scene s =
        SceneFromTracks(times, ball, home_poses, opponent_poses, i, params, starts[seg]);
    out.push_back(ComputeSituation(field, home_side, s, params));
  }
  return out;
}

void SituationParams::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty

#include "soty/link/firmware.hpp"

#include "soty/core/check.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace soty::link {

namespace {
constexpr double kPi = std::numbers::pi;
constexpr double kHalfPi = 0.5 * std::numbers::pi;
// Each sensor sees a cone: three rays, at -kConeHalf, 0, +kConeHalf.
constexpr double kConeHalf = 15.0 * kPi / 180.0;
// Whether the avoidance has turned far enough without clearing: go round anyway.
constexpr double kAvoidTurnMax = 120.0 * kPi / 180.0;

// Distance along the ray o + t * d (t >= 0), both in the frame of a square of half side h
// centred at the origin; infinity if it misses, 0 if o lies inside.
double RayToSquare(Vec2 o, Vec2 d, double h) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  const double oc[2] = {o.x, o.y};
  const double dc[2] = {d.x, d.y};
  for (int i = 0; i < 2; ++i) {
    if (std::abs(dc[i]) < 1e-12) {
      if (oc[i] < -h || oc[i] > h) return kIrNothing;
      continue;
    }
    double ta = (-h - oc[i]) / dc[i];
    double tb = (h - oc[i]) / dc[i];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return kIrNothing;
  }
  return t0;
}

double Bin(double d) {
  for (double b : kIrBins)
    if (d <= b) return b;
  return kIrNothing;
}

// Travel direction in the robot frame: 0 forwards, pi backwards.
double TravelAngle(bool backwards) { return backwards ? kPi : 0.0; }

}  // namespace

const std::array<IrSensor, kNumIrSensors> kIrLayout = {{
    {{0.5, 1.0}, kHalfPi},    // 0 left, front
    {{-0.5, 1.0}, kHalfPi},   // 1 left, rear
    {{0.5, -1.0}, -kHalfPi},  // 2 right, front
    {{-0.5, -1.0}, -kHalfPi}, // 3 right, rear
    {{1.0, 0.5}, 0.0},        // 4 front, left
    {{1.0, -0.5}, 0.0},       // 5 front, right
    {{-1.0, 0.5}, kPi},       // 6 back, left
    {{-1.0, -0.5}, kPi},      // 7 back, right
}};

IrReadings SenseIr(const Pose& self, double robot_size, std::span<const Pose> obstacles,
                   double obstacle_size) {
  IrReadings r;
  r.fill(kIrNothing);
  const double hs = 0.5 * robot_size, ho = 0.5 * obstacle_size;
  const double reach = kIrBins.back() + (hs + ho) * std::numbers::sqrt2;
  // Cone rays in the robot frame, the same for every call.
  static const auto kRays = [] {
    std::array<std::array<Vec2, 3>, kNumIrSensors> rays;
    for (int i = 0; i < kNumIrSensors; ++i)
      for (int j = 0; j < 3; ++j)
        rays[i][j] = FromPolar(1.0, kIrLayout[i].direction + (j - 1) * kConeHalf);
    return rays;
  }();
  for (const Pose& ob : obstacles) {
    const Vec2 rel = ob.position - self.position;
    if (rel.SquaredNorm() > reach * reach) continue;
    // Everything in the obstacle's frame: rotate by (self.heading - ob.heading) from the robot
    // frame, with the robot's centre at `centre`.
    const double dh = self.heading - ob.heading;
    const double c = std::cos(dh), s = std::sin(dh);
    const Vec2 centre = Rotate(-rel, -ob.heading);
    auto to_obstacle = [&](Vec2 v) { return Vec2{c * v.x - s * v.y, s * v.x + c * v.y}; };
    for (int i = 0; i < kNumIrSensors; ++i) {
      const Vec2 origin = centre + to_obstacle(kIrLayout[i].offset * hs);
      // The sensor sees nothing farther than the last bin: skip obstacles out of its reach.
      if (std::max(std::abs(origin.x), std::abs(origin.y)) > kIrBins.back() + ho) continue;
      double best = kIrNothing;
      for (const Vec2& ray : kRays[i]) best = std::min(best, RayToSquare(origin, to_obstacle(ray), ho));
      r[i] = std::min(r[i], Bin(best));
    }
  }
  return r;
}

bool FirmwareDef::IsValid(std::string* why) const {
  if (!opt::CheckAll(*this, why, "firmware: ")) return false;
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(align_tolerance < realign_angle))
    return fail("firmware: need 0 < align_tolerance < realign_angle < pi");
  if (!(near_distance >= arrive_distance))
    return fail("firmware: need 0 < arrive_distance <= near_distance");
  return true;
}

Firmware::Firmware(const FirmwareDef& def, const FieldGeometry& field, double max_wheel_speed,
                   double max_wheel_acceleration, double wheel_track)
    : def_(def),
      field_(field),
      max_wheel_speed_(max_wheel_speed),
      max_accel_(max_wheel_acceleration),
      track_(wheel_track) {
  SOTY_CHECK(max_wheel_speed > 0 && max_wheel_acceleration > 0 && wheel_track > 0,
             "wheel speed, acceleration and track must be positive");
}

double Firmware::LevelSpeed(int level) const {
  return link::LevelSpeed(level, max_wheel_speed_);
}

void Firmware::Reset() {
  has_command_ = false;
  has_pending_ = false;
  mode_ = MoveMode::kIdle;
  avoid_time_ = 0;
}

void Firmware::Receive(const link::Packet& packet) {
  const bool exit_bit = (packet[2] & link::kFlagExit) != 0;
  if (has_command_ && packet == packet_ && !exit_bit) {  // the same command: carry on
    has_pending_ = false;
    return;
  }
  if (def_.finish_moves && has_command_ && !exit_bit && mode_ != MoveMode::kIdle) {
    pending_ = packet;  // taken when the current move ends
    has_pending_ = true;
    return;
  }
  has_pending_ = false;
  const link::RobotCommand previous = command_;
  const bool had = has_command_;
  packet_ = packet;
  command_ = link::Decode(field_, packet);
  has_command_ = true;
  // A new destination with the same manner of driving continues a run or an avoidance; a
  // change of manner or the exit bit restarts the move (rotate first).
  const bool same_manner = had && previous.backwards == command_.backwards &&
                           previous.turn == command_.turn &&
                           previous.avoid_obstacles == command_.avoid_obstacles;
  StartMove(exit_bit || !same_manner);
}

void Firmware::StartMove(bool restart) {
  if (!restart && (mode_ == MoveMode::kRun || mode_ == MoveMode::kAvoidTurn ||
                   mode_ == MoveMode::kAvoidRun)) {
    run_start_ = {std::nan(""), 0.0};  // re-anchored at the next tick
    return;
  }
  mode_ = MoveMode::kRotate;
  avoid_time_ = 0;
}

WheelSpeeds Firmware::Turn(double error, double speed) const {
  // Wheel speed for turning on the spot: proportional, never faster than lets the wheels
  // brake to a stop at the target angle (the robot turns error rad while braking from s at
  // a: s^2 / (a * track)), and at least min_speed so it finishes.
  const double e = std::abs(error);
  double s = std::min({speed, def_.turn_gain * e * 0.5 * track_,
                       std::sqrt(max_accel_ * track_ * e)});
  s = std::max(s, std::min(def_.min_speed, speed));
  s = std::copysign(s, error);
  return {-s, s};
}

WheelSpeeds Firmware::Drive(double direction, double speed, double error) const {
  const double u = direction * speed;
  const double dw = def_.steer_gain * error * 0.5 * track_;
  double l = u - dw, r = u + dw;
  const double m = std::max(std::abs(l), std::abs(r));
  if (m > max_wheel_speed_) {
    l *= max_wheel_speed_ / m;
    r *= max_wheel_speed_ / m;
  }
  return {l, r};
}

WheelSpeeds Firmware::Update(const Pose& pose, const IrReadings& ir, double dt) {
  if (has_pending_ && mode_ == MoveMode::kIdle) Receive(pending_);
  if (!has_command_ || command_.velocity_level == 0) {
    mode_ = MoveMode::kIdle;
    return {};
  }
  const link::RobotCommand& c = command_;
  const double travel = TravelAngle(c.backwards);
  const double dir = c.backwards ? -1.0 : 1.0;
  const double heading = FastWrapAngle(pose.heading + travel);  // the way the robot travels
  const Vec2 to = c.destination - pose.position;
  const double dist = std::sqrt(to.SquaredNorm());
  const double error = FastWrapAngle(to.Angle() - heading);
  const double level_speed = LevelSpeed(c.velocity_level);

  // Readings of the travel face, and the closest on each side of the travel direction
  // (the sensors facing at most 90 degrees from it).
  static constexpr int kAhead[2][2] = {{4, 5}, {6, 7}};
  static constexpr int kLeft[2][3] = {{0, 1, 4}, {2, 3, 7}};
  static constexpr int kRight[2][3] = {{2, 3, 5}, {0, 1, 6}};
  const int t = c.backwards ? 1 : 0;
  const double ahead = std::min(ir[kAhead[t][0]], ir[kAhead[t][1]]);
  const double left = std::min({ir[kLeft[t][0]], ir[kLeft[t][1]], ir[kLeft[t][2]]});
  const double right = std::min({ir[kRight[t][0]], ir[kRight[t][1]], ir[kRight[t][2]]});

  if (mode_ == MoveMode::kAvoidTurn || mode_ == MoveMode::kAvoidRun) {
    avoid_time_ += dt;
    if (!c.avoid_obstacles || avoid_time_ > def_.avoid_timeout) mode_ = MoveMode::kRotate;
  }
  if (mode_ != MoveMode::kIdle && dist <= def_.arrive_distance) mode_ = MoveMode::kIdle;

  switch (mode_) {
    case MoveMode::kIdle:
      return {};
    case MoveMode::kRotate:
      if (std::abs(error) <= def_.align_tolerance) {
        if (c.turn) {
          mode_ = MoveMode::kIdle;
          return {};
        }
        mode_ = MoveMode::kRun;
        run_start_ = pose.position;
        break;  // fall through to the run below
      }
      return Turn(error, level_speed);
    case MoveMode::kAvoidTurn: {
      const double turned = std::abs(FastWrapAngle(pose.heading - avoid_start_heading_));
      if ((turned >= def_.avoid_turn_min && ahead == kIrNothing) || turned >= kAvoidTurnMax) {
        mode_ = MoveMode::kAvoidRun;
        avoid_run_start_ = pose.position;
        break;
      }
      const double s = std::max(def_.min_speed, level_speed);
      return {-avoid_sign_ * s, avoid_sign_ * s};
    }
    case MoveMode::kAvoidRun:
    case MoveMode::kRun:
      break;
  }

  if (mode_ == MoveMode::kAvoidRun) {
    if (ahead <= def_.avoid_trigger) {  // blocked again: turn further the same way
      mode_ = MoveMode::kAvoidTurn;
      avoid_start_heading_ = pose.heading;
      const double s = std::max(def_.min_speed, level_speed);
      return {-avoid_sign_ * s, avoid_sign_ * s};
    }
    if (Distance(pose.position, avoid_run_start_) >= def_.avoid_run) {
      mode_ = MoveMode::kRotate;  // past the obstacle: aim at the destination again
      return Turn(error, level_speed);
    }
    return Drive(dir, level_speed, 0.0);
  }

  // kRun.
  if (std::isnan(run_start_.x)) run_start_ = pose.position;
  const Vec2 leg = c.destination - run_start_;
  if (Dot(to, leg) <= 0.0) {  // passed the destination
    mode_ = MoveMode::kIdle;
    return {};
  }
  if (std::abs(error) > def_.realign_angle) {
    if (dist <= def_.near_distance) {  // beside or just past it: stop rather than turn round
      mode_ = MoveMode::kIdle;
      return {};
    }
    mode_ = MoveMode::kRotate;
    return Turn(error, level_speed);
  }
  if (c.avoid_obstacles && ahead <= def_.avoid_trigger && ahead + 0.5 * track_ < dist) {
    // Fig. 9: turn away from the side that reads closer (towards the destination on a tie).
    avoid_sign_ = left < right ? -1.0 : right < left ? 1.0 : (error >= 0 ? 1.0 : -1.0);
    mode_ = MoveMode::kAvoidTurn;
    avoid_start_heading_ = pose.heading;
    avoid_time_ = 0;
    const double s = std::max(def_.min_speed, level_speed);
    return {-avoid_sign_ * s, avoid_sign_ * s};
  }
  // Brake in time to stop at the destination.
  // (The wheels still roll to a stop inside arrive_distance once it cuts them.)
  const double brake = std::sqrt(2.0 * max_accel_ * dist);
  const double speed = std::min(level_speed, std::max(std::min(def_.min_speed, level_speed), brake));
  return Drive(dir, speed, error);
}

void FirmwareDef::Hash(Hasher& h) const { opt::HashAll(*this, h); }

LeagueHardware HardwareOf(const FieldGeometry& field) {
  LeagueHardware h;  // mirosot96: the paper's golf ball and robots
  if (field.name == "vss3v3") {
    h.ball_radius = 0.0215;
    h.wheel_track = 0.08;
    // FIRASim's robot brakes from 0.8 m/s to below 10% of it within 0.13 s of the command; two
    // frames of that are the link's delay, so the wheels themselves brake at about 0.72 / 0.097.
    h.max_wheel_deceleration = 7.4;
  }
  return h;
}

}  // namespace soty::link

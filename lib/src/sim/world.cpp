#include "soty/sim/world.hpp"

#include <box2d/box2d.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <deque>
#include <numbers>

#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/link/odometry.hpp"

// Box2D's profile timers, off. Box2D 2.4's b2World::Step times its phases for
// b2World::GetProfile() with b2Timer: about 24.6 wall-clock reads a physics step, 3.5 million
// in `soty-record sim --games 4 --minutes 5 --seed 7`, at 225-270 ns a read on this project's
// kvm-clock machines: a quarter of that command's CPU (docs/speed.md). Debian's libbox2d has
// no switch for them, soty never reads the profile, and the simulator must not depend on the
// wall clock. So lib sim defines b2Timer's three members as no-ops, and the dynamic linker
// binds libbox2d's calls to these definitions of the executable ahead of the library's own
// (ELF symbol preemption, the mechanism malloc replacements use; in ISO C++ terms a second
// definition of one function, which the standard leaves to the platform). They change only
// the profile's numbers (0) and the time; the physics never reads them (the golden hashes are
// the same with and without). Should a platform bind the calls inside the library (a Box2D
// linked with -Bsymbolic, or statically), the speed-up is lost and nothing else:
// World::Box2DProfileMs() then reads above 0, which tests/sim/world_test.cpp checks so that the
// loss does not go unseen.
b2Timer::b2Timer() {}
void b2Timer::Reset() {}
float b2Timer::GetMilliseconds() const { return 0.0f; }

namespace soty::sim {

namespace {

bool Finite(Vec2 v) { return std::isfinite(v.x) && std::isfinite(v.y); }

// Box2D is tuned for bodies of 0.1 to 10 units (its contact slop is 5 mm of units and its
// broad-phase margin 0.1 units); a 4 cm ball in metres would get 5 mm of allowed penetration
// and contacts with every wall segment within 10 cm. So the Box2D world runs in decimetres:
// lengths and speeds are scaled by kScale on the way in and back on the way out.
constexpr double kScale = 10.0;  // Box2D units per metre
float L(double metres) { return static_cast<float>(metres * kScale); }
b2Vec2 ToB2(Vec2 v) { return {L(v.x), L(v.y)}; }
Vec2 FromB2(const b2Vec2& v) {
  return {static_cast<double>(v.x) / kScale, static_cast<double>(v.y) / kScale};
}

// Box2D's restitution threshold is 1 m/s by default, far above the speeds of this game.
const float kRestitutionThreshold = L(0.01);  // 1 cm/s

// A robot driving at 0.5 m/s into a still ball sends it off at about 0.51 m/s.
constexpr double kVss3v3BallRobotRestitution = 0.1;

}  // namespace

bool RobotDef::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!(max_wheel_speed > 0 && max_wheel_speed <= 10))
    return fail("robot: max_wheel_speed must be in (0, 10] m/s");
  if (!(max_wheel_acceleration > 0 && max_wheel_acceleration <= 100))
    return fail("robot: max_wheel_acceleration must be in (0, 100] m/s^2");
  if (!(max_wheel_deceleration > 0 && max_wheel_deceleration <= 100))
    return fail("robot: max_wheel_deceleration must be in (0, 100] m/s^2");
  if (!(wheel_linear_speed >= 0)) return fail("robot: wheel_linear_speed must not be negative");
  if (wheel_linear_speed > 0 &&
      !(wheel_peak_speed >= wheel_linear_speed && wheel_peak_command > wheel_linear_speed &&
        wheel_peak_speed <= wheel_peak_command))
    return fail("robot: the motor's response needs wheel_linear_speed <= wheel_peak_speed <= "
                "wheel_peak_command and wheel_linear_speed < wheel_peak_command");
  if (!(mass > 0)) return fail("robot: mass must be positive");
  return true;
}

double RobotDef::Response(double command) const {
  if (!(wheel_linear_speed > 0)) return command;
  const double m = std::abs(command);
  if (m <= wheel_linear_speed) return command;
  const double f =
      std::min(1.0, (m - wheel_linear_speed) / (wheel_peak_command - wheel_linear_speed));
  return std::copysign(wheel_linear_speed + f * (wheel_peak_speed - wheel_linear_speed), command);
}

void RobotDef::ApplyPreset(const FieldGeometry& field) {
  const double top = max_wheel_speed;
  *this = Preset(field);
  max_wheel_speed = top;
}

RobotDef RobotDef::Preset(const FieldGeometry& field) {
  RobotDef r;  // mirosot96: the paper's robots
  if (field.name == "vss3v3") {
    // FIRASim's default VSS robot, measured through its vision (issue 15; docs/simulator.md).
    r.max_wheel_speed = 1.2;         // 60 rad/s: more gives nothing (the motor's peak)
    r.max_wheel_acceleration = 1.25;  // the ramp from rest: 0.02 m/s per 16 ms frame
    r.max_wheel_deceleration = link::HardwareOf(field).max_wheel_deceleration;
    r.wheel_linear_speed = 0.8;      // 40 rad/s
    r.wheel_peak_speed = 0.95;
    r.wheel_peak_command = 1.2;
  }
  return r;
}

std::string CameraNoiseProblem(double position_noise, double heading_noise) {
  auto range = [](const char* option, double v, double max, const char* unit) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "`%s` must be in [0, %g] %s (got %g)", option, max, unit, v);
    return std::string(buf);
  };
  if (!(std::isfinite(position_noise) && position_noise >= 0 && position_noise <= kMaxPositionNoise))
    return range("position_noise", position_noise, kMaxPositionNoise, "m");
  if (!(std::isfinite(heading_noise) && heading_noise >= 0 && heading_noise <= kMaxHeadingNoise))
    return range("heading_noise", heading_noise, kMaxHeadingNoise, "rad");
  return "";
}

bool WorldDef::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string f;
  if (!field.IsValid(&f)) return fail("field: " + f);
  if (!(frame_period > 0 && frame_period <= 0.1)) return fail("frame_period must be in (0, 0.1] s");
  if (!(substeps >= 1 && substeps <= 64)) return fail("substeps must be in 1..64");
  if (!(velocity_iterations >= 1 && position_iterations >= 1))
    return fail("solver iterations must be at least 1");
  if (!(ball_radius > 0 && ball_radius < 0.25 * field.goal_width))
    return fail("ball_radius must be positive and well below the goal width");
  if (!(ball_mass > 0)) return fail("ball_mass must be positive");
  if (!(ball_rolling_drag >= 0 && ball_linear_damping >= 0))
    return fail("ball drag and damping must not be negative");
  if (!(ball_restitution >= 0 && ball_restitution <= 1 && ball_robot_restitution >= 0 &&
        ball_robot_restitution <= 1))
    return fail("ball_restitution and ball_robot_restitution must be in [0, 1]");
  if (!(ball_sliding_deceleration >= 0 && ball_sliding_deceleration <= 100))
    return fail("ball_sliding_deceleration must be in [0, 100] m/s^2");
  if (!(ball_roll_fraction > 0 && ball_roll_fraction <= 1))
    return fail("ball_roll_fraction must be in (0, 1]");
  if (!(ball_friction >= 0 && robot_friction >= 0)) return fail("friction must not be negative");
  if (!(robot_size > 0 && robot_size < 0.5 * field.width))
    return fail("robot_size must be positive and fit the field");
  // FIRASim's robot has its 0.08 m track on a 0.075 m body (the wheels stand out a little).
  if (!(wheel_track > 0 && wheel_track <= 1.5 * robot_size))
    return fail("wheel_track must be in (0, 1.5 robot_size]");
  if (!(turn_efficiency > 0 && turn_efficiency <= 1))
    return fail("turn_efficiency must be in (0, 1]");
  if (!(command_delay >= 0 && command_delay <= 1)) return fail("command_delay must be in [0, 1] s");
  if (!(std::abs(encoder_mismatch) <= 0.2)) return fail("encoder_mismatch must be in [-0.2, 0.2]");
  if (const std::string p = CameraNoiseProblem(position_noise, heading_noise); !p.empty())
    return fail(p);
  if (!sensing.IsValid(&f)) return fail(f);
  if (!firmware.IsValid(&f)) return fail(f);
  return true;
}

int WorldDef::CommandDelayFrames() const {
  return static_cast<int>(std::lround(command_delay / frame_period));
}

void WorldDef::ApplyPreset(const FieldGeometry& f) {
  const WorldDef keep = *this;
  *this = WorldDef{};  // mirosot96: the paper's ball, robots and walls, no link delay
  field = f;
  const link::LeagueHardware hw = link::HardwareOf(f);
  ball_radius = hw.ball_radius;
  robot_size = hw.robot_size;
  wheel_track = hw.wheel_track;
  if (f.name == "vss3v3") {
    // FIRASim's 3v3 defaults, measured through its vision (issue 15; docs/simulator.md).
    ball_rolling_drag = 0.075;        // 0.705 to 0.618 m/s over 1.15 s
    ball_linear_damping = 0.0;
    ball_restitution = 0.32;          // 0.75 m/s in, 0.24 m/s out
    ball_robot_restitution = kVss3v3BallRobotRestitution;
    ball_sliding_deceleration = 4.0;  // 1.0 m/s to 0.70 m/s well within 0.1 s
    ball_roll_fraction = 0.70;
    turn_efficiency = 0.94;           // 4.7 rad/s where the track gives 5.0
    command_delay = 2.0 / 60.0;       // about 34 ms from a command to the vision frame showing it
  }
  frame_period = keep.frame_period;
  substeps = keep.substeps;
  velocity_iterations = keep.velocity_iterations;
  position_iterations = keep.position_iterations;
  position_noise = keep.position_noise;
  heading_noise = keep.heading_noise;
  seed = keep.seed;
  sensing = keep.sensing;
  firmware = keep.firmware;
}

WorldDef WorldDef::Preset(const FieldGeometry& field) {
  WorldDef d;
  d.ApplyPreset(field);
  return d;
}

struct World::Impl {
  // Box2D mixes two fixtures' restitutions by their maximum; the ball's against a robot is
  // set here per contact, its fixture carries the walls' value.
  class BallContacts : public b2ContactListener {
   public:
    BallContacts(const b2Body* ball, float robot_restitution)
        : ball_(ball), robot_restitution_(robot_restitution) {}
    void PreSolve(b2Contact* contact, const b2Manifold*) override {
      const b2Body* a = contact->GetFixtureA()->GetBody();
      const b2Body* b = contact->GetFixtureB()->GetBody();
      if (a != ball_ && b != ball_) return;
      const b2Body* other = a == ball_ ? b : a;
      if (other->GetType() == b2_dynamicBody) contact->SetRestitution(robot_restitution_);
    }

   private:
    const b2Body* ball_;
    float robot_restitution_;
  };

  // A command in the radio link (WorldDef::command_delay).
  struct Pending {
    std::int64_t due = 0;  // frame whose StepFrame applies it
    int robot = 0;
    bool is_override = false;
    link::Packet packet{};
    std::optional<link::WheelSpeeds> wheels;
  };

  struct Robot {
    RobotSpec spec;
    b2Body* body = nullptr;
    link::Firmware firmware;
    std::optional<link::WheelSpeeds> override_targets;
    link::WheelSpeeds wheels;  // m/s, after acceleration limits
    link::IrReadings ir{};
    Pose odometry;       // the firmware's dead reckoning (WorldDef::encoder_pose)
  };

  WorldDef def;
  // unique_ptr so the b2World's address stays fixed (bodies point to it) when World moves.
  std::unique_ptr<b2World> world;
  b2Body* ball = nullptr;
  std::vector<Robot> robots;
  std::vector<Pose> scratch_poses;
  std::int64_t frame = 0;
  bool held = false;
  std::int64_t ball_rescues = 0;
  std::vector<Vec2> outline;
  Rng rng;
  std::unique_ptr<BallContacts> contacts;
  std::deque<Pending> link;
  double ball_slide_until = 0.0;  // m/s: sliding while faster than this (0: rolling)

  explicit Impl(const WorldDef& d) : def(d), world(std::make_unique<b2World>(b2Vec2(0, 0))),
                                     rng(d.seed) {
    world->SetAllowSleeping(true);
    // No time-of-impact sub-stepping: at the default step nothing moves more than half its
    // own size per step (ball 3 m/s: 1.25 cm of its 2.1 cm radius), and TOI would cost half the
    // step time. KeepBallInside() is the safety net.
    world->SetContinuousPhysics(false);
    BuildWalls();
    BuildBall();
    contacts = std::make_unique<BallContacts>(ball, static_cast<float>(def.ball_robot_restitution));
    world->SetContactListener(contacts.get());
  }

  void BuildWalls() {
    b2BodyDef bd;
    bd.type = b2_staticBody;
    b2Body* walls = world->CreateBody(&bd);
    // Box2D chains collide on the right of each edge: run the counter-clockwise outline
    // backwards so the walls face the inside of the field.
    outline = def.field.Outline();
    std::vector<b2Vec2> v;
    v.reserve(outline.size());
    for (auto it = outline.rbegin(); it != outline.rend(); ++it) v.push_back(ToB2(*it));
    b2ChainShape chain;
    chain.CreateLoop(v.data(), static_cast<int32>(v.size()));
    b2FixtureDef fd;
    fd.shape = &chain;
    fd.friction = static_cast<float>(def.robot_friction);
    fd.restitution = 0.0f;
    fd.restitutionThreshold = kRestitutionThreshold;
    walls->CreateFixture(&fd);
  }

  void BuildBall() {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    bd.position.Set(0, 0);
    bd.linearDamping = static_cast<float>(def.ball_linear_damping);
    // A top-down disc has no rolling: without fixed rotation, contact friction would spin it
    // up and the spin would throw it sideways at the next contact, which a real ball does not.
    bd.fixedRotation = true;
    ball = world->CreateBody(&bd);
    b2CircleShape circle;
    circle.m_radius = L(def.ball_radius);
    b2FixtureDef fd;
    fd.shape = &circle;
    const double area = std::numbers::pi * def.ball_radius * def.ball_radius * kScale * kScale;
    fd.density = static_cast<float>(def.ball_mass / area);
    fd.friction = static_cast<float>(def.ball_friction);
    fd.restitution = static_cast<float>(def.ball_restitution);
    fd.restitutionThreshold = kRestitutionThreshold;
    ball->CreateFixture(&fd);
  }

  void AddRobot(const RobotSpec& spec, int index) {
    b2BodyDef bd;
    bd.type = b2_dynamicBody;
    // Parked apart until the referee places them.
    bd.position = ToB2({-0.25 + 0.5 * (index % 2), 0.1 * (index / 2)});
    b2Body* body = world->CreateBody(&bd);
    b2PolygonShape box;
    const float h = L(0.5 * def.robot_size);
    box.SetAsBox(h, h);
    b2FixtureDef fd;
    fd.shape = &box;
    fd.density = static_cast<float>(spec.def.mass / (def.robot_size * def.robot_size * kScale * kScale));
    fd.friction = static_cast<float>(def.robot_friction);
    fd.restitution = 0.0f;
    fd.restitutionThreshold = kRestitutionThreshold;
    body->CreateFixture(&fd);
    robots.push_back(Robot{spec, body,
                           link::Firmware(def.firmware, def.field, spec.def.max_wheel_speed,
                                    spec.def.max_wheel_deceleration, def.wheel_track),
                           std::nullopt, link::WheelSpeeds{}, link::IrReadings{}, Pose{}});
    robots.back().ir.fill(link::kIrNothing);
    robots.back().odometry = PoseOf(body);
  }

  Pose PoseOf(const b2Body* b) const {
    return {FromB2(b->GetPosition()), FastWrapAngle(static_cast<double>(b->GetAngle()))};
  }

  void SenseAll() {
    if (robots.size() < 2) {
      for (Robot& r : robots) r.ir.fill(link::kIrNothing);
      return;
    }
    for (std::size_t k = 0; k < robots.size(); ++k) {
      // Only a robot whose firmware may act on the readings needs them (a saving of a few
      // per cent of the frame); ReadIr() still answers for any robot.
      const link::Firmware& fw = robots[k].firmware;
      if (!fw.has_command() || !fw.command().avoid_obstacles || robots[k].override_targets) {
        robots[k].ir.fill(link::kIrNothing);
        continue;
      }
      scratch_poses.clear();
      for (std::size_t j = 0; j < robots.size(); ++j)
        if (j != k && robots[j].body->IsEnabled()) scratch_poses.push_back(PoseOf(robots[j].body));
      robots[k].ir = link::SenseIr(PoseOf(robots[k].body), def.robot_size, scratch_poses,
                             def.robot_size);
    }
  }

  // Drive one robot for one physics step of h seconds: wheel targets from the firmware (or
  // the override), acceleration-limited from the wheel speeds the body actually has now
  // (so a robot blocked by a wall has stalled wheels), then the body's velocity set to what
  // the wheels give, with the sideways component removed (tracks do not skid).
  void DriveRobot(Robot& r, double h) {
    b2Body* b = r.body;
    const b2Rot& q = b->GetTransform().q;
    const Vec2 fwd{static_cast<double>(q.c), static_cast<double>(q.s)};
    const Vec2 v = FromB2(b->GetLinearVelocity());
    const double w = static_cast<double>(b->GetAngularVelocity());
    const double track = def.wheel_track;
    const double u = Dot(v, fwd);
    const double ww = w / def.turn_efficiency;  // the wheels' difference behind the turn
    link::WheelSpeeds now{u - 0.5 * ww * track, u + 0.5 * ww * track};
    if (def.encoder_pose) {
      // The encoders count the wheels' turning over the last step, and the wheels turned with
      // the body (the speeds `now`: a robot a wall or a shove stopped had its wheels stopped
      // with it, as the drive below assumes), the turn seen through the slip and the
      // mismatched encoder, the same robot on both teams (WorldDef::encoder_mismatch).
      r.odometry =
          link::DeadReckon(r.odometry, now.left, now.right, h, track, def.encoder_mismatch);
    }
    link::WheelSpeeds target;
    if (held) {
      target = {};
    } else if (r.override_targets) {
      target = *r.override_targets;
    } else {
      target = r.firmware.Update(def.encoder_pose ? r.odometry : PoseOf(b), r.ir, h);
    }
    const RobotDef& rd = r.spec.def;
    const double vmax = rd.max_wheel_speed;
    // The wheels' difference (turning) gets the acceleration budget first, their mean
    // (forward speed) what is left, so no wheel changes faster than the limit and a robot
    // that stops turning does so at once instead of swerving while it speeds up.
    const double tl = rd.Response(std::clamp(target.left, -vmax, vmax));
    const double tr = rd.Response(std::clamp(target.right, -vmax, vmax));
    // Slowing down (the wheels' speeds shrink) may use the braking limit.
    const bool braking =
        std::abs(tl) + std::abs(tr) < std::abs(now.left) + std::abs(now.right);
    const double dv = (braking ? rd.max_wheel_deceleration : rd.max_wheel_acceleration) * h;
    const double dd = std::clamp((tr - tl) - (now.right - now.left), -2.0 * dv, 2.0 * dv);
    const double rest = dv - 0.5 * std::abs(dd);
    const double du = std::clamp(0.5 * (tl + tr) - 0.5 * (now.left + now.right), -rest, rest);
    const double dl = du - 0.5 * dd, dr = du + 0.5 * dd;
    r.wheels = {now.left + dl, now.right + dr};
    const double nu = 0.5 * (r.wheels.left + r.wheels.right);
    const double nw = (r.wheels.right - r.wheels.left) / track * def.turn_efficiency;
    // Along the mid-step heading, so that constant wheel speeds trace the exact arc. The
    // half-step turn d is small (|d| < 0.2 rad): fourth-order series for its cosine and sine.
    const double d = 0.5 * nw * h, d2 = d * d;
    const double cd = 1.0 - 0.5 * d2 * (1.0 - d2 / 12.0), sd = d * (1.0 - d2 / 6.0);
    const Vec2 mid{cd * fwd.x - sd * fwd.y, sd * fwd.x + cd * fwd.y};
    b->SetLinearVelocity(ToB2(mid * nu));
    b->SetAngularVelocity(static_cast<float>(nw));
  }

  void BallDrag(double h) {
    const Vec2 v = FromB2(ball->GetLinearVelocity());
    const double s = std::sqrt(v.SquaredNorm());  // std::hypot costs more than the step here
    if (s <= 0.0) {
      ball_slide_until = 0.0;
      return;
    }
    double ns;
    if (ball_slide_until > 0.0 && s > ball_slide_until) {
      ns = std::max(ball_slide_until, s - def.ball_sliding_deceleration * h);
      if (ns <= ball_slide_until) ball_slide_until = 0.0;  // rolling from here
    } else {
      ball_slide_until = 0.0;
      ns = std::max(0.0, s - def.ball_rolling_drag * h);
    }
    ball->SetLinearVelocity(ToB2(v * (ns / s)));
  }

  // Without continuous collision a very fast ball could in principle cross a wall within one
  // step. If its centre ever ends outside the walls' outline, it goes back to where it was at
  // the start of the frame, stopped (counted in ball_rescues; not seen with the defaults).
  void KeepBallInside(Vec2 before) {
    const Vec2 p = FromB2(ball->GetPosition());
    bool inside = false;  // crossing-number test against the outline
    for (std::size_t i = 0, j = outline.size() - 1; i < outline.size(); j = i++) {
      const Vec2 a = outline[i], c = outline[j];
      if ((a.y > p.y) != (c.y > p.y) && p.x < (c.x - a.x) * (p.y - a.y) / (c.y - a.y) + a.x)
        inside = !inside;
    }
    if (inside) return;
    ball->SetTransform(ToB2(before), 0.0f);
    ball->SetLinearVelocity(b2Vec2(0, 0));
    ++ball_rescues;
  }

  void Deliver(int k, bool is_override, const link::Packet& packet,
               std::optional<link::WheelSpeeds> wheels) {
    if (is_override)
      robots.at(k).override_targets = wheels;
    else
      robots.at(k).firmware.Receive(packet);
  }

  void Queue(int k, bool is_override, const link::Packet& packet,
             std::optional<link::WheelSpeeds> wheels) {
    (void)robots.at(k);  // a bad index fails now, not when the command arrives
    const int delay = def.CommandDelayFrames();
    if (delay == 0) {
      Deliver(k, is_override, packet, wheels);
      return;
    }
    link.push_back({frame + delay, k, is_override, packet, wheels});
  }

  void StepFrame() {
    const double h = def.PhysicsStep();
    const Vec2 ball_before = FromB2(ball->GetPosition());
    while (!link.empty() && link.front().due <= frame) {
      const Pending& p = link.front();
      Deliver(p.robot, p.is_override, p.packet, p.wheels);
      link.pop_front();
    }
    SenseAll();
    for (int i = 0; i < def.substeps; ++i) {
      for (Robot& r : robots) DriveRobot(r, h);
      BallDrag(h);
      world->Step(static_cast<float>(h), def.velocity_iterations, def.position_iterations);
    }
    KeepBallInside(ball_before);
    ++frame;
  }
};

World::World(const WorldDef& def, std::vector<RobotSpec> robots, bool reverse_body_order) {
  std::string why;
  if (!def.IsValid(&why)) throw UsageError("world: " + why);
  for (const RobotSpec& r : robots) {
    if (!r.def.IsValid(&why)) throw UsageError("world: " + why);
    if (r.team < 0 || r.team > 1) throw UsageError("world: robot team must be 0 or 1");
  }
  impl_ = std::make_unique<Impl>(def);
  if (reverse_body_order) {
    for (std::size_t k = robots.size(); k-- > 0;) impl_->AddRobot(robots[k], static_cast<int>(k));
    std::reverse(impl_->robots.begin(), impl_->robots.end());  // robot k stays robots[k]
  } else {
    for (std::size_t k = 0; k < robots.size(); ++k) impl_->AddRobot(robots[k], static_cast<int>(k));
  }
}

World::~World() = default;
World::World(World&&) noexcept = default;
World& World::operator=(World&&) noexcept = default;

const WorldDef& World::def() const { return impl_->def; }
int World::num_robots() const { return static_cast<int>(impl_->robots.size()); }
const RobotSpec& World::robot_spec(int k) const { return impl_->robots.at(k).spec; }
std::int64_t World::frame() const { return impl_->frame; }
double World::time() const { return static_cast<double>(impl_->frame) * impl_->def.frame_period; }

void World::Send(int k, const link::Packet& packet) { impl_->Queue(k, false, packet, {}); }
void World::OverrideWheels(int k, std::optional<link::WheelSpeeds> targets) {
  if (targets && !(std::isfinite(targets->left) && std::isfinite(targets->right))) {
    throw UsageError("world: OverrideWheels: wheel targets must be finite");
  }
  impl_->Queue(k, true, {}, targets);
}
void World::StepFrame() { impl_->StepFrame(); }
double World::Box2DProfileMs() const {
  const b2Profile& p = impl_->world->GetProfile();
  return static_cast<double>(p.step) + p.collide + p.solve + p.solveInit + p.solveVelocity +
         p.solvePosition + p.broadphase + p.solveTOI;
}

Vec2 World::ball() const { return FromB2(impl_->ball->GetPosition()); }
Vec2 World::ball_velocity() const { return FromB2(impl_->ball->GetLinearVelocity()); }
Pose World::robot(int k) const { return impl_->PoseOf(impl_->robots.at(k).body); }
Vec2 World::robot_velocity(int k) const {
  return FromB2(impl_->robots.at(k).body->GetLinearVelocity());
}
double World::robot_angular_velocity(int k) const {
  return static_cast<double>(impl_->robots.at(k).body->GetAngularVelocity());
}
link::WheelSpeeds World::wheels(int k) const { return impl_->robots.at(k).wheels; }
const link::Firmware& World::firmware(int k) const { return impl_->robots.at(k).firmware; }
Pose World::odometry(int k) const {
  const auto& r = impl_->robots.at(k);
  return impl_->def.encoder_pose ? r.odometry : impl_->PoseOf(r.body);
}

link::IrReadings World::ReadIr(int k) const {
  std::vector<Pose> others;
  for (int j = 0; j < num_robots(); ++j)
    if (j != k && robot_enabled(j)) others.push_back(robot(j));
  return link::SenseIr(robot(k), impl_->def.robot_size, others, impl_->def.robot_size);
}

bool World::RobotsTouching(int a, int b) const {
  const b2Body* other = impl_->robots.at(b).body;
  for (const b2ContactEdge* e = impl_->robots.at(a).body->GetContactList(); e; e = e->next)
    if (e->other == other && e->contact->IsTouching()) return true;
  return false;
}

void World::Observe(Snapshot* out) {
  Impl& m = *impl_;
  out->time = time();
  out->ball = ball();
  out->robots.resize(m.robots.size());
  for (std::size_t k = 0; k < m.robots.size(); ++k) out->robots[k] = m.PoseOf(m.robots[k].body);
  if (m.def.position_noise > 0) {
    const double s = m.def.position_noise;
    out->ball.x += Normal(m.rng, 0, s);
    out->ball.y += Normal(m.rng, 0, s);
    for (Pose& p : out->robots) {
      p.position.x += Normal(m.rng, 0, s);
      p.position.y += Normal(m.rng, 0, s);
    }
  }
  if (m.def.heading_noise > 0)
    for (Pose& p : out->robots) p.heading = WrapAngle(p.heading + Normal(m.rng, 0, m.def.heading_noise));
}

void World::PlaceBall(Vec2 position, Vec2 velocity) {
  if (!Finite(position) || !Finite(velocity)) {
    throw UsageError("world: PlaceBall: position and velocity must be finite");
  }
  b2Body* b = impl_->ball;
  b->SetTransform(ToB2(position), 0.0f);
  b->SetLinearVelocity(ToB2(velocity));
  b->SetAngularVelocity(0.0f);
  b->SetAwake(true);
  // Set moving without spin: it slides until it rolls (WorldDef::ball_sliding_deceleration).
  const double s = velocity.Norm();
  impl_->ball_slide_until =
      impl_->def.ball_sliding_deceleration > 0 && s > 0 ? impl_->def.ball_roll_fraction * s : 0.0;
}

void World::PlaceRobot(int k, const Pose& pose) {
  if (!Finite(pose.position) || !std::isfinite(pose.heading)) {
    throw UsageError("world: PlaceRobot: pose must be finite");
  }
  Impl::Robot& r = impl_->robots.at(k);
  r.body->SetTransform(ToB2(pose.position), static_cast<float>(pose.heading));
  r.body->SetLinearVelocity(b2Vec2(0, 0));
  r.body->SetAngularVelocity(0.0f);
  r.body->SetAwake(true);
  r.wheels = {};
  r.odometry = pose;
  r.firmware.Reset();
}

void World::SetRobotEnabled(int k, bool enabled) { impl_->robots.at(k).body->SetEnabled(enabled); }
bool World::robot_enabled(int k) const { return impl_->robots.at(k).body->IsEnabled(); }

void World::SetHeld(bool held) { impl_->held = held; }
bool World::held() const { return impl_->held; }
std::int64_t World::ball_rescues() const { return impl_->ball_rescues; }

void RobotDef::Hash(Hasher& h) const { opt::HashAll(*this, h); }

void WorldDef::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty::sim

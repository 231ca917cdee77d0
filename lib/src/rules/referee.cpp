#include "soty/rules/referee.hpp"

#include <cassert>
#include <cmath>
#include <numbers>

#include "soty/core/error.hpp"

namespace soty::rules {

bool RefereeDef::IsValid(std::string* why) const { return opt::CheckAll(*this, why, "referee: "); }

Hands::~Hands() = default;

Referee::Referee(const RefereeDef& def, const PitchDef& pitch, std::array<Side, 2> sides)
    : def_(def), pitch_(pitch), sides_(sides), rng_(def.seed) {
  std::string why;
  if (!def.IsValid(&why)) throw UsageError(why);
  if (sides[0] == sides[1]) throw UsageError("referee: the two teams must defend different goals");
  if (!(pitch.frame_period > 0)) throw UsageError("referee: frame_period must be positive");
  // Room for the robot's corner (half diagonal) and the jitter.
  const double min_gap = 0.5 * std::numbers::sqrt2 * pitch.robot_size + pitch.ball_radius +
                         std::numbers::sqrt2 * def.placement_jitter;
  if (def.kickoff_distance <= min_gap || def.free_ball_distance <= min_gap)
    throw UsageError("referee: placement distances must keep robots clear of the ball");
  spots_ = FreeBallSpots(pitch.field);
  crowd_frames_ = std::max<std::int64_t>(1, std::llround(def.crowd_time / pitch.frame_period));
  goal_kick_frames_ =
      std::max<std::int64_t>(1, std::llround(def.goal_kick_time / pitch.frame_period));
  num_frames_ = std::max<std::int64_t>(1, std::llround(def.duration / pitch.frame_period));
  pause_frames_ = std::llround(def.restart_pause / pitch.frame_period);
  stuck_frames_ = std::max<std::int64_t>(1, std::llround(def.stuck_time / pitch.frame_period));
}

Pose Referee::Jitter(const Pose& p) const {
  if (def_.placement_jitter <= 0 && def_.heading_jitter <= 0) return p;
  const double j = def_.placement_jitter, h = def_.heading_jitter;
  const double dx = Uniform(rng_, -j, j), dy = Uniform(rng_, -j, j), dh = Uniform(rng_, -h, h);
  return {{p.position.x + dx, p.position.y + dy}, WrapAngle(p.heading + dh)};
}

PlacementGeometry PlacementGeometryOf(const RefereeDef& def, double robot_size) {
  PlacementGeometry g;
  g.kickoff_distance = def.kickoff_distance;
  g.free_ball_distance = def.free_ball_distance;
  g.robot_size = robot_size;
  return g;
}

PlacementGeometry Referee::placement_geometry() const {
  return PlacementGeometryOf(def_, pitch_.robot_size);
}

Placement Referee::Place(const PitchState& state, Hands& hands, const Restart& restart,
                         Vec2 where) const {
  const FieldGeometry& f = pitch_.field;
  const int n = static_cast<int>(state.robots.size());
  Placement p;
  if (restart.kind == RestartKind::kKickoff && def_.solo_scatter && present_[0] != present_[1]) {
    // Solo: ball and robot at random spots, so that a restart is not a free shot.
    const double ax = f.HalfLength() - def_.solo_margin, ay = 0.5 * f.width - def_.solo_margin;
    const Vec2 ball{Uniform(rng_, -ax, ax), Uniform(rng_, -ay, ay)};
    p.ball = ball;
    hands.PlaceBall(ball);
    for (int k = 0; k < n; ++k) {
      Vec2 q{Uniform(rng_, -ax, ax), Uniform(rng_, -ay, ay)};
      for (int tries = 0; tries < 64 && Distance(q, ball) < def_.solo_min_gap; ++tries)
        q = {Uniform(rng_, -ax, ax), Uniform(rng_, -ay, ay)};
      if (Distance(q, ball) < def_.solo_min_gap)  // cannot happen on a real field; be safe
        q = {ball.x > 0.0 ? ball.x - def_.solo_min_gap : ball.x + def_.solo_min_gap, ball.y};
      p.robots.push_back({q, Uniform(rng_, -std::numbers::pi, std::numbers::pi)});
      hands.PlaceRobot(k, p.robots.back());
    }
    return p;
  }
  p = PlaceRestart(f, sides_, state.slots, restart, where, placement_geometry());
  hands.PlaceBall(p.ball);
  for (int k = 0; k < n; ++k) {
    Pose& q = p.robots[static_cast<std::size_t>(k)];
    q = Jitter(q);
    hands.PlaceRobot(k, q);
  }
  return p;
}

Placement Referee::PlaceKickoff(const PitchState& state, Hands& hands, int kicker) const {
  return Place(state, hands, {RestartKind::kKickoff, kicker}, state.ball);
}

Placement Referee::PlaceFreeBall(const PitchState& state, Hands& hands, Vec2 ball) const {
  return Place(state, hands, {RestartKind::kFreeBall, -1}, ball);
}

std::optional<Restart> Referee::CallFoul(const PitchState& state) {
  const FieldGeometry& field = pitch_.field;
  const Vec2 b = state.ball;
  std::array<int, 2> in_goal_area{}, in_penalty_area{};
  for (std::size_t k = 0; k < state.robots.size(); ++k) {
    const auto t = static_cast<std::size_t>(state.slots[k].team);
    const Vec2 p = state.robots[k].position;
    if (field.InGoalArea(sides_[t], p)) ++in_goal_area[t];
    if (field.InPenaltyArea(sides_[t], p)) ++in_penalty_area[t];
  }
  std::optional<Restart> foul;
  for (int d = 0; d < 2; ++d) {
    const auto du = static_cast<std::size_t>(d);
    const bool ball_in_area = field.InGoalArea(sides_[du], b);
    ball_in_area_[du] = ball_in_area ? ball_in_area_[du] + 1 : 0;
    crowded_[du] =
        in_penalty_area[du] >= FieldGeometry::kPenaltyAreaFoulRobots ? crowded_[du] + 1 : 0;
    if (foul) continue;
    if (ball_in_area && in_goal_area[du] >= FieldGeometry::kGoalAreaFoulRobots)
      foul = Restart{RestartKind::kPenaltyKick, 1 - d};
    else if (crowded_[du] >= crowd_frames_)
      foul = Restart{RestartKind::kFreeKick, 1 - d};
    else if (ball_in_area_[du] >= goal_kick_frames_)
      foul = Restart{RestartKind::kGoalKick, d};
  }
  return foul;
}

void Referee::Update(const PitchState& state, Hands& hands) {
  if (finished_) return;
  if (state.slots.size() != state.robots.size())
    throw UsageError("referee: the state has " + std::to_string(state.robots.size()) +
                     " robots and " + std::to_string(state.slots.size()) + " slots");
  if (!started_) start_frame_ = state.frame;
  const std::int64_t f = state.frame - start_frame_;
  // The ball as the referee last knows it: the state's, or where it has just placed it.
  Vec2 ball = state.ball;
  if (!started_) {
    started_ = true;
    bool present[2] = {false, false};
    for (const RobotSlot& s : state.slots) present[s.team] = true;
    present_ = {present[0], present[1]};
    pending_ = Pending::kKickoff;
    pending_kicker_ = present_[def_.first_kickoff_team] ? def_.first_kickoff_team
                                                        : 1 - def_.first_kickoff_team;
  }
  if (pending_ != Pending::kNone) {
    if (pending_ == Pending::kKickoff) {
      ball = PlaceKickoff(state, hands, pending_kicker_).ball;
      events_.push_back({f, EventKind::kKickoff, pending_kicker_});
      state_ = PlayState::kKickoff;
      restart_ = Restart{RestartKind::kKickoff, pending_kicker_};
    } else if (pending_ == Pending::kFreeBall) {
      ball = PlaceFreeBall(state, hands, state.ball).ball;
      events_.push_back({f, EventKind::kFreeBall, -1});
      state_ = PlayState::kFreeBall;
      restart_ = Restart{RestartKind::kFreeBall, -1};
    } else {
      ball = Place(state, hands, pending_foul_, state.ball).ball;
      events_.push_back({f, EventOf(pending_foul_.kind), pending_foul_.team});
      state_ = PlayState::kFreeBall;
      restart_ = pending_foul_;
    }
    crowded_ = {};
    ball_in_area_ = {};
    pending_ = Pending::kNone;
    hold_until_ = f + pause_frames_;
    hands.SetHeld(true);
  }
  if (state_ != PlayState::kPlay && pending_ == Pending::kNone && f >= hold_until_) {
    state_ = PlayState::kPlay;
    restart_.reset();
    hands.SetHeld(false);
    anchor_ = ball;
    anchor_frame_ = f;
  } else if (state_ == PlayState::kPlay) {
    const FieldGeometry& field = pitch_.field;
    const Vec2 b = state.ball;
    if (std::abs(b.x) >= field.HalfLength() + pitch_.ball_radius &&
        std::abs(b.y) <= 0.5 * field.goal_width) {
      const Side goal = b.x > 0 ? Side::kPosX : Side::kNegX;
      const int conceding = sides_[0] == goal ? 0 : 1;
      const int scorer = 1 - conceding;
      ++score_[scorer];
      events_.push_back({f, EventKind::kGoal, scorer});
      pending_ = Pending::kKickoff;
      pending_kicker_ = present_[conceding] ? conceding : scorer;
      state_ = PlayState::kKickoff;
      hands.SetHeld(true);
    } else if (const std::optional<Restart> foul =
                   def_.fouls && present_[0] && present_[1] ? CallFoul(state) : std::nullopt) {
      pending_ = Pending::kFoul;
      pending_foul_ = *foul;
      state_ = PlayState::kFreeBall;
      hands.SetHeld(true);
    } else if ((b - anchor_).SquaredNorm() > def_.stuck_radius * def_.stuck_radius) {
      anchor_ = b;
      anchor_frame_ = f;
    } else if (f - anchor_frame_ >= stuck_frames_) {
      pending_ = Pending::kFreeBall;
      state_ = PlayState::kFreeBall;
      hands.SetHeld(true);
    }
  }
  if (f >= num_frames_ - 1) {
    events_.push_back({f, EventKind::kEnd, -1});
    finished_ = true;
  }
}

void RefereeDef::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty::rules

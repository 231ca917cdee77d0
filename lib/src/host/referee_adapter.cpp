#include "host/referee_adapter.hpp"

#include "soty/rules/placement.hpp"

namespace soty::host {

namespace {

// Frames the self-referee's placement is sent again after the first, in case one is lost.
constexpr int kPlacementRepeats = 3;
// Frames between repeats of the self-referee's current decision on referee_out (0.5 s).
constexpr int kRefereeRepeatFrames = 30;

// The free ball's `where` for rules::PlaceRestart when the league's referee names a quadrant
// (1 is +x,+y, then counter-clockwise): that quadrant's spot (FreeBallSpots is (-,-), (+,-),
// (+,+), (-,+)); without one, where the ball is.
Vec2 FreeBallWhere(const FieldGeometry& field, int quadrant, Vec2 ball) {
  if (quadrant < 1 || quadrant > 4) return ball;
  static constexpr std::array<int, 4> kSpotOfQuadrant = {2, 3, 0, 1};
  return rules::FreeBallSpots(
      field)[static_cast<std::size_t>(kSpotOfQuadrant[static_cast<std::size_t>(quadrant - 1)])];
}

// The league's name (VSSRef) of a restart soty's referee called.
net::Foul ForeignFoul(EventKind kind) {
  switch (kind) {
    case EventKind::kKickoff:
      return net::Foul::kKickoff;
    case EventKind::kPenaltyKick:
      return net::Foul::kPenaltyKick;
    case EventKind::kFreeKick:
      return net::Foul::kFreeKick;
    case EventKind::kGoalKick:
      return net::Foul::kGoalKick;
    default:
      return net::Foul::kFreeBall;
  }
}

}  // namespace

// soty's referee's hands in the live host: it keeps what was placed (the placement goes out as
// a Replacement to the simulator, or to a person) and whether the robots are held.
struct RefereeAdapter::Hands final : rules::Hands {
  bool placed = false;  // a placement in this frame
  Vec2 ball;            // metres, where the ball was placed
  std::vector<Pose> robots;
  bool held = false;
  void PlaceBall(Vec2 position) override {
    placed = true;
    ball = position;
  }
  void PlaceRobot(int k, const Pose& pose) override {
    placed = true;
    robots.at(static_cast<std::size_t>(k)) = pose;
  }
  void SetHeld(bool h) override { held = h; }
};

RefereeAdapter::RefereeAdapter(const HostOptions& options, HostCounters& counters)
    : o_(options), counters_(counters), hands_(std::make_unique<Hands>()) {
  held_ = o_.referee.has_value() || o_.self_referee;  // only GAME_ON (or the referee) allows play
  if (o_.referee) state_ = PlayState::kKickoff;
}

RefereeAdapter::~RefereeAdapter() = default;

int RefereeAdapter::TeamOfColour(net::TeamColor c) const {
  const bool yellow = c == net::TeamColor::kYellow;
  return yellow == o_.yellow ? 0 : 1;
}

net::TeamColor RefereeAdapter::ColourOfTeam(int team) const {
  const bool yellow = team == 0 ? o_.yellow : !o_.yellow;
  return yellow ? net::TeamColor::kYellow : net::TeamColor::kBlue;
}

std::array<int, 2> RefereeAdapter::score() const {
  return referee_ ? referee_->score() : std::array<int, 2>{0, 0};
}

void RefereeAdapter::SetRobots(std::span<const std::uint32_t> ids, int own) {
  if (referee_ || !o_.self_referee) return;
  rules::PitchDef p;
  p.field = o_.field;
  p.robot_size = o_.robot_size;
  p.ball_radius = o_.ball_radius;
  rules::RefereeDef def = o_.referee_def;
  def.fouls = rules::FoulsCalled(o_.team_size);
  referee_ = std::make_unique<rules::Referee>(def, p,
                                              std::array<Side, 2>{o_.defend, Opposite(o_.defend)});
  ids_.assign(ids.begin(), ids.end());
  own_ = own;
  hands_->robots.assign(ids.size(), Pose{});
}

const std::vector<Event>& RefereeAdapter::events() const {
  return referee_ ? referee_->events() : league_events_;
}

void RefereeAdapter::TakeOutputs(HostOutput* out) {
  if (replacement_out_) out->replacement = std::move(replacement_out_);
  if (referee_out_) out->referee_out = referee_out_;
  replacement_out_.reset();
  referee_out_.reset();
}

void RefereeAdapter::Update(const rules::PitchState& truth, rules::Hands& source) {
  if (!referee_) return;
  Hands& hands = *hands_;
  hands.placed = false;
  const PlayState before = referee_->state();
  referee_->Update(truth, hands);
  std::optional<net::RefereeCommand> out;
  const auto& called = referee_->events();
  for (; events_seen_ < called.size(); ++events_seen_) {
    const Event& e = called[events_seen_];
    if (IsPlacement(e.kind)) {
      net::RefereeCommand rc;
      rc.foul = ForeignFoul(e.kind);
      rc.team = e.kind == EventKind::kFreeBall ? net::TeamColor::kNone : ColourOfTeam(e.team);
      rc.quadrant = net::QuadrantOf(hands.ball.x, hands.ball.y);
      out = rc;
    } else if (e.kind == EventKind::kEnd) {
      finished_ = true;
      out = net::RefereeCommand{net::Foul::kHalt, net::TeamColor::kNone, 0, 0, 0};
    }
  }
  if (hands.placed) {
    net::TeamPacket p;
    p.has_replacement = true;
    p.ball = net::BallPlacement{hands.ball.x, hands.ball.y, 0, 0};
    for (std::size_t k = 0; k < ids_.size(); ++k) {
      const Pose& q = hands.robots[k];
      net::RobotPlacement rp;
      rp.position.id = ids_[k];
      rp.position.x = q.position.x;
      rp.position.y = q.position.y;
      rp.position.orientation = net::DegreesFromRadians(q.heading);
      rp.yellow = static_cast<int>(k) < own_ ? o_.yellow : !o_.yellow;
      rp.turn_on = true;
      p.robots.push_back(rp);
    }
    last_replacement_ = p;
    replace_left_ = kPlacementRepeats;
    replacement_out_ = p;
    ++counters_.placements;
    // The team driver learns of the placement (its histories restart).
    source.PlaceBall(hands.ball);
    for (std::size_t k = 0; k < ids_.size(); ++k)
      source.PlaceRobot(static_cast<int>(k), hands.robots[k]);
  } else if (replace_left_ > 0) {
    --replace_left_;
    replacement_out_ = last_replacement_;
  }
  if (before != PlayState::kPlay && referee_->state() == PlayState::kPlay && !out)
    out = net::RefereeCommand{net::Foul::kGameOn, net::TeamColor::kNone, 0, 0, 0};
  // Repeat the current decision now and then, so a host that starts late or lost a datagram
  // learns the state.
  if (out) {
    current_out_ = *out;
    frames_since_out_ = 0;
  } else if (++frames_since_out_ >= kRefereeRepeatFrames && current_out_) {
    out = current_out_;
    frames_since_out_ = 0;
  }
  if (out) referee_out_ = out;
  state_ = referee_->state();
  restart_ = referee_->restart();
  held_ = hands.held;
  source.SetHeld(held_);
}

bool RefereeAdapter::Answer(const net::RefereeCommand& c, Vec2 ball, HostOutput* out) {
  held_ = c.foul != net::Foul::kGameOn;
  std::optional<Restart> called;
  switch (c.foul) {
    case net::Foul::kGameOn:
      state_ = PlayState::kPlay;
      restart_.reset();
      break;
    case net::Foul::kStop:
    case net::Foul::kHalt:
      break;
    case net::Foul::kKickoff:
      called = Restart{RestartKind::kKickoff, TeamOfColour(c.team)};
      state_ = PlayState::kKickoff;
      break;
    case net::Foul::kFreeBall:
      called = Restart{RestartKind::kFreeBall, -1};
      state_ = PlayState::kFreeBall;
      break;
    case net::Foul::kPenaltyKick:
    case net::Foul::kGoalKick:
    case net::Foul::kFreeKick:
      called = Restart{c.foul == net::Foul::kPenaltyKick ? RestartKind::kPenaltyKick
                       : c.foul == net::Foul::kGoalKick  ? RestartKind::kGoalKick
                                                         : RestartKind::kFreeKick,
                       TeamOfColour(c.team)};
      state_ = PlayState::kFreeBall;
      break;
  }
  if (!called) return false;
  restart_ = called;
  league_events_.push_back({0, rules::EventOf(called->kind), called->team});
  const Vec2 where =
      called->kind == RestartKind::kFreeBall ? FreeBallWhere(o_.field, c.quadrant, ball) : ball;
  std::vector<rules::RobotSlot> slots;
  for (int k = 0; k < o_.team_size; ++k) slots.push_back({0, k});
  const rules::Placement placed =
      rules::PlaceRestart(o_.field, {o_.defend, Opposite(o_.defend)}, slots, *called, where,
                          rules::PlacementGeometryOf(o_.referee_def, o_.robot_size));
  net::Placement p;
  p.team = o_.yellow ? net::TeamColor::kYellow : net::TeamColor::kBlue;
  for (int k = 0; k < o_.team_size; ++k) {
    const Pose& q = placed.robots[static_cast<std::size_t>(k)];
    p.robots.push_back({o_.team_size == 1 ? o_.robot : static_cast<std::uint32_t>(k), q.position.x,
                        q.position.y, net::DegreesFromRadians(q.heading)});
  }
  out->placement = p;
  ++counters_.placements;
  return true;
}

}  // namespace soty::host

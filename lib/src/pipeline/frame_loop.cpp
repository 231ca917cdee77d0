#include "soty/pipeline/frame_loop.hpp"

#include <string>
#include <utility>

#include "soty/core/error.hpp"
#include "soty/rules/readiness.hpp"
#include "soty/team/independent.hpp"

namespace soty::pipeline {

FrameSource::~FrameSource() = default;
RefereeStage::~RefereeStage() = default;

// The loop's own referee (rules::Referee) as a stage.
class FrameLoop::OwnReferee final : public RefereeStage {
 public:
  OwnReferee(const rules::RefereeDef& def, const rules::PitchDef& pitch,
             const std::array<Side, 2>& sides)
      : r_(def, pitch, sides) {}
  std::int64_t num_frames() const { return r_.num_frames(); }
  void Update(const rules::PitchState& truth, rules::Hands& hands) override {
    r_.Update(truth, hands);
  }
  PlayState state() const override { return r_.state(); }
  const std::optional<Restart>& restart() const override { return r_.restart(); }
  const std::vector<Event>& events() const override { return r_.events(); }
  bool finished() const override { return r_.finished(); }
  std::array<int, 2> score() const override { return r_.score(); }

 private:
  rules::Referee r_;
};

agent::Agent Intervention::MakeAgent(const agent::AgentConfig& config, int team) const {
  if (team == 0 && !model && policy) return agent::Agent(config, policy);
  return agent::Agent(config, team == 0 ? model : std::optional<nn::Model>());
}

agent::AgentConfig ForHost(agent::AgentConfig c, double position_noise, double frame_period,
                           double camera_period, bool control_on_frames) {
  if (c.intervention.readiness.position_noise == 0.0)
    c.intervention.readiness.position_noise = position_noise;
  c.min_hold_frames = rules::DecisionsFor(
      c.min_hold_frames, rules::DecisionPeriod(frame_period, camera_period, control_on_frames));
  return c;
}

std::unique_ptr<team::TeamController> IndependentTeam(const agent::AgentConfig& config, int team,
                                                      int robots,
                                                      const Intervention& intervention) {
  std::vector<agent::Agent> agents;
  for (int k = 0; k < robots; ++k) agents.push_back(intervention.MakeAgent(config, team));
  return std::make_unique<team::IndependentController>(std::move(agents));
}

namespace {

// Counts a placement event into the result.
void CountRestart(const Event& e, GameResult* result) {
  switch (e.kind) {
    case EventKind::kKickoff:
      ++result->kickoffs;
      break;
    case EventKind::kFreeBall:
      ++result->free_balls;
      break;
    case EventKind::kPenaltyKick:
      ++result->penalty_kicks;
      break;
    case EventKind::kFreeKick:
      ++result->free_kicks;
      break;
    case EventKind::kGoalKick:
      ++result->goal_kicks;
      break;
    case EventKind::kGoal:
    case EventKind::kEnd:
      return;
  }
  if (e.kind != EventKind::kKickoff && e.kind != EventKind::kFreeBall && e.team >= 0)
    ++result->fouls_for[static_cast<std::size_t>(e.team)];
}

}  // namespace

FrameLoop::FrameLoop(LoopConfig config)
    : c_(std::move(config)) {
  if (c_.referee_stage) {
    referee_ = c_.referee_stage;
  } else {
    own_ = std::make_unique<OwnReferee>(c_.referee, c_.pitch, c_.sides);
    referee_ = own_.get();
  }
  const int n = static_cast<int>(c_.slots.size());
  if (n == 0) throw UsageError("frame loop: no robots");
  first_ = {-1, -1};
  for (int k = 0; k < n; ++k) {
    const rules::RobotSlot& s = c_.slots[static_cast<std::size_t>(k)];
    if (s.team != 0 && s.team != 1) throw UsageError("frame loop: a robot's team must be 0 or 1");
    const auto t = static_cast<std::size_t>(s.team);
    if (first_[t] < 0) first_[t] = k;
    if (k != first_[t] + count_[t] || s.id != count_[t])
      throw UsageError("frame loop: each team's robots must be contiguous, in id order");
    ++count_[t];
  }
  for (int t = 0; t < 2; ++t) {
    const auto tu = static_cast<std::size_t>(t);
    if (count_[tu] > 0) num_teams_ = t + 1;
    if (count_[tu] > 0 && c_.driven[tu] && !c_.controllers[tu])
      throw UsageError("frame loop: team " + std::to_string(t) + " has robots and no controller");
    obs_[tu].team = t;
    obs_[tu].side = c_.sides[tu];
    obs_[tu].field = c_.pitch.field;
  }
  record_.robots.resize(static_cast<std::size_t>(n));
  // Actions before a team first decides: 0 (unknown); a team not driven: -1 (not known here).
  record_.action.resize(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k)
    record_.action[static_cast<std::size_t>(k)] =
        c_.driven[static_cast<std::size_t>(c_.slots[static_cast<std::size_t>(k)].team)] ? 0 : -1;
  decisions_.resize(static_cast<std::size_t>(n));
  intervened_.assign(static_cast<std::size_t>(n), false);
  for (const rules::RobotSlot& s : c_.slots) {
    RobotStats r;
    r.team = s.team;
    r.id = s.id;
    result_.robots.push_back(r);
  }
  if (c_.odometry)
    for (int k = 0; k < n; ++k) odometry_.emplace_back(*c_.odometry);
  if (c_.log && own_) {
    const auto frames = static_cast<std::size_t>(own_->num_frames());
    c_.log->time.reserve(frames);
    c_.log->ball.reserve(frames);
    c_.log->robots.reserve(frames * static_cast<std::size_t>(n));
    c_.log->action.reserve(frames * static_cast<std::size_t>(n));
  }
}

FrameLoop::~FrameLoop() = default;

std::int64_t FrameLoop::num_frames() const { return own_ ? own_->num_frames() : 0; }

// Hands the referee's new events to the result, the writer and the log; at each placement
// the teams forget their history (the robots were placed).
void FrameLoop::ForwardEvents() {
  const auto& events = referee_->events();
  for (; events_seen_ < events.size(); ++events_seen_) {
    const Event& e = events[events_seen_];
    if (IsPlacement(e.kind)) {
      for (auto& c : c_.controllers)
        if (c) c->Reset();
      placed_ = true;
      CountRestart(e, &result_);
    }
    const io::Event& ev = e;
    result_.events.push_back(ev);
    if (c_.writer) c_.writer->AddEvent(ev);
    if (c_.log) c_.log->events.push_back(ev);
  }
}

void FrameLoop::Step(FrameSource& source) {
  if (finished()) throw UsageError("frame loop: the game is over");
  // 1. The referee on the truth; its placements through the source's hands.
  referee_->Update(source.Truth(), source);
  placed_ = false;
  ForwardEvents();

  // 2. Sensing: the log holds what the camera measured in every frame; the hosts act on what
  // reached them (docs/simulator.md, "Sensing").
  const Sensed sensed = source.Sense();
  const View& snap = *sensed.camera;
  const View& seen = *sensed.host;
  for (std::size_t k = 0; k < odometry_.size(); ++k) {
    if (placed_) odometry_[k].Reset(snap.time);
    if (sensed.delivered) odometry_[k].Observe(seen.time, seen.robots[k]);
  }
  const int n = static_cast<int>(c_.slots.size());
  if (c_.count_stalls) {
    // Stalls from the robots' true poses (the camera's noise would make a still robot move).
    const rules::PitchState& truth = source.Truth();
    for (int t = 0; t < num_teams_; ++t) {
      const auto tu = static_cast<std::size_t>(t);
      std::vector<Pose> poses(truth.robots.begin() + first_[tu],
                              truth.robots.begin() + first_[tu] + count_[tu]);
      stalls_[tu].Push(snap.time, referee_->state(), poses);
    }
  }

  // 3. Controllers and link: a host whose loop runs at the camera's rate decides only when a
  // frame reaches it; the robots carry on with the last command, the log repeats the action.
  if (!c_.control_on_frames || sensed.delivered) {
    for (int t = 0; t < num_teams_; ++t) {
      const auto tu = static_cast<std::size_t>(t);
      if (!c_.driven[tu] || count_[tu] == 0) continue;
      team::TeamObservation& o = obs_[tu];
      o.time = seen.time;
      o.state = referee_->state();
      o.restart = referee_->restart();
      o.ball = seen.ball;
      o.age = sensed.age;
      o.own.assign(seen.robots.begin() + first_[tu], seen.robots.begin() + first_[tu] + count_[tu]);
      o.opponents.clear();
      const std::size_t other = 1 - tu;
      if (count_[other] > 0)
        o.opponents.assign(seen.robots.begin() + first_[other],
                           seen.robots.begin() + first_[other] + count_[other]);
      std::vector<agent::Decision>& d = step_decisions_;
      c_.controllers[tu]->StepInto(o, &d);
      if (static_cast<int>(d.size()) != count_[tu])
        throw UsageError("team " + std::to_string(t) + "'s controller gave " +
                         std::to_string(d.size()) + " decisions for " + std::to_string(count_[tu]) +
                         " robots");
      for (int i = 0; i < count_[tu]; ++i) {
        const int k = first_[tu] + i;
        const auto ku = static_cast<std::size_t>(k);
        const agent::Decision& di = d[static_cast<std::size_t>(i)];
        source.Send(k, odometry_.empty() ? di.command : odometry_[ku].Shift(di.command));
        record_.action[ku] = static_cast<std::int8_t>(di.action);
        decisions_[ku] = di;
        intervened_[ku] = di.intervened;
      }
    }
  }
  for (int k = 0; k < n; ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const std::int8_t action = record_.action[ku];
    const auto a = static_cast<std::size_t>(action >= 1 && action <= 6 ? action : 0);
    RobotStats& rs = result_.robots[ku];
    TeamStats& ts = result_.teams[static_cast<std::size_t>(rs.team)];
    ++rs.action_frames[a];
    ++ts.action_frames[a];
    if (intervened_[ku]) {
      ++rs.intervened_frames;
      ++ts.intervened_frames;
    }
  }

  // 4. The log: the camera's frame.
  record_.time = snap.time;
  record_.ball = snap.ball;
  for (std::size_t k = 0; k < record_.robots.size(); ++k) record_.robots[k] = snap.robots[k];
  if (c_.log_observed) {
    record_.ball_observed = sensed.observed;
    if (sensed.robots_observed.empty())
      record_.robots_observed.assign(static_cast<std::size_t>(n), sensed.observed ? 1 : 0);
    else
      record_.robots_observed.assign(sensed.robots_observed.begin(), sensed.robots_observed.end());
  }
  if (c_.writer) c_.writer->Append(record_);
  if (io::GameLog* log = c_.log) {
    log->time.push_back(record_.time);
    log->ball.push_back(record_.ball);
    log->robots.insert(log->robots.end(), record_.robots.begin(), record_.robots.end());
    log->action.insert(log->action.end(), record_.action.begin(), record_.action.end());
    if (!record_.robots_observed.empty()) {
      log->ball_observed.push_back(record_.ball_observed ? 1 : 0);
      log->robots_observed.insert(log->robots_observed.end(), record_.robots_observed.begin(),
                                  record_.robots_observed.end());
    }
  }
  ++result_.frames;

  if (finished()) {
    result_.goals = referee_->score();
    for (int t = 0; t < 2; ++t) {
      const auto tu = static_cast<std::size_t>(t);
      result_.teams[tu].goals = result_.goals[tu];
      result_.teams[tu].stalls = stalls_[tu].stalls();
      result_.teams[tu].stalled_seconds = stalls_[tu].stalled_seconds();
    }
    result_.duration = static_cast<double>(result_.frames) * c_.pitch.frame_period;
  }
}

void FrameLoop::Run(FrameSource& source, const std::function<void()>& after_frame) {
  for (;;) {
    Step(source);
    if (finished()) return;  // the last frame is logged, not stepped
    source.Advance();
    if (after_frame) after_frame();
  }
}

}  // namespace soty::pipeline

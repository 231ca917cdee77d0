#include "soty/agent/agent.hpp"

#include <cmath>
#include <string>

#include "soty/agent/actions.hpp"
#include "soty/agent/modules.hpp"
#include "soty/core/error.hpp"
#include "soty/features/situation.hpp"
#include "soty/rules/host_view.hpp"

namespace soty::agent {

bool AgentConfig::IsValid(std::string* why) const {
  if (!opt::CheckAll(*this, why)) return false;
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(robot_size > 0.0 && robot_size < 0.5 * field.width))
    return fail("`robot_size` must be > 0 and smaller than half the field width");
  if (!(ball_radius > 0.0 && ball_radius < 0.5 * field.goal_width))
    return fail("`ball_radius` must be > 0 and smaller than half the goal mouth");
  return true;
}

SceneTracker::SceneTracker(double window, double teleport)
    : ball_(window), self_(window), opponent_(window), teleport_(teleport) {}

void SceneTracker::Reset() {
  ball_.Reset();
  self_.Reset();
  opponent_.Reset();
  has_previous_ = false;
}

// Velocity estimates restart when the referee places ball or robots (a jump no robot or
// ball can make in one frame), when play is held, and when time does not advance.
Scene SceneTracker::Step(const Observation& o) {
  // The same camera frame held (a slower camera, a lost frame): nothing new to track.
  const bool held = has_previous_ && o.state == PlayState::kPlay &&
                    previous_.state == PlayState::kPlay && o.time == previous_.time;
  if (!held) {
    const bool restart =
        o.state != PlayState::kPlay ||
        (has_previous_ &&
         (o.time <= previous_.time || Distance(o.ball, previous_.ball) > teleport_ ||
          Distance(o.self.position, previous_.self.position) > teleport_ ||
          (o.has_opponent && previous_.has_opponent &&
           Distance(o.opponent.position, previous_.opponent.position) > teleport_)));
    if (restart) {
      ball_.Reset();
      self_.Reset();
      opponent_.Reset();
    }
    ball_.Push(o.time, o.ball);
    self_.Push(o.time, o.self.position);
    if (o.has_opponent) opponent_.Push(o.time, o.opponent.position);
    previous_ = o;
    has_previous_ = true;
  }
  Scene s;
  s.ball = o.ball;
  s.ball_velocity = ball_.Velocity();
  s.home = o.self;
  s.home_velocity = self_.Velocity();
  s.has_opponent = o.has_opponent;
  if (o.has_opponent) {
    s.opponent = o.opponent;
    s.opponent_velocity = opponent_.Velocity();
  }
  return s;
}

struct Agent::Impl {
  AgentConfig config;
  ActionParams effective;  // EffectiveActionParams(config), once
  Supervisor supervisor;
  Intervention intervention;
  FinalSelection selection;
  SceneTracker tracker;
  bool has_last_command = false;
  link::RobotCommand last_command;

  template <typename... Source>
  Impl(const AgentConfig& c, Source... source)
      : config(c),
        effective(EffectiveActionParams(c)),
        supervisor(c),
        intervention(c, std::move(source)...),
        selection(c.min_hold_frames),
        tracker(c.intervention.situation.velocity_window, c.supervisor.teleport_distance) {}

  void Reset() {
    tracker.Reset();
    supervisor.Reset();
    intervention.Reset();
    selection.Reset();
    has_last_command = false;
  }

  Decision Step(const Observation& o) {
    Scene world = tracker.Step(o);
    // rules::PredictScene: the rule soty-train dataset --predict applies to the rows too.
    if (config.predict)
      world = rules::PredictScene(config.field, world, o.age + config.link_latency,
                                  config.ball_radius, config.robot_size);

    const auto sup =
        supervisor.Step(o.time, o.state, world, has_last_command ? &last_command : nullptr);
    InterventionOutput interv;
    if (o.state == PlayState::kPlay) {
      interv = intervention.Step(world);
    } else {
      intervention.Reset();
    }
    const ActionId motive = ChooseInternalMotive(config, world, selection.current());
    const ActionId enforced = sup && sup->enforce ? *sup->enforce : ActionId::kUnknown;
    const ActionId action = selection.Select(enforced, interv.action, motive);

    Decision d;
    d.command = sup ? sup->command : ActionCommand(action, config, effective, world);
    if (selection.changed() && config.actions.exit_on_switch) d.command.exit_action = true;
    d.action = action;
    d.internal_motive = motive;
    d.disturbance = interv.disturbance;
    d.intervention = interv.action;
    d.intervened = selection.source() == SelectionSource::kIntervention;
    d.supervised = sup.has_value();
    d.stuck = sup && sup->stuck;
    last_command = d.command;
    has_last_command = true;
    return d;
  }
};

Agent::Agent(const AgentConfig& config, std::optional<nn::Model> intervention) {
  std::string why;
  if (!config.IsValid(&why)) throw UsageError("agent config: " + why);
  impl_ = std::make_unique<Impl>(config, std::move(intervention));
}
Agent::Agent(const AgentConfig& config, InterventionPolicy policy, ClassSet classes) {
  std::string why;
  if (!config.IsValid(&why)) throw UsageError("agent config: " + why);
  impl_ = std::make_unique<Impl>(config, std::move(policy), std::move(classes));
}
Agent::~Agent() = default;
Agent::Agent(Agent&&) noexcept = default;
Agent& Agent::operator=(Agent&&) noexcept = default;

Decision Agent::Step(const Observation& observation) { return impl_->Step(observation); }
void Agent::Reset() { impl_->Reset(); }
void Agent::CommandSent(const link::RobotCommand& command) {
  impl_->last_command = command;
  impl_->has_last_command = true;
}
const AgentConfig& Agent::config() const { return impl_->config; }
bool Agent::has_intervention() const { return impl_->intervention.enabled(); }

void AgentConfig::Hash(Hasher& h) const { opt::HashAll(*this, h); }

}  // namespace soty::agent

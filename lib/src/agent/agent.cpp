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

struct Agent::Impl {
  AgentConfig config;
  ActionParams effective;  // EffectiveActionParams(config), once
  Supervisor supervisor;
  Intervention intervention;
  FinalSelection selection;
  VelocityTracker ball_velocity;
  VelocityTracker self_velocity;
  VelocityTracker opponent_velocity;
  bool has_previous = false;
  Observation previous;
  bool has_last_command = false;
  link::RobotCommand last_command;

  template <typename... Source>
  Impl(const AgentConfig& c, Source... source)
      : config(c),
        effective(EffectiveActionParams(c)),
        supervisor(c),
        intervention(c, std::move(source)...),
        selection(c.min_hold_frames),
        ball_velocity(c.intervention.situation.velocity_window),
        self_velocity(c.intervention.situation.velocity_window),
        opponent_velocity(c.intervention.situation.velocity_window) {}

  void ResetTrackers() {
    ball_velocity.Reset();
    self_velocity.Reset();
    opponent_velocity.Reset();
  }

  void Reset() {
    ResetTrackers();
    supervisor.Reset();
    intervention.Reset();
    selection.Reset();
    has_previous = false;
    has_last_command = false;
  }

  // Velocity estimates restart when the referee places ball or robots (a jump no robot or
  // ball can make in one frame), when play is held, and when time does not advance.
  void Track(const Observation& o) {
    // The same camera frame held (a slower camera, a lost frame): nothing new to track.
    if (has_previous && o.state == PlayState::kPlay && previous.state == PlayState::kPlay &&
        o.time == previous.time)
      return;
    const double jump = config.supervisor.teleport_distance;
    const bool restart =
        o.state != PlayState::kPlay ||
        (has_previous &&
         (o.time <= previous.time || Distance(o.ball, previous.ball) > jump ||
          Distance(o.self.position, previous.self.position) > jump ||
          (o.has_opponent && previous.has_opponent &&
           Distance(o.opponent.position, previous.opponent.position) > jump)));
    if (restart) ResetTrackers();
    ball_velocity.Push(o.time, o.ball);
    self_velocity.Push(o.time, o.self.position);
    if (o.has_opponent) opponent_velocity.Push(o.time, o.opponent.position);
    previous = o;
    has_previous = true;
  }

  Decision Step(const Observation& o) {
    Track(o);
    Scene world;
    world.ball = o.ball;
    world.ball_velocity = ball_velocity.Velocity();
    world.home = o.self;
    world.home_velocity = self_velocity.Velocity();
    world.has_opponent = o.has_opponent;
    if (o.has_opponent) {
      world.opponent = o.opponent;
      world.opponent_velocity = opponent_velocity.Velocity();
    }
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

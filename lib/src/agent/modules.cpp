#include "soty/agent/modules.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/rules/readiness.hpp"

namespace soty::agent {

// ---------------------------------------------------------------------------------------
// Supervisor

Supervisor::Supervisor(const AgentConfig& config) : config_(config) {}

void Supervisor::Reset() {
  count_ = 0;
  head_ = 0;
  backoff_until_ = -1.0;
}

std::optional<SupervisorOutput> Supervisor::Step(double time, PlayState state,
                                                 const Scene& world,
                                                 const link::RobotCommand* last_command) {
  const SupervisorParams& p = config_.supervisor;
  if (state != PlayState::kPlay) {
    // Kick-off or free ball: the referee places the robots; hold until play starts.
    Reset();
    SupervisorOutput out;
    out.enforce = ActionId::kStop;
    out.command = ActionCommand(ActionId::kStop, config_, world);
    return out;
  }

  if (backoff_until_ >= 0.0) {
    if (time < backoff_until_) {
      SupervisorOutput out;
      out.command = backoff_command_;
      out.stuck = true;
      return out;
    }
    backoff_until_ = -1.0;
    count_ = 0;
  }

  const bool told_to_move =
      last_command != nullptr && last_command->velocity_level > 0 &&
      Distance(last_command->destination, world.home.position) > p.stuck_min_distance;
  if (!told_to_move) {
    count_ = 0;
    return std::nullopt;
  }
  // Append this frame; drop samples older than needed (keep one at or before the window).
  const double speed = link::LevelSpeed(last_command->velocity_level, config_.max_speed);
  if (count_ == kHistory) {
    head_ = (head_ + 1) % kHistory;
    --count_;
  }
  history_[(head_ + count_) % kHistory] = {time, world.home, speed};
  ++count_;
  while (count_ >= 2 && history_[(head_ + 1) % kHistory].time <= time - p.stuck_time) {
    head_ = (head_ + 1) % kHistory;
    --count_;
  }
  const Sample& first = history_[head_];
  if (time - first.time < p.stuck_time) return std::nullopt;
  double mean_speed = 0.0;
  for (int i = 0; i < count_; ++i) mean_speed += history_[(head_ + i) % kHistory].speed;
  mean_speed /= count_;
  const double progress = Distance(world.home.position, first.pose.position);
  const double turned = std::abs(WrapAngle(world.home.heading - first.pose.heading));
  const double least =
      std::max(p.stuck_distance, p.stuck_speed_fraction * mean_speed * (time - first.time));
  if (progress >= least || turned >= p.stuck_angle) return std::nullopt;
  // Holding the ball off the own goal in a shoving match is worth more than backing off,
  // which opens the goal: no back-off then (the referee's free ball ends a real jam).
  const Vec2 own_goal = config_.field.GoalCentre(config_.side);
  const double ball_to_goal = Distance(world.ball, own_goal);
  if (ball_to_goal <= p.defend_distance &&
      Distance(world.home.position, own_goal) < ball_to_goal) {
    return std::nullopt;
  }

  // Stuck: drive off the blocked face, against the direction the robot was pushing, a little
  // to the side with more room.
  const double push_heading = last_command->backwards
                                  ? WrapAngle(world.home.heading + std::numbers::pi)
                                  : world.home.heading;
  const double inset = 0.5 * config_.robot_size + config_.actions.wall_margin;
  auto candidate = [&](double sign) {
    const Vec2 raw = world.home.position -
                     FromPolar(p.backoff_distance, push_heading + sign * p.backoff_angle);
    return std::pair{raw, ClipToField(config_.field, raw, inset)};
  };
  const auto [raw_l, left] = candidate(1.0);
  const auto [raw_r, right] = candidate(-1.0);
  // The side whose point the walls cut less; towards the field's centre line on a tie.
  const double cut_l = Distance(raw_l, left), cut_r = Distance(raw_r, right);
  Vec2 dest;
  if (std::abs(cut_l - cut_r) > 1e-9) {
    dest = cut_l < cut_r ? left : right;
  } else {
    dest = std::abs(left.y) <= std::abs(right.y) ? left : right;
  }
  link::RobotCommand cmd;
  cmd.destination = dest;
  cmd.velocity_level = std::clamp(p.backoff_level, 1, 7);
  cmd.backwards = !last_command->backwards;
  cmd.avoid_obstacles = false;
  cmd.exit_action = true;
  backoff_command_ = cmd;
  backoff_command_.exit_action = false;
  backoff_until_ = time + p.backoff_time;
  count_ = 0;
  SupervisorOutput out;
  out.command = cmd;
  out.stuck = true;
  return out;
}

// ---------------------------------------------------------------------------------------
// Internal motive

ActionId ChooseInternalMotive(const AgentConfig& config, const Scene& world,
                              ActionId current) {
  if (!BallPlayable(config.field, world.ball)) return ActionId::kStop;
  if (ShootFeasible(config, world, current == ActionId::kShoot)) return ActionId::kShoot;
  const double cone = EffectiveInterceptCone(config) +
                      (current == ActionId::kInterceptBall ? config.actions.intercept_cone_keep
                                                           : 0.0);
  if (InterceptPushesForward(config, world, cone)) return ActionId::kInterceptBall;
  return ActionId::kPositionToShoot;
}

// ---------------------------------------------------------------------------------------
// Intervention

namespace {

std::vector<ActionId> ClassActions(const ClassSet& classes) {
  std::vector<ActionId> a;
  for (const std::string& name : classes.names()) a.push_back(ClassAction(name));
  return a;
}

}  // namespace

Intervention::Intervention(const AgentConfig& config, std::optional<nn::Model> model)
    : config_(config), model_(std::move(model)) {
  actions_ = ClassActions(classes_);
  if (!model_) return;
  classes_ = rules::CheckInterventionModel(*model_, "").classes;
  actions_ = ClassActions(classes_);
  threshold_ = config.intervention_threshold.value_or(model_->threshold);
  if (!(threshold_ > 0.0 && threshold_ <= 1.0)) {
    throw UsageError("the intervention threshold must lie in (0, 1], got " +
                     std::to_string(threshold_));
  }
}

Intervention::Intervention(const AgentConfig& config, InterventionPolicy policy, ClassSet classes)
    : config_(config), policy_(std::move(policy)), classes_(std::move(classes)) {
  actions_ = ClassActions(classes_);
  threshold_ = config.intervention_threshold.value_or(0.5);
}

void Intervention::Reset() {
  active_ = -1;
}

InterventionOutput Intervention::Step(const Scene& world) {
  InterventionOutput out;
  if (!enabled() || !world.has_opponent) {
    active_ = -1;
    return out;
  }
  // The still speed follows the camera's noise (rules::NoiseAwareSituation; the world's noise,
  // RunGame gives it to the agent): the same variables the teacher labels a noisy log with.
  out.situation = ComputeSituation(
      config_.field, config_.side, world,
      rules::NoiseAwareSituation(config_.intervention.situation,
                                 config_.intervention.readiness.position_noise));
  const int k = classes_.size();
  if (model_) {
    out.outputs = ClassOutputs(k);
    model_->Predict(out.situation, out.outputs.span());
  } else {
    out.outputs = policy_(world, out.situation);
    SOTY_CHECK(out.outputs.size() == k, "the intervention policy gave " +
                                            std::to_string(out.outputs.size()) + " outputs for " +
                                            std::to_string(k) + " classes");
  }
  out.disturbance = out.outputs.Max();
  // R's readiness (rules/readiness.hpp): an output whose action R cannot run from where it
  // stands does not count this frame.
  ClassOutputs usable = out.outputs;
  const rules::ReadinessParams& ready = config_.intervention.readiness;
  int best = -1;
  for (int i = 0; i < k; ++i) {
    const auto u = static_cast<std::size_t>(i);
    const bool running = active_ == i;
    if (actions_[u] == ActionId::kSweepBall &&
        !rules::SweepReady(config_.field, config_.side, world.ball, world.home.position, running,
                           ready))
      usable[u] = 0.0;
    if (actions_[u] == ActionId::kBlock &&
        !rules::BlockReady(config_.field, config_.side, world.ball, world.home.position,
                           BlockTarget(config_, world), running, ready))
      usable[u] = 0.0;
    if (best < 0 || usable[u] > usable[static_cast<std::size_t>(best)]) best = i;
  }
  const double strongest = best >= 0 ? usable[static_cast<std::size_t>(best)] : 0.0;
  const double level = active_ >= 0 ? threshold_ - config_.intervention.hysteresis : threshold_;
  if (best >= 0 && strongest >= level) {
    // While intervening, switch to another class only on a clear margin.
    if (active_ >= 0 && best != active_ &&
        usable[static_cast<std::size_t>(best)] <
            usable[static_cast<std::size_t>(active_)] + config_.intervention.hysteresis) {
      best = active_;
    }
    active_ = best;
  } else {
    active_ = -1;
  }
  if (active_ >= 0) {
    out.cls = ClassAt(active_);
    out.action = actions_[static_cast<std::size_t>(active_)];
  }
  return out;
}

// ---------------------------------------------------------------------------------------
// Final selection

FinalSelection::FinalSelection(int min_hold_frames) : min_hold_frames_(min_hold_frames) {
  SOTY_CHECK(min_hold_frames >= 0, "min_hold_frames must be >= 0");
}

void FinalSelection::Reset() {
  current_ = ActionId::kUnknown;
  source_ = SelectionSource::kMotive;
  changed_ = false;
  held_frames_ = 0;
}

ActionId FinalSelection::Select(ActionId supervisor, ActionId intervention, ActionId motive) {
  ActionId want = motive;
  SelectionSource from = SelectionSource::kMotive;
  if (supervisor != ActionId::kUnknown) {
    want = supervisor;
    from = SelectionSource::kSupervisor;
  } else if (intervention != ActionId::kUnknown) {
    want = intervention;
    from = SelectionSource::kIntervention;
  }
  const bool may_switch = current_ == ActionId::kUnknown ||
                          from == SelectionSource::kSupervisor ||
                          source_ == SelectionSource::kSupervisor ||
                          held_frames_ >= min_hold_frames_ || want == ActionId::kShoot;
  if (want != current_ && may_switch) {
    current_ = want;
    source_ = from;
    held_frames_ = 1;
    changed_ = true;
  } else {
    if (want == current_) source_ = from;
    ++held_frames_;
    changed_ = false;
  }
  return current_;
}

}  // namespace soty::agent

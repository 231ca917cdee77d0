#pragma once
// The action selection mechanism (ASM) of Shim, Kim et al. 1997, sections 4 and 5.1: the host
// side of one robot. Each frame it takes what the overhead camera (or the simulator) sees and
// returns the 3-byte command for its robot and the action it selected.
#include <array>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "soty/agent/action.hpp"
#include "soty/agent/params.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/features/labels.hpp"
#include "soty/features/play.hpp"
#include "soty/features/situation.hpp"
#include "soty/geometry/field.hpp"
#include "soty/link/command.hpp"
#include "soty/nn/model.hpp"

namespace soty::agent {

/// One frame as the host sees it, in the field frame.
struct Observation {
  double time = 0.0;  ///< seconds since the log's start
  PlayState state = PlayState::kPlay;
  Vec2 ball;          ///< metres
  Pose self;          ///< this agent's robot: metres, radians
  Pose opponent;      ///< the opponent robot: metres, radians
  bool has_opponent = true;  ///< false in solo play
  /// Seconds since the frame was taken when the host acts on it (the vision's latency plus the
  /// time the host has held it, sim::SensedFrame::age); 0 = taken now. A frame with the same
  /// `time` as the previous one is the same camera frame held: it adds nothing to the
  /// velocity estimates.
  double age = 0.0;
};

/// The scene an agent sees: its observation with the ball's, its own and the opponent's
/// velocities estimated over `window` seconds (VelocityTracker). The estimates restart when
/// play is not kPlay, when time does not advance, and when the ball or a robot jumps farther
/// than `teleport` metres in one frame (the referee placed it); a camera frame held in play
/// (the same time again) adds nothing. Agent tracks by it; labs that play a rule in the
/// agent's place use it to see what the agent sees.
class SceneTracker {
 public:
  SceneTracker(double window, double teleport);  ///< seconds, metres
  Scene Step(const Observation& o);
  void Reset();  ///< forget every sample and the previous observation

 private:
  VelocityTracker ball_, self_, opponent_;
  double teleport_;
  bool has_previous_ = false;
  Observation previous_;
};

/// Everything that tunes one agent; every field has a documented default.
struct AgentConfig {
  FieldGeometry field;
  Side side = Side::kNegX;       ///< the goal this agent defends
  double max_speed = 0.6;        ///< m/s, the robot's top speed (fast team ~0.8, slow ~0.4)
  double robot_size = 0.075;     ///< metres, side of the square robot
  double ball_radius = 0.02135;  ///< metres
  /// Disturbance level (largest model output) at or above which the intervention module
  /// suppresses the internal motive; nullopt uses the model's own threshold.
  std::optional<double> intervention_threshold;
  /// Frames an action must hold before the final selection may switch (anti-chattering).
  int min_hold_frames = 6;
  /// Style: 0 = cautious, 1 = aggressive (used to vary the opponent from game to game).
  /// At 0.5 the parameters below apply as they are; see docs/asm.md for what it scales.
  double aggression = 0.5;
  /// Forward prediction (docs/asm.md, "Prediction"): when true the agent moves ball and robots
  /// along their estimated velocities by the observation's age plus link_latency before it
  /// decides, so that it acts on where they will be when its command acts. Headings are not
  /// extrapolated.
  bool predict = false;
  /// Seconds the radio link takes to deliver a command (sim::WorldDef's command_delay in
  /// whole frames); used only with predict.
  double link_latency = 0.0;
  ActionParams actions;          ///< the six actions' run-time parameters
  SupervisorParams supervisor;   ///< kick-off, free ball, stuck detection
  InterventionParams intervention;  ///< the intervention module (with a model only)
  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  bool IsValid(std::string* why) const;
};

/// A rule in place of the intervention model: one output per class of its set (the paper's
/// sweep_ball, block unless the Agent is given another), each in [0, 1], for one frame's scene
/// (field frame, velocities estimated) and its ten situation variables. Used to play a
/// teacher's rules live (what a model trained on their labels imitates); a rule returning the
/// paper's std::array<double, 2> converts.
using InterventionPolicy =
    std::function<ClassOutputs(const Scene& scene, const SituationVector& situation)>;

struct Decision {
  link::RobotCommand command;        ///< what goes to the robot
  ActionId action = ActionId::kStop;  ///< the action the final selection chose
  ActionId internal_motive = ActionId::kStop;  ///< what the internal motive module chose
  double disturbance = 0.0;  ///< largest intervention output in [0, 1]; 0 with no model
  bool intervened = false;   ///< true when the intervention module overrode the motive
  /// The intervention module's choice (the action of the class that fired: kSweepBall, kBlock
  /// or a defence move), or kUnknown when it did not fire.
  ActionId intervention = ActionId::kUnknown;
  /// True when the supervisor enforced or modified the command this frame (hold at kick-off or
  /// free ball, back-off when stuck).
  bool supervised = false;
  bool stuck = false;  ///< true while the supervisor's back-off manoeuvre runs
};

class Agent {
 public:
  /// With no model the agent is the paper's "ASM excluding intervention module".
  explicit Agent(const AgentConfig& config, std::optional<nn::Model> intervention = {});
  /// The intervention module runs `policy` in place of a model, its outputs in the order of
  /// `classes`.
  Agent(const AgentConfig& config, InterventionPolicy policy, ClassSet classes = {});
  ~Agent();
  Agent(Agent&&) noexcept;
  Agent& operator=(Agent&&) noexcept;

  /// One control step; call once per frame, in time order.
  Decision Step(const Observation& observation);
  /// Forget all history (velocity estimates, held action), e.g. after a kick-off.
  void Reset();
  /// The command the robot was actually sent this frame, when a team controller sent another
  /// than Step's (a positioning move, docs/team.md): the supervisor's stuck detection then
  /// watches what the robot was told to do. Call after Step, before the next Step.
  void CommandSent(const link::RobotCommand& command);
  const AgentConfig& config() const;
  bool has_intervention() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace soty::agent

namespace soty {

template <>
struct opt::Table<agent::AgentConfig> {
  using S = agent::AgentConfig;
  // Only when on, so that logs without prediction keep the UUIDs they had before it existed.
  static constexpr bool Predicts(const S& a) { return a.predict; }
  // IsValid adds: robot_size below half the field's width, ball_radius below half its goal.
  static constexpr std::array kEntries = {
      opt::Sub<&S::field>("field", "The field the agent plays on"),
      opt::Custom<S>(
          "side", "The goal this agent defends",
          [](const S& a, Hasher& h) { h.I64(static_cast<int>(a.side)); },
          [](const S& a, std::string* why) {
            if (a.side == Side::kNegX || a.side == Side::kPosX) return true;
            if (why) *why = "`side` must be kNegX or kPosX";
            return false;
          }),
      opt::Real(&S::max_speed, "max_speed", "m/s", opt::Above(0), "The robot's top speed"),
      opt::Real(&S::robot_size, "robot_size", "m", opt::Above(0), "Side of the square robot")
          .Unchecked(),
      opt::Real(&S::ball_radius, "ball_radius", "m", opt::Above(0), "The ball's radius")
          .Unchecked(),
      opt::Custom<S>(
          "intervention_threshold", "Intervene above this output (unset: the model's)",
          [](const S& a, Hasher& h) {
            h.Bool(a.intervention_threshold.has_value())
                .F64(a.intervention_threshold.value_or(0.0));
          },
          [](const S& a, std::string* why) {
            if (!a.intervention_threshold || (*a.intervention_threshold > 0.0 &&
                                               *a.intervention_threshold <= 1.0))
              return true;
            if (why)
              *why = opt::RangeMessage("", "intervention_threshold", opt::OpenLo(0, 1), "",
                                       *a.intervention_threshold);
            return false;
          }),
      opt::Int(&S::min_hold_frames, "min_hold_frames", "", opt::AtLeast(0),
               "Frames the final selection holds an action"),
      opt::Real(&S::aggression, "aggression", "", opt::Closed(0, 1), "The team's style"),
      opt::Group<S>("predict", &Predicts, 2),
      opt::Bool(&S::predict, "predict", "Predict forward by the frame's age and the link")
          .NoHash(),
      opt::Real(&S::link_latency, "link_latency", "s", opt::Closed(0, 1),
                "The link's latency the prediction covers"),
      opt::Sub<&S::actions>("actions", "The six actions' run-time parameters"),
      opt::Sub<&S::supervisor>("supervisor", "Kick-off, free ball, stuck detection"),
      opt::Sub<&S::intervention>("intervention", "The intervention module"),
  };
};
static_assert(opt::Covers<agent::AgentConfig>());

}  // namespace soty

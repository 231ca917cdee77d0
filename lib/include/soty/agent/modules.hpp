#pragma once
// The four modules of the ASM (Shim, Kim et al. 1997, section 4, Fig. 11): the supervisor
// enforces or modifies actions (kick-off, free ball, stuck), the internal motive chooses an
// action with no regard to the opponent, the intervention module (the MLP on the ten
// situation variables) suppresses the internal motive when the opponent's disturbance is
// high, and the final selection combines them (supervisor > intervention > internal motive)
// without chattering. Agent (agent.hpp) wires them together; they are public so that each
// can be tested on its own. See docs/asm.md.
#include <array>
#include <optional>
#include <vector>

#include "soty/agent/actions.hpp"
#include "soty/agent/agent.hpp"
#include "soty/features/labels.hpp"
#include "soty/features/situation.hpp"
#include "soty/nn/model.hpp"

namespace soty::agent {

// ---------------------------------------------------------------------------------------
// Supervisor

struct SupervisorOutput {
  /// The action the supervisor enforces (the final selection must take it), or nullopt when
  /// it only modifies the command of the action that runs (back-off when stuck).
  std::optional<ActionId> enforce;
  link::RobotCommand command;  ///< field frame
  bool stuck = false;          ///< the back-off manoeuvre is running
};

class Supervisor {
 public:
  explicit Supervisor(const AgentConfig& config);
  /// One frame. `last_command` is what was sent to the robot in the previous frame (nullptr
  /// on the first frame). A robot that has been told to move for stuck_time (a level > 0,
  /// its destination still stuck_min_distance away) and over that time has turned less than
  /// stuck_angle and moved less than max(stuck_distance, stuck_speed_fraction * commanded
  /// speed * stuck_time) is stuck: it backs off for backoff_time, away from the face it was
  /// pushing with. At kick-off and free ball it holds the robot (stop) until the referee's
  /// next kPlay.
  std::optional<SupervisorOutput> Step(double time, PlayState state, const Scene& world,
                                       const link::RobotCommand* last_command);
  void Reset();
  bool backing_off() const { return backoff_until_ >= 0.0; }

 private:
  struct Sample {
    double time = 0.0;   // seconds
    Pose pose;           // metres, radians
    double speed = 0.0;  // m/s, the commanded level's speed
  };
  static constexpr int kHistory = 256;  // frames; covers stuck_time at up to ~300 Hz
  AgentConfig config_;
  // Frames since the robot was last not told to move, oldest first (a ring buffer).
  std::array<Sample, kHistory> history_{};
  int head_ = 0;   // index of the oldest sample
  int count_ = 0;  // samples held
  double backoff_until_ = -1.0;  // seconds; < 0 when not backing off
  link::RobotCommand backoff_command_;
};

// ---------------------------------------------------------------------------------------
// Internal motive

/// Chooses among shoot, intercept_ball, position_to_shoot and stop, with no regard to the
/// opponent:
///  1. stop when the ball is outside the playing area (in a goal, waiting for the referee);
///  2. shoot when the shoot condition holds;
///  3. intercept_ball when the robot's way to the meeting point pushes the ball forwards
///     (within intercept_cone of the direction to the opponent's goal line);
///  4. otherwise position_to_shoot.
/// `current` is the action that runs now: a running shoot or intercept_ball is kept under
/// the wider keep margins (hysteresis).
ActionId ChooseInternalMotive(const AgentConfig& config, const Scene& world,
                              ActionId current);

// ---------------------------------------------------------------------------------------
// Intervention

struct InterventionOutput {
  /// The action of the class that fires (ClassAction of its name), else kUnknown.
  ActionId action = ActionId::kUnknown;
  LabelClass cls = LabelClass::kNone;  ///< the class that fires, in the module's set
  double disturbance = 0.0;        ///< largest model output, in [0, 1]; 0 with no model
  ClassOutputs outputs;            ///< one per class of the module's set, [0, 1]
  SituationVector situation{};      ///< the ten variables fed to the model (SI units)
};

class Intervention {
 public:
  /// With no model the module never fires. The model must pass rules::CheckInterventionModel
  /// (10 inputs, one output per class, named by known class names, which make the module's
  /// class set in the model's order); throws DataError otherwise.
  Intervention(const AgentConfig& config, std::optional<nn::Model> model);
  /// A rule in place of the model (an empty policy never fires), its outputs in the order of
  /// `classes` (the paper's two by default); the threshold is config.intervention_threshold,
  /// or 0.5.
  Intervention(const AgentConfig& config, InterventionPolicy policy, ClassSet classes = {});
  /// One frame: the ten variables from `world` (velocities included), the outputs, and the
  /// decision: a class whose action R cannot run from where it stands (rules::SweepReady for
  /// sweep_ball, rules::BlockReady for block; the defence moves are always ready) does not
  /// count this frame; fire the strongest of the rest (the first in the set on a tie) when it
  /// reaches the threshold, keep firing while it stays at or above threshold - hysteresis,
  /// and switch to another class only when that beats the running one by the hysteresis.
  /// Never fires without an opponent.
  InterventionOutput Step(const Scene& world);
  void Reset();  ///< forget the hysteresis state
  bool enabled() const { return model_.has_value() || static_cast<bool>(policy_); }
  double threshold() const { return threshold_; }
  const std::optional<nn::Model>& model() const { return model_; }
  const ClassSet& classes() const { return classes_; }

 private:
  AgentConfig config_;
  std::optional<nn::Model> model_;
  InterventionPolicy policy_;
  double threshold_ = 0.5;
  ClassSet classes_;
  std::vector<ActionId> actions_;  // per class of classes_, its ClassAction
  int active_ = -1;                // the class index that fires, or -1
};

// ---------------------------------------------------------------------------------------
// Final selection

/// Where the selected action came from.
enum class SelectionSource { kMotive, kIntervention, kSupervisor };

class FinalSelection {
 public:
  explicit FinalSelection(int min_hold_frames);
  /// Combines the modules' choices: an enforced supervisor action (kUnknown for none) wins at
  /// once; otherwise the intervention's choice (kUnknown for none), otherwise the internal
  /// motive's. Anti-chattering: a new choice replaces the running action only after that
  /// has run min_hold_frames frames, except that shoot may always start at once.
  ActionId Select(ActionId supervisor, ActionId intervention, ActionId motive);
  void Reset();  ///< the next Select takes its choice at once

  ActionId current() const { return current_; }
  SelectionSource source() const { return source_; }
  /// True when the last Select started a new action (the exit bit of the command).
  bool changed() const { return changed_; }
  int held_frames() const { return held_frames_; }  ///< frames the current action has run

 private:
  int min_hold_frames_;
  ActionId current_ = ActionId::kUnknown;
  SelectionSource source_ = SelectionSource::kMotive;
  bool changed_ = false;
  int held_frames_ = 0;
};

}  // namespace soty::agent

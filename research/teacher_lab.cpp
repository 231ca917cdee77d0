// teacher_lab: live rules for R's intervention against the plain ASM, paired on the same seeds
// (notebook sections 22-25, research/notebook/sections-22-25.md; issue 29's teacher).
//
// Every arm plays the same games, game::TournamentGame of `soty-play match` (--field,
// --position-noise, --heading-noise as its flags; game i of tournament seed --seed), O the plain
// ASM, R the plain ASM plus the arm's rule. R's team is a controller of the lab's own
// (GameConfig::controllers, one on one too): each robot's agent as the baseline team makes it,
// and the rule, which each in-play frame looks at what the robot observes (its scene, velocities
// estimated from the camera's positions over --window seconds, and the ten situation
// variables) and either
//   - fires the paper's sweep_ball or block through the agent's intervention outputs (R's
//     readiness still gates them, docs/asm.md "Preconditions"), or
//   - sends one of agent::DefenceMove's commands (guard, keeper_out, clear_wing) in place of
//     the agent's own (the agent still steps and is told the command sent), or
//   - nothing: the plain ASM.
// The arm `teacher` is exactly `soty-play match --teacher` (rules::LivePolicy in the agent's
// intervention module, the camera's noise allowed for); `control` is R without a rule (the
// game of `soty-play match` without flags: the check below). A rule is a list of clauses
// (trigger -> action), the first whose trigger holds wins; a clause that fired holds at least
// --hold seconds and while its relaxed trigger (limits x 1.2, leads + 0.03 m) holds.
//
//   teacher_lab --games 200 --seed 500 --field vss3v3 --rules control,teacher,keeper_threat
//       --out OUT
// writes OUT.games.csv (arm,game,seed,goals_for,goals_against,fires,move_frames) and
// OUT.episodes.csv (arm,game,robot,start,frames,action,for,against,truth_agree: an episode is
// a run of frames in which the rule's action ran; for/against are the goals in the --horizon
// seconds after its start; truth_agree the share of its frames in which the same rule on the
// true scene (positions and velocities of the simulator, no noise) fired the same action,
// -1 without --truth), and prints per arm the mean R - O with its 95% CI and the paired
// difference against the control. --shadow also evaluates each rule in the control's games
// without acting (OUT.episodes.csv arm "ARM@control"): what follows those moments when R does
// not act. --truth (one on one) also prints the noise diagnostics: the rule scene's velocity
// errors against the truth and the rule's firing on the noisy scene against the truth.
// Not a product tool: an experiment driver, as leverage_lab.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "soty/agent/actions.hpp"
#include "soty/agent/defence.hpp"
#include "soty/core/error.hpp"
#include "soty/core/parallel.hpp"
#include "soty/features/situation.hpp"
#include "soty/game/branch.hpp"
#include "soty/game/match.hpp"
#include "soty/game/tournament.hpp"
#include "soty/rules/readiness.hpp"
#include "soty/rules/teacher.hpp"
#include "soty/stats/student_t.hpp"
#include "soty/team/controller.hpp"

using namespace soty;

namespace {

struct Options {
  int games = 200;
  int first_game = 0;
  double minutes = 5.0;
  std::uint64_t seed = 500;
  std::string field = "vss3v3";
  int team_size = 1;
  double position_noise = 0.002;  // metres (soty-play match's default)
  double heading_noise = 0.02;    // radians
  std::string rules = "control,teacher";
  std::vector<std::string> params;  // NAME=VALUE for every clause's thresholds
  double horizon = 4.0;             // seconds after an episode's start over which goals count
  int threads = 1;
  bool shadow = false;
  bool truth = false;
  std::string out;
};

// ---------------------------------------------------------------------------------------------
// Rules

enum class Trigger {
  kThreat,  // the teacher's block danger: O at the ball, nearer it than R, aiming into the mouth
  kPress,   // O nearer the ball than R, the ball in R's half and near R's goal (no aim)
  kSweep,   // the teacher's sweep danger: ball near R's goal, O pressing, R close, not behind
  kTeacher  // rules::JudgeFrame on the rule's scene (its sweep and block)
};

enum class Action { kSweep, kBlock, kTeacher, kGuard, kKeeperOut, kClearWing };

const char* ActionName(Action a) {
  switch (a) {
    case Action::kSweep:
      return "sweep";
    case Action::kBlock:
      return "block";
    case Action::kTeacher:
      return "teacher";
    case Action::kGuard:
      return "guard";
    case Action::kKeeperOut:
      return "keeper_out";
    case Action::kClearWing:
      return "clear_wing";
  }
  return "?";
}

// Thresholds in R's frame (R's goal at -x), metres and radians; the teacher's block and sweep
// defaults (rules::TeacherOptions) where they have one.
struct Params {
  double reach = 0.15;         // O at the ball: D_BO <= reach
  double lead = 0.02;          // O nearer: D_BO <= D_BR - lead
  double mouth_margin = 0.04;  // D_IRG <= goal_width / 2 + mouth_margin
  double angle = 1.0;          // theta_BO <= angle
  double danger = 0.60;        // D_BRG <= danger (x GoalWidthScale)
  double ball_x = 0.0;         // kPress: the ball's x <= ball_x
  int goal_side = -1;          // -1 any; 1 only when R is goal-side of the ball; 0 only when not
  double hold = 0.3;           // seconds a fired clause holds at least
  double window = 0.0;         // seconds, the rule scene's velocity window (0 = the agent's)
  double keeper_gap = 0.12;    // agent::DefenceParams
  double guard_depth = 0.30;
  // Three a side: 1 = the moves by role: guard, keeper_out and block only by R's robot nearest
  // its goal, clear_wing and sweep only by the one nearest the ball; 0 = every robot its rule.
  int keeper_only = 1;
  // R's readiness (its agent's ReadinessParams, which gate the paper's classes in the ASM):
  // added to keep_margin, and to block_goal_side / block_clearance (metres; 0 = the ASM's).
  double ready_keep = 0.0;
  double ready_block_side = 0.0;
  double ready_block_clearance = 0.0;
  double ready_sweep_keep = 0.0;  // radians added to sweep_keep_angle (a running sweep's cone)
};

struct Clause {
  Trigger trigger;
  Action action;
  int goal_side = -2;  // -2: the rule's Params::goal_side; else as it, for this clause only
};

struct Rule {
  std::string name;
  bool product_teacher = false;  // rules::LivePolicy in the agent, as soty-play match --teacher
  std::vector<Clause> clauses;
  Params p;
};

std::map<std::string, Rule> RuleTable() {
  using T = Trigger;
  using A = Action;
  std::map<std::string, Rule> t;
  auto add = [&](const std::string& name, std::vector<Clause> c, Params p = {}) {
    t[name] = Rule{name, false, std::move(c), p};
  };
  t["control"] = Rule{"control", false, {}, {}};
  t["teacher"] = Rule{"teacher", true, {}, {}};
  add("teacher_rule", {{T::kTeacher, A::kTeacher}});  // the teacher through the lab's rule scene
  add("noop", {{T::kThreat, A::kKeeperOut}}, Params{.reach = -1.0});  // never fires: the check
  add("block_threat", {{T::kThreat, A::kBlock}});
  add("sweep_only", {{T::kSweep, A::kSweep}});
  add("keeper_threat", {{T::kThreat, A::kKeeperOut}});
  add("guard_threat", {{T::kThreat, A::kGuard}});
  add("clear_threat", {{T::kThreat, A::kClearWing}});
  add("keeper_press", {{T::kPress, A::kKeeperOut}});
  add("guard_press", {{T::kPress, A::kGuard}});
  add("clear_sweep", {{T::kSweep, A::kClearWing}});
  add("keeper_sweep", {{T::kSweep, A::kKeeperOut}});
  add("teacher+keeper_threat", {{T::kThreat, A::kKeeperOut}, {T::kSweep, A::kSweep}});
  add("teacher+guard_press", {{T::kTeacher, A::kTeacher}, {T::kPress, A::kGuard}});
  add("teacher+keeper_press", {{T::kTeacher, A::kTeacher}, {T::kPress, A::kKeeperOut}});
  add("keeper_threat+clear_sweep", {{T::kThreat, A::kKeeperOut}, {T::kSweep, A::kClearWing}});
  add("keeper_threat+guard_press", {{T::kThreat, A::kKeeperOut}, {T::kPress, A::kGuard}});
  // The clear to the wing on the block's danger, with the paper's classes beside it.
  add("clear_threat+sweep", {{T::kThreat, A::kClearWing}, {T::kSweep, A::kSweep}});
  add("clear_threat+clear_sweep", {{T::kThreat, A::kClearWing}, {T::kSweep, A::kClearWing}});
  add("block_side+clear_threat",  // block when R is goal-side of the ball, else clear
      {{T::kThreat, A::kBlock, 1}, {T::kThreat, A::kClearWing}});
  add("clear_side+block_threat",  // clear when R is goal-side, else block (its readiness)
      {{T::kThreat, A::kClearWing, 1}, {T::kThreat, A::kBlock}});
  // Goal-side R clears; R upfield of the ball runs back to the guard spot (or keeper's).
  add("clear_side+guard_behind", {{T::kThreat, A::kClearWing, 1}, {T::kThreat, A::kGuard, 0}});
  add("clear_side+keeper_behind", {{T::kThreat, A::kClearWing, 1}, {T::kThreat, A::kKeeperOut, 0}});
  // The paper's two classes by the lab's clauses, with --hold (the teacher has none).
  add("paper_hold", {{T::kThreat, A::kBlock}, {T::kSweep, A::kSweep}});
  add("clear_threat+block_press", {{T::kThreat, A::kClearWing}, {T::kPress, A::kBlock}});
  return t;
}

void SetParam(Params* p, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) throw UsageError("--param NAME=VALUE, not '" + kv + "'");
  const std::string name = kv.substr(0, eq);
  const double v = std::stod(kv.substr(eq + 1));
  std::map<std::string, double*> reals = {{"reach", &p->reach},
                                          {"lead", &p->lead},
                                          {"mouth_margin", &p->mouth_margin},
                                          {"angle", &p->angle},
                                          {"danger", &p->danger},
                                          {"ball_x", &p->ball_x},
                                          {"hold", &p->hold},
                                          {"window", &p->window},
                                          {"keeper_gap", &p->keeper_gap},
                                          {"guard_depth", &p->guard_depth},
                                          {"ready_keep", &p->ready_keep},
                                          {"ready_block_side", &p->ready_block_side},
                                          {"ready_block_clearance", &p->ready_block_clearance},
                                          {"ready_sweep_keep", &p->ready_sweep_keep}};
  if (auto it = reals.find(name); it != reals.end()) {
    *it->second = v;
  } else if (name == "goal_side") {
    p->goal_side = static_cast<int>(v);
  } else if (name == "keeper_only") {
    p->keeper_only = static_cast<int>(v);
  } else {
    throw UsageError("--param: no parameter '" + name + "'");
  }
}

// An arm: NAME or NAME:PARAM=V:PARAM=V (the parameters beyond --param's for this arm only).
Rule ParseArm(const std::string& spec, const std::vector<std::string>& params) {
  std::stringstream s(spec);
  std::string part;
  std::getline(s, part, ':');
  const std::map<std::string, Rule> table = RuleTable();
  auto it = table.find(part);
  if (it == table.end()) {
    std::string names;
    for (const auto& [n, r] : table) names += " " + n;
    throw UsageError("--rules: no rule '" + part + "' (rules:" + names + ")");
  }
  Rule r = it->second;
  r.name = spec;
  for (const std::string& kv : params) SetParam(&r.p, kv);
  while (std::getline(s, part, ':')) SetParam(&r.p, part);
  return r;
}

// ---------------------------------------------------------------------------------------------
// What R's rule sees: the agent's own scene (agent::SceneTracker: velocities over its window,
// restarted at placements, held play and teleports).
using agent::SceneTracker;

// One robot's rule state: which clause holds, since when; the teacher's hysteresis.
struct RuleState {
  int active = -1;  // clause index
  int held = 0;     // frames it has held
  LabelClass teacher = LabelClass::kNone;
};

struct Judged {
  int clause = -1;
  Action action = Action::kSweep;
  LabelClass cls = LabelClass::kNone;  // for kSweep / kBlock / kTeacher: the class to force
};

class RuleJudge {
 public:
  RuleJudge(const Rule& rule, const FieldGeometry& field, Side side, double position_noise,
            int hold_frames)
      : rule_(rule), field_(field), side_(side), hold_frames_(hold_frames) {
    teacher_.readiness.position_noise = position_noise;
    situation_ = rules::NoiseAwareSituation(SituationParams{}, position_noise);
  }

  const SituationParams& situation_params() const { return situation_; }

  // Whether clause c's trigger holds (relaxed when it is the one holding).
  bool Holds(const Clause& c, const Scene& s, const SituationVector& v, bool relax) const {
    const Params& p = rule_.p;
    const double k = relax ? 1.2 : 1.0;
    const double loosen = relax ? 0.03 : 0.0;
    const double mx = side_ == Side::kPosX ? -1.0 : 1.0;
    const Vec2 ball = s.ball * mx;
    const Vec2 home = s.home.position * mx;
    const int goal_side = c.goal_side == -2 ? p.goal_side : c.goal_side;
    if (goal_side == 1 && !(home.x < ball.x)) return false;
    if (goal_side == 0 && home.x < ball.x) return false;
    const double danger = p.danger * rules::GoalWidthScale(field_) * k;
    switch (c.trigger) {
      case Trigger::kThreat:
        return v[kDIRG] <= (0.5 * field_.goal_width + p.mouth_margin) * k &&
               v[kDBO] <= p.reach * k && v[kDBO] <= v[kDBR] - p.lead + loosen &&
               v[kDBRG] <= danger && v[kThetaBO] <= std::min(p.angle * k, 3.14159265358979);
      case Trigger::kPress:
        return ball.x <= p.ball_x + loosen && v[kDBRG] <= danger &&
               v[kDBO] <= v[kDBR] - p.lead + loosen;
      case Trigger::kSweep: {
        const rules::TeacherOptions& t = teacher_;
        return ball.x <= t.sweep_ball_x + loosen &&
               v[kDBRG] <= t.sweep_danger_distance * rules::GoalWidthScale(field_) * k &&
               v[kDBO] <= t.sweep_opponent_reach * k && v[kDBR] <= t.sweep_reach * k &&
               v[kDBR] <= v[kDBO] + t.sweep_lead + loosen;
      }
      case Trigger::kTeacher:
        return false;  // Judge decides it
    }
    return false;
  }

  Judged Judge(const Scene& s, RuleState* st) const {
    Judged out;
    if (!s.has_opponent) {
      st->active = -1;
      return out;
    }
    const SituationVector v = ComputeSituation(field_, side_, s, situation_);
    // The teacher's classes (JudgeFrame with its own hysteresis) once a frame, as
    // rules::LivePolicy is called; a teacher clause holds exactly while they do (no --hold).
    LabelClass teacher = LabelClass::kNone;
    const bool has_teacher =
        std::any_of(rule_.clauses.begin(), rule_.clauses.end(),
                    [](const Clause& c) { return c.trigger == Trigger::kTeacher; });
    if (has_teacher) teacher = rules::JudgeFrame(field_, side_, s, v, st->teacher, teacher_);
    st->teacher = teacher;
    auto holds = [&](int i, bool relax) {
      const Clause& c = rule_.clauses[static_cast<std::size_t>(i)];
      if (c.trigger == Trigger::kTeacher) return teacher != LabelClass::kNone;
      return Holds(c, s, v, relax);
    };
    int chosen = -1;
    const bool active_teacher =
        st->active >= 0 &&
        rule_.clauses[static_cast<std::size_t>(st->active)].trigger == Trigger::kTeacher;
    if (st->active >= 0 && (active_teacher ? holds(st->active, true)
                                           : st->held < hold_frames_ || holds(st->active, true))) {
      chosen = st->active;
    } else {
      for (int i = 0; i < static_cast<int>(rule_.clauses.size()); ++i)
        if (holds(i, false)) {
          chosen = i;
          break;
        }
    }
    if (chosen != st->active) st->held = 0;
    st->active = chosen;
    if (chosen >= 0) ++st->held;
    if (chosen < 0) return out;
    const Clause& c = rule_.clauses[static_cast<std::size_t>(chosen)];
    out.clause = chosen;
    out.action = c.action;
    if (c.action == Action::kSweep) out.cls = LabelClass::kSweepBall;
    if (c.action == Action::kBlock) out.cls = LabelClass::kBlock;
    if (c.action == Action::kTeacher) {
      out.cls = teacher != LabelClass::kNone ? teacher : LabelClass::kSweepBall;
      out.action = out.cls == LabelClass::kBlock ? Action::kBlock : Action::kSweep;
    }
    return out;
  }

 private:
  const Rule& rule_;
  FieldGeometry field_;
  Side side_;
  int hold_frames_;
  rules::TeacherOptions teacher_;
  SituationParams situation_;
};

// ---------------------------------------------------------------------------------------------
// The game: the truth the simulator had, the frame clock, and what the rule did.

struct Truth {
  bool valid = false;
  std::int64_t frame = 0;
  Scene scene;  // R = robot 0, O = robot K (one on one: 1)
};

struct Episode {
  int robot = 0;
  std::int64_t start = 0;
  std::int64_t frames = 0;
  std::string action;
  std::int64_t agree = 0;  // frames the truth rule fired the same action
};

struct Diagnostics {
  long frames = 0;  // in-play frames with truth
  double ball_p_sq = 0, ball_v_sq = 0, opp_v_sq = 0, theta_bo_sq = 0, v_b_sq = 0, v_o_sq = 0,
         d_irg_abs = 0;
  long fire_noisy = 0, fire_truth = 0, fire_both = 0;  // frames the rule fires (any action)
  long class_mismatch = 0;                             // both fire, different action
  // Paper classes, [0] sweep_ball, [1] block: frames the rule wanted, frames the ASM's module
  // ran them (R's readiness refuses the others), frames it ran the class wanted.
  std::array<long, 2> wanted{}, ran{}, ran_wanted{};
  // Why a running class stopped (one on one): stops, of them with the rule's class gone, with
  // the class on but R's readiness (running) refused on the observed positions, and of those
  // with the truth's positions ready (--truth); the rest (class on, ready) the module's
  // hysteresis or the final selection.
  std::array<long, 2> stops{}, stop_class{}, stop_ready{}, stop_ready_truth_ok{};
  void Add(const Diagnostics& d) {
    for (std::size_t c = 0; c < 2; ++c) {
      stops[c] += d.stops[c];
      stop_class[c] += d.stop_class[c];
      stop_ready[c] += d.stop_ready[c];
      stop_ready_truth_ok[c] += d.stop_ready_truth_ok[c];
    }
    frames += d.frames;
    ball_p_sq += d.ball_p_sq;
    ball_v_sq += d.ball_v_sq;
    opp_v_sq += d.opp_v_sq;
    theta_bo_sq += d.theta_bo_sq;
    v_b_sq += d.v_b_sq;
    v_o_sq += d.v_o_sq;
    d_irg_abs += d.d_irg_abs;
    fire_noisy += d.fire_noisy;
    fire_truth += d.fire_truth;
    fire_both += d.fire_both;
    class_mismatch += d.class_mismatch;
    for (std::size_t c = 0; c < 2; ++c) {
      wanted[c] += d.wanted[c];
      ran[c] += d.ran[c];
      ran_wanted[c] += d.ran_wanted[c];
    }
  }
};

struct Shared {
  std::int64_t frame = 0;
  Truth truth;
  std::vector<Episode> episodes;
  Diagnostics diag;
  long fires = 0;
  long move_frames = 0;
};

// R's team: the baseline team's agents, each robot's rule acting as above.
class RuleTeam final : public team::TeamController {
 public:
  RuleTeam(std::vector<agent::Agent> agents, const Rule& rule, const game::GameConfig& g,
           std::shared_ptr<Shared> shared, std::vector<std::shared_ptr<LabelClass>> forced,
           bool act, bool truth)
      : agents_(std::move(agents)),
        rule_(rule),
        shared_(std::move(shared)),
        forced_(std::move(forced)),
        act_(act),
        truth_(truth) {
    const double fp = g.world.frame_period;
    const int hold = std::max(1, static_cast<int>(std::lround(rule.p.hold / fp)));
    const agent::AgentConfig& a = agents_.front().config();
    const double window =
        rule.p.window > 0 ? rule.p.window : a.intervention.situation.velocity_window;
    for (std::size_t k = 0; k < agents_.size(); ++k) {
      judges_.emplace_back(rule_, a.field, a.side, g.world.position_noise, hold);
      truth_judges_.emplace_back(rule_, a.field, a.side, 0.0, hold);
      trackers_.emplace_back(window, a.supervisor.teleport_distance);
      states_.emplace_back();
      truth_states_.emplace_back();
      open_.push_back(-1);
    }
    params_.keeper_gap = rule.p.keeper_gap;
    params_.guard_depth = rule.p.guard_depth;
  }

  std::vector<agent::Decision> Step(const team::TeamObservation& o) override {
    const std::int64_t f = shared_->frame;
    const std::size_t n = agents_.size();
    std::vector<Judged> judged(n);
    std::vector<agent::Observation> obs(n);
    std::vector<Scene> scenes(n);
    // The robot nearest R's goal: the keeper for guard and keeper_out three a side.
    std::size_t keeper = 0, chaser = 0;
    {
      const Vec2 goal = agents_.front().config().field.GoalCentre(agents_.front().config().side);
      for (std::size_t k = 1; k < n; ++k) {
        if (Distance(o.own[k].position, goal) < Distance(o.own[keeper].position, goal)) keeper = k;
        if (Distance(o.own[k].position, o.ball) < Distance(o.own[chaser].position, o.ball))
          chaser = k;
      }
    }
    for (std::size_t k = 0; k < n; ++k) {
      obs[k] = team::RobotObservation(o, k);
      scenes[k] = trackers_[k].Step(obs[k]);
      if (o.state == PlayState::kPlay && !rule_.clauses.empty()) {
        judged[k] = judges_[k].Judge(scenes[k], &states_[k]);
        const Action act = judged[k].action;
        const bool keeper_move =
            act == Action::kGuard || act == Action::kKeeperOut || act == Action::kBlock;
        if (n > 1 && rule_.p.keeper_only && judged[k].clause >= 0 &&
            (keeper_move ? k != keeper : k != chaser))
          judged[k] = Judged{};
      } else {
        // Out of play the clause lets go; the teacher's class is kept, as rules::LivePolicy
        // keeps it (the agent's module does not call it then).
        states_[k].active = -1;
        states_[k].held = 0;
      }
      if (k < forced_.size() && forced_[k])
        *forced_[k] = act_ && judged[k].clause >= 0 ? judged[k].cls : LabelClass::kNone;
    }
    std::vector<agent::Decision> out;
    out.reserve(n);
    for (std::size_t k = 0; k < n; ++k) out.push_back(agents_[k].Step(obs[k]));
    for (std::size_t k = 0; k < n; ++k) {
      std::string action;  // what ran this frame for the rule ("" = nothing)
      const Judged& j = judged[k];
      if (j.clause >= 0 && (j.action == Action::kGuard || j.action == Action::kKeeperOut ||
                            j.action == Action::kClearWing)) {
        if (act_) {
          const agent::DefenceMove m = j.action == Action::kGuard ? agent::DefenceMove::kGuard
                                       : j.action == Action::kKeeperOut
                                           ? agent::DefenceMove::kKeeperOut
                                           : agent::DefenceMove::kClearWing;
          const link::RobotCommand cmd =
              agent::DefenceCommand(m, agents_[k].config(), obs[k], params_);
          out[k].command = cmd;
          agents_[k].CommandSent(cmd);
          ++shared_->move_frames;
        }
        action = ActionName(j.action);
      } else if (act_ && out[k].intervention != agent::ActionId::kUnknown) {
        action = out[k].intervention == agent::ActionId::kBlock ? "block" : "sweep";
      } else if (!act_ && j.clause >= 0) {
        action = ActionName(j.action);  // the shadow: what the rule would have run
      }
      {
        Diagnostics& d = shared_->diag;
        const int want = j.clause < 0                      ? -1
                         : j.cls == LabelClass::kSweepBall ? 0
                         : j.cls == LabelClass::kBlock     ? 1
                                                           : -1;
        const int got = !act_                                                ? -1
                        : out[k].intervention == agent::ActionId::kSweepBall ? 0
                        : out[k].intervention == agent::ActionId::kBlock     ? 1
                                                                             : -1;
        if (want >= 0) ++d.wanted[static_cast<std::size_t>(want)];
        if (got >= 0) ++d.ran[static_cast<std::size_t>(got)];
        if (got >= 0 && got == want) ++d.ran_wanted[static_cast<std::size_t>(got)];
      }
      // The truth rule on the simulator's scene (one on one), for the diagnostics.
      std::string truth_action;
      if (truth_ && n == 1 && o.state == PlayState::kPlay && shared_->truth.valid &&
          shared_->truth.frame == f && !rule_.clauses.empty()) {
        const Scene& ts = shared_->truth.scene;
        const Judged tj = truth_judges_[k].Judge(ts, &truth_states_[k]);
        if (tj.clause >= 0) truth_action = ActionName(tj.action);
        Diagnostics& d = shared_->diag;
        const Scene& rs = scenes[k];
        ++d.frames;
        const Vec2 eb = rs.ball_velocity - ts.ball_velocity;
        const Vec2 eo = rs.opponent_velocity - ts.opponent_velocity;
        d.ball_v_sq += Dot(eb, eb);
        d.opp_v_sq += Dot(eo, eo);
        const agent::AgentConfig& a = agents_[k].config();
        const SituationVector vn =
            ComputeSituation(a.field, a.side, rs, judges_[k].situation_params());
        // The same variables from the truth (the noisy scene's parameters: the error of the
        // estimate, not of the still-speed allowance).
        const SituationVector vt =
            ComputeSituation(a.field, a.side, ts, judges_[k].situation_params());
        const Vec2 ep = rs.ball - ts.ball;
        d.ball_p_sq += Dot(ep, ep);
        d.theta_bo_sq += (vn[kThetaBO] - vt[kThetaBO]) * (vn[kThetaBO] - vt[kThetaBO]);
        d.v_b_sq += (vn[kVB] - vt[kVB]) * (vn[kVB] - vt[kVB]);
        d.v_o_sq += (vn[kVO] - vt[kVO]) * (vn[kVO] - vt[kVO]);
        d.d_irg_abs += std::abs(vn[kDIRG] - vt[kDIRG]);
        const bool fn = j.clause >= 0, ft = tj.clause >= 0;
        d.fire_noisy += fn;
        d.fire_truth += ft;
        d.fire_both += fn && ft;
        d.class_mismatch += fn && ft && j.action != tj.action;
      }
      Track(k, f, action, truth_action);
      // Why a running sweep_ball or block stopped this frame.
      const int now = !act_                                                ? -1
                      : out[k].intervention == agent::ActionId::kSweepBall ? 0
                      : out[k].intervention == agent::ActionId::kBlock     ? 1
                                                                           : -1;
      if (prev_ran_.size() < n) prev_ran_.assign(n, -1);
      if (prev_ran_[k] >= 0 && now != prev_ran_[k] && o.state == PlayState::kPlay) {
        const auto c = static_cast<std::size_t>(prev_ran_[k]);
        Diagnostics& d = shared_->diag;
        ++d.stops[c];
        const LabelClass want = c == 0 ? LabelClass::kSweepBall : LabelClass::kBlock;
        if (j.cls != want) {
          ++d.stop_class[c];
        } else {
          const agent::AgentConfig& a = agents_[k].config();
          const rules::ReadinessParams& rp = a.intervention.readiness;
          auto ready = [&](const Scene& sc) {
            if (c == 0)
              return rules::SweepReady(a.field, a.side, sc.ball, sc.home.position, true, rp);
            return rules::BlockReady(a.field, a.side, sc.ball, sc.home.position,
                                     agent::BlockTarget(a, sc), true, rp);
          };
          if (!ready(scenes[k])) {
            ++d.stop_ready[c];
            if (truth_ && n == 1 && shared_->truth.valid && shared_->truth.frame == f &&
                ready(shared_->truth.scene))
              ++d.stop_ready_truth_ok[c];
          }
        }
      }
      prev_ran_[k] = now;
    }
    return out;
  }

  void Reset() override {
    for (agent::Agent& a : agents_) a.Reset();
  }

  // The episodes still running when the game ends.
  ~RuleTeam() override {
    for (std::size_t k = 0; k < open_.size(); ++k) Close(k);
  }

 private:
  void Close(std::size_t k) {
    if (open_[k] < 0) return;
    shared_->episodes.push_back(current_[k]);
    open_[k] = -1;
  }

  void Track(std::size_t k, std::int64_t f, const std::string& action,
             const std::string& truth_action) {
    if (open_[k] >= 0 && action != current_[k].action) Close(k);
    if (!action.empty()) {
      if (open_[k] < 0) {
        open_[k] = 1;
        if (current_.size() <= k) current_.resize(k + 1);
        current_[k] = Episode{static_cast<int>(k), f, 0, action, 0};
        ++shared_->fires;
      }
      ++current_[k].frames;
      current_[k].agree += truth_action == action;
    }
  }

  std::vector<agent::Agent> agents_;
  const Rule& rule_;
  std::shared_ptr<Shared> shared_;
  std::vector<std::shared_ptr<LabelClass>> forced_;
  bool act_;
  bool truth_;
  agent::DefenceParams params_;
  std::vector<RuleJudge> judges_, truth_judges_;
  std::vector<SceneTracker> trackers_;
  std::vector<RuleState> states_, truth_states_;
  std::vector<int> open_;
  std::vector<int> prev_ran_;  // the class the module ran last frame per robot (-1 none)
  std::vector<Episode> current_;
};

struct ArmGame {
  std::array<int, 2> goals{};
  long fires = 0;
  long move_frames = 0;
  std::vector<Episode> episodes;
  std::vector<io::Event> events;
  Diagnostics diag;
};

// Plays game `index` with R's `rule` (act: the rule acts; false: it only watches).
ArmGame PlayArm(const Options& o, const Rule& rule, int index, bool act) {
  game::TournamentOptions t;
  t.games = o.first_game + o.games;
  t.minutes = o.minutes;
  t.seed = o.seed;
  t.field = o.field;
  t.position_noise = o.position_noise;
  t.heading_noise = o.heading_noise;
  t.team_size = o.team_size;
  if (rule.product_teacher && act) {
    t.make_policy = [noise = o.position_noise](const FieldGeometry& field, Side side) {
      rules::TeacherOptions opts;
      opts.readiness.position_noise = noise;
      return agent::InterventionPolicy(rules::LivePolicy(field, side, opts));
    };
    t.policy_name = "teacher";  // the name soty-play match --teacher gives it
  }
  game::GameConfig c = game::TournamentGame(t, std::nullopt, index);
  auto shared = std::make_shared<Shared>();
  const bool own_team = !rule.clauses.empty();
  if (own_team) {
    c.controllers = [&rule, shared, act, truth = o.truth](
                        int team,
                        const game::GameConfig& g) -> std::unique_ptr<team::TeamController> {
      const auto ti = static_cast<std::size_t>(team);
      const pipeline::Intervention own{g.model, g.policy};
      if (team != 0) return pipeline::IndependentTeam(g.teams[ti].agent, team, g.team_size, own);
      std::vector<agent::Agent> agents;
      std::vector<std::shared_ptr<LabelClass>> forced;
      const bool paper =
          std::any_of(rule.clauses.begin(), rule.clauses.end(), [](const Clause& cl) {
            return cl.action == Action::kSweep || cl.action == Action::kBlock ||
                   cl.action == Action::kTeacher;
          });
      agent::AgentConfig ra = g.teams[ti].agent;
      ra.intervention.readiness.keep_margin += rule.p.ready_keep;
      ra.intervention.readiness.block_goal_side += rule.p.ready_block_side;
      ra.intervention.readiness.block_clearance += rule.p.ready_block_clearance;
      ra.intervention.readiness.sweep_keep_angle += rule.p.ready_sweep_keep;
      for (int k = 0; k < g.team_size; ++k) {
        if (paper && act) {
          auto cls = std::make_shared<LabelClass>(LabelClass::kNone);
          forced.push_back(cls);
          agents.emplace_back(
              ra, agent::InterventionPolicy([cls](const Scene&, const SituationVector&) {
                return std::array<double, 2>{*cls == LabelClass::kSweepBall ? 1.0 : 0.0,
                                             *cls == LabelClass::kBlock ? 1.0 : 0.0};
              }));
        } else {
          agents.push_back(own.MakeAgent(g.teams[ti].agent, team));
          forced.push_back(nullptr);
        }
      }
      return std::make_unique<RuleTeam>(std::move(agents), rule, g, shared, std::move(forced), act,
                                        truth);
    };
    c.controller_name = "rule:" + rule.name;
  }
  const int robots = c.team_size;
  c.on_frame = [shared, robots](const sim::World& w) {
    shared->frame = w.frame();
    Truth& tr = shared->truth;
    tr.valid = true;
    tr.frame = w.frame();
    tr.scene.ball = w.ball();
    tr.scene.ball_velocity = w.ball_velocity();
    tr.scene.home = w.robot(0);
    tr.scene.home_velocity = w.robot_velocity(0);
    tr.scene.opponent = w.robot(robots);
    tr.scene.opponent_velocity = w.robot_velocity(robots);
  };
  const game::GameResult r = game::RunGame(c);
  ArmGame out;
  out.goals = {r.teams[0].goals, r.teams[1].goals};
  out.fires = shared->fires;
  out.move_frames = shared->move_frames;
  out.episodes = std::move(shared->episodes);
  out.events = r.events;
  out.diag = shared->diag;
  return out;
}

double Pct(long part, long whole) {
  return whole > 0 ? 100.0 * static_cast<double>(part) / static_cast<double>(whole) : 0.0;
}

std::string Ci(const stats::MeanEstimate& m) {
  char buf[96];
  if (m.ci)
    std::snprintf(buf, sizeof buf, "%+.3f [%+.3f, %+.3f]", m.mean, m.ci->low, m.ci->high);
  else
    std::snprintf(buf, sizeof buf, "%+.3f", m.mean);
  return buf;
}

int Run(const Options& o) {
  if (o.out.empty()) throw UsageError("--out PREFIX");
  if (o.team_size != 1 && o.team_size != 3) throw UsageError("--team-size must be 1 or 3");
  if (o.truth && o.team_size != 1) throw UsageError("--truth is one on one only");
  if (!FieldGeometry::FromName(o.field)) throw UsageError("--field: mirosot96 or vss3v3");
  std::vector<Rule> arms;
  {
    std::stringstream s(o.rules);
    std::string name;
    while (std::getline(s, name, ',')) arms.push_back(ParseArm(name, o.params));
  }
  if (arms.empty() || arms.front().name != "control")
    throw UsageError("--rules must start with control: every arm is paired against it");
  const std::string games_path = o.out + ".games.csv";
  const std::string ep_path = o.out + ".episodes.csv";
  std::ofstream gcsv(games_path), ecsv(ep_path);
  if (!gcsv) throw DataError(games_path, "", "cannot write");
  if (!ecsv) throw DataError(ep_path, "", "cannot write");
  gcsv << "arm,game,goals_for,goals_against,fires,move_frames\n";
  ecsv << "arm,game,robot,start,frames,action,for,against,truth_agree\n";
  const double fp = 1.0 / 60.0;
  const auto horizon = static_cast<std::int64_t>(std::lround(o.horizon / fp));
  std::vector<double> control_diff;
  std::printf(
      "%d games (tournament seed %llu, games %d-%d), field %s, noise %.4g m / %.4g rad, "
      "team size %d\n",
      o.games, static_cast<unsigned long long>(o.seed), o.first_game, o.first_game + o.games - 1,
      o.field.c_str(), o.position_noise, o.heading_noise, o.team_size);
  std::printf(
      "| rule | games | goals R : O | mean R - O, 95%% CI | paired vs control, 95%% CI | "
      "fires a game |\n|---|---|---|---|---|---|\n");
  for (std::size_t a = 0; a < arms.size(); ++a) {
    const Rule& rule = arms[a];
    const int shadow_runs = (o.shadow && a > 0 && !rule.clauses.empty()) ? 1 : 0;
    std::vector<ArmGame> played(static_cast<std::size_t>(o.games) * (1 + shadow_runs));
    ParallelFor(static_cast<int>(played.size()), o.threads, [&](int i) {
      const int g = o.first_game + i % o.games;
      const bool act = i < o.games;
      played[static_cast<std::size_t>(i)] = PlayArm(o, rule, g, act);
    });
    std::vector<double> diff, paired;
    long gf = 0, ga = 0, fires = 0;
    Diagnostics diag;
    for (int i = 0; i < o.games; ++i) {
      const ArmGame& p = played[static_cast<std::size_t>(i)];
      const double d = p.goals[0] - p.goals[1];
      diff.push_back(d);
      if (a == 0) control_diff.push_back(d);
      paired.push_back(d - control_diff[static_cast<std::size_t>(i)]);
      gf += p.goals[0];
      ga += p.goals[1];
      fires += p.fires;
      diag.Add(p.diag);
      gcsv << rule.name << ',' << o.first_game + i << ',' << p.goals[0] << ',' << p.goals[1] << ','
           << p.fires << ',' << p.move_frames << '\n';
    }
    for (std::size_t i = 0; i < played.size(); ++i) {
      const ArmGame& p = played[i];
      const std::string arm =
          i < static_cast<std::size_t>(o.games) ? rule.name : rule.name + "@control";
      for (const Episode& e : p.episodes) {
        const std::array<int, 2> w = game::WindowGoals(p.events, e.start, e.start + horizon);
        ecsv << arm << ',' << o.first_game + static_cast<int>(i % static_cast<std::size_t>(o.games))
             << ',' << e.robot << ',' << e.start << ',' << e.frames << ',' << e.action << ','
             << w[0] << ',' << w[1] << ','
             << (o.truth ? static_cast<double>(e.agree) / static_cast<double>(e.frames) : -1.0)
             << '\n';
      }
    }
    gcsv.flush();
    ecsv.flush();
    const stats::MeanEstimate m = stats::EstimateMean(diff);
    const stats::MeanEstimate pm = stats::EstimateMean(paired);
    std::printf("| %s | %d | %ld : %ld | %s | %s | %.1f |\n", rule.name.c_str(), o.games, gf, ga,
                Ci(m).c_str(), a == 0 ? "0" : Ci(pm).c_str(), static_cast<double>(fires) / o.games);
    if (o.truth && diag.frames > 0) {
      const double nf = static_cast<double>(diag.frames);
      std::printf(
          "  truth: %ld frames; rms error ball position %.4f m, ball velocity %.3f m/s, O "
          "velocity %.3f m/s, "
          "theta_BO %.3f rad, V_B %.3f m/s, V_O %.3f m/s; mean |D_IRG error| %.3f m\n",
          diag.frames, std::sqrt(diag.ball_p_sq / nf), std::sqrt(diag.ball_v_sq / nf),
          std::sqrt(diag.opp_v_sq / nf), std::sqrt(diag.theta_bo_sq / nf),
          std::sqrt(diag.v_b_sq / nf), std::sqrt(diag.v_o_sq / nf), diag.d_irg_abs / nf);
      std::printf(
          "  truth: rule fires on %ld noisy frames, %ld true frames, %ld both (%.0f%% of "
          "the noisy, %.0f%% of the true), %ld of them another action\n",
          diag.fire_noisy, diag.fire_truth, diag.fire_both, Pct(diag.fire_both, diag.fire_noisy),
          Pct(diag.fire_both, diag.fire_truth), diag.class_mismatch);
    }
    for (std::size_t c = 0; c < 2 && diag.wanted[0] + diag.wanted[1] > 0; ++c)
      std::printf(
          "  stops: %s stopped %.1f times a game: the class gone %.0f%%, readiness "
          "refused %.0f%% (the truth ready in %.0f%% of those), the rest %.0f%%\n",
          c == 0 ? "sweep" : "block", static_cast<double>(diag.stops[c]) / o.games,
          Pct(diag.stop_class[c], diag.stops[c]), Pct(diag.stop_ready[c], diag.stops[c]),
          Pct(diag.stop_ready_truth_ok[c], diag.stop_ready[c]),
          Pct(diag.stops[c] - diag.stop_class[c] - diag.stop_ready[c], diag.stops[c]));
    if (diag.wanted[0] + diag.wanted[1] > 0)
      std::printf(
          "  readiness: sweep wanted %.1f frames a game, ran %.0f%% of them; block wanted "
          "%.1f, ran %.0f%%\n",
          static_cast<double>(diag.wanted[0]) / o.games, Pct(diag.ran_wanted[0], diag.wanted[0]),
          static_cast<double>(diag.wanted[1]) / o.games, Pct(diag.ran_wanted[1], diag.wanted[1]));
    std::fflush(stdout);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"teacher_lab: live intervention rules for R against the plain ASM, paired"};
  Options o;
  app.add_option("--games", o.games, "Games an arm");
  app.add_option("--first-game", o.first_game, "Index of the first game of the tournament seed");
  app.add_option("--minutes", o.minutes, "Minutes a game");
  app.add_option("--seed", o.seed, "Tournament seed (game i: game::GameSeed(seed, i))");
  app.add_option("--field", o.field, "mirosot96 or vss3v3");
  app.add_option("--team-size", o.team_size, "Robots a team: 1 or 3 (baseline teams)");
  app.add_option("--position-noise", o.position_noise, "Camera noise (m)");
  app.add_option("--heading-noise", o.heading_noise, "Camera noise (rad)");
  app.add_option("--rules", o.rules, "Comma-separated arms, control first (NAME[:PARAM=V...])");
  app.add_option("--param", o.params, "PARAM=VALUE for every arm's rule (repeatable)");
  app.add_option("--horizon", o.horizon, "Seconds after an episode over which goals count");
  app.add_option("--threads", o.threads, "Worker threads");
  app.add_flag("--shadow", o.shadow, "Also run each rule watching only in the control's games");
  app.add_flag("--truth", o.truth, "The noise diagnostics against the simulator's truth");
  app.add_option("--out", o.out, "Output prefix (PREFIX.games.csv, PREFIX.episodes.csv)");
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "teacher_lab: %s\n", e.what());
    return 2;
  }
}

#pragma once
// Branched replays: a simulated game is deterministic given its config, so it can be played
// again exactly and, from any frame, branched by forcing R's intervention (sweep_ball, block or
// none) for a stretch through its agent::InterventionPolicy, to count the goals that follow.
// The method of research/rollout_lab.cpp (research/notebook/sections-17-19.md, section 19) and
// of `soty-label outcomes` (docs/labelling.md "Did my labels matter?"). Each branch replays the
// game from its start (the world has no snapshot).
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "soty/agent/agent.hpp"
#include "soty/features/labels.hpp"
#include "soty/game/match.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"

namespace soty::game {

/// Goals of each team (team 0 = R, team 1 = O) among `events` in frames (from, to].
std::array<int, 2> WindowGoals(const std::vector<io::Event>& events, std::int64_t from,
                               std::int64_t to);

/// A forced move: the command R's robot is sent this frame in place of its own decision's,
/// from its agent's config and its observation (team::RobotObservation), e.g.
/// agent::DefenceCommand.
using ForcedCommand =
    std::function<link::RobotCommand(const agent::AgentConfig&, const agent::Observation&)>;

/// One branch of a game: R plays `config`'s own intervention (its model or policy, or none)
/// except over frames [from, from + hold_frames), where its intervention outputs are forced to
/// `forced` (sweep_ball or block: that output 1 and the other 0; none: both 0). The ASM still
/// checks R's readiness before a forced sweep or block fires (docs/asm.md "Preconditions").
/// With `command`, R's robot is instead sent that command over the stretch (its agent still
/// steps and is told the command sent, agent::Agent::CommandSent). Three a side (the baseline
/// teams, GameConfig::controllers empty, as soty-record sim --team-size 3 plays), the stretch
/// forces R's robot `robot` only; its teammates play on.
struct BranchSpec {
  std::int64_t from = 0;         ///< first forced frame, >= 0
  std::int64_t hold_frames = 0;  ///< frames forced; 0 = R's own play throughout (a replay)
  LabelClass forced = LabelClass::kNone;
  ForcedCommand command;  ///< in place of `forced` when set (forced must then be none)
  int robot = 0;          ///< R's robot the stretch forces, 0..team_size-1 (its id)
  std::int64_t to = 0;    ///< the last frame that counts; the game stops soon after it, >= from
  bool keep_log = false;  ///< keep the branch's whole log (BranchResult::log)
};

struct BranchResult {
  std::vector<io::Event> events;  ///< the referee's events of the branch, as RunGame gives them
  /// The ball's true x towards O's goal after frame `to`, metres in R's frame (+ = towards O).
  double progress = 0.0;
  std::optional<io::GameLog> log;  ///< with BranchSpec::keep_log
};

/// Plays `config` (one on one, or three a side with the baseline teams; no log file:
/// record_path and writer are ignored) as `spec` says. A spec with a command, and every
/// three-a-side branch, plays R's robots through a controller of the branch's own (each robot
/// the agent the baseline team gives it), which with nothing forced plays the game itself.
/// Thread-safe (RunGame is). Throws UsageError for an invalid config or spec.
BranchResult Branch(const GameConfig& config, const BranchSpec& spec);

/// The config of a game that `soty-record sim` recorded (game::TrainingGame with its field,
/// noise, conditions and length), rebuilt from the log's header and notes, and checked: its
/// UUID (GameConfig::Hash of every setting) must be the log's. Throws DataError naming `path`
/// and why otherwise: a log from a camera or the network (source video or udp), notes that do
/// not say which training game it is, or a game this build does not rebuild exactly (another
/// version's config, soty-play match's games, a custom field).
GameConfig RebuildRecordedGame(const io::GameLogHeader& header, std::int64_t num_frames,
                               const std::string& path);

/// `soty-label outcomes`: what each labelled interval would have changed.
struct OutcomeOptions {
  double window = 4.0;  ///< seconds after each interval's start over which goals count, > 0
  /// Frames of the placebo branch: R made to sweep_ball this long from the interval's start
  /// (the anti-chattering hold lengthens it to its minimum), a perturbation with no intended
  /// effect whose changes show how often chance alone changes a goal. >= 1.
  int placebo_frames = 1;
  int threads = 1;  ///< worker threads for the branches (the result does not depend on it)
  bool IsValid(std::string* why) const;
};

/// One labelled interval's branches: goals (R, O) in (start, start + window] frames.
struct LabelOutcome {
  io::LabelInterval interval;
  std::int64_t window_end = 0;    ///< the window's last frame (the log's last at most)
  std::array<int, 2> own{};       ///< R plays its own ASM (the recorded game)
  std::array<int, 2> labelled{};  ///< R takes the labelled class over the interval
  std::array<int, 2> placebo{};   ///< the placebo branch
  /// (R - O) of the labelled branch minus (R - O) of R's own play.
  int difference() const { return (labelled[0] - labelled[1]) - (own[0] - own[1]); }
  int placebo_difference() const { return (placebo[0] - placebo[1]) - (own[0] - own[1]); }
};

struct OutcomeReport {
  std::string log_path;
  double window = 0.0;             ///< seconds
  std::vector<LabelOutcome> rows;  ///< one per labelled interval, in the labels' order
  int better = 0;                  ///< labels whose branch changed R - O in R's favour
  int worse = 0;                   ///< ... against R
  int placebo_changed = 0;         ///< placebo branches that changed R - O either way
};

/// Rebuilds the game of `log_path` (RebuildRecordedGame), replays it and checks the replay's
/// frames against the log's (ContentHash; DataError naming the file if they differ), then
/// branches it at every interval of `labels_path` (read for that log). Deterministic.
OutcomeReport LabelOutcomes(const std::string& log_path, const std::string& labels_path,
                            const OutcomeOptions& options);

/// The report as CSV: header start_frame,end_frame,class,annotator,window_end,
/// own_for,own_against,labelled_for,labelled_against,difference,placebo_for,placebo_against,
/// placebo_difference; one row per interval ("for" = R's goals, "against" = O's).
std::string OutcomeCsv(const OutcomeReport& report);
/// The one-line summary: how many labels changed a goal either way, and the placebo's count.
std::string OutcomeSummary(const OutcomeReport& report);

}  // namespace soty::game

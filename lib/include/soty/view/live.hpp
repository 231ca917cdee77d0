#pragma once
// The operator at the replay window (docs/team.md, "The operator"): a team of three a side
// shown while its game is played, frame by frame, with a key that cycles the team's strategy
// (Shim, Kim et al. 1997, section 6.2: the human operator switches strategies during the
// game). LiveStrategyController wraps the team's zone controller: each Step it draws the
// frame (when a window is open), reads the key (the window's, or the scripted key of that
// frame), switches the strategy through team::ZoneController::SetStrategy, then lets the
// zone controller decide. Scripted keys drive the same path without a display (tests).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "soty/io/gamelog.hpp"
#include "soty/team/roles.hpp"
#include "soty/team/zone_controller.hpp"
#include "soty/view/render.hpp"

namespace soty::view {

/// The key that cycles the strategy (the next one of the strategies file, after the last the
/// first).
inline constexpr int kStrategyKey = 's';

/// A key pressed at a frame of the game (scripted keys).
struct ScriptedKey {
  std::int64_t frame = 0;  ///< the game's frame (0 = the first), >= 0
  int key = 0;             ///< the key's character
};

/// Parses a keys file's text: one `FRAME KEY` a line (the key a single printable character,
/// e.g. `300 s`); blank lines and lines starting with '#' are skipped. Throws DataError naming
/// `path` and the line for anything else, or frames out of order.
std::vector<ScriptedKey> ParseScriptedKeys(const std::string& text, const std::string& path);
/// Reads and parses a keys file (DataError when it cannot be read).
std::vector<ScriptedKey> ReadScriptedKeys(const std::string& path);

struct LiveViewOptions {
  bool window = true;  ///< show the game in an OpenCV window (needs a display)
  std::string title = "soty-play";
  double speed = 1.0;        ///< window pacing: game seconds per wall second, > 0
  ViewOptions view;          ///< how frames are drawn
  std::vector<ScriptedKey> keys;  ///< keys at given frames (in frame order), besides the window's
};

struct LiveReport;

/// A strategy switch the operator made.
struct StrategySwitch {
  std::int64_t frame = 0;  ///< the frame from which the new strategy plays
  std::string from, to;    ///< strategy names
};

/// What the operator did, for the caller once the game (which owns the controller) is over.
struct LiveReport {
  std::vector<StrategySwitch> switches;
};

class LiveStrategyController : public team::TeamController {
 public:
  /// `inner` is the team's zone controller (its team's strategies are `book`, in file order);
  /// `header` names the game's robots for drawing (team 0 = the wrapped team, team 1 the
  /// other, in id order, as TeamObservation::own and opponents). Throws UsageError when the
  /// window cannot open (no display) or the options are invalid.
  /// `report` (may be null) gets every switch as it is made; it must outlive the controller.
  LiveStrategyController(std::unique_ptr<team::ZoneController> inner, team::StrategyBook book,
                         io::GameLogHeader header, LiveViewOptions options,
                         LiveReport* report = nullptr);
  ~LiveStrategyController() override;
  std::vector<agent::Decision> Step(const team::TeamObservation& observation) override;
  void Reset() override;

  const std::vector<StrategySwitch>& switches() const { return switches_; }
  const team::ZoneController& inner() const { return *inner_; }
  /// True once the window was closed (q or Esc): the game goes on without it.
  bool closed() const { return closed_; }

 private:
  std::unique_ptr<team::ZoneController> inner_;
  team::StrategyBook book_;
  LiveViewOptions options_;
  LiveReport* report_;
  io::GameLog log_;  // the game so far, for drawing
  std::size_t next_key_ = 0;
  std::int64_t frame_ = 0;
  std::vector<StrategySwitch> switches_;
  bool closed_ = false;
  double wall_start_ = 0.0, game_start_ = 0.0;  // seconds, for pacing
};

}  // namespace soty::view

#pragma once
// Private to lib host: the match host's referee, one of HostCore's parts and the frame loop's
// referee stage there (pipeline::RefereeStage). Either soty's own referee (--self-referee:
// rules::Referee on each frame from vision, its placements sent as a Replacement, its decisions
// as VSSRef commands) or the league's (VSSReferee's commands answered with a placement of the
// team by soty's rules). Both keep the same play state.
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/host/host.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/pipeline/frame_loop.hpp"
#include "soty/rules/referee.hpp"

namespace soty::host {

/// The frame loop's referee stage in the live host (pipeline::RefereeStage).
class RefereeAdapter final : public pipeline::RefereeStage {
 public:
  /// `counters` (placements) must outlive the adapter.
  RefereeAdapter(const HostOptions& options, HostCounters& counters);
  ~RefereeAdapter();

  /// The robots soty's referee judges, fixed at the first frame: the team's `own` robots
  /// (team 0, ids 0..own-1 in the pitch's slots), then the others (team 1); `ids` their
  /// vision ids (for the Replacement). One robot a side or three (the fouls three a side, as
  /// soty-play match's games).
  void SetRobots(std::span<const std::uint32_t> ids, int own);
  /// With --self-referee: soty's referee on the frame from vision (`truth`: the robots of
  /// SetRobots, where vision shows them or last showed them). Its placement goes out as a
  /// Replacement (repeated a few frames), and to `hands` (the team driver forgets its
  /// histories; held: stopped); its commands wait for TakeOutputs. Without it: nothing (the
  /// league's commands arrive through Answer).
  void Update(const rules::PitchState& truth, rules::Hands& hands) override;
  /// This frame's Replacement and referee command into *out.
  void TakeOutputs(HostOutput* out);
  const std::vector<Event>& events() const override;
  /// The league referee's command: only GAME_ON allows play; a restart is answered with a
  /// placement of every robot of the team where soty's rules put them (rules::PlaceRestart:
  /// the slots by id, 0 the taker, K-1 the goal-keeper) in out->placement, a free ball at the
  /// quadrant's spot or else where the ball is (`ball`). Returns true for a restart (the
  /// caller's histories restart).
  bool Answer(const net::RefereeCommand& c, Vec2 ball, HostOutput* out);

  PlayState state() const override { return state_; }
  bool held() const { return held_; }                   ///< the robots must stand still
  bool finished() const override { return finished_; }  ///< soty's referee ended the game
  /// The restart being taken (the league's referee's call, or soty's referee's).
  const std::optional<Restart>& restart() const override { return restart_; }
  std::array<int, 2> score() const override;  ///< soty's referee's; 0:0 without it

 private:
  int TeamOfColour(net::TeamColor c) const;
  net::TeamColor ColourOfTeam(int team) const;

  struct Hands;
  const HostOptions& o_;
  HostCounters& counters_;
  std::unique_ptr<rules::Referee> referee_;
  std::vector<Event> league_events_;  // the league's calls, as events
  std::optional<net::TeamPacket> replacement_out_;
  std::optional<net::RefereeCommand> referee_out_;
  std::unique_ptr<Hands> hands_;
  std::vector<std::uint32_t> ids_;  // the log's robots' vision ids
  int own_ = 0;                     // the team's robots among them (the first)
  std::size_t events_seen_ = 0;
  int replace_left_ = 0;
  net::TeamPacket last_replacement_;
  std::optional<net::RefereeCommand> current_out_;
  int frames_since_out_ = 0;
  PlayState state_ = PlayState::kPlay;
  bool held_ = false;
  bool finished_ = false;
  std::optional<Restart> restart_;
};

}  // namespace soty::host

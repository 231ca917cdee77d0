#pragma once
// Private to lib host: the match host's referee, one of HostCore's parts. Either soty's own
// referee (--self-referee: rules::Referee on each frame from vision, its placements sent as
// a Replacement, its decisions as VSSRef commands) or the league's (VSSReferee's commands
// answered with a placement of the team by soty's rules). Both keep the same play state.
#include <array>
#include <memory>
#include <optional>
#include <span>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/host/host.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/rules/referee.hpp"

namespace soty::host {

class RefereeAdapter {
 public:
  /// `counters` (placements) must outlive the adapter.
  RefereeAdapter(const HostOptions& options, HostCounters& counters);
  ~RefereeAdapter();

  /// soty's referee on the frame from vision: `robots` are the log's (fixed at the first
  /// frame): the team's `own` robots (team 0), then the others (team 1), each where vision
  /// shows it or last showed it; `ids` their vision ids. One robot a side or three (the fouls
  /// three a side, as soty-play match's games). Its events go to *events, its placement (as a
  /// Replacement, repeated a few frames) and commands to *out. Returns true when it placed the
  /// robots (the caller's histories restart).
  bool SelfReferee(Vec2 ball, std::span<const Pose> robots, std::span<const std::uint32_t> ids,
                   int own, HostOutput* out, std::vector<io::Event>* events);
  /// The league referee's command: only GAME_ON allows play; a restart is answered with a
  /// placement of every robot of the team where soty's rules put them (rules::PlaceRestart:
  /// the slots by id, 0 the taker, K-1 the goal-keeper) in out->placement, a free ball at the
  /// quadrant's spot or else where the ball is (`ball`). Returns true for a restart (the
  /// caller's histories restart).
  bool Answer(const net::RefereeCommand& c, Vec2 ball, HostOutput* out,
              std::vector<io::Event>* events);

  PlayState state() const { return state_; }
  bool held() const { return held_; }          ///< the robots must stand still
  bool finished() const { return finished_; }  ///< soty's referee ended the game
  /// The restart the league's referee called, while it is being taken.
  const std::optional<Restart>& restart() const { return restart_; }
  std::array<int, 2> score() const;  ///< soty's referee's; 0:0 without it

 private:
  int TeamOfColour(net::TeamColor c) const;
  net::TeamColor ColourOfTeam(int team) const;
  void EnsureReferee(std::span<const std::uint32_t> ids, int own);

  struct Hands;
  const HostOptions& o_;
  HostCounters& counters_;
  std::unique_ptr<rules::Referee> referee_;
  rules::PitchState pitch_;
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

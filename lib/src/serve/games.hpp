#pragma once
// RunServe's pieces beyond the world and the FIRASim sockets (private to the host module):
// the lockstep wait for the teams' packets, and the built-in referee with its sockets and the
// series' game logs.
#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "soty/serve/serve.hpp"
#include "soty/serve/clock.hpp"
#include "soty/serve/referee.hpp"
#include "soty/net/firasim.hpp"
#include "soty/net/udp.hpp"
#include "soty/sim/world.hpp"

namespace soty::serve {

/// The next team packet on `in`: waits while the gate waits (lockstep), in slices of 10 ms so
/// that *stop and `end` are seen, and never past `end`; otherwise only drains what is there.
/// Calls `repeat` (send the frame last sent again) whenever the gate says the first frame is
/// due again. nullopt when nothing more is to be taken before the next frame (a lockstep
/// timeout is counted by the gate).
std::optional<net::Datagram> ReceiveTeamPacket(net::UdpSocket& in, std::span<std::uint8_t> buffer,
                                               LockstepGate& gate, const std::atomic<bool>* stop,
                                               std::chrono::steady_clock::time_point end,
                                               const std::function<void()>& repeat);

/// The built-in referee over a series of games, with its sockets and logs. Does nothing
/// without options.referee.enabled.
class ServeGames {
 public:
  /// Binds the placement port (UsageError naming --placement when it cannot be bound) and
  /// refuses logs that exist (without --overwrite) before the first frame.
  ServeGames(const ServeOptions& options, const sim::WorldDef& world_def,
             const std::vector<sim::RobotSpec>& robots);
  ~ServeGames();
  /// After the world stepped: takes the placements that arrived, runs the referee, sends its
  /// commands.
  void Referee(sim::World& world);
  /// Robot k's team sent this command (logged as the robot's wheel speeds from now on).
  void Commanded(int k, const net::WheelCommand& command);
  /// After the frame went out: logs it; at the end of a game closes its log and starts the
  /// next. false when the series is over.
  bool Record(const sim::Snapshot& snapshot);
  /// Closes an unfinished game's log (kept, with what it has) and fills the result's games
  /// and referee counters.
  void Finish(ServeResult* result);

 private:
  const ServeOptions& o_;
  double frame_period_ = 0;
  std::unique_ptr<ServeReferee> referee_;
  std::unique_ptr<ServeRecorder> recorder_;
  std::optional<net::UdpSocket> placements_;
  net::UdpSocket out_;
  std::vector<std::uint8_t> buffer_;
  std::vector<net::RefereeCommand> commands_;
  std::vector<ServedGame> games_;
  std::vector<std::array<double, 2>> wheels_;  // shape = [K]: the last command, rad/s
  long long send_failures_ = 0;
};

}  // namespace soty::serve

#pragma once
// Defensive moves a defender can make besides the paper's sweep_ball and block: candidate
// interventions whose leverage research/leverage_lab.cpp measures by branching replays
// (research/notebook/sections-20-21.md). Each turns one robot's observation into its 3-byte
// command, as agent::ActionCommand does for the six actions; positions are in the field frame.
#include <optional>
#include <string_view>

#include "soty/agent/agent.hpp"
#include "soty/geometry/field.hpp"
#include "soty/link/command.hpp"

namespace soty::agent {

enum class DefenceMove {
  /// Stand on the line from the own goal centre to the ball, `guard_depth` out from the goal
  /// centre (nearer when the ball is nearer), facing the ball: a guard spot taken early.
  kGuard,
  /// The goal-keeper stepping out: on the same line, `keeper_gap` short of the ball (never
  /// nearer the goal than the guard spot), narrowing the angle.
  kKeeperOut,
  /// A clear to the wing: kick the ball towards the nearer touchline (and a little upfield),
  /// coming round to the ball's far side from the wing first.
  kClearWing,
};

std::string_view DefenceMoveName(DefenceMove move);
/// The move called `name` ("guard", "keeper_out", "clear_wing"); nullopt for any other name.
std::optional<DefenceMove> DefenceMoveFromName(std::string_view name);

struct DefenceParams {
  double guard_depth = 0.30;  ///< metres from the own goal centre to the guard spot
  double keeper_gap = 0.12;   ///< metres the stepping-out keeper stays short of the ball
  /// The clear's direction in the own frame: (clear_forward, +-1) normalised, towards the
  /// touchline nearer the ball (dimensionless).
  double clear_forward = 0.5;
  double clear_behind = 0.10;   ///< metres behind the ball the clear's run starts
  double clear_through = 0.20;  ///< metres past the ball the clear's run ends
  /// Radians: within this of the clear's direction (ball -> far side) the robot runs through.
  double clear_cone = 0.5;
  int level = 7;  ///< velocity level 0..7 of every move
};

/// Where the move sends the robot this frame (field frame, clipped to the field).
Vec2 DefenceTarget(DefenceMove move, const AgentConfig& config, const Observation& observation,
                   const DefenceParams& params = {});
/// The command that makes the move this frame (agent::MoveTo towards DefenceTarget).
link::RobotCommand DefenceCommand(DefenceMove move, const AgentConfig& config,
                                  const Observation& observation, const DefenceParams& params = {});

}  // namespace soty::agent

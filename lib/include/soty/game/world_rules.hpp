#pragma once
// The simulator under the game's rules: the referee (rules::Referee) acts on plain state and
// places through rules::Hands; these give it sim::World's truth and hands. game::RunGame's
// source and soty-play serve's referee use them.
#include "soty/rules/referee.hpp"
#include "soty/sim/world.hpp"

namespace soty::game {

/// The referee's view of a world's settings: field, frame period, robot size, ball radius.
rules::PitchDef PitchOf(const sim::WorldDef& world);

/// The world's truth now (frame counter, ball, robots with their teams and ids) into *state,
/// reusing its storage. Returns *state.
const rules::PitchState& ReadPitch(const sim::World& world, rules::PitchState* state);

/// The referee's placements as the simulator's teleports (sim::World::PlaceBall, PlaceRobot,
/// SetHeld).
class WorldHands final : public rules::Hands {
 public:
  explicit WorldHands(sim::World& world) : world_(world) {}
  void PlaceBall(Vec2 position) override { world_.PlaceBall(position); }
  void PlaceRobot(int k, const Pose& pose) override { world_.PlaceRobot(k, pose); }
  void SetHeld(bool held) override { world_.SetHeld(held); }

 private:
  sim::World& world_;
};

}  // namespace soty::game

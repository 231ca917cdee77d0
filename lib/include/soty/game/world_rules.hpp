#pragma once
// The simulator under the game's rules: the referee (rules::Referee) acts on plain state and
// places through rules::Hands; these give it sim::World's truth and hands. SimSource is the
// frame pipeline's source over a world: game::RunGame's games and soty-play serve's real-time
// loop both move their world through it, the one place outside sim that steps a world.
#include <array>
#include <vector>

#include "soty/pipeline/frame_loop.hpp"
#include "soty/rules/referee.hpp"
#include "soty/sim/sensing.hpp"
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

/// The simulator as the frame pipeline's source: its truth for the referee, its camera model
/// (sim::Camera: period, latency, drops, noise) for the hosts, its radio link for the
/// commands, its teleports for the placements; Advance steps the world one frame and adds up
/// what only the physics knows (distances, teammates' touches).
class SimSource final : public pipeline::FrameSource {
 public:
  /// `world` (not owned) must outlive the source; `def` is its settings (the camera's).
  SimSource(sim::World& world, const sim::WorldDef& def);
  const rules::PitchState& Truth() override;
  pipeline::Sensed Sense() override;
  void Send(int k, const link::RobotCommand& command) override;
  void Advance() override;
  void PlaceBall(Vec2 position) override { hands_.PlaceBall(position); }
  void PlaceRobot(int k, const Pose& pose) override { hands_.PlaceRobot(k, pose); }
  void SetHeld(bool held) override { hands_.SetHeld(held); }

  /// Metres each robot travelled so far, in the world's order. shape = [N]
  const std::vector<double>& distances() const { return distance_; }
  /// Metres each team's robots travelled, summed frame by frame.
  const std::array<double, 2>& team_distances() const { return team_distance_; }
  /// Teammates' touches of each team (docs/team.md): two robots of a team starting to touch
  /// after at least 0.5 s apart (contacts flicker while they push against each other).
  const std::array<int, 2>& teammate_collisions() const { return collisions_; }

 private:
  sim::World& world_;
  WorldHands hands_;
  sim::Camera camera_;
  rules::PitchState state_;
  pipeline::View camera_view_, host_view_;
  std::vector<Vec2> last_position_;
  std::vector<double> distance_;
  std::array<double, 2> team_distance_{};
  std::vector<std::array<int, 2>> mates_;  // pairs of teammates (world indices)
  std::vector<double> last_touch_;         // seconds, per pair
  std::array<int, 2> collisions_{};
};

}  // namespace soty::game

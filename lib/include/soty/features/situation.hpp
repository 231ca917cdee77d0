#pragma once
// The paper's ten situation variables (Shim, Kim et al. 1997, section 5.2.3), computed from
// the home robot R's point of view. See docs/situation-variables.md for the definitions and
// every edge case. OWNER: features module.
#include <array>
#include <string_view>

#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty {

inline constexpr int kNumSituationVariables = 10;
/// Order and units: theta_BR [rad], theta_BO [rad], D_BR [m], D_BO [m], D_BRG [m], D_IRG [m],
/// D_BOG [m], D_IOG [m], V_B [m/s], V_O [m/s].
using SituationVector = std::array<double, kNumSituationVariables>;
inline constexpr std::array<std::string_view, kNumSituationVariables> kSituationNames = {
    "theta_BR", "theta_BO", "D_BR", "D_BO", "D_BRG", "D_IRG", "D_BOG", "D_IOG", "V_B", "V_O"};

/// One moment of play, in the field frame.
struct Scene {
  Vec2 ball;           ///< metres
  Vec2 ball_velocity;  ///< m/s
  Pose home;           ///< R: metres, radians
  Vec2 home_velocity;  ///< m/s
  Pose opponent;       ///< O: metres, radians
  Vec2 opponent_velocity;  ///< m/s
};

struct SituationParams {
  /// A robot slower than this moves "in its heading direction" (m/s).
  double still_speed = 0.02;
  /// Cap for D_IRG / D_IOG when the line misses the goal line or points away (metres).
  double max_intercept_distance = 1.0;
  /// Window over which velocities are estimated from positions (seconds).
  double velocity_window = 0.1;
};

/// The ten variables for R, which defends `home_side` of `field`.
SituationVector ComputeSituation(const FieldGeometry& field, Side home_side, const Scene& scene,
                                 const SituationParams& params = {});

}  // namespace soty

#include <deque>
#include <span>

namespace soty {

/// Velocity of a tracked point from positions over a fixed time window, so the frame rate
/// does not change the value: (p(t_i) - p(t_j)) / (t_i - t_j) where t_j is the latest sample
/// with t_i - t_j >= window (or the oldest sample if none is that old). Zero with one sample.
/// times: shape = [N] seconds, increasing; positions: shape = [N] metres.
Vec2 EstimateVelocity(std::span<const double> times, std::span<const Vec2> positions,
                      std::size_t i, double window);

/// The same estimate, online: push samples in time order, read the current velocity.
class VelocityTracker {
 public:
  explicit VelocityTracker(double window = SituationParams{}.velocity_window);
  void Push(double time, Vec2 position);  ///< time in seconds, position in metres
  Vec2 Velocity() const;                  ///< m/s
  void Reset();

 private:
  double window_;
  std::deque<std::pair<double, Vec2>> samples_;
};

}  // namespace soty

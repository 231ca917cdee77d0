#pragma once
// The paper's ten situation variables (Shim, Kim et al. 1997, section 5.2.3), computed from
// the home robot R's point of view. See docs/situation-variables.md for the definitions and
// every edge case.
//
// Summary of the decisions (details and reasons in the doc):
//  - R's frame: when R defends +x the scene is rotated by pi (x -> -x, y -> -y, heading + pi),
//    so R's own goal is always at -x and left/right stay consistent for both teams.
//  - theta_BR, theta_BO are unsigned angles in [0, pi]: the field is symmetric in y, so the
//    variables are invariant under reflecting y. A robot's moving direction is its velocity
//    direction when its speed >= still_speed, else its heading.
//  - D_IRG / D_IOG: the line from O (R) through the ball, followed beyond the ball, meets the
//    home (opponent) goal line at I; the variable is |I - goal centre|, capped at
//    max_intercept_distance, and equal to the cap when the line does not head towards that
//    goal line (parallel to it or pointing away).
#include <array>
#include <cstddef>
#include <deque>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "soty/core/hash.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty {

inline constexpr int kNumSituationVariables = 10;
/// Order and units: theta_BR [rad], theta_BO [rad], D_BR [m], D_BO [m], D_BRG [m], D_IRG [m],
/// D_BOG [m], D_IOG [m], V_B [m/s], V_O [m/s].
using SituationVector = std::array<double, kNumSituationVariables>;
inline constexpr std::array<std::string_view, kNumSituationVariables> kSituationNames = {
    "theta_BR", "theta_BO", "D_BR", "D_BO", "D_BRG", "D_IRG", "D_BOG", "D_IOG", "V_B", "V_O"};
/// Units of each variable, in the order of kSituationNames.
inline constexpr std::array<std::string_view, kNumSituationVariables> kSituationUnits = {
    "rad", "rad", "m", "m", "m", "m", "m", "m", "m/s", "m/s"};

/// Indices into a SituationVector, in the order of kSituationNames.
enum SituationIndex : int {
  kThetaBR = 0,
  kThetaBO = 1,
  kDBR = 2,
  kDBO = 3,
  kDBRG = 4,
  kDIRG = 5,
  kDBOG = 6,
  kDIOG = 7,
  kVB = 8,
  kVO = 9,
};

/// One moment of play, in the field frame.
struct Scene {
  Vec2 ball;           ///< metres
  Vec2 ball_velocity;  ///< m/s
  Pose home;           ///< R: metres, radians
  Vec2 home_velocity;  ///< m/s
  Pose opponent;       ///< O: metres, radians
  Vec2 opponent_velocity;  ///< m/s
  bool has_opponent = true;  ///< false in solo play (opponent and its velocity are meaningless)
};

struct SituationParams {
  /// A robot slower than this moves "in its heading direction" (m/s).
  double still_speed = 0.02;
  /// Cap for D_IRG / D_IOG when the line misses the goal line or points away (metres).
  double max_intercept_distance = 1.0;
  /// Window over which velocities are estimated from positions (seconds).
  double velocity_window = 0.1;
  /// Feeds every field into `h` (the configuration UUID of a log), as its table
  /// (soty::opt::Table, below) says: a field missing from the table fails to compile.
  void Hash(Hasher& h) const;
  /// True when still_speed >= 0, max_intercept_distance > 0 and velocity_window > 0 (all
  /// finite); otherwise fills *why (if not null) and returns false.
  bool IsValid(std::string* why) const;
};

/// The ten variables for R, which defends `home_side` of `field`. params must be valid.
SituationVector ComputeSituation(const FieldGeometry& field, Side home_side, const Scene& scene,
                                 const SituationParams& params = {});

/// The scene rotated by pi about the field centre (positions and velocities negated, headings
/// + pi): what the other team sees. ComputeSituation(f, Opposite(s), MirrorScene(x)) equals
/// ComputeSituation(f, s, x).
Scene MirrorScene(const Scene& scene);

/// Velocity of a tracked point from positions over a fixed time window, so the frame rate
/// does not change the value: (p(t_i) - p(t_i - window)) / window, where p(t_i - window) is
/// linearly interpolated between the two samples around that time. If the track starts less
/// than `window` before t_i, the oldest sample is used instead:
/// (p(t_i) - p(t_0)) / (t_i - t_0). Zero with one sample (i == 0).
/// times: shape = [N] seconds, strictly increasing; positions: shape = [N] metres; i < N;
/// window > 0 seconds. Returns m/s.
Vec2 EstimateVelocity(std::span<const double> times, std::span<const Vec2> positions,
                      std::size_t i, double window);

/// The same estimate, online: push samples in time order, read the current velocity. After
/// pushing samples 0..i of a track, Velocity() equals EstimateVelocity(times, positions, i,
/// window) (to rounding). Keeps only the samples the window needs.
class VelocityTracker {
 public:
  explicit VelocityTracker(double window = SituationParams{}.velocity_window);
  void Push(double time, Vec2 position);  ///< time in seconds (increasing), position in metres
  Vec2 Velocity() const;                  ///< m/s; zero before the second sample
  void Reset();                           ///< forget all samples (e.g. after a kick-off)
  double window() const { return window_; }  ///< seconds
  std::size_t size() const { return samples_.size() - first_; }  ///< samples held

 private:
  double window_;
  // Samples held: samples_[first_..]. Dropped samples stay in front until they are half the
  // vector, then go at once: contiguous, so the per-frame look-ups are plain indexing (a
  // std::deque's were 14% of the frame loop's instructions outside the physics).
  std::vector<std::pair<double, Vec2>> samples_;
  std::size_t first_ = 0;
};

/// The scene at frame i of recorded tracks, with velocities from EstimateVelocity over
/// params.velocity_window, using only frames >= first_frame (pass the frame of the latest
/// kick-off or free ball so that velocities never span a placement by the referee).
/// times: shape = [N] seconds, strictly increasing; ball: shape = [N] metres;
/// home_poses, opponent_poses: shape = [N] metres / radians; first_frame <= i < N.
Scene SceneFromTracks(std::span<const double> times, std::span<const Vec2> ball,
                      std::span<const Pose> home_poses, std::span<const Pose> opponent_poses,
                      std::size_t i, const SituationParams& params = {},
                      std::size_t first_frame = 0);

/// The ten variables at every frame of recorded tracks.
/// segment_starts: frames (any order) where the tracks restart because the referee placed
/// the robots or the ball (kick-offs, free balls); velocities never reach back past the latest
/// segment start <= the frame. Frame 0 is always a segment start.
/// Array shapes as in SceneFromTracks; returns shape = [N, 10].
std::vector<SituationVector> ComputeSituationTrack(
    const FieldGeometry& field, Side home_side, std::span<const double> times,
    std::span<const Vec2> ball, std::span<const Pose> home_poses,
    std::span<const Pose> opponent_poses, std::span<const std::size_t> segment_starts = {},
    const SituationParams& params = {});

}  // namespace soty

namespace soty {

template <>
struct opt::Table<SituationParams> {
  using S = SituationParams;
  static constexpr std::array kEntries = {
      opt::Real(&S::still_speed, "still_speed", "m/s", opt::AtLeast(0),
                "Below this speed a robot's moving direction is its heading"),
      opt::Real(&S::max_intercept_distance, "max_intercept_distance", "m", opt::Above(0),
                "Cap of the intercept distances"),
      opt::Real(&S::velocity_window, "velocity_window", "s", opt::Above(0),
                "Window of the velocity estimates"),
  };
};
static_assert(opt::Covers<SituationParams>());

}  // namespace soty

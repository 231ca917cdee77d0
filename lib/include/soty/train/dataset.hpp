#pragma once
// Building training datasets from labelled game logs (soty-train dataset), and the target
// encoding shared by fit and evaluate. See docs/training.md.
//
// A row is the ten situation variables of one frame from the home robot R's point of view
// (R and O by rules::HomeAndOpponent; three a side each labelled home robot is an R, its O
// the opponent nearest to the ball: soty/rules/roles.hpp), with the
// velocities estimated over the fixed window of SituationParams::velocity_window. Rows come
// from (1) every frame covered by a sweep_ball or block interval, (2) every frame covered by an
// explicit `none` interval, (3) unlabelled frames sampled as none, `none_ratio` of them per
// row of kind (1), without replacement, seeded. Frames in a stoppage (see rules::PlayableFrames)
// are never used.
#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "soty/features/labels.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/nn/mlp.hpp"
#include "soty/rules/host_view.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/rules/stoppages.hpp"

namespace soty::train {

/// Names of the paper's model's two outputs, in order: output 0 is sweep_ball, output 1 is
/// block. A dataset of another class set trains a model whose outputs are its set's names.
using rules::kOutputNames;

struct DatasetOptions {
  /// Unlabelled frames sampled as none per sweep_ball/block row (dimensionless, >= 0); 0 samples
  /// none (explicit none intervals are still used: they are labels).
  double none_ratio = 1.0;
  std::uint64_t seed = 1;  ///< seed of the none sampling
  int home_team = 0;       ///< team index (0 or 1) whose robot is R; the other team's is O
  /// Leave out frames in stoppages (goal to kick-off, placements; see rules::PlayableFrames).
  bool skip_stoppages = true;
  /// What counts as a stoppage (rules::PlayableFrames, the teacher's mask too).
  rules::StoppageParams stoppage;
  SituationParams situation;  ///< edge-case caps and the velocity window (seconds)
  /// metres, std dev per axis of the logs' camera noise (a log does not record it): the still
  /// speed of the situation variables follows it as the agent's does
  /// (rules::NoiseAwareSituation); 0 = the tuned 2 mm camera.
  double position_noise = 0.0;
  /// How the agent saw the logs' frames (a log holds the camera's on-time measurements): with
  /// vision latency (and prediction) a row is the scene the agent acted on in its frame,
  /// paired with that frame's label (rules::HostView, research/README.md). Default: the log's
  /// frames.
  rules::HostView host_view;
  bool IsValid(std::string* why) const;
};

/// A game log and its labels in memory; `path` is used in error messages only.
struct LabelledLog {
  std::string path;
  io::GameLog log;
  io::LabelSet labels;
  /// Whose labels these are: -1 = R of rules::HomeAndOpponent (one on one, as ever); three a
  /// side the index k of a robot of the home team, its rows against the opponent nearest to
  /// the ball (RobotSituationTrack). A log may come once per robot.
  int home_robot = -1;
};

/// The ten situation variables at every frame of the log, from R's point of view (R defends
/// header.team_sides[home_team]), by ComputeSituationTrack with the log's kick-off and
/// free-ball frames and the first observed frame after each unobserved one as segment starts
/// (velocities never span a placement or a gap of the camera's). With a `view` that is not
/// on time, frame f's variables are those of the scene the agent acted on in frame f: the
/// frame rules::HostSceneFrame names, moved forward by rules::PredictScene when it predicts.
/// Returns shape = [num_frames]. Throws DataError (UsageError for an invalid view).
std::vector<SituationVector> SituationTrack(const io::GameLog& log, int home_team,
                                            const SituationParams& params, const std::string& path,
                                            const rules::HostView& view = {});

/// SituationTrack from home robot `home_robot`'s point of view (robot index k of the log, of
/// either team), its O at each frame the opponent nearest to the ball and the velocities
/// restarting where O becomes another robot (rules::TracksOf: the teams' rule, and the
/// teacher's, rules::TeachRobotLabels). With one opponent, SituationTrack's rows exactly.
std::vector<SituationVector> RobotSituationTrack(const io::GameLog& log, int home_robot,
                                                 const SituationParams& params,
                                                 const std::string& path,
                                                 const rules::HostView& view = {});

/// Rows of every log in order (within a log, by frame). Each log's labels must belong to it
/// (log_uuid) and a log may appear only once. Throws DataError naming the log's path, or
/// UsageError for invalid options. Deterministic: same logs, labels and options give the
/// same dataset, UUID included. The dataset's class set is the labels' (io::LabelSet::classes):
/// every log's labels must have the same set, else a DataError naming both labels files and
/// their sets.
io::Dataset BuildDataset(std::span<const LabelledLog> logs, const DatasetOptions& options);

/// Reads each log and then its labels file (io::LabelsPathFor) and builds the dataset. A log
/// whose home team has several robots (three a side) gives a LabelledLog for each of them
/// that has a labels file (rules::RobotLabelsPath: GAME.labels.h5 for the first,
/// GAME.robotK.labels.h5 for robot k), in index order. A log with no frames or no labels
/// file, or a dataset of no rows, is a DataError naming the log. A labels file among the
/// paths whose log is among them too is skipped with a warning.
io::Dataset BuildDatasetFromFiles(std::span<const std::string> log_paths,
                                  const DatasetOptions& options);

/// Rows per class value: count[0] none, count[i + 1] the i-th class of the set.
struct ClassCounts {
  std::vector<std::int64_t> count;  ///< shape = [1 + k]
  ClassCounts() = default;
  ClassCounts(std::initializer_list<std::int64_t> c) : count(c) {}
  std::int64_t total() const;
  std::int64_t operator[](LabelClass c) const;  ///< 0 for a value beyond the set
  bool operator==(const ClassCounts&) const = default;
};
/// y: shape = [N], values of a set of `num_classes`.
ClassCounts CountClasses(std::span<const LabelClass> y, int num_classes = 2);

/// y: shape = [N]; returns shape = [N, num_classes] (rules::EncodeTarget per row).
nn::RowMatrix EncodeTargets(std::span<const LabelClass> y, int num_classes = 2);
/// X rows as a matrix: shape = [N, 10].
nn::RowMatrix FeatureMatrix(std::span<const SituationVector> X);

}  // namespace soty::train

namespace soty {

template <>
struct opt::Table<train::DatasetOptions> {
  using S = train::DatasetOptions;
  static constexpr std::array kEntries = {
      opt::Real(&S::none_ratio, "none_ratio", "", opt::Closed(0, 1000),
                "Unlabelled frames sampled as none per sweep_ball/block row (0 = none)"),
      opt::Seed(&S::seed, "seed", "Seed of the none sampling"),
      opt::Int(&S::home_team, "home_team", "", opt::Closed(0, 1), "Team (0 or 1) whose robot is R"),
      opt::Bool(&S::skip_stoppages, "skip_stoppages", "Leave out the frames in stoppages"),
      opt::Sub<&S::stoppage>("stoppage", "What counts as a stoppage"),
      opt::Sub<&S::situation>("situation", "The situation variables' parameters"),
      opt::Real(&S::position_noise, "position_noise", "m", opt::Closed(0, 0.05),
                "The logs' camera noise (std dev per axis)"),
      opt::Sub<&S::host_view>("host_view", "The scene the agent acted on"),
  };
};
static_assert(opt::Covers<train::DatasetOptions>());

}  // namespace soty

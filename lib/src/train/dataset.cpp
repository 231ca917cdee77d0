#include "soty/train/dataset.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <set>
#include <sstream>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/core/random.hpp"
#include "soty/rules/host_view.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/rules/readiness.hpp"
#include "soty/rules/roles.hpp"

namespace soty::train {

bool DatasetOptions::IsValid(std::string* why) const { return opt::CheckAll(*this, why); }

std::int64_t ClassCounts::total() const {
  std::int64_t t = 0;
  for (std::int64_t c : count) t += c;
  return t;
}
std::int64_t ClassCounts::operator[](LabelClass c) const {
  const auto v = static_cast<std::size_t>(c);
  return v < count.size() ? count[v] : 0;
}

ClassCounts CountClasses(std::span<const LabelClass> y, int num_classes) {
  ClassCounts counts;
  counts.count.assign(static_cast<std::size_t>(num_classes) + 1, 0);
  for (LabelClass c : y) {
    const auto v = static_cast<std::size_t>(c);
    SOTY_CHECK(v < counts.count.size(), "CountClasses: a class beyond the set");
    ++counts.count[v];
  }
  return counts;
}

nn::RowMatrix EncodeTargets(std::span<const LabelClass> y, int num_classes) {
  nn::RowMatrix t(static_cast<Eigen::Index>(y.size()), num_classes);
  for (std::size_t i = 0; i < y.size(); ++i) {
    const ClassOutputs e = rules::EncodeTarget(y[i], num_classes);
    for (int j = 0; j < num_classes; ++j)
      t(static_cast<Eigen::Index>(i), j) = e[static_cast<std::size_t>(j)];
  }
  return t;
}

nn::RowMatrix FeatureMatrix(std::span<const SituationVector> X) {
  nn::RowMatrix m(static_cast<Eigen::Index>(X.size()), kNumSituationVariables);
  for (std::size_t i = 0; i < X.size(); ++i)
    for (int j = 0; j < kNumSituationVariables; ++j)
      m(static_cast<Eigen::Index>(i), j) = X[i][static_cast<std::size_t>(j)];
  return m;
}

std::vector<SituationVector> SituationTrack(const io::GameLog& log, int home_team,
                                            const SituationParams& params, const std::string& path,
                                            const rules::HostView& view) {
  const rules::Roles roles = rules::HomeAndOpponent(log.header, home_team, path);
  return RobotSituationTrack(log, roles.home, params, path, view);
}

std::vector<SituationVector> RobotSituationTrack(const io::GameLog& log, int home_robot,
                                                 const SituationParams& params,
                                                 const std::string& path,
                                                 const rules::HostView& view) {
  std::string why;
  if (!view.IsValid(&why)) throw UsageError(why);
  io::CheckGameLog(log, path);
  // R's and its O's tracks (with one opponent, that opponent), the velocities never reaching
  // back across a placement by the referee or to another O (rules::TracksOf).
  const rules::RobotTracks tracks = rules::TracksOf(log, home_robot, path);
  const std::vector<Pose>& home = tracks.home;
  const std::vector<Pose>& opp = tracks.opponent;
  const std::vector<std::size_t>& segment_starts = tracks.segment_starts;
  const std::size_t n = home.size();
  const int home_team = log.header.robot_team[static_cast<std::size_t>(home_robot)];
  const Side home_side = log.header.team_sides[static_cast<std::size_t>(home_team)];
  std::vector<SituationVector> out;
  if (view.IsOnTime()) {
    out = ComputeSituationTrack(log.header.field, home_side, log.time, log.ball, home, opp,
                                segment_starts, params);
  } else {
    // Frame f's row is what the agent acted on in frame f: the scene of the camera frame the
    // host had then (rules::HostSceneFrame), its velocities from the frames up to it, moved
    // forward by its age plus the link's delay when the agent predicts (rules::PredictScene).
    const double fp = log.header.frame_period;
    std::vector<Scene> scenes(n);
    std::size_t seg = 0;  // index into segment_starts of the latest start <= i
    for (std::size_t i = 0; i < n; ++i) {
      while (seg + 1 < segment_starts.size() && segment_starts[seg + 1] <= i) ++seg;
      scenes[i] = SceneFromTracks(log.time, log.ball, home, opp, i, params, segment_starts[seg]);
    }
    out.reserve(n);
    for (std::size_t f = 0; f < n; ++f) {
      const auto g =
          static_cast<std::size_t>(rules::HostSceneFrame(view, static_cast<std::int64_t>(f), fp));
      Scene s = scenes[g];
      if (view.predict)
        s = rules::PredictScene(log.header.field, s,
                                static_cast<double>(f - g) * fp + view.link_latency,
                                view.ball_radius, view.robot_size);
      out.push_back(ComputeSituation(log.header.field, home_side, s, params));
    }
  }
  for (std::size_t i = 0; i < out.size(); ++i)
    for (double v : out[i])
      if (!std::isfinite(v))
        throw DataError(path, "/ball,/robots",
                        "non-finite situation variable at frame " + std::to_string(i));
  return out;
}

namespace {

// What identifies a LabelledLog's rows: the log's UUID, and the home robot's index when
// it is named (three a side), so that one-on-one datasets keep their bytes.
std::string RowsKey(const LabelledLog& in) {
  return in.home_robot < 0 ? in.log.header.uuid
                           : in.log.header.uuid + "/robot=" + std::to_string(in.home_robot);
}

// The labels file a LabelledLog's labels came from (for messages).
std::string LabelsFileOf(const LabelledLog& in) {
  return in.home_robot < 0 ? io::LabelsPathFor(in.path)
                           : rules::RobotLabelsPath(in.path, in.log.header, in.home_robot);
}

std::string FormatRatio(double r) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", r);
  return buf;
}

}  // namespace

io::Dataset BuildDataset(std::span<const LabelledLog> logs, const DatasetOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  if (logs.empty()) throw UsageError("no game logs given");
  const SituationParams situation =
      rules::NoiseAwareSituation(options.situation, options.position_noise);

  io::Dataset ds;
  ds.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  std::set<std::string> seen;
  std::string identity = "soty.dataset/v1";
  for (std::size_t li = 0; li < logs.size(); ++li) {
    const LabelledLog& in = logs[li];
    const io::GameLog& log = in.log;
    const std::string& uuid = log.header.uuid;
    // One class set per dataset: the first log's labels give it.
    if (li == 0) {
      ds.classes = in.labels.classes;
    } else if (in.labels.classes != ds.classes) {
      throw DataError(LabelsFileOf(in), "/@classes",
                      "its classes (" + in.labels.classes.Joined() + ") differ from those of " +
                          LabelsFileOf(logs[0]) + " (" + ds.classes.Joined() +
                          "): the labels of one dataset must have one class set");
    }
    // Three a side a log gives rows for each labelled home robot: (log, robot) once each.
    const std::string key = RowsKey(in);
    if (!seen.insert(key).second)
      throw DataError(in.path, "uuid",
                      "log " + uuid +
                          (in.home_robot < 0 ? "" : " robot " + std::to_string(in.home_robot)) +
                          " is given more than once");
    if (in.labels.log_uuid != uuid)
      throw DataError(in.path, "log_uuid",
                      "labels were made for log " + in.labels.log_uuid + ", not " + uuid);
    const std::int64_t n = log.num_frames();
    if (in.labels.log_num_frames != n)
      throw DataError(in.path, "log_num_frames",
                      "labels say the log has " + std::to_string(in.labels.log_num_frames) +
                          " frames, it has " + std::to_string(n));
    if (in.home_robot >= 0 &&
        (in.home_robot >= log.header.num_robots() ||
         log.header.robot_team[static_cast<std::size_t>(in.home_robot)] != options.home_team))
      throw DataError(in.path, "/robot_team",
                      "robot " + std::to_string(in.home_robot) + " is not a robot of home team " +
                          std::to_string(options.home_team));
    std::vector<LabelClass> cls;
    std::vector<bool> labelled;
    io::LabelsPerFrame(in.labels, n, &cls, &labelled);
    // Unobserved frames (a camera's misses) are never rows, stoppages skipped or not.
    const std::vector<bool> playable = options.skip_stoppages
                                           ? rules::PlayableFrames(log, options.stoppage)
                                           : rules::ObservedFrames(log);

    std::vector<std::int64_t> rows;  // frames used, any class
    std::vector<std::int64_t> pool;  // unlabelled playable frames
    std::int64_t positives = 0, skipped = 0;
    for (std::int64_t f = 0; f < n; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      if (!playable[fi]) {
        if (labelled[fi]) ++skipped;
        continue;
      }
      if (labelled[fi]) {
        rows.push_back(f);
        if (cls[fi] != LabelClass::kNone) ++positives;
      } else {
        pool.push_back(f);
      }
    }
    auto wanted = static_cast<std::int64_t>(
        std::llround(options.none_ratio * static_cast<double>(positives)));
    if (wanted > static_cast<std::int64_t>(pool.size())) {
      LogWarn(in.path + ": only " + std::to_string(pool.size()) +
              " unlabelled frames to sample none rows from, " + std::to_string(wanted) +
              " wanted; using all of them");
      wanted = static_cast<std::int64_t>(pool.size());
    }
    // Partial Fisher-Yates, seeded by the seed and the log's UUID (independent of log order).
    Rng rng(Mix64(options.seed ^ Fnv1a64(key)));
    for (std::int64_t i = 0; i < wanted; ++i) {
      const auto remaining =
          static_cast<std::uint64_t>(pool.size()) - static_cast<std::uint64_t>(i);
      const auto j =
          static_cast<std::size_t>(i) + static_cast<std::size_t>(UniformIndex(rng, remaining));
      std::swap(pool[static_cast<std::size_t>(i)], pool[j]);
      rows.push_back(pool[static_cast<std::size_t>(i)]);
    }
    std::sort(rows.begin(), rows.end());
    if (skipped > 0)
      LogInfo(in.path + ": left out " + std::to_string(skipped) +
              " labelled frames in stoppages (goal, kick-off, free ball, end)");

    const std::vector<SituationVector> track =
        in.home_robot < 0
            ? SituationTrack(log, options.home_team, situation, in.path, options.host_view)
            : RobotSituationTrack(log, in.home_robot, situation, in.path, options.host_view);
    const auto source = static_cast<std::int32_t>(ds.sources.size());
    ds.sources.push_back(uuid);
    for (std::int64_t f : rows) {
      const auto fi = static_cast<std::size_t>(f);
      ds.X.push_back(track[fi]);
      ds.y.push_back(labelled[fi] ? cls[fi] : LabelClass::kNone);
      ds.source.push_back(source);
      ds.frame.push_back(f);
    }
    identity += "/" + key + ":" + in.labels.uuid;
    ReportProgress(
        {"dataset", static_cast<long long>(li + 1), static_cast<long long>(logs.size()), in.path});
  }
  std::ostringstream notes;
  notes << "soty-train dataset: none_ratio=" << FormatRatio(options.none_ratio)
        << " seed=" << options.seed << " home_team=" << options.home_team
        << " skip_stoppages=" << (options.skip_stoppages ? 1 : 0)
        << " restart_seconds=" << FormatRatio(options.stoppage.restart_seconds)
        << " velocity_window=" << FormatRatio(situation.velocity_window)
        << " still_speed=" << FormatRatio(situation.still_speed)
        << " max_intercept_distance=" << FormatRatio(situation.max_intercept_distance);
  // Only when the rows are not the log's own frames, so that other datasets keep their UUIDs.
  if (!options.host_view.IsOnTime()) {
    notes << " vision_latency=" << FormatRatio(options.host_view.vision_latency);
    if (options.host_view.predict)
      notes << " predict=1 link_latency=" << FormatRatio(options.host_view.link_latency)
            << " ball_radius=" << FormatRatio(options.host_view.ball_radius)
            << " robot_size=" << FormatRatio(options.host_view.robot_size);
  }
  notes << "; logs:";
  for (const LabelledLog& in : logs) {
    notes << " " << in.path;
    if (in.home_robot >= 0) notes << "#robot" << in.home_robot;
  }
  ds.notes = notes.str();
  // The UUID names the content (logs, labels, options), not the paths.
  identity += "/" + ds.notes.substr(0, ds.notes.find("; logs:"));
  // Another class set than the paper's names other content (the paper's keeps its UUIDs).
  if (!ds.classes.IsPaper()) identity += "/classes=" + ds.classes.Joined();
  ds.uuid = NameUuid(identity);
  return ds;
}

namespace {

// Three a side: one LabelledLog for each robot of the home team that has a labels file
// (rules::RobotLabelsPath); a DataError when none has.
void AddRobotsOf(LabelledLog l, int home_team, std::vector<LabelledLog>* logs) {
  std::vector<int> unlabelled;
  std::size_t added = 0;
  for (const int k : rules::TeamRobots(l.log.header, home_team)) {
    const std::string labels_path = rules::RobotLabelsPath(l.path, l.log.header, k);
    std::error_code ec;
    if (!std::filesystem::exists(labels_path, ec)) {
      unlabelled.push_back(k);
      continue;
    }
    LabelledLog r;
    r.path = l.path;
    r.log = l.log;
    r.labels = io::ReadLabels(labels_path, l.log.header.uuid);
    r.home_robot = k;
    logs->push_back(std::move(r));
    ++added;
  }
  if (added == 0)
    throw DataError(l.path, "",
                    "has no labels file for any robot of home team " + std::to_string(home_team) +
                        " (" + rules::RobotLabelsPath(l.path, l.log.header, unlabelled.front()) +
                        ", ...); label it with soty-label first");
  if (!unlabelled.empty()) {
    std::string who;
    for (const int k : unlabelled) who += (who.empty() ? "" : ", ") + std::to_string(k);
    LogInfo(l.path + ": robot(s) " + who + " of home team " + std::to_string(home_team) +
            " have no labels file; their rows are left out");
  }
}

}  // namespace

io::Dataset BuildDatasetFromFiles(std::span<const std::string> log_paths,
                                  const DatasetOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  if (log_paths.empty()) throw UsageError("no game logs given");
  std::vector<LabelledLog> logs;
  logs.reserve(log_paths.size());
  for (const std::string& path : log_paths) {
    // A glob such as logs/game-*.h5 also matches the labels files beside the logs (GAME.labels.h5,
    // three a side GAME.robotK.labels.h5 too): skip those whose log is given too, so the
    // obvious command works.
    const std::string_view kLabelsExt = ".labels.h5";
    if (path.size() > kLabelsExt.size() && path.ends_with(kLabelsExt)) {
      const std::string own = path.substr(0, path.size() - kLabelsExt.size()) + ".h5";
      const std::string robots = rules::LogPathOfLabels(path);
      const auto given = [&](const std::string& p) {
        return std::find(log_paths.begin(), log_paths.end(), p) != log_paths.end();
      };
      if (const std::string& log_path = given(own) ? own : robots; given(log_path)) {
        LogWarn(path + ": a labels file, skipped (it is read with its log " + log_path + ")");
        continue;
      }
    }
    // Read the log first: its kind and content are checked before its labels are looked for.
    LabelledLog l;
    l.path = path;
    l.log = io::ReadGameLog(path);
    io::RequireFrames(l.log, path);
    if (rules::TeamRobots(l.log.header, options.home_team).size() > 1) {
      AddRobotsOf(std::move(l), options.home_team, &logs);
      continue;
    }
    const std::string labels_path = io::LabelsPathFor(path);
    std::error_code ec;
    if (!std::filesystem::exists(labels_path, ec))
      throw DataError(path, "",
                      "has no labels file (" + labels_path + "); label it with soty-label first");
    l.labels = io::ReadLabels(labels_path, l.log.header.uuid);
    logs.push_back(std::move(l));
  }
  io::Dataset ds = BuildDataset(logs, options);
  if (ds.size() == 0) {
    std::string inputs;
    for (const std::string& p : log_paths) inputs += (inputs.empty() ? "" : ", ") + p;
    throw DataError(inputs, "",
                    "no rows: the labels hold no " + ds.classes.Joined(", ") +
                        " or none intervals in playable frames (label some with soty-label)");
  }
  return ds;
}

}  // namespace soty::train

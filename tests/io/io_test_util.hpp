#pragma once
// Helpers shared by the io tests: damaging files, sample content. Scratch folders, file bytes
// and ExpectDataError are in tests/common/test_util.hpp.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <vector>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/features/situation.hpp"
#include "soty/io/dataset.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/labels.hpp"
#include "soty/io/model_file.hpp"
#include "io/hdf5.hpp"

namespace soty::io::testing {

/// Keeps the first `fraction` of the file's bytes.
inline void Truncate(const std::string& path, double fraction) {
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, static_cast<std::uintmax_t>(fraction * static_cast<double>(size)));
}

/// Opens an existing file for editing with the raw C API (to damage it on purpose).
class RawFile {
 public:
  explicit RawFile(const std::string& path)
      : id_(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT)) {
    EXPECT_GE(id_, 0) << path;
  }
  ~RawFile() {
    if (id_ >= 0) H5Fclose(id_);
  }
  hid_t id() const { return id_; }
  /// Root (or any object) as an h5::Object for the typed helpers.
  h5::Object Object(const std::string& name = "/") const {
    return h5::Object(H5Oopen(id_, name.c_str(), H5P_DEFAULT), "raw", name);
  }
  void Delete(const std::string& name) const { EXPECT_GE(H5Ldelete(id_, name.c_str(), H5P_DEFAULT), 0); }
  void DeleteAttribute(const std::string& object, const std::string& name) const {
    EXPECT_GE(H5Adelete_by_name(id_, object.c_str(), name.c_str(), H5P_DEFAULT), 0);
  }

 private:
  hid_t id_;
};

/// A small deterministic game: `n` frames, two robots, a few events.
inline GameLog SampleLog(std::int64_t n, std::uint64_t seed = 7) {
  GameLog log;
  log.header.uuid = "8e9a1b2c-0000-8000-8000-000000000001";
  log.header.seed = seed;
  log.header.robot_team = {0, 1};
  log.header.robot_id = {0, 0};
  log.header.notes = "opponent=fast";
  log.header.team_names = {"R", "O"};
  for (std::int64_t i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / 60.0;
    const double s = static_cast<double>(seed);
    log.time.push_back(t);
    log.ball.push_back({0.5 * std::sin(t + s), 0.3 * std::cos(1.3 * t)});
    log.robots.push_back({{-0.3 + 0.1 * std::sin(t), 0.2 * std::cos(t)}, WrapAngle(t)});
    log.robots.push_back({{0.3 - 0.1 * std::cos(t), -0.2 * std::sin(t)}, WrapAngle(-t)});
    log.action.push_back(static_cast<std::int8_t>(1 + i % 6));
    log.action.push_back(static_cast<std::int8_t>(i % 7 == 0 ? -1 : 1 + (i / 5) % 6));
  }
  if (n > 0) {
    log.events.push_back({0, EventKind::kKickoff, 0});
    if (n > 10) log.events.push_back({n / 2, EventKind::kGoal, 1});
    if (n > 10) log.events.push_back({n / 2 + 1, EventKind::kKickoff, 0});
    log.events.push_back({n - 1, EventKind::kEnd, -1});
  }
  return log;
}

/// Writes `log` through GameLogWriter; `between(i)` runs before frame i is appended.
inline void WriteLog(const std::string& path, const GameLog& log,
                     const GameLogWriterOptions& options = {},
                     const std::function<void(GameLogWriter&, std::int64_t)>& between = {}) {
  GameLogWriter w(path, log.header, options);
  const std::size_t k = log.header.robot_team.size();
  FrameRecord fr;
  fr.robots.resize(k);
  fr.action.resize(k);
  fr.wheels.resize(log.header.has_wheels ? k : 0);
  std::size_t next_event = 0;
  for (std::int64_t i = 0; i < log.num_frames(); ++i) {
    if (between) between(w, i);
    const auto u = static_cast<std::size_t>(i);
    fr.time = log.time[u];
    fr.ball = log.ball[u];
    fr.ball_observed = log.BallObserved(i);
    fr.robots_observed.assign(k, 1);
    for (std::size_t r = 0; r < k; ++r) {
      fr.robots[r] = log.robots[u * k + r];
      fr.action[r] = log.action[u * k + r];
      if (log.header.has_wheels) fr.wheels[r] = log.wheels[u * k + r];
      fr.robots_observed[r] = log.RobotObserved(i, static_cast<int>(r)) ? 1 : 0;
    }
    w.Append(fr);
    while (next_event < log.events.size() && log.events[next_event].frame <= i) {
      w.AddEvent(log.events[next_event++]);
    }
  }
  w.Close();
}

/// A valid sample for the format tests.
inline nn::Model SampleModel(std::vector<int> sizes = {10, 12, 6, 2}) {
  nn::Model m;
  m.uuid = "a0a0a0a0-0000-8000-8000-000000000007";
  m.net = nn::Mlp::Random(sizes, 1.7, 42);
  const auto in = static_cast<std::size_t>(sizes.front());
  for (std::size_t i = 0; i < in; ++i) {
    m.norm.mean.push_back(0.1 * static_cast<double>(i) - 0.3);
    m.norm.scale.push_back(0.5 + 0.25 * static_cast<double>(i));
    m.feature_names.push_back(i < kSituationNames.size() ? std::string(kSituationNames[i])
                                                         : "x" + std::to_string(i));
  }
  for (int o = 0; o < sizes.back(); ++o) {
    m.output_names.push_back(o == 0 ? "sweep_ball" : o == 1 ? "block" : "y" + std::to_string(o));
  }
  m.threshold = 0.42;
  m.training.dataset_uuid = "d0d0d0d0-0000-8000-8000-000000000042";
  m.training.epochs = 123;
  m.training.final_loss = 0.0123;
  m.training.val_accuracy = 0.917;
  m.training.seed = 0xdeadbeefcafeULL;
  m.training.loss = "cross_entropy";
  m.training.learning_rate = 0.05;
  m.training.momentum = 0.9;
  m.training.batch_size = 32;
  m.training.soty_version = "0.1.0";
  return m;
}

/// A valid sample for the format tests.
inline Dataset SampleDataset(std::size_t n) {
  Dataset d;
  d.uuid = "d0d0d0d0-0000-8000-8000-000000000042";
  d.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  d.sources = {"log-a", "log-b", "log-c"};
  d.notes = "soty-train dataset --none-ratio 1 --seed 3";
  for (std::size_t i = 0; i < n; ++i) {
    SituationVector x;
    for (int j = 0; j < kNumSituationVariables; ++j) {
      x[j] = std::sin(0.37 * static_cast<double>(i) + j) * (j < 2 ? 3.0 : 0.7);
    }
    d.X.push_back(x);
    d.y.push_back(static_cast<LabelClass>(i % 3));
    d.source.push_back(static_cast<std::int32_t>(i % 3));
    d.frame.push_back(static_cast<std::int64_t>(10 * i));
  }
  return d;
}

/// A valid sample for the format tests.
inline LabelSet SampleLabels() {
  LabelSet l;
  l.uuid = "11111111-2222-8333-8444-555555555555";
  l.log_uuid = "8e9a1b2c-0000-8000-8000-000000000001";
  l.log_num_frames = 1000;
  l.intervals = {{0, 10, LabelClass::kBlock, "ana", 1.7e9},
                 {11, 11, LabelClass::kSweepBall, "teacher", 1.7e9 + 0.25},
                 {40, 99, LabelClass::kNone, "Zoë", 1.7e9 + 3},
                 {500, 999, LabelClass::kBlock, "ana", 1.7e9 + 4}};
  return l;
}

}  // namespace soty::io::testing

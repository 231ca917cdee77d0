#pragma once
// Helpers shared by the io tests: scratch folders, file bytes, sample content.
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

#include "soty/core/error.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/io/hdf5.hpp"

namespace soty::io::testing {

/// A fresh folder per test, removed afterwards.
class ScratchDir {
 public:
  ScratchDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info ? info->test_suite_name() : "io") + "." +
                       (info ? info->name() : "test");
    for (char& c : name) {
      if (c == '/') c = '_';
    }
    dir_ = std::filesystem::temp_directory_path() /
           ("soty-io-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  const std::filesystem::path& dir() const { return dir_; }

 private:
  std::filesystem::path dir_;
};

inline std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// Keeps the first `fraction` of the file's bytes.
inline void Truncate(const std::string& path, double fraction) {
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, static_cast<std::uintmax_t>(fraction * static_cast<double>(size)));
}

/// Runs `fn` and checks it throws DataError whose message names `file` and contains `field`.
inline void ExpectDataError(const std::function<void()>& fn, const std::string& file,
                            const std::string& field, const std::string& fragment = "") {
  try {
    fn();
    ADD_FAILURE() << "no DataError (expected one naming " << field << ")";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    if (!fragment.empty()) {
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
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
      fr.robots_observed[r] = log.RobotObserved(i, static_cast<int>(r)) ? 1 : 0;
    }
    w.Append(fr);
    while (next_event < log.events.size() && log.events[next_event].frame <= i) {
      w.AddEvent(log.events[next_event++]);
    }
  }
  w.Close();
}

}  // namespace soty::io::testing

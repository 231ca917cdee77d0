#include "soty/io/gamelog.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstddef>
#include <exception>
#include <filesystem>
#include <mutex>
#include <numbers>
#include <set>
#include <thread>
#include <utility>

#include "io/common.hpp"
#include "io/hdf5.hpp"
#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/io/files.hpp"

namespace soty::io {
namespace {

constexpr std::int64_t kEventChunk = 256;
// The largest known /events kind (features/play.hpp EventKind).
constexpr std::int32_t kMaxEventKind = static_cast<std::int32_t>(EventKind::kGoalKick);
constexpr const char* kEventKindNames = "0 kickoff, 1 goal, 2 free_ball, 3 end, 4 penalty_kick, 5 free_kick, 6 goal_kick";
constexpr const char* kActionNames =
    "-1 unknown, 1 shoot, 2 intercept_ball, 3 position_to_shoot, 4 sweep_ball, 5 stop, 6 block";

// One row of /events, in memory.
struct EventRow {
  std::int64_t frame;
  std::int32_t kind;
  std::int32_t team;
};

h5::DatatypeHandle EventFileType(const std::string& file) {
  const char* what = "cannot make the event type";
  h5::DatatypeHandle t(h5::Check(H5Tcreate(H5T_COMPOUND, 16), file, "/events", what));
  h5::CheckStatus(H5Tinsert(t.get(), "frame", 0, H5T_STD_I64LE), file, "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "kind", 8, H5T_STD_I32LE), file, "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "team", 12, H5T_STD_I32LE), file, "/events", what);
  return t;
}

h5::DatatypeHandle EventMemoryType(const std::string& file) {
  const char* what = "cannot make the event type";
  h5::DatatypeHandle t(
      h5::Check(H5Tcreate(H5T_COMPOUND, sizeof(EventRow)), file, "/events", what));
  h5::CheckStatus(H5Tinsert(t.get(), "frame", offsetof(EventRow, frame), H5T_NATIVE_INT64), file,
                  "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "kind", offsetof(EventRow, kind), H5T_NATIVE_INT32), file,
                  "/events", what);
  h5::CheckStatus(H5Tinsert(t.get(), "team", offsetof(EventRow, team), H5T_NATIVE_INT32), file,
                  "/events", what);
  return t;
}

bool ValidAction(std::int8_t a) { return a == -1 || (a >= 1 && a <= 6); }

int SideValue(Side s) { return static_cast<int>(s); }

// Checks every header field; `file` names the file in messages.
void ValidateHeader(const GameLogHeader& h, const std::string& file) {
  if (h.uuid.empty()) throw DataError(file, "/@uuid", "is empty");
  std::string why;
  if (!h.field.IsValid(&why)) throw DataError(file, "/@field_*", "invalid field geometry: " + why);
  if (!std::isfinite(h.frame_period) || h.frame_period <= 0.0) {
    throw DataError(file, "/@frame_period",
                    "must be a positive number of seconds, not " + std::to_string(h.frame_period));
  }
  if (h.source != "sim" && h.source != "video" && h.source != "udp") {
    throw DataError(file, "/@source", "is '" + h.source + "', expected sim, video or udp");
  }
  for (Side s : h.team_sides) {
    if (s != Side::kNegX && s != Side::kPosX) {
      throw DataError(file, "/@team_sides", "each side must be -1 or +1");
    }
  }
  if (h.team_sides[0] == h.team_sides[1]) {
    throw DataError(file, "/@team_sides", "both teams defend the same goal");
  }
  if (h.robot_team.size() != h.robot_id.size()) {
    throw DataError(file, "/robot_id",
                    "has " + std::to_string(h.robot_id.size()) + " entries but /robot_team has " +
                        std::to_string(h.robot_team.size()));
  }
  if (h.robot_team.empty()) throw DataError(file, "/robot_team", "a log needs at least one robot");
  std::set<std::pair<int, int>> seen;
  for (std::size_t k = 0; k < h.robot_team.size(); ++k) {
    if (h.robot_team[k] != 0 && h.robot_team[k] != 1) {
      throw DataError(file, "/robot_team",
                      "robot " + std::to_string(k) + ": team " + std::to_string(h.robot_team[k]) +
                          " is not 0 or 1");
    }
    if (h.robot_id[k] < 0) {
      throw DataError(file, "/robot_id", "robot " + std::to_string(k) + ": negative id");
    }
    if (!seen.insert({h.robot_team[k], h.robot_id[k]}).second) {
      throw DataError(file, "/robot_id",
                      "robot " + std::to_string(k) + ": team " + std::to_string(h.robot_team[k]) +
                          " id " + std::to_string(h.robot_id[k]) + " appears twice");
    }
  }
}

void WriteHeader(const h5::File& f, const GameLogHeader& h) {
  const h5::Object& root = f.root();
  detail::WriteFormat(root, kGameLogFormat, kGameLogVersion);
  root.WriteAttribute("uuid", h.uuid);
  root.WriteAttribute("field_name", h.field.name);
  root.WriteAttribute("field_length", h.field.length);
  root.WriteAttribute("field_width", h.field.width);
  root.WriteAttribute("field_goal_width", h.field.goal_width);
  root.WriteAttribute("field_goal_depth", h.field.goal_depth);
  root.WriteAttribute("field_corner", h.field.corner);
  root.WriteAttribute("field_wall_thickness", h.field.wall_thickness);
  root.WriteAttribute("field_centre_circle_radius", h.field.centre_circle_radius);
  root.WriteAttribute("field_goal_area_depth", h.field.goal_area_depth);
  root.WriteAttribute("field_goal_area_width", h.field.goal_area_width);
  root.WriteAttribute("field_penalty_area_depth", h.field.penalty_area_depth);
  root.WriteAttribute("field_penalty_area_width", h.field.penalty_area_width);
  root.WriteAttribute("field_penalty_mark", h.field.penalty_mark);
  root.WriteAttribute("frame_period", h.frame_period);
  root.WriteAttribute("source", h.source);
  root.WriteAttribute<std::uint64_t>("seed", h.seed);
  root.WriteStringsAttribute("team_names", {h.team_names[0], h.team_names[1]});
  const std::int32_t sides[2] = {SideValue(h.team_sides[0]), SideValue(h.team_sides[1])};
  root.WriteArrayAttribute<std::int32_t>("team_sides", sides);
  root.WriteAttribute("created_at", h.created_at);
  root.WriteAttribute("notes", h.notes);
  const hsize_t k = h.robot_team.size();
  root.WriteDataset<std::int32_t>("robot_team", h.robot_team, {k})
      .WriteAttribute("description", "team index (0, 1) of each robot");
  root.WriteDataset<std::int32_t>("robot_id", h.robot_id, {k})
      .WriteAttribute("description", "id of each robot within its team");
}

GameLogHeader ReadHeader(const h5::File& f) {
  const h5::Object& root = f.root();
  const std::string& file = f.path();
  detail::CheckFormatVersions(root, kGameLogFormat, 1, kGameLogVersion);
  GameLogHeader h;
  h.uuid = root.ReadStringAttribute("uuid");
  h.field.name = root.ReadStringAttribute("field_name");
  const std::pair<const char*, double*> lengths[] = {
      {"field_length", &h.field.length},
      {"field_width", &h.field.width},
      {"field_goal_width", &h.field.goal_width},
      {"field_goal_depth", &h.field.goal_depth},
      {"field_corner", &h.field.corner},
      {"field_wall_thickness", &h.field.wall_thickness},
      {"field_centre_circle_radius", &h.field.centre_circle_radius},
      {"frame_period", &h.frame_period}};
  for (const auto& [name, value] : lengths) {
    *value = root.ReadAttribute<double>(name);
    detail::RequireFinite(file, root.AttributeField(name), *value);
  }
  // The areas (added in place, still version 2): a log written before them has the preset's.
  h.field.AreasOfPreset();
  const std::pair<const char*, double*> areas[] = {
      {"field_goal_area_depth", &h.field.goal_area_depth},
      {"field_goal_area_width", &h.field.goal_area_width},
      {"field_penalty_area_depth", &h.field.penalty_area_depth},
      {"field_penalty_area_width", &h.field.penalty_area_width},
      {"field_penalty_mark", &h.field.penalty_mark}};
  for (const auto& [name, value] : areas) {
    if (!root.HasAttribute(name)) continue;
    *value = root.ReadAttribute<double>(name);
    detail::RequireFinite(file, root.AttributeField(name), *value);
  }
  h.source = root.ReadStringAttribute("source");
  h.seed = root.ReadAttribute<std::uint64_t>("seed");
  const std::vector<std::string> names = root.ReadStringsAttribute("team_names");
  if (names.size() != 2) {
    throw DataError(file, "/@team_names",
                    "has " + std::to_string(names.size()) + " names, expected 2");
  }
  h.team_names = {names[0], names[1]};
  const std::vector<std::int32_t> sides = root.ReadArrayAttribute<std::int32_t>("team_sides");
  if (sides.size() != 2) {
    throw DataError(file, "/@team_sides",
                    "has " + std::to_string(sides.size()) + " values, expected 2");
  }
  for (int t = 0; t < 2; ++t) {
    if (sides[t] != -1 && sides[t] != 1) {
      throw DataError(file, "/@team_sides",
                      "team " + std::to_string(t) + ": " + std::to_string(sides[t]) +
                          " is not -1 or +1");
    }
    h.team_sides[t] = static_cast<Side>(sides[t]);
  }
  h.created_at = root.ReadStringAttribute("created_at");
  h.notes = root.ReadStringAttribute("notes");
  h.robot_team = root.ReadDataset<std::int32_t>("robot_team", {-1});
  h.robot_id = root.ReadDataset<std::int32_t>("robot_id", {-1});
  h.has_wheels = root.Has("wheels");  // optional (soty-play serve's logs)
  ValidateHeader(h, file);
  return h;
}

// Reads `name` with `cols` values per frame; /time (n frames) is the authority on the frame
// count: a writer killed between flushes can leave other datasets longer, never shorter.
template <class T>
std::vector<T> ReadFrames(const h5::Object& root, const char* name,
                          std::initializer_list<long long> shape, std::int64_t n,
                          std::size_t values_per_frame) {
  std::vector<hsize_t> dims;
  std::vector<T> v = root.ReadDataset<T>(name, shape, &dims);
  const std::string field = root.ChildPath(name);
  if (static_cast<std::int64_t>(dims[0]) < n) {
    throw DataError(root.file(), field,
                    "wrong shape: " + std::to_string(dims[0]) + " frames, but /time has " +
                        std::to_string(n));
  }
  if (static_cast<std::int64_t>(dims[0]) > n) {
    LogWarn(root.file() + ": " + field + ": " + std::to_string(dims[0] - n) +
            " frame(s) beyond /time ignored (the writer stopped between flushes)");
    v.resize(static_cast<std::size_t>(n) * values_per_frame);
  }
  return v;
}

std::string FrameText(std::int64_t i) { return "frame " + std::to_string(i); }

// Refuses a position more than kMaxOffField outside the field (goal depth included); the
// message names `frame` (and `robot` when >= 0). It runs for every frame written and read, so
// the text is made only when the check fails.
void CheckOnField(const FieldGeometry& field, Vec2 p, const std::string& file, const char* what,
                  std::int64_t frame, std::int64_t robot = -1) {
  if (!NearField(field, p)) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "(%.3f, %.3f) m is more than %.1f m outside the %.2f x %.2f m field",
                  p.x, p.y, kMaxOffField, field.length, field.width);
    const std::string where =
        FrameText(frame) + (robot >= 0 ? ", robot " + std::to_string(robot) : std::string());
    throw DataError(file, what, where + ": " + buf);
  }
}

}  // namespace

bool GameLog::FrameObserved(std::int64_t frame) const {
  if (!BallObserved(frame)) return false;
  for (int k = 0; k < header.num_robots(); ++k)
    if (!RobotObserved(frame, k)) return false;
  return true;
}

bool NearField(const FieldGeometry& field, Vec2 p) {
  return std::abs(p.x) <= field.HalfLength() + field.goal_depth + kMaxOffField &&
         std::abs(p.y) <= field.HalfWidth() + kMaxOffField;
}

int GameLog::RobotIndex(int team, int id) const {
  for (std::size_t k = 0; k < header.robot_team.size(); ++k) {
    if (header.robot_team[k] == team && header.robot_id[k] == id) return static_cast<int>(k);
  }
  return -1;
}

bool GameLogWriterOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* m) {
    if (why) *why = m;
    return false;
  };
  if (!std::isfinite(flush_interval) || flush_interval < 0.0 || flush_interval > 1.0) {
    return fail("flush_interval must be in [0, 1] seconds");
  }
  if (chunk_frames < 1 || chunk_frames > (1 << 20)) {
    return fail("chunk_frames must be in [1, 1048576]");
  }
  if (deflate < 0 || deflate > 9) return fail("deflate must be in [0, 9]");
  return true;
}

// ---------------------------------------------------------------------------------------------
// GameLogWriter

struct GameLogWriter::Impl {
  std::string path;
  GameLogHeader header;
  GameLogWriterOptions options;
  std::size_t k = 0;  // robots
  h5::File file;
  h5::Object time_ds, ball_ds, robots_ds, action_ds, events_ds, wheels_ds, ball_obs_ds,
      robots_obs_ds;
  h5::DatatypeHandle event_memory_type;

  // Frames accepted but not yet in the datasets.
  std::vector<double> time_buf, ball_buf, robots_buf, wheels_buf;
  std::vector<std::int8_t> action_buf;
  std::vector<std::uint8_t> ball_obs_buf, robots_obs_buf;
  std::vector<Event> events;  // every event added; events[0, events_written) are in the file
  std::int64_t appended = 0;  // frames passed to Append
  std::int64_t written = 0;   // frames in the datasets
  std::size_t events_written = 0;
  double last_time = 0.0;
  std::int64_t last_event_frame = 0;
  bool unflushed = false;  // data given to HDF5 or buffered since the last flush
  bool irregular = false;  // a flush happened: the layout depends on its moment
  bool closed = false;

  std::mutex mu;
  std::condition_variable cv;
  bool stop = false;
  std::thread flusher;
  std::exception_ptr background_error;

  void Open(const std::string& p, const GameLogHeader& h, const GameLogWriterOptions& o);
  void CheckBackground() {
    if (background_error) std::rethrow_exception(std::exchange(background_error, nullptr));
  }
  void WritePending();
  void WriteEvents(bool all);
  void FlushLocked();
  void FlusherLoop();
  void StopFlusher(std::unique_lock<std::mutex>& lock);
};

void GameLogWriter::Impl::Open(const std::string& p, const GameLogHeader& h,
                               const GameLogWriterOptions& o) {
  std::string why;
  if (!o.IsValid(&why)) throw UsageError("game log writer options: " + why);
  path = p;
  header = h;
  options = o;
  if (header.uuid.empty()) header.uuid = RandomUuid();
  ValidateHeader(header, path);
  k = header.robot_team.size();

  file = h5::File::Create(path, {.overwrite = options.overwrite});
  try {
    WriteHeader(file, header);
    const h5::Object& root = file.root();
    const hsize_t c = static_cast<hsize_t>(options.chunk_frames);
    const hsize_t kk = k;
    auto extendible = [&](std::initializer_list<hsize_t> chunk) {
      h5::DatasetOptions d;
      d.chunk = chunk;
      d.max_dims.assign(chunk.size(), 0);
      for (std::size_t i = 0; i < chunk.size(); ++i) d.max_dims[i] = chunk.begin()[i];
      d.max_dims[0] = H5S_UNLIMITED;
      d.deflate = options.deflate;
      d.shuffle = options.deflate > 0;
      return d;
    };
    const hsize_t d1[] = {0}, d2[] = {0, 2}, d3[] = {0, kk, 3}, d4[] = {0, kk}, d3w[] = {0, kk, 2};
    time_ds = root.CreateDataset("time", H5T_IEEE_F64LE, d1, extendible({c}));
    time_ds.WriteAttribute("units", "s");
    time_ds.WriteAttribute("description", "time of each frame since the start of the log");
    ball_ds = root.CreateDataset("ball", H5T_IEEE_F64LE, d2, extendible({c, 2}));
    ball_ds.WriteAttribute("units", "m");
    ball_ds.WriteStringsAttribute("columns", {"x", "y"});
    robots_ds = root.CreateDataset("robots", H5T_IEEE_F64LE, d3, extendible({c, kk, 3}));
    robots_ds.WriteAttribute("units", "m, m, rad");
    robots_ds.WriteStringsAttribute("columns", {"x", "y", "heading"});
    action_ds = root.CreateDataset("action", H5T_STD_I8LE, d4, extendible({c, kk}));
    action_ds.WriteAttribute("description", kActionNames);
    if (header.has_wheels) {
      wheels_ds = root.CreateDataset("wheels", H5T_IEEE_F64LE, d3w, extendible({c, kk, 2}));
      wheels_ds.WriteAttribute("units", "rad/s");
      wheels_ds.WriteStringsAttribute("columns", {"left", "right"});
      wheels_ds.WriteAttribute("description",
                               "each robot's commanded wheel speeds (latched, as sent by its "
                               "team's client)");
    }
    ball_obs_ds = root.CreateDataset("ball_observed", H5T_STD_U8LE, d1, extendible({c}));
    ball_obs_ds.WriteAttribute("description",
                               "1 = the ball was observed in the frame, 0 = not (its /ball row "
                               "is then a placeholder)");
    robots_obs_ds = root.CreateDataset("robots_observed", H5T_STD_U8LE, d4, extendible({c, kk}));
    robots_obs_ds.WriteAttribute("description",
                                 "1 = robot k was observed in the frame, 0 = not (its /robots "
                                 "row is then a placeholder)");
    h5::DatatypeHandle event_file_type = EventFileType(path);
    h5::DatasetOptions ev = extendible({static_cast<hsize_t>(kEventChunk)});
    events_ds = root.CreateDataset("events", event_file_type.get(), d1, ev);
    events_ds.WriteAttribute("kinds", kEventKindNames);
    events_ds.WriteAttribute("description",
                             "frame index, kind, team (the scorer of a goal, the kicker of a "
                             "kickoff, -1 where no team applies)");
    event_memory_type = EventMemoryType(path);
    // From here on, readers may open the file while it grows (SWMR).
    file.StartSwmrWrite();
  } catch (...) {
    file.CloseQuietly();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw;
  }
  const std::size_t reserve = static_cast<std::size_t>(options.chunk_frames);
  time_buf.reserve(reserve);
  ball_buf.reserve(2 * reserve);
  robots_buf.reserve(3 * k * reserve);
  action_buf.reserve(k * reserve);
  if (options.flush_interval > 0.0) flusher = std::thread([this] { FlusherLoop(); });
}

void GameLogWriter::Impl::WritePending() {
  const hsize_t n = static_cast<hsize_t>(appended - written);
  if (n == 0) return;
  const hsize_t old = static_cast<hsize_t>(written);
  ball_ds.AppendRows(H5T_NATIVE_DOUBLE, ball_buf.data(), old, n);
  robots_ds.AppendRows(H5T_NATIVE_DOUBLE, robots_buf.data(), old, n);
  action_ds.AppendRows(H5T_NATIVE_INT8, action_buf.data(), old, n);
  if (header.has_wheels) wheels_ds.AppendRows(H5T_NATIVE_DOUBLE, wheels_buf.data(), old, n);
  ball_obs_ds.AppendRows(H5T_NATIVE_UINT8, ball_obs_buf.data(), old, n);
  robots_obs_ds.AppendRows(H5T_NATIVE_UINT8, robots_obs_buf.data(), old, n);
  time_ds.AppendRows(H5T_NATIVE_DOUBLE, time_buf.data(), old, n);  // last: the authority
  time_buf.clear();
  ball_buf.clear();
  robots_buf.clear();
  action_buf.clear();
  wheels_buf.clear();
  ball_obs_buf.clear();
  robots_obs_buf.clear();
  written = appended;
  unflushed = true;
}

void GameLogWriter::Impl::WriteEvents(bool all) {
  std::size_t end = events_written;
  while (end < events.size() && (all || events[end].frame < written)) ++end;
  if (end == events_written) return;
  std::vector<EventRow> rows;
  rows.reserve(end - events_written);
  for (std::size_t i = events_written; i < end; ++i) {
    rows.push_back({events[i].frame, static_cast<std::int32_t>(events[i].kind), events[i].team});
  }
  events_ds.AppendRows(event_memory_type.get(), rows.data(), events_written, rows.size());
  events_written = end;
  unflushed = true;
}

void GameLogWriter::Impl::FlushLocked() {
  if (!unflushed && appended == written && events_written == events.size()) return;
  WritePending();
  WriteEvents(false);
  file.Flush();
  unflushed = false;
  irregular = true;
}

void GameLogWriter::Impl::FlusherLoop() {
  h5::SilenceErrors();
  const auto period = std::chrono::duration<double>(options.flush_interval);
  std::unique_lock<std::mutex> lock(mu);
  while (!stop) {
    cv.wait_for(lock, period, [this] { return stop; });
    if (stop || closed || background_error) break;
    try {
      FlushLocked();
    } catch (...) {
      background_error = std::current_exception();
    }
  }
}

void GameLogWriter::Impl::StopFlusher(std::unique_lock<std::mutex>& lock) {
  if (!flusher.joinable()) return;
  stop = true;
  cv.notify_all();
  lock.unlock();
  flusher.join();
  lock.lock();
}

GameLogWriter::GameLogWriter(const std::string& path, const GameLogHeader& header, bool overwrite)
    : GameLogWriter(path, header, GameLogWriterOptions{.overwrite = overwrite}) {}

GameLogWriter::GameLogWriter(const std::string& path, const GameLogHeader& header,
                             const GameLogWriterOptions& options)
    : impl_(std::make_unique<Impl>()) {
  impl_->Open(path, header, options);
}

GameLogWriter::~GameLogWriter() {
  try {
    Close();
  } catch (const std::exception& e) {
    LogWarn(std::string("game log not closed cleanly: ") + e.what());
  }
}

void GameLogWriter::Append(const FrameRecord& frame) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  SOTY_CHECK(!m.closed, "Append after Close");
  SOTY_CHECK(frame.robots.size() == m.k && frame.action.size() == m.k,
             "a frame needs " + std::to_string(m.k) + " robots and actions");
  SOTY_CHECK(!m.header.has_wheels || frame.wheels.size() == m.k,
             "a log with /wheels needs " + std::to_string(m.k) + " wheel pairs a frame");
  SOTY_CHECK(frame.robots_observed.empty() || frame.robots_observed.size() == m.k,
             "a frame's robots_observed needs 0 or " + std::to_string(m.k) + " flags");
  m.CheckBackground();
  const std::int64_t i = m.appended;
  if (!std::isfinite(frame.time) || (i > 0 && !(frame.time > m.last_time))) {
    throw DataError(m.path, "/time",
                    FrameText(i) + ": time " + std::to_string(frame.time) +
                        " s is not finite or not after the previous frame's");
  }
  if (!std::isfinite(frame.ball.x) || !std::isfinite(frame.ball.y)) {
    throw DataError(m.path, "/ball", FrameText(i) + ": ball position is not finite");
  }
  CheckOnField(m.header.field, frame.ball, m.path, "/ball", i);
  for (std::size_t r = 0; r < m.k; ++r) {
    const Pose& p = frame.robots[r];
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) ||
        !std::isfinite(p.heading)) {
      throw DataError(m.path, "/robots",
                      FrameText(i) + ": robot " + std::to_string(r) + " pose is not finite");
    }
    CheckOnField(m.header.field, p.position, m.path, "/robots", i, static_cast<std::int64_t>(r));
    if (!ValidAction(frame.action[r])) {
      throw DataError(m.path, "/action",
                      FrameText(i) + ": robot " + std::to_string(r) + ": action " +
                          std::to_string(frame.action[r]) + " is not -1 or 1-6");
    }
  }
  if (m.header.has_wheels)
    for (std::size_t r = 0; r < m.k; ++r)
      if (!std::isfinite(frame.wheels[r][0]) || !std::isfinite(frame.wheels[r][1]))
        throw DataError(m.path, "/wheels",
                        FrameText(i) + ": robot " + std::to_string(r) + " wheel speeds are not finite");
  m.last_time = frame.time;
  m.time_buf.push_back(frame.time);
  m.ball_buf.push_back(frame.ball.x);
  m.ball_buf.push_back(frame.ball.y);
  for (const Pose& p : frame.robots) {
    m.robots_buf.push_back(p.position.x);
    m.robots_buf.push_back(p.position.y);
    m.robots_buf.push_back(p.heading);
  }
  m.action_buf.insert(m.action_buf.end(), frame.action.begin(), frame.action.end());
  if (m.header.has_wheels)
    for (const std::array<double, 2>& w : frame.wheels)
      m.wheels_buf.insert(m.wheels_buf.end(), w.begin(), w.end());
  m.ball_obs_buf.push_back(frame.ball_observed ? 1 : 0);
  for (std::size_t r = 0; r < m.k; ++r)
    m.robots_obs_buf.push_back(frame.robots_observed.empty() || frame.robots_observed[r] ? 1 : 0);
  ++m.appended;
  if (m.appended % m.options.chunk_frames == 0) m.WritePending();
}

void GameLogWriter::AddEvent(const Event& event) {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  SOTY_CHECK(!m.closed, "AddEvent after Close");
  m.CheckBackground();
  const std::string what = "event " + std::to_string(m.events.size()) + " at frame " +
                           std::to_string(event.frame) + ": ";
  if (event.frame < 0 || event.frame > m.appended) {
    throw DataError(m.path, "/events",
                    what + "frame must be in [0, " + std::to_string(m.appended) + "]");
  }
  if (!m.events.empty() && event.frame < m.last_event_frame) {
    throw DataError(m.path, "/events", what + "events must be added in frame order");
  }
  const auto kind = static_cast<std::int32_t>(event.kind);
  if (kind < 0 || kind > kMaxEventKind) throw DataError(m.path, "/events", what + "unknown kind");
  if (event.team < -1 || event.team > 1) {
    throw DataError(m.path, "/events", what + "team must be -1, 0 or 1");
  }
  m.events.push_back(event);
  m.last_event_frame = event.frame;
}

void GameLogWriter::Flush() {
  Impl& m = *impl_;
  std::lock_guard<std::mutex> lock(m.mu);
  SOTY_CHECK(!m.closed, "Flush after Close");
  m.CheckBackground();
  m.FlushLocked();
}

void GameLogWriter::Close() {
  Impl& m = *impl_;
  std::unique_lock<std::mutex> lock(m.mu);
  if (m.closed) return;
  m.StopFlusher(lock);
  m.closed = true;
  try {
    m.CheckBackground();
    m.WritePending();
    if (!m.events.empty() && m.events.back().frame >= m.written) {
      throw DataError(m.path, "/events",
                      "event at frame " + std::to_string(m.events.back().frame) +
                          " lies beyond the last frame " + std::to_string(m.written - 1));
    }
    m.WriteEvents(true);
    m.time_ds.Close();
    m.ball_ds.Close();
    m.robots_ds.Close();
    m.action_ds.Close();
    m.wheels_ds.Close();
    m.events_ds.Close();
    m.ball_obs_ds.Close();
    m.robots_obs_ds.Close();
    m.file.Close();
  } catch (...) {
    m.time_ds.Close();
    m.ball_ds.Close();
    m.robots_ds.Close();
    m.action_ds.Close();
    m.wheels_ds.Close();
    m.events_ds.Close();
    m.ball_obs_ds.Close();
    m.robots_obs_ds.Close();
    m.file.CloseQuietly();
    throw;
  }
  if (m.irregular && m.options.canonical_on_close) {
    // Flushes happened at moments set by the wall clock, and HDF5's layout depends on them.
    // Rewrite the finished log without them, so that its bytes depend only on its content.
    const GameLog log = ReadGameLog(m.path);
    WriteFileAtomically(m.path, [&](const std::string& tmp) {
      GameLogWriterOptions o = m.options;
      o.overwrite = true;
      o.flush_interval = 0.0;
      o.canonical_on_close = false;
      GameLogWriter w(tmp, log.header, o);
      FrameRecord fr;
      fr.robots.resize(m.k);
      fr.action.resize(m.k);
      fr.wheels.resize(log.header.has_wheels ? m.k : 0);
      for (std::int64_t i = 0; i < log.num_frames(); ++i) {
        const std::size_t u = static_cast<std::size_t>(i);
        fr.time = log.time[u];
        fr.ball = log.ball[u];
        fr.ball_observed = log.BallObserved(i);
        fr.robots_observed.assign(m.k, 1);
        for (std::size_t r = 0; r < m.k; ++r) {
          fr.robots[r] = log.robots[u * m.k + r];
          fr.action[r] = log.action[u * m.k + r];
          if (log.header.has_wheels) fr.wheels[r] = log.wheels[u * m.k + r];
          fr.robots_observed[r] = log.RobotObserved(i, static_cast<int>(r)) ? 1 : 0;
        }
        w.Append(fr);
      }
      for (const Event& e : log.events) w.AddEvent(e);
      w.Close();
    });
  }
}

std::int64_t GameLogWriter::frames_written() const {
  std::lock_guard<std::mutex> lock(impl_->mu);
  return impl_->appended;
}

const std::string& GameLogWriter::uuid() const { return impl_->header.uuid; }
const std::string& GameLogWriter::path() const { return impl_->path; }

// ---------------------------------------------------------------------------------------------
// Readers

GameLogHeader ReadGameLogHeader(const std::string& path) {
  const h5::File f = h5::File::OpenRead(path, /*swmr=*/true, "game log");
  return ReadHeader(f);
}

namespace {

GameLog ReadGameLogFrom(const h5::File& f) {
  const std::string& path = f.path();
  const h5::Object& root = f.root();
  GameLog log;
  log.header = ReadHeader(f);
  const int version = root.ReadAttribute<std::int32_t>("version");
  const std::size_t k = log.header.robot_team.size();
  const long long kk = static_cast<long long>(k);

  log.time = root.ReadDataset<double>("time", {-1});
  const std::int64_t n = static_cast<std::int64_t>(log.time.size());

  const std::vector<double> ball = ReadFrames<double>(root, "ball", {-1, 2}, n, 2);
  log.ball.resize(static_cast<std::size_t>(n));
  for (std::size_t i = 0; i < log.ball.size(); ++i) log.ball[i] = {ball[2 * i], ball[2 * i + 1]};

  const std::vector<double> robots = ReadFrames<double>(root, "robots", {-1, kk, 3}, n, 3 * k);
  log.robots.resize(static_cast<std::size_t>(n) * k);
  for (std::size_t i = 0; i < log.robots.size(); ++i) {
    log.robots[i] = {{robots[3 * i], robots[3 * i + 1]}, robots[3 * i + 2]};
  }

  log.action = ReadFrames<std::int8_t>(root, "action", {-1, kk}, n, k);
  if (log.header.has_wheels) {
    const std::vector<double> w = ReadFrames<double>(root, "wheels", {-1, kk, 2}, n, 2 * k);
    log.wheels.resize(static_cast<std::size_t>(n) * k);
    for (std::size_t i = 0; i < log.wheels.size(); ++i) log.wheels[i] = {w[2 * i], w[2 * i + 1]};
  }

  // Version 2: observed flags (version 1 logs: every object observed, the vectors stay empty).
  if (version >= 2) {
    log.ball_observed = ReadFrames<std::uint8_t>(root, "ball_observed", {-1}, n, 1);
    log.robots_observed = ReadFrames<std::uint8_t>(root, "robots_observed", {-1, kk}, n, k);
    for (const auto* flags : {&log.ball_observed, &log.robots_observed}) {
      for (std::size_t i = 0; i < flags->size(); ++i) {
        if ((*flags)[i] > 1) {
          throw DataError(path, flags == &log.ball_observed ? "/ball_observed" : "/robots_observed",
                          "element " + std::to_string(i) + " is " + std::to_string((*flags)[i]) +
                              ", expected 0 or 1");
        }
      }
    }
  }

  // /events: a compound of frame, kind and team, matched by member name.
  const h5::Object ev = root.Open("events");
  {
    h5::DatatypeHandle t(h5::Check(H5Dget_type(ev.id()), path, "/events", "cannot read the type"));
    bool ok = H5Tget_class(t.get()) == H5T_COMPOUND;
    for (const char* member : {"frame", "kind", "team"}) {
      if (!ok) break;
      const int idx = H5Tget_member_index(t.get(), member);
      if (idx < 0) {
        h5::TakeErrorMessage();
        ok = false;
        break;
      }
      ok = H5Tget_member_class(t.get(), static_cast<unsigned>(idx)) == H5T_INTEGER;
    }
    if (!ok) {
      throw DataError(path, "/events",
                      "wrong type: expected a compound of integers frame, kind and team");
    }
  }
  const std::vector<hsize_t> ev_dims = ev.CheckShape({-1});
  std::vector<EventRow> rows(static_cast<std::size_t>(ev_dims[0]));
  if (!rows.empty()) {
    const h5::DatatypeHandle mem = EventMemoryType(path);
    ev.ReadAll(mem.get(), rows.data());
  }
  log.events.reserve(rows.size());
  for (const EventRow& r : rows) {
    log.events.push_back({r.frame, static_cast<EventKind>(r.kind), r.team});
  }
  CheckGameLog(log, path);
  log.cut = std::none_of(log.events.begin(), log.events.end(),
                         [](const Event& e) { return e.kind == EventKind::kEnd; });
  if (log.cut) {
    LogWarn(path + ": the recording was cut (no end event: its writer stopped before closing "
            "it); using its " + std::to_string(n) + " frames");
  }
  return log;
}

}  // namespace

GameLog ReadGameLog(const std::string& path) {
  return ReadGameLogFrom(h5::File::OpenRead(path, /*swmr=*/true, "game log"));
}

GameLog ReadGameLogImage(std::span<const std::uint8_t> image, const std::string& name) {
  return ReadGameLogFrom(h5::File::OpenImage(image, name));
}

void RequireFrames(const GameLog& log, const std::string& path) {
  if (log.num_frames() == 0) {
    throw DataError(path, "/time",
                    std::string("the log has no frames") +
                        (log.cut ? " (its recording was cut before the first flush)" : ""));
  }
}

GameLog RepairGameLog(const std::string& path) {
  GameLog before = ReadGameLog(path);
  h5::File::ClearWriterMarks(path);
  GameLog after = ReadGameLog(path);
  if (after.num_frames() != before.num_frames() || after.events != before.events) {
    throw DataError(path, "", "reads differently after the repair (" +
                                  std::to_string(before.num_frames()) + " frames before, " +
                                  std::to_string(after.num_frames()) + " after)");
  }
  return after;
}

void CheckGameLog(const GameLog& log, const std::string& path) {
  ValidateHeader(log.header, path);
  const std::size_t n = log.time.size();
  const std::size_t k = log.header.robot_team.size();
  if (log.ball.size() != n)
    throw DataError(path, "/ball",
                    "has " + std::to_string(log.ball.size()) + " frames, /time " +
                        std::to_string(n));
  if (log.robots.size() != n * k)
    throw DataError(path, "/robots",
                    "has " + std::to_string(log.robots.size()) +
                        " poses, expected frames x robots = " + std::to_string(n * k));
  if (log.header.has_wheels ? log.wheels.size() != n * k : !log.wheels.empty())
    throw DataError(path, "/wheels",
                    "has " + std::to_string(log.wheels.size()) + " entries, expected " +
                        (log.header.has_wheels ? "frames x robots = " + std::to_string(n * k)
                                               : std::string("none (the header has no wheels)")));
  for (std::size_t j = 0; j < log.wheels.size(); ++j)
    if (!std::isfinite(log.wheels[j][0]) || !std::isfinite(log.wheels[j][1]))
      throw DataError(path, "/wheels",
                      FrameText(static_cast<std::int64_t>(j / k)) + ", robot " +
                          std::to_string(j % k) + ": wheel speeds are not finite");
  if (!log.action.empty() && log.action.size() != n * k)
    throw DataError(path, "/action",
                    "has " + std::to_string(log.action.size()) +
                        " entries, expected frames x robots = " + std::to_string(n * k));
  for (std::size_t i = 0; i < n; ++i) {
    const auto f = static_cast<std::int64_t>(i);
    if (!std::isfinite(log.time[i])) throw DataError(path, "/time", FrameText(f) + ": not finite");
    if (i > 0 && !(log.time[i] > log.time[i - 1]))
      throw DataError(path, "/time", FrameText(f) + ": time does not increase");
    if (!std::isfinite(log.ball[i].x) || !std::isfinite(log.ball[i].y))
      throw DataError(path, "/ball", FrameText(f) + ": ball position is not finite");
    CheckOnField(log.header.field, log.ball[i], path, "/ball", f);
  }
  for (std::size_t j = 0; j < log.robots.size(); ++j) {
    const Pose& p = log.robots[j];
    if (!std::isfinite(p.position.x) || !std::isfinite(p.position.y) || !std::isfinite(p.heading))
      throw DataError(path, "/robots",
                      FrameText(static_cast<std::int64_t>(j / k)) + ", robot " +
                          std::to_string(j % k) + ": pose is not finite");
    CheckOnField(log.header.field, p.position, path, "/robots", static_cast<std::int64_t>(j / k),
                 static_cast<std::int64_t>(j % k));
  }
  for (std::size_t i = 0; i < log.action.size(); ++i) {
    if (!ValidAction(log.action[i]))
      throw DataError(path, "/action",
                      FrameText(static_cast<std::int64_t>(i / k)) + ", robot " +
                          std::to_string(i % k) + ": action " + std::to_string(log.action[i]) +
                          " is not -1 or 1-6");
  }
  for (std::size_t i = 0; i < log.events.size(); ++i) {
    const Event& e = log.events[i];
    const std::string what = "event " + std::to_string(i) + ": ";
    if (e.frame < 0 || e.frame >= static_cast<std::int64_t>(n))
      throw DataError(path, "/events",
                      what + "frame " + std::to_string(e.frame) + " is outside [0, " +
                          std::to_string(n) + ")");
    if (i > 0 && e.frame < log.events[i - 1].frame)
      throw DataError(path, "/events", what + "events are not in frame order");
    const auto kind = static_cast<std::int32_t>(e.kind);
    if (kind < 0 || kind > kMaxEventKind)
      throw DataError(path, "/events", what + "unknown kind " + std::to_string(kind));
    if (e.team < -1 || e.team > 1)
      throw DataError(path, "/events", what + "team " + std::to_string(e.team) +
                                           " is not -1, 0 or 1");
  }
}

}  // namespace soty::io

#pragma once
// Game logs (GAME.h5): columnar HDF5, see docs/formats.md.
#include <array>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "soty/features/play.hpp"
#include "soty/geometry/field.hpp"
#include "soty/geometry/vec2.hpp"

namespace soty::io {

inline constexpr const char* kGameLogFormat = "soty.gamelog";
/// Version 2 added /ball_observed and /robots_observed; version 1 logs still read (every
/// object observed in every frame).
inline constexpr int kGameLogVersion = 2;

/// The log's events are the referee's (soty/features/play.hpp).
using soty::Event;
using soty::EventKind;

struct GameLogHeader {
  std::string uuid;
  FieldGeometry field;
  double frame_period = 1.0 / 60.0;  ///< seconds between frames
  std::string source = "sim";        ///< sim, video or udp
  std::uint64_t seed = 0;            ///< simulator seed (0 where not applicable)
  std::array<std::string, 2> team_names{"R", "O"};
  std::array<Side, 2> team_sides{Side::kNegX, Side::kPosX};  ///< goal each team defends
  std::string created_at;                ///< ISO 8601 UTC, or "" (seeded logs leave it empty)
  std::vector<std::int32_t> robot_team;  ///< shape = [K], team index of each robot
  std::vector<std::int32_t> robot_id;    ///< shape = [K], id of each robot within its team
  std::string notes;                     ///< free text: opponent style, simulator settings, ...
  /// The log holds /wheels: each robot's commanded wheel speeds (soty-play serve, whose
  /// clients send wheel speeds). Set by the writer's caller; read from the file's datasets.
  bool has_wheels = false;
  int num_robots() const { return static_cast<int>(robot_team.size()); }
  bool operator==(const GameLogHeader&) const = default;
};

/// A whole log in memory. Frame i: time[i], ball[i], robots[i*K + k], action[i*K + k].
/// Where an object was not observed (a camera frame it was not found in), its observed flag is
/// 0 and its position is a placeholder (the last observed value), never a measurement.
struct GameLog {
  GameLogHeader header;
  std::vector<double> time;         ///< shape = [N], seconds since the log's start
  std::vector<Vec2> ball;           ///< shape = [N], metres
  std::vector<Pose> robots;         ///< shape = [N*K], metres / radians
  std::vector<std::int8_t> action;  ///< shape = [N*K], agent::ActionId, -1 unknown
  /// shape = [N*K] with header.has_wheels, else empty: (left, right) wheel speeds, rad/s.
  std::vector<std::array<double, 2>> wheels;
  std::vector<Event> events;
  /// shape = [N], 1 = the ball was observed in frame i, 0 = not; empty = observed in every frame
  std::vector<std::uint8_t> ball_observed;
  /// shape = [N*K], the same per robot; empty = every robot observed in every frame
  std::vector<std::uint8_t> robots_observed;
  /// True if the log has no `end` event: its writer stopped before closing it (a crash or
  /// kill -9). Its frames up to the last flush are intact and are used.
  bool cut = false;
  std::int64_t num_frames() const { return static_cast<std::int64_t>(time.size()); }
  const Pose& robot(std::int64_t frame, int k) const {
    return robots[static_cast<std::size_t>(frame) * header.robot_team.size() + k];
  }
  bool BallObserved(std::int64_t frame) const {
    return ball_observed.empty() || ball_observed[static_cast<std::size_t>(frame)] != 0;
  }
  bool RobotObserved(std::int64_t frame, int k) const {
    return robots_observed.empty() ||
           robots_observed[static_cast<std::size_t>(frame) * header.robot_team.size() + k] != 0;
  }
  /// True if the ball and every robot were observed in `frame`.
  bool FrameObserved(std::int64_t frame) const;
  /// Index of the robot of `team` with `id`, or -1.
  int RobotIndex(int team, int id) const;
};

/// One frame to append. robots and action have shape = [K].
struct FrameRecord {
  double time = 0.0;  ///< seconds
  Vec2 ball;          ///< metres
  std::vector<Pose> robots;
  std::vector<std::int8_t> action;
  /// shape = [K] when the header has_wheels (else ignored): (left, right) wheel speeds, rad/s.
  std::vector<std::array<double, 2>> wheels;
  bool ball_observed = true;  ///< false: `ball` is a placeholder (not found in this frame)
  /// shape = [K] (1 observed, 0 not: the pose is a placeholder) or empty = all observed
  std::vector<std::uint8_t> robots_observed;
};

/// How GameLogWriter stores and flushes. Defaults suit both the simulator (thousands of frames
/// per second) and live recording (60 frames per second of wall time).
struct GameLogWriterOptions {
  bool overwrite = false;  ///< replace an existing file instead of failing
  /// Wall time between background flushes, seconds; 0 = never flush before Close (then a
  /// crash loses everything not yet closed). Must be <= 1 for the one-second guarantee.
  double flush_interval = 0.5;
  int chunk_frames = 1024;  ///< frames per HDF5 chunk (and per write), >= 1
  int deflate = 1;          ///< gzip level 0-9 (0 = none), with byte shuffle
  /// If any flush happened before Close (their moments depend on wall time), rewrite the file
  /// at Close so that its bytes depend only on the header, frames and events.
  bool canonical_on_close = true;
  /// The most frames handed to the writer thread and not yet written, >= chunk_frames. When
  /// the writer falls that far behind (the disk stalls), Append waits for it (counted in
  /// GameLogWriterStats): frames are never dropped. 65,536 frames are 18 minutes at 60 Hz and
  /// about 20 MB with six robots.
  int queue_frames = 1 << 16;
  bool IsValid(std::string* why) const;
};

/// What a GameLogWriter's writer thread did so far (wall-time dependent: never in the file).
struct GameLogWriterStats {
  std::int64_t flushes = 0;            ///< H5Fflush calls (timed and Flush())
  std::int64_t max_queued_frames = 0;  ///< the most frames handed over and not yet written
  std::int64_t queue_waits = 0;        ///< Appends that waited because the queue was full
  double queue_wait_seconds = 0.0;     ///< their total wait, seconds of wall time
};

/// Appends frames to a new log file; chunked and compressed; flushed at least once a second
/// of wall time, so a crash loses at most the last second. The file is complete (readable by
/// ReadGameLog) after every flush. Given the same header and frames, the bytes are identical.
///
/// How: Append checks a frame and adds it to an in-memory batch; every chunk_frames frames the
/// batch goes through a queue to the writer's own thread, which writes it (one HDF5 write per
/// dataset per chunk_frames frames, never per frame) and flushes the file every
/// flush_interval seconds of wall time while there is new data. Append never waits for HDF5:
/// only for the queue's lock (held for a swap, never during an HDF5 call), or, when
/// queue_frames frames are waiting, for the writer (GameLogWriterStats). The file is in SWMR
/// mode, so a viewer can read it while it grows and a killed writer leaves a readable file.
/// HDF5's layout depends on when flushes happen, so if any happened, Close rewrites the
/// finished file (a temporary, fsync, rename) into the layout of a run without flushes: the
/// bytes depend only on the content. See docs/formats.md. Thread-safe; one writer per file.
/// A failure of the writer thread is thrown by every later Append, AddEvent, Flush and Close.
class GameLogWriter {
 public:
  /// Creates `path` (fails if it exists unless overwrite). Throws DataError.
  GameLogWriter(const std::string& path, const GameLogHeader& header, bool overwrite = false);
  /// The same with every storage option; throws UsageError if !options.IsValid().
  GameLogWriter(const std::string& path, const GameLogHeader& header,
                const GameLogWriterOptions& options);
  ~GameLogWriter();  // closes; never throws
  GameLogWriter(const GameLogWriter&) = delete;
  GameLogWriter& operator=(const GameLogWriter&) = delete;

  /// Adds the next frame. robots and action must have K entries (asserted). Throws DataError
  /// (naming /time, /ball, /robots, /action or /wheels and the frame) for a time that is not
  /// finite or not after the previous frame's, a non-finite position or heading, a position
  /// more than kMaxOffField off the field, or an action id that is not -1 or 1-9; the frame
  /// is then not added.
  void Append(const FrameRecord& frame);
  /// Adds an event at a frame already appended or the one about to be (frames_written()), in
  /// frame order. Throws DataError (/events) otherwise, or for an unknown kind or team.
  void AddEvent(const Event& event);
  /// Writes everything appended so far and flushes the file now (also done in the background);
  /// returns when the writer thread has done it.
  void Flush();
  void Close();                         ///< writes the rest and closes; throws DataError on failure
  std::int64_t frames_written() const;  ///< frames passed to Append so far
  GameLogWriterStats stats() const;
  const std::string& uuid() const;  ///< the log's UUID (generated if the header had none)
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// How far outside the field's outer edges (the goal depth included) a position may lie
/// before a log is refused: metres. Tracking noise stays far inside it.
inline constexpr double kMaxOffField = 0.5;
/// True if `p` (metres) lies at most kMaxOffField outside the field's outer edges: the
/// positions a log may hold (writers and readers refuse others).
bool NearField(const FieldGeometry& field, Vec2 p);

/// Reads and validates a whole log. Throws DataError naming the file and the field, also for
/// a ball or robot more than kMaxOffField outside the field. Opens in SWMR-read mode, so a
/// log still being written, or left by a killed writer, reads as of its last flush; /time
/// gives the frame count (rows of other datasets beyond it, which a writer killed between
/// flushes can leave, are dropped with a warning). A log without an `end` event is read with
/// `cut` set and a warning that says so.
GameLog ReadGameLog(const std::string& path);
/// ReadGameLog of the bytes of a whole GAME.h5 held in memory; `name` stands for the file in
/// messages.
GameLog ReadGameLogImage(std::span<const std::uint8_t> image, const std::string& name);
/// Throws DataError(path, "/time", ...) if the log has no frames: every command that uses
/// frames refuses such a log.
void RequireFrames(const GameLog& log, const std::string& path);
/// Makes a log left by a killed writer readable by tools without SWMR (h5py, h5dump) by
/// clearing the superblock's "open for writing" marks, in place (`soty-record repair`). Reads
/// the log first (a file that is no game log is refused) and checks it reads the same after.
/// Returns the log as read. Throws DataError.
GameLog RepairGameLog(const std::string& path);
/// Checks a log in memory the way ReadGameLog checks a file: the header, the shapes (N frames
/// of ball, N x K poses and actions), finite times increasing strictly, finite positions,
/// actions -1 or 1-9, events inside the log, in frame order, of known kinds and teams. Throws
/// DataError naming `path` (a file, or what the log is) and the field. The one check every
/// reader of a log (the teacher, the dataset builder, the evaluator) relies on.
void CheckGameLog(const GameLog& log, const std::string& path);
/// Reads only the header (cheap). Throws DataError.
GameLogHeader ReadGameLogHeader(const std::string& path);

}  // namespace soty::io

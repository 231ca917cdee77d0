#pragma once
// Private to lib host: the match host's live log, one of HostCore's parts. The log's robots
// are fixed at the first frame (the team's, then the others seen then); each frame waits as
// pending until the frame's command went out (HostCore::RecordFrame), so that writing never
// delays a command. A frame with a position no log may hold is left out; a failing log stops
// logging, never the robots.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "soty/host/host.hpp"
#include "soty/io/gamelog.hpp"

namespace soty::host {

class LiveLog {
 public:
  explicit LiveLog(const HostOptions& options) : o_(options) {}
  ~LiveLog();

  /// The log's robots, fixed at the first frame: `teams` and `ids` (shape = [N]) as the
  /// header's robot_team and robot_id; `who` opens the notes. Opens options.record_path (if
  /// set) once; later calls change nothing.
  void Open(const std::vector<std::int32_t>& teams, const std::vector<std::int32_t>& ids,
            const std::string& who);
  bool opened() const { return num_robots_ > 0; }
  int num_robots() const { return num_robots_; }  ///< N, 0 before the first frame

  /// This frame's record, logged by Record(); replaces one not logged yet.
  void SetPending(io::FrameRecord record) { pending_ = std::move(record); }
  void DropPending() { pending_.reset(); }
  /// Events wait with the frame (their frame is set when written).
  std::vector<io::Event>* events() { return &pending_events_; }
  /// The pending frame (and its events) into the log.
  void Record();
  /// Closes the log, with an `end` event at its last frame unless one is there.
  void Close();

  double t0 = 0.0;  ///< seconds: the first frame's time, the log's zero

 private:
  const HostOptions& o_;
  int num_robots_ = 0;
  std::unique_ptr<io::GameLogWriter> writer_;
  bool failed_ = false;
  bool ended_ = false;       // an `end` event is in the log
  long long off_field_ = 0;  // frames not logged: a position far off the field
  std::optional<io::FrameRecord> pending_;
  std::vector<io::Event> pending_events_;
};

}  // namespace soty::host

#include "host/live_log.hpp"

#include <ctime>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/io/files.hpp"

namespace soty::host {

namespace {

std::string NowIso() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

}  // namespace

LiveLog::~LiveLog() = default;

void LiveLog::Open(const std::vector<std::int32_t>& teams, const std::vector<std::int32_t>& ids,
                   const std::string& who) {
  if (num_robots_ > 0) return;
  num_robots_ = static_cast<int>(teams.size());
  if (o_.record_path.empty() || writer_ || failed_) return;
  io::GameLogHeader h;
  h.field = o_.field;
  h.frame_period = 1.0 / 60.0;
  h.source = o_.UsesCamera() ? "video" : "udp";
  h.team_names = {"R", "O"};
  h.team_sides = {o_.defend, Opposite(o_.defend)};
  h.created_at = NowIso();
  h.robot_team = teams;
  h.robot_id = ids;
  h.notes = who + "; vision " + o_.vision.ToString() +
            (!o_.play    ? "; recorded only"
             : o_.model  ? "; R's intervention model " + o_.model->uuid
             : o_.policy ? "; R's intervention rule " + o_.policy_name
                         : "; R without intervention");
  io::GameLogWriterOptions wo;
  wo.overwrite = o_.overwrite;
  writer_ = std::make_unique<io::GameLogWriter>(o_.record_path, h, wo);
}

void LiveLog::Record() {
  if (!writer_ || !pending_) return;
  // A frame with a position no log may hold (io::NearField) is left out of the log, not
  // allowed to stop it.
  bool near = io::NearField(o_.field, pending_->ball);
  for (const Pose& p : pending_->robots) near = near && io::NearField(o_.field, p.position);
  if (!near) {
    if (off_field_++ == 0)
      LogWarn("match host: a frame with a position more than " +
              std::to_string(static_cast<int>(io::kMaxOffField * 100)) +
              " cm outside the field is not logged (nor any later one like it)");
    pending_.reset();
    return;
  }
  try {
    const std::int64_t frame = writer_->frames_written();
    for (io::Event e : pending_events_) {
      e.frame = frame;
      writer_->AddEvent(e);
      if (e.kind == EventKind::kEnd) ended_ = true;
    }
    pending_events_.clear();
    writer_->Append(*pending_);
  } catch (const DataError& e) {
    // Never lose control of the robots over a log: stop logging, keep playing.
    LogWarn(std::string("match host: live log stopped: ") + e.what());
    writer_.reset();
    failed_ = true;
  }
  pending_.reset();
}

void LiveLog::Close() {
  if (!writer_) return;
  std::unique_ptr<io::GameLogWriter> w = std::move(writer_);
  // A log closed by the host (duration over, SIGINT / SIGTERM, the game's end) ends with an
  // `end` event at its last frame; only a killed host leaves a log without one (cut).
  if (!ended_ && w->frames_written() > 0) {
    try {
      w->AddEvent({w->frames_written() - 1, EventKind::kEnd, -1});
    } catch (const DataError& e) {
      LogWarn(std::string("match host: ") + e.what());
    }
  }
  w->Close();
}

}  // namespace soty::host

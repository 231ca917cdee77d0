#include "soty/label/tool.hpp"

#include "soty/rules/roles.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <ostream>
#include <thread>

#include <opencv2/highgui.hpp>
#include <opencv2/imgcodecs.hpp>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/io/files.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/view/chart.hpp"
#include "soty/view/render.hpp"

namespace soty::label {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// Advisory lock on PATH.lock for the lifetime of the object; the kernel drops it when the
// process dies, however it dies.
class LabelsLock {
 public:
  explicit LabelsLock(const std::string& labels_path) : path_(labels_path + ".lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0)
      throw DataError(path_, "", std::string("cannot create the lock file: ") + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int e = errno;
      ::close(fd_);
      fd_ = -1;
      if (e == EWOULDBLOCK)
        throw UnavailableError(labels_path + ": another soty-label is editing these labels (lock " +
                               path_ + "); close it first");
      throw DataError(path_, "", std::string("cannot lock: ") + std::strerror(e));
    }
  }
  ~LabelsLock() {
    if (fd_ >= 0) ::close(fd_);  // releases the lock; the file stays (harmless, reused)
  }
  LabelsLock(const LabelsLock&) = delete;
  LabelsLock& operator=(const LabelsLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

SessionOptions SessionOptionsFor(const LabelToolOptions& o) {
  SessionOptions s;
  s.annotator = o.annotator;
  return s;
}

class Runner {
 public:
  Runner(const LabelToolOptions& o, const io::GameLog& log, io::LabelSet labels,
         std::string labels_path)
      : o_(o), log_(log), labels_path_(std::move(labels_path)),
        session_(log.num_frames(), log.header.frame_period, std::move(labels),
                 SessionOptionsFor(o)) {
    session_.Seek(o.start_frame);
    result_.labels_path = labels_path_;
    if (!o.render_dir.empty()) {
      std::error_code ec;
      fs::create_directories(o.render_dir, ec);
      if (ec) throw DataError(o.render_dir, "", "cannot create the folder: " + ec.message());
    }
  }

  LabelToolResult Scripted() {
    std::ifstream in(o_.keys_path);
    if (!in) throw DataError(o_.keys_path, "", "cannot open the key file");
    Show("-");
    std::string line;
    long line_no = 0;
    bool quit = false;
    while (!quit && std::getline(in, line)) {
      ++line_no;
      const ScriptLine s = ParseScriptLine(line, o_.keys_path, line_no);
      if (s.kind == ScriptLine::kSkip) continue;
      if (s.kind == ScriptLine::kKey) quit = Handle(s.key);
      if (!quit) session_.Advance(1.0 / o_.fps);
      Show(s.kind == ScriptLine::kKey ? KeyName(s.key) : "wait");
      if (o_.key_delay > 0.0)
        std::this_thread::sleep_for(std::chrono::duration<double>(o_.key_delay));
    }
    if (!quit) LogInfo(o_.keys_path + ": the key file ended without q; every edit is saved");
    return Finish();
  }

  LabelToolResult Interactive() {
    const std::string name = "soty-label " + fs::path(o_.log_path).filename().string();
    cv::namedWindow(name, cv::WINDOW_AUTOSIZE | cv::WINDOW_KEEPRATIO | cv::WINDOW_GUI_NORMAL);
    const auto tick = std::chrono::duration<double>(1.0 / o_.fps);
    Show("-", &name);
    auto last = Clock::now();
    auto next = last + std::chrono::duration_cast<Clock::duration>(tick);
    for (;;) {
      const auto wait = std::chrono::duration_cast<std::chrono::milliseconds>(next - Clock::now());
      const int code = cv::waitKeyEx(std::max(1, static_cast<int>(wait.count())));
      if (cv::getWindowProperty(name, cv::WND_PROP_VISIBLE) < 1.0) {
        LogInfo("window closed");
        break;
      }
      std::optional<Key> key;
      if (code != -1) key = KeyFromWaitKeyEx(code);
      if (key && Handle(*key)) break;
      const auto now = Clock::now();
      session_.Advance(std::chrono::duration<double>(now - last).count());
      last = now;
      if (now >= next) next += std::chrono::duration_cast<Clock::duration>(tick);
      if (next < now) next = now + std::chrono::duration_cast<Clock::duration>(tick);
      Show(key ? KeyName(*key) : "-", &name);
    }
    cv::destroyAllWindows();
    return Finish();
  }

 private:
  // Applies one key and saves a completed edit. Returns true on quit.
  bool Handle(Key key) {
    ++result_.keys;
    const Outcome out = session_.Apply(key);
    if (out.labels_changed) Save(false);
    if (out.quit) {
      if (!session_.saved()) Save(true);
      return true;
    }
    return false;
  }

  void Save(bool must) {
    if (o_.view_only) return;  // RunLabelTool said so at the start; Finish says what is lost
    try {
      io::WriteLabels(labels_path_, session_.labels());
      session_.MarkSaved();
      ++result_.saves;
      LogDebug("saved " + labels_path_ + " (" +
               std::to_string(session_.labels().intervals.size()) + " labels)");
    } catch (const DataError& e) {
      if (must) throw;
      LogWarn(std::string("could not save the labels, will retry at the next edit: ") + e.what());
    }
  }

  void Show(const std::string& what, const std::string* window = nullptr) {
    ++result_.frames_shown;
    if (o_.trace) {
      *o_.trace << "tick " << result_.frames_shown - 1 << " key " << what
                << " | " << StatusText(session_, log_) << " | trails " << session_.trails()
                << " velocities " << session_.velocities() << " help " << session_.help()
                << " goto " << (session_.goto_entry() ? "'" + *session_.goto_entry() + "'" : "-")
                << " undo " << session_.undo_depth() << " redo " << session_.redo_depth();
      if (!session_.message().empty()) *o_.trace << " | " << session_.message();
      *o_.trace << '\n';
    }
    if (!window && o_.render_dir.empty()) return;
    const auto t0 = Clock::now();
    WindowOptions wo = o_.window;
    if (wo.title.empty()) wo.title = fs::path(o_.log_path).filename().string();
    DrawWindow(session_, log_, wo, &image_);
    draw_seconds_ += std::chrono::duration<double>(Clock::now() - t0).count();
    ++draws_;
    if (window) cv::imshow(*window, image_);
    if (!o_.render_dir.empty()) {
      char name[32];
      std::snprintf(name, sizeof name, "frame_%06lld.png",
                    static_cast<long long>(result_.frames_shown - 1));
      const std::string path = (fs::path(o_.render_dir) / name).string();
      view::WritePng(path, image_, 1, /*sync=*/false);
    }
  }

  LabelToolResult Finish() {
    if (o_.view_only && !session_.saved()) {
      LogWarn("edits were not saved (the labels folder is not writable); run again with "
              "`labels` FILE to keep labels elsewhere");
    }
    result_.labels = session_.labels();
    result_.mean_draw_ms = draws_ ? 1000.0 * draw_seconds_ / static_cast<double>(draws_) : 0.0;
    return result_;
  }

  const LabelToolOptions& o_;
  const io::GameLog& log_;
  std::string labels_path_;
  Session session_;
  LabelToolResult result_;
  cv::Mat image_;
  double draw_seconds_ = 0.0;
  std::int64_t draws_ = 0;
};

}  // namespace

bool LabelToolOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (log_path.empty()) return fail("no game log given");
  if (annotator.empty()) return fail("`annotator` must not be empty");
  if (!(key_delay >= 0.0 && key_delay <= 60.0)) return fail("`key_delay` must be in [0, 60] s");
  if (start_frame < 0) return fail("`frame` must be >= 0");
  if (!(fps >= 1.0 && fps <= 1000.0)) return fail("fps must be in [1, 1000]");
  std::string w;
  if (!window.IsValid(&w)) return fail(w);
  return true;
}

io::LabelSet LoadLabelsFor(const std::string& log_path, const io::GameLog& log,
                           const std::string& labels_path, const std::optional<ClassSet>& classes) {
  const std::string path = labels_path.empty() ? io::LabelsPathFor(log_path) : labels_path;
  if (!fs::exists(path)) {
    io::LabelSet fresh;
    fresh.uuid = RandomUuid();
    fresh.log_uuid = log.header.uuid;
    fresh.log_num_frames = log.num_frames();
    if (classes) fresh.classes = *classes;
    return fresh;
  }
  io::LabelSet labels = io::ReadLabels(path, log.header.uuid);
  if (classes && labels.classes != *classes)
    throw DataError(path, "/@classes",
                    "the file's classes are " + labels.classes.Joined() + ", not " +
                        classes->Joined() + " (`classes`): one labels file has one class set");
  if (labels.log_num_frames != log.num_frames())
    throw DataError(path, "log_num_frames",
                    "labels were made for a log of " + std::to_string(labels.log_num_frames) +
                        " frames, but " + log_path + " has " + std::to_string(log.num_frames()));
  return labels;
}

LabelToolResult RunLabelTool(const LabelToolOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  if (options.keys_path.empty()) {
    const char* display = std::getenv("DISPLAY");
    if (!display || !*display)
      throw UsageError("no display ($DISPLAY is unset): the window cannot open; use `keys` FILE "
                       "(with `render` DIR for pictures) for scripted use without a display");
  }
  if (!options.keys_path.empty()) io::RequireInputFile(options.keys_path, "key file", /*allow_pipe=*/true);
  if (!options.render_dir.empty()) io::CheckOutputFolder(options.render_dir, "`render`");
  const io::GameLog log = io::ReadGameLog(options.log_path);
  io::RequireFrames(log, options.log_path);
  if (options.start_frame >= log.num_frames()) {
    LogWarn("`frame` " + std::to_string(options.start_frame) + " is past the log's last frame " +
            std::to_string(log.num_frames() - 1) + "; opening there");
  }
  const std::string labels_path =
      options.labels_path.empty() ? io::LabelsPathFor(options.log_path) : options.labels_path;
  LabelToolOptions o = options;
  // Viewing needs no write access: in a folder this process cannot write, open for viewing.
  const std::string folder = fs::path(labels_path).parent_path().empty()
                                 ? std::string(".")
                                 : fs::path(labels_path).parent_path().string();
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    if (!options.labels_path.empty()) {
      throw DataError(labels_path, "",
                      "cannot write labels in " + folder + ": " + io::OsReason(errno));
    }
    o.view_only = true;
    LogWarn(folder + " is not writable (" + io::OsReason(errno) +
            "): viewing only, edits are not saved; give `labels` FILE to keep labels elsewhere");
  }
  std::optional<LabelsLock> lock;
  if (!o.view_only) lock.emplace(labels_path);
  Runner runner(o, log, LoadLabelsFor(o.log_path, log, labels_path, o.classes), labels_path);
  return o.keys_path.empty() ? runner.Interactive() : runner.Scripted();
}

bool AutoLabelOptions::IsValid(std::string* why) const {
  if (log_paths.empty()) {
    if (why) *why = "no game logs given";
    return false;
  }
  if (home_team != 0 && home_team != 1) {
    if (why) *why = "`home_team` must be 0 or 1";
    return false;
  }
  return teacher.IsValid(why);
}

namespace {

// One home robot's teacher labels of one log, saved to its labels file (refusing to replace
// a person's labels unless `force`).
AutoLabelResult AutoLabelRobot(const io::GameLog& log, const std::string& log_path, int home,
                               const rules::Roles& roles, const AutoLabelOptions& options) {
  AutoLabelResult r;
  r.log_path = log_path;
  r.home_robot = home;
  r.labels_path = rules::RobotLabelsPath(log_path, log.header, home);
  r.num_frames = log.num_frames();
  LabelsLock lock(r.labels_path);
  if (fs::exists(r.labels_path) && !options.force) {
    io::LabelSet old;
    try {
      old = io::ReadLabels(r.labels_path);
    } catch (const DataError& e) {
      throw DataError(r.labels_path, e.field(),
                      "cannot be read, so it may hold a person's labels; refusing to replace "
                      "it (pass `force` to replace it): " +
                          std::string(e.what()));
    }
    std::size_t person = 0;
    std::string who;
    for (const io::LabelInterval& l : old.intervals) {
      if (l.annotator != options.teacher.annotator) {
        ++person;
        if (who.empty()) who = l.annotator;
      }
    }
    if (person > 0)
      throw DataError(r.labels_path, "intervals",
                      "holds " + std::to_string(person) + " labels by " + who +
                          " (not the teacher); refusing to overwrite a person's labels "
                          "(review them in soty-label, or pass `force`)");
  }
  // One on one R's O is the opponent (TeachLabels, as before); three a side each R's O is
  // the opponent nearest to the ball (TeachRobotLabels, the teams' rule).
  io::LabelSet labels = rules::TeamRobots(log.header, 1 - options.home_team).size() == 1
                            ? rules::TeachLabels(log, home, roles.opponent, options.teacher)
                            : rules::TeachRobotLabels(log, home, options.teacher);
  labels.log_uuid = log.header.uuid;
  labels.log_num_frames = log.num_frames();
  if (labels.uuid.empty()) labels.uuid = NameUuid("teacher/" + log.header.uuid);
  io::WriteLabels(r.labels_path, labels);
  for (const io::LabelInterval& l : labels.intervals) {
    const auto c = static_cast<std::size_t>(l.cls);
    r.intervals[c] += 1;
    r.frames[c] += l.end_frame - l.start_frame + 1;
  }
  return r;
}

}  // namespace

std::vector<AutoLabelResult> AutoLabel(const AutoLabelOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  std::vector<AutoLabelResult> results;
  long long done = 0;
  for (const std::string& log_path : options.log_paths) {
    const io::GameLog log = io::ReadGameLog(log_path);
    io::RequireFrames(log, log_path);
    // Every robot of the home team is an R of its own (three a side: one labels file each,
    // rules::RobotLabelsPath); one on one, R of rules::HomeAndOpponent, as ever.
    const rules::Roles roles = rules::HomeAndOpponent(log.header, options.home_team, log_path);
    for (const int home : rules::TeamRobots(log.header, options.home_team))
      results.push_back(AutoLabelRobot(log, log_path, home, roles, options));
    ReportProgress({.task = "auto-label",
                    .done = ++done,
                    .total = static_cast<long long>(options.log_paths.size()),
                    .detail = log_path});
  }
  return results;
}

bool ExportOptions::IsValid(std::string* why) const {
  if (log_path.empty() || csv_path.empty()) {
    if (why) *why = "export needs a game log and `csv` FILE";
    return false;
  }
  return true;
}

std::int64_t ExportLabelsCsv(const ExportOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const std::string labels_path = io::LabelsPathFor(options.log_path);
  const std::string inputs[] = {options.log_path, labels_path};
  io::CheckOutputFile(options.csv_path, "`csv`", inputs, options.overwrite);
  const io::GameLog log = io::ReadGameLog(options.log_path);
  io::RequireFrames(log, options.log_path);
  if (!fs::exists(labels_path))
    throw DataError(labels_path, "", "no labels file for " + options.log_path +
                                         " (label it with soty-label or soty-label auto)");
  const io::LabelSet labels = LoadLabelsFor(options.log_path, log);
  std::string out;
  std::int64_t rows = 0;
  char buf[128];
  if (options.per_frame) {
    std::vector<LabelClass> cls;
    std::vector<bool> labelled;
    io::LabelsPerFrame(labels, log.num_frames(), &cls, &labelled);
    out += "frame,time,class,labelled\n";
    for (std::int64_t f = 0; f < log.num_frames(); ++f, ++rows) {
      const auto i = static_cast<std::size_t>(f);
      std::snprintf(buf, sizeof buf, "%lld,%.6f,", static_cast<long long>(f), log.time[i]);
      out += buf;
      out += labels.classes.Name(cls[i]);
      out += labelled[i] ? ",1\n" : ",0\n";
    }
  } else {
    out += "class,start_frame,end_frame,start_time,end_time,annotator,edited_at\n";
    for (const io::LabelInterval& l : labels.intervals) {
      std::snprintf(buf, sizeof buf, ",%lld,%lld,%.6f,%.6f,",
                    static_cast<long long>(l.start_frame), static_cast<long long>(l.end_frame),
                    log.time[static_cast<std::size_t>(l.start_frame)],
                    log.time[static_cast<std::size_t>(l.end_frame)]);
      out += labels.classes.Name(l.cls);
      out += buf;
      out += CsvField(l.annotator);
      std::snprintf(buf, sizeof buf, ",%.3f\n", l.edited_at);
      out += buf;
      ++rows;
    }
  }
  io::WriteTextFileAtomically(options.csv_path, out);
  return rows;
}

}  // namespace soty::label

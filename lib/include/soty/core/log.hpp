#pragma once
// The library's one output channel. The library never writes to stdout/stderr itself; apps
// install a sink (apps/common/app_main.hpp installs one that writes to stderr and draws
// progress bars). The default sink drops everything below kWarn and writes the rest to stderr.
#include <functional>
#include <string>
#include <string_view>

namespace soty {

enum class LogLevel { kDebug, kInfo, kWarn, kError };

using LogSink = std::function<void(LogLevel, std::string_view message)>;

// Progress of a long job: `task` names it, done/total count units (frames, epochs, games).
// `detail` is a short free text (e.g. "loss 0.0123 val_acc 0.912").
struct ProgressEvent {
  std::string_view task;
  long long done = 0;
  long long total = 0;
  std::string_view detail;
};
using ProgressSink = std::function<void(const ProgressEvent&)>;

// Replace the sinks; pass nullptr to restore the defaults. Thread-safe.
void SetLogSink(LogSink sink);
void SetProgressSink(ProgressSink sink);

void Log(LogLevel level, std::string_view message);
inline void LogInfo(std::string_view m) { Log(LogLevel::kInfo, m); }
inline void LogWarn(std::string_view m) { Log(LogLevel::kWarn, m); }
inline void LogDebug(std::string_view m) { Log(LogLevel::kDebug, m); }
void ReportProgress(const ProgressEvent& event);

}  // namespace soty

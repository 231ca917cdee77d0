#include "soty/core/log.hpp"

#include <cstdio>
#include <mutex>

namespace soty {
namespace {

std::mutex& Mutex() {
  static std::mutex m;
  return m;
}
LogSink& Sink() {
  static LogSink sink;
  return sink;
}
ProgressSink& Progress() {
  static ProgressSink sink;
  return sink;
}

}  // namespace

void SetLogSink(LogSink sink) {
  std::lock_guard lock(Mutex());
  Sink() = std::move(sink);
}

void SetProgressSink(ProgressSink sink) {
  std::lock_guard lock(Mutex());
  Progress() = std::move(sink);
}

void Log(LogLevel level, std::string_view message) {
  std::lock_guard lock(Mutex());
  if (Sink()) {
    Sink()(level, message);
  } else if (level >= LogLevel::kWarn) {
    std::fprintf(stderr, "%s: %.*s\n", level == LogLevel::kWarn ? "warning" : "error",
                 static_cast<int>(message.size()), message.data());
  }
}

void ReportProgress(const ProgressEvent& event) {
  std::lock_guard lock(Mutex());
  if (Progress()) Progress()(event);
}

}  // namespace soty

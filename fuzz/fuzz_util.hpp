#pragma once
// Shared by the harnesses: the log sink that keeps the library's warnings off stderr (a
// fuzzer prints thousands of them), and the harness entry point's error rule: every
// soty::Error (bad input, reported to the user) is a correct answer; anything else escapes and
// libFuzzer reports it (a std::bad_alloc, a CheckError, a crash).
#include <cstddef>
#include <cstdint>
#include <span>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"

namespace soty::fuzz {

inline void QuietLogs() {
  static const bool done = [] {
    SetLogSink([](LogLevel, std::string_view) {});
    SetProgressSink([](const ProgressEvent&) {});
    return true;
  }();
  (void)done;
}

template <class F>
int Run(const std::uint8_t* data, std::size_t size, F&& f) {
  QuietLogs();
  try {
    f(std::span<const std::uint8_t>(data, size));
  } catch (const soty::Error&) {
    // A refused input: what a reader must do with bad bytes.
  }
  return 0;
}

}  // namespace soty::fuzz

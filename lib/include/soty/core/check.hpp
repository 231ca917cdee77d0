#pragma once
// SOTY_CHECK(condition, message): the check of a public function's preconditions. Unlike
// assert it stays on in every build type (Release too). A failed check throws
// soty::CheckError "FILE:LINE: check failed: CONDITION: MESSAGE"; the apps report it as an
// internal error (exit 1), because it means a caller broke the documented contract, not that
// the user gave bad input (bad input is a DataError or UsageError, see soty/core/error.hpp).
// `message` is anything a std::string can be built from; it is evaluated only on failure.
// Internal invariants of a single source file may still use assert.
#include <string>

#include "soty/core/error.hpp"

namespace soty::detail {

[[noreturn]] inline void CheckFailed(const char* file, int line, const char* condition,
                                     const std::string& message) {
  std::string s = std::string(file) + ":" + std::to_string(line) + ": check failed: " + condition;
  if (!message.empty()) s += ": " + message;
  throw CheckError(s);
}

}  // namespace soty::detail

#define SOTY_CHECK(condition, message)                                                  \
  do {                                                                                  \
    if (!(condition)) [[unlikely]]                                                      \
      ::soty::detail::CheckFailed(__FILE__, __LINE__, #condition, std::string(message)); \
  } while (false)

#pragma once
// Shared by the live subcommands (soty-play host / serve, soty-record udp): ADDR:PORT flags,
// team and side flags, and SIGINT / SIGTERM turned into a stop flag the library polls.
#include <csignal>

#include <atomic>
#include <string>

#include "common/options.hpp"
#include "soty/core/error.hpp"
#include "soty/geometry/field.hpp"
#include "soty/net/udp.hpp"

namespace soty::app {

inline std::atomic<bool> g_stop{false};

// SIGINT and SIGTERM set g_stop (no SA_RESTART: a waiting poll returns at once).
inline void InstallStopSignals() {
  struct sigaction sa {};
  sa.sa_handler = [](int) { g_stop.store(true); };
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

inline net::Endpoint Endpoint(const std::string& flag, const std::string& text) {
  std::string why;
  const auto e = net::ParseEndpoint(text, &why);
  if (!e) throw UsageError(flag + ": " + why);
  return *e;
}

inline Side DefendSide(const std::string& text) {
  if (text == "-x") return Side::kNegX;
  if (text == "+x") return Side::kPosX;
  throw UsageError("--defend must be -x or +x, not '" + text + "'");
}

inline FieldGeometry Field(const std::string& name) {
  const auto f = FieldGeometry::FromName(name);
  if (!f) {
    std::string names;
    for (const std::string& n : FieldNames()) names += (names.empty() ? "" : " or ") + n;
    throw UsageError("--field must be " + names);
  }
  return *f;
}

}  // namespace soty::app

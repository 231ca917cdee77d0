#pragma once
// Shared by the four apps: parse CLI11 flags, install the stderr log/progress sinks, map
// failures to exit codes. 0 success, 1 unexpected internal error, 2 bad usage or bad data.
#include <unistd.h>

#include <cstdio>
#include <exception>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>

#include <CLI/CLI.hpp>

#include "common/options.hpp"

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/core/version.hpp"

namespace soty::app {

inline constexpr int kExitOk = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitUsage = 2;

struct Verbosity {
  bool quiet = false;
  bool verbose = false;
};

// Writes log lines to stderr; draws progress as a single updating line when stderr is a
// terminal, else one line per 10% step.
inline void InstallStderrSinks(const Verbosity* v) {
  SetLogSink([v](LogLevel level, std::string_view m) {
    if (level == LogLevel::kDebug && !v->verbose) return;
    if (level == LogLevel::kInfo && v->quiet) return;
    const char* tag = level == LogLevel::kError  ? "error: "
                      : level == LogLevel::kWarn ? "warning: "
                                                 : "";
    const std::string text = WithFlags(m);
    std::fprintf(stderr, "%s%s\n", tag, text.c_str());
  });
  const bool tty = isatty(2) != 0;
  SetProgressSink([v, tty, last = -1LL](const ProgressEvent& e) mutable {
    if (v->quiet || e.total <= 0) return;
    const long long pct = 100 * e.done / e.total;
    if (tty) {
      const int width = 30;
      const int fill = static_cast<int>(width * e.done / e.total);
      std::fprintf(stderr, "\r%.*s [%.*s%*s] %3lld%% %lld/%lld %.*s\033[K",
                   static_cast<int>(e.task.size()), e.task.data(), fill,
                   "##############################", width - fill, "", pct, e.done, e.total,
                   static_cast<int>(e.detail.size()), e.detail.data());
      if (e.done >= e.total) std::fputc('\n', stderr);
    } else if (pct / 10 != last / 10 || e.done >= e.total) {
      std::fprintf(stderr, "%.*s %3lld%% %lld/%lld %.*s\n", static_cast<int>(e.task.size()),
                   e.task.data(), pct, e.done, e.total, static_cast<int>(e.detail.size()),
                   e.detail.data());
    }
    last = e.done >= e.total ? -1 : pct;
    std::fflush(stderr);
  });
}

// Validators whose messages and --help text say the same range, in the user's words.

// A whole number >= 0 (seeds, frames). CLI11 would wrap "-1" into an unsigned option and
// report other misses with the 309 digits of the largest double.
inline CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        const bool digits = !s.empty() && s.find_first_not_of("0123456789") == std::string::npos;
        if (!digits) return "must be a whole number >= 0, not '" + s + "'";
        if (s.size() > 20 || (s.size() == 20 && s > "18446744073709551615"))
          return "must be at most 18446744073709551615, not " + s;
        return "";
      },
      ">= 0");
}

// A number in [lo, hi], or (lo, hi] with open_lo; NaN is refused (CLI11's Range lets it pass).
inline CLI::Validator InRange(double lo, double hi, bool open_lo = false) {
  return InRange(open_lo ? opt::OpenLo(lo, hi) : opt::Closed(lo, hi));
}

// An unknown first word where a subcommand is required: say it is unknown and list the known
// ones (CLI11 says only "A subcommand is required"). Returns the message, or "" if fine.
inline std::string UnknownSubcommand(const CLI::App& app, int argc, char** argv) {
  if (app.get_require_subcommand_min() < 1 || argc < 2) return "";
  const std::string word = argv[1];
  if (word.empty() || word[0] == '-') return "";
  std::string known;
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
    if (sub->check_name(word)) return "";
    known += (known.empty() ? "" : ", ") + sub->get_name();
  }
  return "unknown subcommand '" + word + "' (the subcommands are " + known + ")";
}

// Adds --quiet/--verbose, parses, runs the selected work, maps errors to exit codes.
// `run` is called after a successful parse and returns the exit code.
inline int Main(CLI::App& app, int argc, char** argv, const std::function<int()>& run) {
  static Verbosity verbosity;
  // Name the program by its file name (not the path it was started with) in usage and errors.
  if (argc > 0 && app.get_name().empty()) {
    app.name(std::filesystem::path(argv[0]).filename().string());
  }
  app.add_flag("-q,--quiet", verbosity.quiet, "Print only warnings and errors");
  app.add_flag("-v,--verbose", verbosity.verbose, "Print debug messages too");
  app.set_version_flag("--version", std::string("soty ") + kVersion);
  CollectFlags(app);  // the library's messages name options; the user reads the flags
  if (const std::string unknown = UnknownSubcommand(app, argc, argv); !unknown.empty()) {
    std::fprintf(stderr, "%s: error: %s\nRun with --help for usage.\n", app.get_name().c_str(),
                 unknown.c_str());
    return kExitUsage;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);  // prints the message and a hint
    return kExitUsage;
  }
  InstallStderrSinks(&verbosity);
  try {
    return run();
  } catch (const UsageError& e) {
    std::fprintf(stderr, "%s: error: %s\nRun with --help for usage.\n", app.get_name().c_str(),
                 WithFlags(e.what()).c_str());
    return kExitUsage;
  } catch (const Error& e) {  // DataError, UnavailableError, ComputationError
    std::fprintf(stderr, "%s: error: %s\n", app.get_name().c_str(), WithFlags(e.what()).c_str());
    return kExitUsage;
  } catch (const CheckError& e) {  // a broken precondition: a bug
    std::fprintf(stderr, "%s: internal error: %s\n", app.get_name().c_str(),
                 WithFlags(e.what()).c_str());
    return kExitInternal;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: internal error: %s\n", app.get_name().c_str(), e.what());
    return kExitInternal;
  }
}

}  // namespace soty::app

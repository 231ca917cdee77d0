#pragma once
// The apps' one place where options become flags (issue 27). The library names options in its
// messages as `name` (soty::opt::Quote) and knows no flags; every app's messages go through
// WithFlags, which writes the flag the user typed for each option this app offers: an option
// is its flag without "--", '-' read as '_' (--none-ratio: `none_ratio`), unless NameFlag says
// otherwise (--lr: `learning_rate`). Numeric flags come from the options tables or with a
// stated range (AddNumber, AddEntry): shown in --help, refused outside it (exit 2, the message
// naming the flag) before any work.
#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <CLI/CLI.hpp>

#include "soty/core/error.hpp"
#include "soty/core/options.hpp"
#include "soty/geometry/field.hpp"

namespace soty::app {

/// option name -> the flag that sets it.
inline std::map<std::string, std::string, std::less<>>& FlagNames() {
  static std::map<std::string, std::string, std::less<>> names;
  return names;
}

/// The option `option` is set by `flag` (where the flag is not the option's name).
inline void NameFlag(const std::string& option, const std::string& flag) {
  FlagNames()[option] = flag;
}

/// Every long flag of `app` and its subcommands names its option (`--none-ratio`:
/// `none_ratio`) unless NameFlag named that option first.
inline void CollectFlags(const CLI::App& app) {
  for (const CLI::Option* o : app.get_options()) {
    for (const std::string& l : o->get_lnames()) {
      std::string option = l;
      for (char& c : option)
        if (c == '-') c = '_';
      FlagNames().emplace(option, "--" + l);
    }
  }
  for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; }))
    CollectFlags(*sub);
}

/// `text` with each `option` the app has a flag for written as that flag.
inline std::string WithFlags(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  std::size_t i = 0;
  while (i < text.size()) {
    const std::size_t open = text.find('`', i);
    if (open == std::string_view::npos) break;
    const std::size_t close = text.find('`', open + 1);
    if (close == std::string_view::npos) break;
    const std::string_view name = text.substr(open + 1, close - open - 1);
    const auto it = FlagNames().find(name);
    out.append(text.substr(i, open - i));
    if (it != FlagNames().end()) {
      out += it->second;
    } else {
      out.append(text.substr(open, close - open + 1));
    }
    i = close + 1;
  }
  out.append(text.substr(i));
  return out;
}

// --- numbers with a stated range ---

/// Checks a number against `range` (NaN, infinities and trailing text refused) and says the
/// range in --help: "in [0, 1]".
inline CLI::Validator InRange(const opt::Range& range, bool integer = false) {
  return CLI::Validator(
      [range, integer](std::string& s) -> std::string {
        double v = 0.0;
        std::size_t used = 0;
        try {
          v = std::stod(s, &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (used != s.size() || !range.Contains(v) ||
            (integer && v != static_cast<double>(static_cast<long long>(v))))
          return "must be " + std::string(integer ? "a whole number " : "") + range.Text() +
                 ", not " + s;
        return "";
      },
      range.Text());
}

/// A numeric flag: `help` with the range and unit appended ("(m, in [0, 0.05])"), the default
/// shown, values outside `range` refused.
template <class T>
CLI::Option* AddNumber(CLI::App* cmd, const std::string& flag, T* value, const opt::Range& range,
                       std::string_view unit, const std::string& help) {
  std::string h = help;
  if (!unit.empty()) h += " (" + std::string(unit) + ")";
  return cmd->add_option(flag, *value, h)
      ->check(InRange(range, std::is_integral_v<T>))
      ->capture_default_str();
}
/// The same for an optional number (no default shown).
template <class T>
CLI::Option* AddNumber(CLI::App* cmd, const std::string& flag, std::optional<T>* value,
                       const opt::Range& range, std::string_view unit, const std::string& help) {
  std::string h = help;
  if (!unit.empty()) h += " (" + std::string(unit) + ")";
  return cmd->add_option(flag, *value, h)->check(InRange(range, std::is_integral_v<T>));
}

/// The flag `flag` for the option `option` of struct S (its table's help, unit and range),
/// into s's field. The option's messages name the flag.
template <class S>
CLI::Option* AddEntry(CLI::App* cmd, const std::string& flag, S* s, std::string_view option,
                      const std::string& help = "") {
  const opt::Entry<S>* e = opt::Find<S>(option);
  if (e == nullptr) throw std::logic_error("no option " + std::string(option));
  NameFlag(std::string(option), flag);
  const std::string h = help.empty() ? std::string(e->help) : help;
  switch (e->kind) {
    case opt::Kind::kReal:
      return AddNumber(cmd, flag, &(s->*(e->real)), e->range, e->unit, h);
    case opt::Kind::kInt:
      return AddNumber(cmd, flag, &(s->*(e->integer)), e->range, e->unit, h);
    case opt::Kind::kBool:
      return cmd->add_flag(flag, s->*(e->flag), h);
    case opt::Kind::kText:
      return cmd->add_option(flag, s->*(e->text), h)->capture_default_str();
    default:
      throw std::logic_error("option " + std::string(option) + " has no flag kind");
  }
}

/// "10,12,6,2" -> {10, 12, 6, 2}, each a whole number in [lo, hi]; an empty item ("10,,2"),
/// a sign or a fraction is refused. Returns "" or what is wrong.
inline std::string ParseWholeNumbers(const std::string& text, int lo, int hi,
                                     std::vector<int>* out) {
  std::vector<int> v;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = text.find(',', start);
    const std::string item =
        text.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const bool digits = !item.empty() && item.size() <= 9 &&
                        item.find_first_not_of("0123456789") == std::string::npos;
    const long long n = digits ? std::stoll(item) : -1;
    if (!digits || n < lo || n > hi)
      return "every item must be a whole number in [" + std::to_string(lo) + ", " +
             std::to_string(hi) + "], not '" + item + "' (in '" + text + "')";
    v.push_back(static_cast<int>(n));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (out) *out = std::move(v);
  return "";
}
/// A comma-separated list of whole numbers in [lo, hi] (ParseWholeNumbers), at parse time.
inline CLI::Validator WholeNumberList(int lo, int hi) {
  return CLI::Validator([lo, hi](std::string& s) { return ParseWholeNumbers(s, lo, hi, nullptr); },
                        "each in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
}
/// The list of `flag` (checked by WholeNumberList already); throws UsageError naming it.
inline std::vector<int> WholeNumbers(const std::string& flag, const std::string& text, int lo,
                                     int hi) {
  std::vector<int> v;
  const std::string why = ParseWholeNumbers(text, lo, hi, &v);
  if (!why.empty()) throw UsageError(flag + ": " + why);
  return v;
}

// --- what several apps share ---

/// The field presets, for --field.
inline const std::vector<std::string>& FieldNames() {
  static const std::vector<std::string> names = {"mirosot96", "vss3v3"};
  return names;
}
/// --field NAME, one of the presets.
inline CLI::Option* AddFieldFlag(CLI::App* cmd, std::string* name,
                                 const std::string& help = "Field preset") {
  return cmd->add_option("--field", *name, help)
      ->check(CLI::IsMember(FieldNames()))
      ->capture_default_str();
}

/// A game's length in minutes: (0, 1440] (a day), or `range` where the library allows less.
inline constexpr opt::Range kMinutes = opt::OpenLo(0, 1440);
inline CLI::Option* AddMinutesFlag(CLI::App* cmd, double* minutes, const std::string& help,
                                   const opt::Range& range = kMinutes) {
  return AddNumber(cmd, "--minutes", minutes, range, "", help);
}

/// --duration: seconds of wall time, [0, 86400] (0: until stopped).
inline CLI::Option* AddDurationFlag(CLI::App* cmd, double* seconds, const std::string& help) {
  return AddNumber(cmd, "--duration", seconds, opt::Closed(0, 86400), "s", help);
}

/// --columns: games shown in a score table, [1, 1000].
inline CLI::Option* AddColumnsFlag(CLI::App* cmd, int* columns, const std::string& help) {
  return AddNumber(cmd, "--columns", columns, opt::Closed(1, 1000), "", help);
}

/// --wheel-radius: metres, (0, 0.5).
inline CLI::Option* AddWheelRadiusFlag(CLI::App* cmd, double* radius) {
  return AddNumber(cmd, "--wheel-radius", radius, opt::Open(0, 0.5), "m",
                   "Wheel rad/s = track m/s / this");
}

/// "max" or a number in [0.01, 10000] (serve's pace, game seconds per wall second).
inline CLI::Validator SpeedOrMax() {
  const CLI::Validator number = InRange(opt::Closed(0.01, 10000));
  return CLI::Validator(
      [number](std::string& s) -> std::string {
        if (s == "max") return "";
        std::string copy = s;
        const std::string why = number(copy);
        return why.empty() ? "" : "must be max or a number in [0.01, 10000], not " + s;
      },
      "max or in [0.01, 10000]");
}

/// --team-size: 1 (one on one) or 3 (three a side).
inline CLI::Option* AddTeamSizeFlag(CLI::App* cmd, int* team_size, const std::string& help) {
  return cmd->add_option("--team-size", *team_size, help)
      ->check(CLI::IsMember({1, 3}))
      ->capture_default_str();
}

/// --position-noise and --heading-noise: the camera's noise, std dev ("`what` positions").
inline void AddCameraNoiseFlags(CLI::App* cmd, double* position_noise, double* heading_noise,
                                const std::string& what) {
  AddNumber(cmd, "--position-noise", position_noise, opt::Closed(0, 0.05), "m",
            what + " positions");
  AddNumber(cmd, "--heading-noise", heading_noise, opt::Closed(0, 0.5), "rad", what + " headings");
}

}  // namespace soty::app

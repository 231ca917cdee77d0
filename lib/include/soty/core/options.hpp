#pragma once
// Options declared once (issue 27): one table per options struct gives its checks (IsValid),
// its hash (the configuration UUID of a log), its JSON, the apps' flags and their --help text,
// and the labs' --set names. docs/development.md, "Adding an option", says how to add one.
//
// A table is an `opt::Table<S>` specialisation holding `static constexpr std::array kEntries`
// of `opt::Entry<S>`, one a field, in hash order:
//
//   template <> struct opt::Table<rules::BlockPointParams> {
//     using S = rules::BlockPointParams;
//     static constexpr std::array kEntries = {
//         opt::Real(&S::distance, "distance", "m", opt::AtLeast(0), "Out from the goal centre"),
//         ...};
//   };
//   static_assert(opt::Covers<rules::BlockPointParams>());   // every field has its entry
//
// Messages name options as `name` (backquoted, soty::opt::Quote): the library knows no
// command-line flags; an app maps option names to the flags it offers (apps/common/options.hpp)
// and rewrites the backquoted names in what it prints.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "soty/core/hash.hpp"

namespace soty::opt {

/// The kinds of entries. kSub: a nested options struct (its own table or Hash/IsValid);
/// kCustom: a field the table cannot encode alone (hash and check written by hand, beside it);
/// kGroup: no field, a hash group: when its condition holds, its label then the next `count`
/// entries are hashed, else they are skipped (the pattern that keeps old UUIDs when a group
/// of new fields keeps the old behaviour).
enum class Kind { kReal, kInt, kBool, kText, kSeed, kSub, kCustom, kGroup };

/// How a field enters the hash. kAlways: its value; kWhenSet: only when it differs from the
/// struct's default, as the label then the value (a bool: the label alone), so that the
/// configurations from before the field existed keep their UUIDs; kNever: not at all (where
/// the output goes, watchers).
enum class Hashing { kAlways, kWhenSet, kNever };

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// A range of numbers, each end open or closed; infinite ends are open. NaN is never in it.
struct Range {
  double lo = -kInf;
  double hi = kInf;
  bool lo_open = true;
  bool hi_open = true;
  constexpr bool Contains(double v) const {
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi) && v == v && v != kInf &&
           v != -kInf;
  }
  /// "in [0, 1)", ">= 0", "> 0", "<= 5", "any finite number".
  std::string Text() const;
};
constexpr Range Closed(double lo, double hi) {
  return {lo, hi, false, false};
}
constexpr Range Open(double lo, double hi) {
  return {lo, hi, true, true};
}
constexpr Range OpenLo(double lo, double hi) {
  return {lo, hi, true, false};
}  ///< (lo, hi]
constexpr Range OpenHi(double lo, double hi) {
  return {lo, hi, false, true};
}  ///< [lo, hi)
constexpr Range AtLeast(double lo) {
  return {lo, kInf, false, true};
}
constexpr Range Above(double lo) {
  return {lo, kInf, true, true};
}
constexpr Range AnyFinite() {
  return {};
}
/// A velocity level of the paper's 3-bit command.
constexpr Range Level() {
  return Closed(0, 7);
}

/// A number as the messages and --help write it: a whole number in full (1000000), others in
/// up to 6 significant digits (0.033, 1e+30).
inline std::string Num(double v) {
  if (v == std::floor(v) && std::abs(v) < 1e15) return std::to_string(static_cast<long long>(v));
  std::ostringstream o;
  o << v;
  return o.str();
}
inline std::string Range::Text() const {
  const bool has_lo = lo != -kInf, has_hi = hi != kInf;
  if (has_lo && has_hi)
    return std::string("in ") + (lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return (lo_open ? "> " : ">= ") + Num(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + Num(hi);
  return "any finite number";
}

/// An option's name as messages write it: `name`. Apps rewrite it to their flag.
inline std::string Quote(std::string_view name) {
  return "`" + std::string(name) + "`";
}

template <class S>
struct Entry {
  Kind kind = Kind::kReal;
  std::string_view name;  ///< snake_case, the field's name
  std::string_view unit;  ///< SI unit ("m", "s", "rad", "m/s"; "" for none)
  Range range;            ///< kReal, kInt: the values IsValid accepts
  std::string_view help;
  Hashing hashing = Hashing::kAlways;
  std::string_view label;  ///< kWhenSet and kGroup: the string hashed first
  double S::*real = nullptr;
  int S::*integer = nullptr;
  bool S::*flag = nullptr;
  std::string S::*text = nullptr;
  std::uint64_t S::*seed = nullptr;
  /// kSub, kCustom: hash and check the field (the check may be null: nothing to check);
  /// kSub and kGroup: `when` (may be null: always) says whether it is hashed.
  void (*hash)(const S&, Hasher&) = nullptr;
  bool (*valid)(const S&, std::string*) = nullptr;
  bool (*when)(const S&) = nullptr;
  /// kSub: sets the option `name` (a name or a dotted path) of the nested struct, if its table
  /// has it (SetNumber); null when the nested struct has no table.
  bool (*set)(S&, std::string_view, double) = nullptr;
  int count = 0;        ///< kGroup: entries in the group
  bool checked = true;  ///< kReal, kInt: IsValid checks the range

  /// Hashed only when not the default, as `label` then the value.
  constexpr Entry WhenSet(std::string_view l) const {
    Entry e = *this;
    e.hashing = Hashing::kWhenSet;
    e.label = l;
    return e;
  }
  constexpr Entry NoHash() const {
    Entry e = *this;
    e.hashing = Hashing::kNever;
    return e;
  }
  /// The range is documented (and the apps' flags check it) but IsValid leaves it to the
  /// hand-written lines after the table (a message of its own, or a range that depends on
  /// another field).
  constexpr Entry Unchecked() const {
    Entry e = *this;
    e.checked = false;
    return e;
  }
  constexpr bool is_member() const { return kind != Kind::kGroup; }
};

template <class S>
constexpr Entry<S> Real(double S::*m, std::string_view name, std::string_view unit, Range r,
                        std::string_view help) {
  Entry<S> e;
  e.kind = Kind::kReal;
  e.name = name;
  e.unit = unit;
  e.range = r;
  e.help = help;
  e.real = m;
  return e;
}
template <class S>
constexpr Entry<S> Int(int S::*m, std::string_view name, std::string_view unit, Range r,
                       std::string_view help) {
  Entry<S> e = Real<S>(nullptr, name, unit, r, help);
  e.kind = Kind::kInt;
  e.integer = m;
  return e;
}
template <class S>
constexpr Entry<S> Bool(bool S::*m, std::string_view name, std::string_view help) {
  Entry<S> e;
  e.kind = Kind::kBool;
  e.name = name;
  e.help = help;
  e.flag = m;
  return e;
}
template <class S>
constexpr Entry<S> Text(std::string S::*m, std::string_view name, std::string_view help) {
  Entry<S> e;
  e.kind = Kind::kText;
  e.name = name;
  e.help = help;
  e.text = m;
  return e;
}
/// A seed (any 64-bit value), hashed as U64.
template <class S>
constexpr Entry<S> Seed(std::uint64_t S::*m, std::string_view name, std::string_view help) {
  Entry<S> e;
  e.kind = Kind::kSeed;
  e.name = name;
  e.help = help;
  e.seed = m;
  return e;
}

/// The table of options struct S: specialised beside S (`static constexpr std::array kEntries`).
template <class S>
struct Table;
template <class S>
bool SetNumber(S& s, std::string_view name, double value);

template <class M>
struct MemberOf;
template <class S, class T>
struct MemberOf<T S::*> {
  using Struct = S;
  using Type = T;
};

/// A nested options struct with its own `IsValid(std::string*)` (and `Hash(Hasher&)`, if
/// it is hashed); its
/// messages are prefixed with "name: ". `when` (optional): hashed only when it holds.
template <auto M>
constexpr Entry<typename MemberOf<decltype(M)>::Struct> Sub(
    std::string_view name, std::string_view help,
    bool (*when)(const typename MemberOf<decltype(M)>::Struct&) = nullptr) {
  using S = typename MemberOf<decltype(M)>::Struct;
  Entry<S> e;
  e.kind = Kind::kSub;
  e.name = name;
  e.help = help;
  e.when = when;
  using T = typename MemberOf<decltype(M)>::Type;
  if constexpr (requires(const T& t, Hasher& h) { t.Hash(h); })
    e.hash = [](const S& s, Hasher& h) { (s.*M).Hash(h); };
  else
    e.hashing = Hashing::kNever;  // a struct that is never hashed (no Hash)
  e.valid = [](const S& s, std::string* why) { return (s.*M).IsValid(why); };
  if constexpr (requires { Table<T>::kEntries; })
    e.set = [](S& s, std::string_view option, double v) { return SetNumber(s.*M, option, v); };
  return e;
}

/// A field the table cannot encode alone: its hash (null: not hashed) and check (null: none)
/// are written by hand beside the table.
template <class S>
constexpr Entry<S> Custom(std::string_view name, std::string_view help,
                          void (*hash)(const S&, Hasher&),
                          bool (*valid)(const S&, std::string*) = nullptr) {
  Entry<S> e;
  e.kind = Kind::kCustom;
  e.name = name;
  e.help = help;
  e.hash = hash;
  e.valid = valid;
  if (!hash) e.hashing = Hashing::kNever;
  return e;
}

/// A hash group: when `when` holds, `label` then the next `count` entries; else none of them.
template <class S>
constexpr Entry<S> Group(std::string_view label, bool (*when)(const S&), int count) {
  Entry<S> e;
  e.kind = Kind::kGroup;
  e.name = label;
  e.label = label;
  e.when = when;
  e.count = count;
  return e;
}

template <class S>
constexpr const auto& EntriesOf() {
  return Table<S>::kEntries;
}

/// The default of S, what kWhenSet compares with.
template <class S>
const S& Default() {
  static const S d{};
  return d;
}

// --- the number of fields of an aggregate (C++20: the largest N with S{any x N} valid) ---
namespace detail {
struct AnyField {
  template <class T>
  operator T() const;  // never defined: only in unevaluated contexts
};
template <class S, std::size_t... I>
constexpr bool BracesWith(std::index_sequence<I...>) {
  return requires {
    S{(static_cast<void>(I), AnyField{})...};
  };
}
template <class S, std::size_t N = 0>
constexpr std::size_t CountFields() {
  if constexpr (N > 128) {
    return N;
  } else if constexpr (BracesWith<S>(std::make_index_sequence<N + 1>{})) {
    return CountFields<S, N + 1>();
  } else {
    return N;
  }
}
}  // namespace detail

/// The number of fields of the aggregate S.
template <class S>
constexpr std::size_t FieldCount() {
  static_assert(std::is_aggregate_v<S>, "an options struct is an aggregate");
  return detail::CountFields<S>();
}
/// The number of entries of S's table that stand for a field (groups do not).
template <class S>
constexpr std::size_t EntryCount() {
  std::size_t n = 0;
  for (const auto& e : EntriesOf<S>()) n += e.is_member() ? 1 : 0;
  return n;
}
/// True when S's table has as many field entries as S has fields: a field added to the struct
/// but not to its table fails the static_assert beside the table.
template <class S>
constexpr bool Covers() {
  return FieldCount<S>() == EntryCount<S>();
}

// --- what the table gives ---

/// The value of a numeric entry as a double (kReal, kInt).
template <class S>
double NumberOf(const Entry<S>& e, const S& s) {
  return e.kind == Kind::kInt ? static_cast<double>(s.*e.integer) : s.*e.real;
}

/// "`name` must be in [0, 1] m, not 2": the message of a value outside its range.
inline std::string RangeMessage(std::string_view prefix, std::string_view name, const Range& range,
                                std::string_view unit, double value) {
  return std::string(prefix) + Quote(name) + " must be " + range.Text() +
         (unit.empty() ? "" : " " + std::string(unit)) + ", not " + Num(value);
}

/// Checks every entry in table order: numbers in their range, nested structs valid, custom
/// checks; the first failure's message into *why (prefixed with `prefix`).
template <class S>
bool CheckAll(const S& s, std::string* why, std::string_view prefix = "") {
  for (const auto& e : EntriesOf<S>()) {
    if ((e.kind == Kind::kReal || e.kind == Kind::kInt) && e.checked) {
      const double v = NumberOf(e, s);
      if (!e.range.Contains(v)) {
        if (why) *why = RangeMessage(prefix, e.name, e.range, e.unit, v);
        return false;
      }
    } else if ((e.kind == Kind::kSub || e.kind == Kind::kCustom) && e.valid) {
      std::string sub;
      if (!e.valid(s, &sub)) {
        if (why)
          *why =
              std::string(prefix) + (e.kind == Kind::kSub ? std::string(e.name) + ": " : "") + sub;
        return false;
      }
    }
  }
  return true;
}

/// Feeds S's fields into `h` as its table says (order, kWhenSet labels, groups).
template <class S>
void HashAll(const S& s, Hasher& h) {
  const auto& t = EntriesOf<S>();
  for (std::size_t i = 0; i < t.size(); ++i) {
    const Entry<S>& e = t[i];
    if (e.kind == Kind::kGroup) {
      if (e.when(s))
        h.Str(e.label);
      else
        i += static_cast<std::size_t>(e.count);
      continue;
    }
    if (e.hashing == Hashing::kNever) continue;
    const bool when_set = e.hashing == Hashing::kWhenSet;
    switch (e.kind) {
      case Kind::kReal:
        if (!when_set)
          h.F64(s.*e.real);
        else if (s.*e.real != Default<S>().*e.real)
          h.Str(e.label).F64(s.*e.real);
        break;
      case Kind::kInt:
        if (!when_set)
          h.I64(s.*e.integer);
        else if (s.*e.integer != Default<S>().*e.integer)
          h.Str(e.label).I64(s.*e.integer);
        break;
      case Kind::kBool:
        if (!when_set)
          h.Bool(s.*e.flag);
        else if (s.*e.flag != Default<S>().*e.flag)
          h.Str(e.label);
        break;
      case Kind::kText:
        if (!when_set)
          h.Str(s.*e.text);
        else if (s.*e.text != Default<S>().*e.text)
          h.Str(e.label).Str(s.*e.text);
        break;
      case Kind::kSeed:
        h.U64(s.*e.seed);
        break;
      case Kind::kSub:
      case Kind::kCustom:
        if (e.hash && (!e.when || e.when(s))) e.hash(s, h);
        break;
      case Kind::kGroup:
        break;
    }
  }
}

/// The entry of S named `name`, or null.
template <class S>
const Entry<S>* Find(std::string_view name) {
  for (const auto& e : EntriesOf<S>())
    if (e.is_member() && e.name == name) return &e;
  return nullptr;
}

/// Calls f(entry) for every field entry of S (not the groups).
template <class S, class F>
void ForEachEntry(F&& f) {
  for (const auto& e : EntriesOf<S>())
    if (e.is_member()) f(e);
}

/// The help text of a numeric entry: its help, then its range and unit ("(m, >= 0)").
template <class S>
std::string HelpOf(const Entry<S>& e) {
  std::string s(e.help);
  if (e.kind == Kind::kReal || e.kind == Kind::kInt) {
    s += " (";
    if (!e.unit.empty()) s += std::string(e.unit) + ", ";
    s += e.range.Text() + ")";
  }
  return s;
}

/// Sets the number (or bool: 0 is false) named `name` in s: a field of S's table, else the
/// first field of that name in its nested structs (depth first, in table order); "a.b" names
/// field b of the nested struct a. Returns false when S has no such option. The value is not
/// checked here: IsValid says whether it fits.
template <class S>
bool SetNumber(S& s, std::string_view name, double value) {
  const std::size_t dot = name.find('.');
  if (dot != std::string_view::npos) {
    const std::string_view head = name.substr(0, dot), rest = name.substr(dot + 1);
    for (const auto& e : EntriesOf<S>())
      if (e.kind == Kind::kSub && e.name == head && e.set) return e.set(s, rest, value);
    return false;
  }
  for (const auto& e : EntriesOf<S>()) {
    if (e.name != name) continue;
    switch (e.kind) {
      case Kind::kReal:
        s.*e.real = value;
        return true;
      case Kind::kInt:
        s.*e.integer = static_cast<int>(value);
        return true;
      case Kind::kBool:
        s.*e.flag = value != 0.0;
        return true;
      default:
        break;
    }
  }
  for (const auto& e : EntriesOf<S>())
    if (e.kind == Kind::kSub && e.set && e.set(s, name, value)) return true;
  return false;
}

}  // namespace soty::opt

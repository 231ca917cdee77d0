#include "soty/team/strategy.hpp"

#include "soty/core/check.hpp"
#include "team/builtin.hpp"
#include "team/json_read.hpp"

namespace soty::team {

std::string_view OpponentKindName(OpponentKind kind) {
  switch (kind) {
    case OpponentKind::kFast: return "fast";
    case OpponentKind::kSlow: return "slow";
    case OpponentKind::kWeak: return "weak";
  }
  return "unknown";
}

std::optional<OpponentKind> OpponentKindFromName(std::string_view name) {
  for (OpponentKind k : {OpponentKind::kFast, OpponentKind::kSlow, OpponentKind::kWeak}) {
    if (OpponentKindName(k) == name) return k;
  }
  return std::nullopt;
}

std::string_view ImportanceName(Importance importance) {
  return importance == Importance::kHigh ? "high" : "low";
}

std::optional<Importance> ImportanceFromName(std::string_view name) {
  if (name == "low") return Importance::kLow;
  if (name == "high") return Importance::kHigh;
  return std::nullopt;
}

bool StrategyRule::Matches(const GameSituation& s) const {
  bool ok = opponent.empty();
  for (OpponentKind k : opponent) ok = ok || k == s.opponent;
  if (!ok) return false;
  ok = importance.empty();
  for (Importance i : importance) ok = ok || i == s.importance;
  if (!ok) return false;
  if (min_score_difference && s.score_difference < *min_score_difference) return false;
  if (max_score_difference && s.score_difference > *max_score_difference) return false;
  return true;
}

const StrategyRule& StrategyDatabase::Choose(const GameSituation& situation) const {
  SOTY_CHECK(!rules.empty(), "an empty strategy database");
  for (const StrategyRule& rule : rules) {
    if (rule.Matches(situation)) return rule;
  }
  return rules.back();  // unreachable for a parsed database: its last rule matches everything
}

namespace {

using detail::Index;
using detail::Json;
using detail::Reader;

template <typename T, typename F>
std::vector<T> ParseNames(const Reader& r, const Json& j, const std::string& p, F from_name,
                          const char* allowed) {
  r.Array(j, p, 1);
  std::vector<T> out;
  for (std::size_t i = 0; i < j.size(); ++i) {
    const std::string name = r.String(j[i], Index(p, i));
    const auto v = from_name(name);
    if (!v) r.Fail(Index(p, i), "'" + name + "' is not one of " + allowed);
    out.push_back(*v);
  }
  return out;
}

}  // namespace

StrategyDatabase ParseStrategyDatabase(const std::string& text, const std::string& path,
                                       const StrategyBook& book) {
  const Reader r{path};
  const Json j = r.Parse(text);
  r.OnlyKeys(j, "", {"format", "rules"});
  if (r.String(r.Member(j, "", "format"), "/format") != "soty-strategy-database-1") {
    r.Fail("/format", "must be \"soty-strategy-database-1\"");
  }
  const Json& rules = r.Array(r.Member(j, "", "rules"), "/rules", 1);
  StrategyDatabase db;
  for (std::size_t i = 0; i < rules.size(); ++i) {
    const std::string p = Index("/rules", i);
    r.OnlyKeys(rules[i], p, {"when", "strategy", "why"});
    StrategyRule rule;
    rule.strategy = r.String(r.Member(rules[i], p, "strategy"), p + "/strategy");
    if (!book.Find(rule.strategy)) {
      r.Fail(p + "/strategy", "'" + rule.strategy + "' is not a strategy (" + book.Names() + ")");
    }
    if (const Json* why = r.Optional(rules[i], p, "why")) rule.why = r.String(*why, p + "/why");
    const std::string wp = p + "/when";
    const Json& when = r.Member(rules[i], p, "when");
    r.OnlyKeys(when, wp, {"opponent", "importance", "min_score_difference",
                          "max_score_difference"});
    if (const Json* o = r.Optional(when, wp, "opponent")) {
      rule.opponent = ParseNames<OpponentKind>(r, *o, wp + "/opponent", OpponentKindFromName,
                                               "fast, slow, weak");
    }
    if (const Json* o = r.Optional(when, wp, "importance")) {
      rule.importance = ParseNames<Importance>(r, *o, wp + "/importance", ImportanceFromName,
                                               "low, high");
    }
    if (const Json* o = r.Optional(when, wp, "min_score_difference")) {
      rule.min_score_difference = r.Integer(*o, wp + "/min_score_difference");
    }
    if (const Json* o = r.Optional(when, wp, "max_score_difference")) {
      rule.max_score_difference = r.Integer(*o, wp + "/max_score_difference");
    }
    if (rule.min_score_difference && rule.max_score_difference &&
        *rule.min_score_difference > *rule.max_score_difference) {
      r.Fail(wp, "min_score_difference is above max_score_difference");
    }
    db.rules.push_back(std::move(rule));
  }
  const StrategyRule& last = db.rules.back();
  if (!last.opponent.empty() || !last.importance.empty() || last.min_score_difference ||
      last.max_score_difference) {
    r.Fail(Index("/rules", db.rules.size() - 1) + "/when",
           "the last rule must have no condition (it is the default)");
  }
  return db;
}

StrategyDatabase ReadStrategyDatabase(const std::string& path, const StrategyBook& book) {
  return ParseStrategyDatabase(detail::ReadText(path), path, book);
}

const StrategyDatabase& BuiltinStrategyDatabase() {
  static const StrategyDatabase db = ParseStrategyDatabase(
      std::string(detail::kDatabaseJson), std::string(kBuiltinDatabasePath), BuiltinStrategies());
  return db;
}

}  // namespace soty::team

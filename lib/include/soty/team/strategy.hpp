#pragma once
// The strategy database (Shim, Kim et al. 1997, section 6.2): the human operator chooses the
// team's strategy according to the opponent, the game's importance and the score. The
// database is a file of if-then rules (models/strategies/database.json, docs/team.md): the
// first rule whose conditions hold names the strategy.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "soty/team/roles.hpp"

namespace soty::team {

/// What the operator knows of the opponent.
enum class OpponentKind : int { kFast = 0, kSlow = 1, kWeak = 2 };
std::string_view OpponentKindName(OpponentKind kind);  ///< "fast", "slow", "weak"
std::optional<OpponentKind> OpponentKindFromName(std::string_view name);

/// How much the game matters.
enum class Importance : int { kLow = 0, kHigh = 1 };
std::string_view ImportanceName(Importance importance);  ///< "low", "high"
std::optional<Importance> ImportanceFromName(std::string_view name);

/// The situation the operator looks at.
struct GameSituation {
  OpponentKind opponent = OpponentKind::kSlow;
  Importance importance = Importance::kLow;
  int score_difference = 0;  ///< own goals - opponent's goals, count
};

/// One rule: every condition that is present must hold.
struct StrategyRule {
  std::vector<OpponentKind> opponent;   ///< any of these; empty = any opponent
  std::vector<Importance> importance;   ///< any of these; empty = any importance
  std::optional<int> min_score_difference;  ///< goals, inclusive
  std::optional<int> max_score_difference;  ///< goals, inclusive
  std::string strategy;  ///< a name in the strategy book
  std::string why;       ///< the operator's reason, for the log and the doc
  bool Matches(const GameSituation& situation) const;
};

struct StrategyDatabase {
  std::vector<StrategyRule> rules;  ///< in file order; the last one has no condition
  /// The first matching rule (there always is one: the last rule matches everything).
  const StrategyRule& Choose(const GameSituation& situation) const;
};

/// Parses a database file's text (JSON, docs/team.md). Every strategy it names must be in
/// `book`, and the last rule must have no condition (the default). Throws DataError naming
/// `path` and the JSON pointer of the bad field.
StrategyDatabase ParseStrategyDatabase(const std::string& text, const std::string& path,
                                       const StrategyBook& book);
StrategyDatabase ReadStrategyDatabase(const std::string& path, const StrategyBook& book);
/// The shipped database (models/strategies/database.json, compiled in), over the built-in
/// strategies.
const StrategyDatabase& BuiltinStrategyDatabase();
inline constexpr std::string_view kBuiltinDatabasePath = "models/strategies/database.json";

}  // namespace soty::team

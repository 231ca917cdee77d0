#include "soty/team/set_plays.hpp"

#include <algorithm>
#include <limits>
#include <set>
#include <utility>

#include "soty/agent/actions.hpp"
#include "team/builtin.hpp"
#include "team/json_read.hpp"

namespace soty::team {

std::string_view RestartName(RestartKind restart) {
  switch (restart) {
    case RestartKind::kKickoff: return "kick-off";
    case RestartKind::kPenaltyKick: return "penalty";
    case RestartKind::kFreeKick: return "free-kick";
    case RestartKind::kFreeBall: return "free-ball";
    case RestartKind::kGoalKick: return "goal-kick";
  }
  return "unknown";
}

std::optional<RestartKind> RestartFromName(std::string_view name) {
  for (RestartKind r : {RestartKind::kKickoff, RestartKind::kPenaltyKick, RestartKind::kFreeKick, RestartKind::kFreeBall,
                    RestartKind::kGoalKick}) {
    if (RestartName(r) == name) return r;
  }
  return std::nullopt;
}

std::string_view TakerName(Taker taker) {
  switch (taker) {
    case Taker::kUs: return "us";
    case Taker::kThem: return "them";
    case Taker::kAny: return "any";
  }
  return "unknown";
}

std::optional<Taker> TakerFromName(std::string_view name) {
  for (Taker t : {Taker::kUs, Taker::kThem, Taker::kAny}) {
    if (TakerName(t) == name) return t;
  }
  return std::nullopt;
}

Taker TakerOf(const Restart& restart, int team) {
  if (restart.team < 0) return Taker::kAny;
  return restart.team == team ? Taker::kUs : Taker::kThem;
}

std::string_view AnchorName(Anchor anchor) {
  switch (anchor) {
    case Anchor::kField: return "field";
    case Anchor::kBall: return "ball";
    case Anchor::kOwnGoal: return "own-goal";
  }
  return "unknown";
}

std::optional<Anchor> AnchorFromName(std::string_view name) {
  for (Anchor a : {Anchor::kField, Anchor::kBall, Anchor::kOwnGoal}) {
    if (AnchorName(a) == name) return a;
  }
  return std::nullopt;
}

agent::ActionId ThenAction(Then then) {
  switch (then) {
    case Then::kShoot: return agent::ActionId::kShoot;
    case Then::kInterceptBall: return agent::ActionId::kInterceptBall;
    case Then::kPositionToShoot: return agent::ActionId::kPositionToShoot;
    case Then::kSweepBall: return agent::ActionId::kSweepBall;
    case Then::kBlock: return agent::ActionId::kBlock;
    default: return agent::ActionId::kUnknown;
  }
}

std::string_view ThenName(Then then) {
  if (then == Then::kHold) return "hold";
  if (then == Then::kZone) return "zone";
  return agent::ActionName(ThenAction(then));
}

std::optional<Then> ThenFromName(std::string_view name) {
  for (Then t : {Then::kHold, Then::kZone, Then::kShoot, Then::kInterceptBall,
                 Then::kPositionToShoot, Then::kSweepBall, Then::kBlock}) {
    if (ThenName(t) == name) return t;
  }
  return std::nullopt;
}

bool ThenChasesBall(Then then) {
  return then == Then::kShoot || then == Then::kInterceptBall ||
         then == Then::kPositionToShoot || then == Then::kSweepBall;
}

const SetPlayMove* SetPlay::MoveFor(const Strategy& strategy, int robot) const {
  if (robot < 0 || robot >= static_cast<int>(strategy.robots.size())) return nullptr;
  const Role role = strategy.robots[robot].role;
  int rank = 0;
  for (int i = 0; i < robot; ++i) rank += strategy.robots[i].role == role;
  for (const SetPlayMove& m : moves) {
    if (m.role == role && m.index == rank) return &m;
  }
  return nullptr;
}

const SetPlay* SetPlayBook::Select(RestartKind restart, Taker taker) const {
  for (const SetPlay& p : plays) {
    if (p.restart == restart && p.taker == taker) return &p;
  }
  for (const SetPlay& p : plays) {
    if (p.restart == restart && p.taker == Taker::kAny) return &p;
  }
  return nullptr;
}

Vec2 MovePoint(const FieldGeometry& field, Side side, const SetPlayMove& move, Vec2 ball,
               double inset, bool mirrored) {
  const agent::OwnFrame own{side};
  Vec2 anchor;  // own frame, metres
  switch (move.anchor) {
    case Anchor::kField: anchor = {0.0, 0.0}; break;
    case Anchor::kBall: anchor = own.Point(ball); break;
    case Anchor::kOwnGoal: anchor = {-field.HalfLength(), 0.0}; break;
  }
  const double v = mirrored ? -move.at.y : move.at.y;
  const Vec2 p = anchor + Vec2{move.at.x * field.length, v * field.width};
  return ClipToField(field, own.Point(p), inset);
}

double SetPlayClearance(const FieldGeometry& field, Side side, const SetPlay& play,
                        const Strategy& strategy, const std::vector<Pose>& own, Vec2 ball,
                        double inset, bool mirrored) {
  const std::size_t n = own.size();
  std::vector<Vec2> from(n), way(n);
  for (std::size_t k = 0; k < n; ++k) {
    from[k] = own[k].position;
    const SetPlayMove* m = play.MoveFor(strategy, static_cast<int>(k));
    way[k] = m && m->then != Then::kZone
                 ? MovePoint(field, side, *m, ball, inset, mirrored) - from[k]
                 : Vec2{};
  }
  double least = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      // Apart by d + f w at the fraction f of their ways: least over f in [0, 1].
      const Vec2 d = from[j] - from[i];
      const Vec2 w = way[j] - way[i];
      const double ww = w.x * w.x + w.y * w.y;
      const double f = ww > 0.0 ? std::clamp(-(d.x * w.x + d.y * w.y) / ww, 0.0, 1.0) : 0.0;
      least = std::min(least, (d + w * f).Norm());
    }
  }
  return least;
}

bool MirrorSetPlay(const FieldGeometry& field, Side side, const SetPlay& play,
                   const Strategy& strategy, const std::vector<Pose>& own, Vec2 ball,
                   double inset) {
  return SetPlayClearance(field, side, play, strategy, own, ball, inset, true) >
         SetPlayClearance(field, side, play, strategy, own, ball, inset, false);
}

namespace {

using detail::Index;
using detail::Json;
using detail::Reader;

template <typename T, typename F>
T Named(const Reader& r, const Json& j, const std::string& p, F from_name, const char* allowed) {
  const std::string name = r.String(j, p);
  const auto v = from_name(name);
  if (!v) r.Fail(p, "'" + name + "' is not one of " + allowed);
  return *v;
}

}  // namespace

SetPlayBook ParseSetPlays(const std::string& text, const std::string& path) {
  const Reader r{path};
  const Json j = r.Parse(text);
  r.OnlyKeys(j, "", {"format", "plays"});
  if (r.String(r.Member(j, "", "format"), "/format") != "soty-set-plays-1") {
    r.Fail("/format", "must be \"soty-set-plays-1\"");
  }
  const Json& plays = r.Array(r.Member(j, "", "plays"), "/plays", 1);
  SetPlayBook book;
  std::set<std::pair<int, int>> seen;
  for (std::size_t i = 0; i < plays.size(); ++i) {
    const std::string p = Index("/plays", i);
    r.OnlyKeys(plays[i], p, {"restart", "taker", "seconds", "moves", "why"});
    SetPlay play;
    play.restart = Named<RestartKind>(r, r.Member(plays[i], p, "restart"), p + "/restart",
                                  RestartFromName,
                                  "kick-off, penalty, free-kick, free-ball, goal-kick");
    play.taker = Named<Taker>(r, r.Member(plays[i], p, "taker"), p + "/taker", TakerFromName,
                              "us, them, any");
    if (!seen.insert({static_cast<int>(play.restart), static_cast<int>(play.taker)}).second) {
      r.Fail(p, "a second play for " + std::string(RestartName(play.restart)) + " taken by " +
                    std::string(TakerName(play.taker)));
    }
    play.seconds = r.Number(r.Member(plays[i], p, "seconds"), p + "/seconds");
    if (!(play.seconds > 0.0) || play.seconds > 60.0) {
      r.Fail(p + "/seconds", "must lie in (0, 60] seconds");
    }
    if (const Json* why = r.Optional(plays[i], p, "why")) play.why = r.String(*why, p + "/why");
    const std::string mp = p + "/moves";
    const Json& moves = r.Array(r.Member(plays[i], p, "moves"), mp, 1);
    int chasers = 0;
    std::set<std::pair<int, int>> robots;
    for (std::size_t k = 0; k < moves.size(); ++k) {
      const std::string kp = Index(mp, k);
      r.OnlyKeys(moves[k], kp, {"role", "index", "anchor", "at", "then"});
      SetPlayMove move;
      move.role = Named<Role>(r, r.Member(moves[k], kp, "role"), kp + "/role", RoleFromName,
                              "goal-keeper, defender, striker");
      if (const Json* idx = r.Optional(moves[k], kp, "index")) {
        move.index = r.Integer(*idx, kp + "/index");
        if (move.index < 0 || move.index > 10) r.Fail(kp + "/index", "must lie in [0, 10]");
      }
      if (!robots.insert({static_cast<int>(move.role), move.index}).second) {
        r.Fail(kp, "a second move for the same robot (role and index)");
      }
      move.anchor = Named<Anchor>(r, r.Member(moves[k], kp, "anchor"), kp + "/anchor",
                                  AnchorFromName, "field, ball, own-goal");
      const Json& at = r.Array(r.Member(moves[k], kp, "at"), kp + "/at", 2);
      if (at.size() != 2) r.Fail(kp + "/at", "must be [u, v]");
      move.at = {r.Number(at[0], kp + "/at/0"), r.Number(at[1], kp + "/at/1")};
      if (std::abs(move.at.x) > 1.0 || std::abs(move.at.y) > 1.0) {
        r.Fail(kp + "/at", "fractions of the field must lie in [-1, 1]");
      }
      move.then = Named<Then>(r, r.Member(moves[k], kp, "then"), kp + "/then", ThenFromName,
                              "hold, zone, shoot, intercept_ball, position_to_shoot, "
                              "sweep_ball, block");
      chasers += ThenChasesBall(move.then);
      play.moves.push_back(move);
    }
    if (chasers > 1) r.Fail(mp, "more than one robot goes for the ball");
    book.plays.push_back(std::move(play));
  }
  return book;
}

SetPlayBook ReadSetPlays(const std::string& path) {
  return ParseSetPlays(detail::ReadText(path), path);
}

const SetPlayBook& BuiltinSetPlays() {
  static const SetPlayBook book =
      ParseSetPlays(std::string(detail::kSetPlaysJson), std::string(kBuiltinSetPlaysPath));
  return book;
}

}  // namespace soty::team

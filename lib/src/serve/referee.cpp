// ServeReferee (soty's rules behind VSSReferee's commands) and ServeRecorder (a series' logs).
#include "soty/serve/referee.hpp"

#include <cmath>
#include <filesystem>

#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/game/match.hpp"
#include "soty/game/world_rules.hpp"
#include "soty/net/firasim.hpp"

namespace soty::serve {

namespace {
// Seconds of game time between repeats of GAME_ON during play.
constexpr double kRepeatSeconds = 1.0;
}  // namespace

bool ServeRefereeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string sub;
  if (!rules.IsValid(&sub)) return fail(sub);
  if (enabled && commands_to.empty()) return fail("`referee_to`: at least one destination");
  if (!(placement_time >= 0 && placement_time <= 60 && goal_placement_time >= 0 &&
        goal_placement_time <= 60))
    return fail("`placement_time` must be in [0, 60] s of game time");
  if (!(stop_time >= 0 && stop_time <= 60)) return fail("`stop_time` must be in [0, 60] s");
  if (games < 1 || games > 100000) return fail("`games` must be in [1, 100000]");
  if (!enabled && (games > 1 || !record_dir.empty()))
    return fail("`games` and `record` need the built-in referee (`referee`)");
  return true;
}

ServeReferee::ServeReferee(const ServeRefereeOptions& options, const sim::WorldDef& world_def)
    : o_(options), world_def_(world_def) {
  std::string why;
  if (!o_.IsValid(&why)) throw UsageError(why);
  game_ = -1;
  NextGame();
}

ServeReferee::~ServeReferee() = default;

std::uint64_t ServeReferee::game_seed() const {
  return o_.seed + static_cast<std::uint64_t>(game_);
}

std::array<Side, 2> ServeReferee::sides() const {
  return {o_.blue_defends, Opposite(o_.blue_defends)};
}

void ServeReferee::NextGame() {
  ++game_;
  rules::RefereeDef def = o_.rules;
  def.seed = game_seed();
  Rng rng(def.seed ^ 0x6b69636b6f6666ULL);  // the kick-off draw, apart from the jitter's stream
  def.first_kickoff_team = static_cast<int>(UniformIndex(rng, 2));
  rules_ = std::make_unique<rules::Referee>(def, game::PitchOf(world_def_), sides());
  frames_ = 0;
  events_seen_ = 0;
  phase_ = Phase::kRules;
  after_goal_ = false;
  asked_ = {};
  last_sent_ = 0;
}

bool ServeReferee::game_over() const {
  return rules_->finished();
}

std::array<int, 2> ServeReferee::score() const {
  return rules_->score();
}

const std::vector<Event>& ServeReferee::events() const {
  return rules_->events();
}

net::RefereeCommand ServeReferee::Command(net::Foul foul, net::TeamColor team,
                                          int quadrant) const {
  net::RefereeCommand c;
  c.foul = foul;
  c.team = team;
  c.quadrant = quadrant;
  c.timestamp = static_cast<double>(frames_) * world_def_.frame_period;  // the game's seconds
  c.half = 0;  // soty plays no halves
  return c;
}

void ServeReferee::OnPlacement(std::span<const std::uint8_t> bytes) {
  const std::optional<net::Placement> p = net::DecodePlacement(bytes);
  if (!p || p->team == net::TeamColor::kNone) {
    ++counters_.placements_malformed;
    return;
  }
  if (phase_ != Phase::kPlacement) {
    ++counters_.placements_late;
    return;
  }
  ++counters_.placements;
  asked_[p->team == net::TeamColor::kYellow ? 1 : 0] = *p;  // the team's last answer counts
}

// Moves the robots a team's placement names; the ball stays on soty's spot.
void ServeReferee::Apply(sim::World& world) {
  const FieldGeometry& f = world_def_.field;
  const double half = 0.5 * world_def_.robot_size;
  for (int t = 0; t < 2; ++t) {
    if (!asked_[t]) continue;
    for (const net::PlacedRobot& r : asked_[t]->robots) {
      int k = -1;
      for (int i = 0; i < world.num_robots(); ++i)
        if (world.robot_spec(i).team == t && world.robot_spec(i).id == static_cast<int>(r.id))
          k = i;
      // Half a robot inside the walls: of the playing area, or of a goal box (where soty's own
      // placement puts a goal-keeper taking a goal kick, rules::PlaceRestart).
      const bool in_field =
          std::abs(r.x) <= f.HalfLength() - half && std::abs(r.y) <= 0.5 * f.width - half;
      const bool in_goal = std::abs(r.x) <= f.HalfLength() + f.goal_depth - half &&
                           std::abs(r.y) <= 0.5 * f.goal_width - half;
      const bool inside = std::isfinite(r.x) && std::isfinite(r.y) &&
                          std::isfinite(r.orientation) && (in_field || in_goal);
      if (k < 0 || !inside) {
        ++counters_.robots_refused;
        continue;
      }
      world.PlaceRobot(k, {{r.x, r.y}, WrapAngle(net::RadiansFromDegrees(r.orientation))});
      ++counters_.robots_placed;
    }
  }
  asked_ = {};
}

void ServeReferee::Update(sim::World& world, std::vector<net::RefereeCommand>* out) {
  if (rules_->finished()) return;
  auto send = [&](const net::RefereeCommand& c) {
    out->push_back(c);
    ++counters_.commands;
    last_sent_ = frames_;
  };
  if (phase_ == Phase::kPlacement && frames_ >= phase_end_) {
    Apply(world);
    send(Command(net::Foul::kStop, net::TeamColor::kNone, 0));
    phase_ = Phase::kStop;
    phase_end_ = frames_ + std::llround(o_.stop_time / world_def_.frame_period);
  }
  if (phase_ == Phase::kStop && frames_ >= phase_end_) {
    send(Command(net::Foul::kGameOn, net::TeamColor::kNone, 0));
    phase_ = Phase::kRules;  // soty's rules release the hold in this frame
  }
  if (phase_ == Phase::kRules) {
    // The rules' own pause after a placement is shorter than the window and the stop: by
    // now it is over, and this Update releases the hold (or calls the next foul).
    game::WorldHands hands(world);
    rules_->Update(game::ReadPitch(world, &pitch_), hands);
    const std::vector<Event>& events = rules_->events();
    for (; events_seen_ < events.size(); ++events_seen_) {
      const Event& e = events[events_seen_];
      if (e.kind == EventKind::kGoal) {
        after_goal_ = true;
      } else if (IsPlacement(e.kind)) {
        const Vec2 b = world.ball();  // soty's spot, already placed
        const net::TeamColor kicker = e.team == 1 ? net::TeamColor::kYellow : net::TeamColor::kBlue;
        switch (e.kind) {
          case EventKind::kKickoff: send(Command(net::Foul::kKickoff, kicker, 0)); break;
          case EventKind::kPenaltyKick: send(Command(net::Foul::kPenaltyKick, kicker, 0)); break;
          case EventKind::kFreeKick: send(Command(net::Foul::kFreeKick, kicker, 0)); break;
          case EventKind::kGoalKick: send(Command(net::Foul::kGoalKick, kicker, 0)); break;
          default:
            send(Command(net::Foul::kFreeBall, net::TeamColor::kNone, net::QuadrantOf(b.x, b.y)));
        }
        phase_ = Phase::kPlacement;
        phase_end_ = frames_ + std::llround((after_goal_ ? o_.goal_placement_time
                                                         : o_.placement_time) /
                                            world_def_.frame_period);
        after_goal_ = false;
        asked_ = {};
      } else if (e.kind == EventKind::kEnd) {
        send(Command(net::Foul::kHalt, net::TeamColor::kNone, 0));
      }
    }
    // GAME_ON again now and then, for a client that started late or lost the datagram (it
    // would wait for it forever); a foul is sent once (a client answers each with a placement).
    if (phase_ == Phase::kRules && rules_->state() == PlayState::kPlay && !rules_->finished() &&
        counters_.commands > 0 &&
        frames_ - last_sent_ >= std::llround(kRepeatSeconds / world_def_.frame_period))
      send(Command(net::Foul::kGameOn, net::TeamColor::kNone, 0));
  }
  ++frames_;
}

// ---------------------------------------------------------------------------------------------

ServeRecorder::ServeRecorder(const ServeRefereeOptions& options, const FieldGeometry& field,
                             double frame_period, const std::vector<sim::RobotSpec>& robots)
    : o_(options) {
  header_.field = field;
  header_.frame_period = frame_period;
  header_.source = "sim";
  header_.team_names = {"blue", "yellow"};
  header_.team_sides = {o_.blue_defends, Opposite(o_.blue_defends)};
  header_.has_wheels = true;
  for (const sim::RobotSpec& r : robots) {
    header_.robot_team.push_back(r.team);
    header_.robot_id.push_back(r.id);
  }
}

ServeRecorder::~ServeRecorder() = default;

void ServeRecorder::CheckPaths() const {
  namespace fs = std::filesystem;
  if (o_.record_dir.empty()) return;
  std::error_code ec;
  if (fs::exists(o_.record_dir, ec) && !fs::is_directory(o_.record_dir, ec))
    throw UsageError("`record` " + o_.record_dir + " exists and is not a folder");
  if (!o_.overwrite)
    for (int g = 0; g < o_.games; ++g) {
      const std::string p = game::RecordPath(o_.record_dir, g, o_.games);
      if (fs::exists(p, ec)) throw UsageError(p + " exists; pass `overwrite` to replace it");
    }
  fs::create_directories(o_.record_dir, ec);
  if (ec) throw DataError(o_.record_dir, "", "cannot create the folder: " + ec.message());
}

void ServeRecorder::Open(int game, std::uint64_t seed, const std::string& notes) {
  if (o_.record_dir.empty()) return;
  path_ = game::RecordPath(o_.record_dir, game, o_.games);
  io::GameLogHeader h = header_;
  h.seed = seed;
  h.notes = notes;
  io::GameLogWriterOptions wo;
  wo.overwrite = o_.overwrite;
  writer_ = std::make_unique<io::GameLogWriter>(path_, h, wo);
}

void ServeRecorder::Append(double time, const sim::Snapshot& s,
                           const std::vector<std::array<double, 2>>& wheels) {
  if (!writer_) return;
  io::FrameRecord f;
  f.time = time;
  f.ball = s.ball;
  f.robots = s.robots;
  f.action.assign(s.robots.size(), -1);  // outside clients: their actions are not known
  f.wheels = wheels;
  writer_->Append(f);
}

std::string ServeRecorder::Close(const std::vector<Event>& events) {
  if (!writer_) return "";
  for (const Event& e : events)
    if (e.frame < writer_->frames_written()) writer_->AddEvent(e);
  writer_->Close();
  writer_.reset();
  return path_;
}

}  // namespace soty::serve

#include "soty/game/branch.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <optional>
#include <regex>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/core/parallel.hpp"
#include "soty/io/files.hpp"
#include "soty/rules/outputs.hpp"
#include "soty/team/controller.hpp"

namespace soty::game {

std::array<int, 2> WindowGoals(const std::vector<io::Event>& events, std::int64_t from,
                               std::int64_t to) {
  std::array<int, 2> goals{};
  for (const io::Event& e : events)
    if (e.kind == EventKind::kGoal && e.frame > from && e.frame <= to &&
        (e.team == 0 || e.team == 1))
      ++goals[static_cast<std::size_t>(e.team)];
  return goals;
}

namespace {

// The frame the world has stepped to, shared by the game's on_frame and R's policy.
struct Clock {
  std::int64_t frame = 0;
};

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

namespace {

// R's team in a branch: each robot the agent the baseline team gives it
// (pipeline::Intervention::MakeAgent, as team::IndependentController steps them), robot
// `spec.robot` sent the spec's command over the forced stretch.
class BranchTeam final : public team::TeamController {
 public:
  BranchTeam(std::vector<agent::Agent> agents, std::shared_ptr<const Clock> clock, BranchSpec spec)
      : agents_(std::move(agents)), clock_(std::move(clock)), spec_(std::move(spec)) {}
  std::vector<agent::Decision> Step(const team::TeamObservation& o) override {
    if (o.own.size() != agents_.size())
      throw UsageError("game::Branch: the observation holds " + std::to_string(o.own.size()) +
                       " own robots, the team " + std::to_string(agents_.size()));
    std::vector<agent::Decision> out;
    out.reserve(agents_.size());
    for (std::size_t k = 0; k < agents_.size(); ++k)
      out.push_back(agents_[k].Step(team::RobotObservation(o, k)));
    const std::int64_t f = clock_->frame;
    if (spec_.command && f >= spec_.from && f < spec_.from + spec_.hold_frames &&
        o.state == PlayState::kPlay) {
      const auto k = static_cast<std::size_t>(spec_.robot);
      const link::RobotCommand cmd =
          spec_.command(agents_[k].config(), team::RobotObservation(o, k));
      out[k].command = cmd;
      agents_[k].CommandSent(cmd);
    }
    return out;
  }
  void Reset() override {
    for (agent::Agent& a : agents_) a.Reset();
  }

 private:
  std::vector<agent::Agent> agents_;
  std::shared_ptr<const Clock> clock_;
  BranchSpec spec_;
};

// R's intervention outside the forced stretch: its rule, or none (both outputs 0, which
// plays as the ASM without intervention); `forced`'s outputs over it.
agent::InterventionPolicy ForcedPolicy(std::shared_ptr<const Clock> clock,
                                       agent::InterventionPolicy base, const BranchSpec& spec) {
  const ClassOutputs forced = rules::EncodeTarget(spec.forced);
  return [clock, base, forced, from = spec.from, hold = spec.hold_frames](
             const Scene& s, const SituationVector& v) {
    if (clock->frame >= from && clock->frame < from + hold) return forced;
    if (base) return base(s, v);
    return ClassOutputs(2);
  };
}

}  // namespace

BranchResult Branch(const GameConfig& config, const BranchSpec& spec) {
  if (config.team_size != 1 && config.controllers)
    throw UsageError(
        "game::Branch plays three a side with the baseline teams only (GameConfig::controllers "
        "empty)");
  if (spec.from < 0 || spec.hold_frames < 0 || spec.to < spec.from)
    throw UsageError("game::Branch: need 0 <= from <= to and hold_frames >= 0");
  if (spec.robot < 0 || spec.robot >= config.team_size)
    throw UsageError("game::Branch: robot " + std::to_string(spec.robot) + " is not one of R's " +
                     std::to_string(config.team_size));
  if (spec.command && spec.forced != LabelClass::kNone)
    throw UsageError("game::Branch: a forced command or a forced class, not both");
  if (config.model && (spec.hold_frames > 0 || spec.command || config.team_size != 1))
    throw UsageError(
        "game::Branch forces R through an intervention policy; a game with a model cannot be "
        "branched (give the model's rule as GameConfig::policy)");
  GameConfig c = config;
  c.record_path.clear();
  c.writer = nullptr;
  c.keep_log = spec.keep_log;
  const double fp = c.world.frame_period;
  c.referee.duration = std::min(c.referee.duration, static_cast<double>(spec.to + 2) * fp);
  auto clock = std::make_shared<Clock>();
  const bool own_team = spec.command || config.team_size != 1;
  if (own_team) {
    // R's team through BranchTeam, O's as the game plays it (the baseline team).
    c.controllers = [clock, spec](int t,
                                  const GameConfig& g) -> std::unique_ptr<team::TeamController> {
      const auto ti = static_cast<std::size_t>(t);
      const pipeline::Intervention own{g.model, g.policy};
      if (t != 0) return pipeline::IndependentTeam(g.teams[ti].agent, t, g.team_size, own);
      std::vector<agent::Agent> agents;
      for (int k = 0; k < g.team_size; ++k) {
        const bool forced = k == spec.robot && spec.hold_frames > 0 && !spec.command;
        const pipeline::Intervention i =
            forced ? pipeline::Intervention{std::nullopt, ForcedPolicy(clock, g.policy, spec)}
                   : own;
        agents.push_back(i.MakeAgent(g.teams[ti].agent, t));
      }
      return std::make_unique<BranchTeam>(std::move(agents), clock, spec);
    };
    c.controller_name = "branch";
  } else if (spec.hold_frames > 0) {
    c.policy = ForcedPolicy(clock, config.policy, spec);
    if (c.policy_name.empty()) c.policy_name = "branch";
  }
  const double sign = c.teams[0].agent.side == Side::kNegX ? 1.0 : -1.0;
  BranchResult out;
  const std::int64_t to = spec.to;
  std::function<void(const sim::World&)> watch = config.on_frame;
  c.on_frame = [clock, &out, to, sign, watch](const sim::World& w) {
    clock->frame = w.frame();
    if (w.frame() == to) out.progress = sign * w.ball().x;
    if (watch) watch(w);
  };
  GameResult r = RunGame(c);
  out.events = std::move(r.events);
  out.log = std::move(r.log);
  return out;
}

namespace {

// The number after `key` in `notes` ("noise 0.002 m" -> 0.002), as Num wrote it (%.17g, so
// it reads back to the same double); nullopt when the key is not there.
std::optional<double> NoteNumber(const std::string& notes, const std::string& key) {
  const std::size_t at = notes.find(key);
  if (at == std::string::npos) return std::nullopt;
  const char* begin = notes.c_str() + at + key.size();
  char* end = nullptr;
  const double v = std::strtod(begin, &end);
  if (end == begin) return std::nullopt;
  return v;
}

// The lengths soty-record sim --minutes M could have given a log of `frames` frames: M * 60
// for M with up to six decimals near frames * period (RunGame plays ceil(duration / period)
// frames, give or take one).
std::vector<double> CandidateDurations(std::int64_t frames, double period) {
  std::vector<double> out;
  for (std::int64_t n = frames - 1; n <= frames + 1; ++n) {
    if (n < 1) continue;
    const double seconds = static_cast<double>(n) * period;
    out.push_back(seconds);
    for (double scale : {1.0, 10.0, 100.0, 1e3, 1e4, 1e5, 1e6}) {
      const double minutes = std::round(seconds / 60.0 * scale) / scale;
      if (minutes > 0) out.push_back(minutes * 60.0);
      const double secs = std::round(seconds * scale) / scale;
      if (secs > 0) out.push_back(secs);
    }
  }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace

GameConfig RebuildRecordedGame(const io::GameLogHeader& header, std::int64_t num_frames,
                               const std::string& path) {
  if (header.source != "sim")
    throw DataError(path, "/@source",
                    "a log from " +
                        std::string(header.source == "udp"     ? "the network (source udp)"
                                    : header.source == "video" ? "a camera (source video)"
                                                               : "source " + header.source) +
                        " cannot be rebuilt: only a simulated game can be replayed and branched");
  const std::string& notes = header.notes;
  static const std::regex kTraining("training game ([0-9]+) of seed ([0-9]+)");
  std::smatch m;
  if (!std::regex_search(notes, m, kTraining))
    throw DataError(path, "/@notes",
                    "not a soty-record sim training game (the notes do not say \"training game "
                    "I of seed S\"), so this build cannot rebuild it");
  const int index = std::stoi(m[1].str());
  const std::uint64_t seed = std::stoull(m[2].str());
  const std::optional<FieldGeometry> field = FieldGeometry::FromName(header.field.name);
  if (!field || !(*field == header.field))
    throw DataError(path, "/@field_name",
                    "the field '" + header.field.name +
                        "' is not a preset of this build, so the game cannot be rebuilt");
  if (header.num_robots() != 2)
    throw DataError(path, "/robot_team",
                    "a game of " + std::to_string(header.num_robots()) +
                        " robots: outcomes branch one-on-one games only");
  Conditions base;
  if (const auto v = NoteNumber(notes, "camera period ")) base.sensing.camera_period = *v;
  if (const auto v = NoteNumber(notes, "vision latency ")) base.sensing.vision_latency = *v;
  if (const auto v = NoteNumber(notes, "frame drop ")) base.sensing.frame_drop = *v;
  base.predict = notes.find("agents predict forward") != std::string::npos;
  const std::optional<double> link = NoteNumber(notes, "link delay ");
  double position_noise = 0.0, heading_noise = 0.0;
  static const std::regex kNoise("noise ([-+.eE0-9]+) m, ([-+.eE0-9]+) rad");
  if (std::smatch n; std::regex_search(notes, n, kNoise)) {
    position_noise = std::strtod(n[1].str().c_str(), nullptr);
    heading_noise = std::strtod(n[2].str().c_str(), nullptr);
  }

  std::vector<Conditions> conditions;
  for (const char* preset : {"", "paper1997"}) {
    Conditions c = base;
    c.preset = preset;
    if (c.preset == "paper1997") c.sensing = sim::SensingDef{};  // the preset sets it
    conditions.push_back(c);
    if (link && c.preset.empty()) {
      c.rf_latency = *link;
      conditions.push_back(c);
    }
  }
  for (double duration : CandidateDurations(num_frames, header.frame_period)) {
    for (const Conditions& cond : conditions) {
      std::string why;
      if (!cond.IsValid(&why)) continue;
      GameConfig c = TrainingGame(*field, seed, index, duration);
      c.world.position_noise = position_noise;
      c.world.heading_noise = heading_noise;
      cond.Apply(&c);
      if (!c.IsValid(&why)) continue;
      if (MakeLogHeader(c).uuid == header.uuid) return c;
    }
  }
  throw DataError(path, "/@uuid",
                  "training game " + std::to_string(index) + " of seed " + std::to_string(seed) +
                      " rebuilt from the header and notes has another UUID than the log's " +
                      header.uuid +
                      ": this build cannot replay the game exactly (recorded by another "
                      "version, or with settings the notes do not name)");
}

bool OutcomeOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(window > 0 && window <= 600))
    return fail("`window` must be in (0, 600] s, not " + Num(window));
  if (placebo_frames < 1 || placebo_frames > 600)
    return fail("`placebo_frames` must be in 1..600, not " + std::to_string(placebo_frames));
  if (threads < 1 || threads > 256)
    return fail("`threads` must be in 1..256, not " + std::to_string(threads));
  return true;
}

OutcomeReport LabelOutcomes(const std::string& log_path, const std::string& labels_path,
                            const OutcomeOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  const io::GameLogHeader header = io::ReadGameLogHeader(log_path);
  // The header first: a camera or network log is refused before its frames are read.
  if (header.source != "sim") RebuildRecordedGame(header, 0, log_path);
  const io::GameLog log = io::ReadGameLog(log_path);
  const io::LabelSet labels = io::ReadLabels(labels_path, log.header.uuid);
  // The forced branches play the labelled class through the paper's two outputs.
  if (!labels.classes.IsPaper())
    throw DataError(labels_path, "/@classes",
                    "its classes are " + labels.classes.Joined() +
                        "; the outcomes replay forces the paper's sweep_ball and block only");
  const GameConfig config = RebuildRecordedGame(log.header, log.num_frames(), log_path);

  // The replay must be the log, frame for frame, or no branch of it means anything.
  BranchSpec replay;
  replay.to = log.num_frames() + 1;
  replay.keep_log = true;
  const BranchResult own = Branch(config, replay);
  if (!own.log || ContentHash(*own.log) != ContentHash(log))
    throw DataError(log_path, "/time",
                    "the replay of the rebuilt game differs from the log's frames (content hash): "
                    "this build does not replay the game exactly");

  OutcomeReport report;
  report.log_path = log_path;
  report.window = options.window;
  const double fp = log.header.frame_period;
  const auto window = static_cast<std::int64_t>(std::lround(options.window / fp));
  const std::int64_t last = log.num_frames() - 1;
  const std::size_t n = labels.intervals.size();
  report.rows.resize(n);
  ParallelFor(static_cast<int>(n), options.threads, [&](int i) {
    LabelOutcome& row = report.rows[static_cast<std::size_t>(i)];
    row.interval = labels.intervals[static_cast<std::size_t>(i)];
    const std::int64_t start = row.interval.start_frame;
    row.window_end = std::min(last, start + window);
    row.own = WindowGoals(own.events, start, row.window_end);
    BranchSpec labelled;
    labelled.from = start;
    labelled.hold_frames = std::min(row.interval.end_frame, row.window_end) - start + 1;
    labelled.forced = row.interval.cls;
    labelled.to = row.window_end;
    row.labelled = WindowGoals(Branch(config, labelled).events, start, row.window_end);
    BranchSpec placebo = labelled;
    placebo.hold_frames = options.placebo_frames;
    placebo.forced = LabelClass::kSweepBall;
    row.placebo = WindowGoals(Branch(config, placebo).events, start, row.window_end);
  });
  for (const LabelOutcome& row : report.rows) {
    report.better += row.difference() > 0;
    report.worse += row.difference() < 0;
    report.placebo_changed += row.placebo_difference() != 0;
  }
  return report;
}

std::string OutcomeCsv(const OutcomeReport& report) {
  std::string csv =
      "start_frame,end_frame,class,annotator,window_end,own_for,own_against,labelled_for,"
      "labelled_against,difference,placebo_for,placebo_against,placebo_difference\n";
  for (const LabelOutcome& r : report.rows) {
    std::string annotator = r.interval.annotator;
    if (annotator.find_first_of(",\"\n") != std::string::npos) {
      std::string quoted = "\"";
      for (char ch : annotator) quoted += ch == '"' ? std::string("\"\"") : std::string(1, ch);
      annotator = quoted + "\"";
    }
    csv += std::to_string(r.interval.start_frame) + ',' + std::to_string(r.interval.end_frame) +
           ',' + std::string(LabelClassName(r.interval.cls)) + ',' + annotator + ',' +
           std::to_string(r.window_end) + ',' + std::to_string(r.own[0]) + ',' +
           std::to_string(r.own[1]) + ',' + std::to_string(r.labelled[0]) + ',' +
           std::to_string(r.labelled[1]) + ',' + std::to_string(r.difference()) + ',' +
           std::to_string(r.placebo[0]) + ',' + std::to_string(r.placebo[1]) + ',' +
           std::to_string(r.placebo_difference()) + '\n';
  }
  return csv;
}

std::string OutcomeSummary(const OutcomeReport& r) {
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "%s: %zu labels; within %g s the labelled intervention changed R - O at %d "
                "(%d for R, %d against); the placebo changed it at %d",
                r.log_path.c_str(), r.rows.size(), r.window, r.better + r.worse, r.better, r.worse,
                r.placebo_changed);
  return buf;
}

}  // namespace soty::game

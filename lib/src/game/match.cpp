#include "soty/game/match.hpp"

#include "soty/team/stalls.hpp"

#include <bit>
#include <chrono>
#include <filesystem>
#include <cmath>
#include <cstdio>
#include <memory>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/log.hpp"
#include "soty/core/random.hpp"
#include "soty/game/world_rules.hpp"
#include "soty/io/files.hpp"
#include "soty/link/command.hpp"
#include "soty/link/odometry.hpp"
#include "soty/rules/readiness.hpp"
#include "soty/sim/sensing.hpp"
#include "soty/team/independent.hpp"
#include "soty/team/stalls.hpp"

namespace soty::game {

namespace {

// The goal each team defends: its agent's side.
std::array<Side, 2> Sides(const GameConfig& c) {
  return {c.teams[0].agent.side, c.teams[1].agent.side};
}

// The world and referee settings RunGame uses: their seeds derive from the game's.
sim::WorldDef EffectiveWorld(const GameConfig& c) {
  sim::WorldDef w = c.world;
  w.seed = Mix64(c.seed ^ 0x6e6f697365212121ULL);
  return w;
}

rules::RefereeDef EffectiveReferee(const GameConfig& c) {
  rules::RefereeDef r = c.referee;
  r.seed = Mix64(c.seed ^ 0x7265666572656521ULL);  // independent of the noise stream
  return r;
}

// Seconds a command takes to act: the link's delay in whole frames, as the world applies it.
double LinkLatency(const sim::WorldDef& w) { return w.CommandDelayFrames() * w.frame_period; }

int NumTeams(const GameConfig& c) { return c.solo ? 1 : 2; }

// Shortest round-trip text of a double ("%.17g"), the same on every platform.
std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace

void TeamConfig::SetTopSpeed(double metres_per_second) {
  robot.max_wheel_speed = metres_per_second;
  agent.max_speed = metres_per_second;
}

void TeamConfig::Hash(Hasher& h) const { opt::HashAll(*this, h); }

void GameConfig::SetField(const FieldGeometry& f) {
  world.ApplyPreset(f);
  for (TeamConfig& t : teams) {
    t.robot.ApplyPreset(f);
    t.agent.field = f;
    t.agent.robot_size = world.robot_size;
    t.agent.ball_radius = world.ball_radius;
  }
}

void GameConfig::SetPrediction(bool on) {
  for (TeamConfig& t : teams) {
    t.agent.predict = on;
    t.agent.link_latency = on ? LinkLatency(world) : 0.0;
  }
}

void GameConfig::SetTeamSize(int k) {
  team_size = k;
  referee.fouls = rules::FoulsCalled(k);
}

void GameConfig::SwapSides() { std::swap(teams[0].agent.side, teams[1].agent.side); }

void GameConfig::Hash(Hasher& h) const { opt::HashAll(*this, h); }

bool GameConfig::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  std::string sub;
  if (!world.IsValid(&sub)) return fail("world: " + sub);
  if (world.seed != 0 || referee.seed != 0)
    return fail("world.seed and referee.seed must stay 0: they derive from the game's seed");
  if (first_body_team != 0 && first_body_team != 1) return fail("first_body_team must be 0 or 1");
  if (!(referee.duration > 0 && referee.duration <= 86400))
    return fail("referee.duration must be in (0, 86400] s");
  if (team_size < 1 || team_size > 3)
    return fail("team_size must be 1 (one on one) to 3, not " + std::to_string(team_size));
  if (solo && team_size != 1) return fail("solo play has one robot (team_size 1)");
  if (controllers && controller_name.empty())
    return fail("controllers need a controller_name (the log header and UUID name them)");
  if (!solo && teams[0].agent.side == teams[1].agent.side)
    return fail("both teams defend the same goal (their agents' sides)");
  for (int t = 0; t < NumTeams(*this); ++t) {
    const TeamConfig& tc = teams[static_cast<std::size_t>(t)];
    const std::string team = "team " + std::to_string(t) + ": ";
    if (tc.name.empty()) return fail(team + "name is empty");
    if (!tc.robot.IsValid(&sub)) return fail(team + "robot: " + sub);
    if (!(tc.robot.max_wheel_speed <= 5)) return fail(team + "robot.max_wheel_speed must be in (0, 5] m/s");
    if (!(tc.robot.max_wheel_acceleration <= 100))
      return fail(team + "robot.max_wheel_acceleration must be in (0, 100] m/s^2");
    if (!tc.agent.IsValid(&sub)) return fail(team + "agent: " + sub);
    if (!(tc.agent.field == world.field))
      return fail(team + "agent.field (" + tc.agent.field.name + ") is not world.field (" +
                  world.field.name + "): use GameConfig::SetField");
    if (tc.agent.max_speed != tc.robot.max_wheel_speed)
      return fail(team + "agent.max_speed " + Num(tc.agent.max_speed) +
                  " m/s is not robot.max_wheel_speed " + Num(tc.robot.max_wheel_speed) +
                  " m/s: use TeamConfig::SetTopSpeed");
    if (tc.agent.robot_size != world.robot_size || tc.agent.ball_radius != world.ball_radius)
      return fail(team + "agent.robot_size and agent.ball_radius must be world's");
    if (tc.agent.predict && tc.agent.link_latency != LinkLatency(world))
      return fail(team + "agent.link_latency " + Num(tc.agent.link_latency) +
                  " s is not the world's link delay " + Num(LinkLatency(world)) +
                  " s: use GameConfig::SetPrediction");
  }
  if (!EffectiveReferee(*this).IsValid(&sub)) return fail(sub);
  if (!record_path.empty() && writer) return fail("give record_path or writer, not both");
  if (model && model->net.num_inputs() != kNumSituationVariables)
    return fail("model: the intervention model must take the 10 situation variables");
  return true;
}

bool Conditions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!preset.empty() && preset != "paper1997")
    return fail("`preset` must be paper1997 (got '" + preset + "')");
  if (!sensing.IsValid(why)) return false;
  if (rf_latency && !(std::isfinite(*rf_latency) && *rf_latency >= 0 && *rf_latency <= 1))
    return fail("`rf_latency` must be in [0, 1] s (got " + Num(*rf_latency) + ")");
  if (!preset.empty() && (!sensing.IsIdeal() || rf_latency))
    return fail("`preset` " + preset +
                " sets the sensing: give no `camera_period`, `vision_latency`, `frame_drop` or "
                "`rf_latency` with it");
  return true;
}

void Conditions::Apply(GameConfig* c) const {
  std::string why;
  if (!IsValid(&why)) throw UsageError(why);
  if (preset == "paper1997") ApplyPaperPreset(c);
  if (!sensing.IsIdeal()) c->world.sensing = sensing;
  if (rf_latency) c->world.command_delay = *rf_latency;
  c->SetPrediction(predict);
}

sim::RobotDef PaperRobot(double top_speed) {
  sim::RobotDef r = sim::RobotDef::Preset(FieldGeometry::Mirosot96());
  r.max_wheel_speed = top_speed;
  r.max_wheel_acceleration = kPaperWheelPower / top_speed;
  r.max_wheel_deceleration = r.max_wheel_acceleration;
  return r;
}

void ApplyPaperPreset(GameConfig* c) {
  if (!(c->world.field == FieldGeometry::Mirosot96())) c->SetField(FieldGeometry::Mirosot96());
  c->world.sensing.camera_period = 0.15;
  c->world.sensing.vision_latency = 0.15;
  c->world.encoder_pose = true;
  c->world.turn_efficiency = kPaperTurnEfficiency;
  c->world.encoder_mismatch = kPaperEncoderMismatch;
  for (TeamConfig& t : c->teams) t.robot = PaperRobot(t.robot.max_wheel_speed);
  c->world.sensing.control_on_frames = true;
  c->world.sensing.track_odometry = true;
  c->world.firmware.finish_moves = true;
  c->referee.restart_pause = kPaperHandRestart;
  // Shoving robots decide more of a game here (fewer goals, longer contests): a solver that
  // converges keeps the body order from deciding them (docs/simulator.md, "Body order").
  c->world.velocity_iterations = kPaperVelocityIterations;
  c->world.position_iterations = kPaperPositionIterations;
}

io::GameLogHeader MakeLogHeader(const GameConfig& c) {
  io::GameLogHeader h;
  Hasher hash;
  c.Hash(hash);
  h.uuid = NameUuid("soty-sim/config=" + std::to_string(hash.value()));
  h.field = c.world.field;
  h.frame_period = c.world.frame_period;
  h.source = "sim";
  h.seed = c.seed;
  h.team_names = {c.teams[0].name, c.teams[1].name};
  h.team_sides = Sides(c);
  h.created_at = "";
  for (int t = 0; t < NumTeams(c); ++t)
    for (int k = 0; k < c.team_size; ++k) {
      h.robot_team.push_back(t);
      h.robot_id.push_back(k);
    }
  std::string notes;
  for (int t = 0; t < NumTeams(c); ++t) {
    const TeamConfig& tc = c.teams[t];
    notes += tc.name + ": max_speed " + Num(tc.robot.max_wheel_speed) + " m/s, aggression " +
             Num(tc.agent.aggression) + (t == 0 && c.model ? ", intervention model " + c.model->uuid : "") +
             (t == 0 && !c.model && c.policy ? ", intervention rule " + c.policy_name : "") +
             "; ";
  }
  if (c.solo) notes += "solo; ";
  if (c.team_size != 1)
    notes += std::to_string(c.team_size) + " a side, controllers " +
             (c.controllers ? c.controller_name : std::string("independent")) + "; ";
  notes += "noise " + Num(c.world.position_noise) + " m, " + Num(c.world.heading_noise) + " rad";
  if (!c.world.sensing.IsIdeal())
    notes += "; camera period " + Num(c.world.sensing.camera_period) + " s, vision latency " +
             Num(c.world.sensing.vision_latency) + " s, frame drop " +
             Num(c.world.sensing.frame_drop);
  if (c.world.sensing.control_on_frames) notes += "; host decides per camera frame";
  if (c.world.firmware.finish_moves) notes += "; moves run to their end";
  if (c.world.command_delay > 0) notes += "; link delay " + Num(c.world.command_delay) + " s";
  if (c.teams[0].agent.predict) notes += "; agents predict forward";
  if (!c.notes.empty()) notes += "; " + c.notes;
  h.notes = notes;
  return h;
}

namespace {

// Where a game's frames go: a new log at config.record_path (kept alive by `own`), else
// config.writer (the caller's, or nullptr: nowhere).
io::GameLogWriter* OpenWriter(const GameConfig& config, const io::GameLogHeader& header,
                              std::unique_ptr<io::GameLogWriter>& own) {
  if (config.record_path.empty()) return config.writer;
  own = std::make_unique<io::GameLogWriter>(config.record_path, header, config.overwrite);
  return own.get();
}

}  // namespace

GameResult RunGame(const GameConfig& config) {
  std::string why;
  if (!config.IsValid(&why)) throw UsageError("game config: " + why);
  const int num_teams = NumTeams(config);
  const int kk = config.team_size;
  const sim::WorldDef wdef = EffectiveWorld(config);
  std::vector<sim::RobotSpec> specs;
  for (int t = 0; t < num_teams; ++t)
    for (int k = 0; k < kk; ++k) {
      sim::RobotSpec s;
      s.team = t;
      s.id = k;
      s.def = config.teams[static_cast<std::size_t>(t)].robot;
      specs.push_back(s);
    }
  const int n = static_cast<int>(specs.size());
  sim::World world(wdef, specs, /*reverse_body_order=*/config.first_body_team == 1);
  SimSource source(world, wdef);

  // Each team's agents as its host runs them (pipeline::ForHost), for the baseline team and
  // for the controllers a factory makes.
  GameConfig hosted = config;
  for (TeamConfig& t : hosted.teams)
    t.agent = pipeline::ForHost(t.agent, config.world.position_noise, wdef.frame_period,
                                wdef.sensing.camera_period, wdef.sensing.control_on_frames);
  const pipeline::Intervention intervention{config.model, config.policy};
  pipeline::LoopConfig lc;
  lc.referee = EffectiveReferee(config);
  lc.pitch = PitchOf(wdef);
  lc.sides = Sides(config);
  for (const sim::RobotSpec& s : specs) lc.slots.push_back({s.team, s.id});
  for (int t = 0; t < num_teams; ++t) {
    auto& c = lc.controllers[static_cast<std::size_t>(t)];
    c = config.controllers
            ? config.controllers(t, hosted)
            : pipeline::IndependentTeam(hosted.teams[static_cast<std::size_t>(t)].agent, t, kk,
                                        intervention);
    if (!c)
      throw UsageError("game config: controllers made no controller for team " +
                       std::to_string(t));
  }
  lc.control_on_frames = wdef.sensing.control_on_frames;
  // Hosts that keep their robots' dead reckoning (sim::SensingDef::track_odometry), both
  // teams alike, each with its robot's mismatch (WorldDef::encoder_mismatch, as sim::World).
  if (wdef.encoder_pose && wdef.sensing.track_odometry)
    lc.odometry =
        link::EncoderCalibration{wdef.wheel_track, wdef.turn_efficiency, wdef.encoder_mismatch};
  lc.log_observed = !wdef.sensing.IsIdeal();
  lc.count_stalls = kk > 1;

  const io::GameLogHeader header = MakeLogHeader(config);
  std::unique_ptr<io::GameLogWriter> own_writer;
  lc.writer = OpenWriter(config, header, own_writer);
  std::optional<io::GameLog> kept;
  if (config.keep_log) {
    kept.emplace();
    kept->header = header;
    lc.log = &*kept;
  }
  pipeline::FrameLoop loop(std::move(lc));
  GameResult& result = loop.result();

  loop.Run(source, [&] {
    if (config.on_frame) config.on_frame(world);
  });
  for (int k = 0; k < n; ++k)
    result.robots[static_cast<std::size_t>(k)].distance = source.distances()[static_cast<std::size_t>(k)];
  for (std::size_t t = 0; t < 2; ++t) {
    result.teams[t].distance = source.team_distances()[t];
    result.teams[t].teammate_collisions = source.teammate_collisions()[t];
  }
  if (own_writer) own_writer->Close();
  GameResult out = std::move(result);
  out.uuid = header.uuid;
  out.log = std::move(kept);
  return out;
}

std::uint64_t ContentHash(const io::GameLog& log) {
  Hasher h;
  h.I64(log.num_frames());
  h.I64(log.header.num_robots());
  for (double t : log.time) h.F64(t);
  for (const Vec2& b : log.ball) {
    h.F64(b.x);
    h.F64(b.y);
  }
  for (const Pose& p : log.robots) {
    h.F64(p.position.x);
    h.F64(p.position.y);
    h.F64(p.heading);
  }
  for (std::int8_t a : log.action) h.I64(a);
  h.I64(static_cast<std::int64_t>(log.events.size()));
  for (const io::Event& e : log.events) {
    h.I64(e.frame);
    h.I64(static_cast<std::int32_t>(e.kind));
    h.I64(e.team);
  }
  return h.value();
}

std::uint64_t TrainingGameSeed(std::uint64_t seed, int index) {
  return Mix64(seed ^ Mix64(0x736f74792d726563ULL + static_cast<std::uint64_t>(index)));
}

GameConfig TrainingGame(const FieldGeometry& field, std::uint64_t seed, int index,
                        double duration) {
  GameConfig c;
  c.SetField(field);
  c.referee.duration = duration;
  c.seed = TrainingGameSeed(seed, index);
  Rng rng(c.seed);
  const bool fast = index % 2 == 0;
  TeamConfig& o = c.teams[1];
  o.SetTopSpeed(fast ? Uniform(rng, 0.75, 0.90) : Uniform(rng, 0.35, 0.45));
  o.agent.aggression = Uniform(rng, 0.1, 0.9);
  c.referee.first_kickoff_team = index % 2;
  c.notes = "training game " + std::to_string(index) + " of seed " + std::to_string(seed) +
            ": O is a " + (fast ? "fast" : "slow") + " team";
  return c;
}

bool RecordOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (games < 1 || games > 1000000) return fail("`games` must be in 1..1000000, not " + std::to_string(games));
  if (!(minutes > 0 && minutes <= 1440))
    return fail("`minutes` must be in (0, 1440], not " + Num(minutes));
  if (minutes * 60.0 < 1.0 / 60.0) return fail("`minutes` gives less than one frame");
  if (out_dir.empty()) return fail("`out` must name a folder");
  if (team_size != 1 && team_size != 3)
    return fail("`team_size` must be 1 or 3, not " + std::to_string(team_size));
  std::string sub;
  if (!field.IsValid(&sub)) return fail("`field`: " + sub);
  if (const std::string p = sim::CameraNoiseProblem(position_noise, heading_noise); !p.empty())
    return fail(p);
  if (!conditions.IsValid(why)) return false;
  if (!conditions.preset.empty() && field.name != "mirosot96")
    return fail("`preset` " + conditions.preset + " plays on mirosot96, not `field` " + field.name);
  return true;
}

std::string RecordPath(const std::string& out_dir, int index, int games) {
  int digits = 3;
  for (int n = games - 1; n >= 1000; n /= 10) ++digits;
  char name[32];
  std::snprintf(name, sizeof name, "game-%0*d.h5", digits, index);
  return (std::filesystem::path(out_dir) / name).string();
}

RecordSummary RecordTrainingGames(const RecordOptions& o) {
  namespace fs = std::filesystem;
  std::string why;
  if (!o.IsValid(&why)) throw UsageError(why);
  io::CheckOutputFolder(o.out_dir, "`out`");
  std::error_code ec;
  // Refuse before playing anything, so that no run stops half-way over old logs.
  if (!o.overwrite) {
    int existing = 0;
    std::string first;
    for (int i = 0; i < o.games; ++i) {
      const std::string p = RecordPath(o.out_dir, i, o.games);
      if (fs::exists(p, ec)) {
        if (existing++ == 0) first = p;
      }
    }
    if (existing > 0)
      throw UsageError(first + " exists" +
                       (existing > 1 ? " (and " + std::to_string(existing - 1) + " more logs)" : "") +
                       "; pass `overwrite` to replace them");
  }
  fs::create_directories(o.out_dir, ec);
  if (ec) throw DataError(o.out_dir, "", "cannot create the folder: " + ec.message());

  const auto start = std::chrono::steady_clock::now();
  RecordSummary summary;
  for (int i = 0; i < o.games; ++i) {
    GameConfig c = TrainingGame(o.field, o.seed, i, o.minutes * 60.0);
    c.record_path = RecordPath(o.out_dir, i, o.games);
    c.overwrite = o.overwrite;
    c.world.position_noise = o.position_noise;
    c.world.heading_noise = o.heading_noise;
    o.conditions.Apply(&c);
    if (o.team_size != 1) c.SetTeamSize(o.team_size);
    const GameResult r = RunGame(c);
    RecordedGame g;
    g.path = c.record_path;
    g.seed = c.seed;
    g.goals = r.goals;
    g.opponent_speed = c.teams[1].robot.max_wheel_speed;
    g.opponent_aggression = c.teams[1].agent.aggression;
    summary.goals[0] += r.goals[0];
    summary.goals[1] += r.goals[1];
    char line[512];
    std::snprintf(line, sizeof line,
                  "game %d/%d: R %d : %d O (O %s, %.2f m/s, aggression %.2f; %d free balls) -> %s",
                  i + 1, o.games, r.goals[0], r.goals[1], i % 2 == 0 ? "fast" : "slow",
                  g.opponent_speed, g.opponent_aggression, r.free_balls, g.path.c_str());
    LogInfo(line);
    summary.games.push_back(std::move(g));
    ReportProgress({"recording", i + 1, o.games, ""});
  }
  summary.wall_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

}  // namespace soty::game

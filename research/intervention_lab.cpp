// intervention_lab: the experiment driver behind the README's "How it got there" (issue 5).
// Plays N seeded one-on-one games of R against O (the ASM without intervention) like
// `soty-play match`, with knobs soty-play does not have: swapped sides, the teacher's and the
// ASM's parameters, and a shadow mode that plays a model while the teacher judges every live
// frame beside it (per-frame confusion, and where the model's false sweeps happen).
// Not a benchmark: it measures play, not speed. Build target `intervention_lab` (build/bin).
//
//   build/bin/intervention_lab --games 400 --seed 100                       # control
//   build/bin/intervention_lab --games 400 --seed 100 --swap-sides
//   build/bin/intervention_lab --games 1200 --seed 100 --teacher
//   build/bin/intervention_lab --games 100 --seed 100 --model M.h5 --shadow
//   build/bin/intervention_lab --games 800 --seed 100 --teacher --set dribble_through=0.2
//   build/bin/intervention_lab --games 200 --seed 11 --teacher --field vss3v3   # issue 13's
//   conditions: --field, --position-noise, --vision-latency, --predict, --preset (research/README.md)
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "soty/core/error.hpp"
#include "soty/core/options.hpp"
#include "soty/core/parallel.hpp"
#include "soty/game/match.hpp"
#include "soty/game/tournament.hpp"
#include "soty/link/odometry.hpp"
#include "soty/rules/teacher.hpp"
#include "soty/stats/scores.hpp"

namespace {

using namespace soty;

struct Options {
  int games = 400;
  std::uint64_t seed = 100;
  int threads = 2;
  double minutes = 5.0;
  std::string model;
  bool teacher = false;
  bool shadow = false;
  bool swap_sides = false;
  bool fixed_body_order = false;  // team 0's body always first (before the fix, issue 13)
  double position_noise = 0.002;  // metres, soty-play's default
  double heading_noise = 0.02;    // radians, soty-play's default
  std::vector<std::string> sets;  // name=value
  std::string field = "mirosot96";  // field preset (with its dynamics), as soty-play --field
  double vision_latency = 0.0;      // seconds, as soty-play --vision-latency
  bool predict = false;             // both ASMs predict forward (soty-play --predict)
  std::string preset;               // "" or paper1997 (soty-play --preset)
  std::optional<double> rf_latency;  // seconds, as soty-play --rf-latency (the link's delay)
  std::string record;                // folder for the games' logs (game-NNN.h5), or ""
  bool odometry_report = false;      // R's dead-reckoning error by seconds since release
  bool solo = false;                 // R alone (the goals line counts R's own goals as O's)
};

// R's dead-reckoning error (sim::World::odometry against its true pose), frames binned by
// the seconds since R was last released after a placement.
struct Drift {
  static constexpr int kBins = 8;
  static constexpr double kBinSeconds = 5.0;
  std::mutex mutex;
  std::array<double, kBins> position{}, heading{};
  std::array<long, kBins> frames{}, far{};                          // far: position error over 5 cm
  std::array<double, kBins> tracked_position{}, tracked_heading{};  // the replay's error
  std::array<long, kBins> tracked{};
  void Add(double since, double dp, double dh, double tp, double th, bool has_tracker) {
    const auto b =
        static_cast<std::size_t>(std::min(kBins - 1, static_cast<int>(since / kBinSeconds)));
    std::lock_guard lock(mutex);
    position[b] += dp;
    heading[b] += dh;
    ++frames[b];
    if (dp > 0.05) ++far[b];
    if (has_tracker) {
      tracked_position[b] += tp;
      tracked_heading[b] += th;
      ++tracked[b];
    }
  }
};

// The knobs --set understands: teacher options (t.*), R's intervention preconditions (R's
// agent only) and action parameters (both teams, so the two ASMs stay the same).
struct Knobs {
  rules::TeacherOptions teacher;
  agent::InterventionParams intervention;
  agent::ActionParams actions;
  int min_hold_frames = agent::AgentConfig{}.min_hold_frames;  // both teams, at 60 Hz
  std::optional<bool> encoder_pose;  // the world's (sim::WorldDef::encoder_pose), after --preset
  std::optional<bool> track_odometry;  // the hosts' (sim::SensingDef::track_odometry)
  std::optional<double> turn_efficiency, encoder_mismatch;  // the world's, after --preset
  std::optional<double> restart_pause;  // seconds, the referee's (rules::RefereeDef)
  std::optional<double> both_velocity_window;  // seconds, both agents' velocity estimates
};

void Apply(const std::string& assignment, Knobs* k) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos) throw UsageError("--set wants name=value, got " + assignment);
  const std::string name = assignment.substr(0, eq);
  const double v = std::stod(assignment.substr(eq + 1));
  // The world's, the referee's and both teams' knobs (applied after --preset and to both
  // agents, so they are no field of one options struct here).
  if (name == "min_hold_frames") {  // both teams; RunGame scales it to the host's loop rate
    k->min_hold_frames = static_cast<int>(v);
    return;
  }
  if (name == "encoder_pose") {  // 0: the firmware steers by its true pose even in the preset
    k->encoder_pose = v != 0.0;
    return;
  }
  if (name == "turn_efficiency") {
    k->turn_efficiency = v;
    return;
  }
  if (name == "both_velocity_window") {  // both agents (R's and O's scene velocities)
    k->both_velocity_window = v;
    return;
  }
  if (name == "restart_pause") {
    k->restart_pause = v;
    return;
  }
  if (name == "encoder_mismatch") {
    k->encoder_mismatch = v;
    return;
  }
  if (name == "track_odometry") {  // both hosts keep their robots' dead reckoning
    k->track_odometry = v != 0.0;
    return;
  }
  // Every option of the teacher (t.NAME), R's intervention module and both teams' actions, by
  // the name in its table (soty::opt::Table: a nested struct's field by its own name or as
  // sub.name). The block point's fields keep their short names here: block_distance, ...
  if (name.rfind("t.", 0) == 0 && opt::SetNumber(k->teacher, name.substr(2), v)) return;
  const std::map<std::string, std::string> aliases = {{"block_distance", "block_point.distance"},
                                                      {"block_gap", "block_point.gap"},
                                                      {"block_turn_time", "block_point.turn_time"}};
  const auto alias = aliases.find(name);
  const std::string option = alias == aliases.end() ? name : alias->second;
  if (opt::SetNumber(k->intervention, option, v) || opt::SetNumber(k->actions, option, v)) return;
  throw UsageError("--set: unknown name " + name +
                   " (an option of agent::InterventionParams or agent::ActionParams, t.NAME one "
                   "of rules::TeacherOptions, or a knob above)");
}

// Where the model's false sweeps (teacher: none) happen: ball x in ten bins along the field
// (R's goal at -x), and whether R stood goal-side of the ball.
struct Shadow {
  std::mutex mutex;
  std::array<std::array<long, 3>, 3> confusion{};  // [teacher][model]
  std::array<std::array<long, 2>, 10> false_sweeps{};  // [ball x bin][R goal-side]
};

int Run(const Options& o) {
  if (o.games < 1 || o.threads < 1) throw UsageError("--games and --threads must be >= 1");
  if (o.teacher && !o.model.empty()) throw UsageError("--teacher and --model exclude each other");
  if (o.shadow && o.model.empty()) throw UsageError("--shadow needs --model");
  if (!FieldGeometry::FromName(o.field)) throw UsageError("--field: mirosot96 or vss3v3");
  Knobs knobs;
  for (const std::string& s : o.sets) Apply(s, &knobs);
  std::optional<nn::Model> model;
  if (!o.model.empty()) model = game::LoadInterventionModel(o.model);
  const Side home_side = o.swap_sides ? Side::kPosX : Side::kNegX;
  Shadow shadow;
  Drift drift;

  std::vector<stats::GameScore> scores(static_cast<std::size_t>(o.games));
  std::vector<std::array<std::int64_t, 7>> frames(scores.size());
  std::vector<int> free_balls(scores.size());
  ParallelFor(o.games, o.threads, [&](int i) {
    game::GameConfig c;
    c.SetField(*FieldGeometry::FromName(o.field));
    c.seed = game::GameSeed(o.seed, i);
    c.referee.duration = o.minutes * 60.0;
    c.world.position_noise = o.position_noise;
    c.world.heading_noise = o.heading_noise;
    game::Conditions conditions;
    conditions.preset = o.preset;
    conditions.sensing.vision_latency = o.vision_latency;
    conditions.predict = o.predict;
    conditions.rf_latency = o.rf_latency;
    conditions.Apply(&c);
    if (!o.record.empty())
      c.record_path = o.record + "/game-" + std::to_string(1000 + i).substr(1) + ".h5";
    if (knobs.encoder_pose) c.world.encoder_pose = *knobs.encoder_pose;
    if (knobs.track_odometry) c.world.sensing.track_odometry = *knobs.track_odometry;
    if (knobs.turn_efficiency) c.world.turn_efficiency = *knobs.turn_efficiency;
    if (knobs.encoder_mismatch) c.world.encoder_mismatch = *knobs.encoder_mismatch;
    if (knobs.restart_pause) c.referee.restart_pause = *knobs.restart_pause;
    c.solo = o.solo;
    if (o.odometry_report) {
      // R's dead-reckoning error against the seconds since it was last released (its
      // odometry equals its true pose from a placement until it first moves).
      // Beside it, the error of a host's replay (link::OdometryTracker) seeing R's true pose
      // every camera frame (without the latency).
      const sim::WorldDef& wd = c.world;
      const int every =
          std::max(1, static_cast<int>(std::lround(wd.sensing.camera_period / wd.frame_period)));
      c.on_frame = [&drift, since = 0.0, every,
                    tracker = link::OdometryTracker(link::EncoderCalibration{
                        wd.wheel_track, wd.turn_efficiency, wd.encoder_mismatch})](
                       const sim::World& w) mutable {
        const Pose b = w.odometry(0), t = w.robot(0);
        const double dp = Distance(b.position, t.position);
        const double dh = std::abs(WrapAngle(b.heading - t.heading));
        if (dp < 1e-6 && dh < 1e-5) {  // placed and held (float rounding of the body's angle)
          since = 0.0;
          tracker.Reset(w.time());
          return;
        }
        since += w.def().frame_period;
        if (w.frame() % every == 0) tracker.Observe(w.time(), t);
        double tp = 0.0, th = 0.0;
        if (tracker.tracking() && w.frame() % every == 0) {
          tp = Distance(tracker.believed().position, b.position);
          th = std::abs(WrapAngle(tracker.believed().heading - b.heading));
        }
        drift.Add(since, dp, dh, tp, th, tracker.tracking() && w.frame() % every == 0);
      };
    }
    if (o.swap_sides) c.SwapSides();
    c.referee.first_kickoff_team = i % 2;
    if (!o.fixed_body_order) c.first_body_team = (i / 2) % 2;  // as game::TournamentGame
    for (auto& t : c.teams) {
      t.agent.actions = knobs.actions;
      t.agent.min_hold_frames = knobs.min_hold_frames;
    }
    c.teams[0].agent.intervention = knobs.intervention;
    if (knobs.both_velocity_window)
      for (auto& t : c.teams)
        t.agent.intervention.situation.velocity_window = *knobs.both_velocity_window;
    if (o.teacher) {
      c.policy = rules::LivePolicy(c.world.field, home_side, knobs.teacher);
      c.policy_name = "teacher";
    } else if (o.shadow) {
      auto judge = rules::LivePolicy(c.world.field, home_side, knobs.teacher);
      const nn::Model m = *model;
      c.policy = [judge, m, &shadow, home_side](const Scene& s, const SituationVector& v) {
        const std::array<double, 2> t = judge(s, v);
        std::array<double, 2> out{};
        m.Predict(v, out);
        const int tk = t[0] > 0.5 ? 1 : (t[1] > 0.5 ? 2 : 0);
        const int mk = std::max(out[0], out[1]) >= m.threshold ? (out[0] >= out[1] ? 1 : 2) : 0;
        const double sign = home_side == Side::kNegX ? 1.0 : -1.0;  // R's frame
        const double bx = sign * s.ball.x, rx = sign * s.home.position.x;
        std::lock_guard lock(shadow.mutex);
        ++shadow.confusion[static_cast<std::size_t>(tk)][static_cast<std::size_t>(mk)];
        if (tk == 0 && mk == 1) {
          const int bin = std::clamp(static_cast<int>((bx + 0.65) / 0.13), 0, 9);
          ++shadow.false_sweeps[static_cast<std::size_t>(bin)][rx <= bx + 0.03 ? 1 : 0];
        }
        return out;
      };
      c.policy_name = "shadow:" + m.uuid;
    } else {
      c.model = model;
    }
    const game::GameResult r = game::RunGame(c);
    scores[static_cast<std::size_t>(i)] = {r.goals[0], r.goals[1]};
    frames[static_cast<std::size_t>(i)] = r.teams[0].action_frames;
    free_balls[static_cast<std::size_t>(i)] = r.free_balls;
  });

  std::printf("R: %s; O: the ASM without intervention; %d games of %g min, seed %llu%s\n",
              o.teacher ? "teacher rules live"
              : model   ? ("model " + o.model + (o.shadow ? " (teacher as shadow)" : "")).c_str()
                        : "no intervention",
              o.games, o.minutes, static_cast<unsigned long long>(o.seed),
              o.swap_sides ? ", sides swapped" : "");
  std::fputs(stats::FormatStats(stats::ComputeStats(scores)).c_str(), stdout);
  std::array<double, 7> sum{};
  double total = 0.0;
  for (const auto& f : frames)
    for (std::size_t a = 0; a < 7; ++a) sum[a] += static_cast<double>(f[a]), total += static_cast<double>(f[a]);
  std::printf("R's action frames: shoot %.3f, intercept %.3f, position %.3f, sweep %.3f, "
              "stop %.3f, block %.3f\n",
              sum[1] / total, sum[2] / total, sum[3] / total, sum[4] / total, sum[5] / total,
              sum[6] / total);
  double fb = 0.0;
  for (int n : free_balls) fb += n;
  std::printf("free balls a game: %.2f\n", fb / static_cast<double>(o.games));
  if (o.odometry_report) {
    std::printf(
        "R's odometry error by seconds since release: frames, mean position error "
        "(m), share over 5 cm, mean heading error (rad)\n");
    for (std::size_t b = 0; b < Drift::kBins; ++b) {
      const double n = std::max(1.0, static_cast<double>(drift.frames[b]));
      std::printf(
          "  %4.0f-%s s: %8ld %.4f %.3f %.4f\n", Drift::kBinSeconds * static_cast<double>(b),
          b + 1 == Drift::kBins
              ? "   "
              : std::to_string(static_cast<int>(Drift::kBinSeconds * static_cast<double>(b + 1)))
                    .c_str(),
          drift.frames[b], drift.position[b] / n, static_cast<double>(drift.far[b]) / n,
          drift.heading[b] / n);
      const double m = std::max(1.0, static_cast<double>(drift.tracked[b]));
      std::printf("           a host's replay of it: %.4f m, %.4f rad off\n",
                  drift.tracked_position[b] / m, drift.tracked_heading[b] / m);
    }
  }
  if (o.shadow) {
    std::printf("live frames, teacher (rows: none, sweep_ball, block) x model (columns):\n");
    for (const auto& row : shadow.confusion)
      std::printf("  %9ld %9ld %9ld\n", row[0], row[1], row[2]);
    std::printf("false sweeps by ball x in R's frame (own goal line at -0.65 m): "
                "R upfield of the ball / R goal-side\n");
    for (std::size_t b = 0; b < 10; ++b)
      std::printf("  x %+.2f .. %+.2f: %7ld %7ld\n", -0.65 + 0.13 * static_cast<double>(b),
                  -0.52 + 0.13 * static_cast<double>(b), shadow.false_sweeps[b][0],
                  shadow.false_sweeps[b][1]);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"intervention_lab: seeded R-vs-O tournaments with the experiment's knobs"};
  Options o;
  app.add_option("--games", o.games, "Games")->capture_default_str();
  app.add_option("--seed", o.seed, "Tournament seed (game i: game::GameSeed(seed, i))")
      ->capture_default_str();
  app.add_option("--threads", o.threads, "Worker threads")->capture_default_str();
  app.add_option("--minutes", o.minutes, "Minutes per game")->capture_default_str();
  app.add_option("--model", o.model, "R's intervention model (MODEL.h5)");
  app.add_flag("--teacher", o.teacher, "R plays the teacher's rules live");
  app.add_flag("--shadow", o.shadow, "With --model: the teacher judges every frame beside it");
  app.add_flag("--swap-sides", o.swap_sides, "R defends +x, O -x");
  app.add_flag("--fixed-body-order", o.fixed_body_order,
               "Team 0's physics body first in every game (the old, biased setting)");
  app.add_option("--position-noise", o.position_noise, "Camera noise, std dev of positions (m)")
      ->capture_default_str();
  app.add_option("--heading-noise", o.heading_noise, "Camera noise, std dev of headings (rad)")
      ->capture_default_str();
  app.add_option("--field", o.field, "Field preset with its dynamics (mirosot96, vss3v3)")
      ->capture_default_str();
  app.add_option("--vision-latency", o.vision_latency, "Seconds each camera frame is late")
      ->capture_default_str();
  app.add_flag("--predict", o.predict, "Both ASMs predict forward by the frame's age");
  app.add_option("--preset", o.preset, "\"\" or paper1997");
  app.add_option("--rf-latency", o.rf_latency,
                 "Seconds of the link's command delay (vss3v3: 2/60)");
  app.add_option("--record", o.record,
                 "Record game i to FOLDER/game-iii.h5 (the folder must exist)");
  app.add_flag("--solo", o.solo, "R plays alone (O's goals: R's own goals)");
  app.add_flag("--odometry-report", o.odometry_report,
               "R's dead-reckoning error by seconds since its last release");
  app.add_option(
      "--set", o.sets,
      "name=value: t.<teacher option> (t.check_readiness=1 too), sweep_ready_angle, "
      "sweep_keep_angle, sweep_goal_side, block_goal_side, block_clearance, keep_margin (R's "
      "preconditions), sweep_through, dribble_through, sweep_level, block_level, "
      "block_distance, block_gap, block_turn_time, behind_distance (both teams), "
      "both_velocity_window (both agents), encoder_pose, turn_efficiency, encoder_mismatch, "
      "track_odometry, restart_pause (the world, both hosts, the referee)");
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "intervention_lab: %s\n", e.what());
    return 2;
  }
}

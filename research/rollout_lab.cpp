// rollout_lab: labels from outcomes instead of the teacher's rules (notebook section 19,
// research/notebook/sections-17-19.md).
//
// The simulator is deterministic given a game's seed, so a recorded game can be played again
// and branched at any frame (game::Branch, soty/game/branch.hpp, which `soty-label outcomes`
// uses too): from frame f, R is made to sweep (or block) for `hold` seconds and then plays on
// as before; the goals of the next `horizon` seconds (and where the ball is at
// its end) are compared with the recorded game's. Each branch replays the game from its start
// (the world has no snapshot), which costs about half a game per branch; a 5-minute vss3v3
// game plays in 0.08 s, so a game's 1,500 branches take a few minutes.
//
//   rollout_lab rollout --games 6 --seed 1 --field vss3v3 --out values.csv
//     plays the recipe's training games (game::TrainingGame, as soty-record sim) and writes a
//     row per branched frame: game, frame, the goal difference R - O in the window for the
//     recorded game, the sweep, the block and the placebo (--placebo N: R made to sweep for N
//     frames, a perturbation with no intended effect; without it, the recorded game's), and
//     the ball's progress (R's frame, metres) at the window's end for each. --minutes sets the
//     training games' length (5 by default, as the recipe). --tournament plays
//     soty-play match's games instead (game::TournamentGame), --before-goals branches only frames
//     with a goal in the window.
//   rollout_lab dataset --csv values.csv --games 6 --seed 1 --field vss3v3 --out train.h5
//     labels each branched frame with the action that did best (ties: none) and writes a
//     soty-train dataset of those frames, with the situation variables the recipe's dataset
//     has (the log's frames, or the host's view with --vision-latency and --predict).
// Not a product tool: an experiment driver, as intervention_lab.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/parallel.hpp"
#include "soty/core/random.hpp"
#include "soty/game/branch.hpp"
#include "soty/game/match.hpp"
#include "soty/game/tournament.hpp"
#include "soty/io/dataset.hpp"
#include "soty/rules/readiness.hpp"
#include "soty/rules/stoppages.hpp"
#include "soty/rules/teacher.hpp"
#include "soty/train/dataset.hpp"

using namespace soty;

namespace {

struct Options {
  int games = 6;
  double minutes = 5.0;  // training games' length (tournament games: soty-play match's 5)
  std::uint64_t seed = 1;
  std::string field = "mirosot96";
  std::string preset;
  double vision_latency = 0.0;
  bool predict = false;
  // The camera's noise, metres and radians; below 0: the games' own (training games 0, as
  // soty-record sim; tournament games 2 mm / 0.02 rad, as soty-play match and the lab)
  double position_noise = -1.0;
  double heading_noise = -1.0;
  std::string base = "none";  // R's intervention in the recorded game: none or teacher
  int stride = 10;            // frames between branched frames
  double hold = 1.0;          // seconds R is made to sweep or block
  double horizon = 4.0;       // seconds after the branch over which goals count
  int threads = 2;
  std::string out;
  // dataset
  std::string csv;
  double lambda = 0.0;    // weight of the ball's progress (per metre) beside the goals
  double margin = 0.0;    // an action is labelled only when it beats the recorded play by more
  double tie_keep = 1.0;  // fraction of tie rows (none, every value equal) kept, seeded
  bool check = false;     // rollout: also branch with R's own play and verify it is the log
  // rollout: a fourth branch, R made to sweep for this many frames only (the anti-chattering
  // hold makes it min_hold_frames): a perturbation with no intended effect, whose outcome is
  // the reference for the chaotic part of every branch's (0: none)
  int placebo = 0;
  // rollout: branch only the frames with a goal in their window (what the leverage of
  // research/README.md section 19 counts), and play soty-play match's games (game::TournamentGame:
  // default teams, 2 mm / 0.02 rad camera, alternating kick-offs and body order) instead of
  // the recipe's training games
  bool before_goals = false;
  bool tournament = false;
  std::string reference = "base";  // dataset: the value an action must beat, base or placebo
};

game::GameConfig Config(const Options& o, int index) {
  game::Conditions conditions;
  conditions.preset = o.preset;
  conditions.sensing.vision_latency = o.vision_latency;
  conditions.predict = o.predict;
  if (o.tournament) {  // soty-play match's games
    game::TournamentOptions t;
    t.field = o.field;
    t.seed = o.seed;
    t.games = o.games;
    if (o.position_noise >= 0) t.position_noise = o.position_noise;
    if (o.heading_noise >= 0) t.heading_noise = o.heading_noise;
    t.conditions = conditions;
    return game::TournamentGame(t, std::nullopt, index);
  }
  game::GameConfig c =
      game::TrainingGame(*FieldGeometry::FromName(o.field), o.seed, index, o.minutes * 60.0);
  c.world.position_noise = std::max(0.0, o.position_noise);
  c.world.heading_noise = std::max(0.0, o.heading_noise);
  conditions.Apply(&c);
  return c;
}

agent::InterventionPolicy BasePolicy(const Options& o, const game::GameConfig& c) {
  if (o.base == "teacher") return rules::LivePolicy(c.world.field, c.teams[0].agent.side);
  return [](const Scene&, const SituationVector&) { return std::array<double, 2>{0.0, 0.0}; };
}

struct Outcome {
  int goal_difference = 0;  // R - O in (from, to]
  double progress = 0.0;    // the ball's x towards O's goal at `to`, metres (R's frame)
};

using game::WindowGoals;

int GoalDifference(const std::vector<Event>& events, std::int64_t from, std::int64_t to) {
  const std::array<int, 2> g = WindowGoals(events, from, to);
  return g[0] - g[1];
}

// The recorded game's config with R's own intervention (BasePolicy).
game::GameConfig BaseConfig(const Options& o, int index) {
  game::GameConfig c = Config(o, index);
  c.policy = BasePolicy(o, c);
  c.policy_name = "rollout";
  return c;
}

// Plays game `index` to frame `to` with R forced to `forced` (sweep_ball or block; none: R's
// own play) from frame `from` for `hold_frames` frames (game::Branch). Counts the goals of
// (from, to].
Outcome Branch(const Options& o, int index, std::int64_t from, std::int64_t to, LabelClass forced,
               std::int64_t hold_frames) {
  game::BranchSpec spec;
  spec.from = from;
  spec.to = to;
  spec.forced = forced;
  spec.hold_frames = forced == LabelClass::kNone ? 0 : hold_frames;
  const game::BranchResult r = game::Branch(BaseConfig(o, index), spec);
  return {GoalDifference(r.events, from, to), r.progress};
}

struct Recorded {
  io::GameLog log;
  std::vector<bool> playable;
  double frame_period = 1.0 / 60.0;
  // The ball's true x towards O's goal after each frame, metres (R's frame): the log holds
  // what the camera saw, the branches measure the world.
  std::vector<double> progress;
};

Recorded Record(const Options& o, int index) {
  game::GameConfig c = BaseConfig(o, index);
  Recorded rec;
  const double sign = c.teams[0].agent.side == Side::kNegX ? 1.0 : -1.0;
  c.on_frame = [&rec, sign](const sim::World& w) {
    rec.progress.resize(static_cast<std::size_t>(w.frame()) + 1);
    rec.progress[static_cast<std::size_t>(w.frame())] = sign * w.ball().x;
  };
  c.keep_log = true;
  game::GameResult r = game::RunGame(c);
  rec.log = std::move(*r.log);
  rec.playable = rules::PlayableFrames(rec.log);
  rec.frame_period = c.world.frame_period;
  return rec;
}

std::vector<std::int64_t> BranchFrames(const Recorded& rec, int stride, std::int64_t window,
                                       bool before_goals) {
  std::vector<std::int64_t> frames;
  const auto n = static_cast<std::int64_t>(rec.playable.size());
  for (std::int64_t f = stride; f + window < n; f += stride) {
    if (!rec.playable[static_cast<std::size_t>(f)]) continue;
    const std::array<int, 2> goals = WindowGoals(rec.log.events, f, f + window);
    if (!before_goals || goals[0] + goals[1] > 0) frames.push_back(f);
  }
  return frames;
}

int Rollout(const Options& o) {
  if (o.out.empty()) throw UsageError("rollout: --out CSV");
  std::ofstream csv(o.out);
  if (!csv) throw DataError(o.out, "", "cannot write");
  csv << "game,frame,goals_base,goals_sweep,goals_block,goals_placebo,progress_base,"
         "progress_sweep,progress_block,progress_placebo\n";
  long mismatches = 0, checked = 0;
  for (int g = 0; g < o.games; ++g) {
    const Recorded rec = Record(o, g);
    const auto hold = static_cast<std::int64_t>(std::lround(o.hold / rec.frame_period));
    const auto window = static_cast<std::int64_t>(std::lround(o.horizon / rec.frame_period));
    const std::vector<std::int64_t> frames = BranchFrames(rec, o.stride, window, o.before_goals);
    std::vector<std::array<Outcome, 4>> outcomes(frames.size());
    std::mutex mutex;
    int done = 0;
    ParallelFor(static_cast<int>(frames.size()), o.threads, [&](int i) {
      const std::int64_t f = frames[static_cast<std::size_t>(i)];
      auto& oc = outcomes[static_cast<std::size_t>(i)];
      // The recorded game's window, from the log (the same game: see --check).
      oc[0].goal_difference = GoalDifference(rec.log.events, f, f + window);
      oc[0].progress = rec.progress.at(static_cast<std::size_t>(f + window));
      oc[1] = Branch(o, g, f, f + window, LabelClass::kSweepBall, hold);
      oc[2] = Branch(o, g, f, f + window, LabelClass::kBlock, hold);
      oc[3] =
          o.placebo > 0 ? Branch(o, g, f, f + window, LabelClass::kSweepBall, o.placebo) : oc[0];
      if (o.check && i % 50 == 0) {
        const Outcome same = Branch(o, g, f, f + window, LabelClass::kNone, hold);
        std::lock_guard lock(mutex);
        ++checked;
        if (same.goal_difference != oc[0].goal_difference ||
            std::abs(same.progress - oc[0].progress) > 1e-9)
          ++mismatches;
      }
      std::lock_guard lock(mutex);
      if (++done % 200 == 0)
        std::fprintf(stderr, "game %d: %d of %zu branched frames\n", g, done, frames.size());
    });
    for (std::size_t i = 0; i < frames.size(); ++i) {
      const auto& oc = outcomes[i];
      csv << g << ',' << frames[i];
      for (const Outcome& x : oc) csv << ',' << x.goal_difference;
      for (const Outcome& x : oc) {
        char buf[32];
        std::snprintf(buf, sizeof buf, ",%.4f", x.progress);
        csv << buf;
      }
      csv << '\n';
    }
    long changed_s = 0, better_s = 0, changed_b = 0, better_b = 0;
    for (const auto& oc : outcomes) {
      changed_s += oc[1].goal_difference != oc[0].goal_difference;
      better_s += oc[1].goal_difference > oc[0].goal_difference;
      changed_b += oc[2].goal_difference != oc[0].goal_difference;
      better_b += oc[2].goal_difference > oc[0].goal_difference;
    }
    std::printf(
        "game %d: %zu branched frames; sweep changes the goals at %ld (better %ld), "
        "block at %ld (better %ld)\n",
        g, frames.size(), changed_s, better_s, changed_b, better_b);
    std::fflush(stdout);
  }
  if (o.check)
    std::printf("check: %ld of %ld branches with R's own play differ from the log\n", mismatches,
                checked);
  return mismatches == 0 ? 0 : 1;
}

struct Row {
  int game = 0;
  std::int64_t frame = 0;
  std::array<int, 4> goals{};
  std::array<double, 4> progress{};
};

std::vector<Row> ReadCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw DataError(path, "", "cannot read");
  std::string line;
  std::getline(in, line);
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    Row r;
    s >> r.game >> r.frame;
    for (int& x : r.goals) s >> x;
    for (double& x : r.progress) s >> x;
    if (!s) throw DataError(path, "", "bad row: " + line);
    rows.push_back(r);
  }
  return rows;
}

int Dataset(const Options& o) {
  if (o.out.empty() || o.csv.empty()) throw UsageError("dataset: --csv CSV --out DATASET.h5");
  const std::vector<Row> rows = ReadCsv(o.csv);
  io::Dataset ds;
  ds.feature_names.assign(kSituationNames.begin(), kSituationNames.end());
  rules::HostView view;
  view.vision_latency = o.vision_latency;
  view.predict = o.predict;
  SituationParams params =
      rules::NoiseAwareSituation(SituationParams{}, std::max(0.0, o.position_noise));
  std::array<long, 3> counts{};
  Rng rng(Mix64(o.seed ^ 0x9e3779b97f4a7c15ULL));
  for (int g = 0; g < o.games; ++g) {
    const Recorded rec = Record(o, g);
    const std::vector<SituationVector> X =
        train::SituationTrack(rec.log, 0, params, "game " + std::to_string(g), view);
    ds.sources.push_back(rec.log.header.uuid);
    for (const Row& r : rows) {
      if (r.game != g) continue;
      std::array<double, 4> v{};
      for (int a = 0; a < 4; ++a)
        v[static_cast<std::size_t>(a)] = r.goals[static_cast<std::size_t>(a)] +
                                         o.lambda * r.progress[static_cast<std::size_t>(a)];
      if (o.reference == "placebo") v[0] = v[3];
      LabelClass y = LabelClass::kNone;
      if (v[1] > v[0] + o.margin && v[1] >= v[2])
        y = LabelClass::kSweepBall;
      else if (v[2] > v[0] + o.margin && v[2] > v[1])
        y = LabelClass::kBlock;
      const bool tie = v[0] == v[1] && v[1] == v[2];
      if (tie && Uniform(rng, 0.0, 1.0) >= o.tie_keep) continue;
      ds.X.push_back(X[static_cast<std::size_t>(r.frame)]);
      ds.y.push_back(y);
      ds.source.push_back(static_cast<std::int32_t>(ds.sources.size() - 1));
      ds.frame.push_back(r.frame);
      ++counts[static_cast<std::size_t>(y)];
    }
  }
  std::ostringstream notes;
  notes << "rollout_lab dataset: csv=" << o.csv << " lambda=" << o.lambda << " margin=" << o.margin
        << " tie_keep=" << o.tie_keep << " field=" << o.field << " preset=" << o.preset
        << " vision_latency=" << o.vision_latency << " predict=" << o.predict << " base=" << o.base;
  ds.notes = notes.str();
  ds.uuid = NameUuid(ds.notes + "/" + std::to_string(ds.size()));
  io::WriteDataset(o.out, ds);
  std::printf("%s: %zu rows (none %ld, sweep_ball %ld, block %ld)\n", o.out.c_str(), ds.size(),
              counts[0], counts[1], counts[2]);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rollout_lab: labels from branched replays of the recipe's games"};
  app.require_subcommand(1);
  Options o;
  auto common = [&o](CLI::App* s) {
    s->add_option("--games", o.games, "Training games (game::TrainingGame)");
    s->add_option("--minutes", o.minutes, "Minutes a training game (not --tournament's)");
    s->add_option("--seed", o.seed, "Training seed (as soty-record sim --seed)");
    s->add_option("--field", o.field, "mirosot96 or vss3v3");
    s->add_option("--preset", o.preset, "\"\" or paper1997");
    s->add_option("--vision-latency", o.vision_latency, "Seconds each camera frame is late");
    s->add_flag("--predict", o.predict, "Both ASMs predict forward");
    s->add_option("--position-noise", o.position_noise, "Camera noise (m)");
    s->add_option("--heading-noise", o.heading_noise, "Camera noise (rad)");
    s->add_flag("--tournament", o.tournament, "soty-play match's games, not training games");
    s->add_option("--base", o.base, "R's intervention in the recorded games: none or teacher");
    s->add_option("--threads", o.threads, "Worker threads");
    s->add_option("--out", o.out, "Output file");
  };
  CLI::App* roll = app.add_subcommand("rollout", "Branch every stride-th frame, write the CSV");
  common(roll);
  roll->add_option("--stride", o.stride, "Frames between branched frames");
  roll->add_option("--hold", o.hold, "Seconds R is made to sweep or block");
  roll->add_option("--horizon", o.horizon, "Seconds after the branch over which goals count");
  roll->add_option("--placebo", o.placebo, "Frames of a placebo sweep branch (0: none)");
  roll->add_flag("--before-goals", o.before_goals, "Branch only frames with a goal in the window");
  roll->add_flag("--check", o.check, "Also branch with R's own play: must equal the log");
  CLI::App* data = app.add_subcommand("dataset", "Label the branched frames, write a dataset");
  common(data);
  data->add_option("--csv", o.csv, "rollout's CSV");
  data->add_option("--lambda", o.lambda, "Weight of the ball's progress (per metre)");
  data->add_option("--margin", o.margin, "How much an action must beat the recorded play by");
  data->add_option("--reference", o.reference, "base or placebo: the value to beat");
  data->add_option("--tie-keep", o.tie_keep, "Fraction of all-equal rows kept (as none)");
  CLI11_PARSE(app, argc, argv);
  try {
    if (!FieldGeometry::FromName(o.field)) throw UsageError("--field: mirosot96 or vss3v3");
    if (o.base != "none" && o.base != "teacher") throw UsageError("--base: none or teacher");
    return roll->parsed() ? Rollout(o) : Dataset(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rollout_lab: %s\n", e.what());
    return 2;
  }
}

// leverage_lab: how many of O's goals a game candidate interventions can undo (notebook
// sections 20-21, research/notebook/sections-20-21.md; issue 29's "Measure before building").
//
// The recipe's games (game::TrainingGame, as soty-record sim plays them: --field, --team-size,
// --position-noise and --heading-noise as its flags) are played once, recorded, and every
// stride-th playable frame whose window (the next --horizon seconds) holds one of O's goals is
// branched once per candidate (game::Branch, soty/game/branch.hpp): from that frame one of R's
// robots plays the candidate for --hold seconds, then its own ASM again. A row per branch:
//
//   game,frame,candidate,robot,base_for,base_against,for,against,fired
//
// ("for" = R's goals, "against" = O's, in the window; base_ = the recorded game's; fired = the
// frames of the stretch in which the robot ran the forced sweep_ball or block, which R's
// readiness gates, -1 for a move sent as a command), and beside
// it OUT.games.csv a row per game (game,goals_for,goals_against,branched_frames). The
// candidates (--candidates, comma-separated; all of them by default):
//   placebo      R's robot made to sweep_ball for --placebo frames (the anti-chattering hold
//                lengthens it to 0.1 s): a perturbation with no intended effect, the chaos
//   sweep        the paper's sweep_ball, forced through R's intervention outputs
//   block        the paper's block, the same way
//   guard        agent::DefenceMove::kGuard: stand on the ball-goal line 0.30 m out
//   keeper_out   agent::DefenceMove::kKeeperOut: step out along it to 0.12 m short of the ball
//   clear_wing   agent::DefenceMove::kClearWing: kick the ball towards the nearer touchline
//   stop         the robot stands where it is (velocity level 0): a second control, what
//                taking R's own play away alone does
//   wander       the robot drives at full speed to a point of the field drawn for the game
//                and frame: a third control, a perturbation as large as a move's with no aim
//   (three a side only)
//   second_back  a second robot (the one nearest R's goal besides the chaser) takes the guard
//                spot while the chaser plays on
//   swap_block   that second robot blocks (the paper's block, forced) while the chaser plays on
// Which of R's robots a candidate moves (three a side): sweep, block, clear_wing and the
// placebo, stop and wander the chaser (R's robot nearest the ball in the recorded frame, the one in
// the play); guard and keeper_out the robot nearest R's goal; second_back and swap_block the robot
// nearest R's goal among the other two. One on one every candidate moves R's one robot.
//
//   leverage_lab --games 100 --seed 1 --field vss3v3 --stride 20 --out L.csv
//   /usr/bin/python3 research/leverage_table.py L.csv
// --before R branches the frames before R's goals instead (what the moves cost R there).
// --check also branches with R's own play through the branch's controller (a forced command
// over an empty stretch) on every 50th frame and verifies it is the recorded game.
// Not a product tool: an experiment driver, as rollout_lab.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "soty/agent/actions.hpp"
#include "soty/agent/defence.hpp"
#include "soty/core/error.hpp"
#include "soty/core/hash.hpp"
#include "soty/core/parallel.hpp"
#include "soty/core/random.hpp"
#include "soty/game/branch.hpp"
#include "soty/game/match.hpp"
#include "soty/rules/stoppages.hpp"

using namespace soty;

namespace {

struct Options {
  int games = 100;
  int first_game = 0;  // games first_game .. first_game + games - 1 of the seed
  double minutes = 5.0;
  std::uint64_t seed = 1;
  std::string field = "vss3v3";
  int team_size = 1;
  double position_noise = 0.0;  // metres, the recorded camera's (soty-record sim's default 0)
  double heading_noise = 0.0;   // radians
  int stride = 20;              // frames between branched frames
  double hold = 1.0;            // seconds a candidate plays
  double horizon = 4.0;         // seconds after the branch over which goals count
  int placebo = 1;              // frames of the placebo's sweep
  std::string candidates;       // comma-separated; empty = all for the team size
  int threads = 1;
  bool check = false;
  std::string before = "O";  // the team whose goals the branched windows hold: O or R
  std::string out;
};

enum class Robot { kChaser, kLast, kSecond };

struct Candidate {
  std::string name;
  Robot robot = Robot::kChaser;
  LabelClass forced = LabelClass::kNone;                  // sweep_ball or block through the outputs
  std::optional<agent::DefenceMove> move = std::nullopt;  // or a defence move's command
  bool placebo = false;                                   // hold = --placebo frames
  bool stop = false;                                      // or stand still (velocity level 0)
  bool wander = false;                                    // or drive to a random point of the field
  bool three_only = false;
};

const std::vector<Candidate>& AllCandidates() {
  using agent::DefenceMove;
  static const std::vector<Candidate> all = {
      {.name = "placebo", .forced = LabelClass::kSweepBall, .placebo = true},
      {.name = "sweep", .forced = LabelClass::kSweepBall},
      {.name = "block", .forced = LabelClass::kBlock},
      {.name = "guard", .robot = Robot::kLast, .move = DefenceMove::kGuard},
      {.name = "keeper_out", .robot = Robot::kLast, .move = DefenceMove::kKeeperOut},
      {.name = "clear_wing", .move = DefenceMove::kClearWing},
      {.name = "stop", .stop = true},
      {.name = "wander", .wander = true},
      {.name = "second_back",
       .robot = Robot::kSecond,
       .move = DefenceMove::kGuard,
       .three_only = true},
      {.name = "swap_block",
       .robot = Robot::kSecond,
       .forced = LabelClass::kBlock,
       .three_only = true},
  };
  return all;
}

std::vector<Candidate> Chosen(const Options& o) {
  std::vector<Candidate> out;
  if (o.candidates.empty()) {
    for (const Candidate& c : AllCandidates())
      if (!c.three_only || o.team_size > 1) out.push_back(c);
    return out;
  }
  std::stringstream s(o.candidates);
  std::string name;
  while (std::getline(s, name, ',')) {
    auto it = std::find_if(AllCandidates().begin(), AllCandidates().end(),
                           [&](const Candidate& c) { return c.name == name; });
    if (it == AllCandidates().end()) throw UsageError("--candidates: no candidate '" + name + "'");
    if (it->three_only && o.team_size == 1)
      throw UsageError("--candidates: " + name + " needs --team-size 3");
    out.push_back(*it);
  }
  if (std::none_of(out.begin(), out.end(), [](const Candidate& c) { return c.placebo; }))
    throw UsageError("--candidates must include placebo: every leverage is net of it");
  return out;
}

game::GameConfig Config(const Options& o, int index) {
  game::GameConfig c =
      game::TrainingGame(*FieldGeometry::FromName(o.field), o.seed, index, o.minutes * 60.0);
  c.world.position_noise = o.position_noise;
  c.world.heading_noise = o.heading_noise;
  if (o.team_size != 1) c.SetTeamSize(o.team_size);
  return c;
}

// R's robot (0..K-1) the candidate moves at `frame` of the recorded game.
int PickRobot(const io::GameLog& log, std::int64_t frame, int k, Robot who) {
  if (k == 1) return 0;
  const Vec2 ball = log.ball[static_cast<std::size_t>(frame)];
  const Vec2 goal = log.header.field.GoalCentre(log.header.team_sides[0]);
  auto nearest = [&](Vec2 to, int except) {
    int best = -1;
    for (int r = 0; r < k; ++r) {
      if (r == except) continue;
      if (best < 0 || Distance(log.robot(frame, r).position, to) <
                          Distance(log.robot(frame, best).position, to))
        best = r;
    }
    return best;
  };
  const int chaser = nearest(ball, -1);
  switch (who) {
    case Robot::kChaser:
      return chaser;
    case Robot::kLast:
      return nearest(goal, -1);
    case Robot::kSecond:
      return nearest(goal, chaser);
  }
  return chaser;
}

int Run(const Options& o) {
  if (o.out.empty()) throw UsageError("--out CSV");
  if (o.team_size != 1 && o.team_size != 3) throw UsageError("--team-size must be 1 or 3");
  if (o.stride < 1) throw UsageError("--stride must be >= 1");
  if (o.before != "O" && o.before != "R") throw UsageError("--before must be O or R");
  if (!FieldGeometry::FromName(o.field)) throw UsageError("--field: mirosot96 or vss3v3");
  const std::vector<Candidate> candidates = Chosen(o);
  std::ofstream csv(o.out);
  if (!csv) throw DataError(o.out, "", "cannot write");
  csv << "game,frame,candidate,robot,base_for,base_against,for,against,fired\n";
  const std::string games_path = o.out + ".games.csv";
  std::ofstream games_csv(games_path);
  if (!games_csv) throw DataError(games_path, "", "cannot write");
  games_csv << "game,goals_for,goals_against,branched_frames\n";
  long checked = 0, mismatches = 0;
  std::array<long, 2> goals{};
  for (int g = o.first_game; g < o.first_game + o.games; ++g) {
    game::GameConfig config = Config(o, g);
    config.keep_log = true;
    const game::GameResult played = game::RunGame(config);
    config.keep_log = false;
    const io::GameLog& log = *played.log;
    goals[0] += played.goals[0];
    goals[1] += played.goals[1];
    const double fp = config.world.frame_period;
    const auto hold = static_cast<std::int64_t>(std::lround(o.hold / fp));
    const auto window = static_cast<std::int64_t>(std::lround(o.horizon / fp));
    const std::vector<bool> playable = rules::PlayableFrames(log);
    std::vector<std::int64_t> frames;
    for (std::int64_t f = o.stride; f + window < log.num_frames(); f += o.stride)
      if (playable[static_cast<std::size_t>(f)] &&
          game::WindowGoals(log.events, f, f + window)[o.before == "R" ? 0 : 1] > 0)
        frames.push_back(f);
    struct Cell {
      int robot = 0;
      std::array<int, 2> goals{};
      int fired = -1;  // frames of the stretch R's robot ran the forced class (-1: a command)
    };
    std::vector<Cell> cells(frames.size() * candidates.size());
    std::mutex mutex;
    ParallelFor(static_cast<int>(cells.size()), o.threads, [&](int i) {
      const std::int64_t f = frames[static_cast<std::size_t>(i) / candidates.size()];
      const Candidate& cand = candidates[static_cast<std::size_t>(i) % candidates.size()];
      Cell& cell = cells[static_cast<std::size_t>(i)];
      cell.robot = PickRobot(log, f, o.team_size, cand.robot);
      game::BranchSpec spec;
      spec.from = f;
      spec.to = f + window;
      spec.robot = cell.robot;
      spec.hold_frames = cand.placebo ? o.placebo : hold;
      spec.forced = cand.forced;
      if (cand.stop)
        spec.command = [](const agent::AgentConfig&, const agent::Observation& obs) {
          link::RobotCommand c;
          c.destination = obs.self.position;
          c.velocity_level = 0;
          return c;
        };
      if (cand.wander) {
        // A point drawn for this game and frame, 0.1 m inside the walls.
        Rng rng(Mix64(o.seed ^ Mix64(static_cast<std::uint64_t>(g) * 1000003ULL +
                                     static_cast<std::uint64_t>(f))));
        const FieldGeometry& field = config.world.field;
        const Vec2 to{Uniform(rng, -field.HalfLength() + 0.1, field.HalfLength() - 0.1),
                      Uniform(rng, -field.HalfWidth() + 0.1, field.HalfWidth() - 0.1)};
        spec.command = [to](const agent::AgentConfig& a, const agent::Observation& obs) {
          return agent::MoveTo(a, obs.self, to, 7, false);
        };
      }
      if (cand.move) {
        const agent::DefenceMove move = *cand.move;
        spec.command = [move](const agent::AgentConfig& a, const agent::Observation& obs) {
          return agent::DefenceCommand(move, a, obs);
        };
      }
      spec.keep_log = cand.forced != LabelClass::kNone;
      const game::BranchResult branch = game::Branch(config, spec);
      cell.goals = game::WindowGoals(branch.events, f, f + window);
      if (branch.log) {
        const auto robots = static_cast<std::size_t>(branch.log->header.num_robots());
        const auto id = static_cast<std::int8_t>(cand.forced == LabelClass::kBlock
                                                     ? agent::ActionId::kBlock
                                                     : agent::ActionId::kSweepBall);
        cell.fired = 0;
        for (std::int64_t t = f; t < f + spec.hold_frames && t < branch.log->num_frames(); ++t)
          cell.fired += branch.log->action[static_cast<std::size_t>(t) * robots +
                                           static_cast<std::size_t>(cell.robot)] == id;
      }
      if (o.check && cand.placebo && (i / static_cast<int>(candidates.size())) % 50 == 0) {
        game::BranchSpec same;
        same.from = f;
        same.to = f + window;
        same.robot = cell.robot;
        same.command = [](const agent::AgentConfig&, const agent::Observation& obs) {
          link::RobotCommand c;
          c.destination = obs.self.position;
          return c;
        };  // never sent: the stretch is empty
        same.keep_log = true;
        const game::BranchResult r = game::Branch(config, same);
        // Frame for frame up to the window's end: ball and every robot.
        bool equal = r.log && r.log->num_frames() > f + window;
        const std::size_t robots = log.header.robot_team.size();
        for (std::int64_t t = 0; equal && t <= f + window; ++t) {
          const auto ti = static_cast<std::size_t>(t);
          equal = r.log->ball[ti] == log.ball[ti];
          for (std::size_t k = 0; equal && k < robots; ++k)
            equal = r.log->robots[ti * robots + k].position == log.robots[ti * robots + k].position;
        }
        std::lock_guard lock(mutex);
        ++checked;
        if (!equal) ++mismatches;
      }
    });
    for (std::size_t i = 0; i < cells.size(); ++i) {
      const std::int64_t f = frames[i / candidates.size()];
      const std::array<int, 2> base = game::WindowGoals(log.events, f, f + window);
      csv << g << ',' << f << ',' << candidates[i % candidates.size()].name << ',' << cells[i].robot
          << ',' << base[0] << ',' << base[1] << ',' << cells[i].goals[0] << ','
          << cells[i].goals[1] << ',' << cells[i].fired << '\n';
    }
    csv.flush();
    games_csv << g << ',' << played.goals[0] << ',' << played.goals[1] << ',' << frames.size()
              << '\n';
    games_csv.flush();
    std::printf("game %d: R %d : %d O, %zu branched frames before %s's goals\n", g, played.goals[0],
                played.goals[1], frames.size(), o.before.c_str());
    if (o.check)
      std::printf("  check so far: %ld of %ld branches with R's own play differ\n", mismatches,
                  checked);
    std::fflush(stdout);
  }
  std::printf("games %d: R %ld : %ld O (O's goals a game %.3f)\n", o.games, goals[0], goals[1],
              static_cast<double>(goals[1]) / o.games);
  if (o.check)
    std::printf("check: %ld of %ld branches with R's own play differ from the log\n", mismatches,
                checked);
  return mismatches == 0 ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"leverage_lab: candidate interventions branched before O's goals"};
  Options o;
  app.add_option("--games", o.games, "Training games (game::TrainingGame)");
  app.add_option("--first-game", o.first_game, "Index of the first game of the seed");
  app.add_option("--minutes", o.minutes, "Minutes a game (the recipe's 5)");
  app.add_option("--seed", o.seed, "Training seed (as soty-record sim --seed)");
  app.add_option("--field", o.field, "mirosot96 or vss3v3");
  app.add_option("--team-size", o.team_size, "Robots a team: 1 or 3 (baseline teams)");
  app.add_option("--position-noise", o.position_noise, "Camera noise (m)");
  app.add_option("--heading-noise", o.heading_noise, "Camera noise (rad)");
  app.add_option("--stride", o.stride, "Frames between branched frames");
  app.add_option("--hold", o.hold, "Seconds a candidate plays");
  app.add_option("--horizon", o.horizon, "Seconds after the branch over which goals count");
  app.add_option("--placebo", o.placebo, "Frames of the placebo's sweep");
  app.add_option("--candidates", o.candidates, "Comma-separated candidates (default: all)");
  app.add_option("--threads", o.threads, "Worker threads");
  app.add_flag("--check", o.check, "Also branch with R's own play: must equal the log");
  app.add_option("--before", o.before, "Branch before O's goals (O, the leverage) or R's (R)");
  app.add_option("--out", o.out, "Output CSV");
  CLI11_PARSE(app, argc, argv);
  try {
    return Run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "leverage_lab: %s\n", e.what());
    return 2;
  }
}

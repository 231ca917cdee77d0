// Uses an installed soty for real: plays a short simulated game into an HDF5 log, reads the
// log back, and computes R's ten situation variables on its last frame. Exit 0 when the log
// reads back as played; argv[1] is a folder for the log.
#include <cmath>
#include <cstdio>
#include <string>

#include "soty/core/version.hpp"
#include "soty/features/situation.hpp"
#include "soty/game/match.hpp"
#include "soty/io/gamelog.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer OUT_DIR\n");
    return 2;
  }
  soty::game::GameConfig config;
  config.referee.duration = 20.0;  // seconds of game time
  config.seed = 7;
  config.record_path = std::string(argv[1]) + "/game.h5";
  config.overwrite = true;
  const soty::game::GameResult result = soty::game::RunGame(config);

  const soty::io::GameLog log = soty::io::ReadGameLog(config.record_path);
  const auto n = static_cast<std::int64_t>(log.time.size());
  if (n != result.frames || n < 2) {
    std::fprintf(stderr, "log has %lld frames, the game played %lld\n",
                 static_cast<long long>(n), static_cast<long long>(result.frames));
    return 1;
  }
  const std::size_t k = log.robots.size() / log.time.size();  // robots per frame
  const std::size_t last = static_cast<std::size_t>(n - 1);
  soty::Scene scene;
  scene.ball = log.ball[last];
  scene.home = log.robots[last * k];
  scene.opponent = log.robots[last * k + 1];
  const soty::SituationVector s =
      soty::ComputeSituation(config.world.field, soty::Side::kNegX, scene);
  std::printf("soty %s: %lld frames, goals %d:%d, content hash %016llx\n", soty::kVersion,
              static_cast<long long>(n), result.goals[0], result.goals[1],
              static_cast<unsigned long long>(soty::game::ContentHash(log)));
  for (int i = 0; i < soty::kNumSituationVariables; ++i) {
    std::printf("  %-8s %9.4f %s\n", std::string(soty::kSituationNames[i]).c_str(), s[i],
                std::string(soty::kSituationUnits[i]).c_str());
    if (!std::isfinite(s[i])) return 1;
  }
  return 0;
}

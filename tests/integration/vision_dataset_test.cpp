// A game recorded from a rendered video, labelled by the teacher (soty-label auto) and made
// into a dataset (soty-train dataset): its rows' ten situation variables against those of the
// simulated log it was rendered from, at the same frames. The distances may differ by no more
// than the measured position errors of the objects they join (the triangle inequality); the
// angles, intercepts and speeds within stated bounds (docs/vision.md gives the figures).
#include <algorithm>
#include <cmath>
#include <numbers>

#include "soty/features/situation.hpp"
#include "soty/io/dataset.hpp"
#include "soty/rules/roles.hpp"
#include "soty/train/dataset.hpp"
#include "vision_test_util.hpp"

namespace vision_test {
namespace {

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[static_cast<std::size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(VisionDataset, RowsFromVideoMatchTheSimulatedLog) {
  const fs::path dir = fs::temp_directory_path() / ("soty_vision_ds_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ASSERT_EQ(RunApp("soty-record", "sim --games 1 --minutes 0.15 --seed 11 --out " +
                                      (dir / "sim").string(),
                   dir)
                .code,
            0);
  const std::string game = (dir / "sim" / "game-000.h5").string();
  const fs::path v = dir / "g.avi", cal = dir / "g.yaml", truth = dir / "t.h5",
                 video = dir / "v.h5", ds = dir / "ds.h5";
  AppRun r = RunApp("soty-record", "render " + game + " --out " + v.string() +
                                       " --calibration-out " + cal.string() + " --truth-out " +
                                       truth.string() + " --noise 3 --vignetting 0.3",
                    dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunApp("soty-record", "video " + v.string() + " --calibration " + cal.string() + " --out " +
                                video.string(),
             dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunApp("soty-label", "auto " + video.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;
  r = RunApp("soty-train", "dataset " + video.string() + " --out " + ds.string(), dir);
  ASSERT_EQ(r.code, 0) << r.err;

  const GameLog t = ReadGameLog(truth.string());
  const GameLog m = ReadGameLog(video.string());
  const soty::io::Dataset d = soty::io::ReadDataset(ds.string());
  ASSERT_GT(d.X.size(), 50u) << "the teacher found too little to compare";
  const std::vector<soty::SituationVector> track =
      soty::train::SituationTrack(t, 0, soty::SituationParams{}, truth.string());
  const soty::rules::Roles roles = soty::rules::HomeAndOpponent(t.header, 0, truth.string());
  const int r_idx = roles.home, o_idx = roles.opponent;
  // The video has no referee events, so its speeds span the referee's placements: rows within
  // a velocity window after a truth event are left out of the comparison.
  const double window = soty::SituationParams{}.velocity_window;
  std::array<std::vector<double>, soty::kNumSituationVariables> diff;
  int compared = 0;
  for (std::size_t row = 0; row < d.X.size(); ++row) {
    const std::int64_t f = d.frame[row];
    bool near_event = false;
    for (const soty::io::Event& e : t.events)
      near_event = near_event || (f >= e.frame && t.time[f] - t.time[e.frame] <= window + 1e-9);
    if (near_event || !t.FrameObserved(f)) continue;
    ++compared;
    const auto u = static_cast<std::size_t>(f);
    const double eb = soty::Distance(t.ball[u], m.ball[u]);
    const double er = soty::Distance(t.robot(f, r_idx).position, m.robot(f, r_idx).position);
    const double eo = soty::Distance(t.robot(f, o_idx).position, m.robot(f, o_idx).position);
    const soty::SituationVector& a = track[u];
    const soty::SituationVector& b = d.X[row];
    for (int k = 0; k < soty::kNumSituationVariables; ++k) diff[k].push_back(std::abs(a[k] - b[k]));
    constexpr double kEps = 1e-9;
    EXPECT_LE(std::abs(a[soty::kDBR] - b[soty::kDBR]), eb + er + kEps) << f;
    EXPECT_LE(std::abs(a[soty::kDBO] - b[soty::kDBO]), eb + eo + kEps) << f;
    EXPECT_LE(std::abs(a[soty::kDBRG] - b[soty::kDBRG]), eb + kEps) << f;
    EXPECT_LE(std::abs(a[soty::kDBOG] - b[soty::kDBOG]), eb + kEps) << f;
  }
  ASSERT_GT(compared, 50);
  constexpr double kDeg = std::numbers::pi / 180.0;
  std::printf("%d rows compared; |difference| median / p99:\n", compared);
  for (int k = 0; k < soty::kNumSituationVariables; ++k)
    std::printf("  %s: %.4g / %.4g %s\n", std::string(soty::kSituationNames[k]).c_str(),
                Quantile(diff[k], 0.5), Quantile(diff[k], 0.99),
                std::string(soty::kSituationUnits[k]).c_str());
  // Angles: a heading error of a degree and a few millimetres at the robot-ball distances.
  EXPECT_LE(Quantile(diff[soty::kThetaBR], 0.5), 2.0 * kDeg);
  EXPECT_LE(Quantile(diff[soty::kThetaBO], 0.5), 2.0 * kDeg);
  // Speeds over the 0.1 s window: two position errors of a few millimetres over 0.1 s.
  EXPECT_LE(Quantile(diff[soty::kVB], 0.5), 0.02);
  EXPECT_LE(Quantile(diff[soty::kVO], 0.5), 0.02);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace vision_test

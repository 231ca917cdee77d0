// The training rows of a latency game (soty-train dataset --vision-latency, --predict,
// rules::HostView) are the variables R's agent acted on in the game: the situation vectors its
// intervention module computed live, frame by frame, appear in the dataset's track of the log,
// in order, and not in the track of the log's on-time frames.
#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "soty/game/match.hpp"
#include "soty/rules/teacher.hpp"
#include "soty/train/dataset.hpp"

namespace soty {
namespace {

struct Seen {
  std::vector<SituationVector> vectors;  // what R's intervention module computed, per call
};

game::GameResult PlayLate(bool predict, std::shared_ptr<Seen> seen) {
  game::GameConfig c;
  c.seed = 7;
  c.referee.duration = 40.0;
  c.keep_log = true;
  game::Conditions conditions;
  conditions.sensing.vision_latency = 0.05;
  conditions.predict = predict;
  conditions.Apply(&c);
  // Never intervenes: the plain ASM, watched.
  c.policy = [seen](const Scene&, const SituationVector& v) {
    seen->vectors.push_back(v);
    return std::array<double, 2>{0.0, 0.0};
  };
  c.policy_name = "watch";
  return game::RunGame(c);
}

bool Same(const SituationVector& a, const SituationVector& b) {
  for (std::size_t j = 0; j < a.size(); ++j)
    if (!(std::abs(a[j] - b[j]) <= 1e-9)) return false;
  return true;
}

// The fraction of `live` found in `track` in order (each after the last one found).
double FoundInOrder(const std::vector<SituationVector>& live,
                    const std::vector<SituationVector>& track) {
  std::size_t next = 0, found = 0;
  for (const SituationVector& v : live) {
    for (std::size_t f = next; f < track.size(); ++f) {
      if (Same(v, track[f])) {
        ++found;
        next = f + 1;
        break;
      }
    }
  }
  return static_cast<double>(found) / static_cast<double>(live.size());
}

void ExpectRowsAreWhatTheAgentSaw(bool predict) {
  auto seen = std::make_shared<Seen>();
  const game::GameResult r = PlayLate(predict, seen);
  ASSERT_TRUE(r.log.has_value());
  ASSERT_GT(seen->vectors.size(), 1000u);
  rules::HostView view;
  view.vision_latency = 0.05;
  view.predict = predict;
  const SituationParams params;  // the agent's at the default camera's 2 mm
  const auto host = train::SituationTrack(*r.log, 0, params, "game", view);
  const auto on_time = train::SituationTrack(*r.log, 0, params, "game");
  // All but the first frames after each restart of play (the agent's velocity window
  // restarts when play resumes, the log's at the placement).
  EXPECT_GT(FoundInOrder(seen->vectors, host), 0.99);
  if (predict) {
    // Moved forward by 50 ms, the agent's variables are not the camera's.
    EXPECT_LT(FoundInOrder(seen->vectors, on_time), 0.05);
  } else {
    // Without prediction they are the camera's, 3 frames late.
    int late = 0, checked = 0;
    for (std::size_t f = 3; f < host.size(); ++f, ++checked) late += Same(host[f], on_time[f - 3]);
    EXPECT_EQ(late, checked);
  }
}

TEST(HostViewDataset, RowsAreTheLateFramesTheAgentActedOn) {
  ExpectRowsAreWhatTheAgentSaw(false);
}

TEST(HostViewDataset, RowsAreTheFramesTheAgentPredicted) {
  ExpectRowsAreWhatTheAgentSaw(true);
}

TEST(HostViewDataset, TheDatasetNamesTheViewAndTheDefaultKeepsItsName) {
  auto seen = std::make_shared<Seen>();
  game::GameResult r = PlayLate(false, seen);
  std::vector<train::LabelledLog> logs(1);
  logs[0].path = "game.h5";
  logs[0].log = std::move(*r.log);
  logs[0].labels = rules::TeachLabels(logs[0].log, 0, 1);
  train::DatasetOptions o;
  const io::Dataset on_time = train::BuildDataset(logs, o);
  EXPECT_EQ(on_time.notes.find("vision_latency"), std::string::npos);
  o.host_view.vision_latency = 0.05;
  const io::Dataset late = train::BuildDataset(logs, o);
  EXPECT_NE(late.notes.find("vision_latency=0.05"), std::string::npos);
  EXPECT_NE(late.uuid, on_time.uuid);
  EXPECT_EQ(late.frame, on_time.frame);  // the same frames and labels, other variables
  EXPECT_EQ(late.y, on_time.y);
  EXPECT_NE(late.X, on_time.X);
  o.host_view.vision_latency = -0.1;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("`vision_latency`"), std::string::npos);
}

}  // namespace
}  // namespace soty

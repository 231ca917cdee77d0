// LiveStrategyController: the operator's strategy key at the replay window (soty/view/live.hpp).
#include "soty/view/live.hpp"

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include <opencv2/highgui.hpp>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "soty/io/files.hpp"
#include "soty/view/figures.hpp"

namespace soty::view {

namespace {

double WallSeconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

std::vector<ScriptedKey> ParseScriptedKeys(const std::string& text, const std::string& path) {
  std::vector<ScriptedKey> keys;
  std::istringstream in(text);
  int line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream fields(line);
    long long frame = -1;
    std::string key, extra;
    fields >> frame >> key >> extra;
    const std::string where = "line " + std::to_string(line_no);
    if (fields.fail() && !fields.eof()) frame = -1;
    if (frame < 0 || key.size() != 1 || !extra.empty() || key[0] < 33 || key[0] > 126)
      throw DataError(path, where, "'" + line + "' is not FRAME KEY (a frame >= 0, one character)");
    if (!keys.empty() && frame < keys.back().frame)
      throw DataError(path, where, "frame " + std::to_string(frame) + " is before the line above's");
    keys.push_back({frame, key[0]});
  }
  return keys;
}

std::vector<ScriptedKey> ReadScriptedKeys(const std::string& path) {
  io::RequireInputFile(path, "key file");
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw DataError(path, "", "cannot be read");
  return ParseScriptedKeys(text.str(), path);
}

LiveStrategyController::LiveStrategyController(std::unique_ptr<team::ZoneController> inner,
                                               team::StrategyBook book, io::GameLogHeader header,
                                               LiveViewOptions options, LiveReport* report)
    : inner_(std::move(inner)),
      book_(std::move(book)),
      options_(std::move(options)),
      report_(report) {
  std::string why;
  if (!inner_) throw UsageError("live view: no controller to wrap");
  if (!(options_.speed > 0.0)) throw UsageError("`speed` must be positive");
  if (!options_.view.IsValid(&why)) throw UsageError("view: " + why);
  if (book_.strategies.empty()) throw UsageError("live view: no strategies to switch between");
  if (options_.window) {
    if (!HaveDisplay())
      throw UsageError("`view` needs a display ($DISPLAY is not set)");
    cv::namedWindow(options_.title, cv::WINDOW_AUTOSIZE | cv::WINDOW_GUI_NORMAL);
  }
  log_.header = std::move(header);
}

LiveStrategyController::~LiveStrategyController() {
  if (options_.window && !closed_) {
    try {
      cv::destroyWindow(options_.title);
      cv::waitKey(1);
    } catch (const cv::Exception&) {
      // Closing a window that the user already closed: nothing to do.
    }
  }
}

std::vector<agent::Decision> LiveStrategyController::Step(const team::TeamObservation& o) {
  // The frame so far, for drawing (the wrapped team is team 0, the other team 1).
  log_.time.push_back(o.time);
  log_.ball.push_back(o.ball);
  const std::size_t k = log_.header.robot_team.size();
  for (std::size_t i = 0; i < k; ++i) {
    const std::size_t own = o.own.size();
    log_.robots.push_back(i < own ? o.own[i]
                          : i - own < o.opponents.size() ? o.opponents[i - own]
                                                         : Pose{});
    log_.action.push_back(-1);
  }

  std::vector<int> pressed;
  while (next_key_ < options_.keys.size() && options_.keys[next_key_].frame <= frame_)
    pressed.push_back(options_.keys[next_key_++].key);
  if (options_.window && !closed_) {
    const std::int64_t i = log_.num_frames() - 1;
    cv::imshow(options_.title, RenderStatusFrame(log_, i, options_.view));
    if (frame_ == 0) {
      wall_start_ = WallSeconds();
      game_start_ = o.time;
    }
    // Paced at `speed` times real time: wait until this frame is due.
    const double due = wall_start_ + (o.time - game_start_) / options_.speed;
    const double wait = due - WallSeconds();
    if (wait > 0) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
    const int key = cv::waitKey(1);
    if (key == 'q' || key == 27) {
      closed_ = true;
      cv::destroyWindow(options_.title);
      LogInfo("live view: window closed at frame " + std::to_string(frame_) +
              "; the game plays on");
    } else if (key >= 0) {
      pressed.push_back(key & 0xff);
    }
  }
  for (int key : pressed) {
    if (key != kStrategyKey) continue;
    const std::string from = inner_->strategy().name;
    std::size_t next = 0;
    for (std::size_t s = 0; s < book_.strategies.size(); ++s)
      if (book_.strategies[s].name == from) next = (s + 1) % book_.strategies.size();
    inner_->SetStrategy(book_.strategies[next]);
    switches_.push_back({frame_, from, inner_->strategy().name});
    if (report_) report_->switches.push_back(switches_.back());
    LogInfo("live view: key s at frame " + std::to_string(frame_) + " (t = " +
            std::to_string(o.time) + " s): R plays " + inner_->strategy().name +
            " (was " + from + ")");
  }
  ++frame_;
  return inner_->Step(o);
}

void LiveStrategyController::Reset() {
  inner_->Reset();
}

}  // namespace soty::view

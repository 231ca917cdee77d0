// The detector's speed on one core, beside a plain OpenCV baseline on the same frames
// (cvtColor to HSV, inRange per colour class, findContours and moments per mask): rendered
// frames of a simulated game (vignetting 0.4, gradient 0.2, flicker 0.15, noise 4, motion blur
// 8 ms, lossless) at 640x480 and 1280x720. Goal: <= 2 ms and <= 5 ms per frame. The ratio is
// baseline time / detector time. Run: build/bin/vision_bench. Results: docs/vision.md, README.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "soty/game/match.hpp"
#include "soty/vision/detector.hpp"
#include "soty/vision/render.hpp"

namespace {

namespace fs = std::filesystem;

struct Clip {
  soty::vision::Calibration cal;
  std::vector<cv::Mat> frames;
};

// 60 rendered frames (one second of a game) at width x height, cached per size.
const Clip& Frames(int width, int height) {
  static std::map<int, Clip> cache;
  Clip& c = cache[width];
  if (!c.frames.empty()) return c;
  cv::setNumThreads(0);  // one core for OpenCV too
  soty::game::GameConfig g = soty::game::TrainingGame(soty::FieldGeometry{}, 2026, 0, 4.0);
  g.keep_log = true;
  const soty::io::GameLog log = *soty::game::RunGame(g).log;
  soty::vision::RenderOptions o;
  o.width = width;
  o.height = height;
  o.vignetting = 0.4;
  o.gradient = 0.2;
  o.flicker = 0.15;
  o.noise = 4;
  o.exposure = 0.008;
  o.codec = "ffv1";
  o.start = 2.0;
  o.duration = 1.0;
  o.overwrite = true;
  const fs::path dir = fs::temp_directory_path() / "soty_vision_bench";
  fs::create_directories(dir);
  const std::string video = (dir / ("clip" + std::to_string(width) + ".avi")).string();
  c.cal = soty::vision::RenderVideo(log, video, o).calibration;
  cv::VideoCapture cap(video, cv::CAP_FFMPEG);
  cv::Mat f;
  while (cap.read(f)) c.frames.push_back(f.clone());
  return c;
}

void BM_Detector(benchmark::State& state) {
  const Clip& clip = Frames(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  soty::vision::Detector d(clip.cal);
  std::size_t i = 0;
  double t = 0.0;
  int found = 0;
  for (auto _ : state) {
    const soty::vision::FrameObservation o = d.Process(clip.frames[i], t);
    found += o.ball_observed ? 1 : 0;
    benchmark::DoNotOptimize(o);
    i = (i + 1) % clip.frames.size();
    t += 1.0 / 60.0;
  }
  state.counters["ball_found"] = static_cast<double>(found) / static_cast<double>(state.iterations());
}

// The plain OpenCV way: HSV, one inRange mask per class, contours and their centroids.
void BM_OpenCvBaseline(benchmark::State& state) {
  const Clip& clip = Frames(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  std::vector<std::pair<cv::Scalar, cv::Scalar>> ranges;
  for (const soty::vision::ColourClass& c : clip.cal.classes) {
    cv::Mat px(1, 1, CV_8UC3, cv::Scalar(c.rgb[2], c.rgb[1], c.rgb[0])), hsv;
    cv::cvtColor(px, hsv, cv::COLOR_BGR2HSV);
    const double h = hsv.at<cv::Vec3b>(0, 0)[0];
    ranges.push_back({cv::Scalar(std::max(0.0, h - 8), 80, 30), cv::Scalar(std::min(180.0, h + 8), 255, 255)});
  }
  std::size_t i = 0;
  cv::Mat hsv, mask;
  std::vector<std::vector<cv::Point>> contours;
  for (auto _ : state) {
    cv::cvtColor(clip.frames[i], hsv, cv::COLOR_BGR2HSV);
    double sx = 0.0;
    for (const auto& [lo, hi] : ranges) {
      cv::inRange(hsv, lo, hi, mask);
      cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      for (const auto& ct : contours) {
        const cv::Moments m = cv::moments(ct);
        if (m.m00 > 4) sx += m.m10 / m.m00;
      }
    }
    benchmark::DoNotOptimize(sx);
    i = (i + 1) % clip.frames.size();
  }
}

}  // namespace

BENCHMARK(BM_Detector)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OpenCvBaseline)->Args({640, 480})->Args({1280, 720})->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();

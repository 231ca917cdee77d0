#include "soty/vision/source.hpp"

#include <time.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <optional>

#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>

#include "soty/core/error.hpp"
#include "soty/core/log.hpp"
#include "vision/quiet_decoder.hpp"

namespace soty::vision {
namespace {

double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

constexpr int kMaxFrameWarnings = 10;

// Why a frame gave nothing: the tracker, or no blob that made an object.
std::string NothingFoundWhy(const FrameObservation& o) {
  const std::string blobs = std::to_string(o.blobs) + " candidate blob" + (o.blobs == 1 ? "" : "s");
  if (o.gated > 0)
    return ": the tracker rejected the candidates of " + std::to_string(o.gated) + " object" +
           (o.gated == 1 ? "" : "s") +
           " (more than one each, all outside the gate around the track's prediction; " + blobs +
           ")";
  return " (" + blobs + ", none of them making the ball or a robot)";
}

}  // namespace

void QuietVideoDecoder() {
  static const bool done = [] { return ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", 0) == 0; }();
  (void)done;
}

bool SourceOptions::IsValid(std::string* why) const {
  auto fail = [&](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (video.empty() && camera < 0) return fail("give " + video_flag + " or " + camera_flag + " N");
  if (!video.empty() && camera >= 0)
    return fail("give " + video_flag + " or " + camera_flag + " N, not both");
  if (calibration.empty()) return fail(calibration_flag + ": required");
  std::string w;
  if (!detector.IsValid(&w)) return fail("detector: " + w);
  return true;
}

struct ObservationSource::Impl {
  SourceOptions o;
  Calibration cal;
  std::string name;
  cv::VideoCapture cap;
  std::optional<Detector> detector;
  cv::Mat frame;
  int width = 0, height = 0;
  double period = 1.0 / 30.0;
  std::int64_t total = 0;
  std::int64_t frames = 0, empty = 0;
  double cpu = 0.0;
  double last_time = -1.0;
  bool warned_time = false, reported = false;
  std::chrono::steady_clock::time_point clock0, grabbed;

  void ReportEmpty() {
    if (reported) return;
    reported = true;
    if (frames == 0) LogWarn(name + ": no frame could be read");
    if (empty > kMaxFrameWarnings)
      LogWarn(name + ": nothing found in " + std::to_string(empty) + " of " +
              std::to_string(frames) + " frames");
  }
};

ObservationSource::ObservationSource(const SourceOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.o = options;
  std::string why;
  if (!options.IsValid(&why)) throw UsageError(why);
  m.cal = ReadCalibration(options.calibration);
  const bool live = options.video.empty();
  m.name = live ? "camera " + std::to_string(options.camera) : options.video;
  std::error_code ec;
  if (!live && !std::filesystem::is_regular_file(options.video, ec))
    throw DataError(options.video, "", "no such file");
  QuietVideoDecoder();
  try {
    if (live)
      m.cap.open(options.camera);
    else
      m.cap.open(options.video, cv::CAP_FFMPEG);
  } catch (const cv::Exception& e) {
    throw DataError(m.name, "", std::string("cannot open: ") + e.err);
  }
  if (!m.cap.isOpened())
    throw DataError(m.name, "",
                    live ? "cannot open the camera (no such device, or in use?)"
                         : "cannot open as a video (unknown format?)");
  m.width = static_cast<int>(m.cap.get(cv::CAP_PROP_FRAME_WIDTH));
  m.height = static_cast<int>(m.cap.get(cv::CAP_PROP_FRAME_HEIGHT));
  if (m.width != m.cal.camera.width || m.height != m.cal.camera.height)
    throw DataError(options.calibration, "camera.image_width",
                    "calibration is for " + std::to_string(m.cal.camera.width) + "x" +
                        std::to_string(m.cal.camera.height) + " but " + m.name + " gives " +
                        std::to_string(m.width) + "x" + std::to_string(m.height));
  const double fps = m.cap.get(cv::CAP_PROP_FPS);
  if (fps > 0.0 && fps < 10000.0) m.period = 1.0 / fps;
  if (!live) {
    const double n = m.cap.get(cv::CAP_PROP_FRAME_COUNT);
    if (n > 0 && std::isfinite(n)) m.total = static_cast<std::int64_t>(n);
  }
  m.detector.emplace(m.cal, options.detector, options.calibration);
  m.clock0 = std::chrono::steady_clock::now();
}

ObservationSource::~ObservationSource() {
  if (impl_) impl_->ReportEmpty();
}

bool ObservationSource::Next(FrameObservation* out) {
  Impl& m = *impl_;
  const std::int64_t i = m.frames;
  bool ok = false;
  try {
    ok = m.cap.read(m.frame);
  } catch (const cv::Exception& e) {
    throw DataError(m.name, "frame " + std::to_string(i), std::string("cannot read: ") + e.err);
  }
  m.grabbed = std::chrono::steady_clock::now();
  if (!ok || m.frame.empty()) {
    m.ReportEmpty();
    return false;
  }
  if (m.frame.type() != CV_8UC3 || m.frame.cols != m.width || m.frame.rows != m.height)
    throw DataError(m.name, "frame " + std::to_string(i),
                    "is not an 8-bit colour frame of the video's size");
  // The frame's own time: the video's timestamp, or for a camera the clock at the grab.
  double t = live() ? std::chrono::duration<double>(m.grabbed - m.clock0).count()
                    : m.cap.get(cv::CAP_PROP_POS_MSEC) / 1000.0;
  if (!(std::isfinite(t) && t > m.last_time)) {
    if (!m.warned_time) {
      LogWarn(m.name + ": frame " + std::to_string(i) +
              ": timestamp does not increase; using the frame period from here on");
      m.warned_time = true;
    }
    t = m.last_time + m.period;
  }
  m.last_time = t;
  const double c0 = ThreadCpuSeconds();
  *out = m.detector->Process(m.frame, t);
  m.cpu += ThreadCpuSeconds() - c0;
  ++m.frames;
  bool any = out->ball_observed;
  for (std::uint8_t seen : out->robots_observed) any = any || seen != 0;
  if (!any) {
    ++m.empty;
    if (m.empty <= kMaxFrameWarnings)
      LogWarn(m.name + ": frame " + std::to_string(i) + " (t = " + std::to_string(t) +
              " s): nothing found" + NothingFoundWhy(*out) +
              (m.empty == kMaxFrameWarnings ? "; further such warnings left out" : ""));
  }
  return true;
}

const Calibration& ObservationSource::calibration() const {
  return impl_->cal;
}
const std::string& ObservationSource::name() const {
  return impl_->name;
}
bool ObservationSource::live() const {
  return impl_->o.video.empty();
}
double ObservationSource::frame_period() const {
  return impl_->period;
}
std::int64_t ObservationSource::total_frames() const {
  return impl_->total;
}
std::int64_t ObservationSource::frames() const {
  return impl_->frames;
}
std::int64_t ObservationSource::empty_frames() const {
  return impl_->empty;
}
double ObservationSource::cpu_seconds() const {
  return impl_->cpu;
}
std::chrono::steady_clock::time_point ObservationSource::grabbed() const {
  return impl_->grabbed;
}

}  // namespace soty::vision

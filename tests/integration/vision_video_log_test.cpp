// soty-record video closes its log (an end event: no "recording was cut" when it is read) and
// keeps FFmpeg's own decoder log (`[mjpeg @ 0x...] error ...` for the MJPEG files OpenCV's
// writer makes) off the terminal.
#include "vision_test_util.hpp"

namespace vision_test {
namespace {

TEST_F(Vision, VideoLogIsClosedAndTheDecoderQuiet) {
  const fs::path v = dir_ / "log.avi", cal = dir_ / "log.yaml", out = dir_ / "log.h5";
  AppRun r = RunApp("soty-record",
                    "render " + game_ + " --out " + v.string() + " --calibration-out " +
                        cal.string() + " --duration 1 --codec mjpg --noise 3",
                    dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  // Damaged data in five places, so that the decoder has errors to tell (OPENCV_FFMPEG_LOGLEVEL
  // =16, FFmpeg's error level, shows them).
  {
    std::fstream f(v, std::ios::in | std::ios::out | std::ios::binary);
    const auto n = static_cast<std::streamoff>(fs::file_size(v));
    for (int k = 0; k < 5; ++k) {
      f.seekp(n * (3 + k) / 10);
      for (int i = 0; i < 200; ++i) f.put(static_cast<char>((i * 37) % 256));
    }
  }
  r = RunApp("soty-record",
             "video " + v.string() + " --calibration " + cal.string() + " --out " +
                 (dir_ / "loud.h5").string(),
             dir_, "OPENCV_FFMPEG_LOGLEVEL=16 ");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE((r.out + r.err).find("FFMPEG"), std::string::npos) << r.out << r.err;
  r = RunApp("soty-record",
             "video " + v.string() + " --calibration " + cal.string() + " --out " + out.string(),
             dir_, "env -u OPENCV_FFMPEG_LOGLEVEL ");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("FFMPEG"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("@ 0x"), std::string::npos) << r.err;  // FFmpeg's own `[mjpeg @ 0x...]`
  EXPECT_EQ(r.err.find("overread"), std::string::npos) << r.err;
  EXPECT_EQ(r.err.find("cut"), std::string::npos) << r.err;
  EXPECT_EQ(r.out.find("cut"), std::string::npos) << r.out;
  const GameLog log = ReadGameLog(out.string());
  EXPECT_FALSE(log.cut);
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.back().kind, soty::EventKind::kEnd);
  EXPECT_EQ(log.events.back().frame, log.num_frames() - 1);
  // compare reads it without a warning either.
  r = RunApp("soty-record", "compare " + out.string() + " " + out.string(), dir_);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("cut"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace vision_test

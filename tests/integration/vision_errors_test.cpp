// soty-record video on bad input: exit 2 and the file and field named; a frame where
// nothing is found is a warning and not observed.
#include "vision_test_util.hpp"

namespace vision_test {
namespace {

TEST_F(Vision, VideoErrorsNameTheFileAndExit2) {
  const fs::path cal = dir_ / "e.yaml", v = dir_ / "e.avi";
  ASSERT_EQ(RunApp("soty-record",
                "render " + game_ + " --out " + v.string() + " --calibration-out " + cal.string() +
                    " --duration 0.5 --width 320 --height 240",
                dir_)
                .code,
            0);
  // A video that cannot be opened.
  std::ofstream(dir_ / "junk.avi") << "not a video";
  AppRun r = RunApp("soty-record", "video " + (dir_ / "junk.avi").string() + " --calibration " +
                                    cal.string() + " --out " + (dir_ / "x.h5").string(),
                 dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("junk.avi"), std::string::npos) << r.err;
  // A calibration for another resolution.
  const fs::path cal640 = dir_ / "e640.yaml";
  ASSERT_EQ(RunApp("soty-record", "render " + game_ + " --out " + (dir_ / "e640.avi").string() +
                                   " --calibration-out " + cal640.string() + " --duration 0.2",
                dir_)
                .code,
            0);
  r = RunApp("soty-record", "video " + v.string() + " --calibration " + cal640.string() + " --out " +
                             (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("camera.image_width"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("e640.yaml"), std::string::npos) << r.err;
  // A corrupt YAML.
  std::ofstream(dir_ / "bad.yaml") << "format: [unclosed\n  : : :\n";
  r = RunApp("soty-record", "video " + v.string() + " --calibration " + (dir_ / "bad.yaml").string() +
                             " --out " + (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("bad.yaml"), std::string::npos) << r.err;
  // A missing colour class: the layout's ball colour removed from the classes.
  {
    std::string text;
    {
      std::ifstream in(cal);
      text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    const std::size_t at = text.find("name: orange");
    ASSERT_NE(at, std::string::npos);
    text.replace(at, 12, "name: brown");
    std::ofstream(dir_ / "noball.yaml") << text;
  }
  r = RunApp("soty-record", "video " + v.string() + " --calibration " +
                             (dir_ / "noball.yaml").string() + " --out " + (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("layout.ball_colour"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("orange"), std::string::npos) << r.err;
  // A camera that cannot be opened.
  r = RunApp("soty-record", "video --camera 97 --calibration " + cal.string() + " --out " +
                             (dir_ / "x.h5").string(),
          dir_);
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("camera 97"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir_ / "x.h5"));
}

TEST_F(Vision, FramesWithNothingFoundAreWarningsAndNotObserved) {
  // A video of an empty, dark field: every frame is a warning, the log says not observed.
  const fs::path cal = dir_ / "dark.yaml", v = dir_ / "dark.avi", out = dir_ / "dark.h5";
  ASSERT_EQ(RunApp("soty-record", "render " + game_ + " --out " + v.string() +
                                   " --calibration-out " + cal.string() + " --duration 0.3",
                dir_)
                .code,
            0);
  // Every class needs more light than a frame can have.
  std::string text;
  {
    std::ifstream in(cal);
    text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  for (std::size_t at = 0; (at = text.find("min_brightness: ", at)) != std::string::npos;) {
    const std::size_t end = text.find('\n', at);
    text.replace(at, end - at, "min_brightness: 254.");
    at += 10;
  }
  std::ofstream(cal) << text;
  const AppRun r = RunApp("soty-record", "video " + v.string() + " --calibration " + cal.string() +
                                          " --out " + out.string(),
                       dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: "), std::string::npos);
  EXPECT_NE(r.err.find("nothing found"), std::string::npos) << r.err;
  const GameLog m = ReadGameLog(out.string());
  ASSERT_GT(m.num_frames(), 0);
  for (std::int64_t i = 0; i < m.num_frames(); ++i) {
    EXPECT_FALSE(m.BallObserved(i));
    EXPECT_FALSE(m.RobotObserved(i, 0));
  }
}

}  // namespace
}  // namespace vision_test

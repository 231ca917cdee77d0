#include "soty/vision/calibration.hpp"


#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include <unistd.h>

#include "soty/core/error.hpp"
#include "soty/io/gamelog.hpp"
#include "soty/vision/detector.hpp"
#include "soty/vision/render.hpp"

namespace soty::vision {
namespace {

namespace fs = std::filesystem;

class CalibrationFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("soty_calibration_test_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    io::GameLogHeader h;
    h.robot_team = {0, 1};
    h.robot_id = {0, 0};
    RenderOptions o;
    o.tilt_deg = 15;
    o.k1 = -0.1;
    cal_ = RenderCalibration(h, o);
    path_ = (dir_ / "cal.yaml").string();
    WriteCalibration(path_, cal_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Text() const {
    std::ifstream in(path_);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  }
  void Replace(const std::string& from, const std::string& to) {
    std::string t = Text();
    const std::size_t at = t.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    t.replace(at, from.size(), to);
    std::ofstream(path_) << t;
  }
  void ExpectError(const std::string& field, const std::string& fragment) {
    try {
      ReadCalibration(path_);
      FAIL() << "no error";
    } catch (const DataError& e) {
      EXPECT_EQ(e.file(), path_);
      EXPECT_EQ(e.field(), field) << e.what();
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  fs::path dir_;
  Calibration cal_;
  std::string path_;
};

TEST_F(CalibrationFile, RoundTrip) {
  const Calibration c = ReadCalibration(path_);
  EXPECT_EQ(c.classes, cal_.classes);
  EXPECT_EQ(c.layout, cal_.layout);
  EXPECT_EQ(c.field, cal_.field);
  EXPECT_EQ(c.robot_team, cal_.robot_team);
  EXPECT_EQ(c.robot_id, cal_.robot_id);
  EXPECT_EQ(c.team_sides, cal_.team_sides);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(c.camera.rotation[i], cal_.camera.rotation[i], 1e-12);
  EXPECT_NEAR(c.camera.fx, cal_.camera.fx, 1e-9);
  EXPECT_NEAR(c.camera.dist[0], -0.1, 1e-12);
}

TEST_F(CalibrationFile, RefusesToOverwrite) {
  EXPECT_THROW(WriteCalibration(path_, cal_), DataError);
  EXPECT_NO_THROW(WriteCalibration(path_, cal_, true));
}

TEST_F(CalibrationFile, MissingFieldIsNamed) {
  Replace("fy:", "fz:");
  ExpectError("camera.fy", "missing");
}

TEST_F(CalibrationFile, WrongTypeIsNamed) {
  Replace("patch_size: ", "patch_size: big #");
  ExpectError("layout.patch_size", "not a number");
}

TEST_F(CalibrationFile, MissingColourClassIsNamed) {
  Replace("name: pink", "name: rose");
  // Only robots of id 0 here, so pink (id 1) is not needed; the ball's colour is.
  EXPECT_NO_THROW(ReadCalibration(path_));
  Replace("name: orange", "name: brown");
  ExpectError("layout.ball_colour", "no colour class named 'orange'");
}

TEST_F(CalibrationFile, CorruptYamlIsAnError) {
  std::ofstream(path_) << "%YAML:1.0\n---\nformat: [\"soty.calibration\"\n camera: {{{\n";
  try {
    ReadCalibration(path_);
    FAIL();
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path_);
  }
  std::ofstream(path_) << "";
  EXPECT_THROW(ReadCalibration(path_), DataError);
  EXPECT_THROW(ReadCalibration((dir_ / "none.yaml").string()), DataError);
}

TEST_F(CalibrationFile, TruncatedYamlNamesTheLine) {
  // The file cut in the middle of a key: the parser's line is the field named.
  std::string t = Text();
  const std::size_t at = t.find("fx:");
  ASSERT_NE(at, std::string::npos);
  std::ofstream(path_) << t.substr(0, at + 1);
  try {
    ReadCalibration(path_);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path_);
    EXPECT_EQ(e.field().rfind("line ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find("not valid YAML"), std::string::npos) << e.what();
  }
}

// The in-memory reader (the fuzz harness's entry) reads what the file reader reads and names
// the given name in its refusals.
TEST_F(CalibrationFile, TextReaderAgreesWithTheFileReader) {
  const Calibration a = ReadCalibration(path_);
  const Calibration b = ReadCalibrationText(Text(), "mem.yaml");
  EXPECT_EQ(a.classes, b.classes);
  EXPECT_EQ(a.layout, b.layout);
  EXPECT_EQ(a.field, b.field);
  EXPECT_EQ(a.camera.rotation, b.camera.rotation);
  EXPECT_EQ(a.camera.fx, b.camera.fx);
  std::string t = Text();
  t.replace(t.find("fy:"), 3, "fz:");
  try {
    ReadCalibrationText(t, "mem.yaml");
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), "mem.yaml");
    EXPECT_EQ(e.field(), "camera.fy") << e.what();
  }
  for (const std::string& bad : std::vector<std::string>{std::string(), std::string("%YAML:1.0\n---\na: [\n"),
                                std::string("format: x\0y", 12)}) {
    EXPECT_THROW(ReadCalibrationText(bad, "mem.yaml"), DataError) << bad;
  }
}

// fuzz/calibration_fuzz.cpp found a file on which OpenCV's parser throws std::length_error:
// both readers refuse it as a DataError naming the file.
TEST(CalibrationFuzzFinding, LengthErrorInTheParserIsARefusal) {
  const std::string path = std::string(SOTY_SOURCE_DIR) + "/tests/vision/data/fuzz-length-error.yaml";
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  try {
    ReadCalibration(path);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path);
  }
  EXPECT_THROW(ReadCalibrationText(text, "mem.yaml"), DataError);
}

// fuzz/calibration_fuzz.cpp found a 50-byte file on which OpenCV 4.6's parser never returns
// (a top-level line that starts with '-' after the first collection ended early). The reader
// checks the text's outline first and refuses it, naming the line. alarm() turns a hang
// (a regression) into a failed test instead of a stuck CI job.
TEST(CalibrationFuzzFinding, TextsThatHangOpenCvAreRefusedFirst) {
  const std::string path = std::string(SOTY_SOURCE_DIR) + "/tests/vision/data/fuzz-opencv-hang.yaml";
  std::ifstream in(path, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_FALSE(text.empty());
  alarm(60);
  try {
    ReadCalibration(path);
    FAIL() << "no error";
  } catch (const DataError& e) {
    EXPECT_EQ(e.file(), path);
    EXPECT_EQ(e.field(), "line 5") << e.what();
  }
  struct Case {
    std::string text;
    std::string field;
  };
  // Each of these hangs libopencv_core 4.6 when given to cv::FileStorage as it is (checked by
  // hand with a bare cv::FileStorage::open under `timeout 1`); the last two are top levels a
  // calibration file cannot have, refused by the same check.
  const std::vector<Case> cases = {
      {"%YAML:1.0\n i: N\nr: -\n ", "line 3"},       // the finding, reduced
      {"%YAML:1.0\n  a: 1\nb: -\n\n", "line 3"},      // a key less indented than the first
      {"%YAML:1.0\na: 1\n...\n-\n", "line 4"},       // a '-' after the document's end
      {"%YAML:1.0\na: 1\n...-\n\n", "line 3"},       // the same on the '...' line
      {"%YAML:1.0\n- a\n...-\n\n", "line 2"},        // a sequence as the top level
      {"%YAML:1.0\n{a: 1}\n- \n", "line 2"},          // a flow map as the top level
      {"%YAML:1.0\n---\na: 1\n---\n-\n", "line 4"},  // a second document
  };
  for (const Case& c : cases) {
    try {
      ReadCalibrationText(c.text, "mem.yaml");
      ADD_FAILURE() << "no error for " << c.text;
    } catch (const DataError& e) {
      EXPECT_EQ(e.field(), c.field) << c.text << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find("YAML"), std::string::npos) << e.what();
    }
  }
  alarm(0);
}

// What the outline check lets through is still read as before: comments, blank lines, a
// closing '...', CRLF line ends and a document at any indentation.
TEST_F(CalibrationFile, OutlineCheckKeepsValidFiles) {
  const Calibration a = ReadCalibrationText(Text(), "mem.yaml");
  std::string crlf;
  for (char ch : Text()) {
    if (ch == '\n') crlf += '\r';
    crlf += ch;
  }
  std::string commented = Text();
  commented.insert(commented.find('\n') + 1, "# a comment\n\n");  // after %YAML:1.0
  commented += "\n# end\n...\n\n# after\n";
  for (const std::string& t : {commented, crlf}) {
    const Calibration b = ReadCalibrationText(t, "mem.yaml");
    EXPECT_EQ(a.classes, b.classes);
    EXPECT_EQ(a.field, b.field);
    EXPECT_EQ(a.camera.fx, b.camera.fx);
  }
}

TEST_F(CalibrationFile, WrongFormatOrVersion) {
  Replace("format: \"soty.calibration\"", "format: other");
  ExpectError("format", "soty.calibration");
}

TEST(CalibrationTest, DefaultClassesAreDistinctUnderTheirOwnRule) {
  const std::vector<ColourClass> c = DefaultColourClasses();
  for (std::size_t i = 0; i < c.size(); ++i) {
    // Each reference colour, and its half-lit version, falls in its own class.
    for (double s : {1.0, 0.5})
      EXPECT_EQ(static_cast<int>(
                    ColourLut::ClassOf(c, s * c[i].rgb[0], s * c[i].rgb[1], s * c[i].rgb[2])),
                static_cast<int>(i) + 1)
          << c[i].name << " at " << s;
  }
  // Carpet, white lines and grey robot sides are no class.
  EXPECT_EQ(ColourLut::ClassOf(c, 22, 22, 22), 0);
  EXPECT_EQ(ColourLut::ClassOf(c, 200, 200, 200), 0);
  EXPECT_EQ(ColourLut::ClassOf(c, 55, 55, 55), 0);
}

}  // namespace
}  // namespace soty::vision

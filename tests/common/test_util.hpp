#pragma once
// Helpers every test may use (header-only): a scratch folder per test, reading and writing a
// file's bytes, running a shell command or one of the apps with its exit code and output
// captured, and checking a DataError names its file and field.
//
// Every test target links soty_test_common (tests/CMakeLists.txt), so a test writes
//   #include "common/test_util.hpp"
// and uses soty::test::TempDir, ReadFile, WriteFile, Run, RunOk, RunApp, RunPython,
// ExpectDataError.
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>
#include <string_view>

#include "soty/core/error.hpp"

namespace soty::test {

/// A fresh, empty folder for the running test, named after the test and the process (so
/// parallel ctest runs never share one), removed when the object goes out of scope. With
/// keep_on_failure the folder stays when the test has failed, to look at.
class TempDir {
 public:
  explicit TempDir(std::string_view tag = "", bool keep_on_failure = false)
      : keep_on_failure_(keep_on_failure) {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = info ? std::string(info->test_suite_name()) + "." + info->name() : "test";
    if (!tag.empty()) name += "." + std::string(tag);
    for (char& c : name) {
      if (c == '/' || c == ' ') c = '_';
    }
    dir_ = std::filesystem::temp_directory_path() /
           ("soty-" + std::to_string(::getpid()) + "-" + name);
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    if (keep_on_failure_ && ::testing::Test::HasFailure()) return;
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;

  /// The folder.
  const std::filesystem::path& dir() const { return dir_; }
  /// DIR/name as a string (the form the library's paths take).
  std::string Path(std::string_view name) const { return (dir_ / name).string(); }

 private:
  std::filesystem::path dir_;
  bool keep_on_failure_;
};

/// The bytes of a file ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// Replaces the file's content by `bytes`.
inline void WriteFile(const std::filesystem::path& path, std::string_view bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

/// What a command gave.
struct RunResult {
  int code = -1;    ///< exit status; -1 when it did not exit normally (signal)
  std::string out;  ///< its standard output
  std::string err;  ///< its standard error
  /// Both streams, for failure messages.
  std::string all() const { return out + err; }
};

/// Runs `command` with /bin/sh, stdin from /dev/null, and captures both output streams.
inline RunResult Run(const std::string& command) {
  const TempDir capture("run");
  const std::string out = capture.Path("stdout"), err = capture.Path("stderr");
  const std::string cmd = "(" + command + ") >'" + out + "' 2>'" + err + "' </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  r.code = status != -1 && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = ReadFile(out);
  r.err = ReadFile(err);
  return r;
}

/// Runs `command` (as Run) and expects exit status 0: otherwise a test failure naming the
/// command and showing its output. Returns its standard output.
inline std::string RunOk(const std::string& command) {
  const RunResult r = Run(command);
  EXPECT_EQ(r.code, 0) << command << "\n" << r.all();
  return r.out;
}

/// Runs one of the apps (`app` = "soty-play", ...) from SOTY_BIN_DIR with `args` (shell words,
/// quoted where needed); `env` goes before it (e.g. "env -u DISPLAY" or "FOO=1").
inline RunResult RunApp(std::string_view app, const std::string& args,
                        const std::string& env = "") {
  return Run(env + " " + SOTY_BIN_DIR + "/" + std::string(app) + " " + args);
}

/// Runs a Python script (text) with Debian's Python (h5py, numpy) and `args`.
inline RunResult RunPython(const std::string& script, const std::string& args = "") {
  const TempDir dir("python");
  const std::string path = dir.Path("script.py");
  WriteFile(path, script);
  return Run(std::string(SOTY_PYTHON) + " '" + path + "' " + args);
}

/// Runs `fn` and checks it throws DataError whose message names `file` and `field` (and
/// contains `fragment` when given).
inline void ExpectDataError(const std::function<void()>& fn, const std::string& file,
                            const std::string& field, const std::string& fragment = "") {
  try {
    fn();
    ADD_FAILURE() << "no DataError (expected one naming " << file << " and " << field << ")";
  } catch (const DataError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(file), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
    if (!fragment.empty()) {
      EXPECT_NE(what.find(fragment), std::string::npos) << what;
    }
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

}  // namespace soty::test

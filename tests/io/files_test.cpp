// io/files.hpp: the one input check, the one output rule (by file identity) and the one atomic
// writer every soty writer uses.
#include "soty/io/files.hpp"

#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "soty/core/check.hpp"
#include "soty/core/error.hpp"

namespace soty::io {
namespace {

namespace fs = std::filesystem;

class Files : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = (fs::temp_directory_path() /
            ("soty_files_" + std::to_string(::getpid()) + "_" +
             ::testing::UnitTest::GetInstance()->current_test_info()->name()))
               .string();
    fs::remove_all(dir_);
    fs::create_directories(dir_ + "/sub");
    std::ofstream(dir_ + "/a.txt") << "a";
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Read(const std::string& p) {
    std::ifstream f(p);
    return {std::istreambuf_iterator<char>(f), {}};
  }
  // The what() of the exception `f` throws, or "" if none.
  template <class E, class F>
  std::string Message(F&& f) {
    try {
      f();
    } catch (const E& e) {
      return e.what();
    }
    return "";
  }
  std::string dir_;
};

TEST_F(Files, RequireInputFileSaysWhyInOneLine) {
  EXPECT_NO_THROW(RequireInputFile(dir_ + "/a.txt", "log"));
  EXPECT_EQ(Message<DataError>([&] { RequireInputFile(dir_ + "/none.h5", "game log"); }),
            dir_ + "/none.h5: no such file (expected a game log)");
  EXPECT_EQ(Message<DataError>([&] { RequireInputFile(dir_ + "/sub", "model"); }),
            dir_ + "/sub: is a folder, not a file (expected a model)");
  fs::create_symlink(dir_ + "/gone", dir_ + "/dangling");
  EXPECT_NE(Message<DataError>([&] { RequireInputFile(dir_ + "/dangling", ""); })
                .find("is a link to a missing file"),
            std::string::npos);
}

// A named pipe is refused where a file is read whole (HDF5), accepted for a stream input
// (soty-label --keys driven by another program through a FIFO).
TEST_F(Files, RequireInputFileTakesAPipeOnlyWhenAsked) {
  const std::string fifo = dir_ + "/keys.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(Message<DataError>([&] { RequireInputFile(fifo, "game log"); })
                .find("is not a regular file"),
            std::string::npos);
  EXPECT_NO_THROW(RequireInputFile(fifo, "key file", /*allow_pipe=*/true));
}

TEST_F(Files, SameFileComparesIdentityNotPathText) {
  const std::string a = dir_ + "/a.txt";
  fs::create_symlink(a, dir_ + "/link.txt");
  fs::create_hard_link(a, dir_ + "/hard.txt");
  EXPECT_TRUE(SameFile(a, dir_ + "/./a.txt"));
  EXPECT_TRUE(SameFile(a, dir_ + "/sub/../a.txt"));
  EXPECT_TRUE(SameFile(a, dir_ + "/link.txt"));
  EXPECT_TRUE(SameFile(a, dir_ + "/hard.txt"));
  EXPECT_FALSE(SameFile(a, dir_ + "/missing.txt"));
  std::ofstream(dir_ + "/b.txt") << "a";
  EXPECT_FALSE(SameFile(a, dir_ + "/b.txt"));  // same bytes, another file
}

TEST_F(Files, CheckOutputFileAppliesTheOneRule) {
  const std::string a = dir_ + "/a.txt";
  const std::string inputs[] = {a};
  fs::create_symlink(a, dir_ + "/link.txt");
  for (const std::string& out : {a, dir_ + "/./a.txt", dir_ + "/link.txt"}) {
    for (bool overwrite : {false, true}) {
      EXPECT_NE(Message<UsageError>([&] { CheckOutputFile(out, "--out", inputs, overwrite); })
                    .find("never writes over its own input"),
                std::string::npos)
          << out;
    }
  }
  std::ofstream(dir_ + "/old.txt") << "old";
  EXPECT_EQ(Message<UsageError>([&] { CheckOutputFile(dir_ + "/old.txt", "--csv", inputs, false); }),
            "--csv " + dir_ + "/old.txt: already exists; add `overwrite` to replace it");
  EXPECT_NO_THROW(CheckOutputFile(dir_ + "/old.txt", "--csv", inputs, true));
  EXPECT_NE(Message<UsageError>([&] { CheckOutputFile(dir_ + "/sub", "--csv", inputs, true); })
                .find("is a folder"),
            std::string::npos);
  EXPECT_NE(Message<UsageError>([&] { CheckOutputFile(dir_ + "/no/x.csv", "--csv", inputs, false); })
                .find("does not exist"),
            std::string::npos);
  EXPECT_NO_THROW(CheckOutputFile(dir_ + "/no/x.csv", "--csv", inputs, false, true));
  EXPECT_NO_THROW(CheckOutputFile(dir_ + "/new.csv", "--csv", inputs, false));
  EXPECT_NE(Message<UsageError>([&] { CheckOutputFolder(a, "--render"); }).find("not a folder"),
            std::string::npos);
  EXPECT_NO_THROW(CheckOutputFolder(dir_ + "/frames/deep", "--render"));
}

TEST_F(Files, WriteFileAtomicallyReplacesOrLeavesTheFileAsItWas) {
  const std::string p = dir_ + "/out.csv";
  WriteTextFileAtomically(p, "one");
  EXPECT_EQ(Read(p), "one");
  // A failing writer: the old file stays, no temporary file is left, the error names p.
  const std::string m = Message<DataError>([&] {
    WriteFileAtomically(p, [](const std::string& tmp) {
      std::ofstream(tmp) << "half";
      throw DataError(tmp, "/x", "disk on fire");
    });
  });
  EXPECT_EQ(m, p + ": /x: disk on fire");
  EXPECT_EQ(Read(p), "one");
  for (const auto& e : fs::directory_iterator(dir_))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // The extension is kept on the temporary file (OpenCV picks the format by it).
  std::string seen;
  WriteFileAtomically(dir_ + "/x.png", [&](const std::string& tmp) {
    seen = tmp;
    std::ofstream(tmp) << "png";
  });
  EXPECT_EQ(fs::path(seen).extension(), ".png");
  EXPECT_EQ(fs::path(seen).parent_path(), fs::path(dir_));
  // keep_backup keeps the previous version as PATH.bak.
  WriteTextFileAtomically(p, "two", {.keep_backup = true});
  EXPECT_EQ(Read(p), "two");
  EXPECT_EQ(Read(p + ".bak"), "one");
  // Not enough space: refused before writing.
  EXPECT_NE(Message<DataError>([&] {
              WriteTextFileAtomically(p, "three", {.expected_bytes = 1ULL << 62});
            }).find("No space left on device"),
            std::string::npos);
  EXPECT_EQ(Read(p), "two");
}

TEST(Check, StaysOnAndNamesTheCondition) {
  const int frame = 7;
  try {
    SOTY_CHECK(frame < 5, "frame " + std::to_string(frame) + " outside the log");
    FAIL() << "no throw";
  } catch (const CheckError& e) {
    const std::string w = e.what();
    EXPECT_NE(w.find("files_test.cpp:"), std::string::npos) << w;
    EXPECT_NE(w.find("check failed: frame < 5: frame 7 outside the log"), std::string::npos) << w;
  }
  EXPECT_NO_THROW(SOTY_CHECK(frame > 5, "never built"));
}

}  // namespace
}  // namespace soty::io

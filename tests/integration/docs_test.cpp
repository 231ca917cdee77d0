// The docs' commands (issue 26): tests/integration/docs_test.py runs every ```sh block of
// README.md and docs/*.md, each in a temporary folder of its own with build/bin on PATH,
// smaller sizes where a block would take over a minute, and checks that the blocks it does
// not run say why (`# not run in the docs test: ...`). Here it runs on this build.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

#include "common/test_util.hpp"

namespace soty {
namespace {

TEST(Docs, EveryShellBlockRunsOrSaysWhyNot) {
  const test::TempDir dir;
  const std::string log = dir.Path("docs_test.log");
  const std::string command = std::string(SOTY_PYTHON) +
                              " " SOTY_SOURCE_DIR
                              "/tests/integration/docs_test.py --source " SOTY_SOURCE_DIR
                              " --bin " SOTY_BIN_DIR " --work '" +
                              dir.Path("work") + "' > '" + log + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(status, 0) << text.str();
  // It ran blocks (a docs test that runs nothing cannot fail).
  EXPECT_NE(text.str().find(" ok in "), std::string::npos) << text.str();
}

}  // namespace
}  // namespace soty

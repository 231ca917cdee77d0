// Every numeric flag of the main subcommands has a stated range (issue 27): the test reads
// the flags from each subcommand's own --help (so a new flag is covered without editing it),
// then gives each -1e30 and 1e30 and expects exit code 2, a message naming that flag, and no
// crash, all quickly (the apps check before any work: no game, no file, no socket).
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_util.hpp"

namespace soty::test {
namespace {

struct Subcommand {
  const char* app;
  const char* name;
  const char* required;  // arguments that make the rest of the command line complete
};

// The required arguments name files that do not exist: a flag the parse let through would
// fail on them (exit 2 too, but with a message that does not name the flag).
const Subcommand kSubcommands[] = {
    {"soty-record", "sim", "--out no-such-dir/x"},
    {"soty-label", "auto", "no-such.h5"},
    {"soty-train", "dataset", "no-such.h5 --out no-such-dir/d.h5"},
    {"soty-train", "fit", "no-such.h5 --out no-such-dir/m.h5"},
    {"soty-train", "evaluate", "no-such-model.h5 no-such.h5"},
    {"soty-play", "match", "--games 1 --minutes 0.01"},
    {"soty-play", "figures", "no-such.h5"},
    {"soty-play", "serve", "--duration 0.01"},
    {"soty-play", "host", "--team blue --defend -x --duration 0.01"},
};

struct NumericFlag {
  std::string flag;
  std::string help_line;
};

// The flags whose value is a number (CLI11's FLOAT, INT, UINT; N for an index, N,N,... for
// a list of them; FLOAT|max for serve's pace), read from `help`.
std::vector<NumericFlag> NumericFlags(const std::string& help) {
  static const std::regex kLine(R"(^\s+(--[a-z][a-z0-9-]*) (FLOAT|INT|UINT|N)\b(.*)$)");
  std::vector<NumericFlag> flags;
  std::istringstream in(help);
  std::string line;
  while (std::getline(in, line)) {
    std::smatch m;
    if (std::regex_match(line, m, kLine)) flags.push_back({m[1].str(), line});
  }
  return flags;
}

TEST(FlagRanges, EveryNumericFlagRefusesHugeValuesNamingTheFlag) {
  TempDir dir;
  int tried = 0;
  for (const Subcommand& s : kSubcommands) {
    const RunResult help = RunApp(s.app, std::string(s.name) + " --help");
    ASSERT_EQ(help.code, 0) << s.app << " " << s.name << ": " << help.all();
    const std::vector<NumericFlag> flags = NumericFlags(help.out);
    EXPECT_FALSE(flags.empty()) << s.app << " " << s.name << " lists no numeric flag";
    for (const NumericFlag& f : flags) {
      // The range is stated in --help: CLI11 writes a validator's text after the type.
      const std::string after_type = f.help_line.substr(f.help_line.find(f.flag) + f.flag.size());
      EXPECT_NE(after_type.find(':'), std::string::npos)
          << s.app << " " << s.name << " " << f.flag << " states no range: " << f.help_line;
      for (const char* value : {"-1e30", "1e30"}) {
        const std::string args =
            std::string(s.name) + " " + f.flag + " " + value + " " + s.required;
        const RunResult r = RunApp(s.app, args, "cd " + dir.dir().string() + " && timeout 60");
        ++tried;
        EXPECT_EQ(r.code, 2) << s.app << " " << args << ":\n" << r.all();
        EXPECT_NE(r.err.find(f.flag), std::string::npos)
            << s.app << " " << args << ": the message does not name " << f.flag << ":\n"
            << r.err;
      }
    }
  }
  // A floor, not the count: the subcommands had 90 numeric flags together when this was written.
  EXPECT_GE(tried, 2 * 80);
}

TEST(FlagRanges, AnEmptyLayerIsRefused) {
  TempDir dir;
  for (const char* layers : {"10,,2", "10,12,", ",10,2", "10,1.5,2", "10,-3,2"}) {
    const RunResult r =
        RunApp("soty-train", std::string("fit no-such.h5 --out m.h5 --layers ") + layers,
               "cd " + dir.dir().string() + " &&");
    EXPECT_EQ(r.code, 2) << layers << ": " << r.all();
    EXPECT_NE(r.err.find("--layers"), std::string::npos) << layers << ": " << r.err;
  }
}

}  // namespace
}  // namespace soty::test

// The exported C header compiles as C89, C99 and C++ and reproduces Model::Predict (1e-12)
// and Model::Decide on many inputs.
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "common/test_util.hpp"
#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/nn/model.hpp"
#include "soty/train/export.hpp"

namespace soty::train {
namespace {

namespace fs = std::filesystem;

nn::Model RandomModel(std::vector<int> sizes, double slope, std::uint64_t seed, double threshold) {
  nn::Model m;
  m.uuid = "test-model";
  m.net = nn::Mlp::Random(sizes, slope, seed);
  // Larger weights than the initialisation, so outputs spread over (0, 1) and both sides of
  // the threshold occur.
  Rng rng(seed + 100);
  for (int l = 0; l < m.net.num_weight_layers(); ++l) {
    Eigen::MatrixXd w = m.net.GetWeights(l);
    Eigen::VectorXd b = m.net.GetBias(l);
    for (Eigen::Index i = 0; i < w.size(); ++i) w.data()[i] = Normal(rng, 0.0, 1.5);
    for (Eigen::Index i = 0; i < b.size(); ++i) b[i] = Normal(rng, 0.0, 0.5);
    m.net.SetWeights(l, w);
    m.net.SetBias(l, b);
  }
  const int n = sizes.front();
  for (int i = 0; i < n; ++i) {
    m.norm.mean.push_back(Uniform(rng, -1.0, 1.0));
    m.norm.scale.push_back(Uniform(rng, 0.05, 2.0));
    m.feature_names.push_back("x" + std::to_string(i + 1));
  }
  m.output_names = {"sweep_ball", "block"};
  m.threshold = threshold;
  return m;
}

std::string Shell(const std::string& cmd) { return test::RunOk(cmd); }

class TrainExport : public ::testing::Test {
 protected:

  // Compiles `header` with a driver that reads rows of inputs from stdin and prints the two
  // outputs (%.17g) and the decision; runs it on `inputs` and checks against the model.
  void CheckCompiled(const nn::Model& given, const std::string& prefix, const std::string& compiler,
                     const std::string& std_flag, const std::string& ext) {
    nn::Model model = given;
    const int n_out = model.net.num_outputs();
    const std::vector<std::vector<double>> rows = Inputs(model);
    // Threshold at the median disturbance level, so both decisions occur many times.
    std::vector<double> level;
    for (const auto& x : rows) {
      std::vector<double> y(static_cast<std::size_t>(n_out));
      model.Predict(x, y);
      level.push_back(*std::max_element(y.begin(), y.end()));
    }
    std::nth_element(level.begin(), level.begin() + static_cast<long>(level.size() / 2),
                     level.end());
    model.threshold = level[level.size() / 2];
    const fs::path header = dir_ / (prefix + ".h");
    WriteCHeader(header.string(), model, {prefix});
    std::string macro = prefix;
    for (char& c : macro) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    const fs::path driver = dir_ / ("driver_" + std_flag.substr(5) + ext);
    {
      std::ofstream d(driver);
      d << "#include <stdio.h>\n#include \"" << prefix << ".h\"\n"
        << "int main(void) {\n"
        << "  double in[" << macro << "_NUM_INPUTS], out[" << macro << "_NUM_OUTPUTS];\n"
        << "  int i;\n"
        << "  for (;;) {\n"
        << "    for (i = 0; i < " << macro << "_NUM_INPUTS; ++i)\n"
        << "      if (scanf(\"%lf\", &in[i]) != 1) return 0;\n"
        << "    " << prefix << "_predict(in, out);\n"
        << "    for (i = 0; i < " << macro << "_NUM_OUTPUTS; ++i) printf(\"%.17g \", out[i]);\n"
        << "    printf(\"%d %d\\n\", " << prefix << "_decide(in), " << prefix
        << "_decide_outputs(out));\n"
        << "  }\n}\n";
    }
    const fs::path exe = dir_ / ("driver_" + std_flag.substr(5) + "_" + compiler);
    Shell(compiler + " " + std_flag + " -pedantic -Wall -Wextra -Werror -O2 -I" + dir_.string() +
          " " + driver.string() + " -o " + exe.string() + " -lm 2>&1");
    ASSERT_TRUE(fs::exists(exe)) << "the exported header did not compile with " << compiler << " "
                                 << std_flag;

    const fs::path input = dir_ / "inputs.txt";
    {
      std::ofstream f(input);
      char buf[40];
      for (const auto& x : rows) {
        for (double v : x) {
          std::snprintf(buf, sizeof buf, "%.17g ", v);
          f << buf;
        }
        f << "\n";
      }
    }
    std::istringstream out(Shell(exe.string() + " < " + input.string()));
    int decided[3] = {0, 0, 0};
    for (const auto& x : rows) {
      std::vector<double> want(static_cast<std::size_t>(n_out));
      model.Predict(x, want);
      for (int k = 0; k < n_out; ++k) {
        double got = 0;
        ASSERT_TRUE(out >> got) << "driver output ended early";
        EXPECT_NEAR(got, want[static_cast<std::size_t>(k)], 1e-12);
      }
      int d = 0, d2 = 0;
      ASSERT_TRUE(out >> d >> d2);
      EXPECT_EQ(d, model.Decide(x));
      EXPECT_EQ(d2, d);
      ++decided[d + 1];
    }
    // The inputs exercise both sides of the threshold.
    EXPECT_GT(decided[0], 500);
    EXPECT_GT(decided[1] + decided[2], 500);
  }

  static std::vector<std::vector<double>> Inputs(const nn::Model& model) {
    const int n_in = model.net.num_inputs();
    Rng rng(42);
    std::vector<std::vector<double>> rows;
    for (int r = 0; r < 2000; ++r) {
      std::vector<double> x(static_cast<std::size_t>(n_in));
      for (int i = 0; i < n_in; ++i)
        x[static_cast<std::size_t>(i)] =
            model.norm.mean[static_cast<std::size_t>(i)] +
            Normal(rng, 0.0, 2.0) * model.norm.scale[static_cast<std::size_t>(i)];
      rows.push_back(x);
    }
    return rows;
  }

  test::TempDir tmp_;
  const fs::path& dir_ = tmp_.dir();
};

TEST_F(TrainExport, DefaultNetAsC89MatchesModelPredict) {
  CheckCompiled(RandomModel({10, 12, 6, 2}, 1.0, 3, 0.5), "robot_net", "gcc", "-std=c89", ".c");
}

TEST_F(TrainExport, AsC99AndCxxMatchesModelPredict) {
  const nn::Model m = RandomModel({10, 12, 6, 2}, 1.7, 9, 0.6);
  CheckCompiled(m, "soty_model", "gcc", "-std=c99", ".c");
  CheckCompiled(m, "soty_model", "g++", "-std=c++17", ".cpp");
}

TEST_F(TrainExport, OtherShapesAndSlopes) {
  CheckCompiled(RandomModel({10, 2}, 0.5, 5, 0.4), "tiny", "gcc", "-std=c99", ".c");
  CheckCompiled(RandomModel({10, 16, 8, 4, 2}, 2.0, 6, 0.7), "deep", "gcc", "-std=c89", ".c");
}

TEST(TrainExportText, HeaderNamesAndValues) {
  const nn::Model m = RandomModel({10, 12, 6, 2}, 1.25, 1, 0.55);
  const std::string h = ExportCHeader(m, {"my_bot"});
  EXPECT_NE(h.find("#ifndef MY_BOT_H"), std::string::npos);
  EXPECT_NE(h.find("#define MY_BOT_THRESHOLD 0.55"), std::string::npos);
  EXPECT_NE(h.find("#define MY_BOT_SLOPE 1.25"), std::string::npos);
  EXPECT_NE(h.find("my_bot_predict(const double in[10], double out[2])"), std::string::npos);
  EXPECT_NE(h.find("static const double my_bot_w0[12][10]"), std::string::npos);
  EXPECT_NE(h.find("static const double my_bot_b2[2]"), std::string::npos);
  EXPECT_EQ(h.find("//"), std::string::npos) << "C89 has no line comments";
}

TEST(TrainExportText, BadPrefixIsAUsageError) {
  const nn::Model m = RandomModel({10, 12, 6, 2}, 1.0, 1, 0.5);
  for (const char* bad : {"", "9lives", "has-dash", "with space"})
    EXPECT_THROW(ExportCHeader(m, {bad}), UsageError) << bad;
  std::string why;
  EXPECT_FALSE(ExportOptions{"a.b"}.IsValid(&why));
  EXPECT_NE(why.find("`name`"), std::string::npos);
  EXPECT_TRUE(ExportOptions{"_ok9"}.IsValid(nullptr));
}

TEST(TrainExportText, UnwritablePathIsADataError) {
  const nn::Model m = RandomModel({10, 12, 6, 2}, 1.0, 1, 0.5);
  EXPECT_THROW(WriteCHeader("/nonexistent/dir/x.h", m, {}), DataError);
}

}  // namespace
}  // namespace soty::train

// scripts/make-datasets.sh regenerates the shipped data exactly (its promise, and
// docs/development.md "Determinism"): run in a scratch copy of the project's layout with the
// built apps, it must give datasets/train.h5, datasets/heldout.h5, models/default.h5 and the
// model's reference outputs and curve byte for byte as shipped. A change that moves any game
// of the default recording (a log's UUID seeds the dataset's none-row sampling, so even a new
// field hashed into every game's configuration does) fails here, not months later when
// someone retrains. On a CPU without AVX2+FMA the script stops at the fit (the pinned nn
// kernel): the datasets are still compared, the model is skipped with the reason.
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "common/test_util.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kRoot = SOTY_SOURCE_DIR;

void ExpectSameBytes(const fs::path& made, const fs::path& shipped) {
  const std::string a = soty::test::ReadFile(made), b = soty::test::ReadFile(shipped);
  ASSERT_FALSE(b.empty()) << shipped << " not readable";
  EXPECT_EQ(a.size(), b.size()) << made << " vs " << shipped;
  EXPECT_TRUE(a == b) << made << " differs from the shipped " << shipped
                      << " (scripts/make-datasets.sh no longer regenerates it)";
}

TEST(MakeDatasets, RegeneratesTheShippedDataByteForByte) {
  const soty::test::TempDir dir("project", /*keep_on_failure=*/true);
  const fs::path root = dir.dir();
  fs::create_directories(root / "scripts");
  fs::create_directories(root / "datasets");
  fs::create_directories(root / "models");
  fs::copy_file(kRoot / "scripts" / "make-datasets.sh", root / "scripts" / "make-datasets.sh");
  // The model is written over an existing one, as in a checkout.
  fs::copy_file(kRoot / "models" / "default.h5", root / "models" / "default.h5");

  const soty::test::RunResult r =
      soty::test::Run("bash '" + (root / "scripts" / "make-datasets.sh").string() + "' '" +
                      SOTY_BIN_DIR + "'");
  ExpectSameBytes(root / "datasets" / "train.h5", kRoot / "datasets" / "train.h5");
  ExpectSameBytes(root / "datasets" / "heldout.h5", kRoot / "datasets" / "heldout.h5");
  if (r.code == 2 && r.err.find("SOTY_NN_KERNEL=x86-64-v3") != std::string::npos)
    GTEST_SKIP() << "this CPU cannot run the pinned nn kernel: " << r.err;
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* f : {"default.h5", "default.reference.csv", "default.curve.csv",
                        "default.curve.png"})
    ExpectSameBytes(root / "models" / f, kRoot / "models" / f);
}

}  // namespace

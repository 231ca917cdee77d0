// The nn kernel variants (baseline x86-64, x86-64-v3, x86-64-v4) and SOTY_NN_KERNEL: each
// variant repeats itself bit for bit, agrees with the baseline to rounding, and the setting
// is parsed strictly (docs/development.md "Determinism").
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "nn/mlp_impl.hpp"
#include "soty/core/error.hpp"
#include "soty/core/random.hpp"
#include "soty/nn/mlp.hpp"

namespace soty::nn {
namespace {

using detail::KernelIsa;

RowMatrix RandomRows(int n, int d, std::uint64_t seed, double sd) {
  Rng rng(seed);
  RowMatrix X(n, d);
  for (int r = 0; r < n; ++r)
    for (int i = 0; i < d; ++i) X(r, i) = Normal(rng, 0.0, sd);
  return X;
}

// What a variant computes from one start: the parameters after two epochs of SGD (online and
// mini-batch), the summed loss and the batched outputs, all as raw doubles.
std::vector<double> Compute(KernelIsa isa, const std::vector<int>& sizes) {
  const detail::KernelTable& k = detail::KernelsFor(isa);
  const int n = 37;
  const RowMatrix X = RandomRows(n, sizes.front(), 3, 1.2);
  RowMatrix T = RandomRows(n, sizes.back(), 4, 1.0);
  for (Eigen::Index i = 0; i < T.size(); ++i) T.data()[i] = T.data()[i] > 0 ? 1.0 : 0.0;
  std::vector<std::int64_t> order(n);
  for (int r = 0; r < n; ++r) order[r] = (r * 11) % n;
  Mlp net = Mlp::Random(sizes, 1.0, 9);
  auto& m = detail::MlpAccess::Of(net);
  std::vector<double> vel(m.params.size(), 0.0), grad(m.params.size(), 0.0);
  detail::EpochArgs args;
  args.X = X.data();
  args.T = T.data();
  args.order = order.data();
  args.n = n;
  args.learning_rate = 0.2;
  args.momentum = 0.8;
  args.weight_decay = 1e-4;
  args.loss = detail::LossKind::kCrossEntropy;
  std::vector<double> out;
  for (int batch : {1, 8}) {
    args.batch_size = batch;
    out.push_back(k.train_epoch(m.View(), vel.data(), grad.data(), args));
  }
  out.insert(out.end(), m.params.begin(), m.params.end());
  out.push_back(k.sum_loss(m.View(), X.data(), T.data(), n, detail::LossKind::kMse));
  std::vector<double> Y(static_cast<std::size_t>(n) * sizes.back());
  k.forward_rows(m.View(), X.data(), n, Y.data());
  out.insert(out.end(), Y.begin(), Y.end());
  return out;
}

std::vector<KernelIsa> Available() {
  std::vector<KernelIsa> v;
  for (KernelIsa isa : {KernelIsa::kBaseline, KernelIsa::kV3, KernelIsa::kV4}) {
    if (detail::KernelAvailable(isa)) v.push_back(isa);
  }
  return v;
}

TEST(KernelVariant, EachRepeatsItselfAndAgreesWithTheBaselineToRounding) {
  for (const std::vector<int>& sizes : {std::vector<int>{10, 12, 6, 2}, std::vector<int>{3, 5, 2}}) {
    const std::vector<double> base = Compute(KernelIsa::kBaseline, sizes);
    for (KernelIsa isa : Available()) {
      SCOPED_TRACE(std::string(detail::KernelIsaName(isa)) + " net of " +
                   std::to_string(sizes.size()) + " layers");
      const std::vector<double> a = Compute(isa, sizes);
      EXPECT_EQ(a, Compute(isa, sizes));  // bit for bit
      ASSERT_EQ(a.size(), base.size());
      for (std::size_t i = 0; i < a.size(); ++i) {
        EXPECT_NEAR(a[i], base[i], 1e-9 * (1.0 + std::abs(base[i]))) << "value " << i;
      }
    }
  }
}

// The default 10-12-6-2 net runs hand-vectorised code on fixed 4- and 8-double vectors, so
// x86-64-v3 and x86-64-v4 fuse the same a*b+c lane by lane: the same bits, and a model of the
// default shape trained with `auto` is the same on AVX2 and AVX-512 machines. Other shapes run
// loops the compiler vectorises at each variant's width, whose bits may differ (checked above
// only to rounding); SOTY_NN_KERNEL pins the variant for those.
TEST(KernelVariant, V3AndV4ComputeTheSameBitsForTheDefaultNet) {
  if (!detail::KernelAvailable(KernelIsa::kV4)) GTEST_SKIP() << "this CPU has no AVX-512";
  EXPECT_EQ(Compute(KernelIsa::kV3, {10, 12, 6, 2}), Compute(KernelIsa::kV4, {10, 12, 6, 2}));
}

TEST(KernelVariant, SettingIsParsedStrictly) {
  EXPECT_TRUE(detail::KernelAvailable(detail::ChooseKernel(nullptr)));
  EXPECT_EQ(detail::ChooseKernel(""), detail::ChooseKernel("auto"));
  EXPECT_EQ(detail::ChooseKernel("x86-64"), KernelIsa::kBaseline);
  for (KernelIsa isa : Available()) {
    EXPECT_EQ(detail::ChooseKernel(std::string(detail::KernelIsaName(isa)).c_str()), isa);
  }
  try {
    detail::ChooseKernel("avx2");
    FAIL() << "no exception";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("SOTY_NN_KERNEL=avx2"), std::string::npos) << e.what();
  }
  // The active variant is the setting's (this process may have been started with one).
  EXPECT_EQ(detail::ActiveKernel(), detail::ChooseKernel(std::getenv("SOTY_NN_KERNEL")));
}

}  // namespace
}  // namespace soty::nn

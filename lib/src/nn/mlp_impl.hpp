#pragma once
// Private storage of soty::nn::Mlp and the entry points of the numeric kernels.
//
// All parameters live in one contiguous array: first the weights of every layer, then the
// biases of every layer. The weights of weight-layer l are stored input-major,
// W_l[i * stride[l] + o] (the transpose of GetWeights' out x in), so the inner loops of the
// forward pass, the gradient and the update run over contiguous outputs and vectorise without
// reordering any sum. For the default 10-12-6-2 net the strides (and bias lengths) are padded
// to multiples of 4 (12, 8, 4) for the vector kernels; padded entries are always 0.
// Velocities and gradients use the same layout, so an update is one flat loop.
#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

#include "soty/nn/mlp.hpp"

namespace soty::nn {

namespace detail {

enum class LossKind { kMse, kCrossEntropy };

// A non-owning view of a net, passed to the kernels.
struct NetView {
  const int* sizes = nullptr;     // shape = [num_layers + 1]
  int num_layers = 0;             // weight layers
  double slope = 1.0;
  double* params = nullptr;       // shape = [num_params]
  const std::size_t* w_off = nullptr;  // shape = [num_layers], into params
  const std::size_t* b_off = nullptr;  // shape = [num_layers], into params
  const int* stride = nullptr;    // shape = [num_layers]: row stride of W_l, >= sizes[l+1]
  std::size_t num_weights = 0;    // params[0, num_weights) are weights, the rest biases
  std::size_t num_params = 0;
  const int* act_off = nullptr;   // shape = [num_layers + 1]: offset of layer l's units
                                  // among layers 1..L (act_off[1] = 0; act_off[0] unused)
  int total_units = 0;            // sum of sizes[1..]
  int max_width = 0;              // max of sizes
  bool is_default = false;        // 10-12-6-2: the fixed-size fast path
};

// One row. x: shape = [sizes[0]], out: shape = [sizes[L]].
void ForwardOne(const NetView& net, const double* x, double* out);
// n rows, row-major. X: shape = [n, sizes[0]], Y: shape = [n, sizes[L]].
void ForwardRows(const NetView& net, const double* X, std::int64_t n, double* Y);

struct EpochArgs {
  const double* X = nullptr;          // shape = [rows, in], normalised
  const double* T = nullptr;          // shape = [rows, out]
  const std::int64_t* order = nullptr;  // shape = [n], row indices in visiting order
  std::int64_t n = 0;
  int batch_size = 1;
  double learning_rate = 0.0;
  double momentum = 0.0;
  double weight_decay = 0.0;
  LossKind loss = LossKind::kMse;
};
// One epoch of SGD with momentum; updates net.params and velocity (shape = [num_params]).
// grad: scratch, shape = [num_params]. Returns the sum over rows of the loss measured at each
// row's forward pass (before the update that row contributes to).
double TrainEpoch(const NetView& net, double* velocity, double* grad, const EpochArgs& args);

// Adds the gradient of the summed loss over rows [0, n) to grad (shape = [num_params]) and
// returns the summed loss.
double AccumulateGradient(const NetView& net, const double* X, const double* T,
                          std::int64_t n, LossKind loss, double* grad);

// Summed loss over rows, forward only.
double SumLoss(const NetView& net, const double* X, const double* T, std::int64_t n,
               LossKind loss);

// The kernel variants (kernels.cpp). The entry points above run the variant chosen once per
// process by ChooseKernel(getenv("SOTY_NN_KERNEL")).
enum class KernelIsa { kBaseline, kV3, kV4 };
std::string_view KernelIsaName(KernelIsa isa);  // "x86-64", "x86-64-v3", "x86-64-v4"
// nullptr, "" or "auto": the best variant this CPU has; else the named one. Throws UsageError
// for an unknown name or a variant this CPU (or a non-x86-64 build) cannot run.
KernelIsa ChooseKernel(const char* setting);
bool KernelAvailable(KernelIsa isa);
KernelIsa ActiveKernel();  // the variant the entry points run (chooses it on first use)
struct KernelTable {
  void (*forward_one)(const NetView&, const double*, double*);
  void (*forward_rows)(const NetView&, const double*, std::int64_t, double*);
  double (*train_epoch)(const NetView&, double*, double*, const EpochArgs&);
  double (*accumulate_gradient)(const NetView&, const double*, const double*, std::int64_t,
                                LossKind, double*);
  double (*sum_loss)(const NetView&, const double*, const double*, std::int64_t, LossKind);
};
// The entry points of one variant, for tests that compare variants; KernelAvailable(isa).
const KernelTable& KernelsFor(KernelIsa isa);

}  // namespace detail

struct Mlp::Impl {
  std::vector<int> sizes;
  double slope = 1.0;
  std::vector<std::size_t> w_off;
  std::vector<std::size_t> b_off;
  std::vector<int> stride;
  std::size_t num_weights = 0;
  std::vector<double> params;
  std::vector<int> act_off;
  int total_units = 0;
  int max_width = 0;
  bool is_default = false;

  Impl(std::vector<int> layer_sizes, double a);
  detail::NetView View() const;
};

namespace detail {
// The storage of a net, for the nn module's sources and tests only.
struct MlpAccess {
  using Impl = Mlp::Impl;
  static const Impl& Of(const Mlp& net) { return *net.impl_; }
  static Impl& Of(Mlp& net) { return *net.impl_; }
};
}  // namespace detail

}  // namespace soty::nn

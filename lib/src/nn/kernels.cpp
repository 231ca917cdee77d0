// Numeric kernels of the MLP: forward, backpropagation, SGD with momentum.
//
// Each kernel exists twice: a fixed-size instance for the default 10-12-6-2 net (loops of
// known length, fully unrolled and vectorised) and a dynamic one for any other shape; both
// run the same primitives below, so they compute the same numbers in the same order.
// The entry points are compiled for three instruction sets (x86-64 baseline, AVX2+FMA,
// AVX-512) and the best one is picked at load time; the nn sources are built with
// -ffp-contract=off, so every instruction set gives bit-identical results.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <vector>

#include "nn/fast_exp.hpp"
#include "nn/mlp_impl.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(SOTY_NN_NO_CLONES)
#define SOTY_NN_ENTRY __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define SOTY_NN_ENTRY
#endif
#define SOTY_INLINE inline __attribute__((always_inline))
// Vectorise the loop over outputs (or lanes) itself; without it g++ unrolls the short fixed
// loops first and then fails to vectorise the outer loop. Needs -fopenmp-simd.
#define SOTY_SIMD _Pragma("omp simd")

namespace soty::nn::detail {
namespace {

// ---- Layer primitives. In/Out > 0: compile-time sizes; 0: use in_d/out_d. ----

// y = phi(b + x W), W input-major. Also keeps the pre-activation in v if v != nullptr.
template <int In, int Out>
SOTY_INLINE void LayerForward(const double* __restrict wt, const double* __restrict b,
                              const double* __restrict x, double* __restrict y,
                              double* __restrict v, double a, int in_d, int out_d) {
  const int in = In > 0 ? In : in_d;
  const int out = Out > 0 ? Out : out_d;
  SOTY_SIMD
  for (int o = 0; o < out; ++o) y[o] = b[o];
  for (int i = 0; i < in; ++i) {
    const double xi = x[i];
    const double* __restrict w = wt + static_cast<std::ptrdiff_t>(i) * out;
    SOTY_SIMD
    for (int o = 0; o < out; ++o) y[o] += xi * w[o];
  }
  if (v != nullptr)
    SOTY_SIMD
    for (int o = 0; o < out; ++o) v[o] = y[o];
  SOTY_SIMD
  for (int o = 0; o < out; ++o) y[o] = Sigmoid(y[o], a);
}

// log(1 + exp(z)) without overflow.
SOTY_INLINE double Softplus(double z) {
  return std::max(z, 0.0) + std::log1p(FastExp(-std::fabs(z)));
}

// Output deltas dLoss/dv and the loss of one row.
template <int Out>
SOTY_INLINE double OutputDelta(const double* __restrict y, const double* __restrict v,
                               const double* __restrict t, double* __restrict d, double a,
                               LossKind loss, int out_d) {
  const int out = Out > 0 ? Out : out_d;
  double l = 0.0;
  if (loss == LossKind::kMse) {
    SOTY_SIMD
    for (int o = 0; o < out; ++o) {
      const double e = y[o] - t[o];
      d[o] = e * a * y[o] * (1.0 - y[o]);
      l += 0.5 * e * e;
    }
  } else {
    SOTY_SIMD
    for (int o = 0; o < out; ++o) {
      d[o] = a * (y[o] - t[o]);
      const double z = a * v[o];
      l += t[o] * Softplus(-z) + (1.0 - t[o]) * Softplus(z);
    }
  }
  return l;
}

// Output loss only (no deltas).
template <int Out>
SOTY_INLINE double OutputLoss(const double* __restrict y, const double* __restrict v,
                              const double* __restrict t, double a, LossKind loss, int out_d) {
  const int out = Out > 0 ? Out : out_d;
  double l = 0.0;
  SOTY_SIMD
  for (int o = 0; o < out; ++o) {
    if (loss == LossKind::kMse) {
      const double e = y[o] - t[o];
      l += 0.5 * e * e;
    } else {
      const double z = a * v[o];
      l += t[o] * Softplus(-z) + (1.0 - t[o]) * Softplus(z);
    }
  }
  return l;
}

// Deltas of the layer below: d_in[i] = a y_in[i] (1 - y_in[i]) sum_o W[i][o] d_out[o].
template <int In, int Out>
SOTY_INLINE void BackDelta(const double* __restrict wt, const double* __restrict d_out,
                           const double* __restrict y_in, double* __restrict d_in, double a,
                           int in_d, int out_d) {
  const int in = In > 0 ? In : in_d;
  const int out = Out > 0 ? Out : out_d;
  for (int i = 0; i < in; ++i) {
    const double* __restrict w = wt + static_cast<std::ptrdiff_t>(i) * out;
    double s = 0.0;
    for (int o = 0; o < out; ++o) s += w[o] * d_out[o];
    d_in[i] = a * y_in[i] * (1.0 - y_in[i]) * s;
  }
}

// gw[i][o] += x[i] d[o]; gb[o] += d[o].
template <int In, int Out>
SOTY_INLINE void GradAccumulate(const double* __restrict x, const double* __restrict d,
                                double* __restrict gw, double* __restrict gb, int in_d,
                                int out_d) {
  const int in = In > 0 ? In : in_d;
  const int out = Out > 0 ? Out : out_d;
  for (int i = 0; i < in; ++i) {
    const double xi = x[i];
    double* __restrict g = gw + static_cast<std::ptrdiff_t>(i) * out;
    SOTY_SIMD
    for (int o = 0; o < out; ++o) g[o] += xi * d[o];
  }
  SOTY_SIMD
  for (int o = 0; o < out; ++o) gb[o] += d[o];
}

struct Step {
  double lr;
  double mu;
  double decay;
};

// Online update fused with the gradient of one row: g = x[i] d[o] (+ decay w),
// v = mu v - lr g, w += v.
template <int In, int Out>
SOTY_INLINE void OnlineUpdate(const double* __restrict x, const double* __restrict d,
                              double* __restrict wt, double* __restrict b,
                              double* __restrict vw, double* __restrict vb, Step s, int in_d,
                              int out_d) {
  const int in = In > 0 ? In : in_d;
  const int out = Out > 0 ? Out : out_d;
  for (int i = 0; i < in; ++i) {
    const double xi = x[i];
    double* __restrict w = wt + static_cast<std::ptrdiff_t>(i) * out;
    double* __restrict vv = vw + static_cast<std::ptrdiff_t>(i) * out;
    SOTY_SIMD
    for (int o = 0; o < out; ++o) {
      const double g = xi * d[o] + s.decay * w[o];
      vv[o] = s.mu * vv[o] - s.lr * g;
      w[o] += vv[o];
    }
  }
  SOTY_SIMD
  for (int o = 0; o < out; ++o) {
    vb[o] = s.mu * vb[o] - s.lr * d[o];
    b[o] += vb[o];
  }
}

// ---- Whole-net drivers. ----

// The fixed 10-12-6-2 net.
struct Fixed {
  static constexpr int N0 = 10, N1 = 12, N2 = 6, N3 = 2;
  static constexpr int kScratch = 2 * (N1 + N2 + N3) + N3;
  double* p;
  const std::size_t* w_off;
  const std::size_t* b_off;
  double a;
  explicit Fixed(const NetView& net)
      : p(net.params), w_off(net.w_off), b_off(net.b_off), a(net.slope) {}

  SOTY_INLINE void Forward(const double* x, double* y1, double* y2, double* y3,
                           double* v3) const {
    LayerForward<N0, N1>(p + w_off[0], p + b_off[0], x, y1, nullptr, a, 0, 0);
    LayerForward<N1, N2>(p + w_off[1], p + b_off[1], y1, y2, nullptr, a, 0, 0);
    LayerForward<N2, N3>(p + w_off[2], p + b_off[2], y2, y3, v3, a, 0, 0);
  }
  SOTY_INLINE double Loss(const double* x, const double* t, LossKind loss) const {
    alignas(64) double y1[N1], y2[N2], y3[N3], v3[N3];
    Forward(x, y1, y2, y3, v3);
    return OutputLoss<N3>(y3, v3, t, a, loss, 0);
  }
  // Forward and backward of one row; leaves activations and deltas in the arrays.
  SOTY_INLINE double Backprop(const double* x, const double* t, LossKind loss, double* y1,
                              double* y2, double* y3, double* d1, double* d2,
                              double* d3) const {
    alignas(64) double v3[N3];
    Forward(x, y1, y2, y3, v3);
    const double l = OutputDelta<N3>(y3, v3, t, d3, a, loss, 0);
    BackDelta<N2, N3>(p + w_off[2], d3, y2, d2, a, 0, 0);
    BackDelta<N1, N2>(p + w_off[1], d2, y1, d1, a, 0, 0);
    return l;
  }
  SOTY_INLINE double Accumulate(const double* x, const double* t, LossKind loss,
                                double* g) const {
    alignas(64) double y1[N1], y2[N2], y3[N3], d1[N1], d2[N2], d3[N3];
    const double l = Backprop(x, t, loss, y1, y2, y3, d1, d2, d3);
    GradAccumulate<N0, N1>(x, d1, g + w_off[0], g + b_off[0], 0, 0);
    GradAccumulate<N1, N2>(y1, d2, g + w_off[1], g + b_off[1], 0, 0);
    GradAccumulate<N2, N3>(y2, d3, g + w_off[2], g + b_off[2], 0, 0);
    return l;
  }
  SOTY_INLINE double Online(const double* x, const double* t, LossKind loss, double* vel,
                            Step s) const {
    alignas(64) double y1[N1], y2[N2], y3[N3], d1[N1], d2[N2], d3[N3];
    const double l = Backprop(x, t, loss, y1, y2, y3, d1, d2, d3);
    OnlineUpdate<N0, N1>(x, d1, p + w_off[0], p + b_off[0], vel + w_off[0], vel + b_off[0], s,
                         0, 0);
    OnlineUpdate<N1, N2>(y1, d2, p + w_off[1], p + b_off[1], vel + w_off[1], vel + b_off[1], s,
                         0, 0);
    OnlineUpdate<N2, N3>(y2, d3, p + w_off[2], p + b_off[2], vel + w_off[2], vel + b_off[2], s,
                         0, 0);
    return l;
  }
};

// Any other shape. Scratch: y_1..y_L, then d_1..d_L (at unit offsets act_off), then the
// output pre-activation: 2 * total_units + max_width doubles.
struct Dynamic {
  const NetView& n;
  double* scratch;
  Dynamic(const NetView& net, double* s) : n(net), scratch(s) {}

  int Size(int l) const { return n.sizes[l]; }
  double* W(int l) const { return n.params + n.w_off[l]; }
  double* B(int l) const { return n.params + n.b_off[l]; }
  double* Y(int l) const { return scratch + n.act_off[l]; }  // l >= 1
  double* D(int l) const { return scratch + n.total_units + n.act_off[l]; }
  double* V() const { return scratch + 2 * n.total_units; }
  const double* In(const double* x, int l) const { return l == 0 ? x : Y(l); }

  void Forward(const double* x) const {
    const int last = n.num_layers - 1;
    for (int l = 0; l < n.num_layers; ++l)
      LayerForward<0, 0>(W(l), B(l), In(x, l), Y(l + 1), l == last ? V() : nullptr, n.slope,
                         Size(l), Size(l + 1));
  }
  const double* Output() const { return Y(n.num_layers); }
  double Loss(const double* x, const double* t, LossKind loss) const {
    Forward(x);
    return OutputLoss<0>(Output(), V(), t, n.slope, loss, Size(n.num_layers));
  }
  double Backprop(const double* x, const double* t, LossKind loss) const {
    Forward(x);
    const int L = n.num_layers;
    const double l = OutputDelta<0>(Y(L), V(), t, D(L), n.slope, loss, Size(L));
    for (int k = L - 1; k >= 1; --k)
      BackDelta<0, 0>(W(k), D(k + 1), Y(k), D(k), n.slope, Size(k), Size(k + 1));
    return l;
  }
  double Accumulate(const double* x, const double* t, LossKind loss, double* g) const {
    const double l = Backprop(x, t, loss);
    for (int k = 0; k < n.num_layers; ++k)
      GradAccumulate<0, 0>(In(x, k), D(k + 1), g + n.w_off[k], g + n.b_off[k], Size(k),
                           Size(k + 1));
    return l;
  }
  double Online(const double* x, const double* t, LossKind loss, double* vel, Step s) const {
    const double l = Backprop(x, t, loss);
    for (int k = 0; k < n.num_layers; ++k)
      OnlineUpdate<0, 0>(In(x, k), D(k + 1), W(k), B(k), vel + n.w_off[k], vel + n.b_off[k],
                         s, Size(k), Size(k + 1));
    return l;
  }
};

std::size_t ScratchSize(const NetView& net) {
  return static_cast<std::size_t>(2 * net.total_units + net.max_width);
}

// Small dynamic nets use the stack; big ones the heap.
class Scratch {
 public:
  explicit Scratch(const NetView& net) {
    const std::size_t need = ScratchSize(net);
    if (need > stack_.size()) heap_.resize(need);
  }
  double* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

 private:
  std::array<double, 512> stack_;
  std::vector<double> heap_;
};

template <class Net>
SOTY_INLINE void UpdateFlat(const NetView& net, double* vel, const double* grad, double inv_b,
                            Step s) {
  double* w = net.params;
  const std::size_t nw = net.num_weights;
  for (std::size_t k = 0; k < nw; ++k) {
    const double g = grad[k] * inv_b + s.decay * w[k];
    vel[k] = s.mu * vel[k] - s.lr * g;
    w[k] += vel[k];
  }
  for (std::size_t k = nw; k < net.num_params; ++k) {
    vel[k] = s.mu * vel[k] - s.lr * grad[k] * inv_b;
    w[k] += vel[k];
  }
}

template <class Net>
SOTY_INLINE double EpochWith(const Net& kernel, const NetView& net, double* vel, double* grad,
                             const EpochArgs& e) {
  const int in = net.sizes[0];
  const int out = net.sizes[net.num_layers];
  const Step s{e.learning_rate, e.momentum, e.weight_decay};
  double total = 0.0;
  if (e.batch_size == 1) {
    for (std::int64_t k = 0; k < e.n; ++k) {
      const std::int64_t r = e.order[k];
      total += kernel.Online(e.X + r * in, e.T + r * out, e.loss, vel, s);
    }
    return total;
  }
  for (std::int64_t start = 0; start < e.n; start += e.batch_size) {
    const std::int64_t stop = std::min<std::int64_t>(e.n, start + e.batch_size);
    std::fill(grad, grad + net.num_params, 0.0);
    for (std::int64_t k = start; k < stop; ++k) {
      const std::int64_t r = e.order[k];
      total += kernel.Accumulate(e.X + r * in, e.T + r * out, e.loss, grad);
    }
    UpdateFlat<Net>(net, vel, grad, 1.0 / static_cast<double>(stop - start), s);
  }
  return total;
}

// Rows as vector lanes for the batched forward pass of the default net: kLanes rows at a
// time, activations stored [unit][lane]. Each output sums b + x_0 w_0 + x_1 w_1 + ... in the
// same order as LayerForward, so the results equal ForwardOne's bit for bit.
constexpr int kLanes = 8;

template <int In, int Out>
SOTY_INLINE void LanesLayer(const double* __restrict wt, const double* __restrict b,
                            const double* __restrict x, double* __restrict y, double a) {
  for (int o = 0; o < Out; ++o) {
    double acc[kLanes];
    SOTY_SIMD
    for (int r = 0; r < kLanes; ++r) acc[r] = b[o];
    for (int i = 0; i < In; ++i) {
      const double w = wt[i * Out + o];
      SOTY_SIMD
      for (int r = 0; r < kLanes; ++r) acc[r] += w * x[i * kLanes + r];
    }
    SOTY_SIMD
    for (int r = 0; r < kLanes; ++r) y[o * kLanes + r] = Sigmoid(acc[r], a);
  }
}

SOTY_INLINE void FixedRows(const NetView& net, const double* X, std::int64_t n, double* Y) {
  using F = Fixed;
  const double* p = net.params;
  const double a = net.slope;
  alignas(64) double x[F::N0 * kLanes], y1[F::N1 * kLanes], y2[F::N2 * kLanes],
      y3[F::N3 * kLanes];
  for (std::int64_t r0 = 0; r0 < n; r0 += kLanes) {
    const int rows = static_cast<int>(std::min<std::int64_t>(kLanes, n - r0));
    const double* src = X + r0 * F::N0;
    if (rows == kLanes) {
      SOTY_SIMD
      for (int r = 0; r < kLanes; ++r)
        for (int i = 0; i < F::N0; ++i) x[i * kLanes + r] = src[r * F::N0 + i];
    } else {
      std::fill(std::begin(x), std::end(x), 0.0);
      for (int r = 0; r < rows; ++r)
        for (int i = 0; i < F::N0; ++i) x[i * kLanes + r] = src[r * F::N0 + i];
    }
    LanesLayer<F::N0, F::N1>(p + net.w_off[0], p + net.b_off[0], x, y1, a);
    LanesLayer<F::N1, F::N2>(p + net.w_off[1], p + net.b_off[1], y1, y2, a);
    LanesLayer<F::N2, F::N3>(p + net.w_off[2], p + net.b_off[2], y2, y3, a);
    double* dst = Y + r0 * F::N3;
    for (int r = 0; r < rows; ++r)
      for (int o = 0; o < F::N3; ++o) dst[r * F::N3 + o] = y3[o * kLanes + r];
  }
}

}  // namespace

SOTY_NN_ENTRY void ForwardOne(const NetView& net, const double* x, double* out) {
  if (net.is_default) {
    alignas(64) double y1[Fixed::N1], y2[Fixed::N2];
    Fixed(net).Forward(x, y1, y2, out, nullptr);
    return;
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  d.Forward(x);
  std::copy_n(d.Output(), net.sizes[net.num_layers], out);
}

SOTY_NN_ENTRY void ForwardRows(const NetView& net, const double* X, std::int64_t n, double* Y) {
  if (net.is_default) {
    FixedRows(net, X, n, Y);
    return;
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  const int in = net.sizes[0];
  const int out = net.sizes[net.num_layers];
  for (std::int64_t r = 0; r < n; ++r) {
    d.Forward(X + r * in);
    std::copy_n(d.Output(), out, Y + r * out);
  }
}

SOTY_NN_ENTRY double TrainEpoch(const NetView& net, double* velocity, double* grad,
                                const EpochArgs& args) {
  assert(args.batch_size >= 1);
  if (net.is_default) return EpochWith(Fixed(net), net, velocity, grad, args);
  Scratch s(net);
  return EpochWith(Dynamic(net, s.data()), net, velocity, grad, args);
}

SOTY_NN_ENTRY double AccumulateGradient(const NetView& net, const double* X, const double* T,
                                        std::int64_t n, LossKind loss, double* grad) {
  const int in = net.sizes[0];
  const int out = net.sizes[net.num_layers];
  double total = 0.0;
  if (net.is_default) {
    const Fixed f(net);
    for (std::int64_t r = 0; r < n; ++r) total += f.Accumulate(X + r * in, T + r * out, loss, grad);
    return total;
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  for (std::int64_t r = 0; r < n; ++r) total += d.Accumulate(X + r * in, T + r * out, loss, grad);
  return total;
}

SOTY_NN_ENTRY double SumLoss(const NetView& net, const double* X, const double* T,
                             std::int64_t n, LossKind loss) {
  const int in = net.sizes[0];
  const int out = net.sizes[net.num_layers];
  double total = 0.0;
  if (net.is_default) {
    const Fixed f(net);
    for (std::int64_t r = 0; r < n; ++r) total += f.Loss(X + r * in, T + r * out, loss);
    return total;
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  for (std::int64_t r = 0; r < n; ++r) total += d.Loss(X + r * in, T + r * out, loss);
  return total;
}

}  // namespace soty::nn::detail

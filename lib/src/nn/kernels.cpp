// Numeric kernels of the MLP: forward, backpropagation, SGD with momentum.
//
// Two implementations share one memory layout (mlp_impl.hpp):
//  - the default 10-12-6-2 net runs hand-vectorised code on g++ vectors of 4 doubles, with
//    every layer's outputs padded to a multiple of 4 (12, 8, 4); padded weights, biases,
//    velocities and gradients stay exactly zero, because padded deltas are zeroed. Its
//    many-row paths (batched forward, mini-batches, LossAndGradient, SumLoss) put 8 rows in
//    the lanes of 8-double vectors instead;
//  - any other shape runs plain loops over the real sizes.
// The entry points are compiled for three instruction sets (x86-64 baseline, x86-64-v3 =
// AVX2+FMA, x86-64-v4 = AVX-512) and one of them is chosen once per process: the best this CPU
// has, or the one the environment variable SOTY_NN_KERNEL names (ChooseKernel). Each sum is
// taken in a fixed order, so a given variant repeats its results bit for bit; the batched
// forward pass computes exactly the same numbers as the single-row one. The baseline differs
// from the others in the last bits (v3 and v4 contract a*b+c into FMA; this file alone is
// built with -ffp-contract=fast); v3 and v4 agree bit for bit on the default net (fixed vector
// types) but not on other shapes (loops vectorised at each width). So a trained model can
// depend on the variant: SOTY_NN_KERNEL pins it (scripts/make-datasets.sh does;
// docs/development.md "Determinism").
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "nn/fast_exp.hpp"
#include "soty/core/error.hpp"
#include "nn/mlp_impl.hpp"

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && \
    !defined(SOTY_NN_NO_CLONES)
#define SOTY_NN_X86_VARIANTS 1
#endif
#define SOTY_INLINE inline __attribute__((always_inline))
// Vectorise the loop over outputs itself (needs -fopenmp-simd).
#define SOTY_SIMD _Pragma("omp simd")

namespace soty::nn::detail {
namespace {

// ---------------------------------------------------------------------------------------
// Any shape: scalar loops. W input-major with row stride `stride` (>= out).

// y = phi(b + x W). Also keeps the pre-activation in v if v != nullptr.
SOTY_INLINE void LayerForward(const double* __restrict wt, const double* __restrict b,
                              const double* __restrict x, double* __restrict y,
                              double* __restrict v, double a, int in, int out, int stride) {
  for (int o = 0; o < out; ++o) y[o] = b[o];
  for (int i = 0; i < in; ++i) {
    const double xi = x[i];
    const double* __restrict w = wt + static_cast<std::ptrdiff_t>(i) * stride;
    SOTY_SIMD
    for (int o = 0; o < out; ++o) y[o] += xi * w[o];
  }
  if (v != nullptr)
    for (int o = 0; o < out; ++o) v[o] = y[o];
  SOTY_SIMD
  for (int o = 0; o < out; ++o) y[o] = Sigmoid(y[o], a);
}

// log(1 + exp(z)) without overflow.
SOTY_INLINE double Softplus(double z) {
  return std::max(z, 0.0) + std::log1p(FastExp(-std::fabs(z)));
}

// Loss of one output given its activation y, pre-activation v and target t.
SOTY_INLINE double UnitLoss(double y, double v, double t, double a, LossKind loss) {
  if (loss == LossKind::kMse) {
    const double e = y - t;
    return 0.5 * e * e;
  }
  // -(t ln y + (1 - t) ln(1 - y)) with ln y = -softplus(-z), ln(1 - y) = -softplus(z) and
  // softplus(-z) = softplus(z) - z.
  const double z = a * v;
  return Softplus(z) - t * z;
}

// dLoss/dv of one output.
SOTY_INLINE double UnitDelta(double y, double t, double a, LossKind loss) {
  return loss == LossKind::kMse ? (y - t) * a * y * (1.0 - y) : a * (y - t);
}

struct Step {
  double lr;
  double mu;
  double decay;
};

struct Dynamic {
  static constexpr bool kMiniBatch = true;
  const NetView& n;
  double* scratch;  // y_1..y_L, d_1..d_L, v: 2 * total_units + max_width doubles
  Dynamic(const NetView& net, double* s) : n(net), scratch(s) {}

  int Size(int l) const { return n.sizes[l]; }
  double* W(int l) const { return n.params + n.w_off[l]; }
  double* B(int l) const { return n.params + n.b_off[l]; }
  double* Y(int l) const { return scratch + n.act_off[l]; }  // l >= 1
  double* D(int l) const { return scratch + n.total_units + n.act_off[l]; }
  double* V() const { return scratch + 2 * n.total_units; }
  const double* In(const double* x, int l) const { return l == 0 ? x : Y(l); }
  const double* Output() const { return Y(n.num_layers); }

  void Forward(const double* x) const {
    const int last = n.num_layers - 1;
    for (int l = 0; l < n.num_layers; ++l)
      LayerForward(W(l), B(l), In(x, l), Y(l + 1), l == last ? V() : nullptr, n.slope, Size(l),
                   Size(l + 1), n.stride[l]);
  }
  double Loss(const double* x, const double* t, LossKind loss) const {
    Forward(x);
    const int L = n.num_layers;
    double total = 0.0;
    for (int o = 0; o < Size(L); ++o) total += UnitLoss(Y(L)[o], V()[o], t[o], n.slope, loss);
    return total;
  }
  double Backprop(const double* x, const double* t, LossKind loss) const {
    const double total = Loss(x, t, loss);
    const int L = n.num_layers;
    for (int o = 0; o < Size(L); ++o) D(L)[o] = UnitDelta(Y(L)[o], t[o], n.slope, loss);
    for (int k = L - 1; k >= 1; --k) {
      const int in = Size(k);
      const int out = Size(k + 1);
      const double* d_out = D(k + 1);
      for (int i = 0; i < in; ++i) {
        const double* w = W(k) + static_cast<std::ptrdiff_t>(i) * n.stride[k];
        double s = 0.0;
        for (int o = 0; o < out; ++o) s += w[o] * d_out[o];
        const double y = Y(k)[i];
        D(k)[i] = n.slope * y * (1.0 - y) * s;
      }
    }
    return total;
  }
  double Accumulate(const double* x, const double* t, LossKind loss, double* g) const {
    const double total = Backprop(x, t, loss);
    for (int k = 0; k < n.num_layers; ++k) {
      const double* xin = In(x, k);
      const double* d = D(k + 1);
      const int out = Size(k + 1);
      for (int i = 0; i < Size(k); ++i) {
        double* __restrict gw = g + n.w_off[k] + static_cast<std::ptrdiff_t>(i) * n.stride[k];
        const double xi = xin[i];
        SOTY_SIMD
        for (int o = 0; o < out; ++o) gw[o] += xi * d[o];
      }
      double* __restrict gb = g + n.b_off[k];
      for (int o = 0; o < out; ++o) gb[o] += d[o];
    }
    return total;
  }
  double Online(const double* x, const double* t, LossKind loss, double* vel, Step s) const {
    const double total = Backprop(x, t, loss);
    for (int k = 0; k < n.num_layers; ++k) {
      const double* xin = In(x, k);
      const double* d = D(k + 1);
      const int out = Size(k + 1);
      for (int i = 0; i < Size(k); ++i) {
        const std::size_t off = n.w_off[k] + static_cast<std::size_t>(i) * n.stride[k];
        double* __restrict w = n.params + off;
        double* __restrict v = vel + off;
        const double xi = xin[i];
        SOTY_SIMD
        for (int o = 0; o < out; ++o) {
          v[o] = s.mu * v[o] - s.lr * (xi * d[o] + s.decay * w[o]);
          w[o] += v[o];
        }
      }
      double* __restrict b = B(k);
      double* __restrict vb = vel + n.b_off[k];
      for (int o = 0; o < out; ++o) {
        vb[o] = s.mu * vb[o] - s.lr * d[o];
        b[o] += vb[o];
      }
    }
    return total;
  }
};

// Small dynamic nets use the stack; big ones the heap.
class Scratch {
 public:
  explicit Scratch(const NetView& net) {
    const std::size_t need = static_cast<std::size_t>(2 * net.total_units + net.max_width);
    if (need > stack_.size()) heap_.resize(need);
  }
  double* data() { return heap_.empty() ? stack_.data() : heap_.data(); }

 private:
  std::array<double, 512> stack_;
  std::vector<double> heap_;
};

// ---------------------------------------------------------------------------------------
// The default 10-12-6-2 net on vectors of 4 doubles.

using V4 = VecD4;
using V8 = VecD8;

SOTY_INLINE V4 Load(const double* p) {
  V4 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
SOTY_INLINE void Store(double* p, V4 v) { std::memcpy(p, &v, sizeof v); }
SOTY_INLINE V4 Splat(double x) { return V4{} + x; }
// Lane j of v in every lane, from registers: a store followed by narrow reloads would stall
// on store-to-load forwarding.
// Lanes i0..i3 of the concatenation a:b (g++'s __builtin_shuffle, clang's
// __builtin_shufflevector: clang builds the fuzzers, scripts/fuzz.sh).
#if defined(__clang__)
#define SOTY_SHUFFLE(a, b, i0, i1, i2, i3) __builtin_shufflevector(a, b, i0, i1, i2, i3)
#else
#define SOTY_SHUFFLE(a, b, i0, i1, i2, i3) __builtin_shuffle(a, b, VecI4{i0, i1, i2, i3})
#endif
template <int J>
SOTY_INLINE V4 Lane(V4 v) {
  return SOTY_SHUFFLE(v, v, J, J, J, J);
}
// {sum p0, sum p1, sum p2, sum p3}, each summed as (x0 + x1) + (x2 + x3).
SOTY_INLINE V4 Sums(V4 p0, V4 p1, V4 p2, V4 p3) {
  const V4 a = SOTY_SHUFFLE(p0, p1, 0, 4, 2, 6) + SOTY_SHUFFLE(p0, p1, 1, 5, 3, 7);
  const V4 b = SOTY_SHUFFLE(p2, p3, 0, 4, 2, 6) + SOTY_SHUFFLE(p2, p3, 1, 5, 3, 7);
  return SOTY_SHUFFLE(a, b, 0, 1, 4, 5) + SOTY_SHUFFLE(a, b, 2, 3, 6, 7);
}
// f(std::integral_constant<int, 0>) ... f(std::integral_constant<int, N - 1>), unrolled.
template <int N, class F, int... I>
SOTY_INLINE void UnrollImpl(F&& f, std::integer_sequence<int, I...>) {
  (f(std::integral_constant<int, I>{}), ...);
}
template <int N, class F>
SOTY_INLINE void Unroll(F&& f) {
  UnrollImpl<N>(f, std::make_integer_sequence<int, N>{});
}

struct Fixed {
  // Real and padded widths; the padded ones are the row strides of W and the bias lengths.
  static constexpr int N0 = 10, N1 = 12, N2 = 6, N3 = 2;
  static constexpr int P1 = 12, P2 = 8, P3 = 4;
  static constexpr int K1 = P1 / 4, K2 = P2 / 4;  // vectors per row

  double* w0;
  double* w1;
  double* w2;
  double* b0;
  double* b1;
  double* b2;
  double a;

  explicit Fixed(const NetView& n)
      : w0(n.params + n.w_off[0]),
        w1(n.params + n.w_off[1]),
        w2(n.params + n.w_off[2]),
        b0(n.params + n.b_off[0]),
        b1(n.params + n.b_off[1]),
        b2(n.params + n.b_off[2]),
        a(n.slope) {}

  // Activations of one row; padded lanes hold phi(0) and are never read as inputs.
  struct Acts {
    V4 y1[K1];
    V4 y2[K2];
    V4 y3;
    V4 v3;
  };

  // Each unit sums (b + x0 w0 + x2 w2 + ...) + (x1 w1 + x3 w3 + ...): two chains of
  // multiply-adds halve the latency, which bounds online training.
  SOTY_INLINE void Forward(const double* x, Acts& s) const {
    V4 h[2][K1];
    for (int k = 0; k < K1; ++k) {
      h[0][k] = Load(b0 + 4 * k);
      h[1][k] = V4{};
    }
    for (int i = 0; i < N0; ++i) {
      const V4 xi = Splat(x[i]);
      for (int k = 0; k < K1; ++k) h[i & 1][k] += xi * Load(w0 + i * P1 + 4 * k);
    }
    for (int k = 0; k < K1; ++k) s.y1[k] = Sigmoid(h[0][k] + h[1][k], a);
    V4 g[2][K2];
    for (int k = 0; k < K2; ++k) {
      g[0][k] = Load(b1 + 4 * k);
      g[1][k] = V4{};
    }
    Unroll<N1>([&](auto I) {
      constexpr int i = decltype(I)::value;
      const V4 yi = Lane<i % 4>(s.y1[i / 4]);
      for (int k = 0; k < K2; ++k) g[i & 1][k] += yi * Load(w1 + i * P2 + 4 * k);
    });
    for (int k = 0; k < K2; ++k) s.y2[k] = Sigmoid(g[0][k] + g[1][k], a);
    V4 o[2] = {Load(b2), V4{}};
    Unroll<N2>([&](auto I) {
      constexpr int i = decltype(I)::value;
      o[i & 1] += Lane<i % 4>(s.y2[i / 4]) * Load(w2 + i * P3);
    });
    s.v3 = o[0] + o[1];
    s.y3 = Sigmoid(s.v3, a);
  }

  // Forward and backward of one row: deltas of each layer, padded lanes exactly 0.
  struct Deltas {
    V4 d1[K1];
    V4 d2[K2];
    V4 d3;
  };

  SOTY_INLINE double Backprop(const double* x, const double* t, LossKind loss, Acts& s,
                              Deltas& d) const {
    Forward(x, s);
    const V4 tv = {t[0], t[1], 0.0, 0.0};
    const V4 mask = {1.0, 1.0, 0.0, 0.0};
    const V4 y = s.y3;
    const V4 e = y - tv;
    double total;
    if (loss == LossKind::kMse) {
      d.d3 = e * a * y * (1.0 - y) * mask;
      total = 0.5 * (e[0] * e[0] + e[1] * e[1]);
    } else {
      d.d3 = a * e * mask;
      total = UnitLoss(y[0], s.v3[0], t[0], a, loss) + UnitLoss(y[1], s.v3[1], t[1], a, loss);
    }
    // d2[i] = a y2 (1 - y2) sum_o W2[i][o] d3[o] for the 6 real units; lanes 6, 7 zero.
    V4 p2[P2];
    for (int i = 0; i < N2; ++i) p2[i] = Load(w2 + i * P3) * d.d3;
    for (int i = N2; i < P2; ++i) p2[i] = V4{};
    for (int k = 0; k < K2; ++k) {
      const V4 yk = s.y2[k];
      d.d2[k] = a * yk * (1.0 - yk) * Sums(p2[4 * k], p2[4 * k + 1], p2[4 * k + 2], p2[4 * k + 3]);
    }
    V4 p1[P1];
    for (int i = 0; i < N1; ++i) {
      V4 p = Load(w1 + i * P2) * d.d2[0];
      for (int k = 1; k < K2; ++k) p += Load(w1 + i * P2 + 4 * k) * d.d2[k];
      p1[i] = p;
    }
    for (int k = 0; k < K1; ++k) {
      const V4 yk = s.y1[k];
      d.d1[k] = a * yk * (1.0 - yk) * Sums(p1[4 * k], p1[4 * k + 1], p1[4 * k + 2], p1[4 * k + 3]);
    }
    return total;
  }

  // v = mu v - lr (x d + decay w); w += v, for one padded row of 4.
  SOTY_INLINE static void Update(double* w, double* v, V4 g, Step st, bool bias) {
    const V4 wv = Load(w);
    V4 grad = g;
    if (!bias) grad += st.decay * wv;
    const V4 vv = st.mu * Load(v) - st.lr * grad;
    Store(v, vv);
    Store(w, wv + vv);
  }

  SOTY_INLINE double Online(const double* x, const double* t, LossKind loss, double* vel,
                            Step st, const NetView& n) const {
    Acts s;
    Deltas d;
    const double total = Backprop(x, t, loss, s, d);
    double* v0 = vel + n.w_off[0];
    double* v1 = vel + n.w_off[1];
    double* v2 = vel + n.w_off[2];
    for (int i = 0; i < N0; ++i) {
      const V4 xi = Splat(x[i]);
      for (int k = 0; k < K1; ++k)
        Update(w0 + i * P1 + 4 * k, v0 + i * P1 + 4 * k, xi * d.d1[k], st, false);
    }
    Unroll<N1>([&](auto I) {
      constexpr int i = decltype(I)::value;
      const V4 yi = Lane<i % 4>(s.y1[i / 4]);
      for (int k = 0; k < K2; ++k)
        Update(w1 + i * P2 + 4 * k, v1 + i * P2 + 4 * k, yi * d.d2[k], st, false);
    });
    Unroll<N2>([&](auto I) {
      constexpr int i = decltype(I)::value;
      Update(w2 + i * P3, v2 + i * P3, Lane<i % 4>(s.y2[i / 4]) * d.d3, st, false);
    });
    double* vb0 = vel + n.b_off[0];
    double* vb1 = vel + n.b_off[1];
    double* vb2 = vel + n.b_off[2];
    for (int k = 0; k < K1; ++k) Update(b0 + 4 * k, vb0 + 4 * k, d.d1[k], st, true);
    for (int k = 0; k < K2; ++k) Update(b1 + 4 * k, vb1 + 4 * k, d.d2[k], st, true);
    Update(b2, vb2, d.d3, st, true);
    return total;
  }
};

// Rows as vector lanes for the batched forward pass of the default net: 8 rows at a time,
// activations stored [unit][lane]. Each unit is summed in the same order and with the same
// operations as in Fixed::Forward, so the results are identical.
constexpr int kLanes = 8;

// The default net's weights and biases, each broadcast to all 8 lanes once (0.0 + w: the
// same numbers, -0.0 aside), so the lane kernels' multiply-adds take them straight from
// memory instead of paying an add and a broadcast per use. Weights [in][out], unpadded.
struct SplatNet {
  V8 w0[Fixed::N0 * Fixed::N1];
  V8 w1[Fixed::N1 * Fixed::N2];
  V8 w2[Fixed::N2 * Fixed::N3];
  V8 b0[Fixed::N1];
  V8 b1[Fixed::N2];
  V8 b2[Fixed::N3];

  SOTY_INLINE void Load(const NetView& net) {
    using F = Fixed;
    const double* p = net.params;
    for (int i = 0; i < F::N0; ++i)
      for (int o = 0; o < F::N1; ++o) w0[i * F::N1 + o] = V8{} + p[net.w_off[0] + i * F::P1 + o];
    for (int i = 0; i < F::N1; ++i)
      for (int o = 0; o < F::N2; ++o) w1[i * F::N2 + o] = V8{} + p[net.w_off[1] + i * F::P2 + o];
    for (int i = 0; i < F::N2; ++i)
      for (int o = 0; o < F::N3; ++o) w2[i * F::N3 + o] = V8{} + p[net.w_off[2] + i * F::P3 + o];
    for (int o = 0; o < F::N1; ++o) b0[o] = V8{} + p[net.b_off[0] + o];
    for (int o = 0; o < F::N2; ++o) b1[o] = V8{} + p[net.b_off[1] + o];
    for (int o = 0; o < F::N3; ++o) b2[o] = V8{} + p[net.b_off[2] + o];
  }
};

// y = phi(b + x W) per lane; wt: shape = [In][Out]. Also keeps b + x W in v if v != nullptr.
template <int In, int Out>
SOTY_INLINE void LanesLayer(const V8* __restrict wt, const V8* __restrict b,
                            const V8* __restrict x, V8* __restrict y, V8* __restrict v,
                            double a) {
  for (int o = 0; o < Out; ++o) {
    V8 acc[2] = {b[o], V8{}};
    for (int i = 0; i < In; ++i) acc[i & 1] += wt[i * Out + o] * x[i];
    const V8 sum = acc[0] + acc[1];
    if (v != nullptr) v[o] = sum;
    y[o] = Sigmoid(sum, a);
  }
}

SOTY_INLINE void FixedRows(const NetView& net, const double* X, std::int64_t n, double* Y) {
  using F = Fixed;
  const double a = net.slope;
  SplatNet w;
  w.Load(net);
  V8 x[F::N0] = {}, y1[F::N1] = {}, y2[F::N2] = {}, y3[F::N3] = {};
  alignas(64) double block[F::N0 * kLanes];
  for (std::int64_t r0 = 0; r0 < n; r0 += kLanes) {
    const int rows = static_cast<int>(std::min<std::int64_t>(kLanes, n - r0));
    const double* src = X + r0 * F::N0;
    if (rows < kLanes) {
      std::fill(std::begin(block), std::end(block), 0.0);
      std::copy_n(src, rows * F::N0, block);
      src = block;
    }
    for (int i = 0; i < F::N0; ++i)
      x[i] = V8{src[i],              src[F::N0 + i],     src[2 * F::N0 + i],
                src[3 * F::N0 + i], src[4 * F::N0 + i], src[5 * F::N0 + i],
                src[6 * F::N0 + i], src[7 * F::N0 + i]};
    LanesLayer<F::N0, F::N1>(w.w0, w.b0, x, y1, nullptr, a);
    LanesLayer<F::N1, F::N2>(w.w1, w.b1, y1, y2, nullptr, a);
    LanesLayer<F::N2, F::N3>(w.w2, w.b2, y2, y3, nullptr, a);
    double* dst = Y + r0 * F::N3;
    for (int r = 0; r < rows; ++r) {
      dst[r * F::N3] = y3[0][r];
      dst[r * F::N3 + 1] = y3[1][r];
    }
  }
}

// Mini-batches of the default net with rows as vector lanes: 8 rows at a time go forward
// (LanesLayer, the same numbers as Fixed::Forward) and backward together, and every weight's
// gradient is accumulated per lane, G[param][lane] += input[lane] * delta[lane]; a batch ends
// with one horizontal sum per parameter. The sum over the batch's rows is thus taken in
// another order than row by row (lanes first, then a fixed tree over the 8 lanes): the same
// gradient within rounding (tests/nn/trainer_test.cpp bounds the difference).
struct LaneGrad {
  V8 w0[Fixed::N0][Fixed::N1];
  V8 w1[Fixed::N1][Fixed::N2];
  V8 w2[Fixed::N2][Fixed::N3];
  V8 b0[Fixed::N1];
  V8 b1[Fixed::N2];
  V8 b2[Fixed::N3];
};

// Rows rows[0 .. count) of X and T (count <= 8) into lanes; lanes >= count get zero inputs.
SOTY_INLINE void LoadLanes(const double* X, const double* T, const std::int64_t* rows,
                           std::int64_t first, int count, V8* x, V8* t) {
  using F = Fixed;
  for (int i = 0; i < F::N0; ++i) x[i] = V8{};
  t[0] = V8{};
  t[1] = V8{};
  for (int r = 0; r < count; ++r) {
    const std::int64_t row = rows != nullptr ? rows[r] : first + r;
    const double* xr = X + row * F::N0;
    for (int i = 0; i < F::N0; ++i) x[i][r] = xr[i];
    t[0][r] = T[row * F::N3];
    t[1][r] = T[row * F::N3 + 1];
  }
}

// The activations of 8 rows in lanes, with the output layer's pre-activation v3; the same
// operations in the same order as Fixed::Forward.
struct LaneActs {
  V8 y1[Fixed::N1];
  V8 y2[Fixed::N2];
  V8 v3[Fixed::N3];
  V8 y3[Fixed::N3];
};

SOTY_INLINE void LanesForward(const SplatNet& w, double a, const V8* x, LaneActs& s) {
  using F = Fixed;
  LanesLayer<F::N0, F::N1>(w.w0, w.b0, x, s.y1, nullptr, a);
  LanesLayer<F::N1, F::N2>(w.w1, w.b1, s.y1, s.y2, nullptr, a);
  LanesLayer<F::N2, F::N3>(w.w2, w.b2, s.y2, s.y3, s.v3, a);
}

// Forward and backward of up to 8 rows; adds to G and returns the summed loss of the rows,
// added row after row.
SOTY_INLINE double LanesBackprop(const SplatNet& w, double a, const V8* x, const V8* t,
                                 int count, LossKind loss, LaneGrad& G) {
  using F = Fixed;
  LaneActs acts;
  LanesForward(w, a, x, acts);
  const V8* y1 = acts.y1;
  const V8* y2 = acts.y2;
  const V8* v3 = acts.v3;
  const V8* y3 = acts.y3;
  V8 mask;
  for (int r = 0; r < kLanes; ++r) mask[r] = r < count ? 1.0 : 0.0;
  double total = 0.0;
  V8 d3[F::N3];
  for (int o = 0; o < F::N3; ++o) {
    const V8 e = y3[o] - t[o];
    d3[o] = (loss == LossKind::kMse ? e * a * y3[o] * (1.0 - y3[o]) : a * e) * mask;
  }
  for (int r = 0; r < count; ++r)
    total += UnitLoss(y3[0][r], v3[0][r], t[0][r], a, loss) +
             UnitLoss(y3[1][r], v3[1][r], t[1][r], a, loss);
  V8 d2[F::N2];
  for (int i = 0; i < F::N2; ++i) {
    const V8 s = w.w2[i * F::N3] * d3[0] + w.w2[i * F::N3 + 1] * d3[1];
    d2[i] = a * y2[i] * (1.0 - y2[i]) * s;
  }
  V8 d1[F::N1];
  for (int i = 0; i < F::N1; ++i) {
    V8 s[2] = {V8{}, V8{}};
    for (int o = 0; o < F::N2; ++o) s[o & 1] += w.w1[i * F::N2 + o] * d2[o];
    d1[i] = a * y1[i] * (1.0 - y1[i]) * (s[0] + s[1]);
  }
  for (int i = 0; i < F::N0; ++i)
    for (int o = 0; o < F::N1; ++o) G.w0[i][o] += x[i] * d1[o];
  for (int i = 0; i < F::N1; ++i)
    for (int o = 0; o < F::N2; ++o) G.w1[i][o] += y1[i] * d2[o];
  for (int i = 0; i < F::N2; ++i)
    for (int o = 0; o < F::N3; ++o) G.w2[i][o] += y2[i] * d3[o];
  for (int o = 0; o < F::N1; ++o) G.b0[o] += d1[o];
  for (int o = 0; o < F::N2; ++o) G.b1[o] += d2[o];
  for (int o = 0; o < F::N3; ++o) G.b2[o] += d3[o];
  return total;
}

// ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)).
SOTY_INLINE double LaneSum(V8 v) {
  const V4 lo = {v[0], v[1], v[2], v[3]};
  const V4 hi = {v[4], v[5], v[6], v[7]};
  const V4 q = lo + hi;
  return (q[0] + q[2]) + (q[1] + q[3]);
}

// grad (padded input-major layout) += the lane sums of G; G is reset to zero.
SOTY_INLINE void ReduceLanes(const NetView& net, LaneGrad& G, double* grad) {
  using F = Fixed;
  double* g0 = grad + net.w_off[0];
  double* g1 = grad + net.w_off[1];
  double* g2 = grad + net.w_off[2];
  for (int i = 0; i < F::N0; ++i)
    for (int o = 0; o < F::N1; ++o) g0[i * F::P1 + o] += LaneSum(G.w0[i][o]);
  for (int i = 0; i < F::N1; ++i)
    for (int o = 0; o < F::N2; ++o) g1[i * F::P2 + o] += LaneSum(G.w1[i][o]);
  for (int i = 0; i < F::N2; ++i)
    for (int o = 0; o < F::N3; ++o) g2[i * F::P3 + o] += LaneSum(G.w2[i][o]);
  for (int o = 0; o < F::N1; ++o) grad[net.b_off[0] + o] += LaneSum(G.b0[o]);
  for (int o = 0; o < F::N2; ++o) grad[net.b_off[1] + o] += LaneSum(G.b1[o]);
  for (int o = 0; o < F::N3; ++o) grad[net.b_off[2] + o] += LaneSum(G.b2[o]);
  std::memset(static_cast<void*>(&G), 0, sizeof G);
}

// Rows [first, first + n) of X, T, or rows order[0 .. n) when order != nullptr: adds the
// gradient of their summed loss to grad and returns that loss.
SOTY_INLINE double FixedAccumulateLanes(const NetView& net, const double* X, const double* T,
                                        const std::int64_t* order, std::int64_t first,
                                        std::int64_t n, LossKind loss, LaneGrad& G,
                                        double* grad) {
  double total = 0.0;
  SplatNet w;
  w.Load(net);
  V8 x[Fixed::N0], t[Fixed::N3];
  for (std::int64_t k = 0; k < n; k += kLanes) {
    const int count = static_cast<int>(std::min<std::int64_t>(kLanes, n - k));
    LoadLanes(X, T, order != nullptr ? order + k : nullptr, first + k, count, x, t);
    total += LanesBackprop(w, net.slope, x, t, count, loss, G);
  }
  ReduceLanes(net, G, grad);
  return total;
}

SOTY_INLINE void UpdateFlat(const NetView& net, double* vel, const double* grad, double inv_b,
                            Step s) {
  double* __restrict w = net.params;
  const std::size_t nw = net.num_weights;
  SOTY_SIMD
  for (std::size_t k = 0; k < nw; ++k) {
    vel[k] = s.mu * vel[k] - s.lr * (grad[k] * inv_b + s.decay * w[k]);
    w[k] += vel[k];
  }
  SOTY_SIMD
  for (std::size_t k = nw; k < net.num_params; ++k) {
    vel[k] = s.mu * vel[k] - s.lr * (grad[k] * inv_b);
    w[k] += vel[k];
  }
}

template <class Kernel>
SOTY_INLINE double EpochWith(const Kernel& kernel, const NetView& net, double* vel,
                             double* grad, const EpochArgs& e) {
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
  if constexpr (Kernel::kMiniBatch) {
  for (std::int64_t start = 0; start < e.n; start += e.batch_size) {
    const std::int64_t stop = std::min<std::int64_t>(e.n, start + e.batch_size);
    std::fill(grad, grad + net.num_params, 0.0);
    for (std::int64_t k = start; k < stop; ++k) {
      const std::int64_t r = e.order[k];
      total += kernel.Accumulate(e.X + r * in, e.T + r * out, e.loss, grad);
    }
    UpdateFlat(net, vel, grad, 1.0 / static_cast<double>(stop - start), s);
  }
  }
  return total;
}

// Mini-batch epoch of the default net (batch_size > 1) on lanes.
SOTY_INLINE double FixedMiniBatchEpoch(const NetView& net, double* vel, double* grad,
                                       const EpochArgs& e) {
  const Step s{e.learning_rate, e.momentum, e.weight_decay};
  LaneGrad G;
  std::memset(static_cast<void*>(&G), 0, sizeof G);
  double total = 0.0;
  for (std::int64_t start = 0; start < e.n; start += e.batch_size) {
    const std::int64_t stop = std::min<std::int64_t>(e.n, start + e.batch_size);
    std::fill(grad, grad + net.num_params, 0.0);
    total += FixedAccumulateLanes(net, e.X, e.T, e.order + start, 0, stop - start, e.loss, G,
                                  grad);
    UpdateFlat(net, vel, grad, 1.0 / static_cast<double>(stop - start), s);
  }
  return total;
}

// The default net's online step in the interface EpochWith expects.
struct FixedKernel {
  static constexpr bool kMiniBatch = false;  // FixedMiniBatchEpoch does those
  Fixed f;
  const NetView& n;
  SOTY_INLINE double Online(const double* x, const double* t, LossKind l, double* v,
                            Step s) const {
    return f.Online(x, t, l, v, s, n);
  }
};

SOTY_INLINE void ForwardOneBody(const NetView& net, const double* x, double* out) {
  if (net.is_default) {
    Fixed::Acts s;
    Fixed(net).Forward(x, s);
    out[0] = s.y3[0];
    out[1] = s.y3[1];
    return;
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  d.Forward(x);
  std::copy_n(d.Output(), net.sizes[net.num_layers], out);
}

SOTY_INLINE void ForwardRowsBody(const NetView& net, const double* X, std::int64_t n, double* Y) {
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

SOTY_INLINE double TrainEpochBody(const NetView& net, double* velocity, double* grad,
                                const EpochArgs& args) {
  assert(args.batch_size >= 1);
  if (net.is_default) {
    if (args.batch_size > 1) return FixedMiniBatchEpoch(net, velocity, grad, args);
    return EpochWith(FixedKernel{Fixed(net), net}, net, velocity, grad, args);
  }
  Scratch s(net);
  return EpochWith(Dynamic(net, s.data()), net, velocity, grad, args);
}

SOTY_INLINE double AccumulateGradientBody(const NetView& net, const double* X, const double* T,
                                        std::int64_t n, LossKind loss, double* grad) {
  const int in = net.sizes[0];
  const int out = net.sizes[net.num_layers];
  double total = 0.0;
  if (net.is_default) {
    LaneGrad G;
    std::memset(static_cast<void*>(&G), 0, sizeof G);
    return FixedAccumulateLanes(net, X, T, nullptr, 0, n, loss, G, grad);
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  for (std::int64_t r = 0; r < n; ++r) total += d.Accumulate(X + r * in, T + r * out, loss, grad);
  return total;
}

SOTY_INLINE double SumLossBody(const NetView& net, const double* X, const double* T,
                             std::int64_t n, LossKind loss) {
  const int in = net.sizes[0];
  const int out = net.sizes[net.num_layers];
  double total = 0.0;
  if (net.is_default) {
    // Rows in lanes (outputs identical to Fixed::Forward's); each row's loss from its two
    // outputs, added in row order: the same bits as a row-by-row loop.
    V8 x[Fixed::N0], t[Fixed::N3];
    LaneActs s;
    const double a = net.slope;
    SplatNet w;
    w.Load(net);
    for (std::int64_t k = 0; k < n; k += kLanes) {
      const int count = static_cast<int>(std::min<std::int64_t>(kLanes, n - k));
      LoadLanes(X, T, nullptr, k, count, x, t);
      LanesForward(w, a, x, s);
      for (int r = 0; r < count; ++r)
        total += UnitLoss(s.y3[0][r], s.v3[0][r], t[0][r], a, loss) +
                 UnitLoss(s.y3[1][r], s.v3[1][r], t[1][r], a, loss);
    }
    return total;
  }
  Scratch s(net);
  const Dynamic d(net, s.data());
  for (std::int64_t r = 0; r < n; ++r) total += d.Loss(X + r * in, T + r * out, loss);
  return total;
}

// One set of entry points per instruction set: the same bodies, inlined into functions compiled
// for that target (the callees are all SOTY_INLINE, so nothing runs at another target).
#define SOTY_NN_VARIANT(SUFFIX, TARGET)                                                       \
  TARGET void ForwardOne##SUFFIX(const NetView& net, const double* x, double* out) {          \
    ForwardOneBody(net, x, out);                                                              \
  }                                                                                           \
  TARGET void ForwardRows##SUFFIX(const NetView& net, const double* X, std::int64_t n,        \
                                  double* Y) {                                                \
    ForwardRowsBody(net, X, n, Y);                                                            \
  }                                                                                           \
  TARGET double TrainEpoch##SUFFIX(const NetView& net, double* velocity, double* grad,        \
                                   const EpochArgs& args) {                                   \
    return TrainEpochBody(net, velocity, grad, args);                                         \
  }                                                                                           \
  TARGET double AccumulateGradient##SUFFIX(const NetView& net, const double* X,               \
                                           const double* T, std::int64_t n, LossKind loss,    \
                                           double* grad) {                                    \
    return AccumulateGradientBody(net, X, T, n, loss, grad);                                  \
  }                                                                                           \
  TARGET double SumLoss##SUFFIX(const NetView& net, const double* X, const double* T,         \
                                std::int64_t n, LossKind loss) {                              \
    return SumLossBody(net, X, T, n, loss);                                                   \
  }                                                                                           \
  constexpr KernelTable kTable##SUFFIX = {ForwardOne##SUFFIX, ForwardRows##SUFFIX,            \
                                          TrainEpoch##SUFFIX, AccumulateGradient##SUFFIX,     \
                                          SumLoss##SUFFIX};

SOTY_NN_VARIANT(Baseline, )
#ifdef SOTY_NN_X86_VARIANTS
SOTY_NN_VARIANT(V3, __attribute__((target("arch=x86-64-v3"))))
SOTY_NN_VARIANT(V4, __attribute__((target("arch=x86-64-v4"))))
#endif
#undef SOTY_NN_VARIANT

bool CpuHas(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kBaseline:
      return true;
#ifdef SOTY_NN_X86_VARIANTS
    case KernelIsa::kV3:
      return __builtin_cpu_supports("x86-64-v3");
    case KernelIsa::kV4:
      return __builtin_cpu_supports("x86-64-v4");
#endif
    default:
      return false;
  }
}

const KernelTable& Active() {
  static const KernelTable& table = KernelsFor(ChooseKernel(std::getenv("SOTY_NN_KERNEL")));
  return table;
}

}  // namespace

std::string_view KernelIsaName(KernelIsa isa) {
  switch (isa) {
    case KernelIsa::kBaseline: return "x86-64";
    case KernelIsa::kV3: return "x86-64-v3";
    case KernelIsa::kV4: return "x86-64-v4";
  }
  return "?";
}

KernelIsa ChooseKernel(const char* setting) {
  const std::string s = setting == nullptr ? "" : setting;
  if (s.empty() || s == "auto") {
    for (KernelIsa isa : {KernelIsa::kV4, KernelIsa::kV3}) {
      if (CpuHas(isa)) return isa;
    }
    return KernelIsa::kBaseline;
  }
  for (KernelIsa isa : {KernelIsa::kBaseline, KernelIsa::kV3, KernelIsa::kV4}) {
    if (s != KernelIsaName(isa)) continue;
    if (!CpuHas(isa)) {
      throw UsageError("SOTY_NN_KERNEL=" + s + ": this CPU (or this build) cannot run the " + s +
                       " kernels; use x86-64, or unset it");
    }
    return isa;
  }
  throw UsageError("SOTY_NN_KERNEL=" + s +
                   ": not a kernel variant (auto, x86-64, x86-64-v3 or x86-64-v4)");
}

bool KernelAvailable(KernelIsa isa) { return CpuHas(isa); }

const KernelTable& KernelsFor(KernelIsa isa) {
  assert(CpuHas(isa));
  switch (isa) {
#ifdef SOTY_NN_X86_VARIANTS
    case KernelIsa::kV4: return kTableV4;
    case KernelIsa::kV3: return kTableV3;
#endif
    default: return kTableBaseline;
  }
}

KernelIsa ActiveKernel() {
  const KernelTable& t = Active();
#ifdef SOTY_NN_X86_VARIANTS
  if (&t == &kTableV4) return KernelIsa::kV4;
  if (&t == &kTableV3) return KernelIsa::kV3;
#endif
  return KernelIsa::kBaseline;
}

void ForwardOne(const NetView& net, const double* x, double* out) {
  Active().forward_one(net, x, out);
}
void ForwardRows(const NetView& net, const double* X, std::int64_t n, double* Y) {
  Active().forward_rows(net, X, n, Y);
}
double TrainEpoch(const NetView& net, double* velocity, double* grad, const EpochArgs& args) {
  assert(args.batch_size >= 1);
  return Active().train_epoch(net, velocity, grad, args);
}
double AccumulateGradient(const NetView& net, const double* X, const double* T, std::int64_t n,
                          LossKind loss, double* grad) {
  return Active().accumulate_gradient(net, X, T, n, loss, grad);
}
double SumLoss(const NetView& net, const double* X, const double* T, std::int64_t n,
               LossKind loss) {
  return Active().sum_loss(net, X, T, n, loss);
}

}  // namespace soty::nn::detail

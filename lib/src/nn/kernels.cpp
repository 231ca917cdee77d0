// Numeric kernels of the MLP: forward, backpropagation, SGD with momentum.
//
// Two implementations share one memory layout (mlp_impl.hpp):
//  - the default 10-12-6-2 net runs hand-vectorised code on g++ vectors of 4 doubles, with
//    every layer's outputs padded to a multiple of 4 (12, 8, 4); padded weights, biases,
//    velocities and gradients stay exactly zero, because padded deltas are zeroed;
//  - any other shape runs plain loops over the real sizes.
// The entry points are compiled for three instruction sets (x86-64 baseline, AVX2+FMA,
// AVX-512) and the best one is picked at load time (g++ target_clones). Each sum is taken in
// a fixed order, so a given build on a given machine repeats its results bit for bit; the
// batched forward pass computes exactly the same numbers as the single-row one.
#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <cstring>
#include <type_traits>
#include <utility>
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
  static constexpr bool kPairs = false;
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
template <int J>
SOTY_INLINE V4 Lane(V4 v) {
  return __builtin_shuffle(v, VecI4{J, J, J, J});
}
// {sum p0, sum p1, sum p2, sum p3}, each summed as (x0 + x1) + (x2 + x3).
SOTY_INLINE V4 Sums(V4 p0, V4 p1, V4 p2, V4 p3) {
  const V4 a = __builtin_shuffle(p0, p1, VecI4{0, 4, 2, 6}) +
               __builtin_shuffle(p0, p1, VecI4{1, 5, 3, 7});
  const V4 b = __builtin_shuffle(p2, p3, VecI4{0, 4, 2, 6}) +
               __builtin_shuffle(p2, p3, VecI4{1, 5, 3, 7});
  return __builtin_shuffle(a, b, VecI4{0, 1, 4, 5}) + __builtin_shuffle(a, b, VecI4{2, 3, 6, 7});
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

  SOTY_INLINE double Loss(const double* x, const double* t, LossKind loss) const {
    Acts s;
    Forward(x, s);
    return UnitLoss(s.y3[0], s.v3[0], t[0], a, loss) + UnitLoss(s.y3[1], s.v3[1], t[1], a, loss);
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

  // gw += x d (one row of each layer at a time), gb += d.
  SOTY_INLINE double Accumulate(const double* x, const double* t, LossKind loss,
                                double* g, const NetView& n) const {
    Acts s;
    Deltas d;
    const double total = Backprop(x, t, loss, s, d);
    double* g0 = g + n.w_off[0];
    double* g1 = g + n.w_off[1];
    double* g2 = g + n.w_off[2];
    for (int i = 0; i < N0; ++i) {
      const V4 xi = Splat(x[i]);
      for (int k = 0; k < K1; ++k) {
        double* p = g0 + i * P1 + 4 * k;
        Store(p, Load(p) + xi * d.d1[k]);
      }
    }
    Unroll<N1>([&](auto I) {
      constexpr int i = decltype(I)::value;
      const V4 yi = Lane<i % 4>(s.y1[i / 4]);
      for (int k = 0; k < K2; ++k) {
        double* p = g1 + i * P2 + 4 * k;
        Store(p, Load(p) + yi * d.d2[k]);
      }
    });
    Unroll<N2>([&](auto I) {
      constexpr int i = decltype(I)::value;
      double* p = g2 + i * P3;
      Store(p, Load(p) + Lane<i % 4>(s.y2[i / 4]) * d.d3);
    });
    double* gb0 = g + n.b_off[0];
    double* gb1 = g + n.b_off[1];
    double* gb2 = g + n.b_off[2];
    for (int k = 0; k < K1; ++k) Store(gb0 + 4 * k, Load(gb0 + 4 * k) + d.d1[k]);
    for (int k = 0; k < K2; ++k) Store(gb1 + 4 * k, Load(gb1 + 4 * k) + d.d2[k]);
    Store(gb2, Load(gb2) + d.d3);
    return total;
  }

  // Two rows at once: two independent forward/backward chains for the out-of-order core to
  // overlap. Each gradient entry becomes fma(xb, db, fma(xa, da, g)), exactly what two
  // Accumulate calls in a row compute.
  SOTY_INLINE double Accumulate2(const double* xa, const double* ta, const double* xb,
                                 const double* tb, LossKind loss, double* g,
                                 const NetView& n) const {
    Acts sa, sb;
    Deltas da, db;
    const double la = Backprop(xa, ta, loss, sa, da);
    const double lb = Backprop(xb, tb, loss, sb, db);
    double* g0 = g + n.w_off[0];
    double* g1 = g + n.w_off[1];
    double* g2 = g + n.w_off[2];
    for (int i = 0; i < N0; ++i) {
      const V4 xai = Splat(xa[i]);
      const V4 xbi = Splat(xb[i]);
      for (int k = 0; k < K1; ++k) {
        double* p = g0 + i * P1 + 4 * k;
        V4 acc = Load(p) + xai * da.d1[k];
        acc += xbi * db.d1[k];
        Store(p, acc);
      }
    }
    Unroll<N1>([&](auto I) {
      constexpr int i = decltype(I)::value;
      const V4 yai = Lane<i % 4>(sa.y1[i / 4]);
      const V4 ybi = Lane<i % 4>(sb.y1[i / 4]);
      for (int k = 0; k < K2; ++k) {
        double* p = g1 + i * P2 + 4 * k;
        V4 acc = Load(p) + yai * da.d2[k];
        acc += ybi * db.d2[k];
        Store(p, acc);
      }
    });
    Unroll<N2>([&](auto I) {
      constexpr int i = decltype(I)::value;
      double* p = g2 + i * P3;
      V4 acc = Load(p) + Lane<i % 4>(sa.y2[i / 4]) * da.d3;
      acc += Lane<i % 4>(sb.y2[i / 4]) * db.d3;
      Store(p, acc);
    });
    double* gb0 = g + n.b_off[0];
    double* gb1 = g + n.b_off[1];
    double* gb2 = g + n.b_off[2];
    for (int k = 0; k < K1; ++k) Store(gb0 + 4 * k, (Load(gb0 + 4 * k) + da.d1[k]) + db.d1[k]);
    for (int k = 0; k < K2; ++k) Store(gb1 + 4 * k, (Load(gb1 + 4 * k) + da.d2[k]) + db.d2[k]);
    Store(gb2, (Load(gb2) + da.d3) + db.d3);
    return la + lb;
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

SOTY_INLINE V8 Load8(const double* p) {
  V8 v;
  std::memcpy(&v, p, sizeof v);
  return v;
}

template <int In, int Out, int Stride>
SOTY_INLINE void LanesLayer(const double* __restrict wt, const double* __restrict b,
                            const V8* __restrict x, V8* __restrict y, double a) {
  for (int o = 0; o < Out; ++o) {
    V8 acc[2] = {V8{} + b[o], V8{}};
    for (int i = 0; i < In; ++i) acc[i & 1] += (V8{} + wt[i * Stride + o]) * x[i];
    y[o] = Sigmoid(acc[0] + acc[1], a);
  }
}

SOTY_INLINE void FixedRows(const NetView& net, const double* X, std::int64_t n, double* Y) {
  using F = Fixed;
  const double* p = net.params;
  const double a = net.slope;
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
    LanesLayer<F::N0, F::N1, F::P1>(p + net.w_off[0], p + net.b_off[0], x, y1, a);
    LanesLayer<F::N1, F::N2, F::P2>(p + net.w_off[1], p + net.b_off[1], y1, y2, a);
    LanesLayer<F::N2, F::N3, F::P3>(p + net.w_off[2], p + net.b_off[2], y2, y3, a);
    double* dst = Y + r0 * F::N3;
    for (int r = 0; r < rows; ++r) {
      dst[r * F::N3] = y3[0][r];
      dst[r * F::N3 + 1] = y3[1][r];
    }
  }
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
  for (std::int64_t start = 0; start < e.n; start += e.batch_size) {
    const std::int64_t stop = std::min<std::int64_t>(e.n, start + e.batch_size);
    std::fill(grad, grad + net.num_params, 0.0);
    std::int64_t k = start;
    if constexpr (Kernel::kPairs) {
      for (; k + 1 < stop; k += 2) {
        const std::int64_t ra = e.order[k];
        const std::int64_t rb = e.order[k + 1];
        total += kernel.Accumulate2(e.X + ra * in, e.T + ra * out, e.X + rb * in,
                                    e.T + rb * out, e.loss, grad);
      }
    }
    for (; k < stop; ++k) {
      const std::int64_t r = e.order[k];
      total += kernel.Accumulate(e.X + r * in, e.T + r * out, e.loss, grad);
    }
    UpdateFlat(net, vel, grad, 1.0 / static_cast<double>(stop - start), s);
  }
  return total;
}

// Adapters giving both kernels one interface for EpochWith.
struct FixedKernel {
  static constexpr bool kPairs = true;
  Fixed f;
  const NetView& n;
  SOTY_INLINE double Accumulate2(const double* xa, const double* ta, const double* xb,
                                 const double* tb, LossKind l, double* g) const {
    return f.Accumulate2(xa, ta, xb, tb, l, g, n);
  }
  SOTY_INLINE double Online(const double* x, const double* t, LossKind l, double* v,
                            Step s) const {
    return f.Online(x, t, l, v, s, n);
  }
  SOTY_INLINE double Accumulate(const double* x, const double* t, LossKind l, double* g) const {
    return f.Accumulate(x, t, l, g, n);
  }
};

}  // namespace

SOTY_NN_ENTRY void ForwardOne(const NetView& net, const double* x, double* out) {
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
  if (net.is_default) return EpochWith(FixedKernel{Fixed(net), net}, net, velocity, grad, args);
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
    std::int64_t r = 0;
    for (; r + 1 < n; r += 2)
      total += f.Accumulate2(X + r * in, T + r * out, X + (r + 1) * in, T + (r + 1) * out, loss,
                             grad, net);
    for (; r < n; ++r) total += f.Accumulate(X + r * in, T + r * out, loss, grad, net);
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

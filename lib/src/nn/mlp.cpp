// soty::nn::Mlp: storage, accessors, seeded initialisation, forward passes.
#include "soty/nn/mlp.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "nn/mlp_impl.hpp"
#include "soty/core/check.hpp"
#include "soty/core/error.hpp"
#include "soty/core/random.hpp"

namespace soty::nn {

Mlp::Impl::Impl(std::vector<int> layer_sizes, double a)
    : sizes(std::move(layer_sizes)), slope(a) {
  if (sizes.size() < 2)
    throw UsageError("layer sizes: need at least two layers (inputs and outputs), got " +
                     std::to_string(sizes.size()));
  for (int s : sizes)
    if (s < 1) throw UsageError("layer sizes: every layer needs at least 1 neuron");
  if (!(slope > 0.0) || !std::isfinite(slope))
    throw UsageError("slope: must be a finite number > 0");
  const int layers = static_cast<int>(sizes.size()) - 1;
  is_default = sizes == std::vector<int>{10, 12, 6, 2};
  stride.resize(layers);
  for (int l = 0; l < layers; ++l)
    stride[l] = is_default ? (sizes[l + 1] + 3) / 4 * 4 : sizes[l + 1];
  w_off.resize(layers);
  b_off.resize(layers);
  act_off.assign(sizes.size(), 0);
  std::size_t off = 0;
  for (int l = 0; l < layers; ++l) {
    w_off[l] = off;
    off += static_cast<std::size_t>(sizes[l]) * static_cast<std::size_t>(stride[l]);
  }
  num_weights = off;
  for (int l = 0; l < layers; ++l) {
    b_off[l] = off;
    off += static_cast<std::size_t>(stride[l]);
  }
  params.assign(off, 0.0);
  total_units = 0;
  max_width = 0;
  for (std::size_t l = 0; l < sizes.size(); ++l) {
    if (l >= 1) {
      act_off[l] = total_units;
      total_units += sizes[l];
    }
    max_width = std::max(max_width, sizes[l]);
  }
}

detail::NetView Mlp::Impl::View() const {
  detail::NetView v;
  v.sizes = sizes.data();
  v.num_layers = static_cast<int>(sizes.size()) - 1;
  v.slope = slope;
  // The view is shared by read-only and updating kernels; the forward kernels never write.
  v.params = const_cast<double*>(params.data());
  v.w_off = w_off.data();
  v.b_off = b_off.data();
  v.stride = stride.data();
  v.num_weights = num_weights;
  v.num_params = params.size();
  v.act_off = act_off.data();
  v.total_units = total_units;
  v.max_width = max_width;
  v.is_default = is_default;
  return v;
}

Mlp::Mlp() : Mlp({10, 12, 6, 2}, 1.0) {}

Mlp::Mlp(std::vector<int> layer_sizes, double slope)
    : impl_(std::make_unique<Impl>(std::move(layer_sizes), slope)) {}

Mlp Mlp::Random(std::vector<int> layer_sizes, double slope, std::uint64_t seed) {
  Mlp net(std::move(layer_sizes), slope);
  Impl& m = *net.impl_;
  Rng rng(seed);
  for (int l = 0; l < net.num_weight_layers(); ++l) {
    const int in = m.sizes[l];
    const int out = m.sizes[l + 1];
    const double r = 1.0 / std::sqrt(static_cast<double>(in));
    double* w = m.params.data() + m.w_off[l];
    const int st = m.stride[l];
    for (int o = 0; o < out; ++o)
      for (int i = 0; i < in; ++i) w[i * st + o] = Uniform(rng, -r, r);
    double* b = m.params.data() + m.b_off[l];
    for (int o = 0; o < out; ++o) b[o] = Uniform(rng, -r, r);
  }
  return net;
}

const std::vector<int>& Mlp::layer_sizes() const { return impl_->sizes; }
int Mlp::num_inputs() const { return impl_->sizes.front(); }
int Mlp::num_outputs() const { return impl_->sizes.back(); }
int Mlp::num_weight_layers() const { return static_cast<int>(impl_->sizes.size()) - 1; }
double Mlp::slope() const { return impl_->slope; }

Eigen::MatrixXd Mlp::GetWeights(int l) const {
  SOTY_CHECK(l >= 0 && l < num_weight_layers(), "no weight layer " + std::to_string(l));
  const int in = impl_->sizes[l];
  const int out = impl_->sizes[l + 1];
  const double* w = impl_->params.data() + impl_->w_off[l];
  const int st = impl_->stride[l];
  Eigen::MatrixXd m(out, in);
  for (int o = 0; o < out; ++o)
    for (int i = 0; i < in; ++i) m(o, i) = w[i * st + o];
  return m;
}

void Mlp::SetWeights(int l, const Eigen::MatrixXd& m) {
  SOTY_CHECK(l >= 0 && l < num_weight_layers(), "no weight layer " + std::to_string(l));
  const int in = impl_->sizes[l];
  const int out = impl_->sizes[l + 1];
  SOTY_CHECK(m.rows() == out && m.cols() == in, "weights of the wrong shape");
  double* w = impl_->params.data() + impl_->w_off[l];
  const int st = impl_->stride[l];
  for (int o = 0; o < out; ++o)
    for (int i = 0; i < in; ++i) w[i * st + o] = m(o, i);
}

Eigen::VectorXd Mlp::GetBias(int l) const {
  SOTY_CHECK(l >= 0 && l < num_weight_layers(), "no weight layer " + std::to_string(l));
  const int out = impl_->sizes[l + 1];
  const double* b = impl_->params.data() + impl_->b_off[l];
  Eigen::VectorXd v(out);
  for (int o = 0; o < out; ++o) v(o) = b[o];
  return v;
}

void Mlp::SetBias(int l, const Eigen::VectorXd& v) {
  SOTY_CHECK(l >= 0 && l < num_weight_layers(), "no weight layer " + std::to_string(l));
  const int out = impl_->sizes[l + 1];
  SOTY_CHECK(v.size() == out, "bias of the wrong size");
  double* b = impl_->params.data() + impl_->b_off[l];
  for (int o = 0; o < out; ++o) b[o] = v(o);
}

void Mlp::Forward(std::span<const double> in, std::span<double> out) const {
  SOTY_CHECK(static_cast<int>(in.size()) == num_inputs() &&
                 static_cast<int>(out.size()) == num_outputs(),
             "in or out does not match the net's sizes");
  detail::ForwardOne(impl_->View(), in.data(), out.data());
}

RowMatrix Mlp::ForwardBatch(const RowMatrix& X) const {
  SOTY_CHECK(X.cols() == num_inputs(), "X has " + std::to_string(X.cols()) + " columns, the net takes " + std::to_string(num_inputs()));
  RowMatrix Y(X.rows(), num_outputs());
  if (X.rows() > 0) detail::ForwardRows(impl_->View(), X.data(), X.rows(), Y.data());
  return Y;
}

Mlp::Mlp(const Mlp& other) : impl_(std::make_unique<Impl>(*other.impl_)) {}
Mlp& Mlp::operator=(const Mlp& other) {
  if (this != &other) *impl_ = *other.impl_;
  return *this;
}
Mlp::Mlp(Mlp&&) noexcept = default;
Mlp& Mlp::operator=(Mlp&&) noexcept = default;
Mlp::~Mlp() = default;

}  // namespace soty::nn

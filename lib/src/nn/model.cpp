// soty::nn::Model: normalise raw situation variables, forward, decide.
#include "soty/nn/model.hpp"

#include <array>
#include <vector>

#include "soty/core/check.hpp"
#include "soty/nn/metrics.hpp"

namespace soty::nn {

void Model::Predict(std::span<const double> raw, std::span<double> out) const {
  const int in = net.num_inputs();
  SOTY_CHECK(static_cast<int>(raw.size()) == in && norm.mean.size() == raw.size() &&
                 norm.scale.size() == raw.size(),
             "the model takes " + std::to_string(in) + " inputs, not " + std::to_string(raw.size()));
  std::array<double, 64> small;
  std::vector<double> big;
  double* x = small.data();
  if (raw.size() > small.size()) {
    big.resize(raw.size());
    x = big.data();
  }
  for (int i = 0; i < in; ++i) x[i] = (raw[i] - norm.mean[i]) / norm.scale[i];
  net.Forward(std::span<const double>(x, raw.size()), out);
}

int Model::Decide(std::span<const double> raw) const {
  std::array<double, 64> small;
  std::vector<double> big;
  const std::size_t m = static_cast<std::size_t>(net.num_outputs());
  double* y = small.data();
  if (m > small.size()) {
    big.resize(m);
    y = big.data();
  }
  Predict(raw, std::span<double>(y, m));
  return DecideClass(std::span<const double>(y, m), threshold) - 1;
}

RowMatrix Model::PredictBatch(const RowMatrix& raw) const {
  SOTY_CHECK(raw.cols() == net.num_inputs() &&
                 static_cast<Eigen::Index>(norm.mean.size()) == raw.cols(),
             "the model takes " + std::to_string(net.num_inputs()) + " inputs, not " +
                 std::to_string(raw.cols()));
  RowMatrix x(raw.rows(), raw.cols());
  for (Eigen::Index r = 0; r < raw.rows(); ++r)
    for (Eigen::Index i = 0; i < raw.cols(); ++i)
      x(r, i) = (raw(r, i) - norm.mean[i]) / norm.scale[i];
  return net.ForwardBatch(x);
}

}  // namespace soty::nn

#pragma once
// A fully connected sigmoid multilayer perceptron: phi(v) = 1 / (1 + exp(-a v)), slope a,
// on every layer including the output. Default shape 10-12-6-2 (the paper's net).
//
// The storage layout is private; other modules use only the accessors
// below (copies in and out), so the nn module may change its internals for speed.
#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include <Eigen/Core>

namespace soty::nn {

namespace detail {
struct MlpAccess;  // lib/src/nn/mlp_impl.hpp: the nn module's own way in
}  // namespace detail

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

class Mlp {
 public:
  Mlp();  // 10-12-6-2, slope 1, zero weights
  /// Zero weights. layer_sizes has at least two entries, each >= 1; slope > 0.
  Mlp(std::vector<int> layer_sizes, double slope);
  /// Seeded initialisation (documented in nn): same sizes, slope and seed give identical bits.
  static Mlp Random(std::vector<int> layer_sizes, double slope, std::uint64_t seed);

  const std::vector<int>& layer_sizes() const;
  int num_inputs() const;
  int num_outputs() const;
  int num_weight_layers() const;  ///< layer_sizes().size() - 1
  double slope() const;

  /// Weights of weight-layer l: shape = [layer_sizes[l+1], layer_sizes[l]] (out x in).
  Eigen::MatrixXd GetWeights(int l) const;
  void SetWeights(int l, const Eigen::MatrixXd& w);
  /// Bias of weight-layer l: shape = [layer_sizes[l+1]].
  Eigen::VectorXd GetBias(int l) const;
  void SetBias(int l, const Eigen::VectorXd& b);

  /// One forward pass. in: shape = [num_inputs()], out: shape = [num_outputs()].
  void Forward(std::span<const double> in, std::span<double> out) const;
  /// Batched forward pass. X: shape = [n, num_inputs()], returns shape = [n, num_outputs()].
  RowMatrix ForwardBatch(const RowMatrix& X) const;

  Mlp(const Mlp&);
  Mlp& operator=(const Mlp&);
  Mlp(Mlp&&) noexcept;
  Mlp& operator=(Mlp&&) noexcept;
  ~Mlp();

 private:
  struct Impl;  // lib/src/nn/mlp_impl.hpp
  friend struct detail::MlpAccess;
  std::unique_ptr<Impl> impl_;
};

}  // namespace soty::nn

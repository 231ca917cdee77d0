#pragma once
// A trained intervention model: the MLP plus everything needed to apply it to raw
// situation variables (input normalisation, names, decision threshold) and its provenance.
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "soty/nn/mlp.hpp"

namespace soty::nn {

/// x_normalised = (x_raw - mean) / scale, per input. shape = [num_inputs] each.
struct Normalizer {
  std::vector<double> mean;   ///< same units as the raw input (m, rad, m/s)
  std::vector<double> scale;  ///< same units as the raw input; > 0
};

struct TrainingInfo {
  std::string dataset_uuid;
  int epochs = 0;                 ///< epochs actually run
  double final_loss = 0.0;        ///< training loss of the epoch whose weights are kept
  double val_accuracy = 0.0;      ///< fraction in [0, 1], at that epoch (training accuracy
                                  ///< when there was no validation split)
  std::uint64_t seed = 0;
  std::string loss = "mse";       ///< "mse" or "cross_entropy"
  double learning_rate = 0.0;
  double momentum = 0.0;
  int batch_size = 1;             ///< 1 = online SGD
  std::string soty_version;
};

struct Model {
  std::string uuid;
  Mlp net;
  Normalizer norm;
  std::vector<std::string> feature_names;  ///< shape = [net.num_inputs()]
  std::vector<std::string> output_names;   ///< shape = [net.num_outputs()], e.g. sweep_ball, block
  double threshold = 0.5;  ///< intervene when the largest output reaches this level, in (0, 1)
  TrainingInfo training;

  /// Normalise raw inputs, then forward. raw: shape = [num_inputs], out: shape = [num_outputs].
  void Predict(std::span<const double> raw, std::span<double> out) const;
  /// Index of the chosen output (0 sweep_ball, 1 block) or -1 for none: the argmax of the
  /// outputs (the first on ties) when the largest output >= threshold, else -1.
  /// raw: shape = [num_inputs].
  int Decide(std::span<const double> raw) const;
  /// Normalise and forward many rows. raw: shape = [n, num_inputs], returns [n, num_outputs].
  RowMatrix PredictBatch(const RowMatrix& raw) const;
};

}  // namespace soty::nn

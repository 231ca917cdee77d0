#pragma once
// Exporting a trained model as a dependency-free C header (soty-train export), for a robot's
// microcontroller. The header is valid C89, C99 and C++; it needs only <math.h> (exp).
// See docs/training.md.
//
// For a prefix P it defines:
//   P_NUM_INPUTS, P_NUM_OUTPUTS, P_THRESHOLD, P_SLOPE           (macros)
//   static const double P_mean[], P_scale[], P_wL[][], P_bL[]  (normalisation and weights)
//   static void P_predict(const double in[P_NUM_INPUTS], double out[P_NUM_OUTPUTS])
//       raw situation variables in SI units -> outputs, exactly as nn::Model::Predict;
//   static int P_decide_outputs(const double out[P_NUM_OUTPUTS])
//       index of the largest output if it reaches P_THRESHOLD, else -1 (nn::Model::Decide);
//   static int P_decide(const double in[P_NUM_INPUTS])    predict, then decide.
#include <string>

#include "soty/nn/model.hpp"

namespace soty::train {

struct ExportOptions {
  std::string prefix = "soty_model";  ///< C identifier prefix of every exported name
  bool IsValid(std::string* why) const;
};

/// The header's text. Every weight is printed with 17 significant digits, so the exported
/// forward pass reproduces Model::Predict to rounding. Throws UsageError on a bad prefix.
std::string ExportCHeader(const nn::Model& model, const ExportOptions& options);
/// Writes ExportCHeader to `path`. Throws DataError if it cannot be written.
void WriteCHeader(const std::string& path, const nn::Model& model, const ExportOptions& options);

}  // namespace soty::train

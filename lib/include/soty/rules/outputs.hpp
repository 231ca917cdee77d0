#pragma once
// What an intervention model's two outputs mean: the one mapping from a model's outputs to the
// intervention's actions (sweep_ball, block) and to label classes, used by the ASM's
// intervention module, `soty-train evaluate` and `export`, and the player's model check.
#include <array>
#include <string>
#include <string_view>

#include "soty/features/labels.hpp"
#include "soty/nn/model.hpp"

namespace soty::rules {

/// Where each of the intervention's two classes sits among a model's outputs.
struct OutputMap {
  int sweep_ball = 0;  ///< output index of sweep_ball
  int block = 1;       ///< output index of block
  /// The class of output `index` (0 or 1).
  LabelClass ClassOf(int index) const {
    return index == sweep_ball ? LabelClass::kSweepBall : LabelClass::kBlock;
  }
  /// Model::Decide's answer (-1 none, else an output index) as a class.
  LabelClass ClassOfDecision(int decision) const {
    return decision < 0 ? LabelClass::kNone : ClassOf(decision);
  }
};

/// Checks that `model` can drive the intervention module: 10 inputs (the situation variables,
/// with a 10-entry normalisation whose scales are finite and > 0), 2 outputs named sweep_ball
/// and block (either order), a threshold in (0, 1]. Returns where each class sits. Throws
/// DataError naming `path` ("" for a model in memory) and the field.
OutputMap CheckInterventionModel(const nn::Model& model, const std::string& path);

/// The training target of one class, shape = [2] in the order (sweep_ball, block) that
/// models trained by soty use: 1 for the labelled action and 0 for the other; none gives both
/// 0, so the output level measures the disturbance.
std::array<double, 2> EncodeTarget(LabelClass c);

/// The output names of a model trained by soty, in order.
inline constexpr std::array<std::string_view, 2> kOutputNames = {"sweep_ball", "block"};

}  // namespace soty::rules

#pragma once
// What an intervention model's outputs mean: the one mapping from a model's outputs to the
// intervention's classes (a ClassSet, the model's output_names in order) and their training
// targets, used by the ASM's intervention module, `soty-train evaluate` and `export`, and the
// player's model check.
#include <array>
#include <string>
#include <string_view>

#include "soty/features/labels.hpp"
#include "soty/nn/model.hpp"

namespace soty::rules {

/// The classes of a model's outputs: output i is class ClassAt(i) of `classes`.
struct OutputMap {
  ClassSet classes;  ///< the model's output_names, in output order
  /// The class of output `index` (0 .. classes.size() - 1).
  LabelClass ClassOf(int index) const { return ClassAt(index); }
  /// Model::Decide's answer (-1 none, else an output index) as a class.
  LabelClass ClassOfDecision(int decision) const {
    return decision < 0 ? LabelClass::kNone : ClassOf(decision);
  }
};

/// Checks that `model` can drive the intervention module: 10 inputs (the situation variables,
/// with a 10-entry normalisation whose scales are finite and > 0), one output per class named
/// by a known class name (soty::kKnownClassNames, each once), a threshold in (0, 1]. Returns
/// the model's class set. Throws DataError naming `path` ("" for a model in memory), the field
/// and, for a bad name, the name.
OutputMap CheckInterventionModel(const nn::Model& model, const std::string& path);

/// The training target of one class of a set of `num_classes`, shape = [num_classes] in the
/// set's order: 1 for the labelled class and 0 for the others; none gives all 0, so the output
/// level measures the disturbance.
ClassOutputs EncodeTarget(LabelClass c, int num_classes = 2);

/// The output names of a model trained by soty on the paper's set, in order.
inline constexpr std::array<std::string_view, 2> kOutputNames = {"sweep_ball", "block"};

}  // namespace soty::rules

#include "soty/rules/outputs.hpp"

#include <cmath>
#include <optional>

#include "soty/core/error.hpp"
#include "soty/features/situation.hpp"

namespace soty::rules {

OutputMap CheckInterventionModel(const nn::Model& m, const std::string& path) {
  const std::vector<int>& sizes = m.net.layer_sizes();
  if (sizes.size() < 2 || sizes.front() != kNumSituationVariables || sizes.back() != 2) {
    std::string got;
    for (std::size_t i = 0; i < sizes.size(); ++i) got += (i ? "-" : "") + std::to_string(sizes[i]);
    throw DataError(path, "layer_sizes",
                    "the intervention module needs " + std::to_string(kNumSituationVariables) +
                        " inputs (the situation variables) and 2 outputs (sweep_ball, block); "
                        "this model is " + (got.empty() ? std::string("empty") : got));
  }
  if (m.norm.mean.size() != static_cast<std::size_t>(kNumSituationVariables) ||
      m.norm.scale.size() != static_cast<std::size_t>(kNumSituationVariables))
    throw DataError(path, "normalizer",
                    "the input normalisation must have " +
                        std::to_string(kNumSituationVariables) + " entries");
  for (double s : m.norm.scale)
    if (!(s > 0.0 && std::isfinite(s)))
      throw DataError(path, "normalizer/scale", "every input scale must be finite and > 0");
  if (!(m.threshold > 0.0 && m.threshold <= 1.0))
    throw DataError(path, "threshold",
                    "the intervention threshold must lie in (0, 1], got " +
                        std::to_string(m.threshold));
  if (m.output_names.size() != 2)
    throw DataError(path, "output_names",
                    "an intervention model names its 2 outputs (sweep_ball, block); this one has " +
                        std::to_string(m.output_names.size()) + " names");
  std::array<std::optional<LabelClass>, 2> cls;
  for (std::size_t i = 0; i < 2; ++i) {
    cls[i] = LabelClassFromName(m.output_names[i]);
    if (!cls[i] || *cls[i] == LabelClass::kNone)
      throw DataError(path, "output_names",
                      "output '" + m.output_names[i] + "' is not sweep_ball or block");
  }
  if (*cls[0] == *cls[1]) throw DataError(path, "output_names", "both outputs name one class");
  OutputMap map;
  map.sweep_ball = *cls[0] == LabelClass::kSweepBall ? 0 : 1;
  map.block = 1 - map.sweep_ball;
  return map;
}

std::array<double, 2> EncodeTarget(LabelClass c) {
  switch (c) {
    case LabelClass::kSweepBall:
      return {1.0, 0.0};
    case LabelClass::kBlock:
      return {0.0, 1.0};
    default:
      return {0.0, 0.0};
  }
}

}  // namespace soty::rules

#include "soty/rules/outputs.hpp"

#include <cmath>
#include <optional>

#include "soty/core/error.hpp"
#include "soty/features/situation.hpp"

namespace soty::rules {

OutputMap CheckInterventionModel(const nn::Model& m, const std::string& path) {
  const std::vector<int>& sizes = m.net.layer_sizes();
  if (sizes.size() < 2 || sizes.front() != kNumSituationVariables || sizes.back() < 1 ||
      sizes.back() > kMaxClasses) {
    std::string got;
    for (std::size_t i = 0; i < sizes.size(); ++i) got += (i ? "-" : "") + std::to_string(sizes[i]);
    throw DataError(path, "layer_sizes",
                    "the intervention module needs " + std::to_string(kNumSituationVariables) +
                        " inputs (the situation variables) and 1 to " +
                        std::to_string(kMaxClasses) +
                        " outputs (one per class, e.g. sweep_ball, block); this model is " +
                        (got.empty() ? std::string("empty") : got));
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
  const auto k = static_cast<std::size_t>(sizes.back());
  if (m.output_names.size() != k)
    throw DataError(path, "output_names",
                    "an intervention model names its " + std::to_string(k) +
                        " outputs (its classes); this one has " +
                        std::to_string(m.output_names.size()) + " names");
  std::string why;
  const std::optional<ClassSet> classes = ClassSet::FromNames(m.output_names, &why);
  if (!classes) throw DataError(path, "output_names", why);
  return OutputMap{*classes};
}

ClassOutputs EncodeTarget(LabelClass c, int num_classes) {
  ClassOutputs t(num_classes);
  const int i = ClassIndex(c);
  if (i >= 0 && i < num_classes) t[static_cast<std::size_t>(i)] = 1.0;
  return t;
}

}  // namespace soty::rules

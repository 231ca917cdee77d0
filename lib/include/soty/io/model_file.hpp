#pragma once
// Model files (MODEL.h5), see docs/formats.md.
#include <cstdint>
#include <span>
#include <string>

#include "soty/nn/model.hpp"

namespace soty::io {

inline constexpr const char* kModelFormat = "soty.model";
inline constexpr int kModelVersion = 1;

void WriteModel(const std::string& path, const nn::Model& model);  ///< throws DataError
/// Validates every field: layer sizes against weight shapes, names against sizes, finite
/// values, threshold in (0, 1), scale > 0. Throws DataError naming the file and the field.
nn::Model ReadModel(const std::string& path);
/// ReadModel of the bytes of a whole model file held in memory; `name` names it in messages.
nn::Model ReadModelImage(std::span<const std::uint8_t> image, const std::string& name);

}  // namespace soty::io

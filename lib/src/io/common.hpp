#pragma once
// Private helpers shared by the io readers and writers.
#include <cmath>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "io/hdf5.hpp"
#include "soty/core/error.hpp"
#include "soty/features/labels.hpp"

namespace soty::io::detail {

/// Writes the `format` and `version` attributes of a file's root.
void WriteFormat(const h5::Object& root, std::string_view format, int version);
/// Checks them: the wrong kind of file -> DataError naming the kind found and the kind
/// expected ("is a labels file (soty.labels), not a game log (soty.gamelog)"); an unsupported
/// version -> DataError naming /@version.
void CheckFormat(const h5::Object& root, std::string_view format, int version);
/// The same for a format whose readers accept versions [min_version, max_version]; returns the
/// file's version.
int CheckFormatVersions(const h5::Object& root, std::string_view format, int min_version,
                        int max_version);
/// "game log", "labels file", "dataset", "model" for a soty format name; "" for others.
std::string KindOfFormat(std::string_view format);

/// Throws DataError(file, field, "element i is not finite") for the first NaN or infinity.
void RequireFinite(const std::string& file, const std::string& field,
                   std::span<const double> values);
/// The same for one value.
void RequireFinite(const std::string& file, const std::string& field, double value);

/// Writes `classes` as the string list attribute /@classes of `root`, only when it is not the
/// paper's set (files of the paper's set keep the bytes they had before class sets).
void WriteClassSet(const h5::Object& root, const ClassSet& classes);
/// Reads /@classes: the paper's set when absent; a DataError(file, "/@classes", ...) naming
/// the name for an unknown one (or an empty or repeated list).
ClassSet ReadClassSet(const h5::Object& root, const std::string& file);

/// A UUID derived from file content: same content, same UUID (see soty/core/hash.hpp).
std::string ContentUuid(std::string_view kind, std::uint64_t content_hash);

}  // namespace soty::io::detail

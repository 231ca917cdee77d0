#pragma once
// Private helpers shared by the io readers and writers.
#include <cmath>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <string_view>

#include "soty/core/error.hpp"
#include "io/hdf5.hpp"

namespace soty::io::detail {

/// Writes the `format` and `version` attributes of a file's root.
void WriteFormat(const h5::Object& root, std::string_view format, int version);
/// Checks them: wrong format name or unsupported version -> DataError naming the attribute.
void CheckFormat(const h5::Object& root, std::string_view format, int version);
/// The same for a format whose readers accept versions [min_version, max_version]; returns the
/// file's version.
int CheckFormatVersions(const h5::Object& root, std::string_view format, int min_version,
                        int max_version);

/// Throws DataError(file, field, "element i is not finite") for the first NaN or infinity.
void RequireFinite(const std::string& file, const std::string& field,
                   std::span<const double> values);
/// The same for one value.
void RequireFinite(const std::string& file, const std::string& field, double value);

/// fsync of a file's bytes and of a folder's entries; DataError on failure.
void FsyncPath(const std::string& path, bool directory);
/// The folder holding `path` ("." if none).
std::string ParentDir(const std::string& path);
/// rename(2) that throws DataError naming `to` on failure.
void RenameFile(const std::string& from, const std::string& to);

/// Writes a whole file atomically: `write(tmp)` fills PATH.tmp, which is then renamed over
/// PATH; on failure PATH is untouched and PATH.tmp removed.
void WriteViaTemp(const std::string& path, const std::function<void(const std::string&)>& write);

/// A UUID derived from file content: same content, same UUID (see soty/core/hash.hpp).
std::string ContentUuid(std::string_view kind, std::uint64_t content_hash);

}  // namespace soty::io::detail

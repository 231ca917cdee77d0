#include "io/common.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "soty/core/hash.hpp"

namespace soty::io::detail {

void WriteFormat(const h5::Object& root, std::string_view format, int version) {
  root.WriteAttribute("format", format);
  root.WriteAttribute<std::int32_t>("version", version);
}

std::string KindOfFormat(std::string_view format) {
  if (format == "soty.gamelog") return "game log";
  if (format == "soty.labels") return "labels file";
  if (format == "soty.dataset") return "dataset";
  if (format == "soty.model") return "model";
  return "";
}

void CheckFormat(const h5::Object& root, std::string_view format, int version) {
  CheckFormatVersions(root, format, version, version);
}

int CheckFormatVersions(const h5::Object& root, std::string_view format, int min_version,
                        int max_version) {
  const std::string want = KindOfFormat(format);
  const std::string expected =
      want.empty() ? std::string(format) : "a " + want + " (" + std::string(format) + ")";
  if (!root.HasAttribute("format")) {
    throw DataError(root.file(), root.AttributeField("format"),
                    "missing: an HDF5 file without a soty format, not " + expected);
  }
  const std::string actual = root.ReadStringAttribute("format");
  if (actual != format) {
    const std::string kind = KindOfFormat(actual);
    throw DataError(root.file(), root.AttributeField("format"),
                    (kind.empty() ? "is of format '" + actual + "'" : "is a " + kind + " (" + actual + ")") +
                        ", not " + expected);
  }
  const std::int32_t v = root.ReadAttribute<std::int32_t>("version");
  if (v < min_version || v > max_version) {
    const std::string range = min_version == max_version
                                  ? std::to_string(max_version)
                                  : std::to_string(min_version) + " to " +
                                        std::to_string(max_version);
    throw DataError(root.file(), root.AttributeField("version"),
                    "version " + std::to_string(v) + " is not supported (this build reads " +
                        std::string(format) + " version " + range + ")");
  }
  return v;
}

void RequireFinite(const std::string& file, const std::string& field,
                   std::span<const double> values) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      throw DataError(file, field,
                      "element " + std::to_string(i) + " is not finite (" +
                          std::to_string(values[i]) + ")");
    }
  }
}

void RequireFinite(const std::string& file, const std::string& field, double value) {
  if (!std::isfinite(value)) {
    throw DataError(file, field, "is not finite (" + std::to_string(value) + ")");
  }
}

std::string ContentUuid(std::string_view kind, std::uint64_t content_hash) {
  std::string name(kind);
  name += "/content=";
  name += std::to_string(content_hash);
  return NameUuid(name);
}

void WriteClassSet(const h5::Object& root, const ClassSet& classes) {
  if (!classes.IsPaper()) root.WriteStringsAttribute("classes", classes.names());
}

ClassSet ReadClassSet(const h5::Object& root, const std::string& file) {
  if (!root.HasAttribute("classes")) return ClassSet::Paper();
  std::string why;
  const std::optional<ClassSet> s = ClassSet::FromNames(root.ReadStringsAttribute("classes"), &why);
  if (!s) throw DataError(file, "/@classes", why);
  return *s;
}

}  // namespace soty::io::detail

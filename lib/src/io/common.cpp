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

void CheckFormat(const h5::Object& root, std::string_view format, int version) {
  CheckFormatVersions(root, format, version, version);
}

int CheckFormatVersions(const h5::Object& root, std::string_view format, int min_version,
                        int max_version) {
  if (!root.HasAttribute("format")) {
    throw DataError(root.file(), root.AttributeField("format"),
                    "missing (not a " + std::string(format) + " file)");
  }
  const std::string actual = root.ReadStringAttribute("format");
  if (actual != format) {
    throw DataError(root.file(), root.AttributeField("format"),
                    "is '" + actual + "', expected '" + std::string(format) + "'");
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

void FsyncPath(const std::string& path, bool directory) {
  const int fd = ::open(path.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw DataError(path, "", std::string("cannot open to sync: ") + std::strerror(errno));
  const int rc = ::fsync(fd);
  const int err = errno;
  ::close(fd);
  if (rc != 0) throw DataError(path, "", std::string("fsync failed: ") + std::strerror(err));
}

std::string ParentDir(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

void RenameFile(const std::string& from, const std::string& to) {
  if (std::rename(from.c_str(), to.c_str()) != 0) {
    throw DataError(to, "", "cannot rename " + from + " to it: " + std::strerror(errno));
  }
}

void WriteViaTemp(const std::string& path,
                  const std::function<void(const std::string&)>& write) {
  const std::string tmp = path + ".tmp";
  try {
    write(tmp);
    RenameFile(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

std::string ContentUuid(std::string_view kind, std::uint64_t content_hash) {
  std::string name(kind);
  name += "/content=";
  name += std::to_string(content_hash);
  return NameUuid(name);
}

}  // namespace soty::io::detail

#include "soty/io/files.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <optional>
#include <vector>

#include "soty/core/error.hpp"

namespace soty::io {
namespace {

namespace fs = std::filesystem;

std::optional<struct stat> StatOf(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return std::nullopt;
  return st;
}

std::string FolderOf(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

// The nearest existing ancestor of a missing folder ("." at worst).
std::string ExistingAncestor(const std::string& folder) {
  fs::path p = folder;
  while (!p.empty()) {
    std::error_code ec;
    if (fs::exists(p, ec)) return p.string();
    p = p.parent_path();
  }
  return ".";
}

[[noreturn]] void Refuse(std::string_view flag, const std::string& path, const std::string& why) {
  std::string s(flag);
  if (!s.empty()) s += " ";
  throw UsageError(s + path + ": " + why);
}

void RequireWritableFolder(const std::string& folder, std::string_view flag,
                           const std::string& path) {
  const auto st = StatOf(folder);
  if (!st) Refuse(flag, path, "folder " + folder + " does not exist");
  if (!S_ISDIR(st->st_mode)) Refuse(flag, path, folder + " is not a folder");
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    Refuse(flag, path, "cannot write in folder " + folder + ": " + OsReason(errno));
  }
}

void CloseOrThrow(int fd, const std::string& path) {
  if (::close(fd) != 0) throw DataError(path, "", "cannot write: " + OsReason(errno));
}

void SyncFile(const std::string& file, const std::string& named, bool directory) {
  const int fd = ::open(file.c_str(), directory ? (O_RDONLY | O_DIRECTORY) : O_RDONLY);
  if (fd < 0) throw DataError(named, "", "cannot open to sync: " + OsReason(errno));
  if (::fsync(fd) != 0) {
    const int e = errno;
    ::close(fd);
    throw DataError(named, "", "cannot write: " + OsReason(e));
  }
  CloseOrThrow(fd, named);
}

// The mode a plain open(O_CREAT, 0666) would give under this process's umask.
mode_t CreationMode() {
  static const mode_t mode = [] {
    const mode_t mask = ::umask(022);
    ::umask(mask);
    return static_cast<mode_t>(0666 & ~mask);
  }();
  return mode;
}

}  // namespace

std::string OsReason(int errno_value) { return std::strerror(errno_value); }

void RequireInputFile(const std::string& path, std::string_view what, bool allow_pipe) {
  const std::string expected = what.empty() ? std::string() : " (expected a " + std::string(what) + ")";
  if (path.empty()) throw DataError(path, "", "no file name given" + expected);
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    const int e = errno;
    if (e == ENOENT) {
      struct stat lst {};
      if (::lstat(path.c_str(), &lst) == 0) {
        throw DataError(path, "", "is a link to a missing file" + expected);
      }
      throw DataError(path, "", "no such file" + expected);
    }
    throw DataError(path, "", OsReason(e) + expected);
  }
  if (S_ISDIR(st.st_mode)) throw DataError(path, "", "is a folder, not a file" + expected);
  if (!S_ISREG(st.st_mode) && !(allow_pipe && S_ISFIFO(st.st_mode)))
    throw DataError(path, "", "is not a regular file" + expected);
  if (::access(path.c_str(), R_OK) != 0) throw DataError(path, "", OsReason(errno) + expected);
}

bool SameFile(const std::string& a, const std::string& b) {
  const auto sa = StatOf(a);
  const auto sb = StatOf(b);
  return sa && sb && sa->st_dev == sb->st_dev && sa->st_ino == sb->st_ino;
}

void CheckOutputFile(const std::string& path, std::string_view flag,
                     std::span<const std::string> inputs, bool overwrite, bool create_folder) {
  if (path.empty()) Refuse(flag, path, "no file name given");
  for (const std::string& in : inputs) {
    if (SameFile(path, in)) {
      Refuse(flag, path,
             (in == path ? std::string("is") : "is the same file as") + " the input " +
                 (in == path ? std::string() : in + " ") +
                 "(a command never writes over its own input); choose another name");
    }
  }
  const auto st = StatOf(path);
  if (st && S_ISDIR(st->st_mode)) Refuse(flag, path, "is a folder; give a file name");
  if (st && !overwrite) Refuse(flag, path, "already exists; add `overwrite` to replace it");
  std::string folder = FolderOf(path);
  if (create_folder && !StatOf(folder)) folder = ExistingAncestor(folder);
  RequireWritableFolder(folder, flag, path);
}

void CheckOutputFolder(const std::string& path, std::string_view flag) {
  if (path.empty()) Refuse(flag, path, "no folder name given");
  const auto st = StatOf(path);
  if (st && !S_ISDIR(st->st_mode)) Refuse(flag, path, "exists and is not a folder");
  const std::string folder = st ? path : ExistingAncestor(path);
  RequireWritableFolder(folder, flag, path);
}

void WriteFileAtomically(const std::string& path,
                         const std::function<void(const std::string& tmp)>& write,
                         const AtomicWriteOptions& options) {
  const fs::path p(path);
  const std::string folder = FolderOf(path);
  if (options.create_folder) {
    std::error_code ec;
    if (!fs::exists(folder, ec)) {
      fs::create_directories(folder, ec);
      if (ec) throw DataError(path, "", "cannot create folder " + folder + ": " + ec.message());
    }
  }
  if (const auto st = StatOf(path); st && S_ISDIR(st->st_mode)) {
    throw DataError(path, "", "is a folder; cannot write a file there");
  }
  if (options.expected_bytes > 0) {
    struct statvfs fs_info {};
    if (::statvfs(folder.c_str(), &fs_info) == 0) {
      const std::uint64_t free_bytes =
          static_cast<std::uint64_t>(fs_info.f_bavail) * static_cast<std::uint64_t>(fs_info.f_frsize);
      if (free_bytes < options.expected_bytes) {
        throw DataError(path, "",
                        OsReason(ENOSPC) + " (it needs about " +
                            std::to_string(options.expected_bytes / 1024 + 1) + " KiB, " +
                            std::to_string(free_bytes / 1024) + " KiB are free)");
      }
    }
  }
  const std::string ext = p.extension().string();
  std::string templ = (fs::path(folder) / ("." + p.filename().string() + ".tmp-XXXXXX")).string();
  templ += ext;
  std::vector<char> name(templ.begin(), templ.end());
  name.push_back('\0');
  const int fd = ::mkstemps(name.data(), static_cast<int>(ext.size()));
  if (fd < 0) {
    throw DataError(path, "", "cannot create a file in " + folder + ": " + OsReason(errno));
  }
  const std::string tmp(name.data());
  ::fchmod(fd, CreationMode());  // mkstemps makes 0600; give what open(2) would
  ::close(fd);
  auto remove_tmp = [&tmp] {
    std::error_code ec;
    fs::remove(tmp, ec);
  };
  try {
    try {
      write(tmp);
    } catch (const DataError& e) {
      // Name the destination, not the temporary file the user never asked for.
      if (e.file() != tmp) throw;
      throw DataError(path, e.field(), e.message());
    }
    if (options.sync) SyncFile(tmp, path, false);
    if (options.keep_backup && StatOf(path)) {
      // PATH exists at every moment: a hard link of it is renamed over PATH.bak, then the
      // new file over PATH. A crash leaves the old or the new file, never none.
      const std::string bak = path + ".bak";
      const std::string bak_tmp = bak + ".tmp";
      std::error_code ec;
      fs::remove(bak_tmp, ec);
      if (::link(path.c_str(), bak_tmp.c_str()) != 0) {
        fs::copy_file(path, bak_tmp, fs::copy_options::overwrite_existing, ec);
        if (ec) throw DataError(bak, "", "cannot keep the previous version: " + ec.message());
      }
      if (std::rename(bak_tmp.c_str(), bak.c_str()) != 0) {
        const int e = errno;
        fs::remove(bak_tmp, ec);
        throw DataError(bak, "", "cannot keep the previous version: " + OsReason(e));
      }
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
      throw DataError(path, "", "cannot replace it: " + OsReason(errno));
    }
  } catch (...) {
    remove_tmp();
    throw;
  }
  if (options.sync) SyncFile(folder, path, true);
}

void WriteTextFileAtomically(const std::string& path, std::string_view text,
                             const AtomicWriteOptions& options) {
  WriteFileAtomically(
      path,
      [&](const std::string& tmp) {
        const int fd = ::open(tmp.c_str(), O_WRONLY | O_TRUNC | O_CLOEXEC);
        if (fd < 0) throw DataError(path, "", "cannot write: " + OsReason(errno));
        std::size_t done = 0;
        while (done < text.size()) {
          const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
          if (n < 0) {
            if (errno == EINTR) continue;
            const int e = errno;
            ::close(fd);
            throw DataError(path, "", "cannot write: " + OsReason(e));
          }
          done += static_cast<std::size_t>(n);
        }
        CloseOrThrow(fd, path);
      },
      options);
}

}  // namespace soty::io
